"""The lid-driven cavity (cases/cavityRegularised, cases/cavity): mesh convergence
of the regularised model's lid force, its time-step dependence, 2 ranks
against serial, and the published model on the same meshes.

    .venv/bin/python scripts/spatial/cavity_convergence.py [mesh] [table] [dt] [parallel] [published] [render]
                                                           [--n 20 40 80] [--end 40] [--reuse]

mesh       the tutorial at fixed ell on n x n cells (default 20, 40, 80) to t = end
           (a finished run is kept, so a mesh can be run to another end on its own)
pu         pressure-velocity settings on 40 x 40 (PISO with 4 to 80 correctors, the
           tutorial's PIMPLE): the Newtonian twin (nu = 450) to t = 10 and the
           regularised tutorial to t = 24 (when its lid force collapses); `twin`: the twin only
table      the lid force Fx at t = 10 and 40 on the meshes that reached them, the
           observed order and Richardson value, the drift over the last 5 time
           units and an Aitken estimate of the steady value; the series as a PNG
dt         20 x 20 at deltaT 0.2, 0.1, 0.05: the lid force at t = 40 (--reuse: finished runs kept)
parallel   20 x 20 on 2 MPI ranks against serial to t = 10 (largest difference in Fx over time)
published  the published model (cases/cavity with the regularised lid and the
           tutorial's pressure-velocity settings, and as shipped) on the same meshes to t = 10:
           when the ill-posedness diagnostic fires, when |U| passes 10 lid speeds,
           how the run ends
render     pictures of the finest regularised run and of the published one (pyvista)
Output: output/spatial/cavity/ (CSV, PNG, a markdown table per study).
"""
import json
import shutil
import sys
from pathlib import Path

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from shearthickening import planar  # noqa: E402
from shearthickening.foamcase import ROOT, CASES, setEntries  # noqa: E402

OUT = ROOT / "output" / "spatial" / "cavity"
LID = 0.1


def runReg(name, reuse=False, **kw):
    """The tutorial with entries kw in runs/<name>; reuse: keep a run already there."""
    case = OUT / "runs" / name
    if reuse and planar.finished(case, kw.get("endTime", 40.0)):
        return case, 0, float("nan"), *planar.force(case)[:1], planar.force(case)[1][:, 0]
    case = planar.copy("cavityRegularised", case, **kw)
    rc, wall = planar.run(case, np_=kw.get("np_", 1))
    t, F = planar.force(case)
    return case, rc, wall, t, F[:, 0]


def md(name, lines):
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{name}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines), flush=True)


def mesh(ns, end):
    """Run the tutorial on each mesh to t = end (skipped where a finished run is there)."""
    for n in ns:
        case = OUT / "runs" / f"mesh{n}"
        if planar.finished(case, end):
            continue
        if planar.finished(case, 1e-9):    # a shorter run of this mesh: continue it
            planar.resume(case, end)
        else:
            runReg(f"mesh{n}", n=n, endTime=end)


def table(ns, times=(10.0, 40.0)):
    """Lid force at the given times on every mesh that reached them, with the observed order."""
    runs = {n: planar.force(OUT / "runs" / f"mesh{n}") for n in ns}
    lines = ["| cells | " + " | ".join(f"Fx at t = {T:g}" for T in times) + " | drift over the last 5 | "
             "steady estimate (Aitken) | pimpleFoam [s per step] |", "|---" * (len(times) + 4) + "|"]
    at = {T: [] for T in times}
    for n, (t, F) in runs.items():
        fx = F[:, 0]
        cols = []
        for T in times:
            i = np.flatnonzero(np.isclose(t, T))
            cols.append(f"{fx[i[0]]:.6g}" if i.size else "")
            if i.size:
                at[T].append(fx[i[0]])
        _, drift = planar.steady(t, fx, 5.0)
        sec = planar.secondsPerStep(OUT / "runs" / f"mesh{n}")
        lines.append(f"| {n} x {n} | " + " | ".join(cols) + f" | {drift:.1e} at t = {t[-1]:g} | "
                     f"{planar.aitken(t, fx, 5.0):.5g} | {sec:.2g} |")
    for T, q in at.items():
        if len(q) >= 3:
            p, rich = planar.observedOrder(q)
            lines.append(f"\nt = {T:g}: " + (f"observed order {p:.2f}, Richardson value {rich:.6g}; errors "
                                             + ", ".join(f"{abs(x - rich) / abs(rich):.2e}" for x in q)
                                             if p else "the differences do not shrink monotonically"))
    md("mesh", lines)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for n, (t, F) in runs.items():
        ax.plot(t, F[:, 0], label=f"{n} x {n}")
    ax.set(xlabel="t", ylabel="lid force Fx (kinematic)", title="regularised cavity, gammaXi 0.05, ell 0.05")
    ax.legend()
    fig.tight_layout()
    fig.savefig(OUT / "lid_force.png", dpi=120)


