"""Pipe flow (cases/pipe: axisymmetric wedge with the axis, body force G)
against the inversion of the flow curve with tau = G r/2 and against an
independent 1D radial solver (shearthickening.radial) for the transients.

Before the flux-consistent wedge-face velocity (wedgeFluxVelocity.H) the
spurious cell-centred U_r became a hoop strain in the prism cells on the
axis and the run shear-jammed there for G >= 5 within a few steps.  Measured
since (studies/spatial/pipe_check.py study): every G = 5..30 on 10..80 cells
runs and the axis cell keeps the steady xi = 0.7621 of simple shear.  With
OpenFOAM's one-sided wall gradient (wallGradient linear) the flow-rate error
is second order but 2.45e-3, 6.1e-4, 1.5e-4, 3.8e-5 at G = 30 on 10, 20, 40,
80 cells: the wall cell's velocity is off by u'' d^2/8.  The tutorial uses
wallGradient quadratic: G = 30 7.5e-5, 1.1e-5, 1.8e-6, ... ; G = 10 4.2e-4,
1.0e-4, 2.5e-5, 6.3e-6.  Tolerances: 1.5 times those at the mesh of the test.
"""
import numpy as np
import pytest

from shearthickening import casecheck
from shearthickening.cases import pipeCase, runPipe
from shearthickening.foamcase import latestTime, readField, run, setEntries

pytestmark = pytest.mark.foam   # runs OpenFOAM

XI_STEADY = 0.7621  # steady simple shear at phi 0.56, beta 50 (rate independent)


@pytest.mark.parametrize("G, n, tolQ", [(10.0, 10, 6.3e-4), (30.0, 20, 1.6e-5)])
def test_pipe_steady_flow_rate_and_axis(tmp_path, G, n, tolQ):
    case = pipeCase(tmp_path / "c", G=G, n=n)
    runPipe(case)
    c = casecheck.pipe(case, G)
    assert c["drift"] < 1e-9
    assert c["errQ"] < tolQ, c["errQ"]
    xi = readField(case / latestTime(case) / "xi")
    # every cell, the axis one included, at the steady fabric of simple shear
    # (rate independent): no hoop strain anywhere
    assert np.max(np.abs(xi - XI_STEADY)) < 5e-4, xi


def test_pipe_wall_gradient_on_ten_cells(tmp_path):
    # G = 30 on 10 cells: the one-sided wall gradient misses 1e-3 (2.45e-3
    # measured), the quadratic one of the tutorial meets it (7.5e-5)
    errs = {}
    for wg in ("linear", "quadratic"):
        case = pipeCase(tmp_path / wg, G=30.0, n=10, wallGradient=wg)
        runPipe(case)
        c = casecheck.pipe(case, 30.0)
        assert c["drift"] < 1e-9
        errs[wg] = c["errQ"]
    assert errs["quadratic"] < 1.2e-4, errs
    assert errs["linear"] > 2e-3, errs


def test_pipe_wall_gradient_across_processors(tmp_path):
    # the wall cell alone on rank 1, so the quadratic wall gradient takes its
    # second cell from the processor patch: equal to serial, as in the test below
    s = pipeCase(tmp_path / "s", G=30.0, n=10)
    p = pipeCase(tmp_path / "p", G=30.0, n=10, np_=2)
    setEntries(p / "system" / "decomposeParDict", {"method": "manual", "coeffs/dataFile": "cellDecomposition"})
    (p / "constant" / "cellDecomposition").write_text(
        "FoamFile { version 2.0; format ascii; class labelList; object cellDecomposition; }\n"
        "10 (0 0 0 0 0 0 0 0 0 1)\n")
    runPipe(s)
    runPipe(p, np_=2)
    assert "wallGradient quadratic" in (p / "log.pimpleFoam").read_text()
    us = readField(s / latestTime(s) / "U")[:, 2]
    up = readField(p / latestTime(p) / "U")[:, 2]
    assert np.max(np.abs(us - up)) / us.max() < 1e-8


