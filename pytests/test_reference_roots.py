"""Self-consistent pressure: Pi <= 0, root multiplicity, jamming, branch rule."""
import numpy as np
import pytest
from scipy.optimize import brentq
import shearthickening as st
from shearthickening import protocols
from shearthickening.pressure import solvePiReduced, JammingError


def bruteRoots(ul, bb, xi, p, n=200000):
    """Independent root count: a very fine scan of g over Pi in (0, u_hi) with brentq."""
    def g(u):
        f = np.exp(-1 / u) if u > 0 else 0.0
        chi = float(st.contactStiffness(xi, st.jammingPoint(f, p), p))
        return u - ul - bb * chi
    um0 = ul + bb * float(st.contactStiffness(xi, p.xiJ1, p))
    out = [um0] if um0 <= 0 else []
    u = np.geomspace(1e-3, 1e7, n)
    gv = np.array([g(x) for x in u])
    gv = np.where(np.isfinite(gv), gv, -np.inf)
    for k in np.nonzero(np.sign(gv[:-1]) * np.sign(gv[1:]) < 0)[0]:
        if np.isfinite(gv[k]) and np.isfinite(gv[k + 1]):
            out.append(brentq(g, u[k], u[k + 1], xtol=1e-14, rtol=1e-14))
    return sorted(out)


@pytest.mark.parametrize("phi,rate", [(0.56, 0.02), (0.57, 0.01), (0.572, 0.005), (0.6, 0.001)])
def test_roots_match_independent_scan(phi, rate):
    p = st.Parameters(phi=phi)
    xi = phi * st.xiSteadyShear(1, p.beta)
    L = np.zeros((3, 3)); L[0, 1] = 1
    A = st.steadyState(L, phi, p.beta)
    E = rate * 0.5 * (L + L.T)
    ul = -(p.alpha / 3) * np.sum(A * E)
    bb = xi * rate * 0.5 / 3
    roots, counts = solvePiReduced(ul, bb, xi, p)
    ref = bruteRoots(ul, bb, xi, p, n=20000)
    assert counts[0] == len(ref)
    assert np.allclose(roots[0, :counts[0]], ref, rtol=1e-10)


def test_multiplicity_below_and_above_frictional_jamming():
    rates = np.logspace(-3, 1, 60)
    below = protocols.flowCurve(st.Parameters(phi=0.56), rates)
    assert all(r["n_roots"] == 1 for r in below)
    s_curve = protocols.flowCurve(st.Parameters(phi=0.57), rates)  # xi < xiJ2: odd counts
    assert {r["n_roots"] for r in s_curve} == {1, 3}
    above = protocols.flowCurve(st.Parameters(phi=0.6), rates)  # xi > xiJ2: even counts
    assert {r["n_roots"] for r in above} == {0, 2}
    jammed = [r for r in above if r["jammed"]]
    assert jammed and all(np.isinf(r["eta_r"]) and r["branch"] == -1 for r in jammed)
    assert min(r["gammaDot_r"] for r in jammed) > max(r["gammaDot_r"] for r in above if not r["jammed"])


def test_lubrication_dominated_negative_pressure_after_reversal():
    p = st.Parameters()
    c = protocols.reversal(p, 0.01, strain=np.linspace(0, 0.01, 5))
    assert np.all(c["Pi"] < 0) and np.all(c["f"] == 0)
    assert np.all(np.isfinite(c["eta_r"]))


def test_transient_jamming_is_an_error_and_limit_policy_caps():
    p = st.Parameters(phi=0.6)
    with pytest.raises(JammingError, match="shear jammed at strain"):
        protocols.startup(p, 1.0)
    c = protocols.startup(p.with_(chiMax=1e5), 1.0)
    assert np.all(np.isfinite(c["eta_r"])) and c["chi"].max() == 1e5


def test_branch_rule_smallest_then_nearest():
    p = st.Parameters(phi=0.57)
    roots = np.array([[0.1, 1.0, 10.0], [0.12, 0.9, 11.0], [np.nan] * 3])
    counts = np.array([3, 3, 0])
    assert st.selectBranch(roots[:2], counts[:2], 1.0)[0] == 0.1
    assert st.selectBranch(roots[:2], counts[:2], 1.0, previous=np.array([9.0, 1.2])).tolist() == [10.0, 0.9]
    from shearthickening.pressure import followBranch
    assert followBranch(roots[:2], counts[:2], 1.0).tolist() == [0.1, 0.12]
