"""A decomposed run restarted from its processor directories continues bit for bit.

Run on 2 ranks to T straight through, or to T/2, stop, and restart with
-parallel from processor*/T/2 (not reconstructed); every file each rank
writes at T must be equal text (writePrecision 17: equal doubles).  The
restart state (Pi_0, dnnds) is written per rank with the fields, as the
serial restart tests check (test_spatial_pipe.py, test_spatial_couette.py).
Cases: the planar contraction, regularised (nn and xi advected with the
tutorial's linearUpwind, or limitedLinear, xi's gradient term, all across the
processor faces), and the
pipe at G = 30, published, with the quadratic wall gradient (its second
cell coupled across a processor patch: the wall cell alone on one rank).
"""
import pytest

from shearthickening.cases import pipeCase, runPipe
from studies.contraction.contraction import contractionCase, runContraction
from shearthickening.foamcase import runContinued, setEntries

pytestmark = pytest.mark.foam   # runs OpenFOAM


def contraction(dest, endTime, advection=None):
    # deltaT = 1/32: every time exact in binary, so the restart (which starts
    # at the time of the directory's name) sees the same pressure ramp
    case = contractionCase(dest, n=4, deltaT=0.03125, endTime=endTime, np_=2, advection=advection)
    setEntries(case / "system" / "controlDict", {"writeInterval": 0.3125})
    rc, log, _ = runContraction(case, np_=2)
    assert rc == 0, log[-3000:]
    return case


def pipe(dest, endTime):
    case = pipeCase(dest, G=30.0, n=10, t1=endTime, np_=2)
    setEntries(case / "system" / "decomposeParDict", {"method": "manual", "coeffs/dataFile": "cellDecomposition"})
    (case / "constant" / "cellDecomposition").write_text(
        "FoamFile { version 2.0; format ascii; class labelList; object cellDecomposition; }\n"
        "10 (0 0 0 0 0 0 0 0 0 1)\n")
    setEntries(case / "system" / "controlDict", {"writeInterval": 0.0016})
    runPipe(case, np_=2)
    return case


def contractionLimited(dest, endTime):
    return contraction(dest, endTime, "limitedLinear 1")


@pytest.mark.parametrize("build, half, end", [(contraction, "0.3125", "0.625"),
                                              (contractionLimited, "0.3125", "0.625"),
                                              (pipe, "0.0016", "0.0032")],
                         ids=["contraction", "contraction-limitedLinear", "pipe"])
def test_two_rank_restart_is_exact(tmp_path, build, half, end):
    a = build(tmp_path / "a", float(end))
    b = build(tmp_path / "b", float(half))
    for proc in ("processor0", "processor1"):
        assert (b / proc / half / "Pi_0").is_file() and (b / proc / half / "dnnds").is_file()
    setEntries(b / "system" / "controlDict", {"endTime": float(end)})
    rc, log = runContinued(b, 2, decompose=False)
    assert rc == 0, log[-3000:]
    for proc in ("processor0", "processor1"):
        files = sorted(p.name for p in (a / proc / end).iterdir() if p.is_file())
        assert {"U", "p", "phi", "nn", "Pi", "Pi_0", "dnnds"} <= set(files), files
        for f in files:
            assert (a / proc / end / f).read_text() == (b / proc / end / f).read_text(), (proc, f)
