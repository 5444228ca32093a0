"""The steady path: simpleFoam (steadyState ddt) with the library, which
then puts nn at its local steady state every iteration (steadyState auto;
one 6x6 solve per cell, the old state's advection as a source where nn is
advected).  Against the flow curve (Couette: exact on any mesh), the
inversions (channel, pipe, wedge: within the mesh error, the same as the
marching's) and the marching's own steady answer.  Converged iterates change
by less than 1e-12 per iteration here, so the 1e-6 tolerances are the
linear solvers' and the residual control's, not the mesh's.
"""
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
from studies.spatial import steady_check  # noqa: E402
from shearthickening import casecheck, spatial as ref  # noqa: E402
from shearthickening.cases import pipeCase, runPipe  # noqa: E402
from shearthickening.foamcase import (couetteCase, run, wallShearStress, addCoeff, readSeries, readField,  # noqa: E402
                                      latestTime)

pytestmark = pytest.mark.foam   # runs OpenFOAM


@pytest.mark.parametrize("gr", [0.01, 1.0])
def test_steady_couette_wall_stress(tmp_path, gr):
    c = couetteCase(tmp_path / "c", gr, nCells=20)
    steady_check.toSimple(c, 60)
    run("blockMesh > log.blockMesh 2>&1 && simpleFoam > log.simpleFoam 2>&1", c)
    assert "steadyState yes" in (c / "log.simpleFoam").read_text()
    exp = gr * (1 + ref.flowCurve(ref.params(), [gr])[0])
    w = wallShearStress(c)
    for patch in ("top", "bottom"):
        assert abs(abs(w[patch][1][-1, 0]) / exp - 1) < 1e-6, (patch, w[patch][1][-1])


def test_steady_state_choice_is_checked(tmp_path):
    c = couetteCase(tmp_path / "c", 0.1, nCells=4)
    addCoeff(c / "constant" / "turbulenceProperties", "steadyState sometimes;")
    r = run("blockMesh > log.blockMesh 2>&1 && pimpleFoam", c, check=False)
    assert r.returncode != 0
    assert "steadyState sometimes: unknown; allowed:" in r.stderr and "auto yes no" in r.stderr


def test_steady_pipe_tutorial_matches_marching(tmp_path):
    # cases/pipeSteady (simpleFoam, G = 10, 20 cells, wallGradient quadratic
    # as cases/pipe) against the inversion (mesh error 1.0e-4, as the
    # marching's) and against pimpleFoam marched to t = 0.04 on the same
    # mesh: measured 1.1e-7 apart (1.2e-7 with wallGradient linear)
    import shutil
    s = tmp_path / "s"
    shutil.copytree(ROOT / "cases" / "pipeSteady", s)
    run("./Allrun", s)
    m = readSeries(s, "meanU", "volFieldValue.dat")
    # converged: the change per iteration is at the linear solvers' floor
    # (measured 1e-13 to 2e-11 from iteration 100 on, with either wall gradient)
    assert abs(m[-1, 3] / m[-2, 3] - 1) < 1e-10
    Us = ref.pipeSteady(ref.params(), 10.0)["Ubar"]
    assert abs(m[-1, 3] / Us - 1) < 2e-4
    xi = readField(s / latestTime(s) / "xi")
    assert np.max(np.abs(xi - 0.7621)) < 5e-4
    t = pipeCase(tmp_path / "t", G=10.0, n=20)
    runPipe(t)
    mt = readSeries(t, "meanU", "volFieldValue.dat")
    assert abs(m[-1, 3] / mt[-1, 3] - 1) < 1e-6


def test_steady_channel(tmp_path):
    # G = 10 (wall rate 0.04): errQ 7.08e-4 on 20 cells, as the marching's 7.1e-4
    c = steady_check.prepare("channel", tmp_path / "c", "G=10", "n=20")
    steady_check.toSimple(c, 400)
    steady_check.solve(c)
    r = casecheck.channel(c, 10.0)
    assert r["drift"] < 1e-9 and r["errQ"] < 1e-3, r


