#!/usr/bin/env python3
"""Speed-up of each skip of the shearThickening library against its full path, same case, same run.

  a  homogeneous driver (no momentum solve) vs pimpleFoam on one-cell plane
     Couette: same L, deltaT and number of steps (planar no in both: only the
     momentum solve differs); CPU per step of the time loop
  b  planar 2x2 split of E vs the 3D Jacobi split: model CPU per cell and
     step of the driver on a 2D mesh (model only), and pimpleFoam on 2D
     Couette (whole solver)
  c  writeFields () vs all seven diagnostic fields: pimpleFoam Couette
     writing every 10 steps
  d  steadyOnly yes (one 6x6 solve per segment) vs marching each rate from
     nn = 0 to strain 10 at strain 0.01 per step (one run per rate, as a
     flow curve is made by marching)
  e  friction fixed (fFixed 1) vs the self-consistent Pi solve with
     PiStar = 1e-12 (f = 1 to 1e-12), and alpha 0 vs alpha 1e-20: model CPU
     per cell and step of the driver on a 3D box

Every variant is run REPEAT times, interleaved, and the median is reported;
each pair's answers are compared (max relative difference, column-wise).
Writes output/bench_skips.csv and prints a table.

    .venv/bin/python scripts/bench_skips.py [--repeat 5]
"""
import argparse
import csv
import re
import shutil
import statistics
import sys
import time
from pathlib import Path
import numpy as np

from studies import ROOT

from shearthickening.foamcase import homogeneousCase, couetteCase, run, readCsv, shearL, addCoeff, setEntry

WORK = ROOT / "output" / "bench_skips"
COLS = ["Sigma_xx", "Sigma_xy", "Sigma_yy", "Sigma_zz", "nn_xx", "nn_xy", "nn_yy", "nn_zz", "Pi", "eta_r"]


def timed(cmd, case):
    t0 = time.perf_counter()
    r = run(cmd, case, check=False)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        log = next(case.glob("log.run"), None) or next(case.glob("log.pimpleFoam"))
        sys.exit(f"bench_skips: '{cmd}' failed in {case}:\n" + log.read_text()[-2000:])
    return wall


def pimple(case):
    """Run pimpleFoam; (CPU per step of the loop after the first step, wall of the process)."""
    for t in case.glob("[0-9]*"):
        if t.name != "0":
            shutil.rmtree(t)
    wall = timed("pimpleFoam > log.pimpleFoam 2>&1", case)
    cpu = [float(x) for x in re.findall(r"ExecutionTime = ([0-9.eE+-]+) s", (case / "log.pimpleFoam").read_text())]
    return (cpu[-1] - cpu[0]) / (len(cpu) - 1), wall


def driver(case):
    """Run the driver; (model CPU of its loop, steps or steady states, cells, wall)."""
    wall = timed("shearThickeningHomogeneousFoam > log.run 2>&1", case)
    log = (case / "log.run").read_text()
    m = re.search(r"(?:Steps|Steady states) (\d+), cells (\d+), model CPU ([0-9.eE+-]+) s", log)
    return float(m.group(3)), int(m.group(1)), int(m.group(2)), wall


def relDiff(a, b, cols=COLS):
    return max(float(np.max(np.abs(np.asarray(a[c]) - np.asarray(b[c]))) / max(np.abs(b[c]).max(), 1e-300))
               for c in cols)


def mesh2D(case, n):
    """Driver case on an n x n x 1 mesh with the z faces empty."""
    (case / "system" / "blockMeshDict").write_text("""FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
scale 1;
vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 0.1) (1 0 0.1) (1 1 0.1) (0 1 0.1));
blocks (hex (0 1 2 3 4 5 6 7) (%d %d 1) simpleGrading (1 1 1));
boundary
(
    box { type patch; faces ((0 1 5 4) (2 3 7 6) (0 4 7 3) (1 2 6 5)); }
    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }
);
""" % (n, n))
    for f in ("U", "nn"):
        p = case / "0" / f
        p.write_text(p.read_text().replace("boundaryField {", "boundaryField { frontAndBack { type empty; }"))


def readInternal(path):
    text = path.read_text()
    m = re.search(r"internalField\s+uniform\s+\(([^)]*)\)", text)
    if m:
        return np.array([float(x) for x in m.group(1).split()])
    body = re.search(r"internalField\s+nonuniform\s+List<\w+>\s*\d+\s*\((.*?)\)\s*;", text, re.S).group(1)
    return np.array([float(x) for x in body.replace("(", " ").replace(")", " ").split()])


def latest(case):
    return max((d for d in case.iterdir() if d.is_dir() and re.fullmatch(r"[0-9.e+-]+", d.name)),
               key=lambda d: float(d.name))


