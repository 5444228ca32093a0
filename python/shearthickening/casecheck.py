"""Finished spatial runs against the independent answers of shearthickening.spatial.

couette: the wall stress of a start-up (and reversal) against the homogeneous
transient; channel: the steady profile and flow rate against the inverted flow
curve; wideGap: torque, torque balance and u_theta(r) against wideGapSteady;
wideGapReversal: the mid-gap stress after a reversal against the homogeneous
reversal; pipe: the steady flow rate and profile against the inverted flow
curve; pipeStartupReversal: the mean velocity against the 1D radial solver.  Each reads what it needs
from the case itself, the units included (caseParams: its nu and PiStar).
"""
import dataclasses
import math
import re
from pathlib import Path

import numpy as np
from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

from . import spatial, protocols
from .cases import runCase, pipeCase, runPipe
from .radial import pipeTransient
from .foamcase import readSeries, readField, latestTime, cellCentres

DEPTH = 0.1  # of every spatial mesh (one cell in z)


def caseParams(case, phi, jamming="stop", chiMax=1e4):
    """spatial.params in the case's units: etaS = its nu (constant/transportProperties, with or
    without dimensions) and its PiStar (1, the library's default, when not given)."""
    case = Path(case)
    nu = ParsedParameterFile(str(case / "constant" / "transportProperties"))["nu"]
    nu = float(nu) if isinstance(nu, (int, float)) else float(nu[-1])
    laminar = ParsedParameterFile(str(case / "constant" / "turbulenceProperties"))["laminar"]
    PiStar = float(laminar.get("shearThickeningCoeffs", {}).get("PiStar", 1.0))
    return dataclasses.replace(spatial.params(phi, jamming, chiMax), etaS=nu, PiStar=PiStar)


def couette(case, gr, strain1, strain2, phi=0.56, skip=0.2, **kw):
    """Top-wall stress vs the reference.

    errStart: strain skip..strain1 of the start-up from rest (the lagged
    coupling needs ~10 steps to set up the linear profile, and the wall cells
    remember the extra strain for a while); errRev: every step after the
    reversal; errRevFirst / errRevLate: its first step (where the table
    reversal ramps the wall speed) and every later one."""
    p = caseParams(case, phi, kw.get("jamming", "stop"), kw.get("chiMax", 1e4))
    d = readSeries(case, "tauTop", "surfaceFieldValue.dat")
    b = readSeries(case, "tauBottom", "surfaceFieldValue.dat")
    strain = d[:, 0] * gr
    exp = spatial.couetteHistory(p, gr * p.etaS / p.PiStar, strain1, strain2, strain, spatial.isoNN(p))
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


def channel(case, G, h=1.0, phi=0.56, **kw):
    p = caseParams(case, phi, kw.get("jamming", "stop"), kw.get("chiMax", 1e4))
    sol = spatial.channelSteady(p, G, h)
    T = latestTime(case)
    U = readField(Path(case) / T / "U")[:, 0]
    y = cellCentres(case, T)[:, 1]
    dist = np.minimum(y, 2 * h - y)  # from the nearer wall
    uRef = spatial.interpProfile(dist, sol["y"], sol["u"])
    meanU = readSeries(case, "meanU", "volFieldValue.dat")
    Qfoam = 2 * h * meanU[-1, 1]
    return {"y": y, "U": U, "uRef": uRef, "Q": Qfoam, "Qref": sol["Q"],
            "errQ": abs(Qfoam / sol["Q"] - 1),
            "errU": float(np.max(np.abs(U - uRef)) / uRef.max()),
            "drift": abs(meanU[-1, 1] / meanU[-2, 1] - 1), "finite": bool(np.all(np.isfinite(U)))}


