"""Channel: steady profile and flow rate against the inverted flow curve.

    .venv/bin/python scripts/spatial/channel_check.py [outdir]
"""
import sys
from pathlib import Path
import numpy as np
sys.path.insert(0, str(Path(__file__).resolve().parent))
import foamio  # noqa: E402
from shearthickening import spatial as ref  # noqa: E402


def compare(case, G, h=1.0, phi=0.56, **kw):
    p = ref.params(phi, kw.get("jamming", "stop"), kw.get("chiMax", 1e4))
    sol = ref.channelSteady(p, G, h)
    T = foamio.latestTime(case)
    U = foamio.readField(Path(case) / T / "U")[:, 0]
    y = foamio.cellCentres(case, T)[:, 1]
    dist = np.minimum(y, 2 * h - y)  # from the nearer wall
    uRef = ref.interpProfile(dist, sol["y"], sol["u"])
    meanU = foamio.readSeries(case, "meanU", "volFieldValue.dat")
    Qfoam = 2 * h * meanU[-1, 1]
    return {"y": y, "U": U, "uRef": uRef, "Q": Qfoam, "Qref": sol["Q"],
            "errQ": abs(Qfoam / sol["Q"] - 1),
            "errU": float(np.max(np.abs(U - uRef)) / uRef.max()),
            "drift": abs(meanU[-1, 1] / meanU[-2, 1] - 1), "finite": bool(np.all(np.isfinite(U)))}


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "output/spatial/channel")
    for G in (0.1, 0.3, 1.0):
        for n in (10, 20, 40):
            case, ts, _ = foamio.runCase("channel", out / f"G{G}_n{n}", f"G={G}", f"n={n}")
            c = compare(case, G)
            print(f"G={G} n={n}: Q {c['Q']:.6e} ref {c['Qref']:.6e} errQ {c['errQ']:.2e} "
                  f"errU {c['errU']:.2e} solver {ts:.2f} s")
