#!/usr/bin/env python3
"""The main job's showcase: run the verification cases, plot them against the
reference, and write output/summary.md. Called by ./Allrun (after the build).

Each section runs real OpenFOAM cases in output/runs/ and records its figures;
further sections are the files scripts/showcase_*.py, each with run(OUT, RUNS).
"""
import importlib.util
import time
from pathlib import Path
import numpy as np
import shearthickening as st
from shearthickening import protocols
from studies import ROOT
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

OUT = ROOT / "output"
RUNS = OUT / "runs"
P = st.Parameters()
summary = []


def section(title):
    print(f"== {title}", flush=True)
    summary.append(f"\n## {title}\n")


def homogeneousReversal():
    section("Homogeneous reversal: OpenFOAM driver against the reference (phi = 0.56)")
    summary.append("| gammaDot_r | eta_r before | eta_r just after | minimum | max rel. error in eta_r | run time |\n"
                   "|---|---|---|---|---|---|")
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for gr in (0.01, 0.03, 0.1, 1.0):
        dt = 0.01 / gr
        segs = [(1.0 / gr, shearL(-gr)), (2.0 / gr, shearL(gr))]
        case = RUNS / f"homogeneous_reversal_{gr:g}"
        if case.exists():
            import shutil
            shutil.rmtree(case)
        t0 = time.perf_counter()
        _, foam = runHomogeneous(homogeneousCase(case, segs, dt, "exact", steady=True))
        wall = time.perf_counter() - t0
        fwd = foam["time"] > 1.0 / gr + 1e-9
        g = gr * (foam["time"][fwd] - 1.0 / gr)
        ref = protocols.reversal(P, gr, strain=g)
        err = np.max(np.abs(foam["eta_r"][fwd] - ref["eta_r"]) / ref["eta_r"])
        pre = foam["eta_r"][~fwd][-1]
        summary.append(f"| {gr:g} | {pre:.2f} | {foam['eta_r'][fwd][0]:.2f} | {foam['eta_r'][fwd].min():.2f} "
                       f"| {err:.1e} | {wall:.2f} s |")
        line, = ax.loglog(g, ref["eta_r"], lw=1)
        ax.loglog(g[::8], foam["eta_r"][fwd][::8], "o", ms=3, color=line.get_color(),
                  label=rf"$\dot\gamma_r$ = {gr:g}")
    ax.set(xlabel=r"strain $\gamma$ after reversal", ylabel=r"$\eta_r$",
           title="reversal: OpenFOAM (points) vs reference (lines)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "homogeneous_reversal.png", dpi=130)
    plt.close(fig)
    summary.append("\nPlot: `output/homogeneous_reversal.png`.")


def paperFigures():
    section("Paper figures (Python reference)")
    import paper_figures   # beside this script
    paper_figures.main(str(OUT / "figures"))
    rows = protocols.flowCurve(P, [1e-3, 1e-2, 0.1, 1, 10])
    summary.append("Steady particle viscosity at phi = 0.56: " +
                   ", ".join(f"eta_r({r['gammaDot_r']:g}) = {r['eta_r']:.1f}" for r in rows) +
                   ". CSV and PNG in `output/figures/`.")


def main():
    OUT.mkdir(exist_ok=True)
    RUNS.mkdir(exist_ok=True)
    t0 = time.perf_counter()
    paperFigures()
    homogeneousReversal()
    for extra in sorted((ROOT / "scripts").glob("showcase_*.py")):
        section(extra.stem.replace("showcase_", "").replace("_", " ").capitalize())
        spec = importlib.util.spec_from_file_location(extra.stem, extra)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        summary.append(mod.run(OUT, RUNS))  # each returns its markdown
    text = "# shearThickeningStress: showcase summary\n" + "\n".join(summary) + \
        f"\n\nTotal time of the showcase: {time.perf_counter() - t0:.0f} s.\n"
    (OUT / "summary.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
