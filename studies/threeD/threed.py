"""Why homogeneous 3D simple shear is ill-posed in the published model, and candidate changes.

Everything here is a linear analysis about steady simple shear v_x = gammaDot y (units etaS =
PiStar = 1, so a rate is gammaDot_r), with frozen coefficients, as in shearthickening.tangent,
but for a family of model variants (Variant) so that each candidate change is analysed by the
same code as the published model:

* the eigen-split E = Ec + Ee: "kink" (published, min(lambda, 0), one-sided at the vorticity
  axis's zero eigenvalue: branch -1 counts it compressive, +1 extensional, as tangent._splitBranch)
  or "smooth" (Ec = sum g(lambda) e e, g = lambda (1 - tanh(lambda/delta))/2, delta = width |E|),
  used in the stress and in the microstructure equation alike;
* the jamming coordinate: "L2" (published, -A:Ec/|Ec|), "quad" (A:(Ec.Ec)/(Ec:Ec), the mean of A
  over the compressive directions weighted by lambda^2) or "L1" (-A:Ec/(-tr Ec), weighted by
  |lambda|). With one compressive eigenvalue (every 1D and 2D flow) all three equal A:e_c e_c;
  they differ only where two eigenvalues are compressive, e.g. a compressed vorticity axis;
* optional lags over a strain: of xi (the project's regularised model, gammaXi) and of Ec
  (gammaEc: the contact stress and xi use a state G relaxing to Ec(E)); each lagged field and,
  optionally, the microstructure (gradA) carry a gradient term (rate) ell^2 lap(.), which in a
  mode exp(i k.x) is a decay (rate)(k ell)^2.

The mode stiffness Q = dE : dSigma/dE : dE (dE = sym(u k^T), u perpendicular to k, solvent
included) at frozen state is split term by term (termTangents): solvent, lubrication
alpha dE:Q(A), contact chi dEc:Q(A) at fixed chi, the dchi/dxi term (split into the part
that comes from the vorticity eigen-direction of dEc and the rest) and the df/dPi term (split by
the source of dPi). Growth rates (growth3D) are those of Stokes flow: the two momentum rows are
quasi-static, the state (A, xi, G) evolves; Q < 0 for some mode makes the momentum operator
non-elliptic, which with inertia is a growth rate -Q k^2/rho without bound in k; in Stokes flow
the rate goes like 1/Q(k) and has no bound either where Q changes sign between directions.
"""
from dataclasses import dataclass, replace
import numpy as np
import scipy.linalg
from scipy.optimize import minimize, brentq
from shearthickening.local import closureContract, contactStiffness, jammingPoint, frictionFraction
from shearthickening.microstructure import operator
from shearthickening.pressure import solvePi, selectBranch
from shearthickening.tensors import vec, mat, ddot

W6 = np.array([1.0, 2.0, 2.0, 1.0, 2.0, 1.0])  # (W6 * vec(A)) @ vec(B) = A:B
SHEAR = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
TERMS = ("solvent", "lubrication", "contact", "xi_vorticity", "xi_rest", "f_lubrication", "f_contact",
         "f_xi")


@dataclass(frozen=True)
class Variant:
    """One model: the published one by default; see the module doc for each entry."""
    name: str = "published"
    split: str = "kink"
    width: float = 0.0
    xi: str = "L2"
    gammaXi: float | None = None
    gammaEc: float | None = None
    gradA: bool = False

    def __post_init__(self):
        if self.split not in ("kink", "smooth"):
            raise ValueError(f"split = {self.split!r}: use 'kink' or 'smooth'")
        if self.split == "smooth" and not self.width > 0:
            raise ValueError(f"width = {self.width!r}: a smooth split needs a ramp width > 0 (a fraction of |E|)")
        if self.xi not in ("L2", "quad", "L1"):
            raise ValueError(f"xi = {self.xi!r}: use 'L2', 'quad' or 'L1'")
        for n in ("gammaXi", "gammaEc"):
            v = getattr(self, n)
            if v is not None and not v > 0:
                raise ValueError(f"{n} = {v!r}: a lag strain must be > 0 (None: no lag)")

    def with_(self, **kw):
        return replace(self, **kw)


