"""Planar 2:1 contraction (cases/contraction), pressure driven, thickened in
the narrow part, on the coarse mesh of 4 cells across (144 cells).

Measured by scripts/spatial/contraction_study.py on 8/12/18 cells across (README,
Contraction): the Newtonian twin's flow rate converges at second order, the
regularised model reaches a steady state on every mesh and the published one
is ill-posed in about half the cells and never settles.  Here: the
regularised run settles with the diagnostic silent, 2 ranks equal serial,
the published model on the same case is flagged at its first step (and
'illPosed stop' stops it naming the cell), and the Newtonian twin's order.
"""
import math

import pytest

from shearthickening.contraction import contractionCase, runContraction, flowRate, settled, observedOrder


def test_contraction_regularised_settles_and_two_ranks_equal_serial(tmp_path):
    runs = {}
    for np_ in (1, 2):
        case = contractionCase(tmp_path / f"np{np_}", n=4, endTime=150, np_=np_)
        rc, log, _ = runContraction(case, np_=np_)
        assert rc == 0, log[-3000:]
        assert "Ill-posed" not in log and "ill-posed in" not in log   # the regularised model is well-posed
        runs[np_] = flowRate(case)
    t, q = runs[1]
    mean, amplitude, drift = settled(t, q, 50.0)
    # steady: on the study's meshes the decaying oscillation is below 1e-4 of
    # Q after t = 100; a growing mode (or none settling) would fail
    assert amplitude / mean < 1e-3 and abs(drift) < 1e-4, (amplitude / mean, drift)
    # the decomposition changes only the linear solvers' preconditioning
    # (tolerances 1e-10 and 1e-12), far below the mesh error
    assert abs(runs[2][1][-1] - q[-1]) / q[-1] < 1e-8


def test_contraction_published_model_is_flagged(tmp_path):
    case = contractionCase(tmp_path / "pub", n=4, model="published", endTime=0.5)
    rc, log, _ = runContraction(case)
    assert rc == 0, log[-3000:]
    assert "Ill-posed: the frozen-state mode stiffness is negative" in log
    case = contractionCase(tmp_path / "stop", n=4, model="published", endTime=0.5, illPosed="stop")
    rc, log, _ = runContraction(case)
    assert rc != 0 and "at cell" in log and "time 0.05" in log, log[-2000:]


def test_contraction_newtonian_second_order(tmp_path):
    # Stokes flow of nu = 500 (the suspension's apparent viscosity); the
    # pseudo-transient SIMPLEC iteration has converged to 1e-9 by t = 60
    q = []
    for n in (4, 8, 16):
        case = contractionCase(tmp_path / f"n{n}", n=n, model="newtonian", nu=500.0, endTime=60)
        rc, log, _ = runContraction(case)
        assert rc == 0, log[-3000:]
        q.append(flowRate(case)[1][-1])
    p, rich = observedOrder(q, 2.0)
    assert 1.8 < p < 2.3, (q, p)
    assert math.isfinite(rich)
