#!/usr/bin/env python3
"""Write system/caseSettings (and setFieldsDict where needed) for the spatial cases.

    casesetup.py <kind> <caseDir> [key=value ...]

kind: couetteTransient | wideGapCouette | channel.  Every key and its default
is in DEFAULTS below; derived entries (time step, end time, wall-speed
tables, initial microstructure) are computed here so that the case files
only hold $-macros.  Reduced units: nu = PiStar = 1, so gammaDot_r = gammaDot.
"""
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from shearthickening import spatial as ref  # noqa: E402

COMMON = dict(phi=0.56, jamming="stop", chiMax=1e4, integration="exact", advection="on",
              stabilisation=1, gradient="fluxConsistent", stencil="wide", model="shearThickening", nu=1.0, nn0="steady", writes=1,
              ddt="Euler", np=1, nOuter=1, outerTol=1e-9)

DEFAULTS = {
    # gap h, wall speed gr*h; start-up for strain1, then (strain2 > 0) reversal
    "couetteTransient": dict(gr=0.1, h=0.1, n=20, strain1=3.0, strain2=0.0, stepsPerStrain=200, ramp=0.0,
                             reversal="table", stage=1,
                             nn0="iso"),
    # inner radius R1 rotating at Omega, outer R2 fixed; sector of dtheta degrees;
    # time in units of 1/Omega: tEnd1 = turns of Omega*t before (optional) reversal
    # mesh=wedge (default): axisymmetric, one cell of `wedge` degrees in theta
    # (wedge patches), one in z (empty); mesh=annulus: full 2D annulus, nTheta around
    "wideGapCouette": dict(Omega=0.1, R1=1.0, R2=2.0, n=20, nTheta=96, t1=None, t2=0.0,
                           mesh="wedge", wedge=2.0, grading=1.0,
                           stepsPerUnit=200, reversal="flip", stage=1,
                           U0="steady"),
    # walls at y = 0 and 2h, pressure gradient G along x; run for nDiff
    # momentum-diffusion times of the zero-rate viscosity
    "channel": dict(G=10.0, h=1.0, n=40, nDiff=12.0, stepsPerDiff=40, nn0="steady"),
}


def fmt(x):
    return repr(float(x))


def vecStr(v):
    return "(" + " ".join(fmt(c) for c in v) + ")"


def symmStr(A):
    return "(" + " ".join(fmt(A[i, j]) for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))) + ")"


def parse(argv, kind):
    s = dict(COMMON)
    s.update(DEFAULTS[kind])
    for a in argv:
        k, _, v = a.partition("=")
        if k not in s:
            raise SystemExit(f"casesetup: unknown key '{k}' for {kind}; known: {sorted(s)}")
        try:
            s[k] = float(v) if "." in v or "e" in v.lower() or v.lstrip("-").isdigit() else v
        except ValueError:
            s[k] = v
    for k in ("n", "writes", "np"):
        s[k] = int(s[k])
    return s


def initialNN(s, Lhat):
    """Initial <nn>: steady state of the flow Lhat, its isotropic trace, or zero."""
    p = ref.params(s["phi"], s["jamming"], s["chiMax"])
    if s["nn0"] == "steady":
        return ref.steadyNN(p, Lhat)
    if s["nn0"] == "iso":
        return ref.isoNN(p)
    if s["nn0"] == "zero":
        return np.zeros((3, 3))
    raise SystemExit(f"casesetup: nn0 must be steady, iso or zero, not {s['nn0']}")


def common(s, endTime, deltaT, start=0.0):
    # runTime writeControl counts from the start time of the run (stage 2 restarts)
    wi = (endTime - start) / s["writes"]
    return (f"endTime {fmt(endTime)}; deltaT {fmt(deltaT)}; writeInterval {fmt(wi)};\n"
            f"model {s['model']}; nu {fmt(s['nu'])}; phi {fmt(s['phi'])};\n"
            f"jamming {s['jamming']}; chiMax {fmt(s['chiMax'])}; integration {s['integration']};\n"
            f"advection {s['advection']}; stabilisation {fmt(s['stabilisation'])}; ddt {s['ddt']};\n"
            f"velocityGradient {s['gradient']}; stabilisationStencil {s['stencil']};\n"
            f"nProcs {s['np']}; nOuter {int(s['nOuter'])}; outerTol {fmt(s['outerTol'])};\n")


