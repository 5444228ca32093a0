#!/usr/bin/env python3
"""Where the model's time goes: callgrind instruction counts per function.

Instruction counts do not move with the load of the machine (wall times on
a shared machine do).  Two profiles:

  box          pimpleFoam on bench_cost.py's box (20^3 cells, gammaDot_r
               0.01, strain 0.005 per step), STEPS steps, for Newtonian,
               Maxwell, the published default (ST exact) and the regularised
               model with ell (ST regularised ell): the model's parts per
               cell and step, beside the run's total against Newtonian's
  homogeneous  the driver on cases/homogeneous (one cell, 3000 steps): the
               local model alone, per step
  contraction  (--contraction STEPS, instead of the two) the regularised
               contraction tutorial's first STEPS steps: large strain steps,
               where the regularised update and the pressure root cost most

Each part is the inclusive count of its functions (callgrind_annotate
--inclusive), so a part contains what it calls; "rest of correct()" is
correct() less the parts listed under it (field copies, the advection
source fvc::div, boundary updates).  Beside each part an estimate of its
floating-point operations (flop) per cell and step for the box's state,
from the algorithm (see docs/cost.md for how each is counted).

    .venv/bin/python scripts/profile_cost.py [--steps 20] [--build TREE]
                                             [--keep DIR] [--reuse] [--fixed-work]
    .venv/bin/python scripts/profile_cost.py --contraction 200 [--build TREE]

Needs valgrind.  Takes about 4 minutes per box variant on an idle core.
"""

import argparse
import collections
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

import bench_cost
from shearthickening.microstructure import operator, operatorXi

ROOT = Path(__file__).resolve().parent.parent

# part name -> regular expression on the function's name (inclusive counts)
PARTS = [
    ("correct() of the model", r"shearThickening<.*>::correct\(\)$"),
    ("  local update (advanceLocal)", r"shearThickening<.*>::advanceLocal\("),
    ("    M(L), s(L) [a]", r"shearThickeningLocal::microstructureSystem\(Foam::Tensor<double> const&, Foam::shearThickeningLocal::parameters"),
    ("  stress, Pi, tangent (evaluateStress)", r"shearThickening<.*>::evaluateStress\("),
    ("    pressure root (solvePressure)", r"shearThickeningLocal::solvePressure\("),
    ("    tangent viscosity", r"shearThickeningLocal::tangentViscosity\("),
    ("    particle stress", r"shearThickeningLocal::particleStress\("),
    ("  ill-posedness diagnostic", r"shearThickening<.*>::checkWellPosedness\("),
    # OpenFOAM's segregated solve, or the fused one (nnSolve fused)
    ("  nn transport solve", r"Foam::fvMatrix<Foam::SymmTensor<double> >::solveSegregatedOrCoupled\("
                             r"|fusedPBiCGStab::solve\(Foam::fvMatrix"),
    ("  xi transport (regularised)", r"shearThickening<.*>::transportXi\("),
    ("  velocity gradient", r"shearThickening<.*>::velocityGradient\(\) const$"),
    ("  input checks", r"shearThickening<.*>::checkInputs\("),
    ("split of E, all callers", r"shearThickeningLocal::splitE\(Foam::SymmTensor<double> const&, int,"),
    ("momentum terms (divDevRhoReff)", r"::divDevRhoReff\(Foam::GeometricField<Foam::Vector"),
]
UNDER_CORRECT = [p for p, _ in PARTS[1:] if p.startswith("  ") and not p.startswith("    ")]


def inclusive(out_file):
    """{function name: inclusive instructions}, summed over the files it was inlined from."""
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100",
                           str(out_file)], capture_output=True, text=True, check=True).stdout
    total = int(re.search(r"([\d,]+) \(100.0%\)  PROGRAM TOTALS", text).group(1).replace(",", ""))
    counts = collections.Counter()
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+) \([ \d.]+%\)  .*?:(.*) \[.*\]$", line)
        if m:
            counts[m.group(2)] += int(m.group(1).replace(",", ""))
    return total, counts


def parts(counts):
    got = {}
    for name, rx in PARTS:
        got[name] = sum(n for f, n in counts.items() if re.search(rx, f))
    # from de0650c M(L), s(L) is built by an overload given the split (the
    # other one splits and calls it): count that one alone, the split then
    # stays with the update; before, the only one, split included
    given = sum(n for f, n in counts.items()
                if re.search(r"shearThickeningLocal::microstructureSystem\(Foam::Tensor<double> "
                             r"const&, Foam::SymmTensor", f))
    if given:
        got["    M(L), s(L) [a]"] = given
    # the update less M(L), s(L): since the split of E is done once per step
    # before the update (cellSplit, in "rest of correct()"), nothing else
    got["    exponential, rest of update [a]"] = (got["  local update (advanceLocal)"]
                                                 - got["    M(L), s(L) [a]"])
    got["  rest of correct()"] = got["correct() of the model"] - sum(got[p] for p in UNDER_CORRECT)
    return got


