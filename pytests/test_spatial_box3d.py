"""The 3D plane-Couette box (cases/box3d, studies.box3d.box) on a coarse 6^3 mesh, gammaDot_r 1.

Regularised (the tutorial's gammaXi 0.005, ell 1): from the steady 1D state with random noise in
nn in every cell, the noise decays and the wall shear stress equals the plane Couette value
of the flow curve. Why that close: at the steady state the profile is linear and nn uniform,
which the scheme represents exactly (linear interpolation, the one-sided wall gradient and the
exact microstructure update are all exact there), so what is left is the decayed noise and the
solver tolerances (1e-10 for p, 1e-12 for U, nn, xi).

Published model in the same box: the 3D flow is ill-posed; the diagnostic warns at the first
step and the run stops with the jamming message (not a signal or a NaN) within strain 0.2.
"""
import numpy as np
import pytest

from studies.box3d import box

pytestmark = pytest.mark.foam   # runs OpenFOAM

RUN = dict(n=6, endTime=4.0, deltaT=0.02)


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    case = tmp_path_factory.mktemp("box") / "serial"
    rc, log = box.runBox(case, **RUN)
    assert rc == 0 and "\nEnd" in log, log[-3000:]
    return box.results(case)


def test_regularised_box_is_stable_and_gives_the_1d_wall_stress(serial):
    r = serial
    # the noise decays: the slowest mode (the nn relaxation) at about 3 per unit strain
    assert r["Uy"][-1] < 1e-4 * r["Uy"][0] and r["Uz"][-1] < 1e-4 * r["Uz"][0]
    tau = box.wallStress1D(1.0)
    for t in (r["tauTop"], -r["tauBottom"]):
        assert t == pytest.approx(tau, rel=1e-7)
    assert r["spread"] < 1e-7 * tau      # uniform over the walls


def test_two_ranks_equal_serial(serial, tmp_path):
    """2 ranks, split across the flow (the tutorial's decomposeParDict, simple 2 1 1, so the
    cyclic in x becomes a processorCyclic boundary with flow through it; before nn's coupled
    patch values were corrected on reading, nn differed there by 2e-5 after one step):
    the same run to the solver tolerances. The decomposed preconditioners (DIC, DILU per rank)
    take other iterates, so the velocity differs by about the pressure tolerance (1e-10 of the
    wall speed; measured at most 2.5e-12) and the wall stress by 1e-9 relative at most."""
    rc, log = box.runBox(tmp_path / "parallel", np_=2, **RUN)
    assert rc == 0 and "\nEnd" in log, log[-3000:]
    p = box.results(tmp_path / "parallel")
    tau = box.wallStress1D(1.0)
    assert abs(p["tauTop"] - serial["tauTop"]) < 1e-9 * tau
    assert abs(p["tauBottom"] - serial["tauBottom"]) < 1e-9 * tau
    for c in ("Uy", "Uz"):  # the noise's history, wall speed 1
        assert np.max(np.abs(p[c] - serial[c])) < 1e-10


def test_published_box_stops_with_the_jamming_message(tmp_path):
    rc, log = box.runBox(tmp_path / "published", gammaXi=None, **dict(RUN, endTime=0.5))
    assert rc != 0
    first = f"{RUN['deltaT']:g}"   # the diagnostic's first check: every cell, at the first step
    assert f"Ill-posed: the frozen-state mode stiffness is negative in 216 cells at time {first}" in log
    assert "Shear jammed at cell" in log
    t = float(log.split("Shear jammed at cell")[1].split("at time ")[1].split()[0])
    assert t < 0.2
    assert "nan" not in log.lower().replace("nonuniform", "") and "sigFpe" not in log
