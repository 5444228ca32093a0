"""The 3D option (regularisation xiRelaxation3D) in the library against the reference.

The option is the regularised model with xi = A:(Ec.Ec)/(Ec:Ec) and the eigen-split ramped over
splitWidth |E| (docs/threeD.md). For a frozen L its (nn, xi) system is still linear, so the
library's 8x8 exponential and the reference's closed form agree to round-off and the CSV's 15
digits on any piecewise-constant 3D history (tolerance 1e-9, as for xiRelaxation).
"""
import numpy as np
import pytest
import shearthickening as st
from shearthickening import protocols
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL
from test_foam_regularised import compare
from test_foam_wellposed import steadyCase, field

pytestmark = pytest.mark.foam   # runs OpenFOAM

THREED = {"regularisation": "xiRelaxation3D", "gammaXi": 0.005, "ell": 0}
P = st.Parameters(gammaXi=0.005, threeD=True)


def nearShear(rate, eps):
    """Simple shear plus a stretch eps*rate of the vorticity axis (eps < 0: compressed), the flows
    where the option's xi differs from the published one (two compressive eigenvalues)."""
    return rate * (shearL(1.0) + eps * np.diag([-0.5, -0.5, 1.0]))


def test_arbitrary_3d_history_exact(tmp_path):
    """Random traceless gradients, a compressed and a stretched vorticity axis, rest and reversal:
    every step of the library equals the reference (nn, xi, eta_r)."""
    rng = np.random.default_rng(27)
    segs = [(0.5, nearShear(1.0, -0.2)), (0.5, nearShear(-0.3, 0.1)), (0.3, np.zeros((3, 3)))]
    for _ in range(3):
        L = rng.normal(size=(3, 3))
        segs.append((0.4, L - np.trace(L) / 3 * np.eye(3)))
    dt = 0.01
    A0 = protocols.isotropicState(P)
    c = homogeneousCase(tmp_path / "c", segs, dt, "exact", coeffs=THREED, nn0=A0[[0, 0, 0, 1, 1, 2], [0, 1, 2, 1, 2, 2]])
    _, foam = runHomogeneous(c)
    e = compare(foam, segs, dt, A0, P)
    assert max(e) < 1e-9, e
    # the option acted: the published regularised model's xi differs from it on this history
    ref0 = protocols.history(P.with_(threeD=False), segs, A0, [int(round(d / dt)) for d, _ in segs])
    assert np.max(np.abs(ref0["xi"] - foam["xi"])) > 1e-3


@pytest.mark.parametrize("width", [0.1, 0.12])
def test_splitwidth_read(tmp_path, width):
    """splitWidth as given (0.1 by default) reaches the split: the reference with the same width."""
    segs = [(0.5, nearShear(1.0, -0.1))]
    A0 = protocols.isotropicState(P)
    c = homogeneousCase(tmp_path / "c", segs, 0.01, "exact", coeffs={**THREED, "splitWidth": width},
                        nn0=A0[[0, 0, 0, 1, 1, 2], [0, 1, 2, 1, 2, 2]])
    _, foam = runHomogeneous(c)
    assert max(compare(foam, segs, 0.01, A0, P.with_(splitWidth=width))) < 1e-9


def test_steady_mode_stiffness_positive_in_3d(tmp_path):
    """3D one-cell steady simple shear at gammaDot_r 0.01: the published model is ill-posed there
    (Q_min -68), the option well-posed; the library's closed-form diagnostic with the smooth
    split's derivative equals the study's central differences (+5.85, 3 digits: the study's
    finite-difference step is 1e-3 of the ramp width)."""
    pub = steadyCase(tmp_path / "pub", 0.01, planar=False)
    opt = steadyCase(tmp_path / "opt", 0.01, planar=False, coeffs=THREED)
    runHomogeneous(pub)
    runHomogeneous(opt)
    assert field(pub, "wellPosed")[0] == 0.0 and field(pub, "modeStiffness")[0] < -50
    assert field(opt, "wellPosed")[0] == 1.0
    assert field(opt, "modeStiffness")[0] == pytest.approx(5.85, abs=0.01)


@pytest.mark.parametrize("coeffs, msg", [
    ({**THREED, "splitWidth": 0.25}, "splitWidth = 0.25 is out of range; allowed: 0 < splitWidth <= 0.2"),
    ({**THREED, "splitWidth": 0}, "splitWidth = 0 is out of range"),
    ({"regularisation": "xiRelaxation3D", "ell": 0}, "Entry gammaXi missing"),
])
def test_bad_entries(tmp_path, coeffs, msg):
    c = homogeneousCase(tmp_path / "c", [(1.0, shearL(0.1))], 0.1, "exact", coeffs=coeffs)
    rc, log = runHomogeneous(c, check=False)
    assert rc == 1 and msg in log, log[-2000:]


