"""Worked example of `shearthickening fit`: from a rheometer CSV to a running OpenFOAM case.

(scripts/fit_example.py is its command line.)

The CSV is synthetic (a suspension with TRUTH below, 2 % noise, seeded) in
the units a rheometer exports. The run: `shearthickening fit` writes the
shearThickeningCoeffs block; it goes into a copy of cases/couette (gap 1 mm,
nu = etaS/density) sheared at RATE; at steady state the wall shear stress
times the density is the fitted model's stress at that rate.
"""
import subprocess
from pathlib import Path

import numpy as np

from . import fit, foamcase
from .params import Parameters

ROOT = Path(__file__).resolve().parents[2]   # the checkout (study code, to leave the package: issue 24)

CSV = ROOT / "docs" / "fit_example" / "flow_curve.csv"
ETAS, DENSITY = 0.02, 1200.0          # Pa s (a water-glycerol solvent), kg/m^3
TRUTH = dict(phi=0.56, alpha=100.0, chi0=3.0, beta=50.0, xiJ1=0.9, xiJ2=0.785, PiStar=20.0)
RATE, GAP = 300.0, 1e-3               # 1/s, m: the Couette run (gammaDot_r = 0.3, thickened)
FIT = "PiStar,xiJ1,xiJ2"
FIXED = ["--phi", "0.56", "--alpha", "100", "--chi0", "3", "--beta", "50"]


def make(path=CSV, noise=0.02, seed=1):
    p = Parameters(etaS=ETAS, **TRUTH)
    rate = np.logspace(-1, 3.5, 28)
    obs, _ = fit.steadyShear(p, rate * ETAS / p.PiStar)
    eta = ETAS * (1 + obs["eta_r"][:, 0]) * np.exp(noise * np.random.default_rng(seed).standard_normal(rate.size))
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        f.write("# synthetic rheometer export (scripts/fit_example.py make): solvent 0.02 Pa s\n")
        f.write("Shear Rate [1/s],Shear Stress [Pa],Viscosity [Pa.s]\n")
        for g, e in zip(rate, eta):
            f.write(f"{g:.5g},{g * e:.5g},{e:.5g}\n")
    return path


def fitCsv(out, csv=CSV):
    """The command of the README; returns the coefficients file and the JSON."""
    out.mkdir(parents=True, exist_ok=True)
    cmd = [str(ROOT / ".venv" / "bin" / "shearthickening"), "fit", "--flow-curve", str(csv),
           "--columns", "rate=Shear Rate [1/s]", "viscosity=Viscosity [Pa.s]",
           "--etaS", str(ETAS), *FIXED, "--fit", FIT, "--density", str(DENSITY),
           "--json", str(out / "fit.json"), "--coeffs", str(out / "shearThickeningCoeffs"),
           "--png", str(out / "fit.png")]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return out / "shearThickeningCoeffs", out / "fit.json", r.stdout


def couette(block, dest, rate=RATE, h=GAP, nCells=20):
    """cases/couette at gap h [m], top wall at rate*h, the fitted block pasted; run to strain 10."""
    case = foamcase.couetteCase(dest, rate * h, nCells=nCells, strainPerStep=0.005 * h, strain=10.0 * h)
    foamcase.setEntry(case / "system" / "blockMeshDict", "scale", repr(h))
    foamcase.pasteCoeffs(case, block)
    foamcase.run("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1", case)
    ws = foamcase.wallShearStress(case)
    return case, {k: DENSITY * abs(v[1][-1][0]) for k, v in ws.items()}   # Pa


def main(out):
    import json
    coeffs, js, text = fitCsv(out)
    print(text)
    print(coeffs.read_text())
    res = json.loads(js.read_text())["parameters"]
    p = Parameters(etaS=ETAS, **res)
    want = ETAS * RATE * (1 + fit.steadyShear(p, np.array([RATE * ETAS / p.PiStar]))[0]["eta_r"][0, 0])
    case, tau = couette(coeffs.read_text(), out / "couette")
    for k, v in tau.items():
        print(f"wall {k}: {v:.6g} Pa; fitted model {want:.6g} Pa; relative {v / want - 1:.2e}")
    return tau, want
