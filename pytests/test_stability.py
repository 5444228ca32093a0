"""Regression subset of the stability map (studies.stability.stability.QUICK, studies/stability/stability_map.py --quick),
run for real.

beta in {3.5, 500}, phi in {0.40, 0.56, 0.60}, gammaDot_r in {0.01, 1},
strain per step in {0.01, 1, 10}, start-up and reversal, both integrations,
jamming points phiJ1 = 0.6467, phiJ2 = 0.5732:
every run must finish, or stop with the jamming message exactly where the
reference jams too, or (implicit only) stop at the accuracy guard; no NaN or inf anywhere; the exact integration is exact
(piecewise-constant L) whatever the step.
"""
import numpy as np
import pytest

from studies.stability import stability as smap

pytestmark = pytest.mark.foam   # runs OpenFOAM


def test_quick_stability_map():
    rows = smap.sweep(smap.QUICK, jobs=2, progress=False)
    assert len(rows) == 144
    kinds = [smap.classify(r) for r in rows]
    ok = ("finished", "clear stop", "accuracy stop")
    assert set(kinds) <= set(ok), [r for r, k in zip(rows, kinds) if k not in ok]
    for r, kind in zip(rows, kinds):
        if kind == "accuracy stop":  # implicit beyond its step limit: stopped, never silently wrong
            assert r["integration"] == "implicit" and r["beta"] * r["ds"] > 0.02
        elif not r["finished"]:
            assert r["message"].startswith("Shear jammed at cell 0") and r["reference"] == "jams"
        elif r["integration"] == "exact":
            assert r["error"] < 1e-9, r
        assert r["min_eig_nn"] > 0 or not r["finished"], r  # nn stays positive definite
    assert any(not r["finished"] for r in rows) and any(r["finished"] for r in rows)