# ----------------------------------------------------------------- wide gap
def wideGapSettings(case):
    """R1, R2, Omega, phi, the rotation table and the wall factor, from the case's dictionaries.

    Both meshes put vertex 0 at (R1, .) and vertex 1 at (R2, .); the wall
    factor is torque / (tau R^2 dz): 2 tan(wedge/2) for the wedge (flat wall
    face centred at R), 2 pi for the full annulus (to its polygon error)."""
    case = Path(case)
    bm = (case / "system" / "blockMeshDict").read_text()
    verts = re.search(r"vertices\s*\((.*?)\);", bm, re.S).group(1)
    (x0, y0), (x1, _) = [tuple(map(float, v.split()[:2])) for v in re.findall(r"\(([^()]*)\)", verts)[:2]]
    wedge = re.search(r"type\s+wedge", bm) is not None
    inner = re.search(r"omega\s+table\s*\((.*?)\)\s*;", (case / "0" / "U").read_text(), re.S).group(1)
    table = [(float(a), float(b)) for a, b in re.findall(r"\(\s*(\S+)\s+(\S+)\s*\)", inner)]
    tp = ParsedParameterFile(str(case / "constant" / "turbulenceProperties"))
    return {"R1": x0, "R2": x1, "Omega": table[0][1], "table": table,
            "phi": float(tp["laminar"]["shearThickeningCoeffs"]["phi"]),
            "wallFactor": 2 * abs(y0) / x0 if wedge else 2 * math.pi}


def torqueSeries(case, fo="torque"):
    """time, tau at the wall of that patch (the z-moment the fluid exerts, sign reversed for the inner)."""
    s = wideGapSettings(case)
    M = readSeries(case, fo, "moment.dat")
    R = s["R1"] if fo == "torque" else s["R2"]
    return M[:, 0], -M[:, 3] / (s["wallFactor"] * R ** 2 * DEPTH)


def wideGap(case, phi=None, **kw):
    s = wideGapSettings(case)
    R1, R2, Om = s["R1"], s["R2"], s["Omega"]
    p = caseParams(case, phi or s["phi"], kw.get("jamming", "stop"), kw.get("chiMax", 1e4))
    sol = spatial.wideGapSteady(p, Om, R1, R2)
    Mi = readSeries(case, "torque", "moment.dat")
    Mo = readSeries(case, "torqueOuter", "moment.dat")
    # z-moment of the total (pressure + viscous) force; the fluid drags the inner wall back
    tau1 = -Mi[-1, 3] / (s["wallFactor"] * R1 ** 2 * DEPTH)
    T = latestTime(case)
    C = cellCentres(case, T)
    U = readField(Path(case) / T / "U")
    r = np.hypot(C[:, 0], C[:, 1])
    th = np.arctan2(C[:, 1], C[:, 0])
    ut = -U[:, 0] * np.sin(th) + U[:, 1] * np.cos(th)
    ur = U[:, 0] * np.cos(th) + U[:, 1] * np.sin(th)
    uRef = spatial.interpProfile(r, sol["r"], sol["u"])
    return {"tau1": tau1, "tau1Ref": sol["tau1"], "errTau": abs(tau1 / sol["tau1"] - 1),
            "torqueBalance": abs(Mo[-1, 3] / Mi[-1, 3] + 1),
            "errU": float(np.max(np.abs(ut - uRef)) / (Om * R1)),
            "urMax": float(np.max(np.abs(ur)) / (Om * R1)),
            "r": r, "ut": ut, "uRef": uRef, "sol": sol, "finite": bool(np.all(np.isfinite(U))),
            "R1": R1, "R2": R2}


def wideGapReversal(case):
    """Wall stress after the reversal of the rotation against the homogeneous reversal.

    The reference is the homogeneous reversal at the steady rate of mid-gap
    (strain = that rate times the time since the reversal), its total stress
    compared with the stress at mid-gap from the torque, tau1 (R1/Rm)^2.
    Exact only in the narrow-gap limit (uniform rate)."""
    s = wideGapSettings(case)
    R1, R2, Om, t1 = s["R1"], s["R2"], s["Omega"], s["table"][1][0]
    p = caseParams(case, s["phi"])
    sol = spatial.wideGapSteady(p, Om, R1, R2)
    Rm = 0.5 * (R1 + R2)
    gm = float(np.interp(Rm, sol["r"], sol["gdot"]))
    gmR = gm * p.etaS / p.PiStar                 # the reduced rate the reference takes
    t, tau = torqueSeries(case)
    after = t > t1 + 1e-12
    strain = gm * (t[after] - t1)
    tauM = -tau[after] * (R1 / Rm) ** 2          # reversed: positive in the new direction
    rv = protocols.reversal(p, gmR, strain=strain)
    tRef = rv["Sigma_xy"] + p.etaS * gm          # total (solvent + particle)
    before = tau[~after][-1] * (R1 / Rm) ** 2
    return {"strain": strain, "tau": tauM, "ref": tRef, "gMid": gm, "tauBefore": before,
            "err": np.abs(tauM - tRef) / (p.etaS * gm * (1 + spatial.flowCurve(p, [gmR])[0])),
            "minTau": float(tauM.min()), "minRef": float(tRef.min()),
            "strainMin": float(strain[np.argmin(tauM)]), "strainMinRef": float(strain[np.argmin(tRef)])}


