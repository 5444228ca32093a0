#!/usr/bin/env python3
"""Coverage of the fit's uncertainties on the stress-controlled DST flow curve.

    .venv/bin/python scripts/fit_coverage.py [seeds]     # default 40 seeds per noise level

Per noise level (1 % and 5 %): one fit of PiStar, xiJ1, xiJ2 (8 starts) per
seed on shearthickening.fitsynthetic's DST set (truth away from the paper's
values), the z-scores (fitted - true)/std pooled over parameters and seeds:
the fraction within 1 and 2 sigma (68 % and 95 % if the uncertainties are
right), the mean z^2 (1), and the CPU seconds and residual evaluations of the
slowest fit. Writes output/fit_coverage.csv (one row per fit).
"""
import csv
import sys
from pathlib import Path

import numpy as np

from shearthickening import fitsynthetic as fs

OUT = Path(__file__).resolve().parents[1] / "output"


def main(nSeeds=40):
    OUT.mkdir(exist_ok=True)
    rows = []
    for level in (0.01, 0.05):
        seeds = range(1000, 1000 + nSeeds)
        z, sec, nev = fs.coverage(level, seeds)
        for s, zz, t, n in zip(seeds, z, sec, nev):
            rows.append(dict(level=level, seed=s, **{f"z_{k}": v for k, v in zip(fs.DST_FREE, zz)},
                             cpu_s=t, evaluations=n))
        a = np.abs(z)
        print(f"noise {level:.0%}: {z.size} values, within 1 sigma {np.mean(a < 1):.1%}, within 2 sigma "
              f"{np.mean(a < 2):.1%}, mean z^2 {np.mean(z ** 2):.3f}, per parameter "
              + ", ".join(f"{k} {np.mean(z[:, i] ** 2):.2f}" for i, k in enumerate(fs.DST_FREE))
              + f"; CPU per fit median {np.median(sec):.2f} s, max {sec.max():.2f} s; "
              f"evaluations max {nev.max()}")
    with open(OUT / "fit_coverage.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("wrote", OUT / "fit_coverage.csv")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 40)
