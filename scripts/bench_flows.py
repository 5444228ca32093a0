#!/usr/bin/env python3
"""Cost of the model on flows that run to their end, and its time to a solution.

ratios   the tutorials cases/contraction (2D, regularised model, 1296 cells,
         2000 steps) and cases/box3d (3D, regularised with ell = 1, 8000
         cells, 600 steps), each run as written and again with the same
         mesh, schemes, solvers and steps but laminarModel Stokes (the
         Newtonian floor) and Maxwell (one transported symmTensor, nuM 1,
         lambda 0.02): pimpleFoam's CPU seconds (ExecutionTime), the median
         of --repeat interleaved rounds, as ratios to Newtonian and Maxwell
tts      time to solution on cases/couetteTransient (start-up from rest at
         gammaDot_r 0.1, gap 0.1, 20 cells, to strain 3): the top wall's stress
         of runs at deltaT 1.2 ... 0.0375 (strain 0.12 ... 0.00375 per step)
         against a reference run at deltaT 0.00625 (strain 6.25e-4 per step) at
         the times all runs share (every 1.2, strain 0.12); the error is the
         largest difference there relative to the largest reference stress; the time to solution is the CPU seconds of the
         coarsest step within each --tol.  The published model (the tutorial's
         coefficients) and the regularised one (gammaXi 0.005, ell 0)

contraction  time to solution on cases/contraction as shipped (regularised) and with the
         published model: the CPU seconds until the outlet flow rate stays within --tol of the
         tutorial family's mesh limit

Every run must end ("End" in the log); the script stops otherwise.  CSVs go
to output/bench_flows_*.csv.  --build runs another tree's platforms/ (a
checkout after ./Allwmake, or a copy of its platforms/ folder).

    .venv/bin/python scripts/bench_flows.py ratios [--flows contraction box3d]
                                                   [--repeat 3] [--build TREE]
    .venv/bin/python scripts/bench_flows.py tts [--tol 1e-3 1e-4 ...] [--build TREE]
    .venv/bin/python scripts/bench_flows.py contraction [--tol 1e-2 3e-3] [--build TREE]
"""

import argparse
import csv
import re
import statistics
import subprocess
import sys
from pathlib import Path

import numpy as np

from shearthickening.foamcase import copyCase, readDat, setEntry

ROOT = Path(__file__).resolve().parent.parent
BUILD = ROOT

MAXWELL = "MaxwellCoeffs { nuM 1; lambda 0.02; }"


def foam(cmd, case):
    """cmd in case with this checkout's environment and BUILD's library first."""
    p = BUILD / "platforms"
    full = (f". '{ROOT}/etc/bashrc' && export PATH='{p}/bin':$PATH "
            f"LD_LIBRARY_PATH='{p}/lib':$LD_LIBRARY_PATH && {cmd}")
    r = subprocess.run(["bash", "-c", full], cwd=case, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"bench_flows: '{cmd}' failed in {case}:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")


def cpu_seconds(case):
    text = (case / "log.pimpleFoam").read_text()
    if "\nEnd" not in text:
        sys.exit(f"bench_flows: pimpleFoam did not end in {case}")
    return float(re.findall(r"ExecutionTime = ([0-9.eE+-]+) s", text)[-1])


def set_model(case, model):
    """laminarModel Stokes or Maxwell in place of shearThickening (its coefficients stay, unused)."""
    tp = case / "constant" / "turbulenceProperties"
    text = tp.read_text()
    text = re.sub(r"laminarModel\s+shearThickening;", f"laminarModel {model};", text)
    if model == "Maxwell":
        text = text.replace("shearThickeningCoeffs", MAXWELL + "\n    shearThickeningCoeffs", 1)
        nn = (case / "0" / "nn").read_text()
        sigma = re.sub(r"object\s+nn;", "object sigma;", nn)
        sigma = re.sub(r"dimensions\s+\[[^\]]*\];", "dimensions [0 2 -2 0 0 0 0];", sigma)
        sigma = re.sub(r"uniform\s+\([^)]*\)", "uniform (0 0 0 0 0 0)", sigma)
        (case / "0" / "sigma").write_text(sigma)
        # Maxwell's own terms: Gauss linear, sigma advected as nn is, solved as U is
        sch = case / "system" / "fvSchemes"
        text_s = sch.read_text()
        nnScheme = re.search(r"div\(phi,nn\)\s+([^;]+);", text_s).group(1)
        text_s = re.sub(r"(divSchemes\s*\{\s*)default\s+none;",
                        lambda m: m.group(1) + f"default Gauss linear;\n    div(phi,sigma) {nnScheme};",
                        text_s, count=1)
        sch.write_text(text_s)
        sol = case / "system" / "fvSolution"
        sol.write_text(sol.read_text().replace("(U|nn|xi)", "(U|sigma|nn|xi)"))
    tp.write_text(text)


