"""Above frictional jamming (phi = 0.58 > 0.5732) under 'jamming limit;
chiMax 1e4': the runs reach their end time, stay finite, and report how
many cells had chi capped (log line of the library and the 'jammed' field)."""
import re
from pathlib import Path

import numpy as np

from shearthickening.foamcase import latestTime, readField
from shearthickening.cases import runCase
from shearthickening import casecheck
import pytest

pytestmark = pytest.mark.foam   # runs OpenFOAM

JAM = ("phi=0.58", "jamming=limit", "chiMax=1e4")


def limitedCounts(case):
    text = "".join(p.read_text() for p in sorted(Path(case).glob("log.pimpleFoam*")))
    return np.array([int(x) for x in re.findall(r"chi limited to chiMax in (\d+) cells", text)])


def test_jamming_couette_runs_and_reports(tmp_path):
    case, _, _ = runCase("couetteTransient", tmp_path / "c", "gr=0.1", "strain1=1",
                                "strain2=1", "n=10", *JAM)
    c = casecheck.couette(case, 0.1, 1, 1, phi=0.58, jamming="limit", chiMax=1e4)
    assert np.all(np.isfinite(c["tau"]))
    n = limitedCounts(case)
    T = latestTime(case)
    assert abs(float(T) - 20.0) < 1e-9                      # reached the end time
    jammed = np.broadcast_to(readField(case / T / "jammed"), (10,))  # uniform when all equal
    print(f"\njamming Couette: steps with capped cells {np.count_nonzero(n)}/{n.size}, "
          f"max {n.max()} of 10 cells; at the end {int(jammed.sum())} capped; "
          f"error vs reference (also capped) start-up {c['errStart']:.1e}, reversal first step "
          f"{c['errRevFirst']:.1e}, later {c['errRevLate']:.1e}")
    assert n.max() == 10                 # the sheared state is capped in every cell
    assert jammed.sum() == n[-1]         # the field agrees with the log
    # the reference with the same cap is still the answer in a uniform gap
    assert c["errStart"] < 5e-3 and c["errRevFirst"] < 1e-2 and c["errRevLate"] < 2e-3


def test_jamming_channel_runs_and_reports(tmp_path):
    case, _, _ = runCase("channel", tmp_path / "c", "G=0.3", "n=20", *JAM)
    T = latestTime(case)
    U = readField(case / T / "U")
    jammed = readField(case / T / "jammed")
    n = limitedCounts(case)
    print(f"\njamming channel G=0.3: capped cells max {n.max()}, at the end {int(jammed.sum())}")
    assert np.all(np.isfinite(U)) and n.size > 0
