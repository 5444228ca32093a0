"""The 3D well-posedness study (studies/threeD/threed.py): the term-by-term tangent sums to the
whole one, and the sign results docs/threeD.md reports."""
import numpy as np
import pytest
import shearthickening as st
from shearthickening import tangent
from shearthickening.tensors import rotation

from studies.threeD import threed as T

P = st.Parameters(phi=0.56)
QUAD_SMOOTH = T.Variant(xi="quad", split="smooth", width=0.1)


@pytest.mark.parametrize("v", [T.PUBLISHED, QUAD_SMOOTH, T.Variant(xi="L1"), T.Variant(gammaXi=0.005)],
                         ids=lambda v: f"{v.split}-{v.xi}-{v.gammaXi}")
@pytest.mark.parametrize("rate", [0.001, 1.0])
def test_terms_sum_to_the_tangent(v, rate):
    """Analytic chain rule (terms) against central differences of the whole stress: the step is
    1e-6 |E| (1e-7 for the smooth split), so truncation is ~1e-12 and round-off ~1e-16/1e-7 of
    the stress; 1e-6 of the largest entry leaves room for both and fails on any missing term
    (the smallest term that matters, the solvent, is 2 against entries up to 1e4)."""
    b = T.baseState(P, v, rate)
    for br in ((-1, 1) if v.split == "kink" else (0,)):
        C = T.termTangents(b, P, v, br)
        Cf = T.tangentFD(b, P, v, br)
        assert np.abs(sum(C.values()) - Cf).max() <= 1e-6 * np.abs(Cf).max()


@pytest.mark.parametrize("br", [-1, 1])
def test_published_tangent_is_the_library_one(br):
    """The study's stress is the library's: the same finite differences of the same function."""
    b = T.baseState(P, T.PUBLISHED, 0.01)
    Cf = T.tangentFD(b, P, T.PUBLISHED, br)
    Ct = tangent.tangentMatrix(b["A"], b["E"], P, None, br)
    assert np.abs(Cf - Ct).max() <= 1e-9 * np.abs(Ct).max()


def test_mechanism_is_the_vorticity_part_of_dxi():
    """Published, gammaDot_r 0.001: Q_min on the compressing branch is -53 (the README's value,
    the minimiser converges to 1e-8), the dchi/dxi term through the vorticity part of dEc is the
    only negative term that matters, and without it Q_min is the stretching branch's +5.86."""
    b = T.baseState(P, T.PUBLISHED, 0.001)
    d = T.decomposition(b, P, T.PUBLISHED, -1)
    assert d["Q"] == pytest.approx(-53.0, abs=0.1)
    s = d["share"]
    assert s["xi_vorticity"] < -80
    assert sum(v for v in s.values() if v < 0) == pytest.approx(s["xi_vorticity"], rel=0.01)
    qPlus = T.minQ(T.tangentFD(b, P, T.PUBLISHED, 1))[0]
    assert d["knockout"]["xi_vorticity"] == pytest.approx(qPlus, rel=1e-3)
    assert qPlus > 5


@pytest.mark.parametrize("width", [0.01, 0.1])
def test_smooth_split_alone_halves_but_keeps_the_negative_branch(width):
    """A smooth ramp has slope 1/2 at the zero eigenvalue for every width: the xiV term is about
    half the one-sided one and Q_min stays negative (-12.1) whatever the width."""
    v = T.Variant(split="smooth", width=width)
    d = T.decomposition(T.baseState(P, v, 0.001), P, v, 0)
    assert d["Q"] == pytest.approx(-12.14, abs=0.1)


@pytest.mark.parametrize("rate", [0.001, 0.01])
def test_quadratic_xi_restores_ellipticity_below_thickening(rate):
    v = T.Variant(xi="quad")
    assert T.assess(P, v, rate, [0.0])["Q"] > 5


