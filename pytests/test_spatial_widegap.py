"""Wide-gap cylindrical Couette (R2/R1 = 2) against the profile from
inverting the reference flow curve with tau = T/(2 pi r^2 L).

Axisymmetric wedge (mesh=wedge, default: u_theta(r) only, the 1D shear flow
the model is well-posed in) over the thickening range, and the full 2D
annulus (mesh=annulus) below it.  The steady torque does not depend on the
time step (balanced split of the nn update and its advection; the plain
split made it first order in dt: 10.1 %, 2.69 %, 0.71 % low at 50, 200, 800
steps per 1/Omega, Omega = 0.1).

The annulus at Omega = 0.1 still shear-jams (torque drifts 2 %, jams at
t = 3.4/Omega): the thickened model has negative stiffness for in-plane
modes that are not simple shear along the flow (shearthickening.tangent;
Q = -350 etaS at gammaDot_r = 1), so the 2D problem is ill-posed there, not
a fault of the case.  Its Newtonian twin and the 2-rank check stay on the
annulus (the wedge has one cell in theta).
"""
import math

import numpy as np
import pytest

from shearthickening.foamcase import addCoeff, latestTime, readField, readSeries
from shearthickening.cases import runCase
from shearthickening import casecheck
from shearthickening import spatial as ref

pytestmark = pytest.mark.foam   # runs OpenFOAM


def test_widegap_annulus_below_thickening(tmp_path):
    # Omega = 0.01: wall rates 0.022 (inner) to 0.0077 (outer), below the steep
    # part of the flow curve; 400 steps from the reference's steady state.
    # Measured: tau1 from the torque 6.2e-3, u_theta 3.8e-3 of Omega R1, radial
    # velocity 3.4e-4, torque balance 8.5e-4.  Marginal: Omega = 0.003 jams
    # at step 333 and 0.03 at step 94 of the same run length.
    case, _, _ = runCase("wideGapCouette", tmp_path / "c", "Omega=0.01", "t1=2", "mesh=annulus")
    c = casecheck.wideGap(case)
    assert c["finite"]
    assert c["errTau"] < 1.5e-2, c["errTau"]
    assert c["errU"] < 1e-2, c["errU"]
    assert c["torqueBalance"] < 2e-3, c["torqueBalance"]


def torqueDensity(case, patch="torque"):
    return readSeries(case, patch, "moment.dat")[-1, 3] / 0.1   # z-moment per depth


@pytest.mark.slow
def test_widegap_newtonian_twin_torque_and_parallel(tmp_path):
    # Newtonian annulus: torque per depth 4 pi nu Omega R1^2 R2^2 / (R2^2 - R1^2);
    # 20 x 96 cells (polygonal walls), measured 2.6e-3; the 2-rank run gives
    # the serial torque to 1e-15
    nu, Om, T = 300.0, 0.1, {}
    for n in (1, 2):
        case, _, _ = runCase("wideGapCouette", tmp_path / f"n{n}", f"Omega={Om}", "t1=1",
                                    "model=Stokes", f"nu={nu}", f"np={n}", "mesh=annulus")
        T[n] = torqueDensity(case), torqueDensity(case, "torqueOuter")
        assert np.all(np.isfinite(readField(case / latestTime(case) / "U")))
    exact = 4 * math.pi * nu * Om * 4.0 / 3.0
    assert abs(-T[1][0] / exact - 1) < 5e-3, -T[1][0] / exact - 1
    assert abs(T[1][1] / T[1][0] + 1) < 2e-3      # torques balance to the mesh error (8.1e-4)
    assert abs(T[2][0] / T[1][0] - 1) < 1e-8


def test_widegap_wedge_newtonian_torque(tmp_path):
    # same twin on the wedge: flat wall faces centred at R1, R2 (measured -1.4e-3, n = 20)
    nu, Om = 300.0, 0.1
    case, _, _ = runCase("wideGapCouette", tmp_path / "w", f"Omega={Om}", "t1=1",
                                "model=Stokes", f"nu={nu}")
    t, tau = casecheck.torqueSeries(case)
    exact = 2 * nu * Om * 4.0 / 3.0                 # tau1 = 2 nu Omega R2^2/(R2^2 - R1^2)
    assert abs(tau[-1] / exact - 1) < 2e-3, tau[-1] / exact - 1


def test_widegap_wedge_thickened_steady_independent_of_dt(tmp_path):
    # Omega = 0.1: wall rates 0.25 (inner) to 0.077 (outer), thickened across
    # the gap, nn advected through the wedge faces.  With the balanced split
    # (shearThickening.C, correct()) and the tangent's dAds zero at a steady
    # state (shearThickeningLocal.H) the steady state is the discrete steady
    # equation whatever dt; measured (n = 20, t1 = 1): torque error -1.392e-3
    # at 50 and 200 steps per 1/Omega (ratio - 1 = 3.9e-11, -6.6e-5 before
    # dAds; the plain split gave -10.2 % and -2.8 %), the mesh error of the
    # Newtonian twin being 1.4e-3.  1e-8: the converged states, still moving
    # by about 1e-10 at Omega t = 1.
    tau = {}
    c = None
    for sp in (50, 200):
        case, _, _ = runCase("wideGapCouette", tmp_path / f"s{sp}", "Omega=0.1", "t1=1",
                                    f"stepsPerUnit={sp}")
        c = casecheck.wideGap(case)
        assert c["finite"]
        tau[sp] = c["tau1"]
    assert abs(tau[50] / tau[200] - 1) < 1e-8, tau
    assert abs(tau[200] / c["tau1Ref"] - 1) < 2e-3, tau[200] / c["tau1Ref"] - 1
    assert c["errU"] < 3e-3, c["errU"]
    assert c["torqueBalance"] < 2e-4 and c["urMax"] < 2e-3


