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
upper end) and refining every sign change to machine precision (vectorised
Illinois iteration). Two roots closer than one grid cell (1/255 of the scanned
range in log Pi) would be missed; this only happens at the fold of an
S-shaped flow curve, where the two roots merge.

Branch rule: with no history the smallest root (the state reached by raising
the stress from rest); in a transient the root nearest the previous one in
asinh(Pi/PiStar) (log-like for large |Pi|, linear through 0).
"""
import numpy as np
from .local import contactStiffness, jammingPoint
from .tensors import ddot

N_GRID = 256
_T = np.linspace(0.0, 1.0, N_GRID)
_LOG_CLUSTER = np.log1p(-10.0 ** -np.arange(1, 16))  # points piling up at the upper end
_U_FLOOR = 1.0 / 800.0  # exp(-800) underflows: f = 0 exactly below this u


class JammingError(RuntimeError):
    """No finite-stiffness root: the state is shear jammed (xi >= xiJ(f))."""


def _g(s, ul, bb, xi, p):
    """g at u = exp(s) > 0 (the scan's variable is s = log u); inlined for speed."""
    u = np.exp(s)
    xiJ = p.xiJ1 - np.exp(-1.0 / u) * (p.xiJ1 - p.xiJ2)
    gap = 1.0 - xi / xiJ
    with np.errstate(divide="ignore"):
        chi = np.where(gap > 0, p.chi0 / (gap * gap), np.inf)
    if p.chiMax is not None:
        chi = np.minimum(chi, p.chiMax)
    return u - ul - np.where(bb == 0, 0.0, bb * chi)


def _illinois(a, b, ga, gb, args, p, maxIter=200):
    """Vectorised Illinois (modified regula falsi) on brackets [a, b] with ga, gb of opposite sign."""
    for _ in range(maxIter):
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.where(np.isfinite(ga) & np.isfinite(gb), b - gb * (b - a) / (gb - ga), 0.5 * (a + b))
        bad = ~((c > np.minimum(a, b)) & (c < np.maximum(a, b)))
        c = np.where(bad, 0.5 * (a + b), c)
        gc = _g(c, *args, p)
        same = np.sign(gc) == np.sign(gb)
        # the end that is kept twice in a row is halved (Illinois), which keeps convergence superlinear
        ga = np.where(same, ga * 0.5, gb)
        a = np.where(same, a, b)
        b, gb = c, gc
        if np.all((np.abs(b - a) <= 4e-16 * np.maximum(1.0, np.abs(b))) | (gc == 0)):
            break
    return b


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

    st_all, u_all = [np.nonzero(nonPos)[0]], [um0[nonPos]]
    idx = np.nonzero(scan)[0]
    if idx.size:
        lo, hi = np.log(uLo[idx]), np.log(uHi[idx])
        s = lo[:, None] + (hi - lo)[:, None] * _T[None, :]
        s = np.concatenate([s, hi[:, None] + _LOG_CLUSTER[None, :]], axis=1)
        s = np.sort(np.maximum(s, lo[:, None]), axis=1)
        args = (ul[idx, None], bb[idx, None], xi[idx, None])
        g = _g(s, *args, p)
        sg = np.sign(g)
        cross = sg[:, :-1] * sg[:, 1:] < 0
        r_i, c_i = np.nonzero(cross)
        st = idx[r_i]
        root = _illinois(s[r_i, c_i], s[r_i, c_i + 1], g[r_i, c_i], g[r_i, c_i + 1],
                         (ul[st], bb[st], xi[st]), p)
        r0, c0 = np.nonzero(sg == 0)  # a grid point that is a root exactly
        st_all += [st, idx[r0]]
        u_all += [np.exp(root), np.exp(s[r0, c0])]
    st_cat, u_cat = np.concatenate(st_all), np.concatenate(u_all)
    counts = np.bincount(st_cat, minlength=N)
    K = max(1, counts.max(initial=0))
    out = np.full((N, K), np.nan)
    order = np.lexsort((u_cat, st_cat))
    st_cat, u_cat = st_cat[order], u_cat[order]
    slot = np.arange(st_cat.size) - np.searchsorted(st_cat, st_cat)
    out[st_cat, slot] = u_cat
    return out, counts


def solvePi(A, E, Ec, p, xi=None):
    """All roots Pi of the self-consistent pressure for states (A, E, Ec); (roots, counts).

    xi: the jamming coordinate in chi; None is the published xi = -A:Ec/|Ec|, the
    regularised model passes its state. Pi = -tr(Sigma)/3 either way, so the
    trace term keeps -A:Ec = bb PiStar/(etaS/3)."""
    num = -ddot(A, Ec)
    if xi is None:
        nEc = np.sqrt(ddot(Ec, Ec))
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
