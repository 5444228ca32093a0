#!/usr/bin/env python3
"""Cost of the shearThickening laminar model against OpenFOAM's own models.

Every variant runs stock pimpleFoam on the same 3D box (NX x NY x NZ cells,
walls at y = 0 and y = 1 with the top one moving at U = gammaDot_r, cyclic
in x and z), from the same linear shear profile, with the same fvSchemes, fvSolution
and number of steps.  Only constant/turbulenceProperties (and the model's
own initial field) differ:

  Newtonian          laminar Stokes (solvent only): the floor
  Maxwell            OpenFOAM's Maxwell (one transported symmTensor, sigma)
  ST exact           shearThickening, integration exact, advection on,
                     no extra fields written: the default
  ST implicit        integration implicit (backward Euler)
  ST advection off   no transport solve for nn
  ST writeFields all Sigma xi f chi nuP nuStab jammed also written
  ST illPosed off    without the ill-posedness diagnostic (the default runs
                     it at each of the first 10 steps, then every 10)
  ST illPosed every step  illPosedCheck 1: the diagnostic's cost per check,
                     so the cost when it runs every 10 steps is
                     (every step - off)/10 on top of off
  ST regularised     regularisation xiRelaxation, gammaXi 0.005, ell 0
                     (the 8x8 exact update and xi's advection)
  ST regularised ell ... with ell 0.05 (xi's implicit gradient term too)
  ST regularised box3d  ... with ell 1, the setting of cases/box3d
  ST 3D option       regularisation xiRelaxation3D, ell 0.02 (the quadratic xi and the
                     smooth split on top of ST regularised ell): well-posed in this box
                     at gammaDot_r 0.01, where the published default is ill-posed
  ST split plain     split plain: the Lie split without the balancing
                     source (the old advection of nn), so against ST exact
                     the balanced split's own cost
  ST regularised ell split plain   the same for the regularised model (the
                     old transport of nn and xi, advection and gradient term)
  ST nnSolve segregated  nn's transport by OpenFOAM's operations (fvMatrix::solve
                     component by component, fvc::div) instead of the fused ones:
                     the same bits, so against ST exact what the fusion saves
  ST wallGradient quadratic  the second-order wall gradient (its default is
                     linear) in the 2 x 400 wall cells of the 20^3 box

Each variant is run REPEAT times, interleaved, and the median is reported.
Nothing is subtracted: the solver time is pimpleFoam's final ExecutionTime
(CPU seconds, start-up included) and the wall time is the whole process.
The page faults are the run's minor faults (getrusage of the child): kernel
time that callgrind's instruction count does not see (docs/cost.md, seventh
round: per-solve allocations of large fields showed up there).
Writes output/bench_cost.csv and prints a table.

    .venv/bin/python scripts/bench_cost.py [--cells 20 20 20] [--steps 40]
                                           [--repeat 3] [--callgrind STEPS]
                                           [--build OTHER_TREE] [--work DIR]
                                           [--compare OTHER_TREE] [--fixed-work]

--callgrind STEPS runs only the default variant (ST exact; or each of
--variants), once, for STEPS steps under valgrind's callgrind and prints
the instructions it executed:
a figure that, unlike CPU time, does not move with the load of the machine.
"""

import argparse
import csv
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEADER = "FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"

# steady simple-shear microstructure at phi = 0.56, beta = 50 (rate
# independent): the model starts on its steady branch in every cell
NN_STEADY = "(0.447510306058713 -0.287695190505934 0 0.501213408286488 0 0.359283780970227)"

COEFFS_ST = """
        alpha 120; chi0 2.4; beta 50; phi 0.56; PiStar 1;
        xiJ1 0.88; xiJ2 0.78; jamming stop;
        integration {integ}; advection {adv};
        writeFields ({fields});
"""

def st(name, extra="", integ="exact", adv="on", fields=""):
    """A shearThickening variant: the common coefficients plus extra entries."""
    return (name, "shearThickening", "shearThickeningCoeffs {" + COEFFS_ST.format(
        integ=integ, adv=adv, fields=fields) + extra + "}")


REG = " regularisation xiRelaxation; gammaXi 0.005;"

