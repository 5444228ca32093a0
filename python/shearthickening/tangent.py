"""Instantaneous tangent of the stress and the well-posedness of spatial flows.

At a fixed microstructure A the stress is algebraic in the strain rate, but
non-linear: the eigen-split of E and, above all, chi(Pi(E)) through the
self-consistent particle pressure. A velocity perturbation u exp(i k.x) with
u perpendicular to k (incompressible) perturbs the strain rate by
dE = sym(u k^T), and the momentum equation damps it only if the mode
stiffness Q = dE : dSigma/dE : dE, solvent included, is positive. Q < 0 for
some (u, k) means the equations lose ellipticity: the flow is ill-posed and
grid-scale modes grow fastest (a Hadamard instability of the constitutive
law, not of any numerical scheme).

In a one-dimensional shear flow (plane Couette, channel, an axisymmetric
annulus) only u along the flow and k along the gradient can exist: dE is a
simple shear and Q is the differential viscosity along the flow curve,
which is positive. In two and three dimensions other (u, k) pairs are allowed.

Kink of the eigen-split. In 3D simple shear the eigenvalue of E along the
vorticity axis is exactly 0, so Ec(E) is not differentiable there: a
perturbation that compresses that axis adds to Ec, one that stretches it
does not. The tangent is then one of two linear maps (branches "-" and "+"),
and a central difference averages them, describing no physical mode. The
two branch maps come from the smooth extensions of the stress in which the
near-zero eigenvalue is always counted as compressive ("-") or extensional
("+"). For either, Q(dE) = Q(-dE) and one of +-dE lies on that branch, so the
smallest stiffness of a branch is the unconstrained minimum of its quadratic
form. A negative value on one branch is enough: a band in which the
velocity gradient loads only that branch (Rice's localisation argument)
sees it.

Regularised model (Parameters.gammaXi set): xi is a state, so at frozen
(A, xi) the stress depends on E through the lubrication term, Ec and
chi(xi, f(Pi(E))) only; the first-order change of xi with the direction of
Ec, amplified by dchi/dxi = 2 chi/(xiJ - xi), which makes the published
model ill-posed, is gone.

Linear growth rates (growthRates): a homogeneous base state (steady simple
shear), a perturbation exp(i k.x + s t) of the velocity, A and xi, frozen
coefficients (the base flow's advection only shifts the frequency and
tilts k over a strain of order 1, slow against the growth rates found).
"""
import numpy as np
import scipy.linalg
from scipy.optimize import minimize
from .local import splitE, jammingCoordinate, contactStiffness, jammingPoint, frictionFraction, particleStress
from .microstructure import operator
from .pressure import solvePi, selectBranch, JammingError
from .tensors import vec, mat, ddot

# weights that turn a vec() 6-vector contraction into A:B (off-diagonals twice)
_W = np.array([1.0, 2.0, 2.0, 1.0, 2.0, 1.0])


def _splitBranch(E, branch):
    """Ec, Ee with the eigenvalue nearest 0 counted as compressive (branch -1) or extensional (+1),
    signed, so that each branch is smooth through that eigenvalue's zero; branch 0: splitE."""
    if branch == 0:
        return splitE(E)
    lam, V = np.linalg.eigh(E)
    mid = int(np.argmin(np.abs(lam)))
    comp = lam < 0
    comp[mid] = branch < 0
    Ec = (V * np.where(comp, lam, 0.0)) @ V.T
    return Ec, E - Ec


def stress(A, E, p, PiPrev=None, xi=None, branch=0):
    """Particle stress plus the solvent's 2 etaS E (root nearest PiPrev) and Pi.

    xi: the regularised model's state (None: xi_inst(A, E), the published model)."""
    Ec, _ = _splitBranch(E, branch)
    roots, counts = solvePi(A[None], E[None], Ec[None], p, None if xi is None else np.array([xi]))
    if counts[0] == 0:   # not a NaN Pi: a jammed state has no stress to differentiate
        raise JammingError(f"shear jammed at |E| {np.sqrt(np.sum(E * E)):.6g}: no particle pressure with "
                           "finite contact stiffness chi (xi >= xiJ(f)); set chiMax to cap chi, or lower phi")
    prev = None if PiPrev is None else np.array([PiPrev])
    Pi = selectBranch(roots, counts, p.PiStar, prev)[0]
    xiUsed = jammingCoordinate(A, Ec) if xi is None else xi
    chi = contactStiffness(xiUsed, jammingPoint(frictionFraction(Pi, p.PiStar), p), p)
    return particleStress(A, E, Ec, chi, p) + 2 * p.etaS * E, Pi


