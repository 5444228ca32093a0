#!/usr/bin/env python3
"""Pipe flow (cases/pipe) against the inversion of the flow curve.

    pipe_check.py [study]      G = 5..30 on 10..80 radial cells, flow-rate
                               error and its order, |U_r|, xi on the axis
    pipe_check.py transient    start-up and reversal: library and the 1D
                               reference (shearthickening.radial) on 3 meshes

A copy of the tutorial gets its radial cell count, body force G, time step
and end time set in its dictionaries (pipeCase), runs, and is compared with
u(r) = int_r^R gammaDot(G s/2) ds (pipeSteady).
"""
import re
import shutil
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import foamio  # noqa: E402
from shearthickening.foamcase import ROOT, run, setEntry  # noqa: E402
from shearthickening import spatial as ref  # noqa: E402
from shearthickening.radial import pipeTransient  # noqa: E402

PIPE = ROOT / "cases" / "pipe"


def pipeCase(dest, G=10.0, n=20, deltaT=1.6e-4, t1=0.04, t2=None, np_=1, **coeffs):
    """Copy cases/pipe to dest: n radial cells, body force G up to t1, then -G up to t2
    (t2 None: no reversal, the run ends at t1); coeffs go to shearThickeningCoeffs."""
    dest = Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(PIPE, dest, ignore=shutil.ignore_patterns(
        "log.*", "postProcessing", "processor*", "[1-9]*", "0", "0.[0-9]*", "polyMesh"))
    bm = dest / "system" / "blockMeshDict"
    bm.write_text(re.sub(r"\(\d+ 1 1\) simpleGrading", f"({int(n)} 1 1) simpleGrading", bm.read_text()))
    fo = dest / "constant" / "fvOptions"
    text = fo.read_text()
    text = text.replace("((0 0 10) 0)", f"((0 0 {float(G)!r}) 0)").replace("((0 0 -10) 0)", f"((0 0 {-float(G)!r}) 0)")
    # the switch half a step after t1, as in the tutorial
    ts = t1 + 0.5 * deltaT if t2 is not None else 1e30
    text = re.sub(r"duration        0.04008;", f"duration        {ts!r};", text)
    text = re.sub(r"timeStart       0.04008;", f"timeStart       {ts!r};", text)
    fo.write_text(text)
    cd = dest / "system" / "controlDict"
    setEntry(cd, "deltaT", repr(float(deltaT)))
    setEntry(cd, "endTime", repr(float(t2 if t2 is not None else t1)))
    setEntry(cd, "writeInterval", repr(float(t1)))
    tp = dest / "constant" / "turbulenceProperties"
    for k, v in coeffs.items():
        setEntry(tp, k, v)
    if np_ > 1:  # split along r
        (dest / "system" / "decomposeParDict").write_text(
            "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
            f"numberOfSubdomains {np_};\nmethod simple;\ncoeffs {{ n ({np_} 1 1); }}\n")
    return dest


def runPipe(case, np_=1, check=True):
    """Allrun (serial) or the same steps on np_ ranks; returns (returncode, log text, seconds)."""
    t0 = time.perf_counter()
    if np_ > 1:
        cmd = ("./Allclean && cp -r 0.orig 0 && blockMesh > log.blockMesh 2>&1 && "
               "decomposePar > log.decomposePar 2>&1 && "
               f"mpirun --allow-run-as-root --oversubscribe -np {np_} pimpleFoam -parallel > log.pimpleFoam 2>&1 && "
               "reconstructPar > log.reconstructPar 2>&1")
    else:
        cmd = "./Allrun"
    r = run(cmd, case, check=False)
    log = (Path(case) / "log.pimpleFoam").read_text() if (Path(case) / "log.pimpleFoam").exists() else ""
    if check and r.returncode != 0:
        raise RuntimeError(f"pipe run failed in {case}:\n{r.stdout[-2000:]}{log[-2000:]}")
    return r.returncode, log, time.perf_counter() - t0


def compare(case, G, R=1.0):
    """Flow-rate and profile errors of the last time against the inversion."""
    t = foamio.latestTime(case)
    U = foamio.readField(Path(case) / t / "U")
    mean = foamio.readSeries(case, "meanU", "volFieldValue.dat")
    sol = ref.pipeSteady(ref.params(), G, R)
    Ubar = mean[-1, 3]
    n = U.shape[0]
    # cell centroids of the wedge: prism on the axis at 2/3 dr, others at the
    # area centroid of the annular sector, (2/3)(r2^3 - r1^3)/(r2^2 - r1^2)
    e = np.linspace(0, R, n + 1)
    rc = 2 / 3 * (e[1:] ** 3 - e[:-1] ** 3) / (e[1:] ** 2 - e[:-1] ** 2)
    uref = ref.interpProfile(rc, sol["r"], sol["u"])
    xi = foamio.readField(Path(case) / t / "xi") if (Path(case) / t / "xi").exists() else None
    return {"Ubar": Ubar, "UbarRef": sol["Ubar"], "errQ": abs(Ubar / sol["Ubar"] - 1),
            "errU": float(np.max(np.abs(U[:, 2] - uref)) / sol["u"][0]),
            "Ur": float(np.max(np.abs(U[:, 0])) / sol["Ubar"]),
            "drift": abs(mean[-1, 3] - mean[-2, 3]) / abs(mean[-1, 3]),
            "xiAxis": None if xi is None else float(xi[0]), "time": float(t), "mean": mean}


