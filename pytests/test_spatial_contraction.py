"""Planar 2:1 contraction (cases/contraction), pressure driven, thickened in
the narrow part, with the tutorial's fixedMean end pressures, on the coarse
mesh of 4 cells across (144 cells).

Measured by studies/contraction/contraction_study.py (README, Planar
contraction): the regularised flow rate rises monotonically over 12 to 27
cells across (observed order 5.6; 36 cells 4e-4 lower: not yet
asymptotic), the published model is ill-posed in
about half the cells and never settles, the Newtonian twin converges at
second order.  Here: the regularised run settles with the diagnostic silent
and independent of deltaT, 2 ranks equal serial (also with the uniform end
pressures the tutorial had before), the published model on the same case
is flagged at its first step (and 'illPosed stop' stops it naming the
cell), the Newtonian twin's order, and the channel part as a 1D column
against the exact flow rate.
"""
import math
import shutil

import pytest

from studies.contraction.contraction import (contractionCase, columnCase, columnExact, runContraction, flowRate, settled)
from studies.planar import observedOrder
from shearthickening.foamcase import setEntries, runContinued


@pytest.mark.foam
def test_contraction_regularised_settles_independent_of_time_step(tmp_path):
    # upwind for nn and xi: on meshes below 12 cells across the tutorial's
    # linearUpwind keeps a pseudo-transient oscillation (docs/contraction.md,
    # coarse meshes), and an oscillation's mean is not the point.
    # Upwind settles here: half range 7.0e-5 of Q over t = 70..100 at deltaT
    # 0.1 (4.7e-5 at 0.05), drift -6.6e-5 (-4.6e-5).  Balanced split: the
    # local step carries the old transport (advection and the gradient term)
    # as a source, so the steady state is that of the continuous-time
    # problem: deltaT 0.1 and 0.05 measured 2.0e-5 apart, of the size of the
    # settling left at t = 100 (uniform ends: 4.0e-6), the plain split 0.18
    # apart (12 cells, linearUpwind, deltaT 0.05 and 0.1: 3.6e-8, docs/contraction.md).
    # 1e-4: above the settling left, far below the split error
    means = []
    for dt in (0.1, 0.05):
        case = contractionCase(tmp_path / f"dt{dt:g}", n=4, deltaT=dt, endTime=100, advection="upwind")
        rc, log, _ = runContraction(case)
        assert rc == 0, log[-3000:]
        assert "Ill-posed" not in log and "ill-posed in" not in log   # the regularised model is well-posed
        mean, amplitude, drift = settled(*flowRate(case), 30.0)
        # a jam, a growing mode or an oscillation like linearUpwind's fails
        assert amplitude / mean < 1e-3 and abs(drift) < 1e-3, (dt, amplitude / mean, drift)
        means.append(mean)
    assert abs(means[0] - means[1]) / means[1] < 1e-4, means


def twoRankGap(serial, parallel, start="0"):
    """Largest relative difference of the outlet flow rate between two runs
    (of the same 100 steps)."""
    q = [flowRate(c, start)[1] for c in (serial, parallel)]
    assert len(q[0]) == len(q[1]) == 100
    return max(abs(q[1] - q[0]) / abs(q[0]))


@pytest.mark.foam
@pytest.mark.parametrize("ends", [None, "uniform"])
def test_contraction_two_ranks_equal_serial(tmp_path, ends):
    # the tutorial's linearUpwind for nn and xi, decomposed from t = 0 and
    # split along the flow (plain processor faces), 100 steps: the runs differ
    # only by the linear solvers (tolerances 1e-10 and 1e-12, preconditioned
    # per rank); measured 4.3e-9 (the tutorial's fixedMean ends, whose mean is
    # over the whole patch on every rank) and 2.4e-9 (uniform ends)
    cases = []
    for np_ in (1, 2):
        case = contractionCase(tmp_path / f"np{np_}", n=4, deltaT=0.05, endTime=5, np_=np_, ends=ends)
        rc, log, _ = runContraction(case, np_=np_)
        assert rc == 0, log[-3000:]
        cases.append(case)
    assert twoRankGap(*cases) < 1e-8


