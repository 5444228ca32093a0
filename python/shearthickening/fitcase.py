"""From a fit to a running OpenFOAM case (`shearthickening fit --case DIR`).

The case is in SI with OpenFOAM's kinematic units: nu = etaS/density, the
model's PiStar/density, and the fitted model's every entry
(params.toCoeffsDict: jamming points as fitted, jamming stop/limit with
chiMax, regularisation with gammaXi and ell).

* torque data (R1, R2, height): cases/wideGapCouette, the 2-degree wedge with
  20 cells across the gap at the data's radii, the inner cylinder at the
  chosen Omega; initial fields from the fitted model's steady state (<nn> of
  steady shear in each cell's polar frame, u_theta(r) of the reference's
  wide-gap solution), written on the mesh, which is therefore made here
  (blockMesh: needs OpenFOAM's environment). It runs to strain 5 at the outer
  wall, where the shear is slowest.
* otherwise: cases/couette, plane Couette over a gap (default 1 mm, 20 cells),
  top wall at rate x gap, from rest, to strain 10.

The rate (Omega) is the data's first point unless given. Writing the case
needs the checkout's environment (`. etc/bashrc`: the tutorials, and blockMesh
for the wide gap); `Allrun` in the case runs it, sourcing that checkout's
etc/bashrc unless STS_DIR is set; case.json holds what the fitted model
predicts there (wall shear stress [Pa], torque [N m]) and how to read it from
the case's output.
"""
import json
import math
import shutil
from pathlib import Path

import numpy as np

from . import cases, casecheck, foamcase, spatial
from .fitreport import kinematic
from .params import Parameters, toCoeffsDict

MAX_RE = 10.0   # wide gap: Reynolds number with the wall viscosity above which the wedge is not trusted
MODEL_KEYS = ("alpha", "chi0", "beta", "phi", "PiStar", "xiJ1", "xiJ2", "phiJ1", "phiJ2", "jamming", "chiMax",
              "regularisation", "gammaXi", "ell")
ALLRUN = """#!/bin/bash
# Written by `shearthickening fit --case`: {what}.
# Expected from the fitted model: {expect} (case.json).
cd "$(dirname "$0")" || exit 1
[ -n "$STS_DIR" ] || . {root}/etc/bashrc
[ -d constant/polyMesh ] || blockMesh > log.blockMesh 2>&1 || {{ tail log.blockMesh; exit 1; }}
pimpleFoam > log.pimpleFoam 2>&1 || {{ tail -30 log.pimpleFoam; exit 1; }}
echo "pimpleFoam: $(grep -c '^Time =' log.pimpleFoam) steps to t = {end:g} s; {report}"
"""


def coeffsEntries(p, density):
    """{entry: value} for shearThickeningCoeffs, every model entry (absent ones: None, removed)."""
    d = toCoeffsDict(kinematic(p, density))
    return {k: d.get(k) for k in MODEL_KEYS}


def _setModel(case, p, density):
    case = Path(case)
    foamcase.setEntries(case / "constant" / "turbulenceProperties", foamcase.coeffsEntries(**coeffsEntries(p, density)))
    foamcase.setEntries(case / "constant" / "transportProperties", {"nu": p.etaS / density})
    if p.regularised:   # xi is transported too: as nn is
        with foamcase.editDictionary(case / "system" / "fvSchemes") as d:
            div = d["divSchemes"]
            if "div(phi,xi)" not in div:
                div["div(phi,xi)"] = div["div(phi,nn)"]
        sol = case / "system" / "fvSolution"
        text = sol.read_text()
        if "xi" not in text:   # the solver settings of nn for xi (a regular expression of names)
            text = text.replace('"(U|nn)"', '"(U|nn|xi)"').replace('"(U|nn)Final"', '"(U|nn|xi)Final"')
            if "xi" not in text:
                raise ValueError(f"{sol}: no solver entry \"(U|nn)\" to extend to xi")
            sol.write_text(text)
    shutil.rmtree(case / "0.orig", ignore_errors=True)   # the fields are in 0