def _modeTensor(u, k):
    u, k = np.asarray(u, float), np.asarray(k, float)
    return 0.5 * (np.outer(u, k) + np.outer(k, u))


def modeStiffness(A, E, p, u, k, rel=1e-6, side=0, xi=None):
    """Q = dE : dSigma : dE for dE = sym(u k^T) (unit u perpendicular to unit k).

    side 0: central difference (valid where the stress is smooth in E);
    side +1 / -1: one-sided (second order) in the direction +dE / -dE, the
    stiffness of the loading branch that direction takes."""
    dE = _modeTensor(u, k)
    _, Pi0 = stress(A, E, p, xi=xi)
    h = rel * np.sqrt(np.sum(E * E))
    if side == 0:
        Sp, _ = stress(A, E + h * dE, p, Pi0, xi)
        Sm, _ = stress(A, E - h * dE, p, Pi0, xi)
        return float(np.sum((Sp - Sm) / (2 * h) * dE))
    d = side * dE
    S0, _ = stress(A, E, p, Pi0, xi)
    S1, _ = stress(A, E + h * d, p, Pi0, xi)
    S2, _ = stress(A, E + 2 * h * d, p, Pi0, xi)
    return float(np.sum((-3 * S0 + 4 * S1 - S2) / (2 * h) * d))


def tangentMatrix(A, E, p, xi=None, branch=0, rel=1e-6):
    """6x6 C with vec(dSigma) = C vec(dE) (solvent included), by central differences of the
    branch's smooth stress; dE's off-diagonal vec entries are the tensor components."""
    _, Pi0 = stress(A, E, p, xi=xi, branch=branch)
    h = rel * np.sqrt(np.sum(E * E))
    C = np.empty((6, 6))
    for j in range(6):
        d = mat(np.eye(6)[j])
        Sp, _ = stress(A, E + h * d, p, Pi0, xi, branch)
        Sm, _ = stress(A, E - h * d, p, Pi0, xi, branch)
        C[:, j] = vec((Sp - Sm) / (2 * h))
    return C


def formStiffness(C, dE):
    """dE : C[dE] for a 6x6 tangent C."""
    v = vec(dE)
    return float((_W * v) @ (C @ v))


def _acousticMin(C, k):
    """Smallest dE:C:dE over unit u perpendicular to unit k (a 2x2 eigenproblem) and that u."""
    k = k / np.linalg.norm(k)
    a = np.cross(k, [1.0, 0, 0] if abs(k[0]) < 0.9 else [0, 1.0, 0])
    a /= np.linalg.norm(a)
    b = np.cross(k, a)
    D = [_modeTensor(a, k), _modeTensor(b, k)]
    K = np.array([[formStiffness(C, Di + Dj) for Dj in D] for Di in D])  # polarisation identity below
    Qa, Qb = formStiffness(C, D[0]), formStiffness(C, D[1])
    Qab = 0.5 * (K[0, 1] - Qa - Qb)
    lam, V = np.linalg.eigh(np.array([[Qa, Qab], [Qab, Qb]]))
    return lam[0], V[0, 0] * a + V[1, 0] * b


