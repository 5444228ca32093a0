"""Pressure-driven channel (body force G, cyclic along x) against the profile
from inverting the reference flow curve with tau(y) = G (h - y).

The error is the mesh's: second order (studies/spatial/convergence.py
channelMesh).  With the library's flux-consistent gradient and wide
stabilisation stencil at stabilisation 1 (b3f16a1), n = 20, measured errQ
5.0e-3, 4.3e-3, 1.1e-3, 3.7e-4 and profile errors 2.5e-3, 2.2e-3, 7.9e-4,
3.6e-3 for G = 0.1, 0.3, 1, 3 (wall rates 0.004 to 0.029, into the steep
part of the flow curve); the time step does not enter the steady state.
Tolerances at n = 20: 8e-3 on Q, 6e-3 on the profile (scaled by the centre
speed).
"""

import numpy as np
import pytest

from shearthickening.foamcase import latestTime, readField
from shearthickening.cases import runCase
from shearthickening import casecheck

pytestmark = pytest.mark.foam   # runs OpenFOAM


@pytest.mark.parametrize("G", [0.3, 1.0, 3.0])
def test_channel_steady_profile_and_flow_rate(tmp_path, G):
    case, _, _ = runCase("channel", tmp_path / "c", f"G={G}", "n=20")
    c = casecheck.channel(case, G)
    assert c["finite"]
    assert c["drift"] < 1e-6          # steady: per-step change of the mean speed at the end
    assert c["errQ"] < 8e-3, c["errQ"]
    assert c["errU"] < 6e-3, c["errU"]


def test_channel_parallel_matches_serial(tmp_path):
    s, _, _ = runCase("channel", tmp_path / "s", "G=1", "n=20")
    p, _, _ = runCase("channel", tmp_path / "p", "G=1", "n=20", "np=2")
    us = readField(s / latestTime(s) / "U")[:, 0]
    up = readField(p / latestTime(p) / "U")[:, 0]
    # linear solvers converge to 1e-12 absolute; the decomposition changes
    # only the preconditioner, so the fields agree far below the mesh error
    assert np.max(np.abs(us - up)) / us.max() < 1e-8


def test_channel_thickening_range(tmp_path):
    # G = 10 (wall rate 0.04, steep thickening).  With 2 PISO correctors a
    # cell-centred wall-normal velocity grew ~30x per 20 steps (face flux 0)
    # and Q ended 30-100 % off; with 4 (fvSolution) measured at n = 20: errQ
    # 7.1e-4, profile 6.3e-3, |Uy| 2.9e-5 (n = 40: 2.4e-4, 2.0e-3); G = 30 runs too
    case, _, _ = runCase("channel", tmp_path / "c", "G=10", "n=20")
    c = casecheck.channel(case, 10.0)
    U = readField(case / latestTime(case) / "U")
    assert c["finite"] and c["drift"] < 1e-6
    assert c["errQ"] < 8e-3, c["errQ"]
    assert c["errU"] < 1e-2, c["errU"]
    assert np.abs(U[:, 1]).max() < 1e-3 * np.abs(U[:, 0]).max()


def test_channel_quadratic_wall_gradient(tmp_path):
    # G = 1 on 20 cells: flow-rate error -2.37e-4 with wallGradient quadratic,
    # +1.05e-3 with the one-sided default (studies/spatial/wallgradient_check.py)
    case, _, _ = runCase("channel", tmp_path / "c", "G=1", "n=20", "wallGradient=quadratic")
    c = casecheck.channel(case, 1.0)
    assert abs(c["Q"] / c["Qref"] - 1) < 3.6e-4, c["Q"] / c["Qref"] - 1