def couetteTransient(s):
    gr, h = s["gr"], s["h"]
    dt = 1.0 / (gr * s["stepsPerStrain"])
    t1 = s["strain1"] / gr
    t2 = s["strain2"] / gr
    U = gr * h
    # reversal=table (default): the wall speed follows the table only (a linear
    # ramp over strain `ramp`, at least one step); the momentum transient is
    # left to the coupled solver (diverged before the flux-consistent gradient,
    # b3f16a1).  reversal=flip: the run stops at t1, Allrun negates U (the
    # Stokes-limit response to the wall) and restarts: stage 2; since b3f16a1
    # its first steps are off by O(1) (kept for comparison).
    flip = t2 > 0 and s["reversal"] == "flip"
    if t2 > 0:
        tr = max(s["ramp"] / gr, dt)
        table = f"((0 ({fmt(U)} 0 0)) ({fmt(t1)} ({fmt(U)} 0 0)) ({fmt(t1 + tr)} ({fmt(-U)} 0 0)))"
    else:
        table = f"((0 ({fmt(U)} 0 0)) (1e30 ({fmt(U)} 0 0)))"
    A0 = initialNN(s, ref.shearL(1.0))
    end = t1 if flip and int(s["stage"]) == 1 else t1 + t2
    return (f"h {fmt(h)}; nCells {s['n']}; Utable {table};\nnn0 {symmStr(A0)};\n"
            f"flipAt {fmt(t1) if flip else -1};\n"
            + common(s, end, dt, t1 if flip and int(s["stage"]) == 2 else 0.0))


def annulusBlockMesh(R1, R2, nr, nq, dz=0.1):
    """Full annulus, four quadrant blocks with arc edges: nr radial, nq per quadrant."""
    ang = [0.5 * math.pi * k for k in range(4)]
    pts = []
    for z in (0.0, dz):
        for a in ang:
            pts += [(R1 * math.cos(a), R1 * math.sin(a), z), (R2 * math.cos(a), R2 * math.sin(a), z)]
    V = lambda k, outer, top: 8 * top + 2 * (k % 4) + outer  # noqa: E731
    blocks, edges, inner, outer, fb = [], [], [], [], []
    for k in range(4):
        a, b = k, k + 1
        blocks.append(f"hex ({V(a,0,0)} {V(a,1,0)} {V(b,1,0)} {V(b,0,0)} {V(a,0,1)} {V(a,1,1)} {V(b,1,1)} {V(b,0,1)})"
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
            "// written by scripts/spatial/casesetup.py: full annulus, empty front/back\n"
            f"scale 1;\nvertices\n(\n    {P}\n);\nblocks\n(\n    " + "\n    ".join(blocks) + "\n);\n"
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
            f"// written by scripts/spatial/casesetup.py: {deg:g} degree wedge about z, empty in z\n"
            f"scale 1;\nvertices\n(\n    {P}\n);\n"
            f"blocks\n(\n    hex (0 1 2 3 4 5 6 7) ({nr} 1 1) simpleGrading ({fmt(grading)} 1 1)\n);\n"
            "edges ();\nboundary\n(\n"
            "    inner { type wall; faces ((0 4 7 3)); }\n"
            "    outer { type wall; faces ((1 2 6 5)); }\n"
            "    wedgeMinus { type wedge; faces ((0 1 5 4)); }\n"
            "    wedgePlus { type wedge; faces ((3 7 6 2)); }\n"
            "    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }\n);\n")


