"""Microstructure: steady states, exact transients, frame invariance, the paper's numbers."""
import numpy as np
import pytest
import shearthickening as st
from shearthickening import flows, protocols
from shearthickening.tensors import vec

SHEAR = flows.shear().Lhat


def test_paper_jamming_points_beta50():
    # MODEL.md / paper: phiJ = 0.65, 0.57 give xiJ about 0.885, 0.776 for beta = 50
    assert 0.65 * st.xiSteadyShear(1.0, 50) == pytest.approx(0.885, abs=5e-4)
    assert 0.57 * st.xiSteadyShear(1.0, 50) == pytest.approx(0.776, abs=5e-4)
    p = st.Parameters(phiJ1=0.65, phiJ2=0.57)
    assert p.xiJ1 == pytest.approx(0.8845, abs=1e-4) and p.xiJ2 == pytest.approx(0.7757, abs=1e-4)


def test_steady_state_rate_independent_and_linear_in_phi():
    A1 = st.steadyState(0.01 * SHEAR, 0.5, 50)
    A2 = st.steadyState(100.0 * SHEAR, 0.5, 50)
    assert np.allclose(A1, A2, rtol=1e-12, atol=1e-15)
    A3 = st.steadyState(SHEAR, 0.3, 50)
    assert np.allclose(A3, A1 * 0.3 / 0.5, rtol=1e-12, atol=1e-15)
    # the steady state is a zero of the right-hand side
    M, s = st.operator(SHEAR, 0.5, 50)
    assert np.allclose(M @ vec(A1) + s, 0, atol=1e-14)


def test_steady_state_is_positive_definite_and_symmetric():
    for fl in (flows.shear(), flows.planar(), flows.uniaxial()):
        A = st.steadyState(fl.Lhat, 0.56, 50)
        assert np.array_equal(A, A.T) and np.linalg.eigvalsh(A).min() > 0


def test_exact_transient_matches_stiff_integrator():
    """The matrix exponential against Radau at rtol 1e-12: agreement to ~1e-10 relative."""
    A0 = st.steadyState(-SHEAR, 0.56, 50)
    g = np.linspace(0, 3, 61)
    exact = st.propagate(SHEAR, A0, g, 0.56, 50)
    ref = st.integrateSmooth(lambda t: SHEAR, A0, g, 0.56, 50, rtol=1e-12, atol=1e-14)
    assert np.max(np.abs(exact - ref)) / np.abs(A0).max() < 1e-9


def test_long_time_transient_reaches_direct_steady_state():
    A = st.propagate(SHEAR, np.zeros((3, 3)), [40.0], 0.56, 50)[0]  # strain 40 >> 1/beta
    assert np.allclose(A, st.steadyState(SHEAR, 0.56, 50), rtol=1e-12, atol=1e-14)


def test_normal_stress_ratios_undefined_without_shear_stress():
    # a start-up from nn = 0 has no stress at strain 0: N1/Sigma_xy is 0/0 there, reported as NaN with
    # no floating-point warning (the division used to warn); from the first strain on they are finite
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = protocols.startup(st.Parameters(), 1.0, strain=np.array([0.0, 0.5, 5.0]), A0=np.zeros((3, 3)))
    assert r["eta_r"][0] == 0 and np.isnan(r["N1_ratio"][0]) and np.isnan(r["N2_ratio"][0])
    assert np.all(np.isfinite(r["N1_ratio"][1:])) and np.all(np.isfinite(r["N2_ratio"][1:])) and r["eta_r"][1] > 0


def test_pure_rotation_leaves_isotropic_state_and_has_no_steady_state():
    W = np.array([[0, 1.0, 0], [-1.0, 0, 0], [0, 0, 0]])
    A0 = 0.2 * np.eye(3)
    assert np.allclose(st.propagate(W, A0, [1.0, 5.0], 0.56, 50), A0, atol=1e-14)
    with pytest.raises(ValueError, match="no attracting steady"):
        st.steadyState(W, 0.56, 50)


