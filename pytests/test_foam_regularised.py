"""The library's regularised model (regularisation xiRelaxation; gammaXi, ell) against the reference.

xi is a state relaxing to xi_inst over the strain gammaXi. For a frozen L the library's update of
(nn, xi) is the exponential of the augmented 8x8 matrix and the reference's the same system in
closed form, so a piecewise-constant history agrees to round-off and the CSV's 15 digits (1e-9).
"""
import shutil
import numpy as np
import pytest
import shearthickening as st
from shearthickening import protocols
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL, setEntry
from test_foam_wellposed import steadyCase, field

pytestmark = pytest.mark.foam   # runs OpenFOAM

REG = {"regularisation": "xiRelaxation", "gammaXi": 0.005, "ell": 0}
P = st.Parameters(gammaXi=0.005)
NN = ["nn_xx", "nn_xy", "nn_xz", "nn_yy", "nn_yz", "nn_zz"]


def compare(foam, segs, dt, A0, p=P):
    ref = protocols.history(p, segs, A0, [int(round(d / dt)) for d, _ in segs])
    assert np.allclose(foam["time"], ref["time"], rtol=1e-12, atol=1e-12)
    # relative where eta_r >= 1, absolute below: an empty structure has eta_r = 0 up to round-off
    e_eta = np.max(np.abs(foam["eta_r"] - ref["eta_r"]) / np.maximum(np.abs(ref["eta_r"]), 1.0))
    e_xi = np.max(np.abs(foam["xi"] - ref["xi"]))
    e_nn = max(np.max(np.abs(foam[c] - ref[c])) for c in NN)
    return e_eta, e_xi, e_nn


# r dt = strainStep/gammaXi: 0.4 (substeps on the vector), 1, 2, 5, 20 and 200 (the resolvent of
# xi's row: r dt >= 0.5 and twice |M dt|_1), 20 with |M dt|_1 about 36 (the squaring of the 8x8
# blocks)
@pytest.mark.parametrize("gr, strainStep, gx", [(0.1, 0.002, 0.005), (0.1, 0.005, 0.005),
                                                (0.1, 0.01, 0.005), (0.03, 0.01, 0.002),
                                                (1.0, 0.1, 0.005), (1.0, 1.0, 0.005), (1.0, 1.0, 0.05)])
def test_reversal_exact(tmp_path, gr, strainStep, gx):
    """Reversal from the steady state, every step against the reference (xi, nn, eta_r): exact
    for piecewise-constant L at any step, even 200 gammaXi per step."""
    dt = strainStep / gr
    segs = [(2.0 / gr, shearL(-gr)), (2.0 / gr, shearL(gr))]
    c = homogeneousCase(tmp_path / "c", segs, dt, "exact", steady=True, coeffs={**REG, "gammaXi": gx})
    _, foam = runHomogeneous(c)
    e = compare(foam, segs, dt, st.steadyState(segs[0][1], 0.56, 50), P.with_(gammaXi=gx))
    assert max(e) < 1e-9, e


def test_startup_rest_and_planar_extension(tmp_path):
    """From an empty microstructure (xi starts at xi_inst = 0), through a segment at rest (E = 0:
    xi and nn stay), then planar extension: the reference carries xi across the segments."""
    dt = 0.01
    segs = [(1.0, shearL(1.0)), (0.5, np.zeros((3, 3))), (1.0, np.diag([1.0, -1.0, 0.0]))]
    c = homogeneousCase(tmp_path / "c", segs, dt, "exact", coeffs=REG)
    _, foam = runHomogeneous(c)
    e = compare(foam, segs, dt, np.zeros((3, 3)))
    assert max(e) < 1e-9, e
    rest = (foam["time"] > 1.0 + 1e-9) & (foam["time"] < 1.5 - 1e-9)
    assert np.ptp(foam["xi"][rest]) == 0.0