def test_pipe_wall_gradient_restart(tmp_path):
    # mid start-up (G = 30, 10 cells): 20 steps, or 10 then a restart for 10.
    # Bit for bit: the restart rebuilds the last step's stress from the
    # written fields and the restart state Pi_0 and dnnds (validate());
    # before those were written the restart re-solved Pi from the read one
    # with the tangent frozen, off by U 1.2e-15, Pi 2.4e-12.  The files are
    # written with writePrecision 17, so equal text is equal doubles.
    a = pipeCase(tmp_path / "a", G=30.0, n=10, t1=0.0032)
    setEntries(a / "system" / "controlDict", {"writeInterval": 0.0016})
    runPipe(a)
    b = pipeCase(tmp_path / "b", G=30.0, n=10, t1=0.0032)
    setEntries(b / "system" / "controlDict", {"endTime": 0.0016, "writeInterval": 0.0016})
    runPipe(b)
    assert (b / "0.0016" / "Pi_0").is_file() and (b / "0.0016" / "dnnds").is_file()
    setEntries(b / "system" / "controlDict", {"endTime": 0.0032})
    run("pimpleFoam > log.pimpleFoam.2 2>&1", b)
    for f in ("U", "p", "nn", "Pi", "phi"):
        assert (a / "0.0032" / f).read_text() == (b / "0.0032" / f).read_text(), f


def test_pipe_wall_gradient_needs_a_second_cell(tmp_path):
    # one radial cell: the wall cell is the prism on the axis, no face opposite the wall
    case = pipeCase(tmp_path / "c", G=10.0, n=1, t1=1.6e-4)
    rc, log, _ = runPipe(case, check=False)
    assert rc != 0
    assert "wallGradient quadratic: cell 0" in log and "no face opposite the wall face" in log, log[-2000:]


def test_pipe_parallel_matches_serial(tmp_path):
    s = pipeCase(tmp_path / "s", G=10.0, n=20)
    p = pipeCase(tmp_path / "p", G=10.0, n=20, np_=2)
    runPipe(s)
    runPipe(p, np_=2)
    us = readField(s / latestTime(s) / "U")[:, 2]
    up = readField(p / latestTime(p) / "U")[:, 2]
    # the decomposition changes only the linear solvers' preconditioner
    # (tolerance 1e-12 absolute), far below the mesh error
    assert np.max(np.abs(us - up)) / us.max() < 1e-8


def test_pipe_startup_and_reversal_against_1d_reference(tmp_path):
    # G = 10 from rest to t1 = 0.01, then -10 to 0.014, 20 cells, dt 2e-5
    # (the start-up takes about 0.005: u ~ G t at first).  The reference:
    # 1D finite volumes with the local model on every face, BDF
    # (shearthickening.radial), 20 cells.  Both converge to the same answer
    # (studies/spatial/pipe_check.py transient: the library on 40 cells
    # extrapolated to dt -> 0 and the reference on 80 cells agree to 5e-4
    # of the steady mean velocity at the end); here they differ by their
    # mesh errors (about 1.5e-3 at steady state) and the library's first-order
    # time error (1.0e-2 per 3e-5 of dt after the reversal).  Measured with
    # the tutorial's wallGradient quadratic 2.9e-3 and 1.43e-2 (linear 2.7e-3,
    # 5.0e-3; against the 1D solver on 80 cells 2.1e-3 and 5.2e-3 quadratic,
    # 1.8e-3 and 4.1e-3 linear: the 20-cell reference's wall error is like
    # the one-sided gradient's)
    r = casecheck.pipeStartupReversal(tmp_path / "t", G=10.0, n=20, deltaT=2e-5, t1=0.01, t2=0.014, nRef=20)
    assert r["errStartup"] < 4e-3, r["errStartup"]
    assert r["errReversal"] < 1.5e-2, r["errReversal"]
    # the reversal is real: the flow has turned round by the end
    assert r["Ufoam"][-1] < -r["Us"] and r["Uref"][-1] < -r["Us"]
