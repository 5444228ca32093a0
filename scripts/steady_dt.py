#!/usr/bin/env python3
"""Steady states against the time step (README: steady states and the time step).

    .venv/bin/python scripts/steady_dt.py [outdir]             steady torque at two steps
    .venv/bin/python scripts/steady_dt.py outdir transient   order of the reversal transient

Wide-gap wedge at Omega = 0.1 (thickened across the gap, nn advected
through the wedge faces: its Cartesian components turn with the flow) and
the full 2D annulus at Omega = 0.01 (advection in the plane), each at 50
and 200 steps per 1/Omega from the steady reference profile, run to
Omega t = 1; the steady torque against the inversion of the flow curve.
A Newtonian twin (Stokes) shows the mesh error alone.
"""
import sys
from pathlib import Path

from shearthickening import casecheck
from shearthickening.cases import runCase

ROOT = Path(__file__).resolve().parents[1]


def torque(out, *settings):
    case, sec, _ = runCase("wideGapCouette", out, *settings)
    c = casecheck.wideGap(case)
    return c, sec


def main(out):
    rows = []
    for label, base in (("wedge Omega 0.1, 20 cells", ["Omega=0.1", "t1=1", "n=20"]),
                        ("annulus Omega 0.01, 20 x 96", ["mesh=annulus", "Omega=0.01", "t1=1", "n=20"])):
        tq = {}
        for sp in (50, 200):
            c, sec = torque(out / f"{label.split()[0]}{sp}", *base, f"stepsPerUnit={sp}")
            tq[sp] = c["tau1"]
            print(f"{label}: {sp:4d} steps per 1/Omega: torque error {c['tau1'] / c['tau1Ref'] - 1:+.3e}, "
                  f"u_theta {c['errU']:.1e}, {sec:.1f} s", flush=True)
        print(f"{label}: torque(50)/torque(200) - 1 = {tq[50] / tq[200] - 1:+.2e}", flush=True)
        rows.append((label, tq))
    return rows




def transientOrder(out, steps=(200, 400, 800)):
    """Observed order in dt of the wide-gap wedge's torque after a reversal of the rotation
    (Omega = 0.1, reversed at Omega t = 0.5, to 0.8): max over the common times of the
    differences between successive step sizes."""
    import numpy as np
    series = {}
    for sp in steps:
        case, _, _ = runCase("wideGapCouette", out / f"rev{sp}", "Omega=0.1", "t1=0.5", "t2=0.3",
                                    "reversal=table", f"stepsPerUnit={sp}")
        series[sp] = casecheck.torqueSeries(case)
    t = series[steps[0]][0]
    t = t[t > 0.5 / 0.1 + 1e-9]  # after the reversal
    v = [np.interp(t, *series[sp]) for sp in steps]
    d = [np.max(np.abs(a - b)) for a, b in zip(v[:-1], v[1:])]
    for k, sp in enumerate(steps[:-1]):
        print(f"reversal torque: max |tau({sp}) - tau({steps[k + 1]})| = {d[k]:.3e}")
    print(f"observed order {np.log2(d[0] / d[1]):.2f}")
    return d


if __name__ == "__main__" and len(sys.argv) > 2 and sys.argv[2] == "transient":
    transientOrder(Path(sys.argv[1]))
elif __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "output" / "steady_dt"))