def prepare(flow, model, work):
    case = copyCase(ROOT / "cases" / flow, work / f"{flow}_{model}")
    if model != "shearThickening":
        set_model(case, model)
    foam("blockMesh > log.blockMesh 2>&1", case)
    if flow == "box3d":
        foam(f"'{ROOT}/.venv/bin/python' -c \"from studies.box3d.box import writePerturbedShear; "
             "writePerturbedShear('.')\" > log.perturb 2>&1", case)
    return case


def ratios(args):
    work = ROOT / "output" / "bench_flows"
    rows = []
    for flow in args.flows:
        models = ["Stokes", "Maxwell", "shearThickening"]
        cases = {m: prepare(flow, m, work) for m in models}
        samples = {m: [] for m in models}
        for rep in range(args.repeat):
            for m in models:       # interleaved: a change of load hits all three
                case = cases[m]
                for t in case.iterdir():
                    if t.is_dir() and re.fullmatch(r"[0-9.eE+-]+", t.name) and t.name != "0":
                        subprocess.run(["rm", "-rf", str(t)])
                foam("pimpleFoam > log.pimpleFoam 2>&1", case)
                samples[m].append(cpu_seconds(case))
                print(f"  {flow} round {rep + 1} {m}: {samples[m][-1]:.2f} s", file=sys.stderr)
        med = {m: statistics.median(s) for m, s in samples.items()}
        for m in models:
            rows.append(dict(flow=flow, model=m, cpu_s=med[m], rounds=args.repeat,
                             vs_Newtonian=med[m]/med["Stokes"], vs_Maxwell=med[m]/med["Maxwell"],
                             samples=" ".join(f"{x:.2f}" for x in samples[m])))
    out = ROOT / "output" / "bench_flows_ratios.csv"
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"build {BUILD}; CPU seconds, median of {args.repeat} interleaved rounds")
    print(f"{'flow':12s} {'model':16s} {'CPU s':>8s} {'/Newtonian':>10s} {'/Maxwell':>9s}  samples")
    for r in rows:
        print(f"{r['flow']:12s} {r['model']:16s} {r['cpu_s']:8.2f} {r['vs_Newtonian']:10.3f} "
              f"{r['vs_Maxwell']:9.3f}  {r['samples']}")
    print(f"CSV: {out}")


def couette(model, dt, work):
    name = f"couette_{model}_{dt!r}"
    case = copyCase(ROOT / "cases" / "couetteTransient", work / name)
    setEntry(case / "system" / "controlDict", "deltaT", repr(dt))
    tp = case / "constant" / "turbulenceProperties"
    text = tp.read_text()
    text = re.sub(r"writeFields\s+\([^)]*\);", "writeFields ();", text)
    if model == "regularised":
        text = text.replace("jamming     stop;",
                            "jamming     stop;\n        regularisation xiRelaxation; gammaXi 0.005; ell 0;")
        # xi is transported as nn is
        sch = case / "system" / "fvSchemes"
        sch.write_text(sch.read_text().replace("div(phi,nn)     Gauss upwind;",
                                               "div(phi,nn)     Gauss upwind;\n    div(phi,xi) Gauss upwind;"))
        sol = case / "system" / "fvSolution"
        sol.write_text(sol.read_text().replace("(U|nn)", "(U|nn|xi)"))
    tp.write_text(text)
    foam("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1", case)
    d = readDat(case / "postProcessing" / "tauTop" / "0" / "surfaceFieldValue.dat")
    return d[:, 0], np.abs(d[:, 1]), cpu_seconds(case)


