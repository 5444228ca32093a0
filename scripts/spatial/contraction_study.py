#!/usr/bin/env python3
"""Mesh convergence of the planar contraction (cases/contraction).

    contraction_study.py [models ...] [--meshes 8 12 18] [--dt 0.05] [--end 200]
                         [--advection "limitedLinear 1"] [--reuse]

For each model (newtonian: nu 500, about the suspension's apparent viscosity;
regularised: the tutorial, gammaXi 0.005, ell 0.2; published) and each mesh
(n cells across, 9 n^2 cells, refined by 1.5) a copy of the tutorial runs to
t = end at the fixed pressure drop; the outlet flow rate Q of every step is
kept.  Over the last 50 time units: the mean, half the peak-to-peak range
(fluctuation amplitude) and the drift, and the time from which Q stays within
1e-8 of its last value (settled; nan if it never does); over the meshes, the
observed order of the mean and its Richardson value.  --advection replaces the
tutorial's scheme for nn and xi.  Writes output/spatial/contraction/
study_<models>_n<meshes>_dt<dt>.csv, series_....csv, flowrate_....png and prints
the README's table.
"""
import argparse
import csv

import numpy as np

from shearthickening.contraction import (contractionCase, runContraction, flowRate, settled, settledFrom,
                                         observedOrder)
from shearthickening.foamcase import ROOT

OUT = ROOT / "output" / "spatial" / "contraction"
NU_NEWTONIAN = 500.0
WINDOW = 50.0
SETTLED = 1e-8   # relative: well above round-off, far below the mesh differences


def illPosedCount(log):
    """(cells ill-posed at the last check, first time the diagnostic fired)."""
    counts = [l for l in log.splitlines() if l.startswith("shearThickening: ill-posed in")]
    first = [l for l in log.splitlines() if "Ill-posed: the frozen-state" in l]
    n = counts[-1].split()[3] + "/" + counts[-1].split()[5] if counts else "0"
    t = first[0].split("at time")[1].split(":")[0].strip() if first else "-"
    return n, t


def runOne(model, n, dt, end, reuse=False, advection=None):
    scheme = "" if advection is None else "_" + "".join(c for c in advection if c.isalnum())
    case = OUT / f"{model}_n{n}_dt{dt:g}{scheme}"
    if reuse and (case / "log.pimpleFoam").exists() and flowRate(case)[0][-1] > end - 0.5 * dt:
        rc, log, sec = 0, (case / "log.pimpleFoam").read_text(), float("nan")   # finished earlier
    else:
        case = contractionCase(case, n=n, model=model, deltaT=dt, endTime=end, advection=advection,
                               nu=NU_NEWTONIAN if model == "newtonian" else None)
        rc, log, sec = runContraction(case)
    row = dict(model=model, n=n, cells=9 * n * n, dt=dt, rc=rc, seconds=round(sec, 1))
    if rc != 0:
        row["failure"] = next((l.strip() for l in log.splitlines() if "FATAL" in l or "jammed" in l.lower()
                               or "diverging" in l.lower()), "exit %d" % rc)
    t, q = flowRate(case)
    row["tEnd"] = float(t[-1])
    if rc == 0:
        row["mean"], row["amplitude"], row["drift"] = settled(t, q, WINDOW)
        row["last"], row["settledFrom"] = float(q[-1]), settledFrom(t, q, SETTLED)
    row["illPosed"], row["illPosedFrom"] = illPosedCount(log)
    print(row, flush=True)
    return row, t, q


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("models", nargs="*", default=["newtonian", "regularised", "published"])
    ap.add_argument("--meshes", nargs="+", type=int, default=[8, 12, 18])
    ap.add_argument("--dt", type=float, default=0.05)
    ap.add_argument("--end", type=float, default=200.0)
    ap.add_argument("--advection", help="scheme for nn and xi after 'Gauss' (default: the tutorial's)")
    ap.add_argument("--reuse", action="store_true", help="read runs already finished to this end time or later")
    a = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    rows, series = [], {}
    for model in a.models:
        for n in a.meshes:
            row, t, q = runOne(model, n, a.dt, a.end, a.reuse, a.advection)
            rows.append(row)
            series[f"{model}_n{n}"] = (t, q)
    keys = sorted({k for r in rows for k in r})
    tag = f"{'_'.join(a.models)}_n{'_'.join(map(str, a.meshes))}_dt{a.dt:g}"
    if a.advection:
        tag += "_" + "".join(c for c in a.advection if c.isalnum())
    with open(OUT / f"study_{tag}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        w.writerows(rows)
    with open(OUT / f"series_{tag}.csv", "w") as f:
        f.write("case,t,Q\n")
        for k, (t, q) in series.items():
            f.writelines(f"{k},{ti!r},{qi!r}\n" for ti, qi in zip(t, q))
    r = a.meshes[1] / a.meshes[0] if len(a.meshes) > 1 else float("nan")
    print(f"\n| model | n = {' | '.join(map(str, a.meshes))} (cells {' / '.join(str(9 * m * m) for m in a.meshes)}) "
          "| observed order | Richardson | amplitude (finest) | settled to 1e-8 from t (finest) "
          "| ill-posed cells (finest) |")
    for model in a.models:
        rs = [x for x in rows if x["model"] == model]
        qs = [x.get("mean", np.nan) for x in rs]
        p, rich = observedOrder(qs[-3:], r) if len(qs) >= 3 and not np.isnan(qs).any() else (np.nan, np.nan)
        cells = " | ".join(f"{q:.6e}" if not np.isnan(q) else f"failed at t = {x['tEnd']:g}" for q, x in zip(qs, rs))
        print(f"| {model} | {cells} | {p:.2f} | {rich:.6e} | {rs[-1].get('amplitude', np.nan):.1e} "
              f"| {rs[-1].get('settledFrom', np.nan):g} | {rs[-1]['illPosed']} |")
    plot(series, tag)


def plot(series, tag):
    """Per model: Q(t) of every mesh, and |Q - Q(end)| / Q(end) on a log scale
    (how a steady run settles; a wandering one stays up)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    models = sorted({k.split("_")[0] for k in series})
    fig, axs = plt.subplots(len(models), 2, figsize=(11, 3.6 * len(models)), squeeze=False)
    for (ax, ax2), m in zip(axs, models):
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
