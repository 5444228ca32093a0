"""A 1D radial solver for pipe flow of the suspension: the reference for the
transients of cases/pipe (start-up, reversal of the driving force).

Axial velocity u(r, t) in a pipe of radius R under a body force G(t) per unit
mass along the axis:

    du/dt = (1/r) d(r tau)/dr + G,    tau = etaS du/dr + Sigma_zr(A, L),

with L = (du/dr) e_z e_r (simple shear in every radial position) and the
microstructure A of the reference's local model (eq. 2) carried at every
point.  Discretisation, built independently of the OpenFOAM library: finite
volumes in r with u at the N cell centres (cell averages) and A, the rate and
the stress on the N faces r_j = j R/N (j = 1..N, the last one the wall; no
flux through the axis), so each face is one local model driven by its own
rate; the method of lines then goes to scipy's BDF with a sparse
finite-difference Jacobian (adaptive order and step, tolerances given).
Second order in dr; the time error is the integrator's tolerance.

The microstructure is linear in the rate at a fixed flow direction (eq. 2 has
no time scale of its own): dA/dt = |g| (M A + s) with (M, s) of the unit
shear of the sign of g = du/dr, so two operators serve every face.
"""
import numpy as np
from scipy.integrate import solve_ivp
from scipy.sparse import lil_matrix

from .local import splitE, particleStress, contactStiffness, jammingPoint, frictionFraction
from .microstructure import operator, steadyState
from .pressure import solvePi
from .tensors import mat, vec


def _unitShear(sign):
    L = np.zeros((3, 3))
    L[2, 0] = sign  # du_z/dr: z axial, x radial
    return L


class PipeFlow:
    """Method-of-lines system of the pipe on n radial cells (reduced units: nu = etaS of p)."""

    def __init__(self, p, n=80, R=1.0):
        self.p, self.n, self.R = p, int(n), float(R)
        self.dr = R / n
        self.rf = self.dr * np.arange(1, n + 1)            # faces (last: wall)
        rlo = self.dr * np.arange(n)
        self.vol = 0.5 * (self.rf ** 2 - rlo ** 2)          # per radian and unit length
        self.ops = {s: operator(_unitShear(s), p.phi, p.beta) for s in (1.0, -1.0)}
        # compressive part of the unit shear's E of each sign (scales with |g|)
        self.Ec1 = {s: splitE(0.5 * (_unitShear(s) + _unitShear(s).T))[0] for s in (1.0, -1.0)}

    # state y = [u (n), vec(A) of each face (6 n)]
    def split(self, y):
        return y[:self.n], y[self.n:].reshape(self.n, 6)

    def rate(self, u):
        g = np.empty(self.n)
        g[:-1] = (u[1:] - u[:-1]) / self.dr
        g[-1] = (0.0 - u[-1]) / (0.5 * self.dr)             # no slip at r = R
        return g

    def stress(self, u, a):
        """Total shear stress tau_zr on the faces and the particle pressure."""
        p = self.p
        g = self.rate(u)
        A = mat(a)
        L = g[:, None, None] * _unitShear(1.0)[None]  # L_zr = g
        E = 0.5 * (L + np.swapaxes(L, 1, 2))
        Ec = np.abs(g)[:, None, None] * np.where((g >= 0)[:, None, None], self.Ec1[1.0], self.Ec1[-1.0])
        roots, counts = solvePi(A, E, Ec, p)
        if np.any(counts == 0):
            raise ValueError(f"pipe reference: jammed at face(s) {np.nonzero(counts == 0)[0].tolist()}")
        if np.any(counts > 1):
            raise ValueError("pipe reference: several pressure roots (S-shaped flow curve); one branch needed")
        Pi = roots[:, 0]
        xi = np.divide(-np.einsum("kij,kij->k", A, Ec), np.sqrt(np.einsum("kij,kij->k", Ec, Ec)),
                       out=np.zeros(self.n), where=g != 0)
        chi = contactStiffness(xi, jammingPoint(frictionFraction(Pi, p.PiStar), p), p)
        S = particleStress(A, E, Ec, chi, p)
        return p.etaS * g + S[:, 2, 0], Pi

    def rhs(self, t, y, G):
        u, a = self.split(y)
        tau, _ = self.stress(u, a)
        rt = self.rf * tau
        div = rt.copy()
        div[1:] -= rt[:-1]
        du = div / self.vol + G(t)
        g = self.rate(u)
        da = np.empty_like(a)
        for s, (M, src) in self.ops.items():
            m = np.sign(g) == s
            da[m] = np.abs(g[m])[:, None] * (a[m] @ M.T + src)
        da[g == 0] = 0.0
        return np.concatenate([du, da.ravel()])

    def sparsity(self):
        n = self.n
        S = lil_matrix((7 * n, 7 * n))
        for i in range(n):
            for j in (i - 1, i, i + 1):                     # u_i: u of its neighbours, A of its faces
                if 0 <= j < n:
                    S[i, j] = 1
            for f in (i - 1, i):
                if 0 <= f < n:
                    S[i, n + 6 * f:n + 6 * f + 6] = 1
            for j in (i, i + 1):                            # A of face i: its rate and itself
                if j < n:
                    S[n + 6 * i:n + 6 * i + 6, j] = 1
            S[n + 6 * i:n + 6 * i + 6, n + 6 * i:n + 6 * i + 6] = 1
        return S.tocsr()

    def initial(self, A0=None):
        """Rest with the steady microstructure of du/dr < 0 (the start-up's direction) unless given."""
        A0 = steadyState(_unitShear(-1.0), self.p.phi, self.p.beta) if A0 is None else A0
        return np.concatenate([np.zeros(self.n), np.tile(vec(A0), self.n)])

    def meanVelocity(self, y):
        u, _ = self.split(y)
        return float(np.sum(u * self.vol) / (0.5 * self.R ** 2))

    def wallStress(self, y):
        u, a = self.split(y)
        return float(self.stress(u, a)[0][-1])


def pipeTransient(p, segments, times, n=80, R=1.0, y0=None, rtol=1e-8, atol=1e-12):
    """Mean velocity and wall stress at `times` under piecewise-constant G.

    segments: [(t_end, G)] in increasing t_end, from t = 0 (rest, steady
    start-up microstructure unless y0).  Returns dict of times, Ubar, tauW and
    the final state y."""
    flow = PipeFlow(p, n, R)
    y = flow.initial() if y0 is None else y0
    times = np.asarray(times, float)
    out_t, out_U, out_tau = [], [], []
    t0 = 0.0
    S = flow.sparsity()
    for k, (tEnd, G) in enumerate(segments):
        lo = times >= t0 if k == 0 else times > t0   # a time on a switch belongs to the segment before
        sel = times[lo & (times <= tEnd)]
        teval = np.append(sel, tEnd) if not sel.size or sel[-1] < tEnd else sel
        sol = solve_ivp(flow.rhs, (t0, tEnd), y, method="BDF", t_eval=teval,
                        args=(lambda t, G=G: G,), jac_sparsity=S, rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"pipe reference: {sol.message}")
        for j in range(sel.size):
            out_t.append(sol.t[j])
            out_U.append(flow.meanVelocity(sol.y[:, j]))
            out_tau.append(flow.wallStress(sol.y[:, j]))
        y = sol.y[:, -1]
        t0 = tEnd
    return {"t": np.array(out_t), "Ubar": np.array(out_U), "tauW": np.array(out_tau), "y": y,
            "system": flow}
