"""Skips of the OpenFOAM library and its homogeneous driver, each against the full path (run for real).

Every shortcut must give the answer of the path it skips: the driver the
momentum-coupled one-cell Couette, the planar 2x2 split of E the 3D Jacobi
split, steadyOnly a march to steady state, fixed friction and alpha = 0 the
self-consistent solve with an equivalent setting. Also the guard of the
implicit (backward-Euler) integration. Timings: scripts/bench_skips.py.
"""
import re
import numpy as np
import pytest
from shearthickening.foamcase import (homogeneousCase, runHomogeneous, couetteCase, run, readCsv, setEntry,
                                      addCoeff, shearL)

pytestmark = pytest.mark.foam   # runs OpenFOAM

NN = ["nn_xx", "nn_xy", "nn_xz", "nn_yy", "nn_yz", "nn_zz"]
COLS = ["Sigma_xx", "Sigma_xy", "Sigma_xz", "Sigma_yy", "Sigma_yz", "Sigma_zz"] + NN + ["chi", "Pi", "eta_r"]


def fatal(log):
    assert "FOAM FATAL" in log, log[-1500:]
    return log.split("FOAM FATAL", 1)[1].split("From function", 1)[0]


def relDiff(a, b, cols=COLS):
    """Largest difference per column, relative to that column's largest magnitude."""
    return max(np.max(np.abs(a[c] - b[c])) / max(np.abs(b[c]).max(), 1e-300) for c in cols)


def readField(path):
    """Internal-field values of an ascii volSymmTensorField/volScalarField (uniform or nonuniform)."""
    text = path.read_text()
    m = re.search(r"internalField\s+uniform\s+\(([^)]*)\)", text) or re.search(r"internalField\s+uniform\s+([^;]*);", text)
    if m:
        return np.array([float(x) for x in m.group(1).split()])
    body = re.search(r"internalField\s+nonuniform\s+List<\w+>\s*\d+\s*\((.*?)\)\s*;", text, re.S).group(1)
    return np.array([float(x) for x in body.replace("(", " ").replace(")", " ").split()])


# ---------------------------------------------------------------- implicit guard

def test_implicit_guard_stops_with_cell_value_error_and_remedies(tmp_path):
    gr, dt = 1.0, 0.01  # beta*gammaDot*dt = 0.5 > 0.02 (library default)
    case = homogeneousCase(tmp_path / "c", [(0.5, shearL(gr))], dt, "implicit", steady=True,
                           coeffs={"implicitMaxStrainStep": None})
    rc, log = runHomogeneous(case, check=False)
    msg = fatal(log)
    assert rc != 0 and msg.split("\n", 1)[1].startswith("Implicit integration step too large at cell 0"), msg
    for word in ("beta*gammaDot*deltaT = 0.5", "implicitMaxStrainStep = 0.02", "25 %",
                 "integration exact", "smaller deltaT", "raise implicitMaxStrainStep"):
        assert word in msg, (word, msg)
    # the CSV holds the start row, complete
    lines = (case / "postProcessing" / "homogeneous.csv").read_text().splitlines()
    assert len(lines) == 2 and lines[1].count(",") == lines[0].count(",")


def test_implicit_guard_threshold_is_a_coefficient(tmp_path):
    gr, dt = 1.0, 0.01
    ok = homogeneousCase(tmp_path / "ok", [(0.5, shearL(gr))], dt, "implicit", steady=True,
                         coeffs={"implicitMaxStrainStep": 0.6})
    rc, res = runHomogeneous(ok, check=False)
    assert rc == 0 and res["time"][-1] == pytest.approx(0.5)
    small = homogeneousCase(tmp_path / "small", [(0.5, shearL(gr))], 0.0002, "implicit", steady=True,
                            coeffs={"implicitMaxStrainStep": None})  # 50*1*0.0002 = 0.01: runs
    assert runHomogeneous(small, check=False)[0] == 0
    bad = homogeneousCase(tmp_path / "bad", [(0.5, shearL(gr))], dt, "implicit",
                          coeffs={"implicitMaxStrainStep": 0})
    rc, log = runHomogeneous(bad, check=False)
    assert rc != 0 and "implicitMaxStrainStep" in fatal(log)