def test_chosen_candidate():
    """quad xi + smooth split 0.1 + lag xi: below thickening every 3D mode decays (largest rate
    -2.3 gammaDot, far from 0 against the direction grid's error); thickened (rate 1) the long
    waves grow (+210) and every mode with k ell >= 2 decays (-1.9)."""
    v = T.CHOSEN
    for rate in (0.001, 0.01):
        a = T.assess(P, v, rate, [0.0, 3.0])
        assert a["Q"] > 5 and np.all(a["s"] < -1.5)
    a = T.assess(P, v, 1.0, [0.0, 2.0])
    assert a["Q"] > 5 and a["s"][0] > 100 and a["s"][1] < -1


def test_flow_curve():
    """quad xi equals the published xi with one compressive eigenvalue, so simple shear is
    unchanged to round-off; the smooth split (width 0.1) moves eta_r by 3e-4 at most (measured)."""
    for rate in (0.001, 0.1):
        ref = T.etaR(P, T.PUBLISHED, rate)
        assert T.etaR(P, T.Variant(xi="quad"), rate) == pytest.approx(ref, rel=1e-12)
        assert T.etaR(P, T.CHOSEN, rate) == pytest.approx(ref, rel=1e-3)


def test_xi_definitions_agree_with_one_compressive_eigenvalue():
    """Any planar flow (eigenvalues -a, 0, b): L2, quad and L1 give the same xi."""
    rng = np.random.default_rng(1)
    A = st.steadyState(st.flows.shear().Lhat, 0.56, 50.0)
    for _ in range(5):
        R = rotation(rng.normal(size=3), rng.uniform(0, np.pi))
        Ec = R @ np.diag([-rng.uniform(0.1, 2), 0.0, 0.0]) @ R.T
        xs = [T.jamming(A, Ec, T.Variant(xi=x)) for x in ("L2", "quad", "L1")]
        assert np.ptp(xs) <= 1e-14 * abs(xs[0])


def test_bad_variant_is_named():
    with pytest.raises(ValueError, match="width"):
        T.Variant(split="smooth")
    with pytest.raises(ValueError, match="xi = 'L3'"):
        T.Variant(xi="L3")


def test_narrow_ramp_loses_ellipticity_off_the_kink():
    """The smooth g is not monotone (slope about -0.1 inside the ramp for lambda > 0), so with a
    thickened chi a narrow ramp gives Q < 0 in a nearly simple shear (vorticity eigenvalue
    0.03 gammaDot, rate 1): -0.17 at width 0.03, against +2.7 at the chosen 0.1 (the minimiser
    and the differences are good to 1e-6, far below either margin)."""
    p1 = st.Parameters(phi=0.56)
    q = {}
    for w in (0.03, 0.1):
        v = T.CHOSEN.with_(width=w)
        b = T.baseState(p1, v, 1.0, eps=0.03)
        q[w] = T.minQ(T.tangentFD(b, p1, v, 0))[0]
    assert q[0.03] < -0.1 and q[0.1] > 2


def test_stokes_growth_is_unbounded_where_q_changes_sign():
    """Published, rate 0.001, branch -: Q_min < 0 while other directions have Q > 0, so some
    direction has Q = 0, where the quasi-static momentum row vanishes and the growth rate has no
    bound; the refined search climbs towards it (1e16 found; bounded rates here are below 1e3).
    Without the xiV term the rate is bounded and negative (-2.5)."""
    b = T.baseState(P, T.PUBLISHED, 0.001)
    C = T.termTangents(b, P, T.PUBLISHED, -1)
    J = T.jacobians(b, P, T.PUBLISHED, -1, C=sum(C.values()))
    assert T.maxGrowth3D(J, T.PUBLISHED, [0.0])[0][0] > 1e6
    s = T.maxGrowth3D(dict(J, C=J["C"] - C["xi_vorticity"]), T.PUBLISHED, [0.0])[0][0]
    assert -3 < s < -2
