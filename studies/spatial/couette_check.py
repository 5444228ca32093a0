"""Couette start-up + reversal against the homogeneous reference; errors per rate.

    .venv/bin/python studies/spatial/couette_check.py [outdir]
"""
import sys
from pathlib import Path

from shearthickening import casecheck
from shearthickening.cases import runCase

if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "output/spatial/couette")
    for gr in (0.01, 0.1, 1):
        case, tsolve, _ = runCase("couetteTransient", out / f"gr{gr}", f"gr={gr}", "strain1=1", "strain2=1", "n=10")
        c = casecheck.couette(case, gr, 1, 1)
        print(f"gr={gr}: max rel. error start-up (strain>0.2) {c['errStart']:.2e}, first step after reversal "
              f"{c['errRevFirst']:.2e}, later {c['errRevLate']:.2e}, "
              f"top/bottom {c['topBottom']:.1e}, first-step error {c['err'][0]:.2e}, solver {tsolve:.2f} s")
