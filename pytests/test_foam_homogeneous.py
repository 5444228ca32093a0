"""The OpenFOAM library in homogeneous flow (shearThickeningHomogeneousFoam) against the Python reference.

The driver imposes a piecewise-constant L; the library's `exact` integration
then has no time-discretisation error at all (the update over a step is the
matrix exponential of the frozen-L system), so its tolerance is set by
round-off and the CSV's 15 digits: 1e-9 relative. The `implicit` (backward
Euler) integration is first order: its error must halve with the step.
"""
import numpy as np
import pytest
import shearthickening as st
from shearthickening import protocols
from shearthickening.tensors import mat
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL

pytestmark = pytest.mark.foam   # runs OpenFOAM

P = st.Parameters()  # the case's coefficients: the paper's fit, nu = PiStar = 1
NN = ["nn_xx", "nn_xy", "nn_xz", "nn_yy", "nn_yz", "nn_zz"]


def reference(segments, dt, A0):
    nOut = [int(round(d / dt)) for d, _ in segments]
    return protocols.history(P, segments, A0, nOut)


def compare(foam, ref, dt):
    """Max relative errors (eta_r pointwise, nn against its largest component) at common times."""
    kf = np.rint(foam["time"] / dt).astype(int)
    kr = np.rint(ref["time"] / dt).astype(int)
    common, i_f, i_r = np.intersect1d(kf, kr, return_indices=True)
    assert common.size >= len(kf) - 1  # every step of the run is in the reference
    er = ref["eta_r"][i_r]
    # pointwise relative error; a start from nn = 0 has eta_r = 0 at t = 0 (round-off on both sides)
    e_eta = np.max(np.abs(foam["eta_r"][i_f] - er) / np.maximum(np.abs(er), 1e-9 * np.abs(er).max()))
    nf = np.stack([foam[c][i_f] for c in NN], 1)
    nr = np.stack([ref[c][i_r] for c in NN], 1)
    e_nn = np.max(np.abs(nf - nr)) / np.abs(nr).max()
    return e_eta, e_nn


def reversalSegments(gr):
    return [(1.0 / gr, shearL(-gr)), (2.0 / gr, shearL(gr))]  # strain 1 back, then 2 forward


@pytest.mark.parametrize("gr", [0.01, 0.03, 0.1, 1.0])
def test_reversal_exact(tmp_path, gr):
    dt = 0.01 / gr  # strain 0.01 per step
    segs = reversalSegments(gr)
    _, foam = runHomogeneous(homogeneousCase(tmp_path / "c", segs, dt, "exact", steady=True))
    A0 = st.steadyState(segs[0][1], P.phi, P.beta)
    e_eta, e_nn = compare(foam, reference(segs, dt, A0), dt)
    assert e_eta < 1e-9 and e_nn < 1e-9, (e_eta, e_nn)
    forward = foam["time"] > 1.0 / gr
    assert foam["eta_r"][forward].min() < 0.5 * foam["eta_r"][~forward][-1]  # the drop is there


def test_exact_with_strain_one_per_step(tmp_path):
    gr = 0.1
    dt = 1.0 / gr  # strain 1 per step: still exact
    segs = [(2.0 / gr, shearL(-gr)), (4.0 / gr, shearL(gr))]
    _, foam = runHomogeneous(homogeneousCase(tmp_path / "c", segs, dt, "exact", steady=True))
    A0 = st.steadyState(segs[0][1], P.phi, P.beta)
    e_eta, e_nn = compare(foam, reference(segs, dt, A0), dt)
    assert e_eta < 1e-9 and e_nn < 1e-9


def test_implicit_first_order_in_time_step(tmp_path):
    gr = 0.1
    segs = reversalSegments(gr)
    A0 = st.steadyState(segs[0][1], P.phi, P.beta)
    errs = []
    strains = (0.02, 0.01, 0.005)
    for k, ds in enumerate(strains):
        dt = ds / gr
        # the guard stops implicit steps with beta*strain > 0.02 by default; this test wants them
        _, foam = runHomogeneous(homogeneousCase(tmp_path / f"c{k}", segs, dt, "implicit", steady=True,
                                                 coeffs={"implicitMaxStrainStep": 1.5}))
        errs.append(compare(foam, reference(segs, dt, A0), dt))
    e = np.array(errs)  # rows: step, columns: eta_r, nn
    order = np.log(e[:-1] / e[1:]) / np.log(2.0)
    # backward Euler: error ~ C * (strain per step); observed order 1 within 15 %
    assert np.all((order > 0.85) & (order < 1.15)), (e, order)
    assert e[-1, 1] < 0.05  # nn within 5 % at strain 0.005 per step (beta*strain = 0.25)


def test_startup_from_empty_microstructure(tmp_path):
    gr, dt = 1.0, 0.005
    segs = [(5.0, shearL(gr))]
    _, foam = runHomogeneous(homogeneousCase(tmp_path / "c", segs, dt, "exact"))
    e = compare(foam, reference(segs, dt, np.zeros((3, 3))), dt)
    assert max(e) < 1e-9, e


def test_planar_extension(tmp_path):
    dt = 0.005
    segs = [(2.5, np.diag([1.0, -1.0, 0.0]))]
    _, foam = runHomogeneous(homogeneousCase(tmp_path / "c", segs, dt, "exact"))
    e = compare(foam, reference(segs, dt, np.zeros((3, 3))), dt)
    assert max(e) < 1e-9, e


def test_rotated_frame(tmp_path):
    from shearthickening.tensors import rotation
    R = rotation((1.0, 2.0, 0.5), 0.7)
    L = R @ shearL(0.3) @ R.T
    dt = 0.02
    segs = [(10.0, L)]
    A0 = 0.25 * np.eye(3)
    _, foam = runHomogeneous(homogeneousCase(tmp_path / "c", segs, dt, "exact", nn0=[0.25, 0, 0, 0.25, 0, 0.25]))
    e = compare(foam, reference(segs, dt, A0), dt)
    assert max(e) < 1e-9, e
    # and the frame-independent viscosity equals that of unrotated shear
    ref = protocols.startup(P, 0.3, strain=0.3 * foam["time"], A0=A0)
    assert np.allclose(foam["eta_r"], ref["eta_r"], rtol=1e-9)


@pytest.mark.parametrize("gr", [0.001, 0.03, 1.0, 100.0])
def test_steady_flow_curve_points(tmp_path, gr):
    segs = [(0.2 / gr, shearL(gr))]
    _, foam = runHomogeneous(homogeneousCase(tmp_path / "c", segs, 0.1 / gr, "exact", steady=True))
    want = protocols.flowCurve(P, [gr])[0]
    assert foam["eta_r"][-1] == pytest.approx(want["eta_r"], rel=1e-9)
    assert foam["Pi"][-1] == pytest.approx(want["Pi_over_PiStar"], rel=1e-9)
