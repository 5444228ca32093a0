"""The spatial tutorials (cases/couetteTransient, channel, wideGapCouette) as parameterised runs.

    runCase("channel", dest, "G=1", "n=20")

copies the tutorial to dest, sets the entries that the settings change (with
PyFoam, foamcase.setEntries), runs blockMesh, pimpleFoam (on np ranks) and,
for a reversal by flipping the velocity, the second stage.  Every key and its
default is in DEFAULTS; the shipped tutorials are these defaults, written out
(pytests/test_tutorials.py checks that).  Derived entries (time step, end
time, wall-speed tables, initial microstructure) are computed here.  Reduced
units: nu = PiStar = 1, so gammaDot_r = gammaDot.
"""
import math
import shutil
import time
from pathlib import Path

import numpy as np

from . import spatial
from .params import Parameters, checkEntry, toCoeffsDict
from .foamcase import (tutorials, copyCase, editDictionary, setEntries, coeffsEntries, symmStr, run, runAllrun, readField,
                       writeInternalField, cellCentres, latestTime)

COMMON = dict(phi=0.56, jamming="stop", chiMax=1e4, integration="exact", advection="on",
              stabilisation=1, wallGradient="linear",
              model="shearThickening", nu=1.0,
              nn0="steady", writes=1, ddt="Euler", np=1, nOuter=1, outerTol=1e-9,
              regularisation="none", gammaXi=0.005, ell=0.0)

DEFAULTS = {
    # gap h, wall speed gr*h; start-up for strain1, then (strain2 > 0) reversal
    "couetteTransient": dict(gr=0.1, h=0.1, n=20, strain1=3.0, strain2=0.0, stepsPerStrain=200, ramp=0.0,
                             reversal="table", nn0="iso"),
    # inner radius R1 rotating at Omega, outer R2 fixed; time in units of
    # 1/Omega: t1 before the (optional) reversal, t2 after it (t1 None: until
    # strain 5 at the outer wall); mesh=wedge: axisymmetric, one cell of
    # `wedge` degrees in theta; mesh=annulus: the full 2D annulus, nTheta around
    "wideGapCouette": dict(Omega=0.1, R1=1.0, R2=2.0, n=20, nTheta=96, t1=None, t2=0.0,
                           mesh="wedge", wedge=2.0, grading=1.0, stepsPerUnit=200, reversal="flip",
                           U0="steady"),
    # walls at y = 0 and 2h, driving force G along x; run for nDiff
    # momentum-diffusion times of the zero-rate viscosity
    "channel": dict(G=10.0, h=1.0, n=40, nDiff=12.0, stepsPerDiff=40, nn0="steady"),
}
SPLIT = {"couetteTransient": "(1 {} 1)", "wideGapCouette": "({} 1 1)", "channel": "(1 {} 1)"}  # across the gap


def fmt(x):
    return repr(float(x))


def settings(kind, *argv):
    """The settings of a run: DEFAULTS[kind] changed by 'key=value' strings."""
    s = dict(COMMON)
    s.update(DEFAULTS[kind])
    for a in argv:
        k, _, v = a.partition("=")
        if k not in s:
            raise ValueError(f"{kind}: unknown key '{k}'; known: {sorted(s)}")
        try:
            s[k] = float(v)
        except ValueError:
            s[k] = v
    for k in ("n", "writes", "np"):
        s[k] = int(s[k])
    return s


def initialNN(s, Lhat):
    """Initial <nn>: steady state of the flow Lhat, its isotropic trace, or zero."""
    p = spatial.params(s["phi"], s["jamming"], s["chiMax"])
    if s["nn0"] == "steady":
        return spatial.steadyNN(p, Lhat)
    if s["nn0"] == "iso":
        return spatial.isoNN(p)
    if s["nn0"] == "zero":
        return np.zeros((3, 3))
    raise ValueError(f"nn0 must be steady, iso or zero, not {s['nn0']}")


