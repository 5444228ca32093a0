"""Pressure-driven channel (body force G, cyclic along x) against the profile
from inverting the reference flow curve with tau(y) = G (h - y).

The error is the mesh's: second order, measured errQ = 2.3e-2, 5.5e-3,
1.3e-3 at n = 10, 20, 40 (order 2.0) for G = 0.1, 0.3, 1 (wall rates 0.004 to
0.023, up to the onset of thickening); the time step does not enter the
steady state.  Tolerances at n = 20: 8e-3 on Q, 6e-3 on the profile (scaled
by the centre speed).
"""
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts" / "spatial"))
import foamio  # noqa: E402
import channel_check  # noqa: E402


@pytest.mark.parametrize("G", [0.3, 1.0])
def test_channel_steady_profile_and_flow_rate(tmp_path, G):
    case, _, _ = foamio.runCase("channel", tmp_path / "c", f"G={G}", "n=20")
    c = channel_check.compare(case, G)
    assert c["finite"]
    assert c["drift"] < 1e-6          # steady: per-step change of the mean speed at the end
    assert c["errQ"] < 8e-3, c["errQ"]
    assert c["errU"] < 6e-3, c["errU"]


def test_channel_parallel_matches_serial(tmp_path):
    s, _, _ = foamio.runCase("channel", tmp_path / "s", "G=1", "n=20")
    p, _, _ = foamio.runCase("channel", tmp_path / "p", "G=1", "n=20", "np=2")
    us = foamio.readField(s / foamio.latestTime(s) / "U")[:, 0]
    up = foamio.readField(p / foamio.latestTime(p) / "U")[:, 0]
    # linear solvers converge to 1e-12 absolute; the decomposition changes
    # only the preconditioner, so the fields agree far below the mesh error
    assert np.max(np.abs(us - up)) / us.max() < 1e-8


@pytest.mark.xfail(reason="G = 10 (wall rate 0.04, steep thickening): the explicit stress coupling "
                          "grows odd-even oscillations in a few steps (any stabilisation 1-20); "
                          "waiting for the momentum-coupling fix", strict=False)
def test_channel_thickening_range(tmp_path):
    case, _, _ = foamio.runCase("channel", tmp_path / "c", "G=10", "n=20")
    c = channel_check.compare(case, 10.0)
    assert c["finite"] and c["errQ"] < 8e-3
