"""Tangent stiffness and well-posedness (shearthickening.tangent)."""
import numpy as np
import pytest
import shearthickening as st
from shearthickening import protocols
from shearthickening.tangent import (modeStiffness, minModeStiffness, minMode2D, minMode3D, growthRates3D,
                                    growthRates, maxGrowth2D)

P = st.Parameters()
SH = st.flows.shear().Lhat
A = st.steadyState(SH, P.phi, P.beta)


@pytest.mark.parametrize("gr", [0.001, 0.02, 0.1, 1.0])
def test_shear_mode_is_the_flow_curve_slope(gr):
    """The steady microstructure does not depend on the rate, so the fixed-A tangent along the
    flow is the slope of the steady flow curve d[gammaDot (1 + eta_r)]/d gammaDot."""
    E = gr * 0.5 * (SH + SH.T)
    q = modeStiffness(A, E, P, [1, 0, 0], [0, 1, 0])  # u along x, k along y: dE = simple shear
    h = 1e-5 * gr
    s = [g * (1 + protocols.flowCurve(P, [g])[0]["eta_r"]) for g in (gr - h, gr + h)]
    # dE = sym(e_x e_y) is the strain rate of a unit shear rate, so dE:dSigma = dSigma_xy/dgammaDot
    assert q == pytest.approx((s[1] - s[0]) / (2 * h), rel=1e-5)


def test_two_dimensional_modes_lose_ellipticity_when_thickened():
    low, high = (gr * 0.5 * (SH + SH.T) for gr in (0.001, 1.0))
    assert minModeStiffness(A, low, P, 2)[0] > 0
    q, u, k = minModeStiffness(A, high, P, 2)
    assert q < -100  # solvent included: negative, so a 2D shear flow is ill-posed at gammaDot_r = 1
    assert abs(u @ k) < 1e-12


def _E(gr):
    return gr * 0.5 * (SH + SH.T)


@pytest.mark.parametrize("gr", [0.001, 0.03, 1.0])
def test_exact_2d_minimum_matches_sampling(gr):
    """minMode2D minimises the in-plane quadratic form exactly; sampling every 0.25 degree can
    only miss by the curvature times (0.125 deg)^2, far below the 1e-4 relative tolerance."""
    q, th = minMode2D(A, _E(gr), P)
    qs = minModeStiffness(A, _E(gr), P, 2, n=720)[0]
    assert q <= qs + 1e-6 * abs(qs)
    assert q == pytest.approx(qs, rel=1e-4, abs=1e-3)
    k = np.array([np.cos(th), np.sin(th), 0.0])
    assert modeStiffness(A, _E(gr), P, [-k[1], k[0], 0], k) == pytest.approx(q, rel=1e-5)


def test_worst_2d_mode_is_not_at_45_degrees():
    """Thickened: the pure 45-degree mode is positive while the worst (about 24 deg) is negative."""
    q, th = minMode2D(A, _E(1.0), P)
    c = np.cos(np.pi / 4)
    q45 = modeStiffness(A, _E(1.0), P, [-c, c, 0], [c, c, 0])
    assert q < -300 and q45 > 300
    assert 20 < np.degrees(th) < 30


@pytest.mark.parametrize("gr", [0.001, 1.0])
def test_3d_branches_are_the_one_sided_derivatives(gr):
    """The branch tangent's quadratic form at the worst mode equals the one-sided difference in
    the direction that compresses the vorticity axis (second order in h = 1e-6: 1e-5 relative);
    the central difference is the average of the two branches, which no mode follows."""
    q, u, k = minMode3D(A, _E(gr), P, branch=-1)
    dE = 0.5 * (np.outer(u, k) + np.outer(k, u))
    side = -1 if dE[2, 2] > 0 else 1  # the side on which the zz strain rate is negative
    assert modeStiffness(A, _E(gr), P, u, k, side=side) == pytest.approx(q, rel=1e-5)
    qOther = modeStiffness(A, _E(gr), P, u, k, side=-side)
    assert modeStiffness(A, _E(gr), P, u, k) == pytest.approx(0.5 * (q + qOther), rel=1e-4)
    assert q < -50  # negative already before thickening (gammaDot_r = 0.001)


