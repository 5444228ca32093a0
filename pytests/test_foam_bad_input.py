"""Inputs that used to crash (SIGFPE) or pass silently: each now stops with a fatal error naming the entry,
the cell or the time, or (a huge strain per step) runs exactly. Run for real, through the homogeneous
driver or pimpleFoam."""
import numpy as np
import pytest
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL, setEntry, run, readCsv
from shearthickening.microstructure import steadyState

pytestmark = pytest.mark.foam   # runs OpenFOAM


def fatalMessage(log):
    assert "FOAM FATAL" in log, log[-1500:]
    return log.split("FOAM FATAL", 1)[1].split("From function", 1)[0]


def stops(case, *words):
    """The run exits with status 1 and a fatal message containing every word."""
    rc, log = runHomogeneous(case, check=False)
    msg = fatalMessage(log)
    assert rc == 1 and all(w in msg for w in words), (rc, msg)
    return msg


@pytest.mark.parametrize("nu", ["0", "-1"])
def test_solvent_viscosity_out_of_range(tmp_path, nu):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1)
    setEntry(case / "constant" / "transportProperties", "nu", nu)
    stops(case, f"nu = {nu}", "cell 0", "transportProperties")


@pytest.mark.parametrize("dt,duration", [(0.0, 1.0), (1e-300, 1e-299)])
def test_time_step_zero(tmp_path, dt, duration):
    # OpenFOAM v1912 reads deltaT 1e-300 as 0
    case = homogeneousCase(tmp_path / "c", [(duration, shearL(1.0))], dt)
    stops(case, "deltaT = 0", "allowed: > 0")


def test_step_count_beyond_a_label(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1e12, shearL(1.0))], 0.1)
    stops(case, "Segment 0 takes", "steps", "2147483647")


@pytest.mark.parametrize("strain", [3e17, 1e18, 1e90])
def test_any_strain_in_one_step_is_exact(tmp_path, strain):
    """One step of strain 3e17 to 1e90 (the matrix exponential halves as often as it needs): nn is the
    steady state of the flow, which does not depend on the rate, to round-off of the 6x6 solve."""
    case = homogeneousCase(tmp_path / "c", [(strain, shearL(1.0))], strain)
    _, res = runHomogeneous(case)
    A = steadyState(shearL(1.0), 0.56, 50.0)
    nn = [res[f"nn_{c}"][-1] for c in ("xx", "xy", "xz", "yy", "yz", "zz")]
    assert np.allclose(nn, A[np.triu_indices(3)], rtol=1e-9, atol=1e-12), (nn, A)
    assert np.isfinite(res["eta_r"]).all()


def test_velocity_gradient_beyond_the_bound(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1e160))], 1.0)
    stops(case, "Segment 0", "beyond 1e50")


def test_segment_not_traceless(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, np.diag([1.0, 0.0, 0.0]))], 0.1)
    stops(case, "Segment 0", "tr(L) = 1", "incompressible")


def test_csv_parent_is_a_file(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1)
    (case / "aFile").write_text("x")
    setEntry(case / "system" / "flowHistory", "csvFile", '"aFile/h.csv"')
    stops(case, "csvFile", "aFile")


def test_absolute_csv_path_is_honoured(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1)
    target = tmp_path / "elsewhere" / "h.csv"
    setEntry(case / "system" / "flowHistory", "csvFile", f'"{target}"')
    run("blockMesh > log.blockMesh 2>&1 && shearThickeningHomogeneousFoam > log.run 2>&1", case)
    assert len(readCsv(target)["time"]) == 11 and not (case / "postProcessing").exists()


def test_nn_not_positive_semidefinite(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, nn0=(-0.1, 0, 0, 0.33, 0, 0.33))
    stops(case, "nn at cell 0", "not positive semidefinite")


@pytest.mark.parametrize("field,dims", [("Pi", "[0 1 0 0 0 0 0]"), ("nn", "[0 2 -2 0 0 0 0]")])
def test_field_of_wrong_dimensions(tmp_path, field, dims):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1)
    nn = (case / "0" / "nn").read_text()
    if field == "Pi":
        nn = nn.replace("volSymmTensorField", "volScalarField").replace("object      nn", "object      Pi") \
               .replace("uniform (0 0 0 0 0 0)", "uniform 1")
    (case / "0" / field).write_text(nn.replace("[0 0 0 0 0 0 0]", dims))
    stops(case, f"Field {field} has dimensions {dims}")


def test_stabilisation_zero(tmp_path):
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, coeffs={"stabilisation": "0"})
    stops(case, "stabilisation = 0", "out of range")


def test_dimensioned_coefficient_of_wrong_dimensions(tmp_path):
    """OpenFOAM's own dimensioned read would abort (SIGABRT); the library names the entry."""
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, coeffs={"PiStar": "[0 1 0 0 0 0 0] 1"})
    stops(case, "Entry PiStar", "dimensions [0 1 0 0 0 0 0]")


