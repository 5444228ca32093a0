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


def test_contraction_regularised_settles(tmp_path):
    case = contractionCase(tmp_path / "c", n=4, endTime=100)
    rc, log, _ = runContraction(case)
    assert rc == 0, log[-3000:]
    assert "Ill-posed" not in log and "ill-posed in" not in log   # the regularised model is well-posed
    mean, amplitude, drift = settled(*flowRate(case), 30.0)
    # steady: the start-up oscillation has decayed below 5e-4 of Q by t = 70
    # on this mesh (and on 12 to 27 cells across by t = 150); a growing or
    # sustained mode (8 cells across: 7.9e-3) fails
    assert amplitude / mean < 1e-3 and abs(drift) < 1e-4, (amplitude / mean, drift)


def test_contraction_two_ranks_equal_serial(tmp_path):
    q = []
    for np_ in (1, 2):
        case = contractionCase(tmp_path / f"np{np_}", n=4, endTime=5, np_=np_)
        rc, log, _ = runContraction(case, np_=np_)
        assert rc == 0, log[-3000:]
        q.append(flowRate(case)[1])
    # split along the flow (plain processor faces); the decomposition changes
    # only the linear solvers' preconditioning (tolerances 1e-10 and 1e-12)
    assert len(q[0]) == len(q[1]) == 100
    assert max(abs(q[1] - q[0]) / abs(q[0])) < 1e-8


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
    # pseudo-transient SIMPLEC iteration has converged to 1e-9 by t = 100 on
    # these meshes (it slows on finer ones: 18 cells across need t = 150)
    q = []
    for n in (4, 6, 9):
        case = contractionCase(tmp_path / f"n{n}", n=n, model="newtonian", nu=500.0, endTime=100)
        rc, log, _ = runContraction(case)
        assert rc == 0, log[-3000:]
        q.append(flowRate(case)[1][-1])
    p, rich = observedOrder(q, 1.5)
    assert 1.8 < p < 2.3, (q, p)
    assert math.isfinite(rich)
