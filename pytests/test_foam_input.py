"""Restart equality and bad input for the OpenFOAM library (run for real)."""
import shutil
from pathlib import Path
import numpy as np
import pytest
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL, setEntry, removeEntry, addCoeff, run, readCsv

pytestmark = pytest.mark.foam   # runs OpenFOAM


def test_restart_continues_exactly(tmp_path):
    gr, dt = 0.1, 0.1
    segs = [(10.0, shearL(-gr)), (20.0, shearL(gr))]
    full = homogeneousCase(tmp_path / "full", segs, dt, "exact", steady=True)
    part = homogeneousCase(tmp_path / "part", segs, dt, "exact", steady=True)
    for c in (full, part):
        setEntry(c / "system" / "controlDict", "writeInterval", "150")  # writes t = 15, 30
    _, a = runHomogeneous(full)
    runHomogeneous(part)
    shutil.rmtree(part / "30")
    _, b = runHomogeneous(part)  # startFrom latestTime: continues from t = 15
    assert b["time"][0] == pytest.approx(15.0) and b["time"][-1] == pytest.approx(30.0)
    rows = np.rint(a["time"] / dt).astype(int) >= 150  # the restart's first row is its start state
    # OpenFOAM accumulates time by adding deltaT, a restart reads it back from the folder name:
    # the times agree to round-off, every model column bit for bit
    assert np.allclose(a["time"][rows], b["time"], rtol=1e-13, atol=0)
    for k in a:
        if k != "time":
            assert np.array_equal(a[k][rows], b[k]), (k, np.max(np.abs(a[k][rows] - b[k])))
    for field in ("nn", "Pi"):
        assert (full / "30" / field).read_text() == (part / "30" / field).read_text()


BAD = [
    ("beta", "3", "beta"),
    ("phi", "1.2", "phi"),
    ("xiJ2", "0.9", "xiJ2"),
    ("alpha", "-1", "alpha"),
    ("chi0", "0", "chi0"),
    ("PiStar", "-1", "PiStar"),
    ("integration", "rungeKutta", "integration"),
    ("jamming", "sometimes", "jamming"),
]


def fatalMessage(log):
    """The text of OpenFOAM's fatal error, without the source location that follows it."""
    assert "FOAM FATAL" in log, log[-1500:]
    return log.split("FOAM FATAL", 1)[1].split("From function", 1)[0]


@pytest.mark.parametrize("key,value,named", BAD)
def test_bad_coefficient_stops_with_its_name(tmp_path, key, value, named):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    setEntry(case / "constant" / "turbulenceProperties", key, value)
    rc, log = runHomogeneous(case, check=False)
    msg = fatalMessage(log)
    assert rc != 0 and named in msg.split("file:")[0] and value in msg, msg


# A missing coefficient takes its README default: pytests/test_foam_defaults.py


@pytest.mark.parametrize("name", [None, "shearThickeningCoefs"])
def test_missing_or_misspelt_coefficient_subdictionary(tmp_path, name):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    tp = case / "constant" / "turbulenceProperties"
    text = tp.read_text()
    tp.write_text(text.replace("shearThickeningCoeffs", name) if name else
                  text[:text.index("shearThickeningCoeffs")] + "}\n")
    rc, log = runHomogeneous(case, check=False)
    msg = fatalMessage(log)
    assert rc != 0 and "Subdictionary shearThickeningCoeffs missing in laminar" in msg and "alpha" not in msg, msg
    if name:
        assert f"closest entry found: {name}" in msg, msg


def test_unknown_entries_are_reported_with_the_closest_name(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    tp = case / "constant" / "turbulenceProperties"
    addCoeff(tp, "integraton implicit;")
    addCoeff(tp, "PIStar 2;")
    runHomogeneous(case)   # a warning, not an error: the run goes on
    log = (case / "log.run").read_text()
    assert "unknown entry integraton (ignored); did you mean integration?" in log, log[-3000:]
    assert "unknown entry PIStar (ignored); did you mean PiStar?" in log, log[-3000:]


def test_limit_policy_needs_chiMax(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    setEntry(case / "constant" / "turbulenceProperties", "jamming", "limit")
    rc, log = runHomogeneous(case, check=False)
    assert rc != 0 and "chiMax" in fatalMessage(log)


def test_both_kinds_of_jamming_point(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    addCoeff(case / "constant" / "turbulenceProperties", "phiJ1 0.65;")
    rc, log = runHomogeneous(case, check=False)
    assert rc != 0 and "phiJ1" in fatalMessage(log)


def test_unknown_write_field(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    addCoeff(case / "constant" / "turbulenceProperties", "writeFields (Sigma nonsense);")
    rc, log = runHomogeneous(case, check=False)
    msg = fatalMessage(log)
    assert rc != 0 and "nonsense" in msg and "writeFields" in msg.split("file:")[0], msg


def test_segment_not_a_multiple_of_the_step(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.05, shearL(1.0))], 0.1, "exact")
    rc, log = runHomogeneous(case, check=False)
    assert rc != 0 and "not a positive multiple of deltaT" in fatalMessage(log)


def test_jammed_state_stops_naming_the_cell(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(5.0, shearL(1.0))], 0.01, "exact",
                           coeffs={"phi": "0.6"})
    rc, log = runHomogeneous(case, check=False)
    msg = fatalMessage(log)
    assert rc != 0 and "cell 0" in msg and "xi =" in msg and "jamming limit" in msg, msg


def test_limit_policy_runs_above_jamming(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(5.0, shearL(1.0))], 0.01, "exact",
                           coeffs={"phi": "0.6", "jamming": "limit", "chiMax": "1e5"})
    _, res = runHomogeneous(case)
    assert np.all(np.isfinite(res["eta_r"])) and res["chi"].max() == pytest.approx(1e5)
    import shearthickening as st
    from shearthickening import protocols
    ref = protocols.startup(st.Parameters(phi=0.6, chiMax=1e5), 1.0, strain=res["strain"], A0=np.zeros((3, 3)))
    assert np.allclose(res["eta_r"], ref["eta_r"], rtol=1e-8)


def test_missing_nn_field(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    (case / "0" / "nn").unlink()
    rc, log = runHomogeneous(case, check=False)
    assert rc != 0 and "nn" in fatalMessage(log)


def test_nn_of_the_wrong_class(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    f = case / "0" / "nn"
    f.write_text(f.read_text().replace("volSymmTensorField", "volTensorField")
                 .replace("uniform (0 0 0 0 0 0)", "uniform (0 1 0 0 0 0 0 0 0)"))
    rc, log = runHomogeneous(case, check=False)
    assert rc != 0 and "while reading object nn" in fatalMessage(log)


def test_malformed_segment(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    f = case / "system" / "flowHistory"
    f.write_text(f.read_text().replace("(0.0 1.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0)", "(0 1 0 0 0)"))
    rc, log = runHomogeneous(case, check=False)
    assert rc != 0 and "flowHistory.segments" in fatalMessage(log)
