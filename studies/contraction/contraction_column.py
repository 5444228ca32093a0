#!/usr/bin/env python3
"""The contraction's developed channels as 1D columns: mesh convergence of the
flow rate against the exact value, uniform and graded towards the axis.

    contraction_column.py [--G 26] [--h 1] [--meshes 12 18 27 36 54 81] [--grading 1 4]
                          [--dt 0.1] [--end 2000]
                          [--wall-gradient quadratic] [--stencil compact] [--periodic]
    contraction_column.py --axis-of CASE

A column of n cells from the axis (symmetry plane) to the wall at y = h
(studies.contraction.contraction.columnCase: the tutorial's model, schemes and
solver settings, one cell along the flow) is driven by the pressure gradient
G (the contraction's upstream channel: h 1, G about 26 away from inlet and
contraction; downstream: h 0.5, G 280 to 400; --axis-of).  --grading: the
stretch of contraction.gradingRatio (wall cell over axis cell; the same
mapping on every mesh).  The ends are inlet and outlet at uniform fixed
pressures (the contraction tutorial's before it took fixedMean ones, which a
one-cell column cannot: both ends follow the same cell), which a fluid with
normal stresses meets only with a flow across the channel; --periodic: cyclic
ends with the drop G L as a jump of p instead.  Over the last 50 time units: mean Q and half its
range, the time from which Q stays within 1e-8 of its last value, the
largest |U_y| over the largest U_x and nn_yy of the cell at the axis; the error
against the reference (contraction.columnExact) and the observed order of
every three consecutive meshes.  --axis-of: the pressure gradient and f
along the axis row of cells of a contraction run (its latest time), every
sixth cell.  Writes
output/spatial/contraction/column_G<G>_h<h>_dt<dt>_end<end>[_numerics]_g<gradings>.csv.
"""
import argparse
import csv

import numpy as np

from studies.contraction.contraction import (columnCase, columnExact, runContraction, flowRate, settled, settledFrom,
                                         axisGradient)
from studies.planar import observedOrder
from studies import ROOT
from shearthickening.foamcase import latestTime, readField

OUT = ROOT / "output" / "spatial" / "contraction"
WINDOW = 50.0
SETTLED = 1e-8   # as the contraction study


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--G", type=float, default=26.0)
    ap.add_argument("--h", type=float, default=1.0)
    ap.add_argument("--meshes", nargs="+", type=int, default=[12, 18, 27, 36, 54, 81])
    ap.add_argument("--grading", nargs="+", type=float, default=[1.0])
    ap.add_argument("--dt", type=float, default=0.1)
    ap.add_argument("--end", type=float, default=2000.0)
    ap.add_argument("--wall-gradient", choices=["linear", "quadratic"], help="the model's wallGradient")
    ap.add_argument("--stencil", choices=["wide", "compact"], help="the model's stabilisationStencil")
    ap.add_argument("--periodic", action="store_true", help="cyclic ends, the drop a jump of p (no inlet and outlet)")
    ap.add_argument("--axis-of", metavar="CASE", help="print the axis pressure gradient and f of a contraction run")
    a = ap.parse_args()
    if a.axis_of:
        x, G, f = axisGradient(a.axis_of)
        print("| x | " + " | ".join(f"{v:.2f}" for v in x[::6]) + " |")
        print("|---" * (len(x[::6]) + 1) + "|")
        print("| -dp/dx | " + " | ".join(f"{v:.1f}" for v in G[::6]) + " |")
        print("| f | " + " | ".join(f"{v:.3f}" for v in f[::6]) + " |")
        return
    OUT.mkdir(parents=True, exist_ok=True)
    exact = columnExact(a.G, a.h)
    print(f"G {a.G:g}, h {a.h:g}: exact Q {exact:.8e}")
    rows = []
    numerics = {k: v for k, v in (("wallGradient", a.wall_gradient), ("stabilisationStencil", a.stencil)) if v}
    tag = "_".join([f"G{a.G:g}_h{a.h:g}_dt{a.dt:g}_end{a.end:g}", *numerics.values()] + ["periodic"] * a.periodic)
    for g in a.grading:
        for n in a.meshes:
            case = columnCase(OUT / f"column_{tag}_g{g:g}_n{n}", n=n, G=a.G, h=a.h, grading=g, periodic=a.periodic,
                              deltaT=a.dt, endTime=a.end, **numerics)
            rc, log, sec = runContraction(case)
            if rc != 0:   # e.g. a start-up that jams at too large a step: say so, go on with the next mesh
                print(f"n {n}, grading {g:g}: run failed (rc {rc}), {case}/log.pimpleFoam:\n{log[-600:]}", flush=True)
                rows.append(dict(G=a.G, h=a.h, grading=g, n=n, rc=rc, seconds=round(sec, 1), mean=np.nan,
                                 halfRange=np.nan, settledFrom=np.nan, error=np.nan, crossFlow=np.nan,
                                 nnyyAxis=np.nan))
                continue
            t, q = flowRate(case)
            mean, half, _ = settled(t, q, WINDOW)
            T = latestTime(case)
            U, nn = readField(case / T / "U"), readField(case / T / "nn")
            rows.append(dict(G=a.G, h=a.h, grading=g, n=n, rc=rc, seconds=round(sec, 1), mean=mean,
                             halfRange=half, settledFrom=settledFrom(t, q, SETTLED), error=mean / exact - 1,
                             # the flow across the channel, and nn_yy next to the axis (steady shear: 0.501)
                             crossFlow=float(np.abs(U[:, 1]).max() / U[:, 0].max()), nnyyAxis=float(nn[0, 3])))
            print(rows[-1], flush=True)
    with open(OUT / f"column_{tag}_g{'_'.join(f'{g:g}' for g in a.grading)}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"\n| grading | n | Q | half range / Q | settled to 1e-8 from t | error | observed order (this and the two coarser) |")
    print("|---|---|---|---|---|---|---|")
    for g in a.grading:
        rs = [r for r in rows if r["grading"] == g]
        for k, r in enumerate(rs):
            if r["rc"] != 0:
                print(f"| {g:g} | {r['n']} | run failed (rc {r['rc']}, above) | | | | |")
                continue
            p = observedOrder([x["mean"] for x in rs[k - 2:k + 1]], n=[x["n"] for x in rs[k - 2:k + 1]])[0] \
                if k >= 2 else np.nan
            print(f"| {g:g} | {r['n']} | {r['mean']:.7e} | {r['halfRange'] / r['mean']:.1e} | {r['settledFrom']:g} | {r['error']:+.2e} "
                  f"| {p:.2f} |")


if __name__ == "__main__":
    main()
