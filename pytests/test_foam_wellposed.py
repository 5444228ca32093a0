"""The library's ill-posedness diagnostic (illPosed warn|stop|off, fields wellPosed, modeStiffness)
against the reference's tangent analysis (shearthickening.tangent), and on spatial cases."""
import re
import shutil
from pathlib import Path
import numpy as np
import pytest
import shearthickening as st
from studies import ROOT
from shearthickening.foamcase import (homogeneousCase, runHomogeneous, shearL, setEntry, run, couetteCase)
from shearthickening.tangent import minMode2D, minMode3D

pytestmark = pytest.mark.foam   # runs OpenFOAM

P = st.Parameters()
SH = st.flows.shear().Lhat
A = st.steadyState(SH, P.phi, P.beta)


def field(case, name):
    """Internal values of a scalar field at the latest written time."""
    times = sorted((d for d in Path(case).iterdir() if re.fullmatch(r"[0-9.e+-]+", d.name) and d.name != "0"),
                   key=lambda d: float(d.name))
    text = (times[-1] / name).read_text()
    m = re.search(r"internalField\s+uniform\s+([^;]+);", text)
    if m:
        return np.array([float(m.group(1))])
    m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s+(\d+)\s*\(([^)]*)\)", text)
    return np.array(m.group(2).split(), float)


def steadyCase(tmp_path, gr, planar, nSteps=3, coeffs=None):
    dt = 0.01 / gr
    c = homogeneousCase(tmp_path / f"c{gr}{planar}", [(nSteps * dt, shearL(gr))], dt, "exact", steady=True,
                        coeffs={"writeFields": "(wellPosed modeStiffness)", **(coeffs or {})})
    setEntry(c / "system" / "controlDict", "writeInterval", nSteps)
    if planar:  # front and back empty: a 2D one-cell mesh
        bm = c / "system" / "blockMeshDict"
        bm.write_text(_planarMesh(bm.read_text()))
        for f in ("U", "nn"):
            p = c / "0" / f
            p.write_text(p.read_text().replace("boundaryField\n{", "boundaryField\n{\n    frontAndBack { type empty; }", 1))
    return c


def _planarMesh(text):
    return re.sub(r"boundary\s*\(.*\);", "boundary\n(\n    box { type patch; faces ((0 1 5 4) (2 3 7 6) (0 4 7 3) (1 2 6 5)); }\n"
                  "    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }\n);", text, flags=re.S)


@pytest.mark.parametrize("gr", [0.001, 0.03, 1.0])
def test_planar_mode_stiffness_matches_the_reference(tmp_path, gr):
    """2D one-cell mesh: the library's closed-form tangent against the reference's central
    differences (h = 1e-6 |E|: truncation 1e-12, round-off about 1e-9 relative); tolerance 1e-6.
    Thickened (0.03, 1): negative, warned at once (the first step); 0.001: positive, no warning."""
    c = steadyCase(tmp_path, gr, planar=True)
    code, _ = runHomogeneous(c)
    log = (c / "log.run").read_text()
    q = field(c, "modeStiffness")[0]
    want = minMode2D(A, gr * 0.5 * (SH + SH.T), P)[0]
    assert q == pytest.approx(want, rel=1e-6)
    assert field(c, "wellPosed")[0] == (1.0 if want > 0 else 0.0)
    if want < 0:
        first = re.search(r"Ill-posed: .* negative in 1 cells at time ([0-9.e+-]+):", log)
        assert first and float(first.group(1)) == pytest.approx(0.01 / gr, rel=1e-9)
        assert "ill-posed in 1 of 1 cells" in log
    else:
        assert "ill-posed" not in log.lower()


@pytest.mark.parametrize("gr", [0.001, 1.0])
def test_3d_one_sided_mode_stiffness_matches_the_reference(tmp_path, gr):
    """3D one-cell mesh: both one-sided branches at the kink; the library's search (grid and
    pattern refinement) against the reference's (finer grid and Nelder-Mead): 1e-4."""
    c = steadyCase(tmp_path, gr, planar=False)
    runHomogeneous(c)
    E = gr * 0.5 * (SH + SH.T)
    want = min(minMode3D(A, E, P, branch=-1)[0], minMode3D(A, E, P, branch=1)[0])
    assert want < 0  # the branch compressing the vorticity axis, already at 0.001
    assert field(c, "modeStiffness")[0] == pytest.approx(want, rel=1e-4)


def test_stop_names_cell_time_and_stiffness(tmp_path):
    c = steadyCase(tmp_path, 1.0, planar=True, coeffs={"illPosed": "stop"})
    code, log = runHomogeneous(c, check=False)
    assert code != 0
    assert re.search(r"Ill-posed: the frozen-state mode stiffness is negative in 1 of 1 cells at time 0.01;"
                     r" smallest -352\.\d+ \[m2/s\] at cell 0", log), log[-1500:]


