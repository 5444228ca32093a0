#!/usr/bin/env python3
"""The steady path (simpleFoam) against the inversion of the flow curve, by mesh refinement.

    .venv/bin/python studies/spatial/steady_richardson.py [cells ...] [channel|pipe|wedge ...]
                                        (default 40 80 160, all three)

On 20 cells the steady channel, pipe and wedge answers sit at the mesh's
error of the inversion (7e-4, 1.0e-4, 1.4e-3).  These flows are 1D, so the
steady path runs on a few refined meshes; from the three finest the observed
order p = log2((q1 - q2)/(q2 - q3)) and the Richardson value q3 + (q3 - q2)/(2^p - 1)
follow, and both the finest answer and the extrapolated one are compared with the inversion:
  channel  G = 10: flow rate (casecheck.channel)
  pipe     G = 10: mean velocity (cases/pipe, casecheck.pipe)
  wedge    Omega = 0.1: inner-wall stress from the torque (casecheck.wideGap),
           on the 2 and the 1 degree wedge: the wedge's flat faces add an error of
           the order of the angle squared, which the angle -> 0 row removes
           ((4 q(1 deg) - q(2 deg))/3 of the two Richardson values)
Each run iterates a number of times that grows with the mesh; the last change of its
quantity per iteration is printed (at most 1e-9 measured on 320 cells).
"""
import sys
import tempfile
from pathlib import Path

import numpy as np

from studies.spatial import steady_check  # noqa: E402
from shearthickening import casecheck  # noqa: E402
from shearthickening.cases import pipeCase  # noqa: E402
from shearthickening.foamcase import run  # noqa: E402

ITERATIONS = {"channel": 400, "pipe": 300, "wedge": 150}  # per 20 cells; scaled with the mesh


def steady(kind, dest, n, wedge=2.0):
    its = int(ITERATIONS[kind] * max(1, n / 20))
    if kind == "pipe":
        c = pipeCase(dest, G=10.0, n=n)
        run("cp -r 0.orig 0 && blockMesh > log.blockMesh 2>&1", c)
    elif kind == "channel":
        c = steady_check.prepare("channel", dest, "G=10", f"n={n}")
    else:
        c = steady_check.prepare("wideGapCouette", dest, "Omega=0.1", f"n={n}", f"wedge={wedge}")
    steady_check.toSimple(c, its)
    steady_check.solve(c)
    if kind == "pipe":
        r = casecheck.pipe(c, 10.0)
        return r["Ubar"], r["UbarRef"], r["drift"]
    if kind == "channel":
        r = casecheck.channel(c, 10.0)
        return r["Q"], r["Qref"], r["drift"]
    r = casecheck.wideGap(c)
    M = casecheck.readSeries(c, "torque", "moment.dat")
    return r["tau1"], r["tau1Ref"], abs(M[-1, 3] / M[-2, 3] - 1)


def main(cells, kinds=("channel", "pipe", "wedge")):
    print("| case | cells | error of the steady path | drift per iteration |")
    print("|---|---|---|---|")
    summary = []
    with tempfile.TemporaryDirectory() as tmp:
        exts = {}
        for kind, wedge in [(k, w) for k, w in (("channel", 2), ("pipe", 2), ("wedge", 2), ("wedge", 1))
                            if k in kinds]:
            name = f"{kind} {wedge:g} deg" if kind == "wedge" else kind
            q = []
            for n in cells:
                v, ref, drift = steady(kind, Path(tmp) / f"{kind}{wedge}_{n}", n, wedge)
                q.append(v)
                print(f"| {name} | {n} | {v / ref - 1:+.2e} | {drift:.0e} |", flush=True)
            q1, q2, q3 = q[-3:]
            p = np.log2((q1 - q2) / (q2 - q3))
            exts[wedge] = ext = q3 + (q3 - q2) / (2 ** p - 1)
            summary.append(f"| {name} | {p:.2f} | {q3 / ref - 1:+.2e} | {ext / ref - 1:+.2e} |")
        if "wedge" in kinds:
            summary.append(f"| wedge, angle -> 0 | 2 (assumed) | | {(4 * exts[1] - exts[2]) / 3 / ref - 1:+.2e} |")
    print(f"\n| case | observed order ({cells[-3]}/{cells[-2]}/{cells[-1]}) | finest mesh | Richardson |")
    print("|---|---|---|---|")
    print("\n".join(summary))


if __name__ == "__main__":
    kinds = [a for a in sys.argv[1:] if not a.isdigit()]
    main([int(a) for a in sys.argv[1:] if a.isdigit()] or [40, 80, 160], kinds or ("channel", "pipe", "wedge"))
