"""Issue 27, items 1 and 2: the mechanism of the 3D ill-posedness of simple shear, and candidate
changes, by the linear analysis of studies/threeD/threed.py.

Run from the repository root:  python -m studies.threeD.run
Prints the tables of docs/threeD.md and writes docs/threeD_width.png and docs/threeD_growth.png.
"""
from pathlib import Path
import numpy as np
import shearthickening as st
from . import threed as T

DOCS = Path(__file__).resolve().parents[2] / "docs"

RATES = (0.001, 0.01, 0.1, 1.0)
PHIS = (0.50, 0.56, 0.58)
KE = np.array([0.0, 0.3, 1.0, 1.35, 2.0, 3.0, 5.65, 10.0, 30.0])
WIDTHS = (0.003, 0.01, 0.03, 0.1, 0.2)
EPS = tuple(np.concatenate([-np.geomspace(0.3, 0.003, 9), [0.0], np.geomspace(0.003, 0.3, 9)]))
SHORT = dict(solvent="solv", lubrication="lub", contact="cont", xi_vorticity="xiV", xi_rest="xiR")


def mechanism():
    print("\n## 1a. Mode stiffness, published model, branch compressing the vorticity axis: worst mode and its terms")
    print("phi   rate   | Q_min-   Q_min+ | solv   lub   cont      xiV     xiR        f | Q_min- without xiV")
    for phi in PHIS:
        p = st.Parameters(phi=phi)
        for r in RATES:
            try:
                b = T.baseState(p, T.PUBLISHED, r)
            except T.Jammed:
                print(f"{phi:.2f} {r:6g} | shear jammed (no finite pressure root)")
                continue
            d = T.decomposition(b, p, T.PUBLISHED, -1)
            qp = T.minQ(T.tangentFD(b, p, T.PUBLISHED, 1))[0]
            s = d["share"]
            fsum = s["f_lubrication"] + s["f_contact"] + s["f_xi"]
            print(f"{phi:.2f} {r:6g} | {d['Q']:8.4g} {qp:8.4g} | {s['solvent']:4.2f} {s['lubrication']:5.1f} "
                  f"{s['contact']:6.1f} {s['xi_vorticity']:8.4g} {s['xi_rest']:7.3g} {fsum:8.4g} | "
                  f"{d['knockout']['xi_vorticity']:8.4g}")
    print("\n## 1b. Published, branch -: Q_min and largest Stokes growth rate s/gammaDot (k ell 0), whole model and"
          " with one term removed (inf: unbounded, Q_min < 0)")
    print("phi   rate   |  all: Q_min, s      | without xiV        | without xiR        | without f_xi")
    for phi in PHIS:
        p = st.Parameters(phi=phi)
        for r in RATES:
            try:
                g = T.knockoutGrowth(p, T.PUBLISHED, r)
            except T.Jammed:
                print(f"{phi:.2f} {r:6g} | shear jammed")
                continue
            print(f"{phi:.2f} {r:6g} | " + " | ".join(f"{g[t][0]:8.4g} {g[t][1]:8.3g}"
                                                     for t in ("all", "xi_vorticity", "xi_rest", "f_xi")))


def widthSweep():
    print("\n## 1c. Smooth eigen-split (published xi): Q_min and xiV share against the ramp width / |E|, phi 0.56")
    p = st.Parameters(phi=0.56)
    rows = {}
    print("width  " + "  ".join(f"rate {r:g}: Q_min (xiV)" for r in RATES))
    for w in WIDTHS:
        v = T.Variant(split="smooth", width=w)
        out = []
        for r in RATES:
            try:
                b = T.baseState(p, v, r)
            except T.Jammed:
                out.append(None)
                continue
            d = T.decomposition(b, p, v, 0)
            out.append((d["Q"], d["share"]["xi_vorticity"]))
        rows[w] = out
        print(f"{w:5g}  " + "  ".join("   jammed          " if o is None else f"{o[0]:9.4g} ({o[1]:8.4g})" for o in out))
    return rows