def wideGapCouette(s, case):
    R1, R2, Om = s["R1"], s["R2"], s["Omega"]
    # time in units of 1/Omega; steady after strain 5 at the outer wall
    # (slowest shear, from the steady reference) unless t1 is given
    dt = 1.0 / (Om * s["stepsPerUnit"])
    if s["t1"] is None:
        sol = ref.wideGapSteady(ref.params(s["phi"], s["jamming"], s["chiMax"]), Om, R1, R2)
        s["t1"] = max(5.0 / max(sol["gdot"][-1], 1e-12), 0.5) * Om
    t1 = s["t1"] / Om
    t2 = s["t2"] / Om
    flip = t2 > 0 and s["reversal"] == "flip"   # as in couetteTransient
    if t2 > 0:
        table = f"((0 {fmt(Om)}) ({fmt(t1)} {fmt(Om)}) ({fmt(t1 + dt)} {fmt(-Om)}))"
    else:
        table = f"((0 {fmt(Om)}) (1e30 {fmt(Om)}))"
    if s["mesh"] == "wedge":
        bm = wedgeBlockMesh(R1, R2, s["n"], s["wedge"], s["grading"])
        sector = math.radians(s["wedge"])
    elif s["mesh"] == "annulus":
        bm = annulusBlockMesh(R1, R2, s["n"], int(s["nTheta"]) // 4)
        sector = 2 * math.pi
    else:
        raise SystemExit(f"casesetup: mesh must be wedge or annulus, not {s['mesh']}")
    (Path(case) / "system" / "blockMeshDict").write_text(bm)
    # sector: angle the torque acts over (widegap_check); wall area = 2 R tan(sector/2) dz for the wedge
    return (f"R1 {fmt(R1)}; R2 {fmt(R2)}; nCells {s['n']};\nOmegaTable {table};\n"
            f"mesh {s['mesh']}; sector {fmt(sector)};\n"
            f"flipAt {fmt(t1) if flip else -1};\n"
            + common(s, t1 if flip and int(s["stage"]) == 1 else t1 + t2, dt,
                     t1 if flip and int(s["stage"]) == 2 else 0.0))


def wideGapInitNN(case, timeDir, s):
    """Steady shear state rotated to each cell's polar frame (needs 0/C)."""
    import foamio
    p = ref.params(s["phi"], s["jamming"], s["chiMax"])
    C = foamio.readField(Path(case) / timeDir / "C")
    # at theta = 0, u_theta = u_y(x) and r d(omega)/dr < 0: L = -e_y e_x
    A0 = initialNN(s, -ref.shearL(1.0, flow=1, grad=0))
    th = np.arctan2(C[:, 1], C[:, 0])
    c, sn = np.cos(th), np.sin(th)
    R = np.zeros((th.size, 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -sn, sn, c, 1
    A = R @ A0 @ np.swapaxes(R, 1, 2)
    foamio.writeInternalField(Path(case) / timeDir / "nn", A, "symmTensor")
    if s["U0"] == "steady":
        # the steady profile of the reference: the impulsive start from rest
        # is not survived by the explicit stress coupling (see README of case)
        sol = ref.wideGapSteady(p, s["Omega"], s["R1"], s["R2"])
        r = np.hypot(C[:, 0], C[:, 1])
        u = ref.interpProfile(r, sol["r"], sol["u"])
        U = np.stack([-u * sn, u * c, 0 * u], axis=1)
        foamio.writeInternalField(Path(case) / timeDir / "U", U, "vector")


def channel(s, case):
    G, h = s["G"], s["h"]
    p = ref.params(s["phi"], s["jamming"], s["chiMax"])
    nu0 = s["nu"] * (1 + ref.etaZero(p)) if s["model"] == "shearThickening" else s["nu"]
    tau = 4 * h * h / (math.pi ** 2 * nu0)  # slowest momentum mode, zero-rate viscosity
    dt = tau / s["stepsPerDiff"]
    A0 = initialNN(s, ref.shearL(1.0))  # lower half: du/dy > 0
    A1 = A0.copy()
    A1[0, 1] = A1[1, 0] = -A0[0, 1]     # upper half: the mirror image
    (Path(case) / "system" / "setFieldsDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object setFieldsDict; }\n"
        f"// written by casesetup.py: steady/mirrored <nn> in the two halves\n"
        f"defaultFieldValues ( volSymmTensorFieldValue nn {symmStr(A0)} );\n"
        f"regions ( boxToCell {{ box (-1e9 {fmt(h)} -1e9) (1e9 1e9 1e9);\n"
        f"    fieldValues ( volSymmTensorFieldValue nn {symmStr(A1)} ); }} );\n")
    return (f"h {fmt(h)}; twoH {fmt(2 * h)}; nCells {s['n']}; G {fmt(G)};\n"
            + common(s, s["nDiff"] * tau, dt))


def flipU(path):
    """Negate the internal velocity in place (boundary entries untouched)."""
    import re
    text = path.read_text()
    m = re.search(r"internalField\s+nonuniform\s+List<vector>\s*\d+\s*\(", text)
    if not m:
        raise SystemExit(f"flipU: no nonuniform internalField in {path}")
    depth, end = 1, m.end()
    while depth:  # the list's own closing bracket (short lists are on one line)
        depth += {"(": 1, ")": -1}.get(text[end], 0)
        end += 1
    body = re.sub(r"\(([^()]*)\)",
                  lambda v: "(" + " ".join(repr(-float(x)) for x in v.group(1).split()) + ")",
                  text[m.end():end - 1])
    path.write_text(text[:m.end()] + body + text[end - 1:])


def main(argv):
    if argv and argv[0] == "initNN":  # initNN <caseDir> <timeDir> [key=value]: wide gap
        wideGapInitNN(argv[1], argv[2], parse(argv[3:], "wideGapCouette"))
        return
    if argv and argv[0] == "flipU":   # flipU <timeDir>: negate the internal velocity
        flipU(Path(argv[1]) / "U")
        # the stored flux would still carry the old direction (the flux-consistent
        # velocity gradient and convection use it): let pimpleFoam rebuild it from U
        (Path(argv[1]) / "phi").unlink(missing_ok=True)
        return
    if len(argv) < 2 or argv[0] not in DEFAULTS:
        raise SystemExit(__doc__)
    kind, case = argv[0], Path(argv[1])
    s = parse(argv[2:], kind)
    text = {"couetteTransient": lambda: couetteTransient(s),
            "wideGapCouette": lambda: wideGapCouette(s, case),
            "channel": lambda: channel(s, case)}[kind]()
    dp = case / "system" / "decomposeParDict"
    if s["np"] > 1:  # split across the gap (the walls' normal direction)
        n = {"couetteTransient": "(1 %d 1)", "wideGapCouette": "(%d 1 1)", "channel": "(1 %d 1)"}[kind]
        dp.write_text("FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
                      f"numberOfSubdomains {s['np']};\nmethod simple;\n"
                      f"coeffs {{ n {n % s['np']}; }}\n")
    (case / "system" / "caseSettings").write_text(
        "// written by scripts/spatial/casesetup.py " + " ".join(argv[2:]) + "\n" + text)


if __name__ == "__main__":
    main(sys.argv[1:])