@pytest.mark.parametrize("coeffs, msg", [
    ({"illPosed": "maybe"}, "illPosed maybe: unknown; allowed: warn stop off"),
    ({"illPosedCheck": 0}, "illPosedCheck = 0 is out of range"),
    ({"illPosed": "off"}, "writeFields wellPosed/modeStiffness: needs illPosed warn or stop"),
])
def test_bad_entries(tmp_path, coeffs, msg):
    c = steadyCase(tmp_path, 0.1, planar=True, coeffs=coeffs)
    code, log = runHomogeneous(c, check=False)
    assert code != 0 and msg in log.replace('"', ''), log[-1500:]  # word lists with or without quotes


def test_off_costs_nothing_and_says_nothing(tmp_path):
    c = steadyCase(tmp_path, 1.0, planar=True, coeffs={"illPosed": "off", "writeFields": "()"})
    code, log = runHomogeneous(c, check=False)
    assert code == 0 and "ill-posed" not in (c / "log.run").read_text().lower()


def test_one_dimensional_couette_is_not_flagged(tmp_path):
    """Thickened plane Couette on its 1D mesh (one periodic cell along the flow): the only mode
    the mesh carries is the shear mode, whose stiffness is the flow-curve slope (positive)."""
    c = couetteCase(tmp_path / "cou", 1.0, nCells=10, strainPerStep=0.01, strain=0.2)
    run("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1", c)
    log = (c / "log.pimpleFoam").read_text()
    assert "illPosed warn" in log and "ill-posed" not in log.replace("illPosed", "")


def test_cavity_warns_long_before_it_blows_up(tmp_path):
    """cases/cavity (published model, 40 x 40, deltaT 0.2): the corner cells turn ill-posed at the
    second step (t = 0.4), where the largest velocity is still the lid's; run on, the case stops
    at t = 3 with the shear-jamming message (docs/wellposedness.md). Five steps here."""
    c = tmp_path / "cavity"
    shutil.copytree(ROOT / "cases" / "cavity", c)
    setEntry(c / "system" / "controlDict", "endTime", 1.0)
    run("./Allrun", c)
    log = (c / "log.pimpleFoam").read_text()
    first = re.search(r"Ill-posed: .* negative in \d+ cells at time ([0-9.e+-]+):", log)
    assert first and float(first.group(1)) == pytest.approx(0.4)
    rows = [ln.split() for ln in (c / "postProcessing" / "Umax" / "0" / "fieldMinMax.dat").read_text().splitlines()
            if not ln.startswith("#")]
    umax = {float(r[0]): float(r[6]) for r in rows}  # time, mag(U), min, (location), max, (location)
    assert umax[0.4] == pytest.approx(0.1)  # nothing has grown yet: the lid speed


def checkedSteps(log, dt):
    """Steps (time / dt) whose ill-posedness check reported, from a pimpleFoam log."""
    steps, t = [], None
    for line in log.splitlines():
        if line.startswith("Time = "):
            t = float(line.split()[2])
        elif "ill-posed in" in line:
            steps.append(round(t / dt))
    return steps


def test_check_schedule_counts_the_time_index(tmp_path):
    # published contraction (ill-posed from its first step): the checks at
    # steps 1, 2, 4, 8, 10, 20, 30 of the run, or, stopped after step 15 and
    # restarted, at 20 and 30 too (counted from the restart's own first step
    # they were at steps 16, 17, 19, 23, 25).  Written every 3 steps with
    # wellPosed and modeStiffness, which hold the last check's values between
    # checks: read back on the restart, so that step 18 writes step 10's
    # check as the uninterrupted run does (it wrote 1 and GREAT before);
    # every file of every time after the restart is equal text.  deltaT 1/32:
    # exact times (the pressure ramp; test_foam_parallel_restart.py)
    from studies.contraction.contraction import contractionCase, runContraction
    from shearthickening.foamcase import runContinued, setEntries
    dt, cases, logs = 0.03125, [], []
    for name, end in (("a", 30 * dt), ("b", 15 * dt)):
        case = contractionCase(tmp_path / name, n=4, model="published", deltaT=dt, endTime=end,
                               writeFields="(wellPosed modeStiffness)")
        setEntries(case / "system" / "controlDict", {"writeInterval": 3 * dt})
        rc, log, _ = runContraction(case)
        assert rc == 0, log[-3000:]
        cases.append(case)
        logs.append(log)
    setEntries(case / "system" / "controlDict", {"endTime": 30 * dt})
    rc, log = runContinued(case)
    assert rc == 0, log[-3000:]
    assert checkedSteps(logs[0], dt) == [1, 2, 4, 8, 10, 20, 30]
    assert checkedSteps(logs[1], dt) == [1, 2, 4, 8, 10]
    assert checkedSteps(log, dt) == [20, 30]
    for step in range(18, 31, 3):
        a, b = (c / f"{step * dt:g}" for c in cases)
        files = sorted(p.name for p in a.iterdir() if p.is_file())
        assert {"U", "nn", "Pi", "wellPosed", "modeStiffness"} <= set(files), files
        for f in files:
            assert (a / f).read_text() == (b / f).read_text(), (step, f)