@pytest.mark.parametrize("mesh", ["wedge", "annulus"])
def test_widegap_regularised_steady_independent_of_dt(tmp_path, mesh):
    # The regularised model (gammaXi 0.005, ell 0.1, two cells): the (nn, xi)
    # update carries the old transport of both (nn's advection; xi's
    # advection and gradient term r ell^2 lap(xi), r = gammaDot/gammaXi) as
    # sources.  Wedge at Omega = 0.1 (thickened), the annulus at 0.01 (nn
    # advected in the plane).  Measured torque(50)/torque(200) - 1: wedge
    # -1.5e-11 (plain split -2.1e-2, which the second assert catches),
    # annulus +9.4e-9 (plain -5.4e-3; scripts/steady_dt.py).  Against the
    # published inversion: -1.39e-3, -1.05e-3 (the published mesh errors;
    # the filter moves xi little)
    om, base = ("0.1", []) if mesh == "wedge" else ("0.01", ["mesh=annulus"])
    reg = ["regularisation=xiRelaxation", "ell=0.1", f"Omega={om}", "t1=1", *base]
    tau, c = {}, None
    for split, steps in (("balanced", (50, 200)), ("plain", (50,) if mesh == "wedge" else ())):
        for sp in steps:
            case, _, _ = runCase("wideGapCouette", tmp_path / f"{split}{sp}", *reg, f"stepsPerUnit={sp}",
                                 edit=lambda d: addCoeff(d / "constant" / "turbulenceProperties", f"numerics {{ split {split}; }}"))
            c = casecheck.wideGap(case)
            assert c["finite"]
            tau[split, sp] = c["tau1"]
    assert abs(tau["balanced", 50] / tau["balanced", 200] - 1) < 1e-6, tau
    if mesh == "wedge":
        assert tau["plain", 50] / tau["balanced", 200] - 1 < -1e-2, tau
    assert abs(tau["balanced", 200] / c["tau1Ref"] - 1) < 2e-3, tau["balanced", 200] / c["tau1Ref"] - 1


@pytest.mark.parametrize("Om", [0.002, 0.02, 0.4])
def test_widegap_wedge_torque_over_thickening_range(tmp_path, Om):
    # wall rates 0.0053..0.0013, 0.033..0.026 (steepest part), 1.05..0.28;
    # measured torque errors 1.39e-3, 3.3e-4, 1.40e-3 at 800 steps per 1/Omega
    # (the mesh error on 20 cells; 1.9e-3, 1.8e-2, 7.5e-3 before the balanced split)
    rows = casecheck.torqueCurve(tmp_path, omegas=(Om,))
    assert rows[0]["errTau"] < 3e-3, rows[0]
    # the narrow-gap formula underestimates the viscosity of a wide gap
    # (measured eta_app / eta_true 0.78, 0.65, 0.78)
    assert rows[0]["etaApp"] < 0.9 * rows[0]["etaTrue"]


def test_widegap_wedge_reversal_narrow_gap(tmp_path):
    # R2/R1 = 1.05 at Omega = 0.005 (mid-gap rate 0.102), reversed at strain 4:
    # total stress at mid-gap against the homogeneous reversal; measured
    # within 1.04e-3 of the steady stress (8.9e-4 before the balanced split),
    # drop to 0.730 (ref 0.728) at strain 0.10
    case, _, _ = runCase("wideGapCouette", tmp_path / "r", "Omega=0.005", "R2=1.05", "t1=0.2",
                                "t2=0.3", "reversal=table", "stepsPerUnit=4000")
    c = casecheck.wideGapReversal(case)
    assert c["err"].max() < 3e-3, c["err"].max()


def test_widegap_wedge_reversal_wide_gap(tmp_path):
    # R2/R1 = 2 at Omega = 0.1: the same drop (measured 0.903 vs the homogeneous
    # 0.866 at the mid-gap rate 0.122 from 53.1 before), reached earlier (strain
    # 0.073 vs 0.104) and recovering faster (the inner, faster region leads)
    case, _, _ = runCase("wideGapCouette", tmp_path / "r", "Omega=0.1", "t1=0.5", "t2=1",
                                "reversal=table", "stepsPerUnit=800")
    c = casecheck.wideGapReversal(case)
    assert c["minTau"] < 0.03 * c["tauBefore"]
    assert abs(c["minTau"] / c["minRef"] - 1) < 0.1
    assert c["strainMin"] < c["strainMinRef"] + 1e-9
    assert c["tau"][-1] > 0.5 * c["tauBefore"]


@pytest.mark.xfail(reason="2D annulus in the thickened regime: ill-posed (negative in-plane mode stiffness, "
                          "shearthickening.tangent); shear-jams at t = 3.4/Omega", raises=RuntimeError, strict=False)
def test_widegap_annulus_thickened(tmp_path):
    case, _, _ = runCase("wideGapCouette", tmp_path / "c", "Omega=0.1", "t1=2", "mesh=annulus")
    M = readSeries(case, "torque", "moment.dat")
    sol = ref.wideGapSteady(ref.params(), 0.1, 1.0, 2.0)
    tau1 = -M[-1, 3] / (2 * math.pi * 1.0 ** 2 * 0.1)   # z-moment, depth 0.1
    assert np.isfinite(tau1) and abs(tau1 / sol["tau1"] - 1) < 3e-2
