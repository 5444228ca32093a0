#!/usr/bin/env python3
"""Mesh convergence of the planar contraction (cases/contraction).

    contraction_study.py [models ...] [--meshes 8 12 18] [--dt 0.05] [--end 200]
                         [--advection "limitedLinear 1"] [--startup 20] [--reuse] [--pictures]
                         [--wall-gradient quadratic] [--grading 4 | --two-sided 0.12 0.5] [--ends uniform]
                         [--wall polyLine 1000]
                         [--along 36] [--inlet developed] [--ell 0.4]
                         [--coeffs stabilisationStencil=compact stabilisation=0.5]

For each model (newtonian: nu 500, about the suspension's apparent viscosity;
regularised: the tutorial, gammaXi 0.005, ell 0.2; published) and each mesh
(n cells across, 9 n^2 cells, refined by 1.5) a copy of the tutorial runs to
t = end at the fixed pressure drop; the outlet flow rate Q of every step is
kept.  Over the last 50 time units: the mean, half the peak-to-peak range
(fluctuation amplitude) and the drift, and the time from which Q stays within
1e-8 of its last value (settled; nan if it never does); the steady value from
Q at t - 40, t - 20, t (Aitken: a monotone approach; where the two changes
differ in sign or do not shrink, "not monotone (see damped)") and from a damped-cosine
fit over the last 70 (planar.dampedLimit: an oscillating approach, as on
graded meshes), with its change from the fit 20 earlier; over the meshes, the
observed order of the mean (and of the fits) and its Richardson value.  --advection replaces the
tutorial's scheme for nn and xi; --startup T runs to T at the tutorial's
deltaT 0.1 (the start-up jams at 0.25) and continues at --dt; --pictures renders each run's last time
(nn ellipses, f, velocity with streamlines from the inlet; the published
model also where its diagnostic finds it ill-posed) to picture_<run>.png.
--wall-gradient sets the model's wallGradient (default: the tutorial's, linear);
--grading the stretch of the y grading (contraction.gradingRatio: wall cell over
axis cell, one mapping on every mesh; default: the tutorial's); --two-sided A W
grades fine at both ends instead, axis and wall cells A and W times the
uniform ones (contraction.twoSided, half the cells on each side: even
meshes only); --ends uniform
fixes uniform inlet and outlet pressures instead of the tutorial's fixedMean
(only their mean fixed; contraction.contractionCase): the tutorial before, no
observed order; --wall KIND SEGMENTS draws the curved wall as blockMesh's
KIND (spline or polyLine) through SEGMENTS + 1 points of the cosine
(contraction.wallEdges; default: the tutorial's); --along M (one for all
meshes or one per mesh) gives each mesh the cells along the flow of M
cells across (3 M, 2 M, 4 M in the three blocks; default its own n), or
per block as UP:CON:DOWN (e.g. 27:36:27); --inlet developed fixes the
inflowing nn to the steady nn of simple shear (the start's) instead of the
tutorial's zero gradient; --ell L sets the regularised model's gradient
length ell (default: the tutorial's, 0.2; the other models have none);
--coeffs KEY=VALUE ... sets further entries of shearThickeningCoeffs (the
library checks their values when the run starts).
Writes output/spatial/contraction/study_<models>_n<meshes>_dt<dt>.csv,
series_....csv, flowrate_....png and prints the README's table.
"""
import argparse
import csv
import math
import time

import numpy as np

from studies.contraction import contraction
from studies.contraction.contraction import (contractionCase, runContraction, continueRun, flowRateSeries, settled,
                                         settledFrom)
from studies.planar import aitken, dampedLimit, fittedOrder, observedOrder
from studies import ROOT

OUT = ROOT / "output" / "spatial" / "contraction"
NU_NEWTONIAN = 500.0
WINDOW = 50.0
AITKEN = 20.0   # spacing of the three values of the steady-state extrapolation
FIT = 70.0   # window of the damped fit (graded meshes approach with periods of 30 to 200 time units)
SETTLED = 1e-8   # relative: well above round-off, far below the mesh differences
RUN_TIMEOUT = 36000   # seconds: fine meshes take over an hour to t = 250 on a shared core (the library default is 1800)