VARIANTS = [
    # name, laminarModel, coeffs dict text
    ("Newtonian", "Stokes", ""),
    ("Maxwell", "Maxwell", "MaxwellCoeffs { nuM 500; lambda 0.01; }"),
    st("ST exact"),
    # its accuracy guard would stop it at this step (strain 0.005, beta 50): timed beyond it
    st("ST implicit", " implicitMaxStrainStep 1; ", integ="implicit"),
    st("ST advection off", adv="off"),
    st("ST writeFields all", fields="Sigma xi f chi nuP nuStab jammed"),
    st("ST illPosed off", " illPosed off; "),
    st("ST illPosed every step", " illPosedCheck 1; "),
    st("ST regularised", REG + " ell 0; "),
    st("ST regularised ell", REG + " ell 0.05; "),
    st("ST regularised box3d", REG + " ell 1; "),
    st("ST 3D option", " regularisation xiRelaxation3D; gammaXi 0.005; ell 0.02; "),
    st("ST split plain", " numerics { split plain; } "),
    st("ST regularised ell split plain", REG + " ell 0.05; numerics { split plain; } "),
    st("ST nnSolve segregated", " numerics { nnSolve segregated; } "),
    st("ST wallGradient quadratic", " wallGradient quadratic; "),
]


BUILD = ROOT      # the tree whose library runs (--build)


def foam_env(tree=None):
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    if not Path(env["WM_PROJECT_DIR"], "etc").is_dir():
        env["WM_PROJECT_DIR"] = "/usr/share/openfoam"
    lib = str((tree or BUILD) / "platforms" / "lib")
    env["LD_LIBRARY_PATH"] = lib + (":" + env["LD_LIBRARY_PATH"]
                                    if env.get("LD_LIBRARY_PATH") else "")
    return env


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


# The linear solvers' settings.  TOLERANCE: every solve to an absolute residual
# of 1e-10, the default.  In this box that chases round-off (U and p are the
# linear shear but for it; the published model's noise grows), so the number
# of iterations, above all p's, follows the round-off of each variant: p took
# 1 440 to 1 670 GAMG cycles in 40 steps, up to 2.5 % of a run's CPU, between
# variants and builds.  FIXED (--fixed-work): each solve does the iterations
# it needs here by the default (p 18 per solve, U at most 34, Ux none, nn and
# sigma 3 per component, xi 10), so that every variant's solvers do the same
# work and a ratio is the model's alone
SOLVERS = {
    "tolerance": """
    p { solver GAMG; smoother GaussSeidel; tolerance 1e-10; relTol 0; }
    pFinal { $p; relTol 0; }
    "(U|nn|sigma|xi)" { solver PBiCGStab; preconditioner DILU; tolerance 1e-10; relTol 0; }
    "(U|nn|sigma|xi)Final" { $U; }
""",
    "fixed": """
    p { solver GAMG; smoother GaussSeidel; tolerance 0; relTol 0; minIter 18; maxIter 18; }
    pFinal { $p; }
    U { solver PBiCGStab; preconditioner DILU; tolerance 1e-10; relTol 0; maxIter 34; }
    UFinal { $U; }
    "(nn|sigma)(Final)?" { solver PBiCGStab; preconditioner DILU; tolerance 0; relTol 0;
                           minIter 3; maxIter 3; }
    "xi(Final)?" { solver PBiCGStab; preconditioner DILU; tolerance 0; relTol 0;
                   minIter 10; maxIter 10; }
""",
}


