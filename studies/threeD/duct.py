"""Fully developed pressure-driven flow in a square duct with the 3D option (issue 27, item 3).

The cross-section 0 <= y, z <= 1 has walls on all four sides; x is one cyclic cell, so the flow
is U_x(y, z) plus the secondary flow the normal stresses drive, with a 3D velocity gradient (the
vorticity axis lies in the cross-section and turns with it, which a 2D mesh never sees). It is
the project's channel tutorial (cases/channel) with its empty direction made a second pair of
walls and the pressure-velocity coupling of cases/cavityRegularised. Driven by a body force G
(a fixed pressure gradient); nu = PiStar = 1. With G = 2 the largest wall rate is 0.0195, where
eta_r is 35 against 26.6 at low rates: the onset of thickening, just below the strongly
thickened range (rate 0.03 and up, eta_r above 100) where homogeneous shear grows at long waves
(docs/threeD.md). Starts from the Newtonian profile of the low-rate viscosity with nn at its
local steady state. Flow rate Q = mean U_x (the side is 1) on N x N meshes; observed order
from three.

    .venv/bin/python -m studies.threeD.duct [--meshes 10 20 40] [--G 2] [--endTime 2000]
                                            [--deltaT 1] [--model xiRelaxation3D|xiRelaxation|none]
                                            [--wallGradient linear|quadratic] [--advection S] [--stencil wide|compact] [--nx 1] [--noise 0] [--np 1]
                                            [--start newtonian|rest] [--out DIR]
"""
import argparse
import math
import re
from pathlib import Path

import numpy as np

from shearthickening import protocols
from shearthickening.params import toCoeffsDict
from shearthickening.foamcase import cellCentres, copyCase, readDat, readField, run, setEntries, writeInternalField
from studies import CASES, ROOT
from studies.threeD.cfd import MODELS, model

MESH = """FoamFile {{ version 2.0; format ascii; class dictionary; object blockMeshDict; }}
// square duct: walls at y = 0, 1 and z = 0, 1, {n} x {n} cells; {nx} cyclic cells along x
scale 1;
vertices ((0 0 0) ({dx} 0 0) ({dx} 1 0) (0 1 0) (0 0 1) ({dx} 0 1) ({dx} 1 1) (0 1 1));
blocks (hex (0 1 2 3 4 5 6 7) ({nx} {n} {n}) simpleGrading (1 1 1));
boundary
(
    walls {{ type wall; faces ((0 1 5 4) (3 7 6 2) (0 3 2 1) (4 5 6 7)); }}
    left  {{ type cyclic; neighbourPatch right; faces ((0 4 7 3)); }}
    right {{ type cyclic; neighbourPatch left;  faces ((1 2 6 5)); }}
);
"""


def ductCase(dest, n, G=2.0, endTime=2000.0, deltaT=1.0, threeD=True, ell=0.02, wallGradient="linear", nx=1,
             advection="upwind", stencil="wide"):
    """cases/channel turned into the N x N duct in dest (threeD as studies.threeD.cfd.model); nx > 1:
    nx cells along a periodic length 1 (modes along the flow, which one cell cannot carry)."""
    case = copyCase(CASES / "channel", dest)
    Path(case, "system", "blockMeshDict").write_text(MESH.format(n=n, nx=nx, dx=1.0 / n if nx == 1 else 1.0))
    for f in ("U", "nn", "p"):
        path = Path(case, "0.orig", f)
        text = re.sub(r'"\(bottom\|top\)"', "walls", path.read_text())
        path.write_text(re.sub(r"\n\s*frontAndBack \{ type empty; \}", "", text))
    A = protocols.isotropicState(model(ell, threeD))
    setEntries(Path(case, "0.orig", "nn"), {"internalField": "uniform ({} 0 0 {} 0 {})".format(*np.diag(A))})
    Path(case, "system", "setFieldsDict").unlink()
    setEntries(Path(case, "constant", "fvOptions"), {"pressureGradient/injectionRateSuSp/U": f"(({G!r} 0 0) 0)"})
    setEntries(Path(case, "system", "controlDict"), {
        "endTime": endTime, "deltaT": deltaT, "writeInterval": endTime / 2,
        "functions/wallShearStress/patches": "(walls)", "functions/tauTop": None, "functions/tauBottom": None})
    # the transported xi of the regularised model: its convection scheme and solver, as cases/box3d
    sch = Path(case, "system", "fvSchemes")
    text = re.sub(r"div\(phi,nn\)[^;]*;", f"div(phi,nn)     Gauss {advection.replace('FIELD', 'nn')};\n"
                  f"    div(phi,xi)     Gauss {advection.replace('FIELD', 'xi')};", sch.read_text())
    sch.write_text(text)
    # and the coupling converged in every step (cases/cavityRegularised: SIMPLEC, outer correctors
    # to residualControl, U relaxed 0.9): with the channel's PISO (4 correctors, 1 outer) a
    # perturbation grew by a factor per step on 40 x 40, whatever deltaT (0.25 to 2), G (0.5 and
    # 2) or stabilisation (1 to 4), and the run stopped ("Flow diverging") near step 100
    sol = Path(case, "system", "fvSolution")
    text = sol.read_text().replace('"(U|nn)"', '"(U|nn|xi)"').replace('"(U|nn)Final"', '"(U|nn|xi)Final"')
    coupling = Path(CASES, "cavityRegularised", "system", "fvSolution").read_text()
    sol.write_text(text[:text.index("PIMPLE")] + coupling[coupling.index("PIMPLE"):])
    coeffs = toCoeffsDict(model(ell, threeD))
    coeffs["wallGradient"] = wallGradient
    # the stabilisation pair's explicit side: the compact face gradient cancels the implicit side
    # exactly at a steady state, the default wide cell gradient only to the scheme's order away
    # from walls (docs/threeD.md, section 3b: the duct's order)
    tp = Path(case, "constant", "turbulenceProperties")
    setEntries(tp, {f"laminar/shearThickeningCoeffs/{k}": coeffs.get(k)
                    for k in ("regularisation", "gammaXi", "ell", "splitWidth", "wallGradient")})
    if stencil == "compact":
        tp.write_text(re.sub(r"shearThickeningCoeffs\s*\{", "shearThickeningCoeffs\n  {\n    numerics { "
                             "stabilisationStencil compact; }", tp.read_text(), count=1))
    return case


