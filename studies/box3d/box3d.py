#!/usr/bin/env python3
"""The 3D plane-Couette box at gammaDot_r = 1 (cases/box3d): linear theory and runs.

    .venv/bin/python studies/box3d/box3d.py [--part theory|models|mesh|cost|all] [outdir]

theory: largest linear growth rate (shearthickening.tangent.growthRates3D, compressing
        branch, Stokes flow) over the Fourier modes the unit box carries,
        k = (2 pi mx, pi my, 2 pi mz), against ell (gammaXi 0.005): which ell makes it stable;
models: the published model and the regularised one at several ell, and with 2 or 4
        pressure correctors, on 10^3: where it stops, or how fast the noise decays;
mesh:   the tutorial's settings on 6^3, 10^3, 20^3 at strain 0.01 per step and on 10^3 at
        0.005 and 0.02: wall shear stress against the 1D plane Couette value;
cost:   scripts/bench_cost.py (gammaDot_r 0.01, 20^3) with the tutorial's 4 correctors, the
        published default against the tutorial's regularisation.
"""
import argparse
import itertools
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

import shearthickening as st
from studies.box3d import box
from studies import ROOT
from shearthickening.tangent import growthRates3D

ELLS = (0.0, 0.05, 0.25, 0.5, 0.75, 0.8, 0.9, 1.0, 1.5)


def boxModes(mMax=3):
    for mx, my, mz in itertools.product(range(-mMax, mMax + 1), range(0, mMax + 1), range(0, mMax + 1)):
        if (mx, my, mz) != (0, 0, 0):
            yield np.array([2 * np.pi * mx, np.pi * my, 2 * np.pi * mz])


def theory():
    p = st.Parameters().with_(gammaXi=0.005)
    SH = st.flows.shear().Lhat
    A = st.steadyState(SH, p.phi, p.beta)
    modes = list(boxModes())
    print("linear growth s/gammaDot of the unit box's modes, branch compressing the vorticity axis, "
          "gammaXi 0.005, gammaDot_r 1:")
    for ell in ELLS:
        s = [(growthRates3D(A, SH, p, k, [np.linalg.norm(k) * ell], -1)[0], k) for k in modes]
        sm, km = max(s, key=lambda x: x[0])
        print(f"  ell {ell:5.2f}: largest s/gammaDot {sm:9.1f} at k/pi = {np.round(km / np.pi, 2)}"
              f" (|k| ell {np.linalg.norm(km) * ell:.2f})")


def summary(case, rc, log, n):
    if rc != 0:
        m = re.search(r"FATAL ERROR.*?\n(.*?) at time (\S+)", log, re.S)
        return f"stopped at t = {m.group(2)}: {m.group(1)[:60]}" if m else f"stopped: {log[-300:]}"
    r = box.results(case)
    half = r["t"] >= r["t"][-1] / 2
    rate = np.polyfit(r["t"][half], np.log(np.maximum(r["Uy"][half], 1e-300)), 1)[0]
    tau = box.wallStress1D(1.0)
    err = max(abs(r["tauTop"] / tau - 1), abs(-r["tauBottom"] / tau - 1))
    return (f"ran; max|U_y| {r['Uy'][0]:.1e} -> {r['Uy'][-1]:.1e} (rate {rate:+.1f} per strain), "
            f"wall stress vs 1D {err:.1e}")


def models(out):
    runs = [("published", dict(gammaXi=None, endTime=0.5)),
            ("ell 0.05", dict(ell=0.05, endTime=1.0)),
            ("ell 0.5", dict(ell=0.5, endTime=2.0)),
            ("ell 1, nCorrectors 2", dict(ell=1.0, nCorrectors=2, endTime=2.0)),
            ("ell 1, nCorrectors 4", dict(ell=1.0, endTime=2.0))]
    for name, kw in runs:
        case = out / ("models_" + re.sub(r"\W+", "_", name))
        rc, log = box.runBox(case, n=10, deltaT=0.005, **kw)
        print(f"  10^3, strain 0.005/step, {name:22s}: {summary(case, rc, log, 10)}", flush=True)


def mesh(out):
    for n, dt in ((6, 0.01), (10, 0.01), (20, 0.01), (10, 0.005), (10, 0.02)):
        case = out / f"mesh_{n}_{dt}"
        rc, log = box.runBox(case, n=n, deltaT=dt, endTime=6.0, timeout=3600)
        print(f"  {n}^3, strain {dt}/step, to strain 6: {summary(case, rc, log, n)}", flush=True)


def cost():
    cmd = [sys.executable, str(ROOT / "scripts" / "bench_cost.py"), "--correctors", "4",
           "--variants", "ST exact", "ST regularised box3d"]
    subprocess.run(cmd, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", default="all", choices=("theory", "models", "mesh", "cost", "all"))
    ap.add_argument("outdir", nargs="?", default=str(ROOT / "output" / "spatial" / "box3d"))
    a = ap.parse_args()
    out = Path(a.outdir)
    out.mkdir(parents=True, exist_ok=True)
    for part, f in (("theory", theory), ("models", lambda: models(out)), ("mesh", lambda: mesh(out)),
                    ("cost", cost)):
        if a.part in (part, "all"):
            f()


if __name__ == "__main__":
    main()
