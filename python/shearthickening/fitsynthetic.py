"""Synthetic rheometer data with known parameters, and the coverage of the fit's
uncertainties over noise draws (pytests/test_fit_dst.py; scripts/fit_coverage.py).

DST: a stress-controlled flow curve through discontinuous shear thickening.
At phi = 0.575, beta = 40 the steady jamming coordinate is 0.753; with xiJ2 =
0.76 just above it the curve is S-shaped without jamming: under the 30 imposed
stresses from 0.1 to 1000 Pa the rate rises from 2.3 to 414 1/s, falls back to
253 1/s and rises again (three stresses at each rate from 252 to 414 1/s), and
the viscosity rises 79-fold. The rheometer measures the rate: log-normal noise
on the rate (so on the viscosity stress/rate).
"""
import time

import numpy as np

from . import fit, rheodata
from .params import Parameters

DST_ETAS = 2e-3     # Pa s
DST_TRUE = dict(phi=0.575, alpha=90.0, chi0=3.0, beta=40.0, xiJ1=0.9, xiJ2=0.76, PiStar=30.0)
DST_STRESS = np.logspace(-1, 3, 30)                 # Pa
DST_FREE = ("PiStar", "xiJ1", "xiJ2")
DST_START = dict(DST_TRUE, PiStar=10.0, xiJ1=0.88, xiJ2=0.78)   # paper's jamming points, PiStar 3x off


def dstFlowCurve(level, rng, stress=DST_STRESS):
    """Measured (noisy) rates at the imposed stresses, as the reader returns them."""
    p = Parameters(etaS=DST_ETAS, **DST_TRUE)
    obs, counts = fit.rateAtStress(p, stress / p.PiStar)
    assert np.all(counts == 1)
    rate = obs["gammaDot_r"][:, 0] * p.PiStar / p.etaS
    rate = rate * np.exp(level * rng.standard_normal(rate.size))
    return rheodata.FlowCurve("synthetic DST", rate, stress / rate, "stress")


def coverage(level, seeds, nStarts=8):
    """Fit DST_FREE on one noise draw per seed: z-scores (fitted - true)/std per
    parameter and seed (seeds x parameters), CPU seconds and evaluations per fit."""
    z, sec, nev = [], [], []
    for seed in seeds:
        flow = dstFlowCurve(level, np.random.default_rng(seed))
        t = time.process_time()
        res = fit.fit(fit.Data(flow=flow), DST_ETAS, list(DST_FREE), DST_START, nStarts=nStarts, seed=seed)
        sec.append(time.process_time() - t)
        nev.append(res.nEval)
        z.append([(res.values[k] - DST_TRUE[k]) / res.std[k] for k in DST_FREE])
    return np.array(z), np.array(sec), np.array(nev)


# Six parameters: flow curve, N1 and reversals at three rates (pytests/test_fit.py's
# set): etaS 1e-3 Pa s, truth away from the paper's values, log-normal noise on the
# viscosities, N1 with noise `level` x the shear stress.
SIX_ETAS = 1e-3
SIX_TRUE = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=40.0, xiJ1=0.9, xiJ2=0.77, PiStar=50.0)
SIX_FREE = ("alpha", "chi0", "beta", "PiStar", "xiJ1", "xiJ2")
SIX_START = dict(SIX_TRUE, PiStar=10.0, alpha=120.0, chi0=2.4, beta=50.0, xiJ1=0.88, xiJ2=0.78)
SIX_RATES = np.logspace(-1, 4.5, 30)


def sixData(level, rng, noise=None):
    """fit.Data of the six-parameter set; noise: {data set: level} stated to the fit (weights)."""
    from . import protocols
    p = Parameters(etaS=SIX_ETAS, **SIX_TRUE)
    obs, _ = fit.steadyShear(p, SIX_RATES * SIX_ETAS / p.PiStar, ("eta_r", "N1_ratio"))
    eta_r, ratio = obs["eta_r"][:, 0], obs["N1_ratio"][:, 0]
    eta = SIX_ETAS * (1 + eta_r)
    lv = level if np.isscalar(level) else None
    lf, ln, lr = (lv, lv, lv) if lv is not None else (level["flow"], level["normal"], level["reversal"])
    N1 = ratio * SIX_ETAS * SIX_RATES * eta_r + ln * eta * SIX_RATES * rng.standard_normal(SIX_RATES.size)
    flow = rheodata.FlowCurve("synthetic", SIX_RATES, eta * np.exp(lf * rng.standard_normal(eta.size)), "rate")
    rr, strain = np.array([20.0, 200.0, 2000.0]), np.linspace(0.0, 1.5, 16)
    cols = protocols.reversals(p, rr * SIX_ETAS / p.PiStar, [strain] * 3)
    rev = rheodata.Reversal("synthetic", rr, [strain] * 3,
                            [SIX_ETAS * (1 + c["eta_r"]) * np.exp(lr * rng.standard_normal(strain.size)) for c in cols])
    return fit.Data(flow=flow, normal=rheodata.NormalStress("synthetic", SIX_RATES, N1, None), reversal=rev,
                    noise=dict(noise or {}))


def repeatedSix(level, seeds, nStarts=2, noise=None):
    """Six-parameter fits over noise draws: fitted values (seeds x 6), reported covariances
    (seeds x 6 x 6), CPU seconds per fit."""
    vals, covs, sec = [], [], []
    for seed in seeds:
        data = sixData(level, np.random.default_rng(seed), noise)
        t = time.process_time()
        res = fit.fit(data, SIX_ETAS, list(SIX_FREE), SIX_START, nStarts=nStarts, seed=seed)
        sec.append(time.process_time() - t)
        sd = np.array([res.std[k] for k in SIX_FREE])
        vals.append([res.values[k] for k in SIX_FREE])
        covs.append(res.corr * np.outer(sd, sd))
    return np.array(vals), np.array(covs), np.array(sec)
