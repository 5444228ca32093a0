"""Self-consistent particle pressure.

Pi enters its own definition through the friction fraction f(Pi), so each state
solves the scalar equation (dimensionless u = Pi/PiStar)

    g(u) = u - u_model(f(u)),  u_model(f) = ul + bb chi(xi, xiJ(f)),

with ul = -(etaS/3) alpha A:E / PiStar (lubrication) and bb = (etaS/3) xi |Ec| / PiStar.

Roots:
* Pi <= 0: f = 0, so the only candidate is u = u_model(0); it is a root when <= 0.
* Pi > 0: every root lies between the extremes of u_model. When chi stays
  finite up to f = 1 (xi < xiJ2, or chi capped by chiMax) g(0+) <= 0 <= g(u_hi):
  an odd number of roots. When xi >= xiJ2 chi diverges at the friction fraction
  fmax = (xiJ1 - xi)/(xiJ1 - xiJ2), i.e. at u_jam = -1/ln(fmax), where g -> -inf:
  an even number of roots, none meaning shear jamming.
All roots are found by scanning g on a log grid (plus points clustered at the
upper end) and bisecting every sign change to machine precision. Two roots
closer than one grid cell (a relative spacing of about 10 % in Pi) would be
missed; this only happens at the fold of an S-shaped flow curve.

Branch rule: with no history the smallest root (the state reached by raising
the stress from rest); in a transient the root nearest the previous one in
asinh(Pi/PiStar) (log-like for large |Pi|, linear through 0).
"""
import numpy as np
from .local import contactStiffness, jammingPoint
from .tensors import ddot

N_GRID = 160
_JAM_CLUSTER = 1.0 - 10.0 ** -np.arange(1, 16)
_U_FLOOR = 1.0 / 800.0  # exp(-800) underflows: f = 0 exactly below this u


class JammingError(RuntimeError):
    """No finite-stiffness root: the state is shear jammed (xi >= xiJ(f))."""


def _uModel(u, ul, bb, xi, p):
    with np.errstate(divide="ignore", over="ignore"):
        f = np.where(u > 0, np.exp(-1.0 / np.where(u > 0, u, 1.0)), 0.0)
    chi = contactStiffness(xi, jammingPoint(f, p), p)
    return ul + np.where(bb == 0, 0.0, bb * chi)


