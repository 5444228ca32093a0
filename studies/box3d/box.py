"""The 3D plane-Couette box (cases/box3d): its perturbed start and its 1D reference.

Walls at y = 0 and y = h (the top one moving at U = gammaDot_r h along x), cyclic in
x and z. The steady state of any model that keeps 1D shear steady is the linear
profile with the steady homogeneous microstructure in every cell, and its wall shear
stress is the plane Couette value nu gammaDot (1 + eta_r(gammaDot_r)) of the flow curve.
The tutorial starts from that state plus a seeded random perturbation of nn in every
cell, so that every mode the mesh carries is excited and the run shows whether the 1D
state is stable in 3D.  Reduced units: nu = PiStar = 1.
"""
import re
from pathlib import Path

import numpy as np

from shearthickening import spatial
from shearthickening.flows import shear
from shearthickening.params import Parameters, toCoeffsDict
from studies import CASES
from shearthickening.foamcase import cellCentres, copyCase, readDat, run, setEntries, writeInternalField


def wallStress1D(gammaDot_r, phi=0.56):
    """|tau_xy| of steady plane Couette from the reference's flow curve: nu gammaDot (1 + eta_r)
    = PiStar gammaDot_r (1 + eta_r(gammaDot_r)), whatever nu (gammaDot = gammaDot_r PiStar/nu)."""
    p = spatial.params(phi)
    return p.PiStar * gammaDot_r * (1.0 + float(spatial.flowCurve(p, np.array([gammaDot_r]))[0]))


def writePerturbedShear(case, gammaDot_r=1.0, ampNN=1e-3, seed=1, phi=0.56):
    """Write 0/U and 0/nn of case: the linear shear profile and the steady nn plus uniform random
    noise of size ampNN times its largest component in every component of every cell.

    The noise is in nn only: in Stokes flow the velocity is slaved to the state (nn, xi), so
    this excites every mode the mesh carries, and the initial face fluxes are those of the
    linear profile on any decomposition (noise in U would make a processor face's first flux
    differ from a cyclic one's and a parallel run differ from the serial one)."""
    C = cellCentres(case)
    rng = np.random.default_rng(seed)
    n = len(C)
    U = np.zeros((n, 3))
    U[:, 0] = gammaDot_r * C[:, 1]
    A = spatial.steadyNN(spatial.params(phi), gammaDot_r * shear().Lhat)
    R = rng.uniform(-1, 1, (n, 3, 3))
    nn = A[None] + ampNN * np.abs(A).max() * 0.5 * (R + R.transpose(0, 2, 1))  # stays positive definite
    writeInternalField(f"{case}/0/U", U, "vector")
    writeInternalField(f"{case}/0/nn", nn, "symmTensor")


def setup(case, n=20, endTime=6.0, deltaT=0.01, gammaXi=0.005, ell=1.0, nCorrectors=4, threeD=False,
          planar=False, monitorEvery=10, writeInterval=None, coeffs=None, stencil="wide"):
    """Set the mesh (n^3; planar: n^2 x 1 with empty front and back, the 2D box), the run length
    and step, the model (gammaXi None: the published model; threeD: regularisation
    xiRelaxation3D), the pressure correctors, the steps between fieldMinMax records, the
    time between field writes (None: only the end), further shearThickeningCoeffs entries
    (coeffs, e.g. {"stabilisation": 2}) and the stabilisation stencil (numerics { }) of a copy
    of cases/box3d."""
    bm = Path(case, "system", "blockMeshDict")
    text = re.sub(r"\(20 20 20\)", f"({n} {n} {1 if planar else n})", bm.read_text())
    if planar:
        text = re.sub(r"front .*\n.*back [^\n]*", "frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }", text)
        for f in Path(case, "0").iterdir():
            f.write_text(f.read_text().replace('"(left|right|front|back)" { type cyclic; }',
                                               '"(left|right)" { type cyclic; }\n    frontAndBack { type empty; }'))
    bm.write_text(text)
    setEntries(Path(case, "system", "controlDict"), {"endTime": float(endTime), "deltaT": float(deltaT),
                                                     "writeInterval": float(writeInterval or endTime),
                                                     "functions/fieldMinMax/writeInterval": int(monitorEvery)})
    setEntries(Path(case, "system", "fvSolution"), {"PIMPLE/nCorrectors": int(nCorrectors)})
    model = toCoeffsDict(Parameters(gammaXi=float(gammaXi), ell=float(ell), threeD=threeD) if gammaXi
                         else Parameters())
    setEntries(Path(case, "constant", "turbulenceProperties"),
               {f"laminar/shearThickeningCoeffs/{k}": model.get(k)   # None: removed
                for k in ("regularisation", "gammaXi", "ell", "splitWidth")})
    tp = Path(case, "constant", "turbulenceProperties")
    if coeffs:
        setEntries(tp, {f"laminar/shearThickeningCoeffs/{k}": v for k, v in coeffs.items()})
    if stencil != "wide":
        tp.write_text(re.sub(r"shearThickeningCoeffs\s*\{", "shearThickeningCoeffs\n    {\n        numerics { "
                             f"stabilisationStencil {stencil}; }}", tp.read_text(), count=1))
    if not gammaXi:
        Path(case, "0", "xi").unlink()


def results(case):
    """Largest |U_y|, |U_z| against time (fieldMinMax) and the wall shear stress at the last
    output: {"t", "Uy", "Uz", "tauTop", "tauBottom" (x component, min over faces),
    "spread" (largest max - min of the x component over the two walls)}."""
    mm = readDat(Path(case, "postProcessing", "fieldMinMax", "0", "fieldMinMax.dat"))
    out = {"t": mm[:, 0], "Uz": np.maximum(-mm[:, 1], mm[:, 2]), "Uy": np.maximum(-mm[:, 3], mm[:, 4])}
    last = {}
    for line in Path(case, "postProcessing", "wallShearStress", "0", "wallShearStress.dat").read_text().splitlines():
        w = line.replace("(", " ").replace(")", " ").split()
        if w and not line.startswith("#"):
            last[w[1]] = (float(w[2]), float(w[5]))   # x of min, x of max
    out["tauTop"], out["tauBottom"] = last["top"][0], last["bottom"][0]
    out["spread"] = max(abs(v[1] - v[0]) for v in last.values())
    return out


def runBox(dest, np_=1, timeout=900, gammaDot_r=1.0, ampNN=1e-3, **settings):
    """Copy cases/box3d to dest, set it up (setup's keywords), the top wall at gammaDot_r, the
    noise ampNN in nn (writePerturbedShear), run it as its Allrun does, on np_ ranks; returns
    (pimpleFoam's exit status, its log text)."""
    case = copyCase(CASES / "box3d", dest)
    setup(case, **settings)
    u = Path(case, "0", "U")
    u.write_text(re.sub(r"uniform \(1 0 0\)", f"uniform ({gammaDot_r!r} 0 0)", u.read_text()))
    run("blockMesh > log.blockMesh 2>&1", case)
    writePerturbedShear(case, gammaDot_r, ampNN)
    if np_ > 1:
        run("decomposePar > log.decomposePar 2>&1", case)
        cmd = f"mpirun --allow-run-as-root -np {np_} pimpleFoam -parallel > log.pimpleFoam 2>&1"
    else:
        cmd = "pimpleFoam > log.pimpleFoam 2>&1"
    r = run(cmd, case, check=False, timeout=timeout)
    return r.returncode, Path(case, "log.pimpleFoam").read_text()