@pytest.mark.parametrize("form", ["[0 2 -2 0 0 0 0] 2", "PiStar [0 2 -2 0 0 0 0] 2", "2"])
def test_dimensioned_coefficient_forms(tmp_path, form):
    """PiStar with dimensions, with its name and dimensions (the older dimensioned form), or bare: the same run."""
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, coeffs={"PiStar": form})
    _, res = runHomogeneous(case)
    ref = homogeneousCase(tmp_path / "r", [(2.0, shearL(0.5))], 0.2, coeffs={"PiStar": "1"})
    _, b = runHomogeneous(ref)
    # eta_r depends on the strain and on gammaDot nu/PiStar only: PiStar 2 at rate 1 is PiStar 1 at
    # rate 0.5 over the same strain (round-off of the different numbers only)
    assert np.allclose(res["eta_r"], b["eta_r"], rtol=1e-12), (res["eta_r"], b["eta_r"])


CAVITY = {
    "system/blockMeshDict": """FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 0.1) (1 0 0.1) (1 1 0.1) (0 1 0.1));
blocks (hex (0 1 2 3 4 5 6 7) (8 8 1) simpleGrading (1 1 1));
boundary (lid { type wall; faces ((3 7 6 2)); } walls { type wall; faces ((0 4 7 3) (2 6 5 1) (1 5 4 0)); }
          frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); });
""",
    "system/controlDict": """FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
application pimpleFoam; libs ("libshearThickeningStress.so"); startFrom startTime; startTime 0;
stopAt endTime; endTime 5; deltaT 0.05; writeControl runTime; writeInterval 5; runTimeModifiable false;
""",
    "constant/transportProperties": "FoamFile { version 2.0; format ascii; class dictionary; object transportProperties; }\n"
                                    "transportModel Newtonian; nu 0.001;\n",
    "constant/turbulenceProperties": "FoamFile { version 2.0; format ascii; class dictionary; object turbulenceProperties; }\n"
                                     "simulationType laminar; laminar { laminarModel shearThickening;"
                                     " shearThickeningCoeffs { initialNN steady; } }\n",
    "system/fvSchemes": """FoamFile { version 2.0; format ascii; class dictionary; object fvSchemes; }
ddtSchemes { default Euler; } gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,U) Gauss linear; div(phi,nn) Gauss upwind; div(Sigma) Gauss linear;
             div((nuEff*dev2(T(grad(U))))) Gauss linear; }
laplacianSchemes { default Gauss linear corrected; } interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""",
    "system/fvSolution": """FoamFile { version 2.0; format ascii; class dictionary; object fvSolution; }
solvers { p { solver PCG; preconditioner DIC; tolerance 1e-10; relTol 0; } pFinal { $p; }
          "(U|nn)" { solver PBiCGStab; preconditioner DILU; tolerance 1e-12; relTol 0; } "(U|nn)Final" { $U; } }
PIMPLE { nOuterCorrectors 1; nCorrectors 2; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
""",
    "0/U": """FoamFile { version 2.0; format ascii; class volVectorField; object U; }
dimensions [0 1 -1 0 0 0 0]; internalField uniform (0 0 0);
boundaryField { lid { type fixedValue; value uniform (100 0 0); } walls { type noSlip; } frontAndBack { type empty; } }
""",
    "0/p": """FoamFile { version 2.0; format ascii; class volScalarField; object p; }
dimensions [0 2 -2 0 0 0 0]; internalField uniform 0;
boundaryField { lid { type zeroGradient; } walls { type zeroGradient; } frontAndBack { type empty; } }
""",
}


def cavity(tmp_path):
    case = tmp_path / "cavity"
    for name, text in CAVITY.items():
        (case / name).parent.mkdir(parents=True, exist_ok=True)
        (case / name).write_text(text)
    run("blockMesh > log.blockMesh 2>&1", case)
    return case


def test_velocity_of_wrong_dimensions_in_pimpleFoam(tmp_path):
    """pimpleFoam would abort (SIGABRT) in its momentum equation; the model names the field first."""
    case = cavity(tmp_path)
    u = case / "0" / "U"
    u.write_text(u.read_text().replace("[0 1 -1 0 0 0 0]", "[0 1 0 0 0 0 0]"))
    r = run("pimpleFoam > log.run 2>&1", case, check=False)
    msg = fatalMessage((case / "log.run").read_text())
    assert r.returncode == 1 and "Field U has dimensions [0 1 0 0 0 0 0]" in msg, msg


def test_diverging_cavity_names_cell_and_time(tmp_path):
    """A 2D lid-driven cavity at Courant number 40 (lid speed 100, 8x8 cells, deltaT 0.05, nu 0.001) diverges
    within a few steps; it used to end in SIGFPE inside advanceExact. The velocity gradient now stops it
    with a message naming the cell and the time. No 0/nn: initialNN steady. Since the balanced split of
    the nn update and its advection, the local step carries the old state's advection at Courant number 40
    as a source, and the first step may already stop, with the jamming message (cell, xi, time); either
    stop is a clear one."""
    case = cavity(tmp_path)
    r = run("pimpleFoam > log.run 2>&1", case, check=False)
    msg = fatalMessage((case / "log.run").read_text())
    assert r.returncode == 1 and "at time" in msg, msg
    assert "Velocity gradient diverging at cell" in msg or "Shear jammed at cell" in msg, msg
