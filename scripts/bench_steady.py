#!/usr/bin/env python3
"""Time to a steady state: pimpleFoam marching against the steady path
(simpleFoam, steadyState ddt, nn at its local steady state each iteration).

    .venv/bin/python scripts/bench_steady.py [--repeats 3]

Cases (20 cells each, the same initial state for both paths):
  couette  plane Couette (couetteTransient, gammaDot_r 0.1), from rest with
           isotropic nn; marching at strain 0.05 per step to strain 20
  pipe     cases/pipe, G = 10, from rest with the steady nn of shear;
           marching at the tutorial's step to t = 0.04
  wedge    wide-gap wedge, Omega = 0.1, from the reference profile and
           the steady nn of shear; marching at 50 steps per 1/Omega to
           Omega t = 3
The quantity is the wall stress (Couette), the mean velocity (pipe), the
inner torque (wedge).  Its reference: the flow curve for Couette (exact on
any mesh); for pipe and wedge the discrete steady answer of the mesh (the
steady path's last iterate; the mesh error against the inversion, 1.0e-4
and 1.4e-3, is printed too).  Time to a tolerance: the solver's
ExecutionTime at the first step after which the relative error stays below
it.  Median of the repeats, interleaved (a shared machine).
"""
import argparse
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
from studies.spatial import steady_check  # noqa: E402
from shearthickening import spatial as ref  # noqa: E402
from shearthickening.cases import pipeCase  # noqa: E402
from shearthickening.foamcase import readSeries, run  # noqa: E402

TOLS = (1e-4, 1e-6)


def setUp(kind, dest, steady):
    if kind == "couette":
        c = steady_check.prepare("couetteTransient", dest, "gr=0.1", "n=20", "strain1=20", "stepsPerStrain=20")
        quantity = lambda: readSeries(c, "tauTop", "surfaceFieldValue.dat")[:, :2]  # noqa: E731
    elif kind == "pipe":
        c = pipeCase(dest, G=10.0, n=20)
        run("cp -r 0.orig 0 && blockMesh > log.blockMesh 2>&1", c)
        quantity = lambda: readSeries(c, "meanU", "volFieldValue.dat")[:, [0, 3]]  # noqa: E731
    else:
        c = steady_check.prepare("wideGapCouette", dest, "Omega=0.1", "n=20", "t1=3", "stepsPerUnit=50")
        quantity = lambda: readSeries(c, "torque", "moment.dat")[:, [0, 3]]  # noqa: E731
    if steady:
        steady_check.toSimple(c, 300)
    return c, quantity


def exact(kind):
    p = ref.params()
    if kind == "couette":
        return 0.1 * (1 + ref.flowCurve(p, [0.1])[0])
    return None


def timeTo(q, times, target, tol):
    err = np.abs(q / target - 1)
    bad = np.nonzero(err >= tol)[0]
    k = 0 if bad.size == 0 else bad[-1] + 1
    return (times[k], k + 1) if k < len(q) else (np.nan, np.nan)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(args.repeats):
            for kind in ("couette", "pipe", "wedge"):
                res = {}
                for steady in (False, True):
                    solver = "simpleFoam" if steady else "pimpleFoam"
                    c, quantity = setUp(kind, Path(tmp) / f"{kind}{rep}{solver}", steady)
                    steady_check.solve(c, solver)
                    res[steady] = (quantity()[:, 1], steady_check.executionTimes(c / f"log.{solver}"))
                target = exact(kind)
                if target is None:
                    target = res[True][0][-1]
                    diff = abs(res[False][0][-1] / target - 1)
                else:
                    diff = None
                for steady in (False, True):
                    q, t = res[steady]
                    q = np.abs(q[-len(t):])  # one row per step (function objects also write the start)
                    for tol in TOLS:
                        rows.setdefault((kind, steady, tol), []).append(timeTo(q, t, abs(target), tol))
                    rows.setdefault((kind, steady, "final"), []).append(abs(q[-1] / abs(target) - 1))
                rows.setdefault((kind, "diff"), []).append(diff)
    print("| case | path | time to 1e-4 | steps | time to 1e-6 | steps | final error |")
    print("|---|---|---|---|---|---|---|")
    for kind in ("couette", "pipe", "wedge"):
        for steady in (False, True):
            cells = []
            for tol in TOLS:
                v = np.array(rows[(kind, steady, tol)], float)
                cells += [f"{np.median(v[:, 0]):.3g} s", f"{int(np.median(v[:, 1])) if np.isfinite(v[:, 1]).all() else 'not reached'}"]
            fin = np.median(rows[(kind, steady, "final")])
            print(f"| {kind} | {'steady (simpleFoam)' if steady else 'marching (pimpleFoam)'} | "
                  + " | ".join(cells) + f" | {fin:.1e} |")
        d = rows[(kind, "diff")][0]
        if d is not None:
            print(f"|   | marching's end against the steady path's answer | {d:.1e} | | | | |")


if __name__ == "__main__":
    main()
