"""What a user meets on a first case of their own: silent mistakes get a warning at start-up,
a negative xi is a state and not jamming, a jammed boundary value names its patch.

Each test runs the library (the homogeneous driver, a few steps) and reads its log.
"""
import re

import numpy as np
import pytest

from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL, addCoeff

pytestmark = pytest.mark.foam

REG = {"regularisation": "xiRelaxation", "gammaXi": 0.05, "ell": 0}
SHEAR = [(0.2, shearL(1.0))]


def log(case):
    return (case / "log.run").read_text()


def test_coefficients_outside_their_dictionary_warn(tmp_path):
    """phi and alpha written in laminar {} next to shearThickeningCoeffs: each named, the run goes on."""
    c = homogeneousCase(tmp_path / "c", SHEAR, 0.1)
    tp = c / "constant" / "turbulenceProperties"
    tp.write_text(tp.read_text().replace("laminarModel    shearThickening;",
                                         "laminarModel    shearThickening;\n    phi 0.5;\n    alpha 90;"))
    rc, _ = runHomogeneous(c)
    text = log(c)
    for key in ("phi", "alpha"):
        assert f"Entry {key} in laminar {{}} is not read" in text, text[-3000:]
    assert "laminarModel in laminar" not in text  # only coefficients are named


@pytest.mark.parametrize("phi, expect", [(0.95, "at or above frictionless jamming"),
                                         (0.60, "at or above frictional jamming"),
                                         (0.56, None)])
def test_phi_at_jamming_warns(tmp_path, phi, expect):
    """The paper's xiJ1, xiJ2 correspond to phiJ1 = 0.65, phiJ2 = 0.57 (xi_inf proportional to phi)."""
    c = homogeneousCase(tmp_path / "c", SHEAR, 0.1, coeffs={"phi": phi})
    runHomogeneous(c, check=False)
    text = log(c)
    if expect is None:
        assert "jamming (phiJ" not in text
    else:
        line = next(ln for ln in text.splitlines() if f"is {expect}" in ln)
        assert float(line.split("phi = ")[1].split()[0]) == pytest.approx(phi)


@pytest.mark.parametrize("ell, expect", [(5.0, "is larger than the mesh"),
                                         (0.01, "is below the smallest cell spacing"),
                                         (0.5, None)])
def test_ell_against_the_mesh_warns(tmp_path, ell, expect):
    """The driver's cube is 1 m across; 4 x 4 x 4 cells of 0.25 m."""
    c = homogeneousCase(tmp_path / "c", SHEAR, 0.1, coeffs={**REG, "ell": ell}, nCells=4)
    runHomogeneous(c, check=False)
    text = log(c)
    if expect is None:
        assert f"ell = {ell:g} m is" not in text
    else:
        assert f"ell = {ell:g} m {expect}" in text, text[-3000:]


def writeXi(case, value):
    (case / "0" / "xi").write_text(
        "FoamFile { version 2.0; format ascii; class volScalarField; object xi; }\n"
        f"dimensions [0 0 0 0 0 0 0];\ninternalField uniform {value!r};\n"
        "boundaryField { box { type zeroGradient; } }\n")


def test_negative_xi_is_a_state_not_jamming(tmp_path):
    """A slightly negative xi (what an unbounded scheme writes) starts the run: chi below chi0, a
    finite pressure, never 'Shear jammed'. Before, the pressure solve found no bracket and jammed."""
    c = homogeneousCase(tmp_path / "c", SHEAR, 0.001, coeffs=REG, nn0=[0.2, -0.05, 0, 0.15, 0, 0.1])
    writeXi(c, -0.02)
    rc, out = runHomogeneous(c, check=False)
    text = log(c)
    assert rc == 0, text[-3000:]
    assert "xi < 0 in 1 cells of xi (min -0.02)" in text
    assert out["xi"][0] == pytest.approx(-0.02)
    assert np.all(np.isfinite(out["Pi"])) and np.all(out["chi"][:1] < 2.4)  # chi0/(1 + 0.02/xiJ)^2


@pytest.mark.parametrize("value", [-1.5, 0.9])
def test_xi_file_out_of_range_is_an_error(tmp_path, value):
    """Far below zero (a sign mistake) or at frictionless jamming (0.88): a fatal error naming the
    cell, the file and the allowed range."""
    c = homogeneousCase(tmp_path / "c", SHEAR, 0.1, coeffs=REG)
    writeXi(c, value)
    rc, _ = runHomogeneous(c, check=False)
    text = log(c)
    assert rc != 0
    assert f"xi at cell 0 = {value:g}" in text and "allowed: -xiJ1 <= xi < xiJ1 = 0.88" in text, text[-3000:]
    assert "Remove the file" in text


# ---- OpenFOAM's own planarContraction switched to the model (pytests/stock.py) --------------------

def runStock(case):
    from shearthickening.foamcase import run
    run("blockMesh > log.blockMesh 2>&1", case)
    r = run("pimpleFoam > log.pimpleFoam 2>&1", case, check=False)
    return r.returncode, (case / "log.pimpleFoam").read_text()


def test_initialNN_steady_from_rest_with_inflow(tmp_path):
    """From rest with a fixed inflow the first cells are compressed without shear: no steady structure
    exists there. The message names the cell and the options that apply (it named neither)."""
    import stock
    rc, text = runStock(stock.planarContraction(tmp_path / "c", initialNN="steady"))
    assert 0 < rc < 128, text[-3000:]
    assert "initialNN steady: no unique steady microstructure at cell 0" in text
    assert "Use initialNN isotropic or zero" in text


