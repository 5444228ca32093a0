#!/usr/bin/env python3
"""The other wall-bounded tutorials with both wall gradients (wallGradient
linear, the library's default, and quadratic; the pipe: pipe_check.py study).

    wallgradient_check.py [outdir]

couette  plane Couette, gammaDot_r 0.1, 10 cells, start-up and table reversal:
         wall stress against the homogeneous reference (the README's check)
channel  G = 1 and 10 on 10..80 cells: signed flow-rate error against the
         inversion and its order
wedge    wide gap, Omega 0.1, 50 steps per 1/Omega, 20..80 cells: signed
         error of the inner-wall torque against the inversion
"""
import sys
from pathlib import Path

import numpy as np

from shearthickening import casecheck
from shearthickening.cases import runCase
from studies import ROOT

GRADIENTS = ("linear", "quadratic")


def orders(e):
    return " ".join(f"{np.log2(a / b):.2f}" if a * b > 0 else "(sign change)" for a, b in zip(e[:-1], e[1:]))


def couette(out):
    gr = 0.1
    for wg in GRADIENTS:
        case, _, _ = runCase("couetteTransient", out / f"couette_{wg}", f"gr={gr}", "strain1=1", "strain2=1",
                             "n=10", f"wallGradient={wg}")
        c = casecheck.couette(case, gr, 1, 1)
        print(f"couette {wg:9s}: wall stress against the homogeneous reference: start-up {c['errStart']:.2e}, "
              f"first step after the reversal {c['errRevFirst']:.2e}, later {c['errRevLate']:.2e}", flush=True)


def channel(out):
    for G in (1.0, 10.0):
        for wg in GRADIENTS:
            e = []
            for n in (10, 20, 40, 80):
                case, _, _ = runCase("channel", out / f"channel_G{G:g}_{wg}_n{n}", f"G={G}", f"n={n}",
                                     f"wallGradient={wg}")
                c = casecheck.channel(case, G)
                e.append(c["Q"] / c["Qref"] - 1)
            print(f"channel G {G:g} {wg:9s}: signed errQ " + " ".join(f"{a:+.2e}" for a in e)
                  + ", orders " + orders(e), flush=True)


def wedge(out):
    for wg in GRADIENTS:
        e = []
        for n in (20, 40, 80):
            case, _, _ = runCase("wideGapCouette", out / f"wedge_{wg}_n{n}", "Omega=0.1", f"n={n}",
                                 "stepsPerUnit=50", f"wallGradient={wg}")
            c = casecheck.wideGap(case)
            e.append(c["tau1"] / c["tau1Ref"] - 1)
        print(f"wedge Omega 0.1 {wg:9s}: signed torque error " + " ".join(f"{a:+.2e}" for a in e)
              + " on 20, 40, 80 cells, orders " + orders(e), flush=True)


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "output" / "spatial" / "wallGradient")
    for f in (couette, channel, wedge):
        f(out)
