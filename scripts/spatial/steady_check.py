#!/usr/bin/env python3
"""The steady path: simpleFoam (ddt steadyState) with the library, nn at its
local steady state each iteration (steadyState auto in the model).

toSimple(case, iterations) turns a copy of a pimpleFoam case into a
simpleFoam one (steadyState ddt, SIMPLEC, relaxation); history(case, kind)
reads the quantity the reference fixes (wall stress, mean velocity, torque)
at every iteration, with the solver's execution time.
"""
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import foamio  # noqa: E402
from shearthickening.foamcase import setEntry  # noqa: E402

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
    cs = case / "system" / "caseSettings"   # cases still written with $-macros
    times = cs if cs.exists() else case / "system" / "controlDict"
    text = times.read_text()
    for k, v in (("endTime", iterations), ("deltaT", 1), ("writeInterval", iterations)):
        text, n = re.subn(rf"\b{k}\s+[^;]*;", f"{k} {v};", text, count=1)  # several entries on a line
        if n == 0:
            raise KeyError(f"{k} not in {times}")
    times.write_text(text)
    fs = case / "system" / "fvSchemes"
    fs.write_text(re.sub(r"ddtSchemes\s*\{[^}]*\}", "ddtSchemes      { default steadyState; }", fs.read_text()))
    setEntry(case / "system" / "controlDict", "application", "simpleFoam")
    fv = case / "system" / "fvSolution"
    fv.write_text(fv.read_text() + SIMPLE.replace("RELAXU", repr(float(relaxU))))
    return case


def executionTimes(log):
    """Cumulative ExecutionTime of every iteration in a solver log."""
    return np.array([float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", Path(log).read_text(), re.M)])


def prepare(kind, dest, *settings):
    """Copy cases/<kind> (channel, wideGapCouette) and run its Allrun's set-up steps (no solve)."""
    import shutil
    from shearthickening.foamcase import ROOT, run
    dest = Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(ROOT / "cases" / kind, dest, ignore=shutil.ignore_patterns(
        "log.*", "postProcessing", "processor*", "[1-9]*", "0", "0.[0-9]*", "polyMesh"))
    setup = f"'{ROOT}/.venv/bin/python' '{ROOT}/scripts/spatial/casesetup.py'"
    args = " ".join(settings)
    steps = [f"{setup} {kind} . {args}", "cp -r 0.orig 0", "blockMesh > log.blockMesh 2>&1"]
    if kind == "wideGapCouette":
        steps += ["postProcess -func writeCellCentres -time 0 > log.cellCentres 2>&1",
                  f"{setup} initNN . 0 {args}"]
    steps += ["if [ -f system/setFieldsDict ]; then setFields > log.setFields 2>&1; fi"]
    run(" && ".join(steps), dest)
    return dest


def solve(case, solver="simpleFoam"):
    """Run the solver in case (log.<solver>); returns its wall seconds."""
    import time
    from shearthickening.foamcase import run
    t0 = time.perf_counter()
    run(f"{solver} > log.{solver} 2>&1", case)
    return time.perf_counter() - t0