def commonEntries(s, endTime, deltaT, start=0.0):
    """{file: {entry: value}} that every spatial tutorial shares."""
    reg = checkEntry("regularisation", s["regularisation"]) != "none"
    p = Parameters(phi=float(s["phi"]), chiMax=float(s["chiMax"]) if checkEntry("jamming", s["jamming"]) == "limit"
                   else None, **(dict(gammaXi=float(s["gammaXi"]), ell=float(s["ell"])) if reg else {}))
    coeffs = dict.fromkeys(("chiMax", "gammaXi", "ell"))    # absent unless the model needs them
    coeffs.update(toCoeffsDict(p))
    if not p.regularised:
        coeffs["regularisation"] = None                     # absent from the published tutorials
    options = dict(integration=s["integration"], advection=s["advection"], stabilisation=float(s["stabilisation"]),
                   # absent from the tutorials: linear is the library's default
                   wallGradient=None if s["wallGradient"] == "linear" else s["wallGradient"])
    coeffs.update({k: v if v is None else checkEntry(k, v) for k, v in options.items()})
    # runTime writeControl counts from the start time of the run (stage 2 of a flip)
    return {"system/controlDict": {"endTime": float(endTime), "deltaT": float(deltaT),
                                   "writeInterval": (endTime - start) / s["writes"]},
            "constant/turbulenceProperties": {"laminar/laminarModel": s["model"], **coeffsEntries(**coeffs)},
            "constant/transportProperties": {"nu": float(s["nu"])},
            "system/fvSchemes": {"ddtSchemes/default": s["ddt"]},
            "system/fvSolution": {"PIMPLE/nOuterCorrectors": int(s["nOuter"]),
                                  "PIMPLE/residualControl/U/tolerance": float(s["outerTol"])}}


def blocks(cells, grading="(1 1 1)"):
    return f"(hex (0 1 2 3 4 5 6 7) {cells} simpleGrading {grading})"


# ------------------------------------------------------------------ Couette
def couetteTransient(s, stage=1):
    gr, h = s["gr"], s["h"]
    dt = 1.0 / (gr * s["stepsPerStrain"])
    t1, t2 = s["strain1"] / gr, s["strain2"] / gr
    U = gr * h
    # reversal=table: the wall speed follows the table only (a linear ramp over
    # strain `ramp`, at least one step) and the momentum transient is left to
    # the coupled solver.  reversal=flip: stop at t1, negate U and restart
    # (stage 2); its first steps are off by O(1) since the flux-consistent
    # gradient (b3f16a1), kept for comparison.
    if t2 > 0:
        tr = max(s["ramp"] / gr, dt)
        table = f"((0 ({fmt(U)} 0 0)) ({fmt(t1)} ({fmt(U)} 0 0)) ({fmt(t1 + tr)} ({fmt(-U)} 0 0)))"
    else:
        table = f"((0 ({fmt(U)} 0 0)) (1e30 ({fmt(U)} 0 0)))"
    flip = t2 > 0 and s["reversal"] == "flip"
    e = commonEntries(s, t1 if flip and stage == 1 else t1 + t2, dt, t1 if flip and stage == 2 else 0.0)
    e["system/blockMeshDict"] = {"scale": float(h), "blocks": blocks(f"(1 {s['n']} 1)")}
    e["0/U"] = {"boundaryField/top/uniformValue": "table " + table}
    e["0/nn"] = {"internalField": "uniform " + symmStr(initialNN(s, spatial.shearL(1.0)))}
    return e, (t1 if flip else None)


# ------------------------------------------------------------------ channel
def channelSetFields(case, A0, h):
    """setFieldsDict: A0 in the lower half, its mirror image (du/dy < 0) above y = h."""
    A1 = np.array(A0, float)
    A1[0, 1] = A1[1, 0] = -A1[0, 1]
    with editDictionary(Path(case) / "system" / "setFieldsDict") as f:
        f["defaultFieldValues"][2] = symmStr(A0)
        box = f["regions"][1]
        box["box"][0] = f"(-1e9 {fmt(h)} -1e9)"
        box["fieldValues"][2] = symmStr(A1)


def channel(s, stage=1):
    G, h = s["G"], s["h"]
    p = spatial.params(s["phi"], s["jamming"], s["chiMax"])
    nu0 = s["nu"] * (1 + spatial.etaZero(p)) if s["model"] == "shearThickening" else s["nu"]
    tau = 4 * h * h / (math.pi ** 2 * nu0)  # slowest momentum mode, zero-rate viscosity
    e = commonEntries(s, s["nDiff"] * tau, tau / s["stepsPerDiff"])
    e["system/blockMeshDict"] = {"scale": 2 * float(h), "blocks": blocks(f"(1 {s['n']} 1)")}
    e["constant/fvOptions"] = {"pressureGradient/injectionRateSuSp/U": f"(({fmt(G)} 0 0) 0)"}
    return e, None


