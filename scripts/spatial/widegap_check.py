"""Wide-gap cylindrical Couette against the inverted flow curve.

    .venv/bin/python scripts/spatial/widegap_check.py [outdir]    # torque vs Omega (wedge)

The case is the axisymmetric wedge (mesh=wedge, default) or the full 2D
annulus (mesh=annulus); the torque is scaled by the sector (wallFactor).

compare(case): the inner-wall shear stress from the torque (forces function
object, z-moment over depth 0.1), the torque balance tau(r) = tau1 (R1/r)^2
across the gap (outer/inner torque ratio), and the velocity profile
u_theta(r) against shearthickening.spatial.wideGapSteady.
"""
import math
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import foamio  # noqa: E402
from shearthickening import spatial as ref  # noqa: E402

DEPTH = 0.1


def settings(case):
    text = (Path(case) / "system" / "caseSettings").read_text()
    get = lambda k: float(re.search(rf"\b{k} ([^;]+);", text).group(1))  # noqa: E731
    om = re.search(r"OmegaTable \(\(0 ([^)]+)\)", text).group(1)
    return get("R1"), get("R2"), float(om), get("phi")


def wallFactor(case):
    """Torque = tau R^2 dz * this: 2 tan(sector/2) for the wedge (flat wall face
    centred at R), 2 pi for the full annulus (to its polygon error)."""
    text = (Path(case) / "system" / "caseSettings").read_text()
    m = re.search(r"\bmesh (\w+); sector ([^;]+);", text)
    if m is None or m.group(1) == "annulus":
        return 2 * math.pi
    return 2 * math.tan(0.5 * float(m.group(2)))


def torqueSeries(case, fo="torque"):
    """time, tau at the wall of that patch (the z-moment the fluid exerts, sign reversed for the inner)."""
    R1, R2, _, _ = settings(case)
    M = foamio.readSeries(case, fo, "moment.dat")
    R = R1 if fo == "torque" else R2
    return M[:, 0], -M[:, 3] / (wallFactor(case) * R ** 2 * DEPTH)


def compare(case, phi=None, **kw):
    R1, R2, Om, phi0 = settings(case)
    p = ref.params(phi or phi0, kw.get("jamming", "stop"), kw.get("chiMax", 1e4))
    sol = ref.wideGapSteady(p, Om, R1, R2)
    Mi = foamio.readSeries(case, "torque", "moment.dat")
    Mo = foamio.readSeries(case, "torqueOuter", "moment.dat")
    # z-moment of the total (pressure + viscous) force; the fluid drags the inner wall back
    tau1 = -Mi[-1, 3] / (wallFactor(case) * R1 ** 2 * DEPTH)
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


def reversal(case):
    """Wall stress after the reversal of the rotation against the homogeneous reversal.

    The reference is the homogeneous reversal at the steady rate of mid-gap
    (strain = that rate times the time since the reversal), its total stress
    compared with the stress at mid-gap from the torque, tau1 (R1/Rm)^2.
    Exact only in the narrow-gap limit (uniform rate)."""
    from shearthickening import protocols
    R1, R2, Om, phi = settings(case)
    text = (Path(case) / "system" / "caseSettings").read_text()
    t1 = float(re.search(r"OmegaTable \(\(0 [^)]+\) \(([^ ]+) ", text).group(1))
    p = ref.params(phi)
    sol = ref.wideGapSteady(p, Om, R1, R2)
    Rm = 0.5 * (R1 + R2)
    gm = float(np.interp(Rm, sol["r"], sol["gdot"]))
    t, tau = torqueSeries(case)
    after = t > t1 + 1e-12
    strain = gm * (t[after] - t1)
    tauM = -tau[after] * (R1 / Rm) ** 2          # reversed: positive in the new direction
    rv = protocols.reversal(p, gm, strain=strain)
    tRef = rv["Sigma_xy"] + gm                   # total (solvent + particle), reduced units
    before = tau[~after][-1] * (R1 / Rm) ** 2
    return {"strain": strain, "tau": tauM, "ref": tRef, "gMid": gm, "tauBefore": before,
            "err": np.abs(tauM - tRef) / (gm * (1 + ref.flowCurve(p, [gm])[0])),
            "minTau": float(tauM.min()), "minRef": float(tRef.min()),
            "strainMin": float(strain[np.argmin(tauM)]), "strainMinRef": float(strain[np.argmin(tRef)])}


def apparent(Om, tau1, R1=1.0, R2=2.0):
    """What a rheometer reports: narrow-gap rate Omega Rm/(R2 - R1) and stress at Rm from the torque."""
    Rm = 0.5 * (R1 + R2)
    g = Om * Rm / (R2 - R1)
    return g, tau1 * (R1 / Rm) ** 2


def torqueCurve(out, omegas=(0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4), **run):
    """Torque against Omega on the wedge: the apparent flow curve (narrow-gap
    formula) against the true one, and the torque against the inverted flow curve."""
    rows = []
    p = ref.params()
    run = {"t1": 1, "stepsPerUnit": 800, **run}
    for Om in omegas:
        case, ts, _ = foamio.runCase("wideGapCouette", Path(out) / f"Om{Om:g}", f"Omega={Om}",
                                     *[f"{k}={v}" for k, v in run.items()])
        c = compare(case)
        R1, R2, _, _ = settings(case)
        gApp, tauApp = apparent(Om, c["tau1"], R1, R2)
        g1 = c["sol"]["gdot"][0]
        rows.append({"Omega": Om, "tau1": c["tau1"], "tau1Ref": c["tau1Ref"], "errTau": c["errTau"],
                     "errU": c["errU"], "gApp": gApp, "etaApp": tauApp / gApp - 1,
                     "gInner": g1, "gOuter": c["sol"]["gdot"][-1],
                     "etaTrue": ref.flowCurve(p, [gApp])[0], "time": ts})
    return rows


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
