"""Per-data-set noise levels in the joint fit (weights), and the six-parameter
fit's correlated uncertainties against the scatter of repeated fits.

Data: shearthickening.fitsynthetic's six-parameter set (flow curve, N1,
reversals at three rates; test_fit.py's truth). The full study, 30 seeds per
case, is scripts/fit_covariance.py (figures in docs/fitting.md); here a few.
"""
import numpy as np
import pytest

from shearthickening import fit
from shearthickening import fitsynthetic as fs

MIXED = {"flow": 0.01, "normal": 0.02, "reversal": 0.05}
TRUE = np.array([fs.SIX_TRUE[k] for k in fs.SIX_FREE])


def test_noise_levels_divide_each_data_set():
    data = fs.sixData(MIXED, np.random.default_rng(1))
    plain = fit.Problem(data, fs.SIX_ETAS, fs.SIX_TRUE, ["PiStar"])
    r0 = plain.residuals(plain.x0())
    data.noise = dict(MIXED)
    weighted = fit.Problem(data, fs.SIX_ETAS, fs.SIX_TRUE, ["PiStar"])
    r1 = weighted.residuals(weighted.x0())
    level = np.concatenate([np.full(v[0].size, MIXED[weighted.kinds[k]]) for k, v in
                            weighted.parts(weighted.x0()).items()])
    assert np.array_equal(r1, r0 / level)
    # at the truth the weighted residuals are unit normal draws: rms near 1
    assert 0.8 < np.sqrt(np.mean(r1 ** 2)) < 1.2


def test_noise_level_errors():
    data = fs.sixData(0.01, np.random.default_rng(1))
    for noise, msg in (({"torque": 0.01}, "no torque data"), ({"flux": 0.01}, "data sets are"),
                       ({"flow": -1.0}, "must be a number > 0")):
        data.noise = noise
        with pytest.raises(fit.FitError, match=msg):
            fit.Problem(data, fs.SIX_ETAS, fs.SIX_TRUE, ["PiStar"])


@pytest.fixture(scope="module")
def mixedFits():
    # 3 draws of mixed noise (flow 1 %, N1 2 %, reversals 5 %), the levels stated
    return fs.repeatedSix(MIXED, range(300, 303), noise=MIXED)


def test_mixed_noise_with_levels_recovers_and_passes_chi2(mixedFits):
    v, C, sec = mixedFits
    z = (v - TRUE) / np.sqrt(np.diagonal(C, axis1=1, axis2=2))
    assert np.all(np.abs(z) < 3), z
    assert sec.max() < 15.0, sec


def test_six_parameter_covariance_against_the_scatter_of_repeated_fits(mixedFits):
    # along each eigenvector u_k of the mean reported covariance (eigenvalue w_k), the
    # fitted vectors' mean of (d . u_k)^2 / w_k is 1 if the covariance is right,
    # correlations included; for 3 fits it lies in [0.008, 5.4] with probability
    # 0.998 (chi^2 with 3 degrees of freedom, over 3). The correlations (up to 0.98)
    # make the thinnest w 1e-4 of the largest or less, so the check can fail: with
    # them dropped (the diagonal only) the variance predicted along u_0 is hundreds
    # of times the scatter. 30 fits per case: scripts/fit_covariance.py
    v, C, _ = mixedFits
    d = v - TRUE
    Cm = C.mean(axis=0)
    w, U = np.linalg.eigh(Cm)
    ratio = np.mean((d @ U) ** 2, axis=0) / w
    assert w[0] / w[-1] < 1e-3
    assert np.all((0.008 < ratio) & (ratio < 5.4)), ratio
    dropped = np.mean((d @ U[:, 0]) ** 2) / (U[:, 0] @ np.diag(np.diag(Cm)) @ U[:, 0])
    assert dropped < 0.008, dropped
