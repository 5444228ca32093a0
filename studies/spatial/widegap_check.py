"""Wide-gap cylindrical Couette: torque against rotation rate on the wedge,
against the inverted flow curve (shearthickening.casecheck.torqueCurve), and
what a rheometer would report with the narrow-gap formula.

    .venv/bin/python studies/spatial/widegap_check.py [outdir]
"""
import sys
from pathlib import Path

import numpy as np

from shearthickening import spatial as ref
from shearthickening.casecheck import torqueCurve


def plotTorque(rows, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    p = ref.params()
    g = np.logspace(-3.5, 0.5, 200)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.loglog(g, 1 + ref.flowCurve(p, g), "k-", lw=1, label="true flow curve (reference)")
    ax.loglog([r["gApp"] for r in rows], [1 + r["etaApp"] for r in rows], "o", ms=4,
              label="apparent: narrow-gap formula on the torque")
    ax.set(xlabel=r"$\dot\gamma_r$ (apparent: $\Omega R_m/(R_2-R_1)$)", ylabel=r"$1 + \eta_r$",
           title="wide gap R2/R1 = 2: what a rheometer would report")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    plt.close(fig)
    return png


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "output/spatial/widegap")
    rows = torqueCurve(out)
    for r in rows:
        print(f"Omega {r['Omega']:<5g} tau1 {r['tau1']:.6g} ref {r['tau1Ref']:.6g} err {r['errTau']:.1e}; "
              f"wall rates {r['gInner']:.3g}..{r['gOuter']:.3g}; apparent rate {r['gApp']:.3g} eta {r['etaApp']:.4g}, "
              f"true eta there {r['etaTrue']:.4g}; {r['time']:.1f} s")
    print(plotTorque(rows, out / "torque_curve.png"))