# ----------------------------------------------------------------- wide gap
def annulusBlockMesh(R1, R2, nr, nq, dz=0.1):
    """Full annulus, four quadrant blocks with arc edges: nr radial, nq per quadrant."""
    ang = [0.5 * math.pi * k for k in range(4)]
    pts = []
    for z in (0.0, dz):
        for a in ang:
            pts += [(R1 * math.cos(a), R1 * math.sin(a), z), (R2 * math.cos(a), R2 * math.sin(a), z)]
    V = lambda k, outer, top: 8 * top + 2 * (k % 4) + outer  # noqa: E731
    blk, edges, inner, outer, fb = [], [], [], [], []
    for k in range(4):
        a, b = k, k + 1
        blk.append(f"hex ({V(a,0,0)} {V(a,1,0)} {V(b,1,0)} {V(b,0,0)} {V(a,0,1)} {V(a,1,1)} {V(b,1,1)} {V(b,0,1)})"
                   f" ({nr} {nq} 1) simpleGrading (1 1 1)")
        am = 0.5 * math.pi * (k + 0.5)
        for o, R in ((0, R1), (1, R2)):
            for top in (0, 1):
                edges.append(f"arc {V(a,o,top)} {V(b,o,top)} ({fmt(R*math.cos(am))} {fmt(R*math.sin(am))} {fmt(top*dz)})")
        inner.append(f"({V(a,0,0)} {V(a,0,1)} {V(b,0,1)} {V(b,0,0)})")
        outer.append(f"({V(a,1,0)} {V(b,1,0)} {V(b,1,1)} {V(a,1,1)})")
        fb.append(f"({V(a,0,0)} {V(b,0,0)} {V(b,1,0)} {V(a,1,0)})")
        fb.append(f"({V(a,0,1)} {V(a,1,1)} {V(b,1,1)} {V(b,0,1)})")
    P = "\n    ".join(f"({fmt(x)} {fmt(y)} {fmt(z)})" for x, y, z in pts)
    return ("FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }\n"
            "// full annulus about z, empty front/back (shearthickening.cases.annulusBlockMesh)\n"
            f"scale 1;\nvertices\n(\n    {P}\n);\nblocks\n(\n    " + "\n    ".join(blk) + "\n);\n"
            "edges\n(\n    " + "\n    ".join(edges) + "\n);\nboundary\n(\n"
            f"    inner {{ type wall; faces ({' '.join(inner)}); }}\n"
            f"    outer {{ type wall; faces ({' '.join(outer)}); }}\n"
            f"    frontAndBack {{ type empty; faces ({' '.join(fb)}); }}\n);\n")


def wedgeBlockMesh(R1, R2, nr, deg, grading=1.0, dz=0.1):
    """Axisymmetric wedge about z: radial x, azimuthal y (out of the wedge plane), empty z.

    The vertices sit at R/cos(a) so that the flat wall faces have their centres
    at R1 and R2 (the walls are chords of one cell)."""
    a = math.radians(0.5 * deg)
    pts = []
    for z in (0.0, dz):
        for R, sg in ((R1, -1), (R2, -1), (R2, 1), (R1, 1)):
            Rv = R / math.cos(a)
            pts.append((Rv * math.cos(a), sg * Rv * math.sin(a), z))
    P = "\n    ".join(f"({fmt(x)} {fmt(y)} {fmt(z)})" for x, y, z in pts)
    return ("FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }\n"
            f"// {deg:g} degree wedge about z, empty in z; vertices at R/cos(wedge/2), so that the\n"
            "// flat wall faces are centred at R1 and R2 (shearthickening.cases.wedgeBlockMesh)\n"
            f"scale 1;\nvertices\n(\n    {P}\n);\n"
            f"blocks\n(\n    hex (0 1 2 3 4 5 6 7) ({nr} 1 1) simpleGrading ({fmt(grading)} 1 1)\n);\n"
            "edges ();\nboundary\n(\n"
            "    inner { type wall; faces ((0 4 7 3)); }\n"
            "    outer { type wall; faces ((1 2 6 5)); }\n"
            "    wedgeMinus { type wedge; faces ((0 1 5 4)); }\n"
            "    wedgePlus { type wedge; faces ((3 7 6 2)); }\n"
            "    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }\n);\n")