def tts(args):
    work = ROOT / "output" / "bench_flows_tts"
    dts = [1.2, 0.6, 0.3, 0.15, 0.075, 0.0375]
    ref_dt = 0.00625
    common = 1.2*np.arange(1, 26)       # every run has a step at these times
    rows = []

    def at(t, s, times):
        idx = np.searchsorted(t, times - 1e-9)
        if not np.allclose(t[idx], times, rtol=1e-9, atol=1e-12):
            sys.exit("bench_flows: a run has no step at a comparison time")
        return s[idx]

    for model in ("published", "regularised"):
        tr, sr, cr = couette(model, ref_dt, work)
        scale = sr.max()
        ref = at(tr, sr, common)
        for dt in dts:
            t, s, c = couette(model, dt, work)
            err = np.abs(at(t, s, common) - ref).max()/scale
            rows.append(dict(model=model, deltaT=dt, strain_per_step=0.1*dt, steps=len(t),
                             error=err, cpu_s=c))
            print(f"  {model} deltaT {dt}: error {err:.2e}, {c:.2f} s", file=sys.stderr)
        rows.append(dict(model=model, deltaT=ref_dt, strain_per_step=0.1*ref_dt,
                         steps=len(tr), error=0.0, cpu_s=cr))
        rows[-1]["reference"] = True
    out = ROOT / "output" / "bench_flows_tts.csv"
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["model", "deltaT", "strain_per_step", "steps", "error",
                                          "cpu_s", "reference"])
        w.writeheader()
        w.writerows(rows)
    print(f"build {BUILD}; couetteTransient to strain 3, error of the top wall's stress "
          f"against deltaT {ref_dt} (relative to its largest value)")
    print(f"{'model':12s} {'deltaT':>8s} {'steps':>6s} {'error':>10s} {'CPU s':>7s}")
    for r in rows:
        tag = "  (reference)" if r.get("reference") else ""
        print(f"{r['model']:12s} {r['deltaT']:8g} {r['steps']:6d} {r['error']:10.2e} "
              f"{r['cpu_s']:7.2f}{tag}")
    for tol in args.tol:
        for model in ("published", "regularised"):
            ok = [r for r in rows
                  if r["model"] == model and not r.get("reference") and r["error"] <= tol]
            if ok:
                r = max(ok, key=lambda r: r["deltaT"])
                print(f"time to solution ({model}, error <= {tol:g}): {r['cpu_s']:.2f} CPU s "
                      f"at deltaT {r['deltaT']:g} ({r['steps']} steps)")
            else:
                print(f"time to solution ({model}, error <= {tol:g}): no step within it")
    print(f"CSV: {out}")


# The tutorial family's flow rate (zero-gradient inlet, uniform meshes): Richardson from 12/18/24
# cells, docs/contraction.md; meshes from 12 to 36 cells lie within 2e-3 of it
CONTRACTION_Q = 4.2472771e-3


def contraction(args):
    """cases/contraction as shipped (regularised) and with the published model: CPU seconds
    until the outlet flow rate stays within each --tol of CONTRACTION_Q."""
    work = ROOT / "output" / "bench_flows_contraction"
    print(f"build {BUILD}; cases/contraction (12 cells across, deltaT 0.1 to t 200): CPU seconds "
          f"until Q stays within tol of {CONTRACTION_Q} (the tutorial family's mesh limit)")
    for model in ("regularised", "published"):
        case = copyCase(ROOT / "cases" / "contraction", work / model)
        if model == "published":
            tp = case / "constant" / "turbulenceProperties"
            tp.write_text(re.sub(r"regularisation\s+xiRelaxation;", "regularisation none;", tp.read_text()))
            for k in ("gammaXi", "ell"):
                tp.write_text(re.sub(rf"\n\s*{k}\s+[^;]*;", "", tp.read_text()))
        foam("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1", case)
        log = (case / "log.pimpleFoam").read_text()
        steps = re.findall(r"\nTime = ([0-9.eE+-]+)\n", log)
        cpu = [float(x) for x in re.findall(r"ExecutionTime = ([0-9.eE+-]+) s", log)]
        times = np.array([float(t) for t in steps[:len(cpu)]])
        d = readDat(case / "postProcessing" / "flowRate" / "0" / "surfaceFieldValue.dat")
        t, Q = d[:, 0], np.abs(d[:, 1])
        for tol in args.tol:
            off = np.nonzero(np.abs(Q / CONTRACTION_Q - 1) > tol)[0]
            if len(off) and off[-1] == len(Q) - 1:
                print(f"  {model}: Q {Q[-1]:.7e} at t {t[-1]:g}, not within {tol:g}")
                continue
            t1 = t[off[-1] + 1] if len(off) else t[0]
            c1 = cpu[int(np.searchsorted(times, t1 - 1e-9))]
            print(f"  {model}: within {tol:g} from t {t1:g}, {c1:.1f} CPU s (whole run {cpu[-1]:.1f} s, "
                  f"final Q {Q[-1]:.7e})")


def main():
    global BUILD
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    a = sub.add_parser("ratios")
    a.add_argument("--flows", nargs="+", default=["contraction", "box3d"],
                   choices=["contraction", "box3d"])
    a.add_argument("--repeat", type=int, default=3)
    b = sub.add_parser("tts")
    b.add_argument("--tol", type=float, nargs="+", default=[1e-3, 1e-4, 1e-5, 1e-6])
    c = sub.add_parser("contraction")
    c.add_argument("--tol", type=float, nargs="+", default=[1e-2, 3e-3])
    for p in (a, b, c):
        p.add_argument("--build", type=Path, default=ROOT)
    args = ap.parse_args()
    BUILD = args.build.resolve()
    if not (BUILD / "platforms" / "lib" / "libshearThickeningStress.so").exists():
        sys.exit(f"bench_flows: no platforms/lib/libshearThickeningStress.so in {BUILD}")
    {"ratios": ratios, "tts": tts, "contraction": contraction}[args.what](args)


if __name__ == "__main__":
    main()