def _writeAllrun(case, what, expect, end, report):
    f = Path(case) / "Allrun"
    root = foamcase.tutorials().parent   # the checkout whose etc/bashrc is sourced now
    f.write_text(ALLRUN.format(what=what, expect=expect, root=root, end=end, report=report))
    f.chmod(0o755)
    (Path(case) / "Allclean").unlink(missing_ok=True)   # the tutorial's would remove the shipped mesh


def couette(p, density, dest, rate, gap=1e-3, nCells=20):
    """Plane Couette at `rate` [1/s] over `gap` [m]: the fitted model from rest to strain 10, or
    longer where the start-up's momentum diffusion is slower: 25 of its e-folding times
    gap^2/(pi^2 nu0) at the Newtonian plateau's nu0 = nu (1 + eta_r(0)) (the thickened
    viscosity only shortens it), 1e-11 of the start-up left."""
    from .fit import steadyShear
    eta = lambda g: 1 + steadyShear(p, np.array([g * p.etaS / p.PiStar]))[0]["eta_r"][0, 0]
    nu0 = p.etaS / density * eta(1e-9 * p.PiStar / p.etaS)
    strain = max(10.0, 25 * gap ** 2 / (math.pi ** 2 * nu0) * rate)
    case = foamcase.couetteCase(dest, rate * gap, nCells=nCells, strainPerStep=0.005 * gap, strain=strain * gap)
    foamcase.setEntry(case / "system" / "blockMeshDict", "scale", repr(float(gap)))
    _setModel(case, p, density)
    tau = p.etaS * rate * eta(rate)
    end = strain / rate
    info = {"kind": "couette", "rate_1_s": rate, "gap_m": gap, "density_kg_m3": density, "endTime_s": end,
            "wall_shear_stress_Pa": float(tau),
            "read": "density x |wallShearStress| (postProcessing/wallShearStress/0/wallShearStress.dat, x "
                    "component) on top and bottom"}
    _writeAllrun(case, f"plane Couette, gap {gap:g} m, {nCells} cells, top wall at {rate * gap:g} m/s "
                 f"(rate {rate:g} 1/s), from rest to strain {strain:.4g}", f"wall shear stress {tau:.6g} Pa "
                 f"(kinematic {tau / density:.6g} m^2/s^2)", end,
                 "wall shear stress (kinematic) at the end: $(tail -1 postProcessing/wallShearStress/0/"
                 "wallShearStress.dat)")
    (case / "case.json").write_text(json.dumps(info, indent=2) + "\n")
    return case, info


def _reduced(p):
    """The same model in reduced units (etaS = PiStar = 1): the wide-gap profile solver's."""
    kw = {k: getattr(p, k) for k in ("phi", "alpha", "chi0", "beta", "gammaXi", "ell")}
    jam = dict(phiJ1=p.phiJ1, phiJ2=p.phiJ2) if p.phiJ1 is not None else dict(xiJ1=p.xiJ1, xiJ2=p.xiJ2)
    chiMax = p.chiMax
    return Parameters(etaS=1.0, PiStar=1.0, chiMax=chiMax, **kw, **jam)


