"""The flow-curve inversion behind the spatial answers (shearthickening.spatial)."""
import numpy as np
import pytest

from shearthickening import Parameters, spatial


@pytest.mark.parametrize("change", [dict(alpha=60.0), dict(beta=20.0), dict(chi0=3.0)])
def test_rate_from_stress_inverts_the_flow_curve_of_the_given_parameters(change):
    """rateFromStress(p, tau(g)) = g for the parameters p it is given, not only their phi.

    The inversion interpolates a 20001-point log table monotonically (PCHIP in log-log):
    its error is far below 1e-6 on this smooth curve, while each change of a coefficient
    moves the rate at fixed stress by more than 1 %, so a table built from the paper's
    values would fail by orders of magnitude. (p has etaS = PiStar = 1, so the rate is also the
    reduced rate; test_inversion_units.py checks other units.)"""
    p = Parameters(phi=0.56, xiJ1=0.88, xiJ2=0.78, **change)
    g = np.array([1e-3, 0.01, 0.03, 0.1, 1.0])
    tau = g * (1 + spatial.flowCurve(p, g))
    assert np.max(np.abs(spatial.rateFromStress(p, tau) / g - 1)) < 1e-6
    paper = Parameters(phi=0.56, xiJ1=0.88, xiJ2=0.78)
    assert np.max(np.abs(spatial.rateFromStress(paper, tau) / g - 1)) > 1e-2
