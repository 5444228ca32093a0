#!/usr/bin/env python3
"""Stability and accuracy map of the homogeneous driver (issue: stress-test numerical stability).

Sweeps beta, phi, gammaDot_r, strain per step, protocol (start-up, steady,
reversal) and integration choice, with the jamming points given as volume
fractions (those that give the paper's xiJ at beta = 50: 0.6467, 0.5732), so
they move with beta; every run is a one-cell OpenFOAM case
compared with the Python reference. Records per run: finished or stopped
(with the first line of the fatal message), NaN/inf in the output, the
smallest eigenvalue of nn over the run, the largest relative error in eta_r
against the reference (where the reference finishes too) and the wall time.
Writes output/stability/stability_map.csv and two PNG maps.

  studies/stability/stability_map.py            the full sweep (about 2400 runs)
  studies/stability/stability_map.py --quick    a coarse subset (used by the tests' choice of cases)
  studies/stability/stability_map.py --couette  a coarse plane Couette sweep (pimpleFoam, 108 runs)
"""
import argparse
import csv
import itertools
import re
import time

import numpy as np

from studies import ROOT
from studies.stability.stability import FULL, QUICK, COUETTE, sweep, sweepCouette, classify


def plots(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    prots = sorted({r["protocol"] for r in rows})
    integs = sorted({r["integration"] for r in rows})
    grs = sorted({r["gr"] for r in rows})
    dss = sorted({r["ds"] for r in rows})
    fig, axes = plt.subplots(len(integs), len(prots), figsize=(3.8 * len(prots) + 1, 3.2 * len(integs)),
                             squeeze=False, layout="constrained")
    for i, integ in enumerate(integs):
        for j, prot in enumerate(prots):
            ax = axes[i, j]
            E = np.full((len(grs), len(dss)), np.nan)
            for r in rows:
                if (r["integration"], r["protocol"], r["phi"], r["beta"]) == (integ, prot, 0.56, 50.0):
                    E[grs.index(r["gr"]), dss.index(r["ds"])] = np.log10(max(r["error"], 1e-16))
            im = ax.imshow(E, origin="lower", cmap="viridis", vmin=-15, vmax=0, aspect="auto")
            ax.set_xticks(range(len(dss)), [f"{d:g}" for d in dss])
            ax.set_yticks(range(len(grs)), [f"{g:g}" for g in grs])
            ax.set(xlabel="strain per step", ylabel=r"$\dot\gamma_r$", title=f"{integ}, {prot}")
    fig.colorbar(im, ax=axes, label=r"log$_{10}$ max rel. error in $\eta_r$ ($\phi$=0.56, $\beta$=50)")
    fig.savefig(out / "accuracy_map.png", dpi=110)
    plt.close(fig)

    phis = sorted({r["phi"] for r in rows})
    betas = sorted({r["beta"] for r in rows})
    fig, ax = plt.subplots(figsize=(6.4, 4))
    F = np.zeros((len(betas), len(phis)))
    for b, ph in itertools.product(betas, phis):
        rr = [r for r in rows if r["beta"] == b and r["phi"] == ph]
        ex = [r for r in rr if r["integration"] == "exact"]
        F[betas.index(b), phis.index(ph)] = np.mean([classify(r) == "finished" for r in ex])
        jam = sum(classify(r) == "clear stop" for r in rr)
        acc = sum(classify(r) == "accuracy stop" for r in rr)
        bad = sum(classify(r) in ("crash", "NaN or inf", "disagrees with reference") for r in rr)
        ax.text(phis.index(ph), betas.index(b), f"{jam} jammed\n{acc} implicit guard\n{bad} bad", ha="center",
                va="center", fontsize=6.5, color="w" if F[betas.index(b), phis.index(ph)] < 0.5 else "k")
    im = ax.imshow(F, origin="lower", cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(phis)), [f"{x:g}" for x in phis])
    ax.set_yticks(range(len(betas)), [f"{x:g}" for x in betas])
    ax.set(xlabel=r"$\phi$", ylabel=r"$\beta$",
           title="colour: fraction of exact runs that finish; text: stops (both integrations)")
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(out / "stability_map.png", dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--couette", action="store_true", help="the coarse plane Couette sweep instead")
    a = ap.parse_args()
    if a.couette:
        out = ROOT / "output" / "stability"
        out.mkdir(parents=True, exist_ok=True)
        t0 = time.perf_counter()
        rows = sweepCouette(COUETTE, a.jobs)
        with open(out / "stability_couette.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        kinds = {}
        for r in rows:
            k = "finished" if r["finished"] and not r["nan"] else ("stop: " + r["message"][:60] if r["message"] else "failed")
            kinds[k] = kinds.get(k, 0) + 1
        print(f"{len(rows)} Couette runs in {time.perf_counter() - t0:.0f} s")
        for k, v in sorted(kinds.items(), key=lambda x: -x[1]):
            print(f"{v:4d} x {k}")
        for r in rows:
            print(f"beta {r['beta']:5g} phi {r['phi']:.3f} gr {r['gr']:5g} ds {r['ds']:5g} {r['integration']:8s} "
                  f"finished {r['finished']} ref {r['reference']:8s} error {r['error']:.1e} {r['wall_s']:6.2f} s "
                  f"{r['message'][:50]}")
        return
    out = ROOT / "output" / "stability"
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows = sweep(QUICK if a.quick else FULL, a.jobs)
    with open(out / "stability_map.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    plots(rows, out)
    kinds = {}
    for r in rows:
        kinds[classify(r)] = kinds.get(classify(r), 0) + 1
    print(f"{len(rows)} runs in {time.perf_counter() - t0:.0f} s: " + ", ".join(f"{v} {k}" for k, v in kinds.items()))
    for r in rows:
        if classify(r) in ("crash", "NaN or inf", "disagrees with reference"):
            print("BAD", {k: r[k] for k in ("beta", "phi", "gr", "ds", "protocol", "integration", "message")})
    msgs = {}
    for r in rows:
        if r["message"]:
            m = re.sub(r"[-+]?\d[\d.eE+-]*", "#", r["message"])[:90]  # group by wording
            msgs[m] = msgs.get(m, 0) + 1
    for m, n in sorted(msgs.items(), key=lambda x: -x[1])[:8]:
        print(f"{n:5d} x {m}")
    ex = [r for r in rows if r["integration"] == "exact" and r["finished"] and np.isfinite(r["error"])]
    if ex:
        print(f"exact: largest error over finished runs {max(r['error'] for r in ex):.1e}")


if __name__ == "__main__":
    main()