@pytest.mark.parametrize("axis,deg", [((0, 0, 1), 30.0), ((1, 1, 0), 73.0)])
def test_frame_invariance(axis, deg):
    p = st.Parameters()
    base = flows.shear()
    rot = flows.rotated(base, axis, np.radians(deg))
    R = rot.R
    c0 = protocols.startup(p, 0.1, base, strain=np.linspace(0, 2, 21))
    c1 = protocols.startup(p, 0.1, rot, strain=np.linspace(0, 2, 21), A0=protocols.isotropicState(p))
    A0, A1 = (np.stack([[c[f"nn_{a}{b}" if f"nn_{a}{b}" in c else f"nn_{b}{a}"] for b in "xyz"] for a in "xyz"]).transpose(2, 0, 1)
              for c in (c0, c1))
    assert np.allclose(R @ A0 @ R.T, A1, atol=1e-13)
    for key in ("eta_r", "xi", "Pi", "N1_ratio", "N2_ratio", "A_xy_over_trA"):
        assert np.allclose(c0[key], c1[key], rtol=1e-10, atol=1e-12), key


def test_shear_in_other_planes_is_a_relabelling():
    p = st.Parameters()
    a = protocols.startup(p, 0.1, flows.shear("xy"), strain=np.linspace(0, 1, 11))
    b = protocols.startup(p, 0.1, flows.shear("zx"), strain=np.linspace(0, 1, 11))
    assert np.allclose(a["eta_r"], b["eta_r"], rtol=1e-12)
    assert np.allclose(a["nn_xy"], b["nn_xz"], atol=1e-14)  # (flow x, grad y) -> (flow z, grad x)


def test_reversal_drops_then_recovers_and_microstructure_is_rate_independent():
    p = st.Parameters()
    g = np.linspace(0, 8, 161)  # slowest structural mode decays as exp(-3.1 strain)
    curves = {r: protocols.reversal(p, r, strain=g) for r in (0.01, 1.0)}
    for r, c in curves.items():
        steady = protocols.flowCurve(p, [r])[0]["eta_r"]
        assert c["eta_r"][0] < 0.5 * steady          # discontinuous drop on reversal
        assert c["eta_r"][-1] == pytest.approx(steady, rel=1e-6)  # recovered after strain 8
    assert np.allclose(curves[0.01]["xi"], curves[1.0]["xi"], rtol=1e-13)


def test_history_matches_single_protocols_and_no_flow_segment():
    p = st.Parameters()
    rate = 0.1
    segs = [(10.0, -rate * SHEAR), (5.0, np.zeros((3, 3))), (10.0, rate * SHEAR)]
    h = protocols.history(p, segs, protocols.isotropicState(p), nOut=20)
    for key in ("eta_r", "Pi", "nn_xy", "Sigma_xy"):
        assert np.all(np.isfinite(h[key]))
    rest = (h["time"] > 10) & (h["time"] <= 15)
    assert np.all(h["Sigma_xy"][rest] == 0) and np.all(h["eta_r"][rest] == 0)
    assert np.allclose(h["nn_xy"][rest], h["nn_xy"][20], rtol=1e-13)  # A frozen at rest
    # last segment: forward shear from the frozen state, as an explicit transient
    last = h["time"] > 15
    A_rest = st.steadyState(-SHEAR, p.phi, p.beta)  # not reached: strain 1 only
    ref = protocols.transient(p, rate, flows.shear(), np.array(
        [[h["nn_xx"][40], h["nn_xy"][40], h["nn_xz"][40]], [h["nn_xy"][40], h["nn_yy"][40], h["nn_yz"][40]],
         [h["nn_xz"][40], h["nn_yz"][40], h["nn_zz"][40]]]), rate * (h["time"][last] - 15))
    assert np.allclose(ref["eta_r"], h["eta_r"][last], rtol=1e-10)
    assert not np.allclose(A_rest[0, 1], h["nn_xy"][40])


def test_own_expm_matches_scipy():
    from scipy.linalg import expm as scipyExpm
    from shearthickening.microstructure import expm
    rng = np.random.default_rng(3)
    for scale in (1e-6, 0.1, 3.0, 40.0):
        G = rng.normal(size=(7, 7)) * scale
        ref = scipyExpm(G)
        # scaling and squaring loses about k bits for 2^k squarings: allow 1e-12 relative
        assert np.abs(expm(G) - ref).max() <= 1e-12 * np.abs(ref).max()