def illPosedCount(log):
    """(cells ill-posed at the last check, first time the diagnostic fired)."""
    counts = [l for l in log.splitlines() if l.startswith("shearThickening: ill-posed in")]
    first = [l for l in log.splitlines() if "Ill-posed: the frozen-state" in l]
    n = counts[-1].split()[3] + "/" + counts[-1].split()[5] if counts else "0"
    t = first[0].split("at time")[1].split(":")[0].strip() if first else "-"
    return n, t


def suffix(advection=None, wallGradient=None, grading=None, ends=None, wall=None, along=None, inlet=None, ell=None,
           coeffs=None, startup=None, twoSided=None):
    """What a run's (or a study's) name adds for each option that differs from the tutorial."""
    parts = [None if advection is None else "".join(c for c in advection if c.isalnum()), wallGradient,
             None if grading is None else f"g{grading:g}", None if twoSided is None else "ts%g-%g" % tuple(twoSided),
             ends, None if wall is None else f"{wall[0]}{wall[1]}",
             None if along is None else "along" + along.replace(":", "-"), None if inlet is None else "inlet" + inlet,
             None if ell is None else f"ell{ell:g}", *(f"{k}{v}" for k, v in (coeffs or {}).items()),
             None if startup is None else f"from{startup:g}"]
    return "".join("_" + x for x in parts if x)


def runOne(model, n, dt, end, reuse=False, advection=None, startup=None, wallGradient=None, grading=None, ends=None,
           wall=None, along=None, inlet=None, ell=None, coeffs=None, twoSided=None):
    ell = ell if model == "regularised" else None   # only the regularised model has a gradient length
    m = [n] * 3 if along is None else [int(a) for a in along.split(":")] * (3 if ":" not in along else 1)
    name = suffix(advection, wallGradient, grading, ends, wall, along, inlet, ell, coeffs, startup, twoSided)
    case = OUT / f"{model}_n{n}_dt{dt:g}{name}"
    if reuse and (case / "log.pimpleFoam").exists():
        t = flowRateSeries(case)[0]
        reached = t[-1] if len(t) else 0.0
        if reached < end - 0.5 * dt:   # rerunning would replace it from rest
            raise SystemExit(f"{case} reached t = {reached:g}, short of --end {end:g}: with --reuse it is not run "
                             "again from rest; give its --end, or move it away to rerun it")
        rc, log, sec = 0, (case / "log.pimpleFoam").read_text(), float("nan")   # finished earlier
    else:
        # the published model also writes where it is ill-posed (its diagnostic)
        extra = {"writeFields": "(xi f wellPosed)"} if model == "published" else {}
        if wallGradient is not None:
            extra["wallGradient"] = wallGradient
        if ell is not None:
            extra["ell"] = float(ell)
        extra.update(coeffs or {})
        t0 = time.perf_counter()
        case = contractionCase(case, n=n, model=model, deltaT=dt if startup is None else 0.1,
                               endTime=end if startup is None else startup, advection=advection,
                               grading=grading if twoSided is None else contraction.twoSided(*twoSided),
                               ends=ends, wall=wall, along=None if along is None else m, inlet=inlet,
                               nu=NU_NEWTONIAN if model == "newtonian" else None, **extra)
        rc, log, sec = runContraction(case, timeout=RUN_TIMEOUT)
        if startup is not None and rc == 0:
            rc, log = continueRun(case, dt, end, timeout=RUN_TIMEOUT)
        sec = time.perf_counter() - t0
    row = dict(model=model, n=n, cells=n * (3 * m[0] + 2 * m[1] + 4 * m[2]), dt=dt, rc=rc, seconds=round(sec, 1))
    if rc != 0:
        lines = [l.strip() for l in log.splitlines() if l.strip()]
        i = next((i for i, l in enumerate(lines) if "FATAL" in l or "jammed" in l.lower() or "diverging" in l.lower()),
                 None)   # OpenFOAM's header line, then its message
        row["failure"] = "exit %d" % rc if i is None else " ".join(lines[i:i + 2])
    t, q = flowRateSeries(case)
    row["tEnd"] = float(t[-1]) if len(t) else 0.0
    if rc == 0:
        row["mean"], row["amplitude"], row["drift"] = settled(t, q, WINDOW)
        row["last"], row["settledFrom"] = float(q[-1]), settledFrom(t, q, SETTLED)
        # fine meshes settle slowly: the limit of their exponential approach, from Q at t - 40, t - 20, t
        # (NaN where the approach is not monotone)
        row["limit"] = aitken(t, q, AITKEN)
        # an oscillating approach: the damped fit over the last FIT, and over the
        # window AITKEN earlier, whose difference says how well either is settled
        if t[-1] - t[0] >= FIT + AITKEN and np.count_nonzero(t >= t[-1] - FIT) >= 8:   # its least (dampedLimit)
            row["damped"], a, row["period"], row["fitRms"] = dampedLimit(t, q, t[-1] - FIT, t[-1])
            row["dampedEarlier"] = dampedLimit(t, q, t[-1] - FIT - AITKEN, t[-1] - AITKEN)[0]
            row["decay"] = math.exp(-AITKEN * a)   # of the distance to the limit per AITKEN time units
    row["illPosed"], row["illPosedFrom"] = illPosedCount(log)
    print(row, flush=True)
    return row, t, q, case


