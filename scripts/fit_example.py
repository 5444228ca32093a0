"""Worked example of `shearthickening fit`: from a rheometer CSV to a running OpenFOAM case.

    .venv/bin/python scripts/fit_example.py make    # writes docs/fit_example/flow_curve.csv
    .venv/bin/python scripts/fit_example.py [outdir]  # fit it, paste the block into a Couette case, run

The example itself is shearthickening.fitexample. The CSV is synthetic (a
suspension with TRUTH there, 2 % noise, seeded) in the units a rheometer exports. The run: `shearthickening fit` writes the
shearThickeningCoeffs block; it goes into a copy of cases/couette (gap 1 mm,
nu = etaS/density) sheared at RATE; at steady state the wall shear stress
times the density is the fitted model's stress at that rate.
"""
import sys
from pathlib import Path

from shearthickening.fitexample import make, main

if __name__ == "__main__":
    if sys.argv[1:2] == ["make"]:
        print(make())
    else:
        main(Path(sys.argv[1] if len(sys.argv) > 1 else "output/fit_example"))
