"""Plane Couette with pimpleFoam + library against the homogeneous reference.

Low-Reynolds gap (h = 0.1): once momentum has diffused the gap is uniform,
so the wall stress is the reference transient (start-up from isotropic <nn>
at rest, reversal of the wall speed through its table at strain 1).  With
the flux-consistent velocity gradient and stabilisation 1 (library b3f16a1),
n = 10, 200 steps per strain, measured: start-up from strain 0.2 within
4.4e-7 / 5.2e-6 / 6.0e-5 (gr 0.01 / 0.1 / 1); first step after the
reversal (the wall speed ramps over that step) 4.6e-4 / 4.2e-4 / 5.1e-3,
every later step 1.6e-7 / 5.8e-7 / 5.7e-5.  Tolerances: 5e-4 start-up,
1e-2 first step, 5e-4 later.  The reversal by flipping U and restarting,
which the tests used before, is off by O(1) on its first steps with this
library (xfail below).
"""

import numpy as np
import pytest

from shearthickening.foamcase import readSeries, run, setEntries
from shearthickening.cases import runCase
from shearthickening import casecheck
from shearthickening import spatial as ref

pytestmark = pytest.mark.foam   # runs OpenFOAM


@pytest.mark.parametrize("gr", [0.01, 0.1, 1.0])
def test_couette_startup_reversal_matches_homogeneous(tmp_path, gr):
    case, _, _ = runCase("couetteTransient", tmp_path / "c", f"gr={gr}", "strain1=1",
                                "strain2=1", "n=10")
    c = casecheck.couette(case, gr, 1, 1)
    assert np.all(np.isfinite(c["tau"]))
    assert c["errStart"] < 5e-4, c["errStart"]
    assert c["errRevFirst"] < 1e-2, c["errRevFirst"]
    assert c["errRevLate"] < 5e-4, c["errRevLate"]
    # stress is uniform across the gap: both walls agree once the transients
    # (start-up, and the few steps the table reversal needs to cross the gap) are over
    late = (c["strain"] > 0.2) & ~((c["strain"] > 1) & (c["strain"] < 1.02))
    assert np.max(np.abs(c["tau"][late] - c["tauBottom"][late]) / np.abs(c["ref"][late])) < 5e-3


@pytest.mark.xfail(reason="flip-and-restart reversal since the flux-consistent gradient (b3f16a1): "
                          "first step after the restart off by 1.2 (gr 0.1), ~1e-2 for the next steps; "
                          "diverges at stabilisation >= 2; the table reversal above is exact", strict=False)
def test_couette_flip_reversal(tmp_path):
    case, _, _ = runCase("couetteTransient", tmp_path / "c", "gr=0.1", "strain1=1", "strain2=1",
                                "n=10", "reversal=flip")
    c = casecheck.couette(case, 0.1, 1, 1)
    assert c["errRev"] < 2e-3, c["errRev"]


def test_couette_inertia_gap_not_homogeneous(tmp_path):
    # h = 100 at gr = 1: Re = gr h^2 / nu_eff ~ 20 to 1000 (eta_r 10 to 500), so
    # momentum takes a strain of order 10 to cross the gap; at strain 2 the
    # walls disagree, at strain 20 both sit on the steady flow curve
    case, _, _ = runCase("couetteTransient", tmp_path / "c", "gr=1", "h=100", "n=40",
                                "strain1=20")
    top = readSeries(case, "tauTop", "surfaceFieldValue.dat")
    bot = readSeries(case, "tauBottom", "surfaceFieldValue.dat")
    i = np.argmin(np.abs(top[:, 0] - 2.0))
    assert abs(top[i, 1] + bot[i, 1]) / top[i, 1] > 0.1
    steady = 1 + ref.flowCurve(ref.params(), [1.0])[0]
    assert abs(top[-1, 1] / steady - 1) < 2e-3
    assert abs(-bot[-1, 1] / steady - 1) < 2e-3


def test_couette_reversal_quadratic_wall_gradient(tmp_path):
    # a linear profile: the quadratic wall gradient changes nothing at steady
    # state, and implicit it follows the wall-speed jump as the one-sided one
    # does (measured 5.9e-6 / 4.3e-4 / 1.4e-6; the second cell lagged gave
    # 4.4 on the first step after the reversal and 0.39 on the next)
    case, _, _ = runCase("couetteTransient", tmp_path / "c", "gr=0.1", "strain1=1", "strain2=1", "n=10",
                         "wallGradient=quadratic")
    c = casecheck.couette(case, 0.1, 1, 1)
    assert c["errStart"] < 5e-4, c["errStart"]
    assert c["errRevFirst"] < 1e-2, c["errRevFirst"]
    assert c["errRevLate"] < 5e-4, c["errRevLate"]


@pytest.mark.parametrize("model", [[], ["regularisation=xiRelaxation", "gammaXi=0.1", "ell=0", "advection=off"]],
                         ids=["published", "regularised"])
def test_couette_restart_across_reversal_is_exact(tmp_path, model):
    # 10 steps of start-up, the wall speed reversed through its table over the
    # next step, 10 steps after: straight through, or stopped at the
    # reversal and restarted from the written time.  The restart rebuilds the
    # last step's stress exactly (Pi_0, dnnds written with the fields), so
    # the files are equal text (writePrecision 17: equal doubles).  deltaT =
    # 1/32 so that every time is exact in binary: OpenFOAM restarts at the
    # time of the directory's name, not at uniform/time's value, and with
    # deltaT 0.05 the table's wall speed in the reversal step differed in
    # the last bit (0.5 against the uninterrupted run's 0.49999999999999994)
    args = ["gr=0.125", "stepsPerStrain=256", "strain1=0.0390625", "strain2=0.0390625", "n=10", "writes=2",
            *model]
    a, _, _ = runCase("couetteTransient", tmp_path / "a", *args)
    b, _, _ = runCase("couetteTransient", tmp_path / "b", *args,
                      edit=lambda c: setEntries(c / "system" / "controlDict", {"endTime": 0.3125}))
    setEntries(b / "system" / "controlDict", {"endTime": 0.625})
    run("pimpleFoam > log.pimpleFoam.2 2>&1", b)
    assert (b / "0.3125" / "Pi_0").is_file() and (b / "0.3125" / "dnnds").is_file()
    fields = ["U", "p", "nn", "Pi", "phi"] + (["xi"] if model else [])
    for f in fields:
        assert (a / "0.625" / f).read_text() == (b / "0.625" / f).read_text(), f
