#!/usr/bin/env python3
"""Speed-up of the model on 2 MPI ranks against 1, on bench_cost.py's box.

The box of bench_cost.py at 40^3 = 64000 cells (gammaDot_r 0.01, strain
0.005 per step), the published default (ST exact) and the regularised model
with ell (ST regularised ell), each run serially and decomposed into two (simple,
across the gap: each wall on one rank) with mpirun -np 2, interleaved,
--repeat rounds.  Reports the
median wall seconds of each and the speed-up serial/parallel, with the load
average of the machine at the start and the end (on a shared machine the
speed-up says as much about the other jobs as about the code).

    .venv/bin/python scripts/bench_parallel.py [--cells 40 40 40] [--steps 10]
                                               [--repeat 2] [--build TREE]
"""

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import bench_cost

ROOT = Path(__file__).resolve().parent.parent

DECOMPOSE = """FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }
numberOfSubdomains 2;
method simple;
simpleCoeffs { n (1 2 1); delta 0.001; }
"""


def run(cmd, case):
    t0 = time.perf_counter()
    with open(case / "log.pimpleFoam", "w") as log:
        r = subprocess.run(cmd, cwd=case, stdout=log, stderr=subprocess.STDOUT,
                           env=bench_cost.foam_env())
    wall = time.perf_counter() - t0
    if r.returncode != 0 or "\nEnd" not in (case / "log.pimpleFoam").read_text():
        sys.exit(f"bench_parallel: {' '.join(cmd)} failed in {case}")
    return wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, nargs=3, default=[40, 40, 40])
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--build", type=Path, default=ROOT)
    args = ap.parse_args()
    bench_cost.BUILD = args.build.resolve()
    work = ROOT / "output" / "bench_parallel"
    load0 = os.getloadavg()
    cases = {}
    for name, model, coeffs in bench_cost.VARIANTS:
        if name not in ("ST exact", "ST regularised ell"):
            continue
        case = work / name.replace(" ", "_")
        bench_cost.make_case(case, model, coeffs, args.cells, args.steps, 0.5, 0.01,
                             write_end=False)
        (case / "system" / "decomposeParDict").write_text(DECOMPOSE)
        subprocess.run(["decomposePar", "-force"], cwd=case, env=bench_cost.foam_env(),
                       stdout=subprocess.DEVNULL, check=True)
        cases[name] = case
    walls = {(n, np_): [] for n in cases for np_ in (1, 2)}
    for rep in range(args.repeat):
        for name, case in cases.items():
            walls[name, 1].append(run(["pimpleFoam"], case))
            walls[name, 2].append(run(["mpirun", "--allow-run-as-root", "--oversubscribe",
                                       "-np", "2", "pimpleFoam", "-parallel"], case))
            print(f"  round {rep + 1} {name}: serial {walls[name, 1][-1]:.1f} s, "
                  f"2 ranks {walls[name, 2][-1]:.1f} s", file=sys.stderr)
    load1 = os.getloadavg()
    n = args.cells[0]*args.cells[1]*args.cells[2]
    print(f"box {n} cells, {args.steps} steps, median wall seconds of {args.repeat} "
          f"interleaved rounds; load average {load0[0]:.1f} at the start, {load1[0]:.1f} at the end")
    for name in cases:
        s, p = statistics.median(walls[name, 1]), statistics.median(walls[name, 2])
        print(f"  {name:20s} 1 rank {s:7.1f} s   2 ranks {p:7.1f} s   speed-up {s/p:.2f}")


if __name__ == "__main__":
    main()