def test_csv_rows_are_whole_when_a_run_stops(tmp_path):
    # jams mid-run (phi above frictional jamming, see test_foam_input): every written row is complete
    case = homogeneousCase(tmp_path / "c", [(50.0, shearL(1.0))], 0.01, "exact", coeffs={"phi": 0.6})
    rc, log = runHomogeneous(case, check=False)
    assert rc != 0 and "Shear jammed at cell 0" in log
    lines = (case / "postProcessing" / "homogeneous.csv").read_text().splitlines()
    assert len(lines) > 2 and all(l.count(",") == lines[0].count(",") for l in lines)


# ---------------------------------------------------- a. driver = momentum solve

def test_driver_equals_one_cell_couette(tmp_path):
    gr, ds, strain = 0.1, 0.01, 1.0
    cou = couetteCase(tmp_path / "cou", gr, nCells=1, strainPerStep=ds, strain=strain)
    run("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1", cou)
    tEnd = strain / gr
    tdir = next(d for d in cou.iterdir() if d.is_dir() and re.fullmatch(r"[0-9.e+-]+", d.name)
                and abs(float(d.name) - tEnd) < 1e-9)
    nnC, PiC = readField(tdir / "nn"), readField(tdir / "Pi")
    _, hom = runHomogeneous(homogeneousCase(tmp_path / "hom", [(tEnd, shearL(gr))], ds / gr, "exact"))
    nnH = np.array([hom[c][-1] for c in NN])
    assert np.max(np.abs(nnC - nnH)) < 1e-9 * np.abs(nnH).max(), (nnC, nnH)
    assert PiC[0] == pytest.approx(hom["Pi"][-1], rel=1e-9)


# --------------------------------------------------------------- b. planar split

def couetteWallStress(case):
    run("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1", case)
    log = (case / "log.pimpleFoam").read_text()
    lines = [l for l in (case / "postProcessing" / "wallShearStress" / "0" / "wallShearStress.dat")
             .read_text().splitlines() if l and not l.startswith("#")]
    return log, np.array([float(x) for l in lines[-2:] for x in l.replace("(", " ").replace(")", " ").split()[2:]])


@pytest.mark.parametrize("gr", [0.1, 1.0])
def test_planar_split_equals_3d_split(tmp_path, gr):
    out = {}
    for mode in ("yes", "no"):
        case = couetteCase(tmp_path / mode, gr, nCells=20, strainPerStep=0.02, strain=2.0)
        addCoeff(case / "constant" / "turbulenceProperties", f"planar {mode};")
        log, tau = couetteWallStress(case)
        assert ("(2x2 split)" in log) == (mode == "yes")
        tdir = case / f"{2.0 / gr:g}"
        out[mode] = tau, readField(tdir / "nn"), readField(tdir / "Pi")
    for a, b in zip(out["yes"], out["no"]):
        assert np.max(np.abs(a - b)) <= 1e-10 * np.abs(b).max(), (a, b)


