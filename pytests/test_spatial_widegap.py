"""Wide-gap cylindrical Couette (R2/R1 = 2) against the profile from
inverting the reference flow curve with tau = T/(2 pi r^2 L).

Known to fail today: started from the reference's own steady U and <nn>, the
torque is within 2 % at the first step (n = 20, 96 cells around) but an
instability grows by a factor ~3 per step whatever the time step (0.05 to
5e-4/Omega), the stabilisation factor (1-30), the nn scheme or advection,
and the run ends shear-jammed after ~30 steps.  Kept as xfail so that the
coupling fix shows up as XPASS.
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


@pytest.mark.xfail(reason="2D coupling instability (grows ~3x per step); see module docstring",
                   raises=RuntimeError, strict=False)
def test_widegap_steady_torque(tmp_path):
    case, _, _ = foamio.runCase("wideGapCouette", tmp_path / "c", "Omega=0.1", "t1=2")
    M = foamio.readSeries(case, "torque", "moment.dat")
    sol = ref.wideGapSteady(ref.params(), 0.1, 1.0, 2.0)
    tau1 = -M[-1, 3] / (2 * math.pi * 1.0 ** 2 * 0.1)   # z-moment, depth 0.1
    assert np.isfinite(tau1) and abs(tau1 / sol["tau1"] - 1) < 3e-2
