#!/usr/bin/env python3
"""Steady states against the time step (README: steady states and the time step).

    .venv/bin/python scripts/steady_dt.py [outdir]             steady torque at two steps
    .venv/bin/python scripts/steady_dt.py outdir transient   order of the reversal transient
                                                             (published, then regularised)
    .venv/bin/python scripts/steady_dt.py outdir cavity      regularised cavity, lid force

Wide-gap wedge at Omega = 0.1 (thickened across the gap, nn advected
through the wedge faces: its Cartesian components turn with the flow) and
the full 2D annulus at Omega = 0.01 (advection in the plane), each at 50
and 200 steps per 1/Omega from the steady reference profile, run to
Omega t = 1; the steady torque against the inversion of the flow curve.
The published model, then the regularised one (gammaXi 0.005, ell 0.1:
xi's gradient term is balanced too), each split balanced (the default) and
plain.  The cavity: the regularised model where xi is advected across its
gradients too (lid speed 0.001, 20 x 20), the lid force at deltaT 5 and
1.25 (Newtonian twin 2.7e-6 apart: pimpleFoam's own share).
"""
import shutil
import sys
from pathlib import Path

from shearthickening import casecheck
from shearthickening.cases import runCase
from studies import CASES
from shearthickening.foamcase import addCoeff, readSeries, run, setEntries

ROOT = Path(__file__).resolve().parents[1]
WEDGE = ("wedge Omega 0.1, 20 cells", ["Omega=0.1", "t1=1", "n=20"])
ANNULUS = ("annulus Omega 0.01, 20 x 96", ["mesh=annulus", "Omega=0.01", "t1=1", "n=20"])
REGULARISED = ["regularisation=xiRelaxation", "gammaXi=0.005", "ell=0.1"]


def splitEdit(split):
    return lambda case: addCoeff(case / "constant" / "turbulenceProperties", f"numerics {{ split {split}; }}")


def steadyPair(out, label, base, split="balanced", steps=(50, 200)):
    """Torque at two step sizes: {steps: tau1}, the last case's check."""
    tq, c = {}, None
    for sp in steps:
        case, sec, _ = runCase("wideGapCouette", out / f"{label.split()[0]}{sp}{split}", *base,
                               f"stepsPerUnit={sp}", edit=splitEdit(split))
        c = casecheck.wideGap(case)
        tq[sp] = c["tau1"]
        print(f"{label}, {split}: {sp:4d} steps per 1/Omega: torque error {c['tau1'] / c['tau1Ref'] - 1:+.3e}, "
              f"u_theta {c['errU']:.1e}, {sec:.1f} s", flush=True)
    print(f"{label}, {split}: torque({steps[0]})/torque({steps[1]}) - 1 = {tq[steps[0]] / tq[steps[1]] - 1:+.2e}",
          flush=True)
    return tq, c


def main(out):
    rows = []
    for model, extra in (("published", []), ("regularised", REGULARISED)):
        for label, base in (WEDGE, ANNULUS):
            for split in ("balanced", "plain"):
                tq, _ = steadyPair(out / model, f"{label} {model}", base + extra, split)
                rows.append((label, model, split, tq))
    return rows


def cavityCase(dest, dt, endTime, split="balanced", lid=0.001, n=20, model="regularised"):
    """cases/cavity with the lid speed, mesh and step set; the regularised model
    (gammaXi 0.005, ell 0.05, xi upwinded as nn) or its Newtonian twin."""
    shutil.rmtree(dest, ignore_errors=True)
    shutil.copytree(CASES / "cavity", dest, ignore=shutil.ignore_patterns("postProcessing", "log.*"))
    setEntries(dest / "system" / "controlDict", {"deltaT": dt, "endTime": endTime,
                                                 "writeInterval": int(round(endTime / dt))})
    setEntries(dest / "system" / "blockMeshDict", {"n": n})
    setEntries(dest / "0.orig" / "U", {"boundaryField/lid/value": f"uniform ({lid} 0 0)"})
    if model == "Stokes":
        setEntries(dest / "constant" / "turbulenceProperties", {"laminar/laminarModel": "Stokes"})
        return dest
    setEntries(dest / "system" / "fvSchemes", {"divSchemes/div(phi,xi)": "Gauss upwind"})
    for line in ("regularisation xiRelaxation;", "gammaXi 0.005;", "ell 0.05;", f"numerics {{ split {split}; }}",
                 "illPosed off;"):
        addCoeff(dest / "constant" / "turbulenceProperties", line)
    return dest