@pytest.mark.parametrize("Om, tol", [(0.02, 1e-3), (0.1, 2e-3), (0.4, 2e-3)])
def test_steady_wedge_torque_curve(tmp_path, Om, tol):
    # nn advected through the wedge faces: the fixed point of the steady
    # solve with the lagged advection.  Measured torque errors on 20 cells:
    # 3.2e-4 (Omega 0.02), 1.39e-3 (0.1); the marching's at 50 or 200
    # steps per 1/Omega agree (1.48e-3, 1.42e-3 at 0.1)
    c = steady_check.prepare("wideGapCouette", tmp_path / "c", f"Omega={Om}", "n=20")
    steady_check.toSimple(c, 150)
    steady_check.solve(c)
    M = readSeries(c, "torque", "moment.dat")
    assert abs(M[-1, 3] / M[-2, 3] - 1) < 1e-9
    r = casecheck.wideGap(c)
    assert r["errTau"] < tol, r["errTau"]


def test_steady_pipe_richardson_reaches_the_inversion(tmp_path):
    # the steady path converges to the inversion itself, not to an offset:
    # G = 10 on 20/40/80 cells (cases/pipe, wallGradient quadratic: errors
    # -1.02e-4, -2.49e-5, -6.19e-6; with linear 1.18e-4, 3.07e-5, 7.8e-6),
    # observed order ~2, and the Richardson value within 1e-6 (here measured
    # 2.04, -1.6e-7; linear 1.94, -3.2e-7)
    import steady_richardson
    q = []
    for n in (20, 40, 80):
        v, Us, drift = steady_richardson.steady("pipe", tmp_path / f"n{n}", n)
        assert drift < 1e-9
        q.append(v)
    p = np.log2((q[0] - q[1]) / (q[1] - q[2]))
    ext = q[2] + (q[2] - q[1]) / (2 ** p - 1)
    assert 1.8 < p < 2.2, p
    assert abs(ext / Us - 1) < 1e-6, ext / Us - 1


def test_steady_wedge_regularised_pseudo_time(tmp_path):
    # The regularised model (gammaXi 0.005, ell 0.1) under simpleFoam: xi's
    # steady state is a field equation, so steadyState auto marches (nn, xi)
    # in simpleFoam's pseudo time (deltaT 1, strain 0.25 per iteration at the
    # inner wall); with the balanced split the fixed point is the marching's
    # steady state whatever deltaT.  Measured: torque 2.4e-11 from pimpleFoam
    # marched at 200 steps per 1/Omega (test_spatial_widegap), -1.392e-3 from
    # the published inversion (the mesh error).  steadyState yes stops.
    from shearthickening.cases import runCase
    reg = ("Omega=0.1", "n=20", "regularisation=xiRelaxation", "ell=0.1")
    c = steady_check.prepare("wideGapCouette", tmp_path / "c", *reg)
    steady_check.toSimple(c, 300)
    steady_check.solve(c)
    assert "marched in pseudo time" in (c / "log.simpleFoam").read_text()
    M = readSeries(c, "torque", "moment.dat")
    assert abs(M[-1, 3] / M[-2, 3] - 1) < 1e-10
    m, _, _ = runCase("wideGapCouette", tmp_path / "m", *reg, "t1=1", "stepsPerUnit=200")
    r, rm = casecheck.wideGap(c), casecheck.wideGap(m)
    assert abs(r["tau1"] / rm["tau1"] - 1) < 1e-8, (r["tau1"], rm["tau1"])
    assert r["errTau"] < 2e-3, r["errTau"]
    addCoeff(c / "constant" / "turbulenceProperties", "steadyState yes;")
    p = run("simpleFoam", c, check=False)
    assert p.returncode != 0 and "not available with regularisation xiRelaxation" in p.stderr
    assert "Use steadyState auto (or no)" in p.stderr
