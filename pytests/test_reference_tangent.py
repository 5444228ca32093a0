"""Tangent stiffness and well-posedness (shearthickening.tangent)."""
import numpy as np
import pytest
import shearthickening as st
from shearthickening import protocols
from shearthickening.tangent import modeStiffness, minModeStiffness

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