def lidForce(case):
    return readSeries(case, "lidForce", "force.dat")[:, :2]


def cavity(out, dts=(5.0, 1.25), t0=8000.0, t1=10000.0):
    """Regularised cavity: marched at dts[0] to t0 (near its steady state: the structure
    on the closed streamlines relaxes over strains of a few), then continued to t1 at each
    step; the lid force at t1 and its drift over the last quarter.  Then the Newtonian twin
    from rest at the same steps (t1 = 200: steady)."""
    res = {}
    for split in ("balanced", "plain"):
        start = cavityCase(out / f"start{split}", dts[0], t0, split)
        run("./Allrun > log.Allrun 2>&1", start)
        for dt in dts:
            c = out / f"{split}{dt}"
            shutil.rmtree(c, ignore_errors=True)
            shutil.copytree(start, c, ignore=shutil.ignore_patterns("postProcessing", "log.*"))
            setEntries(c / "system" / "controlDict", {"deltaT": dt, "endTime": t1,
                                                      "writeInterval": int(round((t1 - t0) / dt))})
            run("pimpleFoam > log.pimpleFoam 2>&1", c)
            f = lidForce(c)
            q = f[f[:, 0] > t1 - (t1 - t0) / 4]
            res[split, dt] = f[-1, 1]
            print(f"cavity regularised, {split}, deltaT {dt}: lid force {f[-1, 1]:.10e}, "
                  f"drift over the last quarter {q[-1, 1] / q[0, 1] - 1:+.1e}", flush=True)
        print(f"cavity regularised, {split}: F({dts[0]})/F({dts[1]}) - 1 = "
              f"{res[split, dts[0]] / res[split, dts[1]] - 1:+.2e}", flush=True)
    for dt in dts:
        c = cavityCase(out / f"Stokes{dt}", dt, 200.0, model="Stokes")
        run("./Allrun > log.Allrun 2>&1", c)
        res["Stokes", dt] = lidForce(c)[-1, 1]
    print(f"cavity Newtonian: F({dts[0]})/F({dts[1]}) - 1 = {res['Stokes', dts[0]] / res['Stokes', dts[1]] - 1:+.2e}")
    return res


def transientOrder(out, steps=(200, 400, 800), extra=(), skips=(0.0, 0.02)):
    """Observed order in dt of the wide-gap wedge's torque after a reversal of the rotation
    (Omega = 0.1, reversed at Omega t = 0.5, to 0.8): max over the common times of the
    differences between successive step sizes, over all times after the reversal and over
    those beyond Omega t = 0.5 + skip (the first steps after the wall's jump carry the
    momentum-diffusion modes it excites, which converge more slowly; README)."""
    import numpy as np
    series = {}
    for sp in steps:
        case, _, _ = runCase("wideGapCouette", out / f"rev{sp}", "Omega=0.1", "t1=0.5", "t2=0.3",
                             "reversal=table", f"stepsPerUnit={sp}", *extra)
        series[sp] = casecheck.torqueSeries(case)
    t0 = series[steps[0]][0]
    for skip in skips:
        t = t0[t0 > (0.5 + skip) / 0.1 + 1e-9]
        v = [np.interp(t, *series[sp]) for sp in steps]
        d = [np.max(np.abs(a - b)) for a, b in zip(v[:-1], v[1:])]
        for k, sp in enumerate(steps[:-1]):
            print(f"reversal torque beyond Omega t = 0.5 + {skip}: max |tau({sp}) - tau({steps[k + 1]})| "
                  f"= {d[k]:.3e}")
        print(f"observed order {np.log2(d[0] / d[1]):.2f}")
    return d


if __name__ == "__main__" and len(sys.argv) > 2 and sys.argv[2] == "transient":
    transientOrder(Path(sys.argv[1]))
    print("regularised (gammaXi 0.005, ell 0.1):")
    transientOrder(Path(sys.argv[1]) / "regularised", extra=REGULARISED)
elif __name__ == "__main__" and len(sys.argv) > 2 and sys.argv[2] == "cavity":
    cavity(Path(sys.argv[1]))
elif __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "output" / "steady_dt"))
