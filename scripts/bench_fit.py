#!/usr/bin/env python3
"""Benchmark of `shearthickening fit`: the residual paths and whole fits.

    .venv/bin/python scripts/bench_fit.py [repeats]

Residuals (median CPU time of one evaluation, variants interleaved):
* steady flow curve at 30 rates: the Pi-parametrised table with a spline
  (fit.steadyShear) against the root solve at each rate (protocols.steadyShearRoots);
* reversal transients, 3 rates x 16 strains: one pressure solve
  (protocols.reversals) against one reversal() per rate;
* wide-gap torque at 25 rotation rates: spatial.wideGapTorque against the
  profile inversion wideGapSteady (bisection per Omega; its time for one Omega x 25).
Fits (median over repeats; synthetic data with 1 % noise, the tests' truth):
flow curve (PiStar, xiJ1, xiJ2; 8 starts), flow curve + N1 + reversals (six
parameters; 4 starts), wide-gap torque (PiStar, xiJ1, xiJ2; 8 starts), the
stress-controlled DST flow curve of shearthickening.fitsynthetic (PiStar, xiJ1,
xiJ2; 8 starts; the model's rate at each imposed stress, fit.rateAtStress).
Writes output/bench_fit.csv.
"""
import csv
import sys
import time
from pathlib import Path

import numpy as np

import shearthickening as st
from shearthickening import fit, protocols, rheodata, spatial
from shearthickening import fitsynthetic as fs

OUT = Path(__file__).resolve().parents[1] / "output"
ETAS = 1e-3
TRUE = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=40.0, xiJ1=0.9, xiJ2=0.77, PiStar=50.0)
PAPER = dict(alpha=120.0, chi0=2.4, beta=50.0, xiJ1=0.88, xiJ2=0.78)   # starts of the fitted ones


def data(rng):
    p = st.Parameters(etaS=ETAS, **TRUE)
    rate = np.logspace(-1, 4.5, 30)
    obs, _ = fit.steadyShear(p, rate * ETAS / p.PiStar, ("eta_r", "N1_ratio"))
    eta = ETAS * (1 + obs["eta_r"][:, 0])
    N1 = obs["N1_ratio"][:, 0] * ETAS * rate * obs["eta_r"][:, 0] + 0.01 * eta * rate * rng.standard_normal(30)
    rr, s = np.array([20.0, 200.0, 2000.0]), np.linspace(0, 1.5, 16)
    rev = [ETAS * (1 + c["eta_r"]) * np.exp(0.01 * rng.standard_normal(16))
           for c in protocols.reversals(p, rr * ETAS / p.PiStar, [s] * 3)]
    Om = np.logspace(0, 4, 25)
    T = spatial.wideGapTorque(p, Om, 0.01, 0.02, 0.03) * np.exp(0.01 * rng.standard_normal(25))
    return (rheodata.FlowCurve("b", rate, eta * np.exp(0.01 * rng.standard_normal(30)), "rate"),
            rheodata.NormalStress("b", rate, N1, None), rheodata.Reversal("b", rr, [s] * 3, rev),
            rheodata.Torque("b", Om, T))


def timeInterleaved(fns, repeat):
    """Median CPU time of each function (this process's, so waiting for a core on a
    loaded machine does not count), the variants run in turn in every round."""
    ts = {k: [] for k in fns}
    for f in fns.values():
        f()
    for _ in range(repeat):
        for k, f in fns.items():
            t = time.process_time()
            f()
            ts[k].append(time.process_time() - t)
    return {k: float(np.median(v)) for k, v in ts.items()}


def main(repeat=5):
    OUT.mkdir(exist_ok=True)
    rng = np.random.default_rng(0)
    flow, normal, rev, torque = data(rng)
    p = st.Parameters(etaS=ETAS, **TRUE)
    g = flow.rate * ETAS / p.PiStar
    gr = rev.rate * ETAS / p.PiStar
    pr = spatial.params()
    res = timeInterleaved({
        "flow curve 30 rates, Pi table + spline (fit)": lambda: fit.steadyShear(p, g),
        "flow curve 30 rates, root solve per rate": lambda: protocols.steadyShearRoots(p, g),
        "reversals 3 x 16, one pressure solve (fit)": lambda: protocols.reversals(p, gr, rev.strain),
        "reversals 3 x 16, reversal() per rate": lambda: [protocols.reversal(p, a, strain=b)
                                                          for a, b in zip(gr, rev.strain)],
        "wide-gap torque 25 Omega, one integral (fit)": lambda: spatial.wideGapTorque(pr, np.logspace(-3, 0.5, 25),
                                                                                     1.0, 2.0),
        "wide-gap torque 1 Omega, wideGapSteady inversion": lambda: spatial.wideGapSteady(pr, 0.1, 1.0, 2.0),
    }, 3 * repeat)
    rows = [{"what": k, "seconds": v, "evaluations": 1} for k, v in res.items()]
    fits = {
        "fit: flow curve, 3 parameters, 8 starts":
            (fit.Data(flow=flow), ["PiStar", "xiJ1", "xiJ2"], 8),
        "fit: flow + N1 + reversals, 6 parameters, 4 starts":
            (fit.Data(flow=flow, normal=normal, reversal=rev),
             ["alpha", "chi0", "beta", "PiStar", "xiJ1", "xiJ2"], 4),
        "fit: wide-gap torque, 3 parameters, 8 starts":
            (fit.Data(torque=torque, R1=0.01, R2=0.02, height=0.03), ["PiStar", "xiJ1", "xiJ2"], 8),
        "fit: stress-controlled DST flow curve, 3 parameters, 8 starts":
            (fit.Data(flow=fs.dstFlowCurve(0.01, rng)), list(fs.DST_FREE), 8, fs.DST_ETAS, fs.DST_START),
    }
    nEval = {}

    def run(d, free, n, key, etaS=ETAS, start=None):
        start = start or dict(TRUE, PiStar=10.0, **{k: PAPER[k] for k in free if k in PAPER})
        r = fit.fit(d, etaS, free, start, nStarts=n)
        nEval[key] = r.nEval
    res = timeInterleaved({k: (lambda k=k, v=v: run(*v[:3], k, *v[3:])) for k, v in fits.items()}, repeat)
    rows += [{"what": k, "seconds": v, "evaluations": nEval[k]} for k, v in res.items()]
    with open(OUT / "bench_fit.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["what", "seconds", "evaluations"])
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        per = f"  ({r['evaluations']} residual evaluations, {1e3 * r['seconds'] / r['evaluations']:.2f} ms each)" \
            if r["evaluations"] > 1 else ""
        print(f"{r['what']:<55} {1e3 * r['seconds']:9.2f} ms{per}")
    print("wrote", OUT / "bench_fit.csv")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
