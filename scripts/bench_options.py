#!/usr/bin/env python3
"""Cost of two numerical options against their defaults, on the tutorials
they are meant for (scripts/bench_cost.py measures the model on the 3D box).

Each pair copies one tutorial (studies.planar.copy) once for the
default and once for each option, with one setting changed, and runs them
for STEPS steps of the tutorial's time step:

  pipe      cases/pipe (20 radial cells, wedge): wallGradient quadratic
            (as shipped) against linear (the default)
  channel   cases/channel (40 cells): wallGradient linear (as shipped, the
            default) against quadratic
  cavity    cases/cavityRegularised, 20 x 20: div(phi,nn) and div(phi,xi)
            Gauss upwind against Gauss limitedLinear 1, Gauss vanAlbada
            and Gauss linearUpwind grad(nn|xi) (as shipped)
  contraction  cases/contraction, 8 cells across (576): Gauss upwind
            against Gauss limitedLinear 1 and linearUpwind (as shipped)

CPU: pimpleFoam's final ExecutionTime (start-up included), median of REPEAT
runs interleaved between the settings.  --callgrind STEPS instead counts
the instructions (valgrind's callgrind, independent of the load) of a run of
STEPS and of 2 STEPS steps; their difference / STEPS is the cost of one step
without the start-up.

    .venv/bin/python scripts/bench_options.py [--pairs pipe cavity ...]
                                              [--repeat 3] [--callgrind 5]
"""
import argparse
import shutil
import statistics
import sys
from pathlib import Path

from studies import planar

from bench_cost import instructions, run_case  # noqa: E402  (one runner for both benchmarks)

ROOT = Path(__file__).resolve().parent.parent
COEFFS = "constant/turbulenceProperties"
WALL = "laminar/shearThickeningCoeffs/wallGradient"
LL, UP, VA = "Gauss limitedLinear 1", "Gauss upwind", "Gauss vanAlbada"
LU = "Gauss linearUpwind grad({f})"   # each field's own gradient


def schemes(s):
    return {"system/fvSchemes": {f"divSchemes/div(phi,{f})": s.format(f=f) for f in ("nn", "xi")}}


CONTRACTION_MESH = {"system/blockMeshDict": {"n": 8, "nUp": 24, "nCon": 16, "nDown": 32}}

# name: tutorial, cells, deltaT, steps, [(label, entries)]: the default first,
# then the options measured against it
PAIRS = {
    "pipe": ("pipe", 20, 1.6e-4, 250,
             [("wallGradient linear", {COEFFS: {WALL: "linear"}}),
              ("wallGradient quadratic", {COEFFS: {WALL: "quadratic"}})]),
    "channel": ("channel", 40, 0.0003674580207892093, 240,
                [("wallGradient linear", {COEFFS: {WALL: "linear"}}),
                 ("wallGradient quadratic", {COEFFS: {WALL: "quadratic"}})]),
    "cavity": ("cavityRegularised", 400, 0.5, 50,
               [("upwind nn xi", schemes(UP)), ("limitedLinear 1 nn xi", schemes(LL)),
                ("vanAlbada nn xi", schemes(VA)), ("linearUpwind nn xi", schemes(LU))]),
    "contraction": ("contraction", 576, 0.1, 300,
                    [("upwind nn xi", {**schemes(UP), **CONTRACTION_MESH}),
                     ("limitedLinear 1 nn xi", {**schemes(LL), **CONTRACTION_MESH}),
                     ("linearUpwind nn xi", {**schemes(LU), **CONTRACTION_MESH})]),
}


def make(pair, which, steps, work):
    tutorial, _, dt, _, settings = PAIRS[pair]
    label, entries = settings[which]
    case = work / f"{pair}_{which}"
    planar.copy(tutorial, case, deltaT=dt, endTime=steps*dt, entries=entries)
    planar.foamcase.run("blockMesh > log.blockMesh 2>&1", case)
    return label, case


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", nargs="+", choices=list(PAIRS), default=list(PAIRS))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--callgrind", type=int, metavar="STEPS",
                    help="instructions per step from runs of STEPS and 2 STEPS steps")
    args = ap.parse_args()
    work = ROOT / "output" / "bench_options"

    for pair in args.pairs:
        tutorial, cells, dt, steps, settings = PAIRS[pair]
        if args.callgrind:
            per = []
            for which in range(len(settings)):
                counts = []
                for s in (args.callgrind, 2*args.callgrind):
                    label, case = make(pair, which, s, work)
                    count, done = instructions(case)
                    if done != s:
                        sys.exit(f"bench_options: {case} ran {done} steps, not {s}")
                    counts.append(count)
                per.append((counts[1] - counts[0])/args.callgrind)
                print(f"{pair} ({tutorial}, {cells} cells) {label}: {counts[0]} / {counts[1]} instructions "
                      f"in {args.callgrind} / {2*args.callgrind} steps, {per[-1]:.4e} per step, "
                      f"{per[-1]/cells:.4e} per cell and step", flush=True)
            for (label, _), x in zip(settings[1:], per[1:]):
                print(f"{pair}: {label} / {settings[0][0]} {x/per[0]:.4f} instructions per step", flush=True)
            continue
        cases = [make(pair, which, steps, work) for which in range(len(settings))]
        cpu = [[] for _ in cases]
        for _ in range(args.repeat):          # interleaved: drift hits both
            for which, (label, case) in enumerate(cases):
                for t in case.iterdir():
                    if t.is_dir() and t.name != "0" and t.name.replace(".", "").replace("e-", "").isdigit():
                        shutil.rmtree(t)       # the written times
                cpu[which].append(run_case(case)[1])
        med = [statistics.median(c) for c in cpu]
        for (label, _), m, c in zip(cases, med, cpu):
            print(f"{pair} ({tutorial}, {cells} cells, {steps} steps) {label}: CPU {m:.3f} s "
                  f"(runs {', '.join(f'{x:.3f}' for x in c)}), {1e3*m/steps:.3f} ms per step, "
                  f"{1e6*m/(steps*cells):.2f} us per cell and step", flush=True)
        for (label, _), m in zip(cases[1:], med[1:]):
            print(f"{pair}: {label} / {cases[0][0]} {m/med[0]:.4f} CPU", flush=True)


if __name__ == "__main__":
    main()
