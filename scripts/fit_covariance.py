#!/usr/bin/env python3
"""The six-parameter fit's correlated uncertainties against the scatter of repeated fits.

    .venv/bin/python scripts/fit_covariance.py [seeds]     # default 40

shearthickening.fitsynthetic's six-parameter set (flow curve, N1, reversals at
three rates; alpha, chi0, beta, PiStar, xiJ1, xiJ2 fitted), one fit per seed:
* equal noise (1 % on every data set), no levels stated;
* mixed noise (flow 1 %, N1 2 %, reversals 5 %) with the levels stated
  (--noise: weights), and the same data without them.
Per case: z^2 per parameter (1 if the deviations are right), the mean squared
Mahalanobis distance of the fitted vector under each fit's own covariance
(6 if the correlations are right too), the largest difference between the
correlation matrix of the fitted values and the mean reported one, and the
variance of the fitted values along the eigenvectors of the mean reported
covariance over its eigenvalue (1 each; the thin direction is the test of the
correlations). Writes output/fit_covariance.csv.
"""
import csv
import sys
from pathlib import Path

import numpy as np

from shearthickening import fitsynthetic as fs

OUT = Path(__file__).resolve().parents[1] / "output"
MIXED = {"flow": 0.01, "normal": 0.02, "reversal": 0.05}


def study(name, level, seeds, noise=None):
    true = np.array([fs.SIX_TRUE[k] for k in fs.SIX_FREE])
    v, C, sec = fs.repeatedSix(level, seeds, noise=noise)
    d = v - true
    z2 = d ** 2 / np.diagonal(C, axis1=1, axis2=2)
    m2 = np.array([di @ np.linalg.solve(Ci, di) for di, Ci in zip(d, C)])
    Cm = C.mean(axis=0)
    S = np.cov(v.T)
    corr = lambda M: M / np.sqrt(np.outer(np.diag(M), np.diag(M)))
    w, U = np.linalg.eigh(Cm)
    along = np.var(d @ U, axis=0, ddof=0) / w      # about the truth, not the mean
    row = dict(case=name, fits=len(seeds), mahalanobis2=float(m2.mean()),
               max_corr_diff=float(np.max(np.abs(corr(S) - corr(Cm)))),
               eig_ratio_thin=float(along[0]), eig_ratio_max=float(along.max()), eig_ratio_min=float(along.min()),
               cpu_max_s=float(sec.max()), **{f"z2_{k}": float(z2[:, i].mean()) for i, k in enumerate(fs.SIX_FREE)})
    print(f"{name}: {len(seeds)} fits; z^2 per parameter "
          + ", ".join(f"{k} {z2[:, i].mean():.2f}" for i, k in enumerate(fs.SIX_FREE))
          + f"; mean Mahalanobis^2 {m2.mean():.2f} (6); correlations: largest difference {row['max_corr_diff']:.3f}; "
          f"variance along the covariance's eigenvectors over the eigenvalue, thinnest first: "
          + " ".join(f"{a:.2f}" for a in along) + f"; CPU per fit max {sec.max():.1f} s")
    return row


def main(n=40):
    OUT.mkdir(exist_ok=True)
    seeds = range(2000, 2000 + n)
    rows = [study("equal noise 1 %", 0.01, seeds),
            study("mixed noise, levels stated", MIXED, seeds, noise=MIXED),
            study("mixed noise, no levels", MIXED, seeds)]
    with open(OUT / "fit_covariance.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("wrote", OUT / "fit_covariance.csv")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 40)
