"""The strongly thickened box (gammaDot_r 1, regularisation xiRelaxation3D) against the linear theory
of its own modes (studies/threeD/growth.py, docs/threeD.md section 3a).

The wall-bounded eigenproblem and the unbounded estimate share one operator (growth._operator); its
Fourier form is checked against shearthickening.tangent, an independent implementation of the same
frozen-coefficient analysis. The CFD test runs the planar box and compares the growth rate of its
longest mode with the theory's.
"""
import numpy as np
import pytest
from shearthickening import tangent
from shearthickening.params import Parameters
from studies.threeD import growth as G


@pytest.fixture(scope="module")
def J():
    return G.jacobians()


def test_fourier_operator_is_tangents_2d_analysis(J):
    """Unbounded 2D modes: growth._operator with d/dy = i k_y against tangent.growthRates (Stokes,
    nn and xi evolving) at three directions and two k ell. Both difference the same stress, so
    they agree to the differencing error (relative 1e-6 steps): 1e-4."""
    b = G.T.baseState(Parameters(phi=0.56), G.T.CHOSEN, 1.0)
    ell = 0.02
    p = Parameters(gammaXi=0.005, ell=ell, threeD=True)
    for theta in (0.4, 1.0, 2.3):
        for kEll in (0.3, 1.0):
            k = kEll / ell
            mine = G.unboundedRate(J, k * np.cos(theta), k * np.sin(theta), ell)
            ref = tangent.growthRates(b["A"], b["L"], p, theta, [kEll])[0, 0].real
            assert mine == pytest.approx(ref, rel=1e-4, abs=1e-3), (theta, kEll)


def test_box_modes_grow_below_and_decay_above_the_marginal_ell(J):
    """The box's longest mode (k_x 2 pi) grows at about 170 gammaDot with ell 0.02 and every mode
    m 1 to 3 decays with ell 0.1 (marginal ell 0.083), although the unbounded estimate for that
    mode's (2 pi, pi) still grows there: the walls, not the cut-off k ell 1.35, set the box's
    margin. Spectral collocation: 32 and 48 points agree to 1e-5 relative."""
    s32, s48 = G.boxRates(J, 1, 0.02, N=32)[0].real, G.boxRates(J, 1, 0.02, N=48)[0].real
    assert s32 == pytest.approx(s48, rel=1e-5)
    assert 150 < s48 < 190
    assert all(G.boxRates(J, m, 0.1, N=32)[0].real < -2 for m in (1, 2, 3))
    assert G.unboundedRate(J, 2 * np.pi, np.pi, 0.1) > 50


@pytest.mark.foam
def test_box_grows_at_the_theorys_rate(tmp_path, J):
    """Planar box 24^2, ell 0.02, compact stabilisation stencil, strain step 1.25e-4 (about 8 s):
    mode m 1 grows at the theory's rate within 10 %. The measured errors at this mesh are -5 % at
    step 2.5e-4 and +2 % at 6.25e-5 (the partitioned coupling's error, first order in the step,
    and the mesh's); the default wide stencil on 24^2 gives 20 % less and the box's usual step
    0.02 a ninth, so the test tells the model's growth from those."""
    case = tmp_path / "box"
    assert G.ensureCase(case, 24, 0.02, 1.25e-4, stencil="compact") == 0
    r = G.measure(case, 24)
    assert r["nonlinear"]            # the run reached the end of the linear phase
    assert r["modes"][0] == pytest.approx(G.boxRates(J, 1, 0.02)[0].real, rel=0.10)
