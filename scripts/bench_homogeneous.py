#!/usr/bin/env python3
"""Error against run time for the homogeneous reversal case (OpenFOAM driver vs the reference).

Reversal at gammaDot_r = 0.1 (strain 1 at -gammaDot from the steady state,
then strain 2 forward), phi = 0.56, on a 20x20x20 mesh of identical cells so
that the model's cost, not start-up, is timed. For each integration choice
and strain per step the error is the largest relative error in eta_r over
the run against the Python reference at the same times; the cost is the
model CPU time the driver reports, per cell and per step, and per cell for
the whole history. Writes output/bench_homogeneous.csv and .png.
"""
import csv
import os
import re
import tempfile
from pathlib import Path
import numpy as np
import shearthickening as st
from shearthickening import protocols
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL

OUT = Path(__file__).resolve().parents[1] / "output"
GR = 0.1
P = st.Parameters()


def main():
    OUT.mkdir(exist_ok=True)
    segs = [(1.0 / GR, shearL(-GR)), (2.0 / GR, shearL(GR))]
    A0 = st.steadyState(segs[0][1], P.phi, P.beta)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for integ, strains in (("exact", (1.0, 0.25, 0.1, 0.025, 0.01)),
                               ("implicit", (1.0, 0.25, 0.1, 0.025, 0.01, 0.0025, 0.001))):
            for ds in strains:
                dt = ds / GR
                # measure implicit beyond its accuracy guard (beta*strain per step <= 0.02 by default)
                case = homogeneousCase(Path(tmp) / f"{integ}_{ds}", segs, dt, integ, steady=True, nCells=20,
                                       coeffs={"implicitMaxStrainStep": 1e9})
                _, foam = runHomogeneous(case)
                log = (case / "log.run").read_text()
                m = re.search(r"Steps (\d+), cells (\d+), model CPU ([0-9.eE+-]+) s = ([0-9.eE+-]+) us", log)
                steps, cells, cpu, us = int(m[1]), int(m[2]), float(m[3]), float(m[4])
                ref = protocols.history(P, segs, A0, [int(round(d / dt)) for d, _ in segs])
                k = np.rint(foam["time"] / dt).astype(int)
                kr = np.rint(ref["time"] / dt).astype(int)
                _, i_f, i_r = np.intersect1d(k, kr, return_indices=True)
                err = float(np.max(np.abs(foam["eta_r"][i_f] - ref["eta_r"][i_r]) / ref["eta_r"][i_r]))
                rows.append(dict(integration=integ, strain_per_step=ds, steps=steps, error=err,
                                 us_per_cell_step=us, us_per_cell_history=1e6 * cpu / cells))
                print(f"{integ:8s} strain/step {ds:6.3f}: {steps:5d} steps, error {err:.2e}, "
                      f"{us:.2f} us/cell/step, {1e6 * cpu / cells:9.1f} us/cell for the history")
    with open(OUT / "bench_homogeneous.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    # equal-accuracy comparison: the cheapest implicit run within 1 % against the cheapest exact run
    ex = min((r for r in rows if r["integration"] == "exact"), key=lambda r: r["us_per_cell_history"])
    im = [r for r in rows if r["integration"] == "implicit" and r["error"] <= 1e-2]
    if im:
        im = min(im, key=lambda r: r["us_per_cell_history"])
        print(f"exact at strain {ex['strain_per_step']} per step: error {ex['error']:.1e}, "
              f"{ex['us_per_cell_history']:.1f} us/cell; implicit needs strain {im['strain_per_step']} per step "
              f"for 1 % ({im['us_per_cell_history']:.1f} us/cell): {im['us_per_cell_history'] / ex['us_per_cell_history']:.0f}x")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for integ, mk in (("exact", "o-"), ("implicit", "s-")):
        rr = [r for r in rows if r["integration"] == integ]
        ax.loglog([r["us_per_cell_history"] for r in rr], [max(r["error"], 1e-16) for r in rr], mk, label=integ)
        for r in rr[::2]:
            ax.annotate(f"{r['strain_per_step']:g}", (r["us_per_cell_history"], max(r["error"], 1e-16)),
                        fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set(xlabel="model CPU time per cell for the whole reversal [us]", ylabel=r"max relative error in $\eta_r$",
           title=r"homogeneous reversal, $\dot\gamma_r$ = 0.1 (labels: strain per step)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(OUT / "bench_homogeneous.png", dpi=120)


if __name__ == "__main__":
    main()
