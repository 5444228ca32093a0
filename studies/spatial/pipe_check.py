#!/usr/bin/env python3
"""Pipe flow (cases/pipe) against the inversion of the flow curve.

    pipe_check.py [study] [quadratic|linear]
                               G = 5..30 on 10..80 radial cells, flow-rate
                               error and its order, |U_r|, xi on the axis;
                               the wall gradient of the tutorial (quadratic)
                               or OpenFOAM's one-sided one (linear)
    pipe_check.py transient    start-up and reversal: library and the 1D
                               reference (shearthickening.radial) on 3 meshes
    pipe_check.py grading      10 cells graded towards the wall (expansion
                               ratio 1 to 0.05): flow-rate error for G = 5..30,
                               and 10..80 cells at the ratio 0.25, with the
                               one-sided wall gradient (what grading was
                               tried against before wallGradient quadratic)

A copy of the tutorial gets its radial cell count, body force G, time step
and end time set in its dictionaries (shearthickening.cases.pipeCase), runs, and is compared with
u(r) = int_r^R gammaDot(G s/2) ds (shearthickening.casecheck.pipe).
"""
import sys
from pathlib import Path

import numpy as np

from shearthickening import spatial as ref
from shearthickening.casecheck import pipe as compare
from shearthickening.cases import pipeCase, runPipe
from studies import ROOT
from shearthickening.foamcase import readSeries
from shearthickening.radial import pipeTransient


def study(out=ROOT / "output" / "spatial" / "pipe", grading=1.0, wallGradient="quadratic"):
    out = Path(out) / wallGradient
    out.mkdir(parents=True, exist_ok=True)
    print(f"wallGradient {wallGradient}, grading {grading:g}")
    rows = []
    for G in (5.0, 10.0, 15.0, 20.0, 25.0, 30.0):
        for n in (10, 20, 40, 80):
            case = pipeCase(out / f"G{G:g}_n{n}", G=G, n=n, grading=grading, wallGradient=wallGradient)
            rc, log, sec = runPipe(case, check=False)
            if rc != 0:
                msg = [l for l in log.splitlines() if "jammed" in l or "FATAL" in l]
                print(f"G {G:4g} n {n:3d}: FAILED {msg[:2]}", flush=True)
                rows.append((G, n, np.nan, np.nan, np.nan, np.nan))
                continue
            c = compare(case, G)
            print(f"G {G:4g} n {n:3d}: errQ {c['errQ']:.2e}  profile {c['errU']:.2e}  |U_r|/Ubar {c['Ur']:.1e}"
                  f"  xi(axis) {c['xiAxis']:.4f}  drift {c['drift']:.1e}  {sec:.1f} s", flush=True)
            rows.append((G, n, c["Ubar"] / c["UbarRef"] - 1, c["errU"], c["Ur"], c["xiAxis"]))
    rows = np.array(rows)
    for G in np.unique(rows[:, 0]):
        e = rows[rows[:, 0] == G, 2]
        # orders where the signed error keeps its sign (where it changes, the
        # leading term's coefficient is near zero and the order says nothing)
        print(f"G {G:g}: signed errQ " + " ".join(f"{a:+.2e}" for a in e)
              + (" (all within 1e-3)" if np.all(np.abs(e) < 1e-3) else "") + ", observed orders "
              + " ".join(f"{np.log2(a / b):.2f}" if a * b > 0 else "(sign change)" for a, b in zip(e[:-1], e[1:])))
    np.savetxt(out / "pipe_study.csv", rows, delimiter=",", header="G,n,errQ_signed,errU,Ur_over_Ubar,xiAxis",
               comments="")




def gradingStudy(out=ROOT / "output" / "spatial" / "pipeGrading"):
    """Flow-rate error (signed) on 10 cells against the wall cell's share of the radius."""
    Gs = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
    print("grading " + " ".join(f"G {G:<8g}" for G in Gs))
    for g in (1.0, 0.5, 0.25, 0.15, 0.1, 0.05):
        errs = []
        for G in Gs:
            case = pipeCase(Path(out) / f"g{g:g}_G{G:g}", G=G, n=10, grading=g, wallGradient="linear")
            runPipe(case)
            c = compare(case, G)
            errs.append(c["Ubar"] / c["UbarRef"] - 1)
        print(f"{g:<7g} " + " ".join(f"{e:+.2e} " for e in errs), flush=True)
    study(Path(out) / "g0.25", grading=0.25, wallGradient="linear")


def transientStudy(out=ROOT / "output" / "spatial" / "pipeTransient", G=10.0):
    """Mean velocity / steady Ubar at a few times of the start-up (t1 = 0.01) and reversal
    (to 0.014): the 1D reference on 20, 40, 80 cells, the library on 10, 20, 40 cells at dt 4e-5, 1e-5."""
    p = ref.params()
    ts = np.array([0.002, 0.005, 0.01, 0.011, 0.012, 0.014])
    Us = ref.pipeSteady(p, G)["Ubar"]
    print("t      " + " ".join(f"{t:9.3f}" for t in ts))
    for n in (20, 40, 80):
        r = pipeTransient(p, [(0.01, G), (0.014, -G)], ts, n=n, rtol=1e-7, atol=1e-13)
        print(f"1D {n:3d}   " + " ".join(f"{u / Us:+.5f}" for u in r["Ubar"]), flush=True)
    for n in (10, 20, 40):
        for dt in (4e-5, 1e-5):
            c = pipeCase(Path(out) / f"n{n}_dt{dt:g}", G=G, n=n, deltaT=dt, t1=0.01, t2=0.014)
            runPipe(c)
            m = readSeries(c, "meanU", "volFieldValue.dat")
            print(f"FOAM {n:3d} dt {dt:g} " + " ".join(f"{u / Us:+.5f}" for u in np.interp(ts, m[:, 0], m[:, 3])),
                  flush=True)


if __name__ == "__main__":
    mode, args = (sys.argv[1] if len(sys.argv) > 1 else "study"), sys.argv[2:]
    if mode == "study":
        study(wallGradient=args[0] if args else "quadratic")
    else:
        {"transient": transientStudy, "grading": gradingStudy}[mode]()