def apparent(Om, tau1, R1=1.0, R2=2.0):
    """What a rheometer reports: narrow-gap rate Omega Rm/(R2 - R1) and stress at Rm from the torque."""
    Rm = 0.5 * (R1 + R2)
    g = Om * Rm / (R2 - R1)
    return g, tau1 * (R1 / Rm) ** 2


def torqueCurve(out, omegas=(0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4), **settings):
    """Torque against Omega on the wedge: the apparent flow curve (narrow-gap
    formula) against the true one, and the torque against the inverted flow curve."""
    rows = []
    settings = {"t1": 1, "stepsPerUnit": 800, **settings}
    for Om in omegas:
        case, ts, _ = runCase("wideGapCouette", Path(out) / f"Om{Om:g}", f"Omega={Om}",
                              *[f"{k}={v}" for k, v in settings.items()])
        c = wideGap(case)
        p = caseParams(case, wideGapSettings(case)["phi"])
        gApp, tauApp = apparent(Om, c["tau1"], c["R1"], c["R2"])
        rows.append({"Omega": Om, "tau1": c["tau1"], "tau1Ref": c["tau1Ref"], "errTau": c["errTau"],
                     "errU": c["errU"], "gApp": gApp, "etaApp": tauApp / (p.etaS * gApp) - 1,
                     "gInner": c["sol"]["gdot"][0], "gOuter": c["sol"]["gdot"][-1],
                     "etaTrue": spatial.flowCurve(p, [gApp * p.etaS / p.PiStar])[0], "time": ts})
    return rows


# --------------------------------------------------------------------- pipe
def pipe(case, G, R=1.0):
    """Flow-rate and profile errors of the last time against the inversion."""
    t = latestTime(case)
    U = readField(Path(case) / t / "U")
    mean = readSeries(case, "meanU", "volFieldValue.dat")
    sol = spatial.pipeSteady(caseParams(case, 0.56), G, R)
    Ubar = mean[-1, 3]
    rc = cellCentres(case, t)[:, 0]  # any radial grading
    uref = spatial.interpProfile(rc, sol["r"], sol["u"])
    xi = readField(Path(case) / t / "xi") if (Path(case) / t / "xi").exists() else None
    return {"Ubar": Ubar, "UbarRef": sol["Ubar"], "errQ": abs(Ubar / sol["Ubar"] - 1),
            "errU": float(np.max(np.abs(U[:, 2] - uref)) / sol["u"][0]),
            "Ur": float(np.max(np.abs(U[:, 0])) / sol["Ubar"]),
            "drift": abs(mean[-1, 3] - mean[-2, 3]) / abs(mean[-1, 3]),
            "xiAxis": None if xi is None else float(xi[0]), "time": float(t), "mean": mean}


def pipeStartupReversal(out, G=10.0, n=10, deltaT=4e-5, t1=0.01, t2=0.014, nRef=20, times=None):
    """Start-up to t1 and reversal of G to t2: OpenFOAM's mean velocity against the 1D reference.

    Returns the times, both mean velocities, the steady inversion's Ubar and the
    largest differences over the start-up (t <= t1) and the reversal, both
    scaled by the steady Ubar."""
    case = pipeCase(Path(out), G=G, n=n, deltaT=deltaT, t1=t1, t2=t2)
    runPipe(case)
    m = readSeries(case, "meanU", "volFieldValue.dat")
    p = spatial.params()
    if times is None:  # on the OpenFOAM steps (no interpolation of either answer)
        k = max(1, int(round(2.5e-4 / deltaT)))
        times = m[k - 1::k, 0]
    ts = np.asarray(times)
    r = pipeTransient(p, [(t1, G), (t2, -G)], ts, n=nRef, rtol=1e-6, atol=1e-12)
    Uf = np.interp(ts, m[:, 0], m[:, 3])
    Us = spatial.pipeSteady(p, G)["Ubar"]
    d = np.abs(Uf - r["Ubar"]) / Us
    up = ts <= t1 + 1e-12
    return {"t": ts, "Ufoam": Uf, "Uref": r["Ubar"], "Us": Us, "errStartup": float(d[up].max()),
            "errReversal": float(d[~up].max()) if (~up).any() else np.nan}
