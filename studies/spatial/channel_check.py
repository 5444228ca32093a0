"""Channel: steady profile and flow rate against the inverted flow curve.

    .venv/bin/python studies/spatial/channel_check.py [outdir]
"""
import sys
from pathlib import Path

from shearthickening import casecheck
from shearthickening.cases import runCase

if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "output/spatial/channel")
    for G in (0.1, 0.3, 1.0):
        for n in (10, 20, 40):
            case, ts, _ = runCase("channel", out / f"G{G}_n{n}", f"G={G}", f"n={n}")
            c = casecheck.channel(case, G)
            print(f"G={G} n={n}: Q {c['Q']:.6e} ref {c['Qref']:.6e} errQ {c['errQ']:.2e} "
                  f"errU {c['errU']:.2e} solver {ts:.2f} s")