def build(args):
    """Cases of every comparison: {name: (full, skip, runner, compare, unit)}."""
    if WORK.exists():
        shutil.rmtree(WORK)
    WORK.mkdir(parents=True)
    benches = {}

    # a: one-cell Couette (pimpleFoam) vs the driver, gr 0.1, strain 0.005 per step
    gr, ds, n = 0.1, 0.005, args.steps_a
    cou = couetteCase(WORK / "a_pimpleFoam", gr, nCells=1, strainPerStep=ds, strain=n * ds)
    addCoeff(cou / "constant" / "turbulenceProperties", "planar no;")
    run("blockMesh > log.blockMesh 2>&1", cou)
    hom = homogeneousCase(WORK / "a_driver", [(n * ds / gr, shearL(gr))], ds / gr, "exact")
    run("blockMesh > log.blockMesh 2>&1", hom)

    def cmp_a():
        nnC = readInternal(latest(cou) / "nn")
        h = readCsv(hom / "postProcessing" / "homogeneous.csv")
        nnH = np.array([h[c][-1] for c in ("nn_xx", "nn_xy", "nn_xz", "nn_yy", "nn_yz", "nn_zz")])
        return float(np.max(np.abs(nnC - nnH)) / np.abs(nnH).max())
    benches["a driver vs pimpleFoam (1-cell Couette)"] = (
        lambda: pimple(cou)[0], lambda: (lambda r: r[0] / r[1])(driver(hom)), cmp_a, "s/step")

    # b: planar split; model only (driver, 2D mesh) and whole pimpleFoam (2D Couette)
    cases = {}
    for mode in ("no", "yes"):
        c = homogeneousCase(WORK / f"b_driver_{mode}", [(args.steps_b * 0.01, shearL(1.0))], 0.01, "exact",
                            steady=True, coeffs={"planar": mode})
        mesh2D(c, args.cells_b)
        run("blockMesh > log.blockMesh 2>&1", c)
        cases[mode] = c

    def per_cell_step(c):
        cpu, steps, cells, _ = driver(c)
        return cpu / (steps * cells)
    benches["b planar split: model (driver 2D)"] = (
        lambda: per_cell_step(cases["no"]), lambda: per_cell_step(cases["yes"]),
        lambda: relDiff(readCsv(cases["yes"] / "postProcessing" / "homogeneous.csv"),
                        readCsv(cases["no"] / "postProcessing" / "homogeneous.csv")), "s/cell/step")
    cc = {}
    for mode in ("no", "yes"):
        c = couetteCase(WORK / f"b_couette_{mode}", 0.1, nCells=args.cells_couette, strainPerStep=0.01,
                        strain=args.steps_couette * 0.01)
        addCoeff(c / "constant" / "turbulenceProperties", f"planar {mode};")
        setEntry(c / "constant" / "turbulenceProperties", "writeFields", "()")
        run("blockMesh > log.blockMesh 2>&1", c)
        cc[mode] = c

    def cmp_nn(x, y):
        a, b = readInternal(latest(x) / "nn"), readInternal(latest(y) / "nn")
        return float(np.max(np.abs(a - b)) / np.abs(b).max())
    benches["b planar split: pimpleFoam 2D Couette"] = (
        lambda: pimple(cc["no"])[0], lambda: pimple(cc["yes"])[0], lambda: cmp_nn(cc["yes"], cc["no"]), "s/step")

    # c: diagnostic fields written every 10 steps or not
    wc = {}
    for name, fields in (("all", "(Sigma xi f chi nuP nuStab jammed)"), ("none", "()")):
        steps = args.steps_couette
        c = couetteCase(WORK / f"c_{name}", 0.1, nCells=args.cells_couette, strainPerStep=0.01,
                        strain=steps * 0.01, writeInterval=10 * 0.01 / 0.1)
        setEntry(c / "constant" / "turbulenceProperties", "writeFields", fields)
        run("blockMesh > log.blockMesh 2>&1", c)
        wc[name] = c
    benches["c writeFields () vs all (write every 10 steps)"] = (
        lambda: pimple(wc["all"])[0], lambda: pimple(wc["none"])[0], lambda: cmp_nn(wc["none"], wc["all"]),
        "s/step")

    # d: steady states: steadyOnly vs a march per rate from nn = 0 to strain 10
    rates = np.logspace(-2, 1, args.rates_d)
    marches = []
    for k, g in enumerate(rates):
        c = homogeneousCase(WORK / f"d_march{k}", [(10.0 / g, shearL(g))], 0.01 / g, "exact")
        shutil.copytree(hom / "constant" / "polyMesh", c / "constant" / "polyMesh")
        marches.append(c)
    so = homogeneousCase(WORK / "d_steadyOnly", [(10.0 / g, shearL(g)) for g in rates], 0.01 / rates[-1], "exact")
    fh = so / "system" / "flowHistory"
    fh.write_text(fh.read_text() + "steadyOnly yes;\n")
    shutil.copytree(hom / "constant" / "polyMesh", so / "constant" / "polyMesh")

    def cmp_d():
        s = readCsv(so / "postProcessing" / "homogeneous.csv")
        ends = [readCsv(c / "postProcessing" / "homogeneous.csv") for c in marches]
        m = {k: np.array([e[k][-1] for e in ends]) for k in s}
        return relDiff(s, m)
    benches["d steadyOnly vs march to strain 10 (per rate)"] = (
        lambda: sum(timed("shearThickeningHomogeneousFoam > log.run 2>&1", c) for c in marches),
        lambda: timed("shearThickeningHomogeneousFoam > log.run 2>&1", so), cmp_d, "s wall")

    # e: fixed friction and alpha = 0, model only (driver, 3D box)
    def ecase(name, coeffs):
        c = homogeneousCase(WORK / f"e_{name}", [(args.steps_e * 0.01, shearL(1.0))], 0.01, "exact",
                            steady=True, nCells=args.cells_e, coeffs=coeffs)
        run("blockMesh > log.blockMesh 2>&1", c)
        return c
    ef = ecase("pressure", {"PiStar": 1e-12})
    ex = ecase("fixed", {"PiStar": 1e-12, "friction": "fixed", "fFixed": 1})
    ea = ecase("alphaTiny", {"alpha": 1e-20})
    e0 = ecase("alphaZero", {"alpha": 0})
    ebf = ecase("bothFull", {"alpha": 1e-20, "PiStar": 1e-12})
    eb = ecase("both", {"alpha": 0, "PiStar": 1e-12, "friction": "fixed", "fFixed": 1})

    def csvOf(c):
        return readCsv(c / "postProcessing" / "homogeneous.csv")
    benches["e friction fixed vs Pi solve (PiStar 1e-12)"] = (
        lambda: per_cell_step(ef), lambda: per_cell_step(ex), lambda: relDiff(csvOf(ex), csvOf(ef)), "s/cell/step")
    benches["e alpha 0 vs alpha 1e-20"] = (
        lambda: per_cell_step(ea), lambda: per_cell_step(e0), lambda: relDiff(csvOf(e0), csvOf(ea)), "s/cell/step")
    benches["e both vs full"] = (
        lambda: per_cell_step(ebf), lambda: per_cell_step(eb), lambda: relDiff(csvOf(eb), csvOf(ebf)), "s/cell/step")
    return benches


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--steps-a", type=int, default=2000)
    ap.add_argument("--steps-b", type=int, default=30)
    ap.add_argument("--cells-b", type=int, default=100, help="2D driver mesh: N x N cells")
    ap.add_argument("--cells-couette", type=int, default=400)
    ap.add_argument("--steps-couette", type=int, default=200)
    ap.add_argument("--rates-d", type=int, default=10)
    ap.add_argument("--steps-e", type=int, default=40)
    ap.add_argument("--cells-e", type=int, default=20, help="3D driver box: N^3 cells")
    ap.add_argument("-o", "--output", default=str(ROOT / "output" / "bench_skips.csv"))
    args = ap.parse_args()
    if not (ROOT / "platforms" / "lib" / "libshearThickeningStress.so").exists():
        sys.exit("bench_skips: build the library first (./Allwmake)")

    t0 = time.perf_counter()
    benches = build(args)
    samples = {k: ([], []) for k in benches}
    for rep in range(args.repeat):          # interleaved: drift hits all
        for name, (full, skip, _, _) in benches.items():
            samples[name][0].append(full())
            samples[name][1].append(skip())
            print(f"  run {rep + 1}/{args.repeat} {name}", file=sys.stderr)
    rows = []
    for name, (_, _, compare, unit) in benches.items():
        f, s = statistics.median(samples[name][0]), statistics.median(samples[name][1])
        rows.append(dict(comparison=name, unit=unit, full=f, skip=s, speedup=f / s, saved_fraction=1 - s / f,
                         max_rel_diff=compare()))
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"median of {args.repeat}, {time.perf_counter() - t0:.0f} s in all")
    print(f"{'comparison':48s} {'unit':>11s} {'full':>10s} {'skip':>10s} {'speed-up':>9s} {'saved':>6s} {'max rel diff':>12s}")
    for r in rows:
        print(f"{r['comparison']:48s} {r['unit']:>11s} {r['full']:10.3e} {r['skip']:10.3e} {r['speedup']:9.2f} "
              f"{100 * r['saved_fraction']:5.1f}% {r['max_rel_diff']:12.1e}")
    print(f"CSV: {out}")


if __name__ == "__main__":
    main()
