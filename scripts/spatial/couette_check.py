"""Couette start-up + reversal against the homogeneous reference; errors per rate.

    .venv/bin/python scripts/spatial/couette_check.py [outdir] [--plot]
"""
import sys
from pathlib import Path
import numpy as np
sys.path.insert(0, str(Path(__file__).resolve().parent))
import foamio  # noqa: E402
from shearthickening import spatial as ref  # noqa: E402


def compare(case, gr, strain1, strain2, phi=0.56, skip=0.2, **kw):
    """Top-wall stress vs the reference.

    errStart: strain skip..strain1 of the start-up from rest (the lagged
    coupling needs ~10 steps to set up the linear profile, and the wall cells
    remember the extra strain for a while); errRev: every step after the
    reversal; errRevFirst / errRevLate: its first step (where the table
    reversal ramps the wall speed) and every later one."""
    p = ref.params(phi, kw.get("jamming", "stop"), kw.get("chiMax", 1e4))
    d = foamio.readSeries(case, "tauTop", "surfaceFieldValue.dat")
    b = foamio.readSeries(case, "tauBottom", "surfaceFieldValue.dat")
    strain = d[:, 0] * gr
    exp = ref.couetteHistory(p, gr, strain1, strain2, strain, ref.isoNN(p))
    since = np.where(strain <= strain1 + 1e-9, strain, strain - strain1)
    err = np.abs(d[:, 1] - exp) / np.abs(exp)
    st1 = strain <= strain1 + 1e-9
    return {"strain": strain, "tau": d[:, 1], "tauBottom": -b[:, 1], "ref": exp,
            "err": err, "maxErr": float(err[~st1 | (since > skip)].max()),
            "errStart": float(err[st1 & (since > skip)].max()),
            "errRev": float(err[~st1].max()) if (~st1).any() else 0.0,
            "errRevFirst": float(err[~st1][0]) if (~st1).any() else 0.0,
            "errRevLate": float(err[~st1][1:].max()) if (~st1).sum() > 1 else 0.0,
            "topBottom": float(np.max(np.abs(d[:, 1] + b[:, 1]) / np.abs(exp)))}


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "output/spatial/couette")
    for gr in (0.01, 0.1, 1):
        case, tsolve, _ = foamio.runCase("couetteTransient", out / f"gr{gr}", f"gr={gr}", "strain1=1", "strain2=1", "n=10")
        c = compare(case, gr, 1, 1)
        print(f"gr={gr}: max rel. error start-up (strain>0.2) {c['errStart']:.2e}, first step after reversal "
              f"{c['errRevFirst']:.2e}, later {c['errRevLate']:.2e}, "
              f"top/bottom {c['topBottom']:.1e}, first-step error {c['err'][0]:.2e}, solver {tsolve:.2f} s")