def newtonianProfile(C, G, eta):
    """U_x of a Newtonian fluid of viscosity eta in the unit square duct at the points C (y, z
    in columns 1, 2): the double sine series of lap u = -G/eta (odd terms to 199)."""
    m = np.arange(1, 200, 2)
    M, N = np.meshgrid(m, m, indexing="ij")
    c = 16.0 * G / (eta * np.pi ** 4 * M * N * (M ** 2 + N ** 2))
    sy = np.sin(np.pi * np.outer(C[:, 1], m))
    sz = np.sin(np.pi * np.outer(C[:, 2], m))
    return np.einsum("pm,mn,pn->p", sy, c, sz)


def runDuct(dest, n, np_=1, timeout=3600, start="newtonian", noise=0.0, **kw):
    """Run one duct; returns {n, status, Q (mean U_x at the end), dQ (its change over the last
    tenth of the run, relative), cpu_s, error}. start "newtonian": U the Newtonian profile of the
    low-rate viscosity nu (1 + eta_r(0.001)) and nn its local steady state (initialNN steady),
    close to the final state; "rest": U = 0, nn isotropic (a start-up that overshoots by a
    factor of about 6 in flow rate, into the strongly thickened range)."""
    case = ductCase(dest, n, **kw)
    run("rm -rf 0 && cp -r 0.orig 0 && blockMesh > log.blockMesh 2>&1", case)
    if start == "newtonian":
        p = model(kw.get("ell", 0.02), kw.get("threeD", True))
        eta = 1.0 + protocols.flowCurve(p, 1e-3)[0]["eta_r"]
        U = np.zeros((n * n * kw.get("nx", 1), 3))
        U[:, 0] = newtonianProfile(cellCentres(case), kw.get("G", 2.0), eta)
        writeInternalField(f"{case}/0/U", U, "vector")
        setEntries(Path(case, "constant", "turbulenceProperties"),
                   {"laminar/shearThickeningCoeffs/initialNN": "steady"})
    if np_ > 1:
        setEntries(Path(case, "system", "decomposeParDict"),
                   {"numberOfSubdomains": np_, "method": "simple", "coeffs/n": f"(1 {np_} 1)"})
        run("decomposePar > log.decomposePar 2>&1", case)
        cmd = f"mpirun --allow-run-as-root -np {np_} pimpleFoam -parallel > log.pimpleFoam 2>&1"
    else:
        cmd = "pimpleFoam > log.pimpleFoam 2>&1"
    if noise and np_ > 1:
        raise ValueError("noise: serial runs only (the perturbed U is written to the undecomposed case)")
    if noise:
        # the first tenth unperturbed (nn settles on the Newtonian gradients: noise there would put
        # near-centre cells, where the noise's extension dominates, at a jammed steady state), then
        # random U of size noise times the largest U_x in every cell, seeding every mode the mesh
        # carries (along the flow too, nx > 1), and the rest of the run
        endTime = float(kw.get("endTime", 2000.0))
        t1 = 0.1 * endTime
        setEntries(Path(case, "system", "controlDict"), {"endTime": t1, "writeInterval": t1})
        r = run(cmd, case, check=False, timeout=timeout)
        if r.returncode == 0:
            last = Path(case, f"{t1:g}", "U")
            U = readField(last)
            U += noise * U[:, 0].max() * np.random.default_rng(1).uniform(-1, 1, U.shape)
            writeInternalField(last, U, "vector")
            setEntries(Path(case, "system", "controlDict"), {"endTime": endTime, "writeInterval": endTime / 2})
            cmd = cmd.replace("> log.pimpleFoam", ">> log.pimpleFoam")
            r = run(cmd, case, check=False, timeout=timeout)
    else:
        r = run(cmd, case, check=False, timeout=timeout)
    log = Path(case, "log.pimpleFoam").read_text()
    m = re.findall(r"ExecutionTime = ([0-9.e+-]+) s", log)
    out = dict(n=n, np=np_, status=r.returncode, cpu_s=float(m[-1]) if m else math.nan)
    # one file per start time (a continued run starts its own)
    starts = sorted(Path(case, "postProcessing", "meanU").iterdir(), key=lambda d: float(d.name))
    dat = np.concatenate([readDat(d / "volFieldValue.dat").reshape(-1, 4) for d in starts])
    t, Q = dat[:, 0], dat[:, 1]
    out.update(t=t[-1], Q=Q[-1])
    late = t >= 0.9 * t[-1]
    out["dQ"] = abs(Q[-1] - Q[late][0]) / abs(Q[-1]) if Q[-1] else math.nan
    if r.returncode != 0:
        out["error"] = " ".join(log.strip().splitlines()[-8:])
    return out