def solvePiReduced(ul, bb, xi, p):
    """All roots u = Pi/PiStar per state; returns (roots (N, K) ascending, NaN-padded; counts (N,))."""
    ul, bb, xi = (np.atleast_1d(np.asarray(x, float)) for x in np.broadcast_arrays(ul, bb, xi))
    N = ul.size
    chiLo = contactStiffness(xi, p.xiJ1, p)
    chiHi = contactStiffness(xi, p.xiJ2, p)
    with np.errstate(invalid="ignore"):
        um0 = ul + np.where(bb == 0, 0.0, bb * chiLo)
        um1 = ul + np.where(bb == 0, 0.0, bb * chiHi)
    nonPos = um0 <= 0
    # upper end: the largest u_model, or the jamming pressure where chi diverges
    bounded = np.isfinite(um1) | (bb < 0)
    span = p.xiJ1 - p.xiJ2
    fmax = np.clip((p.xiJ1 - xi) / span, 0.0, 1.0)
    with np.errstate(divide="ignore"):
        uJam = np.where(fmax > 0, -1.0 / np.log(np.where(fmax > 0, fmax, 0.5)), 0.0)
    # bounded: g(u) >= u - max(u_model) > 0 just past the top, so a small margin makes the end positive
    uHi = np.where(bounded, np.maximum(um0, um1) * (1 + 1e-9), uJam)
    uMin = np.where(bounded, np.minimum(um0, um1), um0)
    # likewise g(u) <= u - min(u_model) < 0 just below the bottom (when that bottom is positive)
    uLo = np.where(uMin > 0, uMin * (1 - 1e-9), _U_FLOOR)
    scan = (uHi > uLo) & (uHi > 0)

    roots = [[] for _ in range(N)]
    for i in np.nonzero(nonPos)[0]:
        roots[i].append(um0[i])
    idx = np.nonzero(scan)[0]
    if idx.size:
        lo, hi = np.log(uLo[idx]), np.log(uHi[idx])
        t = np.linspace(0.0, 1.0, N_GRID)
        s = lo[:, None] + (hi - lo)[:, None] * t
        s = np.concatenate([s, hi[:, None] + np.log(_JAM_CLUSTER)[None, :]], axis=1)
        s = np.sort(np.maximum(s, lo[:, None]), axis=1)
        g = np.exp(s) - _uModel(np.exp(s), ul[idx, None], bb[idx, None], xi[idx, None], p)
        sg = np.sign(g)
        exact = sg == 0
        cross = sg[:, :-1] * sg[:, 1:] < 0
        r_i, c_i = np.nonzero(cross)
        a, b = s[r_i, c_i], s[r_i, c_i + 1]
        ga = g[r_i, c_i]
        st = idx[r_i]
        for _ in range(64):  # bisection in log u to machine precision
            m = 0.5 * (a + b)
            gm = np.exp(m) - _uModel(np.exp(m), ul[st], bb[st], xi[st], p)
            left = np.sign(gm) == np.sign(ga)
            a = np.where(left, m, a)
            ga = np.where(left, gm, ga)
            b = np.where(left, b, m)
        for k, u in zip(st, np.exp(0.5 * (a + b))):
            roots[k].append(u)
        for r, c in zip(*np.nonzero(exact)):
            roots[idx[r]].append(np.exp(s[r, c]))
    counts = np.array([len(r) for r in roots], dtype=int)
    K = max(1, counts.max(initial=0))
    out = np.full((N, K), np.nan)
    for i, r in enumerate(roots):
        if r:
            out[i, :len(r)] = np.sort(r)
    return out, counts


def solvePi(A, E, Ec, p):
    """All roots Pi of the self-consistent pressure for states (A, E, Ec); (roots, counts)."""
    nEc = np.sqrt(ddot(Ec, Ec))
    num = -ddot(A, Ec)
    xi = np.divide(num, nEc, out=np.zeros_like(num), where=nEc > 0)
    ul = -(p.etaS / 3.0) * p.alpha * ddot(A, E) / p.PiStar
    bb = (p.etaS / 3.0) * num / p.PiStar  # = xi |Ec|
    roots, counts = solvePiReduced(ul, bb, xi, p)
    return roots * p.PiStar, counts


def selectBranch(roots, counts, PiStar, previous=None):
    """Pick one root per state: smallest without history, else nearest to `previous`."""
    first = roots[:, 0]
    if previous is None:
        return first
    d = np.abs(np.arcsinh(roots / PiStar) - np.arcsinh(np.asarray(previous)[..., None] / PiStar))
    d = np.where(np.isnan(d), np.inf, d)
    pick = np.take_along_axis(roots, np.argmin(d, axis=1)[:, None], axis=1)[:, 0]
    return np.where(np.isfinite(np.asarray(previous, float)), pick, first)


def followBranch(roots, counts, PiStar, label=None):
    """Continuation along a sequence of states (a transient); raises JammingError on no root.

    label(k) names state k in the error message (e.g. its time)."""
    if (counts == 0).any():
        k = int(np.argmax(counts == 0))
        where = f" at {label(k)}" if label is not None else f" at state {k}"
        raise JammingError(
            f"shear jammed{where}: no particle pressure with finite contact stiffness chi "
            "(xi >= xiJ(f)); set chiMax to cap chi, or lower phi")
    if (counts == 1).all():
        return roots[:, 0].copy()
    Pi = np.empty(len(counts))
    prev = roots[0, 0]
    for k in range(len(counts)):
        r = roots[k, :counts[k]]
        prev = r[np.argmin(np.abs(np.arcsinh(r / PiStar) - np.arcsinh(prev / PiStar)))]
        Pi[k] = prev
    return Pi