def make_case(case, model, coeffs, n, steps, dt, rate, write_end, correctors=2,
              solvers="tolerance"):
    nx, ny, nz = n
    if case.exists():
        shutil.rmtree(case)
    sysd, cons, zero = case / "system", case / "constant", case / "0"
    libs = 'libs ("libshearThickeningStress.so");' if model == "shearThickening" else ""
    write(sysd / "controlDict", HEADER.format(cls="dictionary", obj="controlDict") + f"""
application pimpleFoam; {libs}
startFrom startTime; startTime 0; stopAt endTime;
endTime {steps*dt!r}; deltaT {dt!r};
writeControl timeStep; writeInterval {steps if write_end else 10*steps};
writeFormat binary; writePrecision 12; timePrecision 8;
runTimeModifiable false;
""")
    write(sysd / "blockMeshDict", HEADER.format(cls="dictionary", obj="blockMeshDict") + f"""
scale 1;
vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 1) (1 0 1) (1 1 1) (0 1 1));
blocks (hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1));
boundary
(
    bottom {{ type wall; faces ((0 1 5 4)); }}
    top    {{ type wall; faces ((3 7 6 2)); }}
    left   {{ type cyclic; neighbourPatch right; faces ((0 4 7 3)); }}
    right  {{ type cyclic; neighbourPatch left;  faces ((1 2 6 5)); }}
    front  {{ type cyclic; neighbourPatch back;  faces ((0 3 2 1)); }}
    back   {{ type cyclic; neighbourPatch front; faces ((4 5 6 7)); }}
);
""")
    # one set of schemes for all variants (default Gauss linear covers
    # div(phi,U), div(phi,nn), div(phi,sigma), div(Sigma), Maxwell's terms)
    write(sysd / "fvSchemes", HEADER.format(cls="dictionary", obj="fvSchemes") + """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default Gauss linear; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    write(sysd / "fvSolution", HEADER.format(cls="dictionary", obj="fvSolution") + """
solvers
{""" + SOLVERS[solvers] + """}
PIMPLE { nOuterCorrectors 1; nCorrectors """ + str(correctors) + """; nNonOrthogonalCorrectors 0;
         pRefCell 0; pRefValue 0; }
""")
    write(cons / "transportProperties",
          HEADER.format(cls="dictionary", obj="transportProperties")
          + "transportModel Newtonian;\nnu 1;\n")
    write(cons / "turbulenceProperties",
          HEADER.format(cls="dictionary", obj="turbulenceProperties")
          + f"simulationType laminar;\nlaminar\n{{\n    laminarModel {model};\n"
          f"    {coeffs}\n}}\n")

    cyc = "".join(f"    {p} {{ type cyclic; }}\n"
                  for p in ("left", "right", "front", "back"))
    # linear shear profile U_x = y (cells ordered x fastest, then y, z)
    ux = [rate*(j + 0.5)/ny for k in range(nz) for j in range(ny) for i in range(nx)]
    ulist = "\n".join(f"({u!r} 0 0)" for u in ux)
    write(zero / "U", HEADER.format(cls="volVectorField", obj="U") + f"""
dimensions [0 1 -1 0 0 0 0];
internalField nonuniform List<vector> {len(ux)}
(
{ulist}
);
boundaryField
{{
    bottom {{ type noSlip; }}
    top {{ type fixedValue; value uniform ({rate!r} 0 0); }}
{cyc}}}
""")
    write(zero / "p", HEADER.format(cls="volScalarField", obj="p") + f"""
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{{
    "(bottom|top)" {{ type zeroGradient; }}
{cyc}}}
""")
    if model == "shearThickening":
        write(zero / "nn", HEADER.format(cls="volSymmTensorField", obj="nn") + f"""
dimensions [0 0 0 0 0 0 0];
internalField uniform {NN_STEADY};
boundaryField
{{
    "(bottom|top)" {{ type zeroGradient; }}
{cyc}}}
""")
    if model == "Maxwell":
        write(zero / "sigma", HEADER.format(cls="volSymmTensorField", obj="sigma") + f"""
dimensions [0 2 -2 0 0 0 0];
internalField uniform (0 0 0 0 0 0);
boundaryField
{{
    "(bottom|top)" {{ type zeroGradient; }}
{cyc}}}
""")
    env = foam_env()
    with open(case / "log.blockMesh", "w") as log:
        subprocess.run(["blockMesh", "-case", str(case)], stdout=log,
                       stderr=subprocess.STDOUT, check=True, env=env)


def run_case(case, tree=None):
    env = foam_env(tree)
    faults0 = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt
    t0 = time.perf_counter()
    with open(case / "log.pimpleFoam", "w") as log:
        r = subprocess.run(["pimpleFoam", "-case", str(case)], stdout=log,
                           stderr=subprocess.STDOUT, env=env)
    wall = time.perf_counter() - t0
    faults = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt - faults0
    text = (case / "log.pimpleFoam").read_text()
    if r.returncode != 0 or "\nEnd" not in text:
        sys.exit(f"bench_cost: pimpleFoam failed in {case}:\n"
                 + "\n".join(text.splitlines()[-15:]))
    cpu = [float(x) for x in re.findall(r"ExecutionTime = ([0-9.eE+-]+) s", text)]
    steps = len(re.findall(r"^Time = ", text, re.M))
    return wall, cpu[-1], steps, faults


def instructions(case):
    """(instructions, steps) of one pimpleFoam run of case under valgrind's callgrind."""
    out = case / "callgrind.out"
    with open(case / "log.pimpleFoam", "w") as log:
        r = subprocess.run(["valgrind", "--tool=callgrind",
                            f"--callgrind-out-file={out}",
                            "pimpleFoam", "-case", str(case)],
                           stdout=log, stderr=subprocess.STDOUT, env=foam_env())
    text = (case / "log.pimpleFoam").read_text()
    m = re.search(r"Collected : (\d+)", text)
    if r.returncode != 0 or not m:
        sys.exit(f"bench_cost: callgrind run failed in {case}")
    return int(m.group(1)), len(re.findall(r"^Time = ", text, re.M))


def callgrind(args, case, name="ST exact"):
    """Instructions of one pimpleFoam run of case over args.callgrind steps."""
    dt = args.strain_step/args.rate
    ctrl = case / "system" / "controlDict"
    ctrl.write_text(re.sub(r"endTime [^;]*;", f"endTime {args.callgrind*dt!r};",
                           ctrl.read_text(), count=1))
    count, steps = instructions(case)
    if steps != args.callgrind:
        sys.exit(f"bench_cost: callgrind run failed in {case}")
    print(f"{name}, {steps} steps, {args.cells[0]}x{args.cells[1]}x{args.cells[2]}"
          f" cells: {count} instructions (callgrind, start-up included)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, nargs=3, default=[20, 20, 20])
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--rate", type=float, default=0.01,
                    help="wall speed = gammaDot_r (nu = PiStar = 1, gap 1); "
                    "the 3D box jams at gammaDot_r >= 0.1 (see the report)")
    ap.add_argument("--strain-step", type=float, default=0.005,
                    help="strain per time step")
    ap.add_argument("--variants", nargs="+", default=None,
                    help="run only these variants (names as in the table; Maxwell and Newtonian always)")
    ap.add_argument("--correctors", type=int, default=2,
                    help="PISO pressure correctors (cases/box3d needs 4 at gammaDot_r 1)")
    ap.add_argument("-o", "--output", default=str(ROOT / "output" / "bench_cost.csv"))
    ap.add_argument("--callgrind", type=int, metavar="STEPS",
                    help="instruction count of ST exact (or each of --variants) over STEPS steps")
    ap.add_argument("--work", type=Path, default=ROOT / "output" / "bench_cost",
                    help="folder for the cases (one per concurrent run)")
    ap.add_argument("--compare", type=Path, metavar="OTHER_TREE",
                    help="also run each shearThickening variant with OTHER_TREE's "
                    "library, interleaved with this one's (rows marked [other])")
    ap.add_argument("--fixed-work", action="store_true",
                    help="every linear solve a fixed number of iterations (SOLVERS), the "
                    "same in every variant: ratios free of the round-off's say in them")
    ap.add_argument("--build", type=Path, default=ROOT,
                    help="project tree whose platforms/lib to run (another "
                    "checkout's build, to compare two commits with this script)")
    args = ap.parse_args()

    global BUILD
    BUILD = args.build.resolve()
    lib = BUILD / "platforms" / "lib" / "libshearThickeningStress.so"
    if not lib.exists():
        sys.exit("bench_cost: build the library first (./Allwmake)")
    ncell = args.cells[0]*args.cells[1]*args.cells[2]
    work = args.work.resolve()
    cases = {}
    for name, model, coeffs in VARIANTS:
        if args.variants and name not in args.variants + ["Newtonian", "Maxwell"]:
            continue
        case = work / name.replace(" ", "_")
        make_case(case, model, coeffs, args.cells, args.steps,
                  args.strain_step/args.rate, args.rate,
                  write_end="writeFields all" in name, correctors=args.correctors,
                  solvers="fixed" if args.fixed_work else "tolerance")
        cases[name] = case
        if args.compare and model == "shearThickening":
            twin = work / (name.replace(" ", "_") + "_other")
            make_case(twin, model, coeffs, args.cells, args.steps,
                      args.strain_step/args.rate, args.rate,
                      write_end="writeFields all" in name, correctors=args.correctors,
                      solvers="fixed" if args.fixed_work else "tolerance")
            cases[name + " [other]"] = twin
    trees = {name: (args.compare.resolve() if name.endswith("[other]") else None)
             for name in cases}

    if args.callgrind:
        for name in args.variants or ["ST exact"]:
            callgrind(args, cases[name], name)
        return

    samples = {name: [] for name in cases}
    for rep in range(args.repeat):          # interleaved: drift hits all
        for name, case in cases.items():
            for t in case.glob("[0-9]*"):
                if t.name != "0":
                    shutil.rmtree(t)
            samples[name].append(run_case(case, trees[name]))
            print(f"  run {rep + 1}/{args.repeat} {name:20s} "
                  f"cpu {samples[name][-1][1]:.3f} s", file=sys.stderr)

    rows = []
    for name in cases:
        wall = statistics.median(s[0] for s in samples[name])
        cpu = statistics.median(s[1] for s in samples[name])
        steps = samples[name][0][2]
        faults = statistics.median(s[3] for s in samples[name])
        rows.append(dict(variant=name, cells=ncell, steps=steps,
                         solver_cpu_s=cpu, wall_s=wall,
                         us_per_cell_step=1e6*cpu/(ncell*steps), page_faults=int(faults)))
    ref = {r["variant"]: r for r in rows}
    for r in rows:
        r["ratio_vs_Maxwell"] = r["solver_cpu_s"]/ref["Maxwell"]["solver_cpu_s"]
        r["ratio_vs_Newtonian"] = r["solver_cpu_s"]/ref["Newtonian"]["solver_cpu_s"]

    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    print(f"pimpleFoam, {args.cells[0]}x{args.cells[1]}x{args.cells[2]} = "
          f"{ncell} cells, {rows[0]['steps']} steps, gammaDot_r {args.rate}, "
          f"strain/step {args.strain_step}, nCorrectors {args.correctors}, "
          f"median of {args.repeat}")
    print(f"{'variant':28s} {'solver CPU s':>12s} {'wall s':>8s} "
          f"{'us/cell/step':>13s} {'/Maxwell':>9s} {'/Newtonian':>10s} {'page faults':>12s}")
    for r in rows:
        print(f"{r['variant']:28s} {r['solver_cpu_s']:12.3f} {r['wall_s']:8.3f} "
              f"{r['us_per_cell_step']:13.3f} {r['ratio_vs_Maxwell']:9.2f} "
              f"{r['ratio_vs_Newtonian']:10.2f} {r['page_faults']:12d}")
    if "ST exact" in ref:
        st = ref["ST exact"]["ratio_vs_Maxwell"]
        print(f"goal: ST exact <= 1.5x Maxwell per step: {st:.2f}x "
              f"({'met' if st <= 1.5 else 'NOT met'})")
    if "ST illPosed off" in ref and "ST illPosed every step" in ref:
        off, every = ref["ST illPosed off"]["solver_cpu_s"], ref["ST illPosed every step"]["solver_cpu_s"]
        per10 = 1 + (every - off)/10/off
        print(f"ill-posedness diagnostic: every step {every/off:.3f}x, so every 10 steps {per10:.3f}x "
              f"the model without it (goal <= 1.05x: {'met' if per10 <= 1.05 else 'NOT met'})")
    for name in ("ST regularised", "ST regularised ell", "ST regularised box3d"):
        if name in ref and "ST exact" in ref:
            r = ref[name]["solver_cpu_s"]/ref["ST exact"]["solver_cpu_s"]
            print(f"{name}: {r:.3f}x the published model per step, both with the default diagnostic "
                  f"(goal <= 1.15x: {'met' if r <= 1.15 else 'NOT met'})")
    # per round (each round runs every variant once): the ratios of that
    # round, their median over rounds; the model's own cost is its excess
    # over Newtonian, after against before
    if args.compare:
        for name in cases:
            if name.endswith("[other]") or name + " [other]" not in cases:
                continue
            cpu = lambda v, i: samples[v][i][1]
            rounds = range(args.repeat)
            after = statistics.median(cpu(name, i)/cpu("Newtonian", i) for i in rounds)
            before = statistics.median(cpu(name + " [other]", i)/cpu("Newtonian", i) for i in rounds)
            own = statistics.median((cpu(name, i) - cpu("Newtonian", i))
                                    / (cpu(name + " [other]", i) - cpu("Newtonian", i))
                                    for i in rounds)
            print(f"{name}: per-round median {after:.3f}x Newtonian, [other] {before:.3f}x; "
                  f"its own cost (excess over Newtonian) {own:.3f} of [other]'s")
    # issue 28's goals, per build
    for tag in ("", " [other]"):
        for name, goal in (("ST exact", 1.25), ("ST regularised ell", 1.35)):
            if name + tag in ref:
                x = ref[name + tag]["ratio_vs_Newtonian"]
                print(f"goal: {name + tag} <= {goal}x Newtonian: {x:.2f}x "
                      f"({'met' if x <= goal else 'NOT met'})")
    print(f"CSV: {out}")


if __name__ == "__main__":
    main()