PUBLISHED = Variant()


# ---------------------------------------------------------------- the model's pieces

def split(E, v, branch=-1):
    """Ec of the variant's eigen-split; for the kink, the smooth extension of one branch."""
    lam, V = np.linalg.eigh(E)
    if v.split == "smooth":
        delta = v.width * np.sqrt(ddot(E, E))
        g = lam * 0.5 * (1.0 - np.tanh(lam / delta)) if delta > 0 else np.minimum(lam, 0.0)
    else:
        comp = lam < 0
        if branch != 0:
            comp[int(np.argmin(np.abs(lam)))] = branch < 0
        g = np.where(comp, lam, 0.0)
    return (V * g) @ V.T


def jamming(A, Ec, v):
    """The variant's jamming coordinate (0 without a compressive part, as the library)."""
    if v.xi == "L2":
        den = np.sqrt(ddot(Ec, Ec))
        num = -ddot(A, Ec)
    elif v.xi == "quad":
        den = ddot(Ec, Ec)
        num = ddot(A, Ec @ Ec)
    else:
        den = -np.trace(Ec)
        num = -ddot(A, Ec)
    return float(num / den) if den > 0 else 0.0


class Jammed(ValueError):
    """The steady state has no pressure root with finite chi."""


def _pi(A, E, Ec, xi, p, PiPrev):
    roots, counts = solvePi(A[None], E[None], Ec[None], p, np.array([xi]))
    if counts[0] == 0:
        raise Jammed(f"shear jammed at phi {p.phi}, |E| {np.sqrt(ddot(E, E)):.3g}: no finite root")
    return float(selectBranch(roots, counts, p.PiStar, None if PiPrev is None else np.array([PiPrev]))[0])


def stress(A, E, p, v, xiS=None, G=None, PiPrev=None, branch=-1):
    """Particle stress plus solvent, and Pi; xiS, G: the lagged states (None: instantaneous)."""
    Ec = split(E, v, branch) if G is None else G
    xi = jamming(A, Ec, v) if xiS is None else xiS
    Pi = _pi(A, E, Ec, xi, p, PiPrev)
    chi = float(contactStiffness(xi, jammingPoint(frictionFraction(Pi, p.PiStar), p), p))
    S = p.etaS * (p.alpha * closureContract(E, A) + chi * closureContract(Ec, A)) + 2 * p.etaS * E
    return S, Pi


def baseState(p, v, rate, eps=0.0):
    """Steady simple shear at the rate: (A, L, E, xi, Ec, Pi) of the variant. eps adds a uniaxial
    stretch of the vorticity axis, eigenvalue eps*rate there (a nearly simple shear, eps < 0: compressed),
    to see the branches of the kink as flows in which the middle eigenvalue is not exactly 0."""
    L = rate * (SHEAR + eps * np.diag([-0.5, -0.5, 1.0]))
    E = 0.5 * (L + L.T)
    M, s = operator(L, p.phi, p.beta, lambda Ex: _ce(Ex, v, 0))
    A = mat(np.linalg.solve(M, -s))
    Ec = split(E, v, 0)
    xi = jamming(A, Ec, v)
    return dict(A=A, L=L, E=E, xi=xi, Ec=Ec, Pi=_pi(A, E, Ec, xi, p, None), rate=rate)


def _ce(E, v, branch):
    Ec = split(E, v, branch)
    return Ec, E - Ec


def _step(v, E):
    """Finite-difference step in E: far below the smooth ramp's width."""
    rel = 1e-6 if v.split == "kink" else min(1e-6, 1e-3 * v.width)
    return rel * np.sqrt(ddot(E, E))


# ---------------------------------------------------------------- term-by-term tangent

