"""Wide-gap cylindrical Couette against the inverted flow curve.

    .venv/bin/python scripts/spatial/widegap_check.py [outdir]    # torque vs Omega

compare(case): the inner-wall shear stress from the torque (forces function
object, z-moment over depth 0.1), the torque balance tau(r) = tau1 (R1/r)^2
across the gap (outer/inner torque ratio), and the velocity profile
u_theta(r) against reference.wideGapSteady.
"""
import math
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import foamio  # noqa: E402
import reference as ref  # noqa: E402

DEPTH = 0.1


def settings(case):
    text = (Path(case) / "system" / "caseSettings").read_text()
    get = lambda k: float(re.search(rf"\b{k} ([^;]+);", text).group(1))  # noqa: E731
    om = re.search(r"OmegaTable \(\(0 ([^)]+)\)", text).group(1)
    return get("R1"), get("R2"), float(om), get("phi")


def compare(case, phi=None, **kw):
    R1, R2, Om, phi0 = settings(case)
    p = ref.params(phi or phi0, kw.get("jamming", "stop"), kw.get("chiMax", 1e4))
    sol = ref.wideGapSteady(p, Om, R1, R2)
    Mi = foamio.readSeries(case, "torque", "moment.dat")
    Mo = foamio.readSeries(case, "torqueOuter", "moment.dat")
    # z-moment of the total (pressure + viscous) force; the fluid drags the inner wall back
    tau1 = -Mi[-1, 3] / (2 * math.pi * R1 ** 2 * DEPTH)
    T = foamio.latestTime(case)
    C = foamio.cellCentres(case, T)
    U = foamio.readField(Path(case) / T / "U")
    r = np.hypot(C[:, 0], C[:, 1])
    th = np.arctan2(C[:, 1], C[:, 0])
    ut = -U[:, 0] * np.sin(th) + U[:, 1] * np.cos(th)
    ur = U[:, 0] * np.cos(th) + U[:, 1] * np.sin(th)
    uRef = ref.interpProfile(r, sol["r"], sol["u"])
    return {"tau1": tau1, "tau1Ref": sol["tau1"], "errTau": abs(tau1 / sol["tau1"] - 1),
            "torqueBalance": abs(Mo[-1, 3] / Mi[-1, 3] + 1),
            "errU": float(np.max(np.abs(ut - uRef)) / (Om * R1)),
            "urMax": float(np.max(np.abs(ur)) / (Om * R1)),
            "r": r, "ut": ut, "uRef": uRef, "sol": sol, "finite": bool(np.all(np.isfinite(U)))}


def torqueCurve(out, omegas=(0.01, 0.03, 0.1, 0.3), **run):
    """Apparent flow curve (Newtonian-gap formula from the torque) vs the true one."""
    rows = []
    p = ref.params()
    for Om in omegas:
        case, ts, _ = foamio.runCase("wideGapCouette", Path(out) / f"Om{Om:g}", f"Omega={Om}",
                                     *[f"{k}={v}" for k, v in run.items()])
        c = compare(case)
        R1, R2 = 1.0, 2.0
        # a Newtonian fluid with the same torque: tau1 = 2 mu Omega R2^2/(R2^2 - R1^2)
        gApp = 2 * Om * R2 ** 2 / (R2 ** 2 - R1 ** 2)
        rows.append({"Omega": Om, "tau1": c["tau1"], "tau1Ref": c["tau1Ref"], "errTau": c["errTau"],
                     "gApp": gApp, "etaApp": c["tau1"] / gApp - 1,
                     "gTrue": c["sol"]["gdot"][0], "etaTrue": ref.flowCurve(p, [c["sol"]["gdot"][0]])[0],
                     "time": ts})
    return rows


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "output/spatial/widegap")
    for r in torqueCurve(out):
        print(f"Omega {r['Omega']:<5g} tau1 {r['tau1']:.6g} ref {r['tau1Ref']:.6g} err {r['errTau']:.1e}; "
              f"apparent rate {r['gApp']:.3g} eta {r['etaApp']:.4g}, true wall rate {r['gTrue']:.3g} "
              f"eta {r['etaTrue']:.4g}; {r['time']:.1f} s")