@pytest.mark.foam
def test_contraction_two_ranks_limited_scheme_from_a_serial_step(tmp_path):
    # limitedLinear for nn and xi (the tutorial's scheme before linearUpwind).
    # Decomposed from t = 0 it differs from serial by 1.2e-4 in nn after step
    # 1 (5.5e-6 of Q over 100 steps): from the uniform initial nn OpenFOAM's
    # limiter (NVDTVD) has no difference across a face and takes linear or
    # upwind by the sign of round-off in grad(magSqr(nn)), which the
    # decomposition changes (stock scalarTransportFoam does the same,
    # test_foam_parallel_limiter.py).  Continuing one serial step, from a
    # non-uniform state, the runs differ only by the linear solvers as above
    # (measured 2.4e-9; uniform ends 1.7e-9, 3e-13 with every tolerance 1e-14)
    start = contractionCase(tmp_path / "start", n=4, deltaT=0.05, endTime=0.05, np_=2, advection="limitedLinear 1")
    rc, log, _ = runContraction(start)
    assert rc == 0, log[-3000:]
    cases = []
    for np_ in (1, 2):
        case = tmp_path / f"np{np_}"
        shutil.copytree(start, case)
        setEntries(case / "system" / "controlDict", {"endTime": 5.05, "writeInterval": 5.0})
        rc, log = runContinued(case, np_)
        assert rc == 0, log[-3000:]
        cases.append(case)
    assert twoRankGap(*cases, start="0.05") < 1e-8


@pytest.mark.foam
def test_contraction_published_model_is_flagged(tmp_path):
    case = contractionCase(tmp_path / "pub", n=4, model="published", deltaT=0.05, endTime=0.5)
    rc, log, _ = runContraction(case)
    assert rc == 0, log[-3000:]
    assert "Ill-posed: the frozen-state mode stiffness is negative" in log
    case = contractionCase(tmp_path / "stop", n=4, model="published", deltaT=0.05, endTime=0.5, illPosed="stop")
    rc, log, _ = runContraction(case)
    assert rc != 0 and "at cell" in log and "time 0.05" in log, log[-2000:]


@pytest.mark.foam
def test_contraction_newtonian_second_order(tmp_path):
    # Stokes flow of nu = 500 (the suspension's apparent viscosity); the
    # pseudo-transient SIMPLEC iteration has converged to 1e-9 by t = 100 on
    # these meshes (it slows on finer ones: 18 cells across need t = 150);
    # measured order 1.99 with the tutorial's fixedMean ends
    q = []
    for n in (4, 6, 9):
        case = contractionCase(tmp_path / f"n{n}", n=n, model="newtonian", nu=500.0, deltaT=0.05, endTime=100)
        rc, log, _ = runContraction(case)
        assert rc == 0, log[-3000:]
        q.append(flowRate(case)[1][-1])
    p, rich = observedOrder(q, 1.5)
    assert 1.8 < p < 2.3, (q, p)
    assert math.isfinite(rich)


@pytest.mark.foam
def test_contraction_column_converges_to_reference(tmp_path):
    # the upstream channel (half-width 1, G 26) as a 1D column with the
    # tutorial's model and numerics: in developed shear xi is uniform, so its
    # steady flow rate is the reference's (contraction.columnExact).  Measured
    # (studies/contraction/contraction_column.py, docs/contraction.md): periodic ends, error
    # +7.38e-4 on 18 cells and +1.99e-4 on 36 (order 1.9; settled to 1e-8 from
    # t = 442 and 556); uniform fixed end pressures (the contraction tutorial's
    # before, which the suspension's normal stresses meet with a flow across
    # the channel) -1.75e-2 on 18 cells.  The bounds leave about 30 % of each error
    exact = columnExact(26.0)
    err = {}
    for n, periodic in ((18, True), (36, True), (18, False)):
        case = columnCase(tmp_path / f"n{n}_{periodic}", n=n, G=26.0, periodic=periodic, endTime=650.0)
        rc, log, _ = runContraction(case)
        assert rc == 0, log[-3000:]
        mean, amplitude, _ = settled(*flowRate(case), 50.0)
        assert amplitude / mean < 1e-6, (n, periodic, amplitude / mean)   # steady
        err[n, periodic] = mean / exact - 1
    assert 5e-4 < err[18, True] < 1e-3 and 1.4e-4 < err[36, True] < 2.6e-4, err
    assert math.log(err[18, True] / err[36, True], 2) > 1.6, err   # towards second order
    assert -2.3e-2 < err[18, False] < -1.2e-2, err   # the ends' error, 24 times larger