def test_planar_yes_on_3d_mesh_stops(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact", coeffs={"planar": "yes"})
    rc, log = runHomogeneous(case, check=False)
    msg = fatal(log)
    assert rc != 0 and msg.split("\n", 1)[1].startswith("planar yes") and "3 solution directions" in msg, msg


def test_planar_auto_on_2d_mesh(tmp_path):
    case = couetteCase(tmp_path / "c", 1.0, nCells=4, strainPerStep=0.1, strain=0.2)
    log, _ = couetteWallStress(case)
    assert "planar auto (2x2 split)" in log


# ------------------------------------------------------------ c. writeFields ()

def test_no_diagnostic_fields_same_answer(tmp_path):
    res = {}
    for name, fields in (("none", "()"), ("all", "(Sigma xi f chi nuP nuStab jammed)")):
        case = couetteCase(tmp_path / name, 0.1, nCells=10, strainPerStep=0.02, strain=1.0)
        setEntry(case / "constant" / "turbulenceProperties", "writeFields", fields)
        _, tau = couetteWallStress(case)
        tdir = case / "10"
        assert (tdir / "Sigma").exists() == (name == "all") and (tdir / "jammed").exists() == (name == "all")
        res[name] = (tau, (tdir / "nn").read_text(), (tdir / "Pi").read_text())
    assert np.array_equal(res["none"][0], res["all"][0])
    assert res["none"][1:] == res["all"][1:]


# ---------------------------------------------------------------- d. steadyOnly

RATES = [0.01, 0.1, 1.0, 10.0, -0.5]  # a flow curve, then a reversal


def test_steady_only_equals_marching_to_steady_state(tmp_path):
    dt, strain = 0.1, 20.0  # slowest structural mode ~ exp(-3.1 strain): relaxed far below 1e-9
    segs = [(strain / abs(g), shearL(g)) for g in RATES]
    _, m = runHomogeneous(homogeneousCase(tmp_path / "march", segs, dt, "exact", steady=True))
    steady = homogeneousCase(tmp_path / "steady", segs, dt, "exact")
    fh = steady / "system" / "flowHistory"
    fh.write_text(fh.read_text() + "steadyOnly yes;\n")
    _, s = runHomogeneous(steady)
    ends = np.cumsum([int(round(d / dt)) for d, _ in segs])
    rows = np.searchsorted(np.rint(m["time"] / dt).astype(int), ends)
    assert len(s["time"]) == len(segs) and np.allclose(s["time"], m["time"][rows], rtol=1e-12)
    assert np.allclose(s["strain"], m["strain"][rows], rtol=1e-12)
    end = {k: v[rows] for k, v in m.items()}
    for c in COLS + ["xi", "f"]:
        assert np.allclose(s[c], end[c], rtol=1e-9, atol=1e-9 * np.abs(end[c]).max()), (c, s[c], end[c])


def test_steady_only_needs_start_time_zero(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    (case / "0.5").mkdir()
    for f in ("nn", "U"):
        (case / "0.5" / f).write_text((case / "0" / f).read_text())
    fh = case / "system" / "flowHistory"
    fh.write_text(fh.read_text() + "steadyOnly yes;\n")
    rc, log = runHomogeneous(case, check=False)
    assert rc != 0 and "steadyOnly" in fatal(log)


# ------------------------------------------------- e. fixed friction, alpha = 0

SEGS = [(2.0, shearL(1.0)), (20.0, shearL(0.1))]  # from steady at gammaDot_r 1, then a rate drop


def homogeneousRun(tmp_path, name, coeffs, segs=SEGS, dt=0.05):
    return runHomogeneous(homogeneousCase(tmp_path / name, segs, dt, "exact", steady=True, coeffs=coeffs))[1]


@pytest.mark.parametrize("fFixed,PiStar", [(1, 1e-12), (0, 1e12)])
def test_fixed_friction_equals_limit_of_pressure_solve(tmp_path, fFixed, PiStar):
    # Pi > 0 throughout, so f = exp(-PiStar/Pi) -> 1 (PiStar -> 0) or 0 (PiStar -> inf)
    full = homogeneousRun(tmp_path, "full", {"PiStar": PiStar})
    fixed = homogeneousRun(tmp_path, "fixed", {"PiStar": PiStar, "friction": "fixed", "fFixed": fFixed})
    assert np.all(full["Pi"] > 0)
    assert relDiff(fixed, full) < 1e-9
    assert np.all(fixed["f"] == fFixed) and np.allclose(full["f"][1:], fFixed, atol=1e-11)


def test_fixed_friction_input(tmp_path):
    for coeffs, word in (({"friction": "fixed"}, "fFixed"), ({"friction": "fixed", "fFixed": 1.5}, "fFixed"),
                         ({"friction": "sometimes"}, "friction")):
        case = homogeneousCase(tmp_path / f"c{len(word)}{len(coeffs)}", [(1.0, shearL(1.0))], 0.1, "exact",
                               coeffs=coeffs)
        rc, log = runHomogeneous(case, check=False)
        assert rc != 0 and word in fatal(log), (coeffs, log[-800:])


def test_alpha_zero_equals_tiny_alpha(tmp_path):
    segs = [(10.0, shearL(-0.1)), (20.0, shearL(0.1))]  # reversal: Pi solve with history
    zero = homogeneousRun(tmp_path, "zero", {"alpha": 0}, segs)
    tiny = homogeneousRun(tmp_path, "tiny", {"alpha": 1e-20}, segs)
    assert relDiff(zero, tiny) < 1e-9
    both = homogeneousRun(tmp_path, "both", {"alpha": 0, "friction": "fixed", "fFixed": 1, "PiStar": 1e-12}, segs)
    full = homogeneousRun(tmp_path, "bothFull", {"alpha": 1e-20, "PiStar": 1e-12}, segs)
    assert relDiff(both, full) < 1e-9