def taylor(nrm):
    """(substeps, degree) of the vector exponential (denseI.H substepsAndDegree)."""
    m = max(1, int(np.ceil(nrm/1.5)))
    th, d = nrm/m, 1
    term = th*th/2
    while term > 1e-16 and d < 20:
        d += 1
        term *= th/(d + 1)
    return m, d


def flops(rate, dt, gammaXi):
    """Estimated flop per cell and step for homogeneous shear at rate, step dt."""
    L = np.zeros((3, 3))
    L[0, 1] = rate
    M, s = operator(L, 0.56, 50)
    nrm = max(np.abs(M*dt).sum(0).max(), np.abs(s*dt).sum())
    m, d = taylor(nrm)
    Mx, sx = operatorXi(L, 0.56, 50, gammaXi)
    rdt = rate*dt/gammaXi
    if rdt >= max(0.5, 2*np.abs(M*dt).sum(0).max()):
        # xiRelaxation.C: the published update, then the resolvent of xi's row: a 6x6
        # elimination (2n^3/3) and back substitution (n^2), its right side and the dot product
        reg = f"{2*m*d*(36 + 6) + 144 + 36 + 18 + 12:d} (resolvent, r dt {rdt:g})"
    else:
        nrmx = max(np.abs(Mx*dt).sum(0).max(), np.abs(sx*dt).sum())
        mx, dx = taylor(nrmx)
        reg = f"{2*mx*dx*(42 + 7):d} (m {mx}, degree {dx})"
    return {
        # m*d terms, each a 6x6 (7x7) matrix-vector product plus 6 (7) adds; the published
        # update's series stops once its remainder is below round-off (a steady state: a few)
        "    exponential, rest of update [a]":
            f"at most {2*m*d*(36 + 6):d} (m {m}, degree {d}); regularised {reg}",
        # 36 entries of about 12 multiply-adds, plus the split (below)
        "    M(L), s(L) [a]": "about 900",
        # Jacobi: about 3 sweeps of 3 rotations of 3x3 rows, columns, vectors
        "split of E, all callers": "about 500 per split (3D Jacobi)",
        # about 10 evaluations of G (two exponentials of about 20 flop, 10 more)
        "    pressure root (solvePressure)": "about 500 (10 evaluations of f, chi)",
        # four closure contractions of about 60 flop, dot products
        "    tangent viscosity": "about 300",
        "    particle stress": "about 130",
    }


def run_box(args, work, variants):
    results = {}
    for name, model, coeffs in bench_cost.VARIANTS:
        if name not in variants:
            continue
        case = work / name.replace(" ", "_")
        if args.reuse and (case / "callgrind.out").exists():
            results[name] = inclusive(case / "callgrind.out")
            continue
        bench_cost.make_case(case, model, coeffs, [20, 20, 20], args.steps, 0.5, 0.01,
                             write_end=False,
                             solvers="fixed" if args.fixed_work else "tolerance")
        total, steps = bench_cost.instructions(case)
        if steps != args.steps:
            sys.exit(f"profile_cost: {name} ran {steps} of {args.steps} steps")
        results[name] = inclusive(case / "callgrind.out")
        print(f"  {name}: {total} instructions", file=sys.stderr)
    return results


def run_contraction(work, steps, reuse):
    """pimpleFoam on a copy of cases/contraction (the regularised model, 1296 cells, strain steps
    of order 0.1, so r dt = gammaDot dt/gammaXi of order 20), its first STEPS steps."""
    case = work / "contraction"
    if reuse and (case / "callgrind.out").exists():
        return inclusive(case / "callgrind.out")
    if case.exists():
        shutil.rmtree(case)
    shutil.copytree(ROOT / "cases" / "contraction", case,
                    ignore=shutil.ignore_patterns("postProcessing", "log.*", "[1-9]*", "0"))
    shutil.copytree(case / "0.orig", case / "0")
    env = {**bench_cost.foam_env(), "PWD": str(case)}   # else OpenFOAM warns on stdout
    subprocess.run(["blockMesh"], cwd=case, env=env, check=True, capture_output=True)
    dt = float(subprocess.run(["foamDictionary", "-entry", "deltaT", "-value", "system/controlDict"],
                              cwd=case, env=env, check=True, capture_output=True, text=True).stdout)
    subprocess.run(["foamDictionary", "-entry", "endTime", "-set", repr(steps*dt),
                    "system/controlDict"], cwd=case, env=env, check=True, capture_output=True)
    with open(case / "log.run", "w") as log:
        subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=callgrind.out",
                        "pimpleFoam"], cwd=case, env=env, stdout=log, stderr=subprocess.STDOUT,
                       check=True)
    return inclusive(case / "callgrind.out")


