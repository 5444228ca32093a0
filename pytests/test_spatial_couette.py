"""Plane Couette with pimpleFoam + library against the homogeneous reference.

Low-Reynolds gap (h = 0.1): once momentum has diffused the gap is uniform,
so the wall stress is the reference transient (start-up from isotropic <nn>
at rest, reversal by flipping U at strain 1).  Mesh and time step hardly
matter there (the exact local integration is exact for constant L; the
profile is linear): what is left is the start-up from rest, whose error
decays from ~6e-2 (gr 0.1) / 6e-1 (gr 1) at the first step to < 2e-3 by
strain 0.2 and 3e-4 by strain 1 (n = 10, 200 steps per strain), and after the
flip < 1e-3 (first step) falling to 1e-6.  Tolerances: 5e-3 from strain 0.2,
2e-3 after reversal.
"""
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts" / "spatial"))
import foamio  # noqa: E402
import couette_check  # noqa: E402
import reference as ref  # noqa: E402


@pytest.mark.parametrize("gr", [0.01, 0.1, 1.0])
def test_couette_startup_reversal_matches_homogeneous(tmp_path, gr):
    case, _, _ = foamio.runCase("couetteTransient", tmp_path / "c", f"gr={gr}", "strain1=1",
                                "strain2=1", "n=10")
    c = couette_check.compare(case, gr, 1, 1)
    assert np.all(np.isfinite(c["tau"]))
    assert c["errStart"] < 5e-3, c["errStart"]
    assert c["errRev"] < 2e-3, c["errRev"]
    # stress is uniform across the gap: both walls agree once the transient is over
    late = c["strain"] > 0.2
    assert np.max(np.abs(c["tau"][late] - c["tauBottom"][late]) / np.abs(c["ref"][late])) < 5e-3


def test_couette_inertia_gap_not_homogeneous(tmp_path):
    # h = 100 at gr = 1: Re = gr h^2 / nu_eff ~ 20 to 1000 (eta_r 10 to 500), so
    # momentum takes a strain of order 10 to cross the gap; at strain 2 the
    # walls disagree, at strain 20 both sit on the steady flow curve
    case, _, _ = foamio.runCase("couetteTransient", tmp_path / "c", "gr=1", "h=100", "n=40",
                                "strain1=20")
    top = foamio.readSeries(case, "tauTop", "surfaceFieldValue.dat")
    bot = foamio.readSeries(case, "tauBottom", "surfaceFieldValue.dat")
    i = np.argmin(np.abs(top[:, 0] - 2.0))
    assert abs(top[i, 1] + bot[i, 1]) / top[i, 1] > 0.1
    steady = 1 + ref.flowCurve(ref.params(), [1.0])[0]
    assert abs(top[-1, 1] / steady - 1) < 2e-3
    assert abs(-bot[-1, 1] / steady - 1) < 2e-3
