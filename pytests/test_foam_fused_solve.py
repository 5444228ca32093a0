"""nn's transport fused (numerics { nnSolve fused; }, the default: its components solved together
where nn's solver is PBiCGStab with DILU, and the old state's Gauss convection of nn and xi in one
pass over the faces) gives OpenFOAM's operations (nnSolve segregated: fvMatrix::solve, fvc::div)
bit for bit.

The fused code does OpenFOAM's arithmetic operation for operation, in the same order per
component, so nothing may differ: the fields written in binary are compared byte for byte and
every solver line of the log (initial and final residuals to 17 digits, iterations) must agree,
and so must the residual fields a solverInfo function object writes.
The box (cases/box3d, 6^3, regularised, noise in nn) has walls and cyclic patches; the planar box
an empty direction, whose two components OpenFOAM does not solve; two ranks add processor and
processorCyclic patches, whose coupling goes through OpenFOAM's interface updates.  The box's
upwind weights are 0 and 1 (linearUpwind's too, plus its correction), under which a reordered
interpolation gives the same bits: the contraction (cases/contraction: inlet, outlet and walls,
2D) runs with its linearUpwind for nn and xi and with linear, whose weights lie between.
"""
import filecmp
import re
from pathlib import Path

import pytest

from shearthickening.foamcase import CASES, addCoeff, copyCase, latestTime, run, setEntries
from studies.box3d import box
from studies.contraction.contraction import contractionCase

pytestmark = pytest.mark.foam   # runs OpenFOAM


def boxRun(dest, nnSolve, planar=False, np_=1):
    case = copyCase(CASES / "box3d", dest)
    box.setup(case, n=6, endTime=0.2, deltaT=0.02, planar=planar)
    if nnSolve:
        addCoeff(case / "constant" / "turbulenceProperties", f"numerics {{ nnSolve {nnSolve}; }}")
    run("blockMesh > log.blockMesh 2>&1", case)
    box.writePerturbedShear(case, 1.0, 1e-3)
    setEntries(case / "system" / "controlDict", {"writeFormat": "binary"})   # every bit
    cd = case / "system" / "controlDict"      # and the residual fields of a solverInfo
    cd.write_text(re.sub(r"functions\s*\{", "functions\n{\n    residuals { type solverInfo; libs "
                         "(utilityFunctionObjects); fields (nn); writeResidualFields yes; }",
                         cd.read_text(), count=1))
    if np_ > 1:
        run("decomposePar > log.decomposePar 2>&1", case)
        run(f"mpirun --allow-run-as-root --oversubscribe -np {np_} pimpleFoam -parallel > log.pimpleFoam 2>&1",
            case)
        run("reconstructPar -latestTime > log.reconstructPar 2>&1", case)
    else:
        run("pimpleFoam > log.pimpleFoam 2>&1", case)
    return case


def solverLines(case):
    """Each linear solve's field, residuals and iterations, without the solver's name."""
    return re.findall(r"Solving for (.*)", Path(case, "log.pimpleFoam").read_text())


@pytest.mark.parametrize("planar,np_", [(False, 1), (True, 1), (False, 2)], ids=["3D", "planar", "2 ranks"])
def test_fused_equals_segregated_bit_for_bit(tmp_path, planar, np_):
    fused = boxRun(tmp_path / "fused", None, planar, np_)
    seg = boxRun(tmp_path / "segregated", "segregated", planar, np_)
    log = Path(fused, "log.pimpleFoam").read_text()
    assert "fusedDILUPBiCGStab:  Solving for nnxx" in log     # the default took the fused path
    assert "fusedDILUPBiCGStab" not in Path(seg, "log.pimpleFoam").read_text()
    assert ("Solving for nnxz" in log) != planar            # OpenFOAM's valid components only
    t = latestTime(fused)
    assert t == latestTime(seg) and float(t) == pytest.approx(0.2)
    residuals = [f"initialResidual:nn{c}" for c in (("xx", "xy", "yy", "zz") if planar else
                                                    ("xx", "xy", "xz", "yy", "yz", "zz"))]
    for f in ["nn", "U", "p", "xi"] + residuals:
        assert filecmp.cmp(fused / t / f, seg / t / f, shallow=False), f
    a, b = solverLines(fused), solverLines(seg)
    assert len(a) > 50 and a == b


def contractionRun(dest, nnSolve, advection):
    case = contractionCase(dest, n=4, deltaT=0.1, endTime=2, advection=advection)
    if nnSolve:
        addCoeff(case / "constant" / "turbulenceProperties", f"numerics {{ nnSolve {nnSolve}; }}")
    setEntries(case / "system" / "controlDict", {"writeFormat": "binary"})
    run("blockMesh > log.blockMesh 2>&1", case)
    run("pimpleFoam > log.pimpleFoam 2>&1", case)
    return case


@pytest.mark.parametrize("advection", [None, "linear"], ids=["linearUpwind", "linear"])
def test_fused_equals_segregated_bit_for_bit_contraction(tmp_path, advection):
    fused = contractionRun(tmp_path / "fused", None, advection)
    seg = contractionRun(tmp_path / "segregated", "segregated", advection)
    assert "fusedDILUPBiCGStab:  Solving for nnxx" in Path(fused, "log.pimpleFoam").read_text()
    t = latestTime(fused)
    assert t == latestTime(seg) and float(t) == pytest.approx(2)
    for f in ["nn", "U", "p", "xi"]:
        assert filecmp.cmp(fused / t / f, seg / t / f, shallow=False), f
    a, b = solverLines(fused), solverLines(seg)
    assert len(a) > 50 and a == b