@pytest.mark.parametrize("gr", [0.03, 0.1, 1.0])
def test_lagged_xi_is_well_posed_at_frozen_state(gr):
    """Regularised model at frozen (A, xi): every 2D and 3D mode (both branches) is positive
    where the published model has negative ones."""
    E = _E(gr)
    xi = float(st.jammingCoordinate(A, st.splitE(E)[0]))
    pr = P.with_(gammaXi=0.005)
    assert minMode2D(A, E, P)[0] < -100
    assert minMode2D(A, E, pr, xi)[0] > 50
    for b in (-1, 1):
        assert minMode3D(A, E, pr, xi, branch=b)[0] > 5


def test_growth_rates():
    """Linear growth about thickened shear (gammaDot_r = 0.1, 2D modes, Stokes flow):
    - regularised, nn frozen: the xi mode is s = r (G - 1 - (k ell)^2), r = gammaDot/gammaXi, so
      s/gammaDot + (k ell)^2/gammaXi does not depend on k ell (to round-off of the eigensolver);
    - regularised with nn dynamics: grows at k ell = 0.1, decays from k ell = 2 on;
    - published with inertia: s grows like k^2 (ill-posed), 4x per doubling of k."""
    L = 0.1 * SH
    pr = P.with_(gammaXi=0.005)
    ke = np.array([0.1, 1.0, 3.0])
    s = growthRates(A, L, pr, 0.47, ke, frozenA=True)[:, 0].real
    inv = s + ke ** 2 / 0.005
    assert np.ptp(inv) < 1e-9 * abs(inv[0])
    sd, _ = maxGrowth2D(A, L, pr, [0.1, 2.0, 5.0], nTheta=36)
    assert sd[0] > 100 and sd[1] < 0 and sd[2] < 0
    sp, _ = maxGrowth2D(A, L, P, [5.0, 10.0], reEll=1e-3, nTheta=36)
    assert sp[0] > 1e5 and sp[1] / sp[0] == pytest.approx(4.0, rel=1e-2)


def test_3d_growth_rates():
    """3D modes of regularised thickened shear (gammaXi 0.005, gammaDot_r 1, Stokes flow):
    - k in the shear plane reduces to the 2D analysis (the stretching branch: the vorticity
      axis is untouched), the same rate as growthRates to 1e-6;
    - the branch compressing the vorticity axis grows about 30 times faster (32/gammaXi:
      its mode stiffness is only +5.7) and is cut off only near k ell = 5.7, not 1.35;
    - a mode that does not strain the vorticity axis (k along z, u in the shear plane) decays
      at the nn relaxation rate on both branches."""
    pr = P.with_(gammaXi=0.005)
    th = np.radians(120.0)
    k2 = np.array([np.cos(th), np.sin(th), 0.0])
    s2 = growthRates(A, SH, pr, th, [0.0, 1.0])[:, 0].real
    s3 = growthRates3D(A, SH, pr, k2, [0.0, 1.0], branch=+1)
    assert s3 == pytest.approx(s2, rel=1e-6)
    kw = np.array([-0.5, 0.5, np.sqrt(0.5)])
    sc = growthRates3D(A, SH, pr, kw, [0.0, 5.0, 6.0, 10.0], branch=-1)
    assert sc[0] > 25 / 0.005 and sc[1] > 0 and sc[2] < 0 and sc[3] < 0
    for b in (-1, 1):
        assert growthRates3D(A, SH, pr, [0, 0, 1.0], [0.0], branch=b)[0] < 0


def test_stress_of_a_jammed_state_raises():
    """phi 0.58 at gammaDot_r 0.1 is shear jammed in steady shear: no finite Pi, so no stress and
    no tangent (not a NaN pressure with the frictionless stress, as before)."""
    import shearthickening as st
    from shearthickening.pressure import JammingError
    from shearthickening.tangent import stress
    p = st.Parameters(phi=0.58)
    L = 0.1 * st.flows.shear().Lhat
    A = st.steadyState(L, p.phi, p.beta)
    with pytest.raises(JammingError, match="shear jammed"):
        stress(A, 0.5 * (L + L.T), p)