def test_jammed_inlet_value_names_the_boundary_condition(tmp_path):
    """An inlet nn of 0.9 I has xi = 0.9 >= xiJ1 = 0.88 wherever the face is compressed: the message
    is about the patch's value, not the 'jamming limit' option that cannot help there."""
    import stock
    c = stock.planarContraction(tmp_path / "c")
    stock.sub(c / "0" / "nn", r"inlet\s*\{[^}]*\}", "inlet { type fixedValue; value uniform (0.9 0 0 0.9 0 0.9); }")
    rc, text = runStock(c)
    assert 0 < rc < 128, text[-3000:]
    assert "Shear jammed at face" in text and "of patch inlet" in text, text[-3000:]
    assert "The value is the boundary condition's: set nn on patch inlet" in text
    assert "jamming limit" not in text.split("Shear jammed")[1]


def test_diverging_coupling_stops_early(tmp_path):
    """cases/cavity (deltaT 0.2) with 'jamming limit; chiMax 1000;', what the jam message used to advise:
    the strain per step grew 1.7, 4.5, 12.6, 192, 2922 ... until the 1e6 check (or a SIGFPE in the U
    solve). Now the run stops at about 12 with the message that the coupling diverges and what to change."""
    from shearthickening.foamcase import CASES, copyCase, run
    c = copyCase(CASES / "cavity", tmp_path / "c")
    tp = c / "constant" / "turbulenceProperties"
    tp.write_text(tp.read_text().replace("jamming     stop;", "jamming limit; chiMax 1000;"))
    cd = c / "system" / "controlDict"
    cd.write_text(re.sub(r"^endTime\s+[^;]*;", "endTime 8;", cd.read_text(), flags=re.M))
    run("cp -r 0.orig 0 && blockMesh > log.blockMesh 2>&1", c)
    r = run("pimpleFoam > log.pimpleFoam 2>&1", c, check=False)
    text = (c / "log.pimpleFoam").read_text()
    assert 0 < r.returncode < 128, text[-3000:]
    m = re.search(r"Flow diverging at time \S+: the strain per step max \|dU_i/dx_j\| deltaT grew "
                  r"(\S+) -> (\S+) -> (\S+)", text)
    assert m, text[-3000:]
    assert float(m.group(3)) < 1e3  # stopped while the numbers still say why
    assert "Velocity gradient diverging" not in text and "PIMPLE settings of docs/spatial.md" in text


def test_parallel_messages_name_the_undecomposed_cell(tmp_path):
    """A cell-level error on 2 ranks names the cell as the user's (undecomposed) mesh numbers it,
    not a processor's local label or -1: a 0/xi at frictionless jamming in cell 13 of 20."""
    from shearthickening.foamcase import couetteCase, run
    c = couetteCase(tmp_path / "c", 1.0, nCells=20, strain=0.01)
    addCoeff(c / "constant" / "turbulenceProperties", "regularisation xiRelaxation; gammaXi 0.05; ell 0;")
    values = ["0.5"] * 20
    values[13] = "0.9"
    (c / "0" / "xi").write_text(
        "FoamFile { version 2.0; format ascii; class volScalarField; object xi; }\n"
        f"dimensions [0 0 0 0 0 0 0];\ninternalField nonuniform List<scalar> 20({' '.join(values)});\n"
        "boundaryField { \"(top|bottom)\" { type zeroGradient; } \"(left|right)\" { type cyclic; }"
        " frontAndBack { type empty; } }\n")
    (c / "system" / "decomposeParDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
        "numberOfSubdomains 2;\nmethod simple;\ncoeffs { n (1 2 1); }\n")
    run("blockMesh > log.blockMesh 2>&1 && decomposePar > log.decomposePar 2>&1", c)
    r = run("mpirun --allow-run-as-root --oversubscribe -np 2 pimpleFoam -parallel > log.pimpleFoam 2>&1", c,
            check=False)
    text = (c / "log.pimpleFoam").read_text()
    assert r.returncode != 0
    assert "xi at cell 13 = 0.9" in text, text[-3000:]


def test_steady_path_with_loose_tolerances(tmp_path):
    """simpleFoam on cases/pipeSteady with a stock tutorial's solver tolerances (relTol 0.05 and 0.1):
    the second iterate is far from a flow and jams. The message says so and how to solve tightly."""
    from shearthickening.foamcase import CASES, copyCase, run
    c = copyCase(CASES / "pipeSteady", tmp_path / "c")
    fv = c / "system" / "fvSolution"
    fv.write_text(fv.read_text().replace("tolerance 1e-10; relTol 0;", "tolerance 1e-6; relTol 0.05;")
                  .replace("tolerance 1e-12; relTol 0;", "tolerance 1e-6; relTol 0.1;"))
    run("cp -r 0.orig 0 && blockMesh > log.blockMesh 2>&1", c)
    r = run("simpleFoam > log.simpleFoam 2>&1", c, check=False)
    text = (c / "log.simpleFoam").read_text()
    assert 0 < r.returncode < 128, text[-3000:]
    assert "Shear jammed at cell" in text and "On the steady path an unconverged iterate can jam" in text