def observedOrder(Qs):
    """Order from three meshes refined by 2: log2 of the ratio of successive differences."""
    d1, d2 = Qs[0] - Qs[1], Qs[1] - Qs[2]
    return math.log2(d1 / d2) if d1 * d2 > 0 else math.nan


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", type=int, nargs="+", default=[10, 20, 40])
    ap.add_argument("--G", type=float, default=2.0)
    ap.add_argument("--endTime", type=float, default=2000.0)
    ap.add_argument("--deltaT", type=float, default=1.0)
    ap.add_argument("--ell", type=float, default=0.02)
    ap.add_argument("--model", default="xiRelaxation3D", choices=tuple(MODELS),
                    help="the regularisation (none: the published model)")
    ap.add_argument("--wallGradient", default="linear", choices=("linear", "quadratic"))
    ap.add_argument("--advection", default="upwind", help="scheme of div(phi,nn) and div(phi,xi); FIELD "
                    "stands for the field, e.g. 'linearUpwind grad(FIELD)' (default: upwind, the channel's)")
    ap.add_argument("--stencil", default="wide", choices=("wide", "compact"),
                    help="numerics { stabilisationStencil } (default wide, the library's)")
    ap.add_argument("--nx", type=int, default=1, help="cells along a periodic length 1 (default: one)")
    ap.add_argument("--noise", type=float, default=0.0, help="random U of this size times the largest U_x")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--start", default="newtonian", choices=("newtonian", "rest"))
    ap.add_argument("--out", default=str(ROOT / "output" / "threeD-duct"))
    a = ap.parse_args(argv)
    threeD = MODELS[a.model]
    print("| mesh | ranks | status | t | Q = mean U_x | change over the last tenth | CPU s |")
    print("|---|---|---|---|---|---|---|")
    Qs = []
    for n in a.meshes:
        o = runDuct(Path(a.out) / f"n{n}-nx{a.nx}-np{a.np}-{a.model}-{a.wallGradient}-{a.stencil}", n, a.np, start=a.start, noise=a.noise, G=a.G,
                    endTime=a.endTime, deltaT=a.deltaT, threeD=threeD, ell=a.ell, wallGradient=a.wallGradient,
                    nx=a.nx, advection=a.advection, stencil=a.stencil)
        Qs.append(o["Q"])
        status = "ran" if o["status"] == 0 else "stopped: " + o["error"][-200:]
        print(f"| {n} x {n} | {a.np} | {status} | {o['t']:g} | {o['Q']:.10g} | {o['dQ']:.1e} | {o['cpu_s']:.0f} |",
              flush=True)
    if len(Qs) == 3:
        p = observedOrder(Qs)
        ext = Qs[2] + (Qs[2] - Qs[1]) / (2 ** p - 1) if math.isfinite(p) else math.nan
        print(f"\nobserved order {p:.2f}; Richardson extrapolation {ext:.8g}; finest mesh off by "
              f"{abs(Qs[2] / ext - 1):.1e}")


if __name__ == "__main__":
    main()