def minMode2D(A, E, p, xi=None):
    """Smallest in-plane (x-y) mode stiffness, exactly: Q(theta) of k = (cos, sin, 0) is a
    quadratic form in (sin 2theta, cos 2theta), dE = (-sin 2theta D1 + cos 2theta D2)/2 with
    D1 = diag(1, -1, 0), D2 = e_x e_y + e_y e_x. Returns (Q, theta of k from the x axis)."""
    C = tangentMatrix(A, E, p, xi)
    D1, D2 = np.diag([1.0, -1.0, 0.0]), np.array([[0, 1.0, 0], [1.0, 0, 0], [0, 0, 0]])
    q11, q22 = formStiffness(C, D1), formStiffness(C, D2)
    q12 = 0.5 * (formStiffness(C, D1 + D2) - q11 - q22)
    lam, V = np.linalg.eigh(0.25 * np.array([[q11, q12], [q12, q22]]))
    s2, c2 = -V[0, 0], V[1, 0]  # (sin 2theta, cos 2theta) of the worst mode
    theta = 0.5 * np.arctan2(s2, c2) % np.pi
    return float(lam[0]), float(theta)


def minMode3D(A, E, p, xi=None, branch=-1, nGrid=24):
    """Smallest mode stiffness over all 3D (u, k) on one branch of the tangent (see module doc):
    a grid over the hemisphere of k with the exact minimum over u for each, then refined.
    Returns (Q, u, k)."""
    C = tangentMatrix(A, E, p, xi, branch)

    def kOf(x):
        return np.array([np.sin(x[0]) * np.cos(x[1]), np.sin(x[0]) * np.sin(x[1]), np.cos(x[0])])

    best = None
    for t in np.linspace(0, np.pi / 2, nGrid // 2 + 1):
        for ph in np.linspace(0, np.pi, nGrid, endpoint=False):
            q = _acousticMin(C, kOf((t, ph)))[0]
            if best is None or q < best[0]:
                best = (q, (t, ph))
    res = minimize(lambda x: _acousticMin(C, kOf(x))[0], best[1], method="Nelder-Mead",
                   options=dict(xatol=1e-8, fatol=1e-10 * max(1.0, abs(best[0]))))
    k = kOf(res.x)
    q, u = _acousticMin(C, k)
    return float(q), u, k


def minModeStiffness(A, E, p, dim=2, n=72):
    """Smallest Q over incompressible modes, central differences: dim 2 keeps u, k in the x-y
    plane (sampled every pi/n); dim 3 samples 6n random modes. Kept for comparison: in 3D simple
    shear the central difference averages the two branches (use minMode3D)."""
    best = (np.inf, None, None)
    if dim == 2:
        for th in np.linspace(0, np.pi, n, endpoint=False):
            k = np.array([np.cos(th), np.sin(th), 0.0])
            u = np.array([-np.sin(th), np.cos(th), 0.0])
            q = modeStiffness(A, E, p, u, k)
            best = min(best, (q, u, k), key=lambda b: b[0])
        return best
    rng = np.random.default_rng(0)
    for _ in range(n * 6):
        k = rng.normal(size=3); k /= np.linalg.norm(k)
        u = np.cross(k, rng.normal(size=3)); u /= np.linalg.norm(u)
        q = modeStiffness(A, E, p, u, k)
        best = min(best, (q, u, k), key=lambda b: b[0])
    return best


# ---------------------------------------------------------------- linear stability

def _jacobians(A, E, L, p, regularised, rel=1e-6, branch=0):
    """Central-difference Jacobians at the base state (smooth in 2D): stress with respect to
    E, A and xi; the microstructure rate F = M(L) a + s(L) with respect to L; xi_inst with
    respect to E. branch -1/+1: the smooth extension of one side of the 3D kink (module doc),
    0: splitE (valid where the split is smooth)."""
    split = lambda Ex: _splitBranch(Ex, branch)  # noqa: E731
    xi0 = float(jammingCoordinate(A, splitE(E)[0])) if regularised else None
    _, Pi0 = stress(A, E, p, xi=xi0, branch=branch)
    g = np.sqrt(np.sum(E * E))
    hE = rel * g

    def sig(Ax, Ex, xix):
        return vec(stress(Ax, Ex, p, Pi0, xix, branch)[0])

    CA = np.empty((6, 6))
    for j in range(6):
        d = mat(np.eye(6)[j]) * rel
        CA[:, j] = (sig(A + d, E, xi0) - sig(A - d, E, xi0)) / (2 * rel)
    Cxi = None
    if regularised:
        h = rel * xi0
        Cxi = (sig(A, E, xi0 + h) - sig(A, E, xi0 - h)) / (2 * h)
    CE = tangentMatrix(A, E, p, xi0, branch)

    def F(Lx):
        M, s = operator(Lx, p.phi, p.beta, split)
        return M @ vec(A) + s

    FL = np.empty((6, 3, 3))
    for i in range(3):
        for j in range(3):
            d = np.zeros((3, 3)); d[i, j] = hE
            FL[:, i, j] = (F(L + d) - F(L - d)) / (2 * hE)
    XE = np.empty(6)  # d xi_inst / d vec(E) (off-diagonal entries: the tensor component)
    for j in range(6):
        d = mat(np.eye(6)[j]) * hE
        XE[j] = (jammingCoordinate(A, split(E + d)[0]) - jammingCoordinate(A, split(E - d)[0])) / (2 * hE)
    return dict(CA=CA, Cxi=Cxi, CE=CE, FL=FL, XE=XE, M=operator(L, p.phi, p.beta, split)[0], xi0=xi0)


def growthRates(A, L, p, theta, kEll, reEll=None, frozenA=False, J=None):
    """Growth rates s/gammaDot of a 2D mode k = (cos theta, sin theta, 0) |k|, u perpendicular,
    at the wavenumbers k ell = kEll, about the homogeneous state (A, L) (xi = xi_inst).

    State of the mode: the velocity-gradient amplitude w (dL = w n k^T, n the unit u), the six
    components of dA (unless frozenA) and dxi (regularised model):
        rho s w = -|k|^2 n.dSigma.k        (kinematic, rho = 1)
        s dA    = M dA + dF/dL[dL]
        s dxi   = r (dxi_inst/dA:dA + dxi_inst/dE:dE - dxi - (k ell)^2 dxi),  r = gammaDot/gammaXi.
    reEll = gammaDot ell^2/nu sets inertia (None: Stokes flow, momentum quasi-static).
    Returns an array (len(kEll), n) of the finite eigenvalues, sorted by decreasing real part
    (-inf where there is none: frozen A, published model, Stokes flow)."""
    E = 0.5 * (L + L.T)
    gd = np.sqrt(2 * ddot(E, E))
    reg = p.regularised
    J = J or _jacobians(A, E, L, p, reg)
    k = np.array([np.cos(theta), np.sin(theta), 0.0])
    n = np.array([-np.sin(theta), np.cos(theta), 0.0])
    dE = vec(_modeTensor(n, k))
    wdE = _W * dE
    nA = 0 if frozenA else 6
    N = 1 + nA + (1 if reg else 0)
    ix = 1 + nA
    out = []
    for ke in np.atleast_1d(kEll):
        Jm = np.zeros((N, N))
        B = np.eye(N)
        # momentum: n.dSigma.k = dSigma : sym(n k); the k^2/rho factor set below
        Jm[0, 0] = -wdE @ (J["CE"] @ dE)
        if nA:
            Jm[0, 1:7] = -wdE @ J["CA"]
            Jm[1:7, 1:7] = J["M"]
            Jm[1:7, 0] = np.einsum("aij,i,j->a", J["FL"], n, k)
        if reg:
            r = gd / p.gammaXi
            Jm[0, ix] = -wdE @ J["Cxi"]
            Ec = splitE(E)[0]
            if nA:
                Jm[ix, 1:7] = r * (-_W * vec(Ec) / np.sqrt(ddot(Ec, Ec)))
            Jm[ix, 0] = r * (J["XE"] * _W) @ dE
            Jm[ix, ix] = -r * (1 + ke ** 2)
        if reEll is None:
            B[0, 0] = 0.0
        else:
            # |k|^2 = (k ell)^2 / ell^2 with ell^2 = reEll nu/gammaDot (nu = etaS, rho = 1)
            Jm[0, :] *= ke ** 2 * gd / (reEll * p.etaS)
        lam = scipy.linalg.eig(Jm, B, right=False)
        lam = lam[np.isfinite(lam)] / gd
        out.append(lam[np.argsort(-lam.real)])
    width = max(1, max(len(x) for x in out))
    res = np.full((len(out), width), -np.inf + 0j)  # -inf: no dynamics (a quasi-static mode)
    for i, x in enumerate(out):
        res[i, :len(x)] = x
    return res


def maxGrowth2D(A, L, p, kEll, reEll=None, frozenA=False, nTheta=90):
    """Largest Re(s)/gammaDot over in-plane wavevector angles, per k ell; and the worst angle."""
    E = 0.5 * (L + L.T)
    J = _jacobians(A, E, L, p, p.regularised)
    best = np.full(len(np.atleast_1d(kEll)), -np.inf)
    angle = np.zeros_like(best)
    for th in np.linspace(0, np.pi, nTheta, endpoint=False):
        s = growthRates(A, L, p, th, kEll, reEll, frozenA, J)[:, 0].real
        better = s > best
        best[better], angle[better] = s[better], th
    return best, angle


def growthRates3D(A, L, p, k, kEll, branch=-1):
    """Growth rates s/gammaDot of a 3D mode exp(i k.x + s t) (unit k, any direction) in Stokes
    flow, with both velocity polarisations perpendicular to k, the nn and xi dynamics and
    frozen coefficients, on one branch of the 3D kink (the smooth extension of one side:
    -1 counts the vorticity axis as compressed, +1 as stretched; see the module doc).
    Returns the largest Re(s)/gammaDot per k ell in kEll."""
    E = 0.5 * (L + L.T)
    gd = np.sqrt(2 * ddot(E, E))
    reg = p.regularised
    J = _jacobians(A, E, L, p, reg, branch=branch)
    k = np.asarray(k, float) / np.linalg.norm(k)
    a = np.cross(k, [1.0, 0, 0] if abs(k[0]) < 0.9 else [0, 1.0, 0])
    a /= np.linalg.norm(a)
    ns = (a, np.cross(k, a))
    dEs = [vec(_modeTensor(n, k)) for n in ns]
    N = 2 + 6 + (1 if reg else 0)
    Jm = np.zeros((N, N))
    B = np.eye(N)
    B[0, 0] = B[1, 1] = 0.0  # Stokes: the two momentum rows are quasi-static
    for i in range(2):
        for j in range(2):
            Jm[i, j] = -(_W * dEs[i]) @ (J["CE"] @ dEs[j])
        Jm[i, 2:8] = -(_W * dEs[i]) @ J["CA"]
        Jm[2:8, i] = np.einsum("aij,i,j->a", J["FL"], ns[i], k)
    Jm[2:8, 2:8] = J["M"]
    out = []
    for ke in np.atleast_1d(kEll):
        if reg:
            r = gd / p.gammaXi
            Ec = _splitBranch(E, branch)[0]
            for i in range(2):
                Jm[i, 8] = -(_W * dEs[i]) @ J["Cxi"]
                Jm[8, i] = r * (J["XE"] * _W) @ dEs[i]
            Jm[8, 2:8] = r * (-_W * vec(Ec) / np.sqrt(ddot(Ec, Ec)))
            Jm[8, 8] = -r * (1 + ke ** 2)
        lam = scipy.linalg.eig(Jm, B, right=False)
        lam = lam[np.isfinite(lam)] / gd
        out.append(lam.real.max() if len(lam) else -np.inf)
    return np.array(out)


def maxGrowth3D(A, L, p, kEll, branch=-1, nGrid=12):
    """Largest growth3D rate over wavevector directions (a grid over the hemisphere), per k ell;
    and the worst direction (at the first kEll)."""
    best, kBest = None, None
    for t in np.linspace(0, np.pi / 2, nGrid // 2 + 1):
        for ph in np.linspace(0, np.pi, nGrid, endpoint=False):
            k = np.array([np.sin(t) * np.cos(ph), np.sin(t) * np.sin(ph), np.cos(t)])
            s = growthRates3D(A, L, p, k, kEll, branch)
            if best is None or s[0] > best[0]:
                best, kBest = s, k
            else:
                best = np.maximum(best, s)
    return best, kBest