@pytest.mark.foam
def test_contraction_grading_maps_every_mesh_alike(tmp_path):
    # gradingRatio(n, s) = s^((n-1)/n) puts the points at y = (s^(i/n) - 1)/(s - 1):
    # blockMesh's geometric progression samples one mapping on every mesh
    from shearthickening.foamcase import run
    for n in (12, 18):
        case = columnCase(tmp_path / f"n{n}", n=n, grading=4.0)
        run("blockMesh", case)
        pts = (case / "constant" / "polyMesh" / "points").read_text()
        y = sorted({round(float(l.split()[1]), 12) for l in pts.splitlines() if l.startswith("(") and len(l.split()) == 3})
        expected = [(4.0 ** (i / n) - 1) / 3.0 for i in range(n + 1)]
        assert max(abs(a - b) for a, b in zip(y, expected)) < 1e-9 and len(y) == n + 1, (n, y[:3])


def wallPoints(case):
    """Mesh points on the curved wall (0 < x < 1, z = 0), as (x, y - cosine)."""
    import numpy as np
    from shearthickening.foamcase import run
    run("blockMesh", case)
    pts = np.array([[float(v) for v in l.strip("()").split()] for l in
                    (case / "constant" / "polyMesh" / "points").read_text().splitlines()
                    if l.startswith("(") and len(l.split()) == 3])
    wall = 0.75 + 0.25 * np.cos(np.pi * pts[:, 0])
    on = (pts[:, 0] > 0) & (pts[:, 0] < 1) & (pts[:, 2] == 0) & (abs(pts[:, 1] - wall) < 1e-2)
    return pts[on, 0], pts[on, 1] - wall[on]


@pytest.mark.foam
def test_contraction_wall_edges_and_cells_along(tmp_path):
    # the tutorial's wall is blockMesh's Catmull-Rom spline through 21 points:
    # its end tangents are the end chords, so in the end segments it lies off
    # the cosine by up to 4.4e-4 (measured on 27 cells; here on 24 the first
    # point sits near the segment's middle) and meets the straight walls with
    # a kink; --wall polyLine 1000 puts the points within y'' h^2 / 8 = 3e-7
    # of it (docs/contraction.md, the wall edge: the two give the same Q to 2e-5)
    x, dy = wallPoints(contractionCase(tmp_path / "spline", n=24))
    assert 3e-4 < abs(dy).max() < 5e-4 and abs(dy[(x > 0.1) & (x < 0.9)]).max() < 2e-5, abs(dy).max()
    x, dy = wallPoints(contractionCase(tmp_path / "poly", n=24, wall=("polyLine", 1000), along=(24, 36, 24)))
    assert len(x) == 2 * 36 - 1 and abs(dy).max() < 4e-7, (len(x), abs(dy).max())
    with pytest.raises(ValueError):
        contractionCase(tmp_path / "bad", n=4, wall=("arc", 10))


@pytest.mark.foam
def test_contraction_developed_inlet_fixes_the_inflowing_nn(tmp_path):
    # inlet="developed": the inflowing nn is the start's, the steady nn of
    # shear (the developed channel's at every y); the tutorial's zero gradient
    # lets in the non-developed nn next to the axis (docs/contraction.md, where
    # the turn comes from); only the inlet entry changes
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    nn = ParsedParameterFile(str(contractionCase(tmp_path / "dev", n=4, inlet="developed") / "0.orig" / "nn"))
    assert nn["boundaryField"]["inlet"]["type"] == "fixedValue"
    assert str(nn["boundaryField"]["inlet"]["value"]) == str(nn["internalField"])
    assert nn["boundaryField"]["outlet"]["type"] == nn["boundaryField"]["wall"]["type"] == "zeroGradient"
    with pytest.raises(ValueError):
        contractionCase(tmp_path / "bad", n=4, inlet="parabolic")
    # and pimpleFoam keeps it: 20 steps of the start-up, the written inlet nn is still the start's
    case = contractionCase(tmp_path / "run", n=4, inlet="developed", deltaT=0.1, endTime=2)
    rc, log, _ = runContraction(case)
    assert rc == 0, log[-2000:]
    written = ParsedParameterFile(str(case / "2" / "nn"))["boundaryField"]["inlet"]
    assert written["type"] == "fixedValue" and str(written["value"]) == str(nn["internalField"])
    assert math.isfinite(flowRate(case)[1][-1])


