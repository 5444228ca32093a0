"""Microstructure equation (eq. 2 with the closure of eq. 3).

For a fixed velocity gradient L the equation is linear with constant
coefficients in the 6 independent components a = vec(A):

    da/dt = M(L) a + s(L)

so a steady state is one linear solve and a transient under piecewise-constant
L is exact through the matrix exponential of the augmented 7x7 matrix
[[M, s], [0, 0]] (which also covers a singular M, e.g. pure rotation).

Regularised model: the jamming coordinate is a state relaxing to its
instantaneous value over the strain gammaXi,
    dxi/dt = r (c.a - xi),  r = gammaDot/gammaXi,  c.a = xi_inst = -A:Ec/|Ec|,
linear in (a, xi) for a fixed L, so the same closed forms hold for the
7-component state [a, xi] (the augmented matrix is 8x8). At E = 0, r = 0:
xi stays as it is.
"""
import numpy as np
from scipy.integrate import solve_ivp
from .local import closureContract, splitE
from .tensors import I3, vec, mat, trace, ddot

_BASIS = mat(np.eye(6))
_W6 = np.array([1.0, 2.0, 2.0, 1.0, 2.0, 1.0])  # vec(A) . (_W6 vec(B)) = A:B


def operator(L, phi, beta, split=splitE):
    """(M, s) of da/dt = M a + s for the velocity gradient L (L_ij = dv_i/dx_j).

    split: E -> (Ec, Ee); another one-sided split for the branches of the kink (tangent)."""
    L = np.asarray(L, dtype=float)
    E = 0.5 * (L + L.T)
    Ec, Ee = split(E)
    B = 2.0 * E + beta * Ee
    lin = L @ _BASIS + _BASIS @ L.T - closureContract(B, _BASIS)
    M = vec(lin).T
    s = vec(-beta * phi / 15.0 * (2.0 * Ec + trace(Ec) * I3))
    return M, s


def operatorXi(L, phi, beta, gammaXi, width=0.0, quadratic=False):
    """(M, s) of d[a, xi]/dt = M [a, xi] + s for the regularised model (7 components);
    width, quadratic: the 3D option's smooth split and quadratic xi (local.splitE,
    local.jammingCoordinate)."""
    M6, s6 = operator(L, phi, beta, lambda Ex: splitE(Ex, width))
    E = 0.5 * (np.asarray(L, float) + np.asarray(L, float).T)
    Ec, _ = splitE(E, width)
    r = np.sqrt(2.0 * ddot(E, E)) / gammaXi
    M = np.zeros((7, 7))
    M[:6, :6] = M6
    if quadratic:  # xi_inst = A:W, W = Ec.Ec/(Ec:Ec)
        den = ddot(Ec, Ec)
        if den > 0:
            M[6, :6] = r * _W6 * vec(Ec @ Ec) / den
    else:
        nEc = np.sqrt(ddot(Ec, Ec))
        if nEc > 0:  # xi_inst = 0 where Ec = 0, as jammingCoordinate
            M[6, :6] = -r * _W6 * vec(Ec) / nEc
    M[6, 6] = -r
    return M, np.append(s6, 0.0)


def steadyState(L, phi, beta, width=0.0):
    """Steady A under a constant L; error if the flow has no attracting steady state
    (width: the 3D option's smooth split, local.splitE)."""
    M, s = operator(L, phi, beta, lambda Ex: splitE(Ex, width))
    ev = np.linalg.eigvals(M)
    if not np.all(ev.real < 0):
        raise ValueError(
            f"velocity gradient {np.asarray(L).tolist()} has no attracting steady microstructure "
            f"(largest growth rate {ev.real.max():.3g}); a flow with E = 0 leaves A unchanged")
    return mat(np.linalg.solve(M, -s))


def xiSteadyShear(phi, beta):
    """Steady simple-shear jamming coordinate xi_inf(phi, beta) (rate independent, linear in phi)."""
    L = np.zeros((3, 3))
    L[0, 1] = 1.0
    A = steadyState(L, phi, beta)
    Ec, _ = splitE(0.5 * (L + L.T))
    return float(-ddot(A, Ec) / np.sqrt(ddot(Ec, Ec)))


