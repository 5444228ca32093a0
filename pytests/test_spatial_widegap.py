"""Wide-gap cylindrical Couette (R2/R1 = 2) against the profile from
inverting the reference flow curve with tau = T/(2 pi r^2 L).

Known to fail today.  Before the flux-consistent gradient: an instability
grew by ~3x per step from the first step, whatever the time step,
stabilisation, nn scheme or advection.  With it (b3f16a1), started from the
reference's steady U and <nn> (n = 20, 96 cells around, 200 steps per
1/Omega), the torque stays at -75.00 against the reference's -75.16 (0.2 %)
for ~25 steps, then a late instability shear-jams the run at t = 1.35/Omega
(stabilisation 1 or 6, wide or compact stencil; also at 1000 steps per
1/Omega, with 5 outer correctors, implicit integration; cellCentred
oscillates from the start, advection off blows up).  Kept as xfail so that
a further fix shows up as XPASS.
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


@pytest.mark.xfail(reason="late 2D coupling instability (shear-jams at t = 1.35/Omega); see module docstring",
                   raises=RuntimeError, strict=False)
def test_widegap_steady_torque(tmp_path):
    case, _, _ = foamio.runCase("wideGapCouette", tmp_path / "c", "Omega=0.1", "t1=2")
    M = foamio.readSeries(case, "torque", "moment.dat")
    sol = ref.wideGapSteady(ref.params(), 0.1, 1.0, 2.0)
    tau1 = -M[-1, 3] / (2 * math.pi * 1.0 ** 2 * 0.1)   # z-moment, depth 0.1
    assert np.isfinite(tau1) and abs(tau1 / sol["tau1"] - 1) < 3e-2