def wideGapBlockMesh(s):
    if s["mesh"] == "wedge":
        return wedgeBlockMesh(s["R1"], s["R2"], s["n"], s["wedge"], s["grading"])
    if s["mesh"] == "annulus":
        return annulusBlockMesh(s["R1"], s["R2"], s["n"], int(s["nTheta"]) // 4)
    raise ValueError(f"mesh must be wedge or annulus, not {s['mesh']}")


def wideGapNu(s):
    """The solvent nu of the steady profile (the tutorial's PiStar is 1; for the Stokes twin
    the thickened profile at nu = 1 is only a start)."""
    return s["nu"] if s["model"] == "shearThickening" else None


def wideGapT1(s):
    """Time (units of 1/Omega) to steady state: strain 5 at the outer wall, the slowest shear."""
    if s["t1"] is not None:
        return s["t1"]
    sol = spatial.wideGapSteady(spatial.params(s["phi"], s["jamming"], s["chiMax"]), s["Omega"], s["R1"], s["R2"],
                                wideGapNu(s))
    return max(5.0 / max(sol["gdot"][-1], 1e-12), 0.5) * s["Omega"]


def wideGapCouette(s, stage=1):
    Om = s["Omega"]
    dt = 1.0 / (Om * s["stepsPerUnit"])
    t1, t2 = wideGapT1(s) / Om, s["t2"] / Om
    if t2 > 0:
        table = f"((0 {fmt(Om)}) ({fmt(t1)} {fmt(Om)}) ({fmt(t1 + dt)} {fmt(-Om)}))"
    else:
        table = f"((0 {fmt(Om)}) (1e30 {fmt(Om)}))"
    flip = t2 > 0 and s["reversal"] == "flip"
    e = commonEntries(s, t1 if flip and stage == 1 else t1 + t2, dt, t1 if flip and stage == 2 else 0.0)
    # the initial fields are written per cell once the mesh exists (wideGapInitialFields)
    e["0/U"] = {"internalField": "uniform (0 0 0)", "boundaryField/inner/omega": "table " + table}
    e["0/nn"] = {"internalField": "uniform (0 0 0 0 0 0)"}
    return e, (t1 if flip else None)


def wideGapInitialFields(case, s):
    """Steady shear <nn> rotated to each cell's polar frame and (U0=steady) the
    reference's steady u_theta(r): the impulsive start from rest is not
    survived by the explicit stress coupling."""
    p = spatial.params(s["phi"], s["jamming"], s["chiMax"])
    C = cellCentres(case, "0")
    # at theta = 0, u_theta = u_y(x) and r d(omega)/dr < 0: L = -e_y e_x
    A0 = initialNN(s, -spatial.shearL(1.0, flow=1, grad=0))
    th = np.arctan2(C[:, 1], C[:, 0])
    c, sn = np.cos(th), np.sin(th)
    R = np.zeros((th.size, 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -sn, sn, c, 1
    writeInternalField(Path(case) / "0" / "nn", R @ A0 @ np.swapaxes(R, 1, 2), "symmTensor")
    if s["U0"] == "steady":
        sol = spatial.wideGapSteady(p, s["Omega"], s["R1"], s["R2"], wideGapNu(s))
        u = spatial.interpProfile(np.hypot(C[:, 0], C[:, 1]), sol["r"], sol["u"])
        writeInternalField(Path(case) / "0" / "U", np.stack([-u * sn, u * c, 0 * u], axis=1), "vector")


ENTRIES = {"couetteTransient": couetteTransient, "channel": channel, "wideGapCouette": wideGapCouette}


# --------------------------------------------------------------------- run
def setup(kind, case, s, stage=1):
    """Set the entries of settings s in a copy of the tutorial; returns flipAt (or None)."""
    e, flipAt = ENTRIES[kind](s, stage)
    if stage == 2:  # a restart from t1: only the run's end and writing change
        e = {"system/controlDict": e["system/controlDict"]}
    for f, entries in e.items():
        setEntries(Path(case) / f, entries)
    if stage == 1 and kind == "wideGapCouette":
        (Path(case) / "system" / "blockMeshDict").write_text(wideGapBlockMesh(s))
    if stage == 1 and kind == "channel":  # lower half: du/dy > 0
        channelSetFields(case, initialNN(s, spatial.shearL(1.0)), s["h"])
    if s["np"] > 1:
        setEntries(Path(case) / "system" / "decomposeParDict",
                   {"numberOfSubdomains": s["np"], "coeffs/n": SPLIT[kind].format(s["np"])})
    return flipAt


def flipU(timeDir):
    """Negate the internal velocity; drop the stored flux, which would still carry the
    old direction (the flux-consistent gradient and convection use it)."""
    U = readField(Path(timeDir) / "U")
    writeInternalField(Path(timeDir) / "U", -U, "vector")
    (Path(timeDir) / "phi").unlink(missing_ok=True)


def solve(case, np_, log, timeout):
    """pimpleFoam, serial or on np_ ranks (decomposed, then reconstructed); wall seconds."""
    if np_ > 1:
        run("decomposePar -force > log.decomposePar 2>&1", case, timeout=timeout)
    t0 = time.perf_counter()
    cmd = f"mpirun --allow-run-as-root --oversubscribe -np {np_} pimpleFoam -parallel" if np_ > 1 else "pimpleFoam"
    r = run(f"{cmd} > {log} 2>&1", case, check=False, timeout=timeout)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f"pimpleFoam failed in {case} (exit {r.returncode}):\n"
                           + (Path(case) / log).read_text()[-3000:])
    if np_ > 1:
        run("reconstructPar > log.reconstructPar 2>&1", case, timeout=timeout)
    return wall


def runCase(kind, dest, *argv, timeout=900, edit=None):
    """Copy cases/<kind> to dest, apply the 'key=value' settings (then edit(case), if
    given, e.g. foamcase.pasteCoeffs) and run it.

    Returns (dest, seconds in pimpleFoam, seconds in all)."""
    t0 = time.perf_counter()
    s = settings(kind, *argv)
    case = copyCase(tutorials() / kind, dest)
    flipAt = setup(kind, case, s)
    if edit is not None:
        edit(case)
    run("blockMesh > log.blockMesh 2>&1", case, timeout=timeout)
    if kind == "channel":
        run("setFields > log.setFields 2>&1", case, timeout=timeout)
    if kind == "wideGapCouette":
        wideGapInitialFields(case, s)
    solver = solve(case, s["np"], "log.pimpleFoam", timeout)
    if flipAt is not None:  # reversal by flipping U at t1, then stage 2
        flipU(case / latestTime(case))
        setup(kind, case, s, stage=2)
        if s["np"] > 1:
            run("rm -rf processor*", case)
        solver += solve(case, s["np"], "log.pimpleFoam.2", timeout)
    return case, solver, time.perf_counter() - t0


# --------------------------------------------------------------------- pipe
def pipeCase(dest, G=10.0, n=20, deltaT=1.6e-4, t1=0.04, t2=None, np_=1, grading=1.0, **coeffs):
    """Copy cases/pipe to dest: n radial cells (grading: blockMesh's expansion ratio, wall
    cell over axis cell), body force G up to t1, then -G up to t2 (t2 None: no reversal,
    the run ends at t1); coeffs go to shearThickeningCoeffs."""
    dest = copyCase(tutorials() / "pipe", dest)
    shutil.rmtree(dest / "0")  # the tutorial's Allrun restores it
    setEntries(dest / "system" / "blockMeshDict", {"blocks": blocks(f"({int(n)} 1 1)", f"({fmt(grading)} 1 1)").replace(
        "(0 1 2 3 4 5 6 7)", "(0 1 2 0 3 4 5 3)")})
    ts = t1 + 0.5 * deltaT if t2 is not None else 1e30  # the switch half a step after t1, as in the tutorial
    setEntries(dest / "constant" / "fvOptions", {
        "drivingForce/duration": ts, "drivingForce/injectionRateSuSp/U": f"((0 0 {float(G)!r}) 0)",
        "reversedForce/timeStart": ts, "reversedForce/injectionRateSuSp/U": f"((0 0 {-float(G)!r}) 0)"})
    setEntries(dest / "system" / "controlDict", {"deltaT": float(deltaT),
                                                 "endTime": float(t2 if t2 is not None else t1),
                                                 "writeInterval": float(t1)})
    if coeffs:
        setEntries(dest / "constant" / "turbulenceProperties", coeffsEntries(**coeffs))
    setEntries(dest / "system" / "decomposeParDict", {"numberOfSubdomains": np_, "coeffs/n": f"({np_} 1 1)"})
    return dest


def runPipe(case, np_=1, check=True):
    """Allrun (serial) or the same steps on np_ ranks; returns (returncode, log text, seconds)."""
    rc, log, sec = runAllrun(case, np_)
    if check and rc != 0:
        raise RuntimeError(f"pipe run failed in {case}:\n{log[-4000:]}")
    return rc, log, sec