def wideGap(p, density, dest, Omega, R1, R2, height, nCells=20, stepsPerUnit=200):
    """The wedge at the data's radii, inner cylinder at Omega [rad/s], from the fitted steady state."""
    scale = p.PiStar / p.etaS            # reduced rate -> 1/s
    sol = spatial.wideGapSteady(_reduced(p), Omega / scale, R1, R2)
    t1 = 5.0 / (sol["gdot"][-1] * scale)   # strain 5 at the outer wall [s]
    case = foamcase.copyCase(foamcase.tutorials() / "wideGapCouette", dest)
    s = cases.settings("wideGapCouette", *(f"{k}={float(v)!r}" for k, v in (
        ("Omega", Omega), ("R1", R1), ("R2", R2), ("t1", t1 * Omega), ("stepsPerUnit", stepsPerUnit),
        ("nu", p.etaS / density))), f"n={int(nCells)}")
    cases.setup("wideGapCouette", case, s)
    _setModel(case, p, density)
    foamcase.run("blockMesh > log.blockMesh 2>&1", case)
    C = foamcase.cellCentres(case, "0")
    (case / "0" / "C").unlink()
    th = np.arctan2(C[:, 1], C[:, 0])
    c, sn = np.cos(th), np.sin(th)
    R = np.zeros((th.size, 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -sn, sn, c, 1
    A0 = spatial.steadyNN(p, -spatial.shearL(1.0, flow=1, grad=0))   # at theta = 0: L = -e_y e_x
    foamcase.writeInternalField(case / "0" / "nn", R @ A0 @ np.swapaxes(R, 1, 2), "symmTensor")
    u = spatial.interpProfile(np.hypot(C[:, 0], C[:, 1]), sol["r"], sol["u"]) * scale
    foamcase.writeInternalField(case / "0" / "U", np.stack([-u * sn, u * c, 0 * u], axis=1), "vector")
    T = float(spatial.wideGapTorque(p, [Omega], R1, R2, height)[0])
    wedge = float(s["wedge"])
    etaWall = T / (2 * math.pi * R1 ** 2 * height) / (sol["gdot"][0] * scale)
    Re = density * Omega * R1 * (R2 - R1) / etaWall
    warn = [] if Re <= MAX_RE else [
        f"the case's Reynolds number rho Omega R1 (R2 - R1) / eta_wall is {Re:.3g}: above {MAX_RE:g} the wedge "
        f"grows an odd-even radial velocity and its torque departs from the model's (measured, 20 cells: "
        f"-0.1 % at Re 1.1, -0.03 % at 11, +1.9 % at 110, +45 % at 1100); run it at a smaller Omega "
        f"(--case-at) to compare with the fit"]
    info = {"kind": "wideGap", "Omega_rad_s": Omega, "R1_m": R1, "R2_m": R2, "height_m": height,
            "density_kg_m3": density, "endTime_s": t1, "torque_Nm": T, "reynolds": Re, "warnings": warn,
            "wedge_deg": wedge, "depth_m": casecheck.DEPTH,
            "read": "torque = density x (-z moment on inner, postProcessing/torque/0/moment.dat) x "
                    "pi/tan(wedge_deg/2) x height_m/depth_m (shearthickening.fitcase.torqueOf)"}
    _writeAllrun(case, f"wide-gap Couette, R1 {R1:g} m, R2 {R2:g} m, {wedge:g}-degree wedge of depth "
                 f"{casecheck.DEPTH:g} m, {nCells} cells, inner cylinder at {Omega:g} rad/s, from the "
                 f"fitted steady state to strain 5 at the outer wall", f"torque {T:.6g} N m on height "
                 f"{height:g} m", t1, "inner-wall moment at the end: $(tail -1 postProcessing/torque/0/moment.dat)")
    (case / "case.json").write_text(json.dumps(info, indent=2) + "\n")
    return case, info


def wedgeToCylinder(info):
    """Factor from the wedge's kinematic z-moment to the cylinder's torque: the wall is a flat
    face of width 2 R tan(wedge/2) centred at R (cases.wedgeBlockMesh), the cylinder's 2 pi R."""
    half = math.radians(0.5 * info["wedge_deg"])
    return info["density_kg_m3"] * math.pi / math.tan(half) * info["height_m"] / info["depth_m"]


def torqueOf(case):
    """The torque [N m] on the inner cylinder at the end of a wide-gap case (case.json's reading)."""
    info = json.loads((Path(case) / "case.json").read_text())
    M = foamcase.readSeries(case, "torque", "moment.dat")
    return -M[-1, 3] * wedgeToCylinder(info)


def write(res, data, density, dest, at=None, gap=1e-3):
    """The case for a fit's data: wide gap for torque data, else plane Couette; at: the rate
    (1/s) or Omega (rad/s), default the data's first point."""
    p = res.params
    if data.torque is not None:
        Om = float(at if at is not None else data.torque.Omega[0])
        return wideGap(p, density, dest, Om, data.R1, data.R2, data.height)
    if data.flow is not None:
        first = data.flow.rate[0]
    elif data.normal is not None:
        first = data.normal.rate[0]
    else:
        first = float(np.min(data.reversal.rate))
    rate = float(at if at is not None else first)
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"--case-at {rate}: must be > 0")
    return couette(p, density, dest, rate, gap)
