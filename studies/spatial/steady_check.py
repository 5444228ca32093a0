#!/usr/bin/env python3
"""The steady path: simpleFoam (ddt steadyState) with the library, nn at its
local steady state each iteration (steadyState auto in the model).

toSimple(case, iterations) turns a copy of a pimpleFoam tutorial into a
simpleFoam one (steadyState ddt, SIMPLEC, U relaxation 0.999); prepare()
sets up a parameterised tutorial without solving; executionTimes() reads the
solver's time per iteration.
"""
import re
import time
from pathlib import Path

import numpy as np

from shearthickening import cases
from studies import CASES
from shearthickening.foamcase import copyCase, run, setEntry

SIMPLE = """
SIMPLE
{
    consistent      yes;        // SIMPLEC
    nNonOrthogonalCorrectors 0;
    pRefCell        0;
    pRefValue       0;
    residualControl { p 1e-12; U 1e-12; }
}
relaxationFactors
{
    // nearly none: with the library's implicit nuStab the momentum matrix
    // is diagonally dominant; 0.9 took 10 to 35 times more iterations
    // (Couette 174, pipe 240, wedge 71 to 1e-6 against 7, 69, 4), 1 failed
    // in Couette
    equations { U RELAXU; }
}
"""


def toSimple(case, iterations, relaxU=0.999):
    """simpleFoam, steadyState ddt, deltaT 1 (pseudo time), `iterations` iterations, SIMPLEC."""
    case = Path(case)
    cd = case / "system" / "controlDict"
    for k, v in (("endTime", iterations), ("deltaT", 1), ("writeInterval", iterations), ("application", "simpleFoam")):
        setEntry(cd, k, v)
    fs = case / "system" / "fvSchemes"
    fs.write_text(re.sub(r"ddtSchemes\s*\{[^}]*\}", "ddtSchemes      { default steadyState; }", fs.read_text()))
    fv = case / "system" / "fvSolution"
    fv.write_text(fv.read_text() + SIMPLE.replace("RELAXU", repr(float(relaxU))))
    return case


def prepare(kind, dest, *argv):
    """cases.runCase's set-up of a tutorial (couetteTransient, channel, wideGapCouette) without the solve."""
    s = cases.settings(kind, *argv)
    case = copyCase(CASES / kind, dest)
    cases.setup(kind, case, s)
    run("blockMesh > log.blockMesh 2>&1", case)
    if kind == "channel":
        run("setFields > log.setFields 2>&1", case)
    if kind == "wideGapCouette":
        cases.wideGapInitialFields(case, s)
    return case


def solve(case, solver="simpleFoam"):
    """Run the solver in case (log.<solver>); returns its wall seconds."""
    t0 = time.perf_counter()
    run(f"{solver} > log.{solver} 2>&1", case)
    return time.perf_counter() - t0


def executionTimes(log):
    """Cumulative ExecutionTime of every iteration in a solver log."""
    return np.array([float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", Path(log).read_text(), re.M)])