def test_steady_flow_curve_unchanged(tmp_path):
    """steadyOnly: the regularised steady state is the published one (xi = xi_inst) to 1e-12."""
    rates = [0.001, 0.03, 1.0, 100.0]
    out = {}
    for name, co in (("pub", {}), ("reg", REG)):
        segs = [(1.0, shearL(g)) for g in rates]
        c = homogeneousCase(tmp_path / name, segs, 1.0, "exact", coeffs=co)
        (c / "system" / "flowHistory").write_text((c / "system" / "flowHistory").read_text()
                                                  + "steadyOnly yes;\n")
        _, out[name] = runHomogeneous(c)
    for k in ("eta_r", "Pi", "xi", "nn_xy"):
        assert np.allclose(out["reg"][k], out["pub"][k], rtol=1e-12, atol=0), k


def test_restart_continues_exactly(tmp_path):
    """xi is state: written with full precision and read back, so a restart continues bit for bit."""
    gr, dt = 0.1, 0.1
    segs = [(10.0, shearL(-gr)), (20.0, shearL(gr))]
    full = homogeneousCase(tmp_path / "full", segs, dt, "exact", steady=True, coeffs=REG)
    part = homogeneousCase(tmp_path / "part", segs, dt, "exact", steady=True, coeffs=REG)
    for c in (full, part):
        setEntry(c / "system" / "controlDict", "writeInterval", "105")  # t = 10.5: just after the reversal
    _, a = runHomogeneous(full)
    runHomogeneous(part)
    for t in part.iterdir():
        if t.name not in ("0", "10.5") and t.name[0].isdigit():
            shutil.rmtree(t)
    _, b = runHomogeneous(part)
    rows = np.rint(a["time"] / dt).astype(int) >= 105
    for k in a:
        if k != "time":
            assert np.array_equal(a[k][rows], b[k]), (k, np.max(np.abs(a[k][rows] - b[k])))
    last = sorted((d.name for d in full.iterdir() if d.name[0].isdigit()), key=float)[-1]
    for f in ("nn", "Pi", "xi"):
        assert (full / last / f).read_text() == (part / last / f).read_text()


def test_regularised_thickened_2d_is_well_posed(tmp_path):
    """The diagnostic at frozen (nn, xi): positive where the published model is not (+231 at
    gammaDot_r = 1 against -352, the reference's value to 1e-6)."""
    from shearthickening.tangent import minMode2D
    c = steadyCase(tmp_path, 1.0, planar=True, coeffs=REG)
    runHomogeneous(c)
    SH = st.flows.shear().Lhat
    A = st.steadyState(SH, 0.56, 50)
    E = 0.5 * (SH + SH.T)
    xi = float(st.jammingCoordinate(A, st.splitE(E)[0]))
    assert field(c, "modeStiffness")[0] == pytest.approx(minMode2D(A, E, P, xi)[0], rel=1e-6)
    assert field(c, "wellPosed")[0] == 1.0
    assert "ill-posed" not in (c / "log.run").read_text().replace("illPosed", "")


@pytest.mark.parametrize("coeffs, msg", [
    ({**REG, "gammaXi": 0}, "gammaXi = 0 is out of range; allowed: 0 < gammaXi <= 1e50"),
    ({**REG, "ell": -0.1}, "is out of range; allowed: 0 <= ell <= 1e50 [m]"),
    ({"regularisation": "xiRelaxation", "ell": 0}, "Entry gammaXi missing: regularisation xiRelaxation"),
    ({"regularisation": "xiRelaxation", "gammaXi": 0.005}, "Entry ell missing: regularisation xiRelaxation"),
    ({"regularisation": "lagPi"}, "regularisation lagPi: unknown; allowed: none xiRelaxation"),
])
def test_bad_entries(tmp_path, coeffs, msg):
    c = homogeneousCase(tmp_path / "c", [(1.0, shearL(0.1))], 0.1, "exact", coeffs=coeffs)
    code, log = runHomogeneous(c, check=False)
    assert code != 0 and msg in log.replace('"', ''), log[-1500:]  # word lists with or without quotes


def test_needs_exact_integration(tmp_path):
    c = homogeneousCase(tmp_path / "c", [(1.0, shearL(0.1))], 0.1, "implicit", coeffs=REG)
    code, log = runHomogeneous(c, check=False)
    assert code != 0 and "regularisation xiRelaxation: needs integration exact" in log
