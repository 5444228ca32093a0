#!/usr/bin/env python3
"""Model curves of the paper's figures 6d, 4a, 7b, 2a and 2b (phi = 0.56, paper's fit).

Writes output/figures/fig*.csv and fig*.png. The paper's figures hold DEM data
as well; only the model curves are reproduced here, from the Python reference.
Usage: scripts/paper_figures.py [output folder]
"""
import csv
import os
import sys
import numpy as np
import shearthickening as st
from shearthickening import protocols
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

RATES = (0.01, 0.03, 0.1, 1.0)


def write(path, cols):
    keys = list(cols)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        w.writerows(zip(*(np.asarray(cols[k]) for k in keys)))


def main(out):
    os.makedirs(out, exist_ok=True)
    p = st.Parameters()
    rates = np.logspace(-3, 2, 200)
    fc = protocols.flowCurve(p, rates)
    col = {k: [r[k] for r in fc] for k in fc[0]}
    write(os.path.join(out, "fig6d_flow_curve.csv"), col)
    write(os.path.join(out, "fig2_normal_stress_anisotropy.csv"),
          {k: col[k] for k in ("gammaDot_r", "N1_ratio", "N2_ratio", "A_xy_over_trA")})

    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    ax.loglog(col["gammaDot_r"], np.asarray(col["eta_r"]) + 1.0)
    ax.set(xlabel=r"$\dot\gamma_r = \dot\gamma\eta_s/\Pi^*$", ylabel=r"$\eta_r + 1$ (particle + solvent)",
           title=r"Fig. 6d: steady flow curve, $\phi$ = 0.56")
    fig.tight_layout(); fig.savefig(os.path.join(out, "fig6d_flow_curve.png"), dpi=130); plt.close(fig)

    fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3.4))
    a.semilogx(col["gammaDot_r"], col["N1_ratio"], label=r"$(\Sigma_{xx}-\Sigma_{yy})/\Sigma_{xy}$")
    a.semilogx(col["gammaDot_r"], col["N2_ratio"], label=r"$(\Sigma_{yy}-\Sigma_{zz})/\Sigma_{xy}$")
    a.set(xlabel=r"$\dot\gamma_r$", ylabel="normal stress ratio", title="Fig. 2a"); a.legend(fontsize=8)
    b.semilogx(col["gammaDot_r"], col["A_xy_over_trA"])
    b.set(xlabel=r"$\dot\gamma_r$", ylabel=r"$\langle n_x n_y\rangle/\langle n_i n_i\rangle$", title="Fig. 2b")
    fig.tight_layout(); fig.savefig(os.path.join(out, "fig2_normal_stress_anisotropy.png"), dpi=130); plt.close(fig)

    strain = np.concatenate([[0.0], np.logspace(-3, 1, 400)])
    rev = {r: protocols.reversal(p, r, strain=strain) for r in RATES}
    write(os.path.join(out, "fig4a_xi_after_reversal.csv"),
          {"strain": strain, "xi_over_xiJ1": rev[RATES[0]]["xi_over_xiJ1"]})
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    ax.semilogx(strain[1:], rev[RATES[0]]["xi_over_xiJ1"][1:], "k--")
    ax.set(xlabel=r"strain $\gamma$ after reversal", ylabel=r"$\xi/\xi^J_1$",
           title="Fig. 4a: model (rate independent)")
    fig.tight_layout(); fig.savefig(os.path.join(out, "fig4a_xi_after_reversal.png"), dpi=130); plt.close(fig)

    cols = {"strain": strain}
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    for r in RATES:
        cols[f"eta_r_gammaDot_r_{r:g}"] = rev[r]["eta_r"]
        ax.loglog(strain[1:], rev[r]["eta_r"][1:], label=rf"$\dot\gamma_r$ = {r:g}")
    write(os.path.join(out, "fig7b_viscosity_after_reversal.csv"), cols)
    ax.set(xlabel=r"strain $\gamma$ after reversal", ylabel=r"$\eta_r$ (particle part)",
           title="Fig. 7b: model")
    ax.legend(fontsize=8)
    fig.tight_layout(); fig.savefig(os.path.join(out, "fig7b_viscosity_after_reversal.png"), dpi=130); plt.close(fig)
    print(f"figures written to {out}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "output", "figures"))
