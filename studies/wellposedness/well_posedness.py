#!/usr/bin/env python3
"""Well-posedness of steady simple shear, published against regularised model.

Left: the smallest mode stiffness Q (solvent included) over the incompressible
perturbations a 1D, 2D or 3D flow allows, against the rate, at frozen state
(3D: both one-sided branches of the kink of the eigen-split). Q < 0 means the
momentum equation amplifies that mode at a rate growing with its wavenumber
squared: the flow problem is ill-posed (see shearthickening.tangent).
Right: the largest linear growth rate of 2D modes against k ell at
gammaDot_r = 0.1, with the nn and xi dynamics.
Writes output/well_posedness.csv, output/growth_rates.csv and output/well_posedness.png.
"""
import csv
import numpy as np
from scipy.optimize import brentq
import shearthickening as st
from studies import ROOT
from shearthickening.tangent import modeStiffness, minMode2D, minMode3D, maxGrowth2D

GAMMA_XI = 0.005     # recommended strain scale (README)
RE_ELL = 1e-3        # gammaDot ell^2 / nu of the inertial curves
K_ELL = np.concatenate([[0.0], np.logspace(-1, 1.3, 29)])


def stiffness(p, gr):
    SH = st.flows.shear().Lhat
    A = st.steadyState(SH, p.phi, p.beta)
    E = gr * 0.5 * (SH + SH.T)
    xi = float(st.jammingCoordinate(A, st.splitE(E)[0])) if p.regularised else None
    q1 = modeStiffness(A, E, p, [1, 0, 0], [0, 1, 0], xi=xi)
    q2, th = minMode2D(A, E, p, xi)
    qm = minMode3D(A, E, p, xi, branch=-1)[0]
    qp = minMode3D(A, E, p, xi, branch=+1)[0]
    return dict(Q1D=q1, Q2D=q2, theta2D_deg=np.degrees(th), Q3D_compress=qm, Q3D_stretch=qp)


def marginal(A, L, p, reEll=None, frozenA=False):
    """k ell above which every 2D mode decays (None if none grows at k ell = 0)."""
    g = lambda ke: maxGrowth2D(A, L, p, [ke], reEll, frozenA, nTheta=60)[0][0]
    lo = 0.05  # with inertia a k = 0 mode does not couple to the momentum
    if g(lo) <= 0:
        return None
    return brentq(g, lo, 20.0, xtol=1e-4)


def main():
    out = ROOT / "output"
    out.mkdir(exist_ok=True)
    rows = []
    pub = st.Parameters()
    reg = pub.with_(gammaXi=GAMMA_XI)
    for phi in (0.50, 0.56):
        for gr in np.logspace(-3, 1, 17):
            for model, p in (("published", pub.with_(phi=phi)), ("regularised", reg.with_(phi=phi))):
                r = dict(model=model, phi=phi, gammaDot_r=gr, **stiffness(p, gr))
                rows.append(r)
                print(f"{model:11s} phi {phi} gammaDot_r {gr:8.4f}: Q/etaS 1D {r['Q1D']:9.1f}  "
                      f"2D {r['Q2D']:9.1f} (k at {r['theta2D_deg']:5.1f} deg)  "
                      f"3D compressing {r['Q3D_compress']:9.1f}  stretching {r['Q3D_stretch']:9.1f}")
    with open(out / "well_posedness.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    SH = st.flows.shear().Lhat
    A = st.steadyState(SH, pub.phi, pub.beta)
    L = 0.1 * SH
    curves = {
        "published, Stokes": (pub, None, False),
        f"published, Re_ell {RE_ELL:g}": (pub, RE_ELL, False),
        "regularised 0.005, Stokes": (reg, None, False),
        "regularised 0.005, nn frozen": (reg, None, True),
        "regularised 0.002, Stokes": (pub.with_(gammaXi=0.002), None, False),
        f"regularised 0.005, Re_ell {RE_ELL:g}": (reg, RE_ELL, False),
    }
    growth = {}
    for name, (p, re, fa) in curves.items():
        growth[name] = maxGrowth2D(A, L, p, K_ELL, re, fa, nTheta=60)[0]
        km = marginal(A, L, p, re, fa) if p.regularised else None
        print(f"gammaDot_r 0.1, {name:34s}: s/gammaDot at k ell 0: {growth[name][0]:10.3g}, "
              f"at 1: {np.interp(1.0, K_ELL, growth[name]):10.3g}; decays beyond k ell = {km}")
    with open(out / "growth_rates.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["k_ell"] + list(growth))
        w.writerows(np.column_stack([K_ELL] + list(growth.values())))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for model, ls in (("published", "-"), ("regularised", "--")):
        rr = [r for r in rows if r["model"] == model and r["phi"] == 0.56]
        g = [r["gammaDot_r"] for r in rr]
        for key, c, lab in (("Q1D", "C0", "1D"), ("Q2D", "C1", "2D"),
                            ("Q3D_compress", "C3", "3D, compressing vorticity axis"),
                            ("Q3D_stretch", "C2", "3D, stretching it")):
            ax.plot(g, [r[key] for r in rr], ls, color=c, label=f"{lab}, {model}")
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=10)
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel=r"$\dot\gamma_r$", ylabel=r"smallest mode stiffness $Q/\eta_s$",
           title=rf"frozen state, $\phi$ = 0.56 (regularised: $\gamma_\xi$ = {GAMMA_XI})")
    ax.legend(fontsize=6.5)
    ke = K_ELL[1:]
    for (name, s), c in zip(growth.items(), ("k", "0.5", "C0", "C1", "C2", "C4")):
        bx.plot(ke, s[1:], color=c, label=name)
        if "regularised" in name and "Re" not in name:
            bx.axhline(s[0], color=c, ls=":", lw=0.8)
    bx.set_xscale("log")
    bx.set_yscale("symlog", linthresh=1)
    bx.axhline(0, color="k", lw=0.6)
    bx.set(xlabel=r"$k\ell$", ylabel=r"largest growth rate $s/\dot\gamma$ (2D modes)",
           title=r"$\dot\gamma_r$ = 0.1; dotted: no gradient term ($\ell$ = 0)")
    bx.legend(fontsize=6.5)
    fig.tight_layout()
    fig.savefig(out / "well_posedness.png", dpi=120)


if __name__ == "__main__":
    main()