def termTangents(base, p, v, branch=-1):
    """6x6 tangent of each term of dSigma/dE at frozen (A, lagged states), solvent included:
    vec(dSigma_term) = C_term vec(dE). Keys TERMS; their sum is the whole tangent (a test checks
    it against finite differences of the stress). A lagged xi or Ec removes the terms it freezes."""
    A, E, Pi = base["A"], base["E"], base["Pi"]
    lagXi, lagEc = v.gammaXi is not None, v.gammaEc is not None
    Ec = split(E, v, branch)
    xi = base["xi"]
    f = float(frictionFraction(Pi, p.PiStar))
    xiJ = float(jammingPoint(f, p))
    chi = float(contactStiffness(xi, xiJ, p))
    chiXi = 2 * chi / (xiJ - xi)
    chiF = -2 * chi * xi / (xiJ * (xiJ - xi)) * (p.xiJ2 - p.xiJ1)
    fp = f * p.PiStar / Pi ** 2 if Pi > 0 else 0.0
    B = closureContract(Ec, A)
    e0 = np.linalg.eigh(E)[1][:, int(np.argmin(np.abs(np.linalg.eigvalsh(E))))]
    P0 = np.outer(e0, e0)
    h = _step(v, E)
    AEc = ddot(A, Ec)
    den = 1.0 + (p.etaS / 3.0) * chiF * fp * AEc  # self-consistency of Pi through f
    C = {t: np.zeros((6, 6)) for t in TERMS}
    for j in range(6):
        dE = mat(np.eye(6)[j])
        if lagEc:
            dEc = np.zeros((3, 3))
        else:
            dEc = (split(E + h * dE, v, branch) - split(E - h * dE, v, branch)) / (2 * h)
        dEcV = ddot(P0, dEc) * P0  # the part along the vorticity eigen-direction
        if lagXi or lagEc:
            dxiV = dxiR = 0.0
        else:
            dxiV = (jamming(A, Ec + h * dEcV, v) - jamming(A, Ec - h * dEcV, v)) / (2 * h)
            dxiR = (jamming(A, Ec + h * dEc, v) - jamming(A, Ec - h * dEc, v)) / (2 * h) - dxiV
        src = dict(f_lubrication=-p.alpha * ddot(A, dE), f_contact=-chi * ddot(A, dEc),
                   f_xi=-chiXi * (dxiV + dxiR) * AEc)
        parts = dict(solvent=2 * dE, lubrication=p.alpha * closureContract(dE, A),
                     contact=chi * closureContract(dEc, A), xi_vorticity=chiXi * dxiV * B, xi_rest=chiXi * dxiR * B)
        for t, s in src.items():
            parts[t] = chiF * fp * (p.etaS / 3.0) * s / den * B
        for t, dS in parts.items():
            C[t][:, j] = p.etaS * vec(dS)
    return C


def tangentFD(base, p, v, branch=-1):
    """The whole 6x6 tangent at frozen state by central differences of stress()."""
    A, E = base["A"], base["E"]
    xiS = base["xi"] if v.gammaXi is not None else None
    G = base["Ec"] if v.gammaEc is not None else None
    h = _step(v, E)
    C = np.empty((6, 6))
    for j in range(6):
        d = mat(np.eye(6)[j])
        Sp = stress(A, E + h * d, p, v, xiS, G, base["Pi"], branch)[0]
        Sm = stress(A, E - h * d, p, v, xiS, G, base["Pi"], branch)[0]
        C[:, j] = vec((Sp - Sm) / (2 * h))
    return C


def form(C, dE):
    x = vec(dE)
    return float((W6 * x) @ (C @ x))


def modeTensor(u, k):
    return 0.5 * (np.outer(u, k) + np.outer(k, u))


def _kOf(t, ph):
    return np.array([np.sin(t) * np.cos(ph), np.sin(t) * np.sin(ph), np.cos(t)])


def _pols(k):
    a = np.cross(k, [1.0, 0, 0] if abs(k[0]) < 0.9 else [0, 1.0, 0])
    a /= np.linalg.norm(a)
    return a, np.cross(k, a)