def dt():
    rows = []
    for d in (0.2, 0.1, 0.05):
        case, rc, wall, t, fx = runReg(f"dt{d:g}", reuse="--reuse" in sys.argv, n=20, deltaT=d,
                                       writeInterval=round(10 / d))
        rows.append((d, fx[-1], planar.steady(t, fx, 5.0)[1], wall))
    lines = ["| deltaT | lid force Fx at t = 40 | drift over t = 35..40 | pimpleFoam [s] |", "|---|---|---|---|"]
    lines += [f"| {d:g} | {q:.6g} | {dr:.1e} | {w:.0f} |" for d, q, dr, w in rows]
    p, rich = planar.observedOrder([r[1] for r in rows])
    lines.append(f"\norder in deltaT {p:.2f}, extrapolated {rich:.6g}" if p else "\nno order in deltaT")
    md("dt", lines)


def parallel():
    _, rc1, w1, t1, f1 = runReg("serial", n=20, endTime=10)
    _, rc2, w2, t2, f2 = runReg("np2", n=20, endTime=10, np_=2)
    d = float(np.max(np.abs(f1 - f2)) / np.max(np.abs(f1)))
    md("parallel", [f"20 x 20, 2 ranks against serial: largest relative difference in Fx over {len(t1)} steps "
                    f"{d:.1e} (serial {w1:.0f} s, 2 ranks {w2:.0f} s)"])


def published(ns):
    """cases/cavity with the tutorial's lid and p-U settings (so only the model differs), and as shipped."""
    lines = ["| cells | setup | ill-posed warning at t (cells) | most cells flagged (smallest Q) | "
             "abs(U) > 10 lid at t | end | Fx at the end |", "|---|---|---|---|---|---|---|"]
    for n in ns:
        for setup in ("regularised lid, PIMPLE", "as shipped (uniform lid, PISO 4)"):
            tag = f"pub{n}" + ("" if setup.startswith("reg") else "shipped")
            case = planar.copy("cavity", OUT / "runs" / tag, n=n, endTime=10)
            if setup.startswith("reg"):
                for src, f in (("0.orig/U", "0/U"), ("system/fvSolution", "system/fvSolution")):
                    shutil.copy(CASES / "cavityRegularised" / src, case / f)
            if not planar.finished(case, 1e-9):   # kept from an earlier call
                planar.run(case)
            d = planar.diagnostic(case, LID)
            fatal = d["fatal"] and (d["fatal"].split(":")[0] + ", t = " + d["fatal"].rsplit("at time", 1)[-1].strip()
                                    if "at time" in d["fatal"] else d["fatal"])
            end = fatal or f"ran to t = {d['lastTime']:g}, max abs(U) {d['UmaxEnd']:.3g}"
            fx = planar.force(case)[1][-1, 0]
            most = d["illPosedMost"]
            most = f"{most[0]} of {most[1]} ({most[2]:.3g})" if most else ""
            lines.append(f"| {n} x {n} | {setup} | {d['illPosedAt']} ({d['illPosedCells']}) | {most} | "
                         f"{d['blowUpAt']} | {end[:80]} | {fx:.5g} |")
    md("published", lines)