def run_homogeneous(work, reuse):
    case = work / "homogeneous"
    if reuse and (case / "callgrind.out").exists():
        return inclusive(case / "callgrind.out")
    if case.exists():
        shutil.rmtree(case)
    shutil.copytree(ROOT / "cases" / "homogeneous", case,
                    ignore=shutil.ignore_patterns("postProcessing", "log.*", "[1-9]*"))
    env = bench_cost.foam_env()
    env["PATH"] = str(bench_cost.BUILD / "platforms" / "bin") + ":" + env["PATH"]
    subprocess.run(["blockMesh"], cwd=case, env=env, check=True, capture_output=True)
    with open(case / "log.run", "w") as log:
        subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=callgrind.out",
                        "shearThickeningHomogeneousFoam"], cwd=case, env=env, stdout=log,
                       stderr=subprocess.STDOUT, check=True)
    return inclusive(case / "callgrind.out")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--build", type=Path, default=ROOT,
                    help="project tree whose platforms/ to profile")
    ap.add_argument("--keep", type=Path, default=ROOT / "output" / "profile_cost",
                    help="folder for the cases and callgrind files")
    ap.add_argument("--reuse", action="store_true",
                    help="read the callgrind.out files already in --keep instead of running")
    ap.add_argument("--variants", nargs="+",
                    default=["Newtonian", "Maxwell", "ST exact", "ST regularised ell"])
    ap.add_argument("--fixed-work", action="store_true",
                    help="the box's linear solves at fixed iteration counts "
                    "(bench_cost.SOLVERS): whole runs free of the round-off's say")
    ap.add_argument("--contraction", type=int, metavar="STEPS",
                    help="instead: the contraction tutorial's first STEPS steps (about 65 s "
                    "for 200), its parts per cell and step")
    args = ap.parse_args()
    bench_cost.BUILD = args.build.resolve()
    work = args.keep.resolve()
    work.mkdir(parents=True, exist_ok=True)

    if args.contraction:
        total, counts = run_contraction(work, args.contraction, args.reuse)
        got = parts(counts)
        cellSteps = 1296*args.contraction
        print(f"contraction tutorial, 1296 cells, first {args.contraction} steps: {total:,d} "
              f"instructions in all ({total/cellSteps:.0f} per cell-step)")
        for p in [p for p, _ in PARTS] + ["  rest of correct()"]:
            if p != "    exponential, rest of update [a]":
                print(f"  {p:40s}{got[p]/cellSteps:12.0f} per cell and step")
        return

    box = run_box(args, work, args.variants)
    hom_total, hom = run_homogeneous(work, args.reuse)
    cellSteps = 8000*args.steps
    est = flops(0.01, 0.5, 0.005)

    print(f"box 20^3, {args.steps} steps (start-up included in the totals); "
          f"instructions per cell and step ({cellSteps} cell-steps)")
    if "Newtonian" in box:
        ref = box["Newtonian"][0]
        for name, (total, _) in box.items():
            print(f"  {name:22s} whole run {total:>15,d}  {total/ref:5.3f}x Newtonian"
                  f"  ({total/cellSteps:8.0f} per cell-step)")
    models = [n for n in box if n.startswith("ST")]
    head = "".join(f"{n:>20s}" for n in models)
    print(f"{'part (inclusive)':40s}{head}   flop estimate (published)")
    got = {n: parts(box[n][1]) for n in models}
    order = [p for p, _ in PARTS[:3]] + ["    exponential, rest of update [a]"] \
        + [p for p, _ in PARTS[3:]] + ["  rest of correct()"]
    for p in order:
        row = "".join(f"{got[n][p]/cellSteps:20.0f}" for n in models)
        print(f"{p:40s}{row}   {est.get(p, '')}")
    print("[a] from commit de0650c M(L), s(L) without the split of E, which the update "
          "then counts; before, with it; since the shared split (cellSplit) the split is "
          "done once per step before the update and counted in rest of correct()")
    # the library's default schedule (illPosedCheck 10): steps 1, 2, 4, 8, then every 10th
    checks = sum(1 for k in range(1, args.steps + 1) if (k & (k - 1) == 0 and k < 10) or k % 10 == 0)
    print("the diagnostic runs at steps 1, 2, 4, 8, 10, 20, ...: "
          + ", ".join(f"{n} {got[n]['  ill-posedness diagnostic']/8000/checks:.0f}" for n in models)
          + f" instructions per cell and check ({args.steps} steps: {checks} checks)")

    steps = 3000
    hp = parts(hom)
    print(f"homogeneous driver, 1 cell, {steps} steps: {hom_total} instructions in all")
    for p in ("  local update (advanceLocal)", "    M(L), s(L) [a]",
              "    exponential, rest of update [a]", "  stress, Pi, tangent (evaluateStress)",
              "    pressure root (solvePressure)", "    tangent viscosity",
              "  ill-posedness diagnostic", "correct() of the model"):
        print(f"  {p.strip():40s}{hp[p]/steps:12.0f} per step")


if __name__ == "__main__":
    main()