@pytest.mark.foam
def test_contraction_ell_reaches_the_model(tmp_path):
    # contraction_study.py --ell L: the regularised model's gradient length
    # (contractionCase's ell=, an entry of shearThickeningCoeffs).  20 steps of
    # the start-up on 4 cells across: Q(t = 2) measured 5.54e-3 at the
    # tutorial's ell 0.2 and 8.19e-3 at 0.4; 10 %: far above the solver
    # tolerances, so a value that does not reach the model fails
    import subprocess
    import sys
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    from studies import ROOT
    q = {}
    for ell in (None, 0.4):
        case = contractionCase(tmp_path / f"ell{ell}", n=4, inlet="developed", deltaT=0.1, endTime=2,
                               **({} if ell is None else {"ell": ell}))
        coeffs = ParsedParameterFile(str(case / "constant" / "turbulenceProperties"))["laminar"]["shearThickeningCoeffs"]
        assert float(coeffs["ell"]) == (0.2 if ell is None else ell)
        rc, log, _ = runContraction(case)
        assert rc == 0, log[-2000:]
        q[ell] = flowRate(case)[1][-1]
    assert q[0.4] / q[None] - 1 > 0.1, q
    # out of the library's range: the study stops before any run, naming the option and the range
    r = subprocess.run([sys.executable, str(ROOT / "studies" / "contraction" / "contraction_study.py"), "regularised",
                        "--ell", "-1"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "--ell" in r.stderr and "0 <= ell <= 1e50" in r.stderr, r.stderr


@pytest.mark.foam
def test_contraction_two_sided_grading_samples_one_mapping(tmp_path):
    # twoSided(axis, wall): two geometric regions, from the axis and towards the wall,
    # whose lengths add up to the half-width and whose cell size is continuous where
    # they meet; blockMesh's multi-grading (yGrading) puts the points on that mapping
    # on every even n, to round-off
    from studies.contraction.contraction import twoSided, yGrading, cellSizes
    from shearthickening.foamcase import run
    r = twoSided(0.12, 0.5)
    (L1, N1, s1), (L2, N2, s2) = r
    assert abs(L1 + L2 - 1) < 1e-12 and N1 == N2 == 0.5, r
    # continuous: the density of the axis region where it ends is that of the wall region where it starts
    assert abs(L1 * math.log(s1) * s1 / (N1 * (s1 - 1)) - L2 * math.log(s2) / (N2 * (s2 - 1))) < 1e-9, r
    for n in (12, 18):
        case = contractionCase(tmp_path / f"n{n}", n=n, grading=r)
        run("blockMesh", case)
        pts = (case / "constant" / "polyMesh" / "points").read_text()
        y = sorted({round(float(l.split()[1]), 12) for l in pts.splitlines()
                    if l.startswith("(") and len(l.split()) == 3 and abs(float(l[1:].split()[0]) + 1.5) < 1e-9})
        m = n // 2
        expected = [L1 * (s1 ** (i / m) - 1) / (s1 - 1) for i in range(m)] + \
                   [L1 + L2 * (s2 ** (i / m) - 1) / (s2 - 1) for i in range(m + 1)]
        assert len(y) == n + 1 and max(abs(a - b) for a, b in zip(y, expected)) < 1e-9, (n, y[:3], expected[:3])
        a, w = cellSizes(n, r)
        assert abs(a - y[1]) < 1e-11 and abs(w - (1 - y[-2])) < 1e-11, (n, a, w)
    # the cells at the ends tend to axis / n and wall / n (first order in 1/n)
    a, w = cellSizes(2000, r)
    assert abs(a * 2000 / 0.12 - 1) < 2e-3 and abs(w * 2000 / 0.5 - 1) < 2e-3, (a * 2000, w * 2000)
    with pytest.raises(ValueError, match="whole numbers"):   # half of 27 cells
        yGrading(27, r)
    with pytest.raises(ValueError, match="finer than the uniform ones"):
        twoSided(0.9, 1.5)


def test_contraction_wall_part_recovers_a_known_split():
    # cellSizes: the first and last intervals of the mapping gradingRatio samples
    from studies.contraction.contraction import cellSizes, wallPart
    for n, s in ((12, 4.0), (18, 0.25), (36, 1.0)):
        y = [i / n if s == 1 else (s ** (i / n) - 1) / (s - 1) for i in range(n + 1)]
        a, w = cellSizes(n, s)
        assert abs(a - y[1]) < 1e-14 and abs(w - (1 - y[-2])) < 1e-14, (n, s, a, w)
    # Q = F(axis cell) + c h_wall^p with c = 1e-3, p = 2 and an F flat near the reference's
    # axis cells (0.0267 to 0.0278): F varies there by 1e-8, 1e-3 of the wall-part
    # differences, so p, c and F come back to about that
    meshes = [(12, 8.0), (18, 4.0), (36, 1.0), (27, 4.0), (18, 8.0), (27, 0.25), (48, 1.0)]
    F = lambda a: 4.2e-3 - 0.02 * (a - 0.027) ** 2
    q = [F(cellSizes(*m)[0]) + 1e-3 * cellSizes(*m)[1] ** 2 for m in meshes]
    p, rich, c, split = wallPart(q, meshes, meshes[:3])
    assert abs(p - 2) < 5e-3 and abs(c / 1e-3 - 1) < 1e-2 and abs(rich / F(0.027) - 1) < 1e-5, (p, c, rich)
    assert max(abs(rest / F(a) - 1) for a, w, rest in split) < 1e-5, split
    with pytest.raises(ValueError, match="no observed order"):   # wall parts that do not shrink
        wallPart([1.0, 2.0, 1.5] + q[3:], meshes, meshes[:3])


@pytest.mark.foam
def test_contraction_continuation_writes_its_end_and_steps_once(tmp_path):
    # continueRun: its last write is at endTime whatever time it starts from (runTime writes
    # count from the start time: endTime / 4 from t = 1 would write 1.55 and 2.1, not 2.2);
    # continuing again from an earlier written time repeats steps, which flowRateSeries keeps
    # once, and the restart reproduces them to round-off (not bit for bit here: the inlet's
    # pressure ramp, to t = 10, is evaluated at the written time 1.6 against the summed
    # 1.6000000000000003, which moves Q by 3e-13 relative)
    import numpy as np
    from studies.contraction.contraction import continueRun, flowRateSeries
    from shearthickening.foamcase import latestTime
    case = contractionCase(tmp_path / "c", n=8, deltaT=0.1, endTime=1.0)
    rc, log, _ = runContraction(case)
    assert rc == 0, log[-2000:]
    rc, log = continueRun(case, 0.1, 2.2)
    assert rc == 0 and abs(float(latestTime(case)) - 2.2) < 1e-9, (rc, latestTime(case), log[-2000:])
    t1, q1 = flowRateSeries(case)
    for d in ("2.2", "1.9"):   # back to t = 1.6, then on to 2.2 again
        shutil.rmtree(case / d)
    rc, log = continueRun(case, 0.1, 2.2)
    assert rc == 0 and abs(float(latestTime(case)) - 2.2) < 1e-9, (rc, latestTime(case), log[-2000:])
    t2, q2 = flowRateSeries(case)
    assert len(t2) == len(t1) == 22 and np.all(np.diff(t2) > 0) and np.abs(t2 - t1).max() < 1e-9, (t1, t2)
    assert np.array_equal(q2[t2 < 1.65], q1[t1 < 1.65]) and np.abs(q2 / q1 - 1).max() < 1e-11, np.abs(q2 / q1 - 1).max()
    with pytest.raises(ValueError, match="after the last written time"):
        continueRun(case, 0.1, 2.0)


def test_contraction_axis_wall_takes_two_sided_meshes():
    # contraction_axis_wall.py N:tsA-W:Q: a two-sided mesh (contraction_study.py --two-sided A W, named
    # as in the run names) enters the split with the axis and wall cells of contraction.twoSided(A, W);
    # on the synthetic split of the test above its Q less the wall part is F(axis cell) to the
    # reference's 1e-5, and a mesh label that is neither a number nor tsA-W stops with the usage
    import subprocess
    import sys
    from studies.contraction.contraction import cellSizes, twoSided
    from studies import ROOT
    F = lambda a: 4.2e-3 - 0.02 * (a - 0.027) ** 2
    meshes = [(12, "8"), (18, "4"), (36, "1"), (24, "ts0.12-1"), (36, "ts0.25-0.5"), (27, "8"), (24, "ts0.25-1")]
    grading = lambda g: twoSided(*map(float, g[2:].split("-"))) if g.startswith("ts") else float(g)
    sizes = [cellSizes(n, grading(g)) for n, g in meshes]
    args = [f"{n}:{g}:{F(a) + 1e-3 * w ** 2!r}" for (n, g), (a, w) in zip(meshes, sizes)]
    script = str(ROOT / "studies" / "contraction" / "contraction_axis_wall.py")
    r = subprocess.run([sys.executable, script, *args], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    for (n, g), (a, w) in zip(meshes[3:], sizes[3:]):
        row = next(l for l in r.stdout.splitlines() if l.startswith(f"| {n} | {g} |")).split("|")
        assert abs(float(row[3]) - a) < 1e-4 and abs(float(row[4]) - w) < 1e-4, (row, a, w)
        assert abs(float(row[7]) / F(a) - 1) < 1e-5, (row, F(a))
    # the last two share an axis cell (0.0114, 0.0113): the check of that pair names them by their labels
    assert "check 27:8 -> 24:ts0.25-1: predicted" in r.stdout, r.stdout
    r = subprocess.run([sys.executable, script, *args[:3], "24:two:4.2e-3"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "tsA-W" in r.stderr, r.stderr


def contractionStudy():
    """studies/contraction/contraction_study.py as a module (a script, not in the package)."""
    import importlib.util
    from studies import ROOT
    spec = importlib.util.spec_from_file_location("contraction_study", ROOT / "studies" / "contraction" / "contraction_study.py")
    study = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(study)
    return study


@pytest.mark.foam
def test_contraction_study_coeffs_reach_the_model(tmp_path):
    # contraction_study.py --coeffs KEY=VALUE: entries of shearThickeningCoeffs
    # (here the stabilisation stencil, which moves Q by 3 % on 27 cells, docs/contraction.md).
    # The library echoes the stencil it runs with; a value it does not allow
    # stops the run with its message naming the entry, which the study reports
    study = contractionStudy()
    study.OUT = tmp_path
    row, t, q, case = study.runOne("regularised", 4, 0.1, 0.3, coeffs={"stabilisationStencil": "compact"})
    assert row["rc"] == 0 and case.name.endswith("_stabilisationStencilcompact"), row
    assert "stabilisationStencil compact" in (case / "log.pimpleFoam").read_text()
    row, *_ = study.runOne("regularised", 4, 0.1, 0.3, coeffs={"stabilisationStencil": "bogus"})
    assert row["rc"] != 0 and "FATAL" in row["failure"] and "stabilisationStencil bogus" in row["failure"], row
    log = (tmp_path / "regularised_n4_dt0.1_stabilisationStencilbogus" / "log.pimpleFoam").read_text()
    assert "stabilisationStencil" in log and "bogus" in log and "compact" in log, log[-1500:]


def test_damped_limit_recovers_an_oscillating_approach():
    # planar.dampedLimit (contraction_study.py's "damped fit"): the two-sided meshes approach their
    # steady Q with a damped oscillation (periods 30 to 150, decay 0.2 to 0.45 per 20), where Aitken's
    # three values return Q(t) itself, 1e-6 to 1e-5 off. On exact data of the model the fit returns
    # L, the decay and the period to the optimiser's tolerance (1e-10 relative in L, well below the
    # 1e-8 the study quotes); with noise of rms 1e-9 (relative, about the solver's scatter) over 700
    # points L comes back to a few 1e-11 (noise / sqrt(points)), asserted to 1e-9, the decay and the
    # period to 1 % (the oscillation is 1e-6 of Q by then, 1e3 times the noise)
    import numpy as np
    from studies.planar import aitken, dampedLimit
    t = np.arange(0, 250.0001, 0.1)
    rng = np.random.default_rng(1)
    for period, decay, noise in ((65.0, 0.35, 0.0), (150.0, 0.45, 0.0), (31.0, 0.19, 0.0), (90.0, 0.39, 1e-9), (np.inf, 0.3, 0.0)):
        a, w = -np.log(decay) / 20, (0 if period == np.inf else 2 * np.pi / period)
        q = 4.2e-3 * (1 + 1e-3 * np.exp(-a * t) * np.cos(w * t + 0.7) + noise * rng.standard_normal(t.size))
        L, rate, P, rms = dampedLimit(t, q, 180, 250)
        assert abs(L / 4.2e-3 - 1) < (1e-10 if noise == 0 else 1e-9), (period, L)
        tol = 1e-3 if noise == 0 else 1e-2
        assert abs(np.exp(-20 * rate) - decay) < tol and rms < 1e-10 + 2 * noise, (period, rate, rms)
        assert abs(P / period - 1) < tol if np.isfinite(period) else P > 100 * 70, (period, P)
    assert abs(aitken(t, q, 20) / 4.2e-3 - 1) < 1e-9   # monotone: Aitken agrees
    # oscillating (a start-up swing of 1 % decaying by 0.5 per 20, period 150: 9e-7 of Q left at t = 250):
    # Aitken has no value (its last-value fallback is 5e-7 or more off), the fit the limit
    q = 4.2e-3 * (1 + 1e-2 * np.exp(-np.log(2) / 20 * t) * np.cos(2 * np.pi / 150 * t))
    assert np.isnan(aitken(t, q, 20)) and abs(aitken(t, q, 20, last=True) / 4.2e-3 - 1) > 5e-7
    assert abs(dampedLimit(t, q, 180, 250)[0] / 4.2e-3 - 1) < 1e-10
    with pytest.raises(ValueError, match="at least 8"):
        dampedLimit(t, q, 249.5, 250)


def test_aitken_line_says_when_the_approach_is_not_monotone(capsys):
    # planar.aitken from Q at t - 40, t - 20, t: the limit of a monotone approach (exact on a geometric
    # one, to round-off: 1e-15 of Q); NaN where the two changes differ in sign or do not shrink, and
    # the study's table says so instead of printing Q(t) as if it were a steady value
    import numpy as np
    from studies.planar import aitken
    t = np.arange(0, 100.0001, 20)
    assert abs(aitken(t, 4.2e-3 * (1 + 1e-3 * 0.3 ** (t / 20)), 20) / 4.2e-3 - 1) < 1e-15
    for q in (1 + 1e-3 * (-0.5) ** (t / 20), 1 + 1e-3 * t):   # oscillating; a steady drift
        assert np.isnan(aitken(t, q, 20)) and aitken(t, q, 20, last=True) == q[-1]
    assert aitken(t, np.full(t.size, 4.2e-3), 20) == 4.2e-3   # settled: Q itself
    study = contractionStudy()
    row = dict(model="regularised", cells=81, mean=4.2e-3, amplitude=1e-9, settledFrom=80.0, illPosed="0")
    study.table([dict(row, n=3, limit=4.2001e-3), dict(row, n=4, limit=float("nan"))], ["regularised"], [3, 4])
    line = next(ln for ln in capsys.readouterr().out.splitlines() if "steady Q (Aitken" in ln)
    assert line.endswith("| 4.2001000e-03 | not monotone (see damped) |"), line


def test_observed_order_on_unequal_refinement_ratios():
    # planar.observedOrder with n cells across: the families 12/18/24/36/48 refine by 1.5 and 4/3 in turn,
    # and at an order below 1 the change 24 -> 36 exceeds 18 -> 24 (ln 1.5 > ln 4/3); the order still
    # exists and comes back (exact data: to the bisection's 1e-9), while growing changes on equal
    # ratios, or a sign change, stay no order
    import numpy as np
    for ns, p in (((18, 24, 36), 0.5), ((18, 24, 36), 0.9), ((24, 36, 48), 2.0), ((12, 18, 27), 1.3)):
        q = [4.2e-3 * (1 + 0.1 * n ** -p) for n in ns]
        got, rich = observedOrder(q, n=ns)
        assert abs(got - p) < 1e-9 and abs(rich / 4.2e-3 - 1) < 1e-12, (ns, p, got, rich)
    assert np.isnan(observedOrder([1.0, 0.9, 0.75], n=(12, 18, 27))[0])   # equal ratios, changes growing
    assert np.isnan(observedOrder([1.0, 0.9, 0.95], n=(18, 24, 36))[0])   # a turn
