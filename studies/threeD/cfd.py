"""The 3D plane-Couette box (cases/box3d) with the 3D option and a particle-scale ell (issue 27,
item 3): walls at y = 0 and 1, cyclic in x and z, the top wall at gammaDot_r, started from the
steady 1D state plus 1e-3 noise in nn in every cell (studies.box3d.box.writePerturbedShear).

    .venv/bin/python -m studies.threeD.cfd [--rates 0.01 1] [--meshes 16 24] [--ell 0.02]
                                           [--strain 20] [--strainStep 0.02] [--np 1] [--planar]
                                           [--model xiRelaxation3D|xiRelaxation|none] [--out DIR]
    .venv/bin/python -m studies.threeD.cfd --figure docs/threeD_box.png

Per run: the largest |U_y|, |U_z| (the 3D velocity the noise drives) at the start and the end,
the wall shear stress (mean of the two walls' minima and maxima of tau_xy) against the plane
Couette value of the option's own flow curve, nu gammaDot (1 + eta_r), and the CPU time.
"""
import argparse
import re
from pathlib import Path

from shearthickening import protocols
from shearthickening.params import Parameters
from studies import ROOT
from studies.box3d import box


MODELS = {"xiRelaxation3D": True, "xiRelaxation": False, "none": None}


def model(ell, threeD=True, gammaXi=0.005):
    """threeD True: the 3D option; False: regularisation xiRelaxation; None: the published model."""
    return Parameters() if threeD is None else Parameters(gammaXi=gammaXi, ell=ell, threeD=threeD)


def wallStress1D(p, rate):
    """PiStar gammaDot_r (1 + eta_r) of the model's own steady simple shear (nu = PiStar = 1)."""
    return rate * (1.0 + protocols.flowCurve(p, rate)[0]["eta_r"])


def runBox(dest, rate, n, ell=0.02, strain=20.0, strainStep=0.02, np_=1, threeD=True, timeout=3600,
           planar=False):
    """One box run (threeD as in model()); returns a dict of the results (status, |U_y|, |U_z|,
    wall stress, CPU s)."""
    status, log = box.runBox(dest, np_, timeout, gammaDot_r=rate, n=n, endTime=strain / rate,
                             deltaT=strainStep / rate, ell=ell, threeD=bool(threeD), planar=planar,
                             gammaXi=None if threeD is None else 0.005)
    out = dict(rate=rate, n=n, ell=ell, np=np_, status=status)
    m = re.findall(r"ExecutionTime = ([0-9.e+-]+) s", log)
    out["cpu_s"] = float(m[-1]) if m else float("nan")
    if status == 0:
        res = box.results(dest)
        out.update(Uy0=res["Uy"][0], Uz0=res["Uz"][0], Uy=res["Uy"][-1], Uz=res["Uz"][-1],
                   tau=0.5 * (abs(res["tauTop"]) + abs(res["tauBottom"])), spread=res["spread"])
        out["tau1D"] = wallStress1D(model(ell, threeD), rate)
        out["tauErr"] = abs(out["tau"] / out["tau1D"] - 1)
    else:
        out["error"] = "\n".join(log.strip().splitlines()[-6:])
    return out


FIGURE = (  # (label, rate, ell, model): the four behaviours of docs/threeD.md, section 3a
    (r"$\dot\gamma_r$ 0.01, $\ell$ 0.02, xiRelaxation3D", 0.01, 0.02, True),
    (r"$\dot\gamma_r$ 1, $\ell$ 0.02, xiRelaxation3D", 1.0, 0.02, True),
    (r"$\dot\gamma_r$ 1, $\ell$ 0.1, xiRelaxation3D", 1.0, 0.1, True),
    (r"$\dot\gamma_r$ 1, $\ell$ 0.1, xiRelaxation", 1.0, 0.1, False),
)


def figure(out, png, n=12, strain=10.0):
    """The largest |U_y| against strain in the box for the rows of FIGURE (n^3 cells)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, rate, ell, threeD in FIGURE:
        case = Path(out) / f"fig-r{rate:g}-ell{ell:g}-{threeD}"
        o = runBox(case, rate, n, ell, strain, 0.02, 1, threeD)
        if o["status"] == 0:
            mm = box.results(case)
            ax.semilogy(mm["t"] * rate, mm["Uy"] / rate, label=label)
        else:   # stopped: say where
            m = re.search(r"Shear jammed at cell \d+.* at time (\S+)", Path(case, "log.pimpleFoam").read_text())
            at = f"at strain {float(m.group(1)) * rate:.2g}" if m else "(see its log)"
            ax.plot([], [], " ", label=f"{label}: shear jammed {at}")
    ax.set(xlabel="strain", ylabel=r"largest $|U_y|$ / wall speed",
           title=rf"3D box, {n}$^3$ cells, noise 1e-3 in $nn$ at the start")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rates", type=float, nargs="+", default=[0.01, 1.0])
    ap.add_argument("--meshes", type=int, nargs="+", default=[16, 24])
    ap.add_argument("--ell", type=float, default=0.02)
    ap.add_argument("--strain", type=float, default=20.0)
    ap.add_argument("--strainStep", type=float, default=0.02)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--model", default="xiRelaxation3D", choices=tuple(MODELS),
                    help="the regularisation (none: the published model)")
    ap.add_argument("--planar", action="store_true", help="the 2D box (one cell along z, empty)")
    ap.add_argument("--out", default=str(ROOT / "output" / "threeD-cfd"), help="where the cases run")
    ap.add_argument("--figure", metavar="PNG", help="instead: the figure of docs/threeD.md (12^3, strain 10)")
    a = ap.parse_args(argv)
    if a.figure:
        figure(a.out, a.figure)
        return
    print("| gammaDot_r | mesh | ranks | status | max U_y, U_z start | end | tau_w | 1D value | rel. diff. "
          "| CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for rate in a.rates:
        for n in a.meshes:
            o = runBox(Path(a.out) / f"r{rate:g}-n{n}-np{a.np}", rate, n, a.ell, a.strain, a.strainStep,
                       a.np, MODELS[a.model], planar=a.planar)
            if o["status"] == 0:
                print(f"| {rate:g} | {n}^3 | {a.np} | ran | {o['Uy0']:.2e}, {o['Uz0']:.2e} | {o['Uy']:.2e}, "
                      f"{o['Uz']:.2e} | {o['tau']:.10g} | {o['tau1D']:.10g} | {o['tauErr']:.1e} | "
                      f"{o['cpu_s']:.0f} |", flush=True)
            else:
                print(f"| {rate:g} | {n}^3 | {a.np} | stopped | {o['error'][-300:]!r} | | | | | "
                      f"{o['cpu_s']:.0f} |", flush=True)


if __name__ == "__main__":
    main()
