#!/usr/bin/env python3
"""Well-posedness of steady simple shear: the smallest mode stiffness Q (solvent included)
over incompressible perturbations that a 1D, 2D or 3D flow allows, against the rate.

Q < 0 means the momentum equation amplifies that mode at a rate growing with
its wavenumber squared: the flow problem is ill-posed (see shearthickening.tangent).
Writes output/well_posedness.csv and .png.
"""
import csv
import numpy as np
import shearthickening as st
from shearthickening.foamcase import ROOT
from shearthickening.tangent import modeStiffness, minModeStiffness


def main():
    out = ROOT / "output"
    out.mkdir(exist_ok=True)
    SH = st.flows.shear().Lhat
    rows = []
    for phi in (0.50, 0.56):
        p = st.Parameters(phi=phi)
        A = st.steadyState(SH, p.phi, p.beta)
        for gr in np.logspace(-3, 1, 17):
            E = gr * 0.5 * (SH + SH.T)
            q1 = modeStiffness(A, E, p, [1, 0, 0], [0, 1, 0])
            q2 = minModeStiffness(A, E, p, 2)[0]
            q3 = minModeStiffness(A, E, p, 3, n=40)[0]
            rows.append(dict(phi=phi, gammaDot_r=gr, Q1D=q1, Q2D=q2, Q3D=q3))
            print(f"phi {phi} gammaDot_r {gr:8.4f}: Q/etaS 1D {q1:9.1f}  2D {q2:9.1f}  3D {q3:9.1f}")
    with open(out / "well_posedness.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for phi, ls in ((0.50, "--"), (0.56, "-")):
        rr = [r for r in rows if r["phi"] == phi]
        g = [r["gammaDot_r"] for r in rr]
        for key, c in (("Q1D", "C0"), ("Q2D", "C1"), ("Q3D", "C3")):
            ax.plot(g, [r[key] for r in rr], ls, color=c, label=f"{key[1:]}, phi={phi}")
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=10)
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel=r"$\dot\gamma_r$", ylabel=r"smallest mode stiffness $Q/\eta_s$",
           title="steady shear: modes a 1D / 2D / 3D flow allows")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out / "well_posedness.png", dpi=120)


if __name__ == "__main__":
    main()