def study(out=ROOT / "output" / "spatial" / "pipe"):
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for G in (5.0, 10.0, 15.0, 20.0, 25.0, 30.0):
        for n in (10, 20, 40, 80):
            case = pipeCase(out / f"G{G:g}_n{n}", G=G, n=n)
            rc, log, sec = runPipe(case, check=False)
            if rc != 0:
                msg = [l for l in log.splitlines() if "jammed" in l or "FATAL" in l]
                print(f"G {G:4g} n {n:3d}: FAILED {msg[:2]}", flush=True)
                rows.append((G, n, np.nan, np.nan, np.nan, np.nan))
                continue
            c = compare(case, G)
            print(f"G {G:4g} n {n:3d}: errQ {c['errQ']:.2e}  profile {c['errU']:.2e}  |U_r|/Ubar {c['Ur']:.1e}"
                  f"  xi(axis) {c['xiAxis']:.4f}  drift {c['drift']:.1e}  {sec:.1f} s", flush=True)
            rows.append((G, n, c["errQ"], c["errU"], c["Ur"], c["xiAxis"]))
    rows = np.array(rows)
    for G in np.unique(rows[:, 0]):
        e = rows[rows[:, 0] == G, 2]
        print(f"G {G:g}: observed orders " + " ".join(f"{np.log2(a / b):.2f}" for a, b in zip(e[:-1], e[1:])))
    np.savetxt(out / "pipe_study.csv", rows, delimiter=",", header="G,n,errQ,errU,Ur_over_Ubar,xiAxis",
               comments="")


if __name__ == "__main__":
    {"study": study, "transient": transientStudy}[sys.argv[1] if len(sys.argv) > 1 else "study"]()


def transient(out, G=10.0, n=10, deltaT=4e-5, t1=0.01, t2=0.014, nRef=20, times=None):
    """Start-up to t1 and reversal of G to t2: OpenFOAM's mean velocity against the 1D reference.

    Returns the times, both mean velocities, the steady inversion's Ubar and the
    largest differences over the start-up (t <= t1) and the reversal, both
    scaled by the steady Ubar."""
    case = pipeCase(Path(out), G=G, n=n, deltaT=deltaT, t1=t1, t2=t2)
    runPipe(case)
    m = foamio.readSeries(case, "meanU", "volFieldValue.dat")
    p = ref.params()
    if times is None:  # on the OpenFOAM steps (no interpolation of either answer)
        k = max(1, int(round(2.5e-4 / deltaT)))
        times = m[k - 1::k, 0]
    ts = np.asarray(times)
    r = pipeTransient(p, [(t1, G), (t2, -G)], ts, n=nRef, rtol=1e-6, atol=1e-12)
    Uf = np.interp(ts, m[:, 0], m[:, 3])
    Us = ref.pipeSteady(p, G)["Ubar"]
    d = np.abs(Uf - r["Ubar"]) / Us
    up = ts <= t1 + 1e-12
    return {"t": ts, "Ufoam": Uf, "Uref": r["Ubar"], "Us": Us, "errStartup": float(d[up].max()),
            "errReversal": float(d[~up].max()) if (~up).any() else np.nan}


def transientStudy(out=ROOT / "output" / "spatial" / "pipeTransient", G=10.0):
    """Mean velocity / steady Ubar at a few times of the start-up (t1 = 0.01) and reversal
    (to 0.014): the 1D reference on 20, 40, 80 cells, the library on 10, 20, 40 cells at dt 4e-5, 1e-5."""
    p = ref.params()
    ts = np.array([0.002, 0.005, 0.01, 0.011, 0.012, 0.014])
    Us = ref.pipeSteady(p, G)["Ubar"]
    print("t      " + " ".join(f"{t:9.3f}" for t in ts))
    for n in (20, 40, 80):
        r = pipeTransient(p, [(0.01, G), (0.014, -G)], ts, n=n, rtol=1e-7, atol=1e-13)
        print(f"1D {n:3d}   " + " ".join(f"{u / Us:+.5f}" for u in r["Ubar"]), flush=True)
    for n in (10, 20, 40):
        for dt in (4e-5, 1e-5):
            c = pipeCase(Path(out) / f"n{n}_dt{dt:g}", G=G, n=n, deltaT=dt, t1=0.01, t2=0.014)
            runPipe(c)
            m = foamio.readSeries(c, "meanU", "volFieldValue.dat")
            print(f"FOAM {n:3d} dt {dt:g} " + " ".join(f"{u / Us:+.5f}" for u in np.interp(ts, m[:, 0], m[:, 3])),
                  flush=True)
