"""Stress-controlled fits on an S-shaped (DST) flow curve: the model's rate at an
imposed stress, and recovery within the reported uncertainties.

Data: shearthickening.fitsynthetic's DST set (phi 0.575, xiJ2 just above the
steady jamming coordinate; the rate rises, falls and rises again over the
imposed stresses), noisy measured rates. The full coverage study is
scripts/fit_coverage.py (40 seeds per noise level, figures in docs/fitting.md);
here a few seeds keep it short.
"""
import numpy as np
import pytest

import shearthickening as st
from shearthickening import fit, protocols, rheodata
from shearthickening import fitsynthetic as fs


def test_rate_at_stress_against_the_root_solve():
    # the table's rate at each imposed stress, put back into the root solve at that
    # rate: one of its roots has the imposed stress (the table's spline: 7e-9 measured)
    p = st.Parameters(etaS=fs.DST_ETAS, **fs.DST_TRUE)
    S = np.logspace(-4, 2, 80)   # reduced stresses, past both ends of the table's data range
    obs, n = fit.rateAtStress(p, S)
    assert np.all(n == 1)
    g = obs["gammaDot_r"][:, 0]
    assert np.any(np.diff(g) < 0)            # the S: rate falls with stress somewhere
    roots, m = protocols.steadyShearRoots(p, g)
    assert m.max() == 3                      # at those rates, three stresses
    err = np.nanmin(np.abs(g[:, None] * (1 + roots["eta_r"]) / S[:, None] - 1), axis=1)
    assert err.max() < 1e-7, err.max()


def test_rate_at_stress_jammed_model_has_no_root_above_its_jamming_stress():
    # xiJ2 below the steady xi (0.753): shear jammed at large stress, finite below
    p = st.Parameters(etaS=1.0, **dict(fs.DST_TRUE, xiJ2=0.74, PiStar=1.0))
    obs, n = fit.rateAtStress(p, np.array([1e-3, 1e4]))
    assert n.tolist() == [1, 0] and np.isnan(obs["gammaDot_r"][1, 0])


@pytest.mark.parametrize("level", [0.01, 0.05])
def test_stress_controlled_dst_fit_covers_the_truth(level):
    # 4 seeds x 3 parameters per level: all values within 3 sigma, at most one of
    # the 12 outside 2 sigma (the coverage target 90 %), mean z^2 in [0.35, 2.2] (a
    # mean of 12 squared normals has a standard deviation of 0.41: about -1.6 and
    # +3 of those; the 40-seed study gives the figure) and every fit under 5 CPU s
    z, sec, nev = fs.coverage(level, range(4), nStarts=3)
    assert np.all(np.abs(z) < 3), z
    assert np.sum(np.abs(z) > 2) <= 1, z
    assert 0.35 < np.mean(z ** 2) < 2.2, z
    assert sec.max() < 5.0, sec


def test_stress_control_residual_is_in_the_rate():
    # at the truth the residuals are the noise on the measured rate, exactly
    rng = np.random.default_rng(4)
    flow = fs.dstFlowCurve(0.01, rng)
    clean = fs.dstFlowCurve(0.0, rng)
    prob = fit.Problem(fit.Data(flow=flow), fs.DST_ETAS, fs.DST_TRUE, ["PiStar"])
    r = prob.residuals(prob.x0())
    assert np.max(np.abs(r - np.log(clean.rate / flow.rate))) < 1e-7
    # the same numbers read as rate-controlled (the old residual, the viscosity at
    # the noisy rate; the residual function does not need the rates sorted): on
    # the S's steep part the model is asked at the wrong place. Measured for this
    # draw: rms 0.011 against 0.69 (seeds 3 to 7: 0.04 to 1.0)
    asRate = rheodata.FlowCurve("r", flow.rate, flow.viscosity, "rate")
    rr = fit.Problem(fit.Data(flow=asRate), fs.DST_ETAS, fs.DST_TRUE, ["PiStar"]).residuals(prob.x0())
    assert np.sqrt(np.mean(r ** 2)) < 0.015 and np.sqrt(np.mean(rr ** 2)) > 0.3
