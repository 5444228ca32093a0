"""Two ranks split across a cyclic patch equal the serial run.

decomposePar gives a processor face that was on a cyclic the owner cell's value, not the
neighbour's (OpenFOAM's fvFieldDecomposer says so); a state field read without evaluating its
boundary then differs from the serial one on exactly those faces, and the upwind transport of nn
carries the difference in (2.5e-5 in nn after 5 steps of a perturbed 3D box before the fix). A plane
Couette strip 4 cells long in its periodic flow direction, nn varying along the flow, split in
two along x, so that both processor patches of each rank were cyclic or internal faces.
"""
import numpy as np

from shearthickening import spatial
from shearthickening.flows import shear
from shearthickening.foamcase import CASES, cellCentres, copyCase, latestTime, readField, run, setEntries, \
    writeInternalField
import pytest

pytestmark = pytest.mark.foam   # runs OpenFOAM

DECOMPOSE = """FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }
numberOfSubdomains 2;
method simple;
simpleCoeffs { n (2 1 1); delta 0.001; }
"""


def strip(dest):
    case = copyCase(CASES / "couette", dest)
    bm = case / "system" / "blockMeshDict"
    bm.write_text(bm.read_text().replace("(1 20 1)", "(4 8 1)"))
    setEntries(case / "system" / "controlDict", {"endTime": 0.05, "deltaT": 0.01, "writeInterval": 0.05})
    (case / "system" / "decomposeParDict").write_text(DECOMPOSE)
    run("blockMesh > log.blockMesh 2>&1", case)
    C = cellCentres(case)
    U = np.zeros((len(C), 3))
    U[:, 0] = C[:, 1]                                   # the steady profile: flow along x
    A = spatial.steadyNN(spatial.params(0.56), shear().Lhat)
    w = 1 + 0.005 * np.sin(2 * np.pi * C[:, 0] / 0.1)     # structure varying along the flow
    writeInternalField(case / "0" / "U", U, "vector")
    writeInternalField(case / "0" / "nn", A[None] * w[:, None, None], "symmTensor")
    return case


def test_split_across_cyclic_equals_serial(tmp_path):
    s, p = strip(tmp_path / "s"), strip(tmp_path / "p")
    run("pimpleFoam > log.pimpleFoam 2>&1", s)
    run("decomposePar > log.decomposePar 2>&1 && mpirun --allow-run-as-root --oversubscribe -np 2 "
        "pimpleFoam -parallel > log.pimpleFoam 2>&1 && reconstructPar -latestTime > log.rec 2>&1", p)
    t = latestTime(s)
    assert t == latestTime(p) and float(t) > 0.04
    for f in ("nn", "U"):
        a, b = readField(s / t / f), readField(p / t / f)
        # linear solvers converge to 1e-10 absolute or better; the decomposition changes only the
        # preconditioner, so agreement is at that level (before the fix: 0.07)
        assert np.max(np.abs(a - b)) < 1e-8 * np.max(np.abs(a)), (f, np.max(np.abs(a - b)))