def candidates():
    print("\n## 2a. Candidates, phi 0.56: Q_min (worst branch), largest growth s/gammaDot at k ell 0 / 1 / 3, "
          "k ell beyond which all decay")
    p = st.Parameters(phi=0.56)
    res = {}
    for name, v in T.CANDIDATES.items():
        res[name] = {}
        cells = []
        for r in RATES:
            a = T.assess(p, v, r, KE)
            res[name][r] = a
            if a is None:
                cells.append("jammed")
                continue
            s = a["s"]
            cells.append(f"{a['Q']:8.3g} {s[0]:8.3g} {s[2]:8.3g} {s[5]:8.3g} {T.marginalKEll(KE, s):5g}")
        print(f"{name:28s}| " + " | ".join(cells))
    return res


def chosen():
    v = T.CHOSEN
    print(f"\n## 2b. {v.name}: every phi; Q_min, s at k ell 0 / 1, marginal k ell")
    for phi in PHIS:
        p = st.Parameters(phi=phi)
        cells = []
        for r in RATES:
            a = T.assess(p, v, r, KE)
            cells.append("jammed" if a is None else
                         f"{a['Q']:7.3g} {a['s'][0]:8.3g} {a['s'][2]:8.3g} {T.marginalKEll(KE, a['s']):5g}")
        print(f"phi {phi:.2f} | " + " | ".join(cells))
    p = st.Parameters(phi=0.56)
    for r in (0.1, 1.0):
        J = T.jacobians(T.baseState(p, v, r), p, v, 0)
        print(f"phi 0.56, rate {r:g}: every 3D mode decays beyond k ell = {T.marginalKEllExact(J, v):.3f} (bisection)")
    print("\n## 2c. Nearly simple shear: the vorticity eigenvalue eps*rate, eps in +-[0.003, 0.3] and 0, phi 0.56."
          "\nPer rate: smallest Q_min over eps; largest s/gammaDot at k ell 0 over eps; largest marginal k ell over eps"
          " (jammed eps skipped, counted)")
    p = st.Parameters(phi=0.56)
    rows = [(f"{v.name}, width {w:g}", v.with_(width=w)) for w in (0.03, 0.1, 0.12, 0.15)]
    rows.append(("lag xi (project's)", T.CANDIDATES["lag xi (project's)"]))
    for label, vw in rows:
        cells = []
        for r in RATES:
            q, s0, marg, jam = np.inf, -np.inf, 0.0, 0
            for e in EPS:
                a = T.assess(p, vw, r, KE, eps=e)
                if a is None:
                    jam += 1
                    continue
                q, s0 = min(q, a["Q"]), max(s0, a["s"][0])
                marg = max(marg, T.marginalKEll(KE, a["s"]))
            cells.append(f"{q:6.3g} {s0:8.3g} {marg:4g}" + (f" ({jam} jammed)" if jam else ""))
        fc = max(abs(T.etaR(p, vw, r) / T.etaR(p, T.PUBLISHED, r) - 1) for r in RATES)
        print(f"{label:40s}| " + " | ".join(cells) + f" | max |eta_r change| {fc:.2g}")


def figures(widthRows, res):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for i, r in enumerate(RATES):
        ws = [w for w in WIDTHS if widthRows[w][i] is not None]
        ax.plot(ws, [widthRows[w][i][0] for w in ws], "o-", label=rf"$\dot\gamma_r$ = {r:g}")
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=10)
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel=r"ramp width / $|E|$", ylabel=r"smallest 3D mode stiffness $Q/\eta_s$",
           title=r"published $\xi$, smooth eigen-split, $\phi$ = 0.56")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(DOCS / "threeD_width.png", dpi=120)
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, r in zip(axs, (0.001, 1.0)):
        for name in ("lag xi (project's)", "quad + lag xi", "smooth 0.1 + lag xi", "quad + smooth 0.1 + lag xi"):
            a = res[name][r]
            ax.plot(KE[1:], a["s"][1:], "o-", label=name)
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=1)
        ax.axhline(0, color="k", lw=0.6)
        ax.set(xlabel=r"$k\ell$", title=rf"$\phi$ = 0.56, $\dot\gamma_r$ = {r:g}, Stokes, worst direction")
    axs[0].set_ylabel(r"largest growth rate $s/\dot\gamma$ (3D modes, both branches)")
    axs[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(DOCS / "threeD_growth.png", dpi=120)


def main():
    mechanism()
    w = widthSweep()
    res = candidates()
    chosen()
    figures(w, res)


if __name__ == "__main__":
    main()
