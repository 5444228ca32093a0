"""Wide-gap cylindrical Couette (R2/R1 = 2) against the profile from
inverting the reference flow curve with tau = T/(2 pi r^2 L).

Two faults of the case itself, found with its Newtonian twin (model=Stokes):
with 2 PISO correctors a pressure-velocity mode grew in the annulus in ~30
steps even for a Newtonian fluid (now 4 correctors: the twin runs and gives
the analytic torque, tested below), and the rotating wall's placeholder
'value uniform (0 0 0)' made the library's initial stress (evaluated since
2a43e3e) see a wall at rest: torque 18x too large on the first step.

Still failing with the model (library 04fb233, n = 20, 96 cells around, 200
steps per 1/Omega), started from the reference's steady U and <nn>: the
torque starts at -74.89 against the reference's -75.16 (0.4 %), drifts to
-73.65 over 60 steps and the run shear-jams at t = 3.4/Omega; 192 cells
around jams earlier (t = 2.15), advection off diverges.  Before the
flux-consistent gradient it grew ~3x per step from the start.  Kept as xfail
so that a further fix shows up as XPASS.
"""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts" / "spatial"))
import foamio  # noqa: E402
import reference as ref  # noqa: E402


def test_widegap_steady_below_thickening(tmp_path):
    # Omega = 0.01: wall rates 0.022 (inner) to 0.0077 (outer), below the steep
    # part of the flow curve; 400 steps from the reference's steady state.
    # Measured: tau1 from the torque 6.2e-3, u_theta 3.8e-3 of Omega R1, radial
    # velocity 3.4e-4, torque balance 8.5e-4.  Marginal: Omega = 0.003 jams
    # at step 333 and 0.03 at step 94 of the same run length.
    case, _, _ = foamio.runCase("wideGapCouette", tmp_path / "c", "Omega=0.01", "t1=2")
    import widegap_check
    c = widegap_check.compare(case)
    assert c["finite"]
    assert c["errTau"] < 1.5e-2, c["errTau"]
    assert c["errU"] < 1e-2, c["errU"]
    assert c["torqueBalance"] < 2e-3, c["torqueBalance"]


def torqueDensity(case, patch="torque"):
    return foamio.readSeries(case, patch, "moment.dat")[-1, 3] / 0.1   # z-moment per depth


def test_widegap_newtonian_twin_torque_and_parallel(tmp_path):
    # Newtonian annulus: torque per depth 4 pi nu Omega R1^2 R2^2 / (R2^2 - R1^2);
    # 20 x 96 cells (polygonal walls), measured 2.6e-3; the 2-rank run gives
    # the serial torque to 1e-15
    nu, Om, T = 300.0, 0.1, {}
    for n in (1, 2):
        case, _, _ = foamio.runCase("wideGapCouette", tmp_path / f"n{n}", f"Omega={Om}", "t1=1",
                                    "model=Stokes", f"nu={nu}", f"np={n}")
        T[n] = torqueDensity(case), torqueDensity(case, "torqueOuter")
        assert np.all(np.isfinite(foamio.readField(case / foamio.latestTime(case) / "U")))
    exact = 4 * math.pi * nu * Om * 4.0 / 3.0
    assert abs(-T[1][0] / exact - 1) < 5e-3, -T[1][0] / exact - 1
    assert abs(T[1][1] / T[1][0] + 1) < 2e-3      # torques balance to the mesh error (8.1e-4)
    assert abs(T[2][0] / T[1][0] - 1) < 1e-8


@pytest.mark.xfail(reason="late 2D coupling instability (torque drifts 2 %, shear-jams at t = 3.4/Omega); "
                          "see module docstring",
                   raises=RuntimeError, strict=False)
def test_widegap_steady_torque(tmp_path):
    case, _, _ = foamio.runCase("wideGapCouette", tmp_path / "c", "Omega=0.1", "t1=2")
    M = foamio.readSeries(case, "torque", "moment.dat")
    sol = ref.wideGapSteady(ref.params(), 0.1, 1.0, 2.0)
    tau1 = -M[-1, 3] / (2 * math.pi * 1.0 ** 2 * 0.1)   # z-moment, depth 0.1
    assert np.isfinite(tau1) and abs(tau1 / sol["tau1"] - 1) < 3e-2
