"""Stock OpenFOAM, without the library: a limited scheme (limitedLinear) started
from a uniform field differs between serial and 2 ranks after one step.

Where a field is uniform its face difference phiN - phiP is exactly zero and
the NVD/TVD ratio r (NVDTVD.H) is +-1999 by the sign of the cell gradient
there, which is round-off; the decomposition changes that round-off (processor
faces sum in another order, their weights are computed from the other side),
so the limiter, and with it the implicit matrix, takes linear on a face in one
run and upwind in the other.  From a non-uniform field (or from zero, whose
gradient is exactly zero) the runs agree to round-off.  This is why the
contraction's 2-rank test with limitedLinear (test_spatial_contraction.py)
starts both runs from one serial step instead of the uniform initial nn
(the tutorial's linearUpwind has no limiter and is tested from t = 0).

scalarTransportFoam on the contraction's mesh (4 cells across, split in two
along the flow as cases/contraction/system/decomposeParDict), uniform U, inlet
T = 1, one step.
"""
import shutil

import numpy as np
import pytest

from shearthickening.foamcase import CASES, readField, run, setEntries, writeInternalField

pytestmark = pytest.mark.foam   # runs OpenFOAM

HEADER = "FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"
FILES = {
    "0/T": ("volScalarField", """dimensions [0 0 0 0 0 0 0];
internalField uniform 0.3;
boundaryField
{
    inlet { type fixedValue; value uniform 1; }
    "(outlet|wall)" { type zeroGradient; }
    centreline { type symmetryPlane; }
    frontAndBack { type empty; }
}
"""),
    "0/U": ("volVectorField", """dimensions [0 1 -1 0 0 0 0];
internalField uniform (1 0 0);
boundaryField
{
    inlet { type fixedValue; value uniform (1 0 0); }
    outlet { type zeroGradient; }
    wall { type noSlip; }
    centreline { type symmetryPlane; }
    frontAndBack { type empty; }
}
"""),
    "constant/transportProperties": ("dictionary", "DT 1e-3;\n"),
    "system/controlDict": ("dictionary", """application scalarTransportFoam;
startFrom startTime; startTime 0; stopAt endTime; endTime 1; deltaT 1;
writeControl timeStep; writeInterval 1; writeFormat ascii; writePrecision 17;
runTimeModifiable false;
"""),
    "system/fvSchemes": ("dictionary", """ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,T) Gauss limitedLinear 1; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
"""),
    "system/fvSolution": ("dictionary", """solvers { T { solver PBiCGStab; preconditioner DILU; tolerance 1e-15; relTol 0; } }
SIMPLE { nNonOrthogonalCorrectors 0; }
"""),
}


def oneStep(case, np_):
    """T after one step, serial or on np_ ranks (reconstructed)."""
    shutil.rmtree(case / "1", ignore_errors=True)
    if np_ > 1:
        run("decomposePar -force > log.decomposePar 2>&1 && mpirun --allow-run-as-root --oversubscribe "
            f"-np {np_} scalarTransportFoam -parallel > log.parallel 2>&1 && reconstructPar > log.rec 2>&1", case)
    else:
        run("scalarTransportFoam > log.serial 2>&1", case)
    return readField(case / "1" / "T")


@pytest.fixture
def transportCase(tmp_path):
    case = tmp_path / "t"
    (case / "system").mkdir(parents=True)
    shutil.copy(CASES / "contraction" / "system" / "blockMeshDict", case / "system")
    shutil.copy(CASES / "contraction" / "system" / "decomposeParDict", case / "system")
    setEntries(case / "system" / "blockMeshDict", {"n": 4, "nUp": 12, "nCon": 8, "nDown": 16})
    for name, (cls, body) in FILES.items():
        (case / name).parent.mkdir(exist_ok=True)
        (case / name).write_text(HEADER.format(cls=cls, obj=name.split("/")[-1]) + body)
    run("blockMesh > log.blockMesh 2>&1", case)
    return case


def gap(case):
    return float(np.max(np.abs(oneStep(case, 1) - oneStep(case, 2))))


def test_limited_scheme_from_uniform_field_differs_on_two_ranks(transportCase):
    # measured 0.135 (T between 0.3 and 1): whole faces switched between
    # linear and upwind
    assert gap(transportCase) > 1e-3


@pytest.mark.parametrize("start", ["nonuniform", "zero", "upwind"])
def test_two_ranks_equal_serial_otherwise(transportCase, start):
    # round-off only: 2.9e-15 (non-uniform start), 1.9e-15 (from zero), 5.6e-16
    # (upwind)
    if start == "upwind":
        setEntries(transportCase / "system" / "fvSchemes", {"divSchemes/div(phi,T)": "Gauss upwind"})
    else:
        n = 144
        T0 = np.zeros(n) if start == "zero" else 0.3 + 0.1 * np.sin(np.arange(n))
        writeInternalField(transportCase / "0" / "T", T0, "scalar")
    assert gap(transportCase) < 1e-12
