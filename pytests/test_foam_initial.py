"""initialNN: nn at the case's first time from the flow (steady), isotropic, zero, or read; a restart from a
later written time always reads nn, so it continues bit for bit. Run for real through the driver."""
import re
import shutil
import numpy as np
import pytest
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL, setEntry
from shearthickening.microstructure import steadyState

pytestmark = pytest.mark.foam   # runs OpenFOAM

NN = ("xx", "xy", "xz", "yy", "yz", "zz")


def firstNN(res):
    return np.array([res[f"nn_{c}"][0] for c in NN])


def case(tmp_path, name, initial, nnFile="absent", segs=None, dt=0.1):
    c = homogeneousCase(tmp_path / name, segs or [(1.0, shearL(-0.3)), (1.0, shearL(0.3))], dt, "exact",
                        coeffs={"initialNN": initial} if initial else None)
    if nnFile == "absent":
        (c / "0" / "nn").unlink()
    elif nnFile == "placeholder":   # any values: only its boundary conditions are used
        f = c / "0" / "nn"
        f.write_text(f.read_text().replace("uniform (0 0 0 0 0 0)", "uniform (-9 1 2 3 4 5)"))
    return c


def test_steady_is_the_local_steady_state(tmp_path):
    """The steady state of the first segment's L (rate independent: solved for L/max|L_ij|), within the
    round-off of the two 6x6 solves."""
    _, res = runHomogeneous(case(tmp_path, "c", "steady"))
    A = steadyState(shearL(-0.3), 0.56, 50.0)
    assert np.allclose(firstNN(res), A[np.triu_indices(3)], rtol=1e-12, atol=1e-14)


def test_steady_without_strain_rate_is_isotropic(tmp_path):
    """Pure rotation has no strain rate: phi/3 I (no structure is built)."""
    W = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    _, res = runHomogeneous(case(tmp_path, "c", "steady", segs=[(1.0, W)]))
    assert np.allclose(firstNN(res), [0.56 / 3, 0, 0, 0.56 / 3, 0, 0.56 / 3], rtol=1e-14, atol=0)  # 15 digits in the CSV


@pytest.mark.parametrize("initial,nnFile,expected", [
    ("isotropic", "placeholder", [0.56 / 3, 0, 0, 0.56 / 3, 0, 0.56 / 3]),
    ("zero", "absent", [0, 0, 0, 0, 0, 0]),
])
def test_isotropic_and_zero(tmp_path, initial, nnFile, expected):
    _, res = runHomogeneous(case(tmp_path, "c", initial, nnFile))
    assert np.allclose(firstNN(res), expected, rtol=1e-14, atol=0)  # 15 digits in the CSV


def test_read_needs_the_field(tmp_path):
    rc, log = runHomogeneous(case(tmp_path, "c", None), check=False)
    msg = log.split("FOAM FATAL", 1)[1]
    assert rc == 1 and "Field nn missing at time 0" in msg and "initialNN" in msg, msg


@pytest.mark.parametrize("initial", ["zero", "steady"])
def test_restart_reads_nn(tmp_path, initial):
    """Written at t = 1, 2, 3 (writeInterval 10 steps); delete 2 and 3 and rerun from 1: the restart reads the
    written nn (initialisation would reset it) and continues bit for bit."""
    full, part = (case(tmp_path, n, initial, segs=[(1.5, shearL(-1.0)), (1.5, shearL(1.0))]) for n in ("f", "p"))
    for c in (full, part):
        setEntry(c / "system" / "controlDict", "writeInterval", "10")
    _, a = runHomogeneous(full)
    runHomogeneous(part)
    shutil.rmtree(part / "2")
    shutil.rmtree(part / "3")
    _, b = runHomogeneous(part)
    assert b["time"][0] == pytest.approx(1.0)
    assert "nn initialised" not in (part / "log.run").read_text()
    rows = np.rint(a["time"] / 0.1).astype(int) >= 10
    # The restart's start row re-solves Pi from the read one (Newton to its tolerance), so that one output
    # value may differ by round-off; the state the run continues from is the written one
    assert a["Pi"][rows][0] == pytest.approx(b["Pi"][0], rel=1e-13)
    for k in a:
        if k != "time":
            assert np.array_equal(a[k][rows][1:], b[k][1:]) and (k == "Pi" or a[k][rows][0] == b[k][0]), k
    assert (full / "3" / "nn").read_text() == (part / "3" / "nn").read_text()


def test_later_start_without_nn_is_initialised(tmp_path):
    """nn absent at a later start time: initialised there (the rule's second case)."""
    c = case(tmp_path, "c", "isotropic", segs=[(1.5, shearL(-1.0)), (1.5, shearL(1.0))])
    setEntry(c / "system" / "controlDict", "writeInterval", "10")
    runHomogeneous(c)
    shutil.rmtree(c / "2")
    shutil.rmtree(c / "3")
    (c / "1" / "nn").unlink()
    _, res = runHomogeneous(c)
    assert re.search(r"nn initialised \(initialNN isotropic\) at time 1\b", (c / "log.run").read_text())
    assert np.allclose(firstNN(res), [0.56 / 3, 0, 0, 0.56 / 3, 0, 0.56 / 3], rtol=1e-14, atol=0)  # 15 digits in the CSV