def test_splitwidth_unused_warned(tmp_path):
    c = homogeneousCase(tmp_path / "c", [(0.2, shearL(0.1))], 0.1, "exact",
                        coeffs={"regularisation": "xiRelaxation", "gammaXi": 0.005, "ell": 0, "splitWidth": 0.125})
    runHomogeneous(c)
    log = (c / "log.run").read_text()
    assert "splitWidth 0.125 is not used" in log, log[-2000:]


# The 3D box (cases/box3d) at gammaDot_r 0.01 with a particle-scale ell on 8^3 cells, strain 6
# at 0.02 per step (studies.threeD.cfd runs 16^3 and 24^3 to strain 20).
BOX = dict(rate=0.01, n=8, ell=0.02, strain=6.0, strainStep=0.02)


@pytest.fixture(scope="module")
def serialBox(tmp_path_factory):
    from studies.threeD import cfd
    case = tmp_path_factory.mktemp("box") / "serial"
    return cfd.runBox(case, **BOX), case


def test_box_below_thickening_with_particle_scale_ell(serialBox):
    """The noise decays (the slowest mode, nn's relaxation, at about 3 per unit strain: 1e-7
    after strain 6) and the wall stress is the option's own 1D value to the solvers' tolerances
    (the steady linear profile and uniform nn are exact in the scheme; 1e-10 allowed)."""
    o, _ = serialBox
    assert o["status"] == 0, o.get("error")
    assert o["Uy"] < 1e-6 * o["Uy0"] and o["Uz"] < 1e-6 * o["Uz0"], o
    assert o["tauErr"] < 1e-10 and o["spread"] < 1e-10 * o["tau1D"], o


def test_box_two_ranks_equal_serial(serialBox, tmp_path):
    """2 ranks (across the flow, as cases/box3d): the same noise history and wall stress to the
    solver tolerances (velocity 1e-10 of the wall speed, as test_spatial_box3d)."""
    from studies.box3d import box
    from studies.threeD import cfd
    o1, case1 = serialBox
    o2 = cfd.runBox(tmp_path / "parallel", **BOX, np_=2)
    assert o2["status"] == 0, o2.get("error")
    r1, r2 = box.results(case1), box.results(tmp_path / "parallel")
    for c in ("Uy", "Uz"):
        assert np.max(np.abs(r1[c] - r2[c])) < 1e-10 * BOX["rate"]
    assert abs(o1["tau"] - o2["tau"]) < 1e-9 * o1["tau1D"]


def test_published_box_below_thickening_is_ill_posed(tmp_path):
    """The same box with the published model, at a rate where the option is stable: ill-posed at
    the first check in the cells whose noise compresses the vorticity axis (about half), with the
    mode stiffness of the linear analysis (-68 in exact shear; -50 allowed for the noise)."""
    import re
    from studies.threeD import cfd
    o = cfd.runBox(tmp_path / "box", **dict(BOX, strain=0.2), threeD=None)
    log = (tmp_path / "box" / "log.pimpleFoam").read_text()
    m = re.search(r"ill-posed in (\d+) of 512 cells; smallest mode stiffness (\S+)", log)
    assert m and int(m.group(1)) > 100 and float(m.group(2)) < -50, (o, log[-2000:])


def test_duct_with_modes_along_the_flow(tmp_path):
    """The square duct (studies.threeD.duct) at the onset of thickening, 10^2 x 5 cells along the
    flow, perturbed at t 20 by a random velocity of 1e-3 of the largest U_x: the option runs to
    t 200 and its flow rate is that of the fully developed duct on the same cross-section (one
    cell along the flow) to 2e-3: the perturbation decays, slowest near the centre, where the rate
    and so the relaxation of nn vanish (8e-4 left at t 200 here, 1e-4 at t 500 on 20^2, docs/
    threeD.md); the 2D model (xiRelaxation) stops with the jamming message."""
    from studies.threeD import duct
    one = duct.runDuct(tmp_path / "one", 10, endTime=200.0)
    opt = duct.runDuct(tmp_path / "opt", 10, nx=5, noise=1e-3, endTime=200.0)
    assert one["status"] == 0 and opt["status"] == 0, (one, opt)
    assert abs(opt["Q"] / one["Q"] - 1) < 2e-3, (opt["Q"], one["Q"])
    reg = duct.runDuct(tmp_path / "reg", 10, nx=5, noise=1e-3, endTime=200.0, threeD=False)
    assert reg["status"] != 0 and "Shear jammed" in reg["error"] + (tmp_path / "reg" / "log.pimpleFoam").read_text()