PISO = lambda k: {"PIMPLE/nOuterCorrectors": 1, "PIMPLE/nCorrectors": k, "PIMPLE/consistent": "no",  # noqa: E731
                  "relaxationFactors/equations/U": 1, "relaxationFactors/equations/UFinal": 1}


def collapse(t, fx, after=5.0):
    """First time after `after` at which |Fx| falls below half its largest value so far."""
    run = np.maximum.accumulate(np.abs(fx))
    k = np.flatnonzero((t > after) & (np.abs(fx) < 0.5 * run))
    return float(t[k[0]]) if k.size else None


def pu(regularised=True):
    """Pressure-velocity settings on 40 x 40: the Newtonian twin (nu = 450, the thickened
    apparent viscosity; uniform lid, t = 10) and the regularised tutorial (t = 24)."""
    lines = ["| case | coupling | Fx at the end | largest change over the last 5 steps | collapse at t | "
             "pimpleFoam [s per step] |", "|---|---|---|---|---|---|"]
    twin = {"constant/transportProperties": {"nu": 450.0},
            "constant/turbulenceProperties": {"laminar/laminarModel": "Stokes"}}
    setups = [("PISO, nCorrectors 4", PISO(4)), ("PISO, 15", PISO(15)), ("PISO, 30", PISO(30)),
              ("PISO, 80", PISO(80)), ("PIMPLE, SIMPLEC to 1e-6 (tutorial)", {})]
    for kind in ("Newtonian twin", "regularised") if regularised else ("Newtonian twin",):
        for name, e in setups:
            if kind == "Newtonian twin":
                if "80" in name:
                    continue
                case = planar.copy("cavity", OUT / "runs" / f"twin{len(lines)}", n=40, endTime=10)
                shutil.copy(CASES / "cavityRegularised" / "system" / "fvSolution", case / "system" / "fvSolution")
                e = {**e, **twin}
            else:
                if "15" in name:
                    continue
                case = planar.copy("cavityRegularised", OUT / "runs" / f"pu{len(lines)}", n=40, endTime=24)
            files = {k: v for k, v in e.items() if isinstance(v, dict)}          # the twin's files
            files["system/fvSolution"] = {k: v for k, v in e.items() if not isinstance(v, dict)}
            for f, fe in files.items():
                if fe:
                    setEntries(case / f, fe)
            rc, _ = planar.run(case)
            t, F = planar.force(case)
            fx = F[:, 0]
            osc = float(np.max(np.abs(np.diff(fx[-6:]))) / abs(fx[-1]))
            c = collapse(t, fx) if kind == "regularised" else None
            lines.append(f"| {kind} | {name} | {fx[-1]:.6g}{'' if rc == 0 else ' (failed)'} | {osc:.1e} | {c} | "
                         f"{planar.secondsPerStep(case):.2g} |")
    md("pu", lines)


def render(ns):
    from shearthickening.render import renderPlanar
    done = [n for n in ns if planar.finished(OUT / "runs" / f"mesh{n}", 40.0)] or ns
    n = done[-1]   # the finest mesh run to t = 40
    renderPlanar(OUT / "runs" / f"mesh{n}", OUT / "cavity_regularised.png", title=f"regularised, {n} x {n}")
    pub = OUT / "runs" / f"pub{ns[0]}"
    if (pub / "log.pimpleFoam").exists():
        renderPlanar(pub, OUT / "cavity_published.png", title=f"published, {ns[0]} x {ns[0]}", logU=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    opt = {k: [] for k in ("--n", "--end")}
    key, todo = None, []
    for a in args:
        if a in opt:
            key = a
        elif a.startswith("--"):   # a flag (--reuse)
            key = None
        elif key:
            opt[key].append(float(a))
        else:
            todo.append(a)
    ns = [int(x) for x in opt["--n"]] or [20, 40, 80]
    end = opt["--end"][0] if opt["--end"] else 40.0
    for job in todo or ["pu", "mesh", "table", "dt", "parallel", "published", "render"]:
        {"pu": pu, "twin": lambda: pu(False), "mesh": lambda: mesh(ns, end), "table": lambda: table(ns), "dt": dt,
         "parallel": parallel,
         "published": lambda: published(ns), "render": lambda: render(ns)}[job]()