def picture(case, model, n, name):
    """The last written time (of a failed run too); none if only t = 0 is written."""
    from shearthickening.render import renderPlanar
    try:
        renderPlanar(case, OUT / f"picture_{name}.png", title=f"{model}, {n} cells across",
                     seeds=[(-1.45, 0.05 + 0.1 * k) for k in range(10)],
                     extra="wellPosed" if model == "published" else None)
    except KeyError as e:
        print("no picture:", e)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("models", nargs="*", default=["newtonian", "regularised", "published"])
    ap.add_argument("--meshes", nargs="+", type=int, default=[8, 12, 18])
    ap.add_argument("--dt", nargs="+", type=float, default=[0.05], help="one for all meshes or one per mesh")
    ap.add_argument("--end", type=float, default=200.0)
    ap.add_argument("--advection", help="scheme for nn and xi after 'Gauss' (default: the tutorial's)")
    ap.add_argument("--startup", type=float, help="run to this time at deltaT 0.1, then at --dt")
    ap.add_argument("--pictures", action="store_true", help="render each run's last written time")
    ap.add_argument("--reuse", action="store_true", help="read runs already finished to this end time or later (and stop at a shorter one rather than rerun it from rest)")
    ap.add_argument("--wall-gradient", choices=["linear", "quadratic"], help="the model's wallGradient")
    ap.add_argument("--grading", type=float, help="y grading: wall cell over axis cell (contraction.gradingRatio)")
    ap.add_argument("--two-sided", nargs=2, type=float, metavar=("AXIS", "WALL"),
                    help="y grading fine at both ends: axis and wall cells AXIS and WALL times the uniform ones "
                    "(contraction.twoSided; even meshes)")
    ap.add_argument("--ends", choices=["uniform"], help="inlet and outlet pressure uniform (default: the tutorial's fixedMean)")
    ap.add_argument("--wall", nargs=2, metavar=("KIND", "SEGMENTS"),
                    help="curved wall as spline or polyLine through SEGMENTS + 1 points (default: the tutorial's)")
    ap.add_argument("--along", nargs="+", help="cells along the flow as for M cells across, or per block UP:CON:DOWN; "
                    "one, or one per mesh")
    ap.add_argument("--inlet", choices=["developed"], help="inflowing nn fixed to the steady nn of simple shear "
                    "(default: the tutorial's zero gradient)")
    ap.add_argument("--ell", type=float, help="the regularised model's gradient length ell (default: the tutorial's, "
                    "0.2); the other models have none")
    ap.add_argument("--coeffs", nargs="+", default=[], metavar="KEY=VALUE",
                    help="further entries of shearThickeningCoeffs, e.g. stabilisationStencil=compact")
    a = ap.parse_args()
    if not all(len(c.split("=")) == 2 and c.split("=")[0].isalnum() and c.split("=")[1] for c in a.coeffs):
        ap.error(f"--coeffs: entries KEY=VALUE (KEY a shearThickeningCoeffs keyword), not {' '.join(a.coeffs)}")
    coeffs = dict(c.split("=") for c in a.coeffs)
    if a.wall is not None and not (a.wall[0] in ("spline", "polyLine") and a.wall[1].isdigit() and int(a.wall[1]) >= 2):
        ap.error(f"--wall: spline or polyLine and a number of segments >= 2, not {' '.join(a.wall)}")
    if a.two_sided is not None:
        if a.grading is not None:
            ap.error("--grading and --two-sided: one y grading or the other")
        try:   # the range and the meshes, before any run
            [contraction.yGrading(n, contraction.twoSided(*a.two_sided)) for n in a.meshes]
        except ValueError as e:
            ap.error(f"--two-sided: {e}")
    if a.ell is not None and not 0 <= a.ell <= 1e50:   # the library's range (0: no gradient term)
        ap.error(f"--ell: the gradient length must be in 0 <= ell <= 1e50, not {a.ell:g}")
    wall = None if a.wall is None else (a.wall[0], int(a.wall[1]))
    alongs = [None] * len(a.meshes) if a.along is None else a.along * len(a.meshes) if len(a.along) == 1 else a.along
    if len(alongs) != len(a.meshes):
        ap.error("--along: one value, or one per mesh")
    for v in a.along or []:
        if not (len(v.split(":")) in (1, 3) and all(c.isdigit() and int(c) > 0 for c in v.split(":"))):
            ap.error(f"--along: a count M > 0 or UP:CON:DOWN, not {v!r}")
    dts = a.dt * len(a.meshes) if len(a.dt) == 1 else a.dt
    if len(dts) != len(a.meshes):
        ap.error("--dt: one value, or one per mesh")
    OUT.mkdir(parents=True, exist_ok=True)
    rows, series = [], {}
    for model in a.models:
        for n, dt, along in zip(a.meshes, dts, alongs):
            row, t, q, case = runOne(model, n, dt, a.end, a.reuse, a.advection, a.startup, a.wall_gradient,
                                     a.grading, a.ends, wall, along, a.inlet, a.ell, coeffs, a.two_sided)
            rows.append(row)
            if a.pictures and model != "newtonian":
                picture(case, model, n, case.name)
            if len(t):   # a run stopped by bad input has no step
                series[f"{model}_n{n}"] = (t, q)
    keys = sorted({k for r in rows for k in r})
    tag = f"{'_'.join(a.models)}_n{'_'.join(map(str, a.meshes))}_dt{'_'.join(f'{d:g}' for d in set(dts))}"
    tag += suffix(a.advection, a.wall_gradient, a.grading, a.ends, wall, None if a.along is None else "_".join(a.along),
                  a.inlet, a.ell, coeffs, a.startup, a.two_sided)
    with open(OUT / f"study_{tag}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        w.writerows(rows)
    with open(OUT / f"series_{tag}.csv", "w") as f:
        f.write("case,t,Q\n")
        for k, (t, q) in series.items():
            f.writelines(f"{k},{ti!r},{qi!r}\n" for ti, qi in zip(t, q))
    table(rows, a.models, a.meshes)
    if series:
        plot(series, tag)


def table(rows, models, meshes):
    """The README's table: per model the mean Q, its fluctuation and settling on
    every mesh, and the observed order of every three consecutive meshes (of the
    means, and of the damped fits where every run has one)."""
    size = {x["n"]: x["cells"] for x in rows}   # 9 n^2 unless --along
    print(f"\n| model | n = {' | '.join(f'{m} ({size[m]} cells)' for m in meshes)} |")
    print("|---" * (len(meshes) + 1) + "|")
    for model in models:
        rs = [x for x in rows if x["model"] == model]
        qs = [x.get("mean", np.nan) for x in rs]
        fmt = {"mean Q": lambda x: f"{x['mean']:.7e}", "half range / mean": lambda x: f"{x['amplitude'] / x['mean']:.1e}",
               "settled to 1e-8 from t": lambda x: f"{x['settledFrom']:g}",
               f"steady Q (Aitken, t - {2 * AITKEN:g}, t - {AITKEN:g}, t)":
                   lambda x: f"{x['limit']:.7e}" if np.isfinite(x["limit"]) else "not monotone (see damped)",
               f"steady Q (damped fit over t - {FIT:g} .. t)": lambda x: f"{x['damped']:.7e}" if "damped" in x else "-",
               f"its change from the fit over t - {FIT + AITKEN:g} .. t - {AITKEN:g} (relative)":
                   lambda x: f"{x['damped'] / x['dampedEarlier'] - 1:.1e}" if "damped" in x else "-",
               f"fit: decay per {AITKEN:g}, period, rms residual (relative)":
                   lambda x: f"{x['decay']:.2f}, {x['period']:.3g}, {x['fitRms']:.1e}" if "damped" in x else "-",
               "ill-posed cells": lambda x: x["illPosed"]}
        for name, f in fmt.items():
            cells = " | ".join(f(x) if "mean" in x else f"failed at t = {x['tEnd']:g}" for x in rs)
            print(f"| {model}: {name} | {cells} |")
        for k in range(len(rs) - 2):
            p, rich = observedOrder(qs[k:k + 3], n=meshes[k:k + 3])
            print(f"{model}, n = {'/'.join(map(str, meshes[k:k + 3]))}: observed order {p:.2f}, Richardson {rich:.7e}")
        fits = [x.get("damped", np.nan) for x in rs]
        for k in range(len(rs) - 2 if np.all(np.isfinite(fits)) else 0):   # the same on the steady values
            p, rich = observedOrder(fits[k:k + 3], n=meshes[k:k + 3])
            print(f"{model}, n = {'/'.join(map(str, meshes[k:k + 3]))}, damped fits: observed order {p:.2f}, "
                  f"Richardson {rich:.7e}")
        for label, v in (("", qs), (", damped fits", fits)):
            if len(v) > 3 and np.all(np.isfinite(v)):   # the order free, over all the meshes
                (p, Q), (dp, dQ), rms = fittedOrder(meshes, v)
                print(f"{model}{label}, least squares Q + C n^-p over n = {'/'.join(map(str, meshes))}: order "
                      f"{p:.2f} +- {dp:.2f}, Q {Q:.7e} +- {dQ:.1e} (standard errors), rms residual {rms:.1e} "
                      "(relative)")


def plot(series, tag):
    """Per model: Q(t) of every mesh, and |Q - Q(end)| / Q(end) on a log scale
    (how a steady run settles; a wandering one stays up)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    models = sorted({k.split("_")[0] for k in series})
    fig, axs = plt.subplots(len(models), 2, figsize=(11, 3.6 * len(models)), squeeze=False)
    for (ax, ax2), m in zip(axs, models):
        late = [q[t >= 0.3 * t[-1]] for k, (t, q) in series.items() if k.startswith(m + "_")]
        lo, hi = min(x.min() for x in late), max(x.max() for x in late)
        ax.set_ylim(lo - 0.1 * (hi - lo + 1e-3 * hi), hi + 0.1 * (hi - lo + 1e-3 * hi))   # the late part, start-up cut
        for k, (t, q) in series.items():
            if k.startswith(m + "_"):
                ax.plot(t, q, lw=0.8, label=k.split("_")[1])
                ax2.semilogy(t[:-1], np.abs(q[:-1] - q[-1]) / abs(q[-1]), lw=0.8, label=k.split("_")[1])
        ax.set_title(f"{m}: outlet flow rate")
        ax2.set_title(f"{m}: distance to the last value")
        ax.set_ylabel("Q")
        ax2.set_ylabel("|Q - Q(end)| / Q(end)")
        for a in (ax, ax2):
            a.set_xlabel("t")
            a.legend()
    fig.tight_layout()
    fig.savefig(OUT / f"flowrate_{tag}.png", dpi=120)


if __name__ == "__main__":
    main()
