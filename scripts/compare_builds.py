#!/usr/bin/env python3
"""Outputs of two builds of the library on the homogeneous and Couette tutorials.

A change made for speed must leave the results unchanged to round-off.
This runs cases/homogeneous (the driver, a shear reversal; published, and
regularised with gammaXi the strain step) and cases/couette (pimpleFoam,
20 cells, 2000 steps) once with each build and prints, per output, the largest difference relative to that output's
largest magnitude, and the largest pointwise relative difference (over
entries above 1e-12 of that magnitude):

  homogeneous   every column of postProcessing/homogeneous.csv
  couette       nn, U, Pi at the end; the walls' shear stress at every write

    .venv/bin/python scripts/compare_builds.py OLD_TREE [NEW_TREE]

A tree is a directory holding platforms/{lib,bin} (a checkout after
./Allwmake, or a copy of its platforms/); NEW_TREE defaults to this one.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from shearthickening.foamcase import addCoeff, copyCase, latestTime, readCsv, readField, run

ROOT = Path(__file__).resolve().parent.parent


def with_build(tree, cmd):
    """cmd in OpenFOAM's environment (this checkout's etc/bashrc), with tree's binaries and library
    ahead of this checkout's."""
    p = Path(tree).resolve() / "platforms"
    return (f"set +u; . '{ROOT}/etc/bashrc' && "
            f"export PATH='{p}/bin':$PATH LD_LIBRARY_PATH='{p}/lib':$LD_LIBRARY_PATH && {cmd}")


def outputs(tree, work):
    """{name: array} of the two tutorials run with tree's build."""
    out = {}
    # the published tutorial, and the regularised model with gammaXi the strain step
    # (r dt = 1: the exact update's resolvent of xi's row)
    for name, coeffs in (("homogeneous", ()),
                         ("homogeneous regularised", ("regularisation xiRelaxation;",
                                                      "gammaXi 0.001;", "ell 0;"))):
        hom = copyCase(ROOT / "cases" / "homogeneous", work / name.replace(" ", "_"))
        for entry in coeffs:
            addCoeff(hom / "constant" / "turbulenceProperties", entry)
        run(with_build(tree, "blockMesh > log.blockMesh 2>&1 && "
                       "shearThickeningHomogeneousFoam > log.run 2>&1"), hom)
        for k, v in readCsv(hom / "postProcessing" / "homogeneous.csv").items():
            if k != "time":
                out[f"{name} {k}"] = v
    cou = copyCase(ROOT / "cases" / "couette", work / "couette")
    run(with_build(tree, "blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1"), cou)
    t = latestTime(cou)
    for f in ("nn", "U", "Pi"):
        out[f"couette {f} (t = {t})"] = readField(cou / t / f)
    rows = [line.replace("(", " ").replace(")", " ").split()
            for line in (cou / "postProcessing" / "wallShearStress" / "0"
                         / "wallShearStress.dat").read_text().splitlines()
            if line.strip() and not line.startswith("#")]
    out["couette wallShearStress"] = np.array([[float(x) for x in r[2:]] for r in rows])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path, nargs="?", default=ROOT)
    args = ap.parse_args()
    for tree in (args.old, args.new):
        if not (tree / "platforms" / "lib" / "libshearThickeningStress.so").exists():
            sys.exit(f"compare_builds: no platforms/lib/libshearThickeningStress.so in {tree}")
    work = ROOT / "output" / "compare_builds"
    a = outputs(args.old, work / "old")
    b = outputs(args.new, work / "new")
    print(f"{'output':40s} {'max |new-old|/max|old|':>24s} {'max pointwise rel.':>20s}")
    worst = 0.0
    for k in a:
        x, y = np.asarray(a[k], float), np.asarray(b[k], float)
        if x.shape != y.shape:
            sys.exit(f"compare_builds: {k} has shape {x.shape} and {y.shape}")
        scale = np.abs(x).max()
        d = np.abs(y - x)
        norm = d.max()/scale if scale > 0 else d.max()
        big = np.abs(x) > 1e-12*scale
        point = (d[big]/np.abs(x[big])).max() if big.any() else 0.0
        worst = max(worst, norm)
        print(f"{k:40s} {norm:24.3e} {point:20.3e}")
    print(f"largest difference relative to its output's magnitude: {worst:.3e}")


if __name__ == "__main__":
    main()