def expm(G):
    """Matrix exponential by scaling and squaring of a Taylor series (7x7: cheaper than scipy's
    general Pade for these small matrices; accurate to a few ulp, checked against scipy in the tests)."""
    norm = np.abs(G).sum(axis=0).max()
    k = max(0, int(np.ceil(np.log2(norm / 0.25)))) if norm > 0.25 else 0
    X = G / 2.0 ** k
    term = np.eye(G.shape[0])
    out = term.copy()
    for n in range(1, 20):  # ||X|| <= 1/4: 0.25^19/19! is far below machine precision
        term = term @ X / n
        out += term
    for _ in range(k):
        out = out @ out
    return out


def augmentedPropagator(M, s, dt):
    """exp(dt [[M, s], [0, 0]]): the exact propagator over dt, acting on [x, 1]."""
    n = len(s)
    G = np.zeros((n + 1, n + 1))
    G[:n, :n] = M
    G[:n, n] = s
    return expm(G * dt)


def propagator(L, dt, phi, beta):
    """7x7 exact propagator over dt for constant L, acting on [a, 1]."""
    return augmentedPropagator(*operator(L, phi, beta), dt)


def propagateLinear(M, s, x0, times):
    """Exact x(t) of dx/dt = M x + s at the (non-decreasing) times t >= 0, from x(0) = x0.

    When M is diagonalisable with a well-conditioned eigenbasis (all the flows
    of this model seen so far: cond(V) < 3) every output time is evaluated at
    once, x(t) = x_ss + V exp(Lambda t) V^-1 (x0 - x_ss), with an error of about
    cond(V) machine epsilons; otherwise the augmented propagator steps from one
    output time to the next.
    """
    times = np.asarray(times, dtype=float)
    if times.size and (times[0] < 0 or np.any(np.diff(times) < 0)):
        raise ValueError("output times must be non-negative and non-decreasing")
    lam, V = np.linalg.eig(M)
    if np.all(lam != 0) and np.linalg.cond(V) < 1e3:
        xss = np.linalg.solve(M, -s)
        c = np.linalg.solve(V, x0 - xss)
        x = xss + ((np.exp(np.outer(times, lam)) * c) @ V.T).real
        x[times == 0] = x0  # no time, no change: x0 itself, not xss + V c (round-off on some CPUs)
        return x
    x = np.append(x0, 1.0)
    out = np.empty((times.size, len(x0)))
    dts = np.diff(np.concatenate([[0.0], times]))
    cache = {}
    for k, dt in enumerate(dts):
        if dt > 0:
            P = cache.get(dt)  # a uniform grid has only a few distinct steps
            if P is None:
                P = cache[dt] = augmentedPropagator(M, s, dt)
            x = P @ x
        out[k] = x[:-1]
    return out


def propagate(L, A0, times, phi, beta):
    """Exact A(t) at the times t under constant L, from A(0) = A0 (propagateLinear)."""
    return mat(propagateLinear(*operator(L, phi, beta), vec(A0), times))


def propagateXi(L, A0, xi0, times, phi, beta, gammaXi, width=0.0, quadratic=False):
    """Regularised model: exact (A(t), xi(t)) under constant L from (A0, xi0)."""
    x = propagateLinear(*operatorXi(L, phi, beta, gammaXi, width, quadratic), np.append(vec(A0), xi0),
                        times)
    return mat(x[:, :6]), x[:, 6]


def integrateSmooth(Lfun, A0, times, phi, beta, method="Radau", rtol=1e-10, atol=1e-12):
    """A(t) for a smoothly varying L(t) with a stiff scipy integrator (Jacobian M(L(t)))."""
    def rhs(t, a):
        M, s = operator(Lfun(t), phi, beta)
        return M @ a + s

    def jac(t, a):
        return operator(Lfun(t), phi, beta)[0]

    times = np.asarray(times, dtype=float)
    kw = {"jac": jac} if method in ("Radau", "BDF", "LSODA") else {}
    sol = solve_ivp(rhs, (0.0, times[-1]), vec(A0), method=method, t_eval=times,
                    rtol=rtol, atol=atol, **kw)
    if not sol.success:
        raise RuntimeError(f"solve_ivp ({method}) failed: {sol.message}")
    return mat(sol.y.T)
