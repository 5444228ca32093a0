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