def _acoustic(C, k):
    """Smallest dE:C:dE over unit u perpendicular to k (2x2 eigenproblem) and that u."""
    a, b = _pols(k)
    Da, Db = modeTensor(a, k), modeTensor(b, k)
    qa, qb = form(C, Da), form(C, Db)
    qab = 0.5 * (form(C, Da + Db) - qa - qb)
    lam, V = np.linalg.eigh(np.array([[qa, qab], [qab, qb]]))
    return lam[0], V[0, 0] * a + V[1, 0] * b


def minQ(C, nGrid=24):
    """Smallest mode stiffness over every 3D (u, k): hemisphere grid, then Nelder-Mead."""
    best = min(((_acoustic(C, _kOf(t, ph))[0], (t, ph)) for t in np.linspace(0, np.pi / 2, nGrid // 2 + 1)
                for ph in np.linspace(0, np.pi, nGrid, endpoint=False)), key=lambda b: b[0])
    res = minimize(lambda x: _acoustic(C, _kOf(*x))[0], best[1], method="Nelder-Mead",
                   options=dict(xatol=1e-8, fatol=1e-10 * max(1.0, abs(best[0]))))
    k = _kOf(*res.x)
    q, u = _acoustic(C, k)
    return float(q), u, k


def decomposition(base, p, v, branch=-1):
    """Q_min of the whole tangent, the worst (u, k), each term's share of Q at that mode, and
    the Q_min with that term removed (knock-out)."""
    C = termTangents(base, p, v, branch)
    tot = sum(C.values())
    q, u, k = minQ(tot)
    dE = modeTensor(u, k)
    share = {t: form(C[t], dE) for t in TERMS}
    knock = {t: minQ(tot - C[t], nGrid=12)[0] for t in TERMS if np.any(C[t])}
    return dict(Q=q, u=u, k=k, share=share, knockout=knock)


# ---------------------------------------------------------------- growth rates (Stokes flow)

def _stateOf(base, v):
    x = [vec(base["A"])]
    if v.gammaXi is not None:
        x.append([base["xi"]])
    if v.gammaEc is not None:
        x.append(vec(base["Ec"]))
    return np.concatenate(x)


def _unpack(x, v):
    A = mat(x[:6])
    i = 6
    xiS = G = None
    if v.gammaXi is not None:
        xiS = x[i]; i += 1
    if v.gammaEc is not None:
        G = mat(x[i:i + 6])
    return A, xiS, G


def _rates(x, L, p, v, branch):
    """d(state)/dt of the homogeneous model (no gradient term)."""
    A, xiS, G = _unpack(x, v)
    E = 0.5 * (L + L.T)
    gd = np.sqrt(2 * ddot(E, E))
    M, s = operator(L, p.phi, p.beta, lambda Ex: _ce(Ex, v, branch))
    out = [M @ vec(A) + s]
    Ec = split(E, v, branch)
    if v.gammaXi is not None:
        out.append([gd / v.gammaXi * (jamming(A, Ec if G is None else G, v) - xiS)])
    if v.gammaEc is not None:
        out.append(gd / v.gammaEc * vec(Ec - G))
    return np.concatenate(out)


def jacobians(base, p, v, branch=-1, C=None):
    """Central-difference Jacobians at the base state: stress w.r.t. E (C) and state (Cx); state
    rates w.r.t. state (Rx) and velocity gradient (RL, 9 columns, L_ij at column 3i+j)."""
    L, E = base["L"], base["E"]
    x0 = _stateOf(base, v)
    n = len(x0)
    h = _step(v, E)
    C = tangentFD(base, p, v, branch) if C is None else C

    def sig(x):
        A, xiS, G = _unpack(x, v)
        return vec(stress(A, E, p, v, xiS, G, base["Pi"], branch)[0])

    Cx, Rx = np.empty((6, n)), np.empty((n, n))
    for j in range(n):
        d = np.zeros(n); d[j] = 1e-6 * max(1.0, abs(x0[j]))
        Cx[:, j] = (sig(x0 + d) - sig(x0 - d)) / (2 * d[j])
        Rx[:, j] = (_rates(x0 + d, L, p, v, branch) - _rates(x0 - d, L, p, v, branch)) / (2 * d[j])
    RL = np.empty((n, 9))
    for m in range(9):
        d = np.zeros(9); d[m] = h
        RL[:, m] = (_rates(x0, L + d.reshape(3, 3), p, v, branch)
                    - _rates(x0, L - d.reshape(3, 3), p, v, branch)) / (2 * h)
    return dict(C=C, Cx=Cx, Rx=Rx, RL=RL, gd=base["rate"], n=n)


def growth3D(J, v, k, kEll):
    """Largest Re(s)/gammaDot of the 3D mode exp(i k.x + s t), unit k, per k ell (Stokes flow)."""
    k = np.asarray(k, float) / np.linalg.norm(k)
    ns = _pols(k)
    dEs = [vec(modeTensor(n_, k)) for n_ in ns]
    n, gd = J["n"], J["gd"]
    N = 2 + n
    Jm = np.zeros((N, N))
    for i in range(2):
        for j in range(2):
            Jm[i, j] = (W6 * dEs[i]) @ (J["C"] @ dEs[j])
        Jm[i, 2:] = (W6 * dEs[i]) @ J["Cx"]
        Jm[2:, i] = J["RL"] @ np.outer(ns[i], k).ravel()
    Jm[2:, 2:] = J["Rx"]
    B = np.diag([0.0, 0.0] + [1.0] * n)
    decay = np.zeros(n)  # gradient terms: rate times (k ell)^2
    if v.gradA:
        decay[:6] = gd
    i = 6
    if v.gammaXi is not None:
        decay[i] = gd / v.gammaXi; i += 1
    if v.gammaEc is not None:
        decay[i:i + 6] = gd / v.gammaEc
    out = []
    for ke in np.atleast_1d(kEll):
        Jk = Jm.copy()
        Jk[2:, 2:] -= np.diag(decay * ke ** 2)
        lam = scipy.linalg.eig(Jk, B, right=False)
        lam = lam[np.isfinite(lam)]
        out.append(lam.real.max() / gd if len(lam) else -np.inf)
    return np.array(out)


def maxGrowth3D(J, v, kEll, nGrid=36):
    """Largest growth rate over wavevector directions, per k ell, and the worst direction at each:
    a hemisphere grid, then Nelder-Mead from the grid's best direction (a 7 x 12 grid missed the
    maximum by 5 % at k ell 0 and by 1.2 in s/gammaDot near the marginal k ell; this 19 x 36 grid
    agrees with 49 x 96 to 1e-3 there, and gives the same marginal k ell as 37 x 72)."""
    kEll = np.atleast_1d(kEll)
    best = np.full(len(kEll), -np.inf)
    start = [None] * len(kEll)
    for t in np.linspace(0, np.pi / 2, nGrid // 2 + 1):
        for ph in np.linspace(0, np.pi, nGrid, endpoint=False):
            s = growth3D(J, v, _kOf(t, ph), kEll)
            for i in np.nonzero(s > best)[0]:
                best[i], start[i] = s[i], (t, ph)
    kb = np.zeros((len(kEll), 3))
    for i, ke in enumerate(kEll):
        res = minimize(lambda x: -growth3D(J, v, _kOf(*x), [ke])[0], start[i], method="Nelder-Mead",
                       options=dict(xatol=1e-4, fatol=1e-6))
        if -res.fun > best[i]:
            best[i], start[i] = -res.fun, tuple(res.x)
        kb[i] = _kOf(*start[i])
    return best, kb


def assess(p, v, rate, kEll, branches=None, eps=0.0):
    """Per branch (kink: -1 and +1; smooth: 0): Q_min at frozen state and the largest Stokes
    growth rate per k ell (inf where Q_min < 0, see knockoutGrowth); the worst over branches. None where the steady state is shear jammed."""
    branches = branches or ((-1, 1) if v.split == "kink" and eps == 0 else (0,))
    try:
        base = baseState(p, v, rate, eps)
    except Jammed:
        return None
    res = dict(Q=np.inf, s=np.full(len(kEll), -np.inf))
    for b in branches:
        J = jacobians(base, p, v, b)
        q = minQ(J["C"])[0]
        s = maxGrowth3D(J, v, kEll)[0]
        res["Q"] = min(res["Q"], q)
        res["s"] = np.maximum(res["s"], s if q > 0 else np.inf)  # Q < 0: unbounded (knockoutGrowth)
        res[f"Q{b:+d}"] = q
    return res


def marginalKEll(kEll, s):
    """Smallest k ell of the grid beyond which every growth rate is negative (inf if none)."""
    grow = np.nonzero(s >= 0)[0]
    if len(grow) == 0:
        return 0.0
    if grow[-1] == len(s) - 1:
        return np.inf
    return float(kEll[grow[-1] + 1])


def marginalKEllExact(J, v, lo=0.3, hi=20.0, nGrid=36):
    """The k ell at which the largest growth rate crosses 0 (bisection; the rate falls with k ell
    past its long-wave maximum). None if every mode already decays at lo."""
    g = lambda ke: maxGrowth3D(J, v, [ke], nGrid)[0][0]  # noqa: E731
    if g(lo) < 0:
        return None
    return float(brentq(g, lo, hi, xtol=1e-3))


def etaR(p, v, rate):
    """Steady reduced viscosity Sigma_xy/(etaS gammaDot) of the variant (particle part)."""
    b = baseState(p, v, rate)
    S = stress(b["A"], b["E"], p, v, PiPrev=b["Pi"], branch=0)[0]
    return (S[0, 1] - 2 * p.etaS * b["E"][0, 1]) / (p.etaS * rate)


def knockoutGrowth(p, v, rate, branch=-1, kEll=(0.0,)):
    """Per term of the instantaneous tangent: Q_min and the largest Stokes growth rate (at kEll[0])
    with that term removed (the state's Jacobians kept); key "all": nothing removed. The growth
    is inf where Q_min < 0: Q then changes sign between directions, and where it is 0 the
    quasi-static momentum balance gives no bound on the rate."""
    base = baseState(p, v, rate)
    C = termTangents(base, p, v, branch)
    J = jacobians(base, p, v, branch, C=sum(C.values()))
    out = {}
    for t in ("all",) + TERMS:
        if t != "all" and not np.any(C[t]):
            continue
        Jt = J if t == "all" else dict(J, C=J["C"] - C[t])
        q = minQ(Jt["C"])[0]
        out[t] = (q, float(maxGrowth3D(Jt, v, kEll)[0][0]) if q > 0 else np.inf)
    return out


# the candidates of issue 27 item 2 (the chosen one last); lags over the project's recommended strain
GAMMA_XI = 0.005
CANDIDATES = {
    "published": PUBLISHED,
    "smooth split 0.1": Variant("smooth split 0.1", split="smooth", width=0.1),
    "xi L1": Variant("xi L1", xi="L1"),
    "xi quad": Variant("xi quad", xi="quad"),
    "grad nn": Variant("grad nn", gradA=True),
    "lag Ec": Variant("lag Ec", gammaEc=GAMMA_XI),
    "lag xi (project's)": Variant("lag xi (project's)", gammaXi=GAMMA_XI),
    "lag xi + grad nn": Variant("lag xi + grad nn", gammaXi=GAMMA_XI, gradA=True),
    "smooth 0.1 + lag xi": Variant("smooth 0.1 + lag xi", split="smooth", width=0.1, gammaXi=GAMMA_XI),
    "quad + lag xi": Variant("quad + lag xi", xi="quad", gammaXi=GAMMA_XI),
    "quad + smooth 0.1": Variant("quad + smooth 0.1", xi="quad", split="smooth", width=0.1),
    "quad + smooth 0.1 + lag xi": Variant("quad + smooth 0.1 + lag xi", xi="quad", split="smooth", width=0.1,
                                          gammaXi=GAMMA_XI),
}
CHOSEN = CANDIDATES["quad + smooth 0.1 + lag xi"]
