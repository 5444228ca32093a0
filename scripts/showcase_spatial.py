"""Spatial flows for the main job's showcase (scripts/showcase.py calls run).

Plane Couette start-up + reversal against the homogeneous reference, the
steady Couette wall stress against the flow curve (a PyFoam-driven rate
sweep), the channel's steady profile against the inverted flow curve,
Newtonian twins for cost, the jamming Couette at phi = 0.58, the wide gap on
an axisymmetric wedge (profile, torque curve, reversal) and on the 2D annulus, convergence in dt and mesh.  PNGs go to
OUT/spatial/, runs to RUNS/spatial/.  About 1.5 minutes on 2 cores.

    .venv/bin/python scripts/showcase_spatial.py     # standalone: output/spatial/
"""
import re
import time
import traceback
from pathlib import Path

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from shearthickening import spatial as ref, casecheck  # noqa: E402
from shearthickening.cases import runCase  # noqa: E402
from studies import ROOT  # noqa: E402



def rel(p, OUT):
    try:
        return str(Path(p).relative_to(OUT.parent))
    except ValueError:
        return str(p)


def stepCost(case):
    """CPU seconds per time step from pimpleFoam's ExecutionTime lines (start-up excluded)."""
    t = []
    for log in sorted(Path(case).glob("log.pimpleFoam*")):
        t.append([float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", log.read_text(), re.M)])
    steps = sum(len(x) - 1 for x in t)
    return sum(x[-1] - x[0] for x in t) / max(steps, 1)


def couette(OUT, RUNS, md):
    md.append("### Plane Couette: start-up from rest, reversal of the wall speed at strain 1 "
              "(h = 0.1, 10 cells, 200 steps per strain, stabilisation 1)\n")
    md.append("| gammaDot_r | max rel. error start-up (strain > 0.2) | first step after reversal | later | eta_r steady | "
              "run time (solver) | CPU per step | Newtonian twin per step | ratio |\n|---|---|---|---|---|---|---|---|---|")
    fig, ax = plt.subplots(figsize=(6, 4))
    p = ref.params()
    for gr in (0.01, 0.1, 1.0):
        args = (f"gr={gr}", "strain1=1", "strain2=1", "n=10")
        case, ts, _ = runCase("couetteTransient", RUNS / f"couette_gr{gr}", *args)
        c = casecheck.couette(case, gr, 1, 1)
        nuN = 1 + ref.flowCurve(p, [gr])[0]   # same steady wall stress
        nc, tn, _ = runCase("couetteTransient", RUNS / f"couetteNewt_gr{gr}", *args,
                                   "model=Stokes", f"nu={nuN}")
        cs, cn = stepCost(case), stepCost(nc)
        md.append(f"| {gr:g} | {c['errStart']:.1e} | {c['errRevFirst']:.1e} | {c['errRevLate']:.1e} | {nuN - 1:.1f} | {ts:.2f} s "
                  f"| {1e3 * cs:.2f} ms | {1e3 * cn:.2f} ms | {cs / max(cn, 1e-12):.2f} |")
        line, = ax.semilogy(c["strain"], np.abs(c["ref"]) / gr - 1, lw=1)
        ax.semilogy(c["strain"][::10], np.abs(c["tau"][::10]) / gr - 1, "o", ms=3,
                    color=line.get_color(), label=rf"$\dot\gamma_r$ = {gr:g}")
    ax.set(xlabel="strain (reversal at 1)", ylabel=r"$\eta_r$ from the wall stress",
           title="Couette: pimpleFoam (points) vs homogeneous reference (lines)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = OUT / "couette_startup_reversal.png"
    fig.savefig(png, dpi=130)
    plt.close(fig)
    md.append(f"\nThe twin is `model=Stokes` with nu = 1 + eta_r(gammaDot_r) on the same case; cost per step "
              f"from pimpleFoam's ExecutionTime (CPU, first step excluded), on 10 cells mostly solver overhead. "
              f"Plot: `{rel(png, OUT)}`.\n")
    return RUNS / "couette_gr0.1"


def couetteSweep(OUT, RUNS, md):
    from studies.spatial import sweep
    rows, png = sweep.couetteRates(RUNS / "sweep", OUT / "couette_rate_sweep.png", quiet=True)
    md.append("### Couette rate sweep (PyFoam ParsedParameterFile + BasicRunner), steady wall stress vs flow curve\n")
    md.append("| gammaDot_r | eta_r OpenFOAM | eta_r reference | rel. error | run time |\n|---|---|---|---|---|")
    for r in rows:
        md.append(f"| {r['gr']:g} | {r['eta']:.4f} | {r['etaRef']:.4f} | {r['err']:.1e} | {r['time']:.2f} s |")
    md.append(f"\nPlot: `{rel(png, OUT)}`; command: `.venv/bin/python studies/spatial/sweep.py couette`.\n")


def channelSeries(OUT, RUNS, md):
    from studies.spatial import sweep
    rows, png = sweep.channelForces(RUNS / "sweep_channel", OUT / "channel_Q_vs_G.png", quiet=True)
    md.append("### Channel flow rate against the driving force (PyFoam series, 20 cells)\n")
    md.append("| G | wall rate | Q OpenFOAM | Q reference | rel. error | run time |\n|---|---|---|---|---|---|")
    for r in rows:
        q = f"{r['Q']:.5e} | {r['Qref']:.5e} | {r['errQ']:.1e} | {r['time']:.2f} s" if r["ok"] and r["errQ"] < 0.05 \
            else f"unstable (diverges or Q off by > 5 %) | {r['Qref']:.5e} | - | -"
        md.append(f"| {r['G']:g} | {r['gw']:.3g} | {q} |")
    md.append(f"\nG = 10 (wall rate 0.04) needs the case's 4 PISO correctors (with 2 a cell-centred wall-normal "
              f"velocity grew). Plot: `{rel(png, OUT)}`; "
              "command: `.venv/bin/python studies/spatial/sweep.py channel`.\n")


def convergence(OUT, RUNS, md):
    from studies.spatial import convergence as cv
    cv.OUT = OUT / "convergence"
    runs = RUNS / "convergence"
    dt = cv.couetteDt(runs)
    mesh = cv.channelMesh(runs)
    md.append("### Convergence (studies/spatial/convergence.py)\n")
    md.append("Couette start-up + table reversal at gammaDot_r = 0.1, 10 cells:\n")
    md.append("| strain per step | start-up error | first step after reversal | later | run time |\n|---|---|---|---|---|")
    for r in dt:
        md.append(f"| {r[0]:g} | {r[1]:.2e} | {r[2]:.2e} | {r[3]:.2e} | {r[6]:.2f} s |")
    md.append("\nChannel G = 1, steady:\n")
    md.append("| cells | error Q | error u | observed order (Q) | run time |\n|---|---|---|---|---|")
    for r in mesh:
        md.append(f"| {r[0]} | {r[1]:.2e} | {r[2]:.2e} | {r[3]:.2f} | {r[4]:.2f} s |")
    md.append(f"\nPlots: `{rel(cv.OUT / 'couette_timestep.png', OUT)}`, `{rel(cv.OUT / 'channel_mesh.png', OUT)}` "
              "(error against resolution and against run time). The inertial Couette mesh study and the "
              "channel time-step study: `.venv/bin/python studies/spatial/convergence.py couetteMesh channelDt`.\n")


def channel(OUT, RUNS, md):
    md.append("### Channel: steady profile against the inverted flow curve (40 cells across 2h)\n")
    md.append("| G | wall rate | Q OpenFOAM | Q reference | rel. error Q | max error u / u_c | run time "
              "| CPU per step | Newtonian twin (same Q) per step | ratio |\n|---|---|---|---|---|---|---|---|---|---|")
    fig, ax = plt.subplots(figsize=(5, 4))
    p = ref.params()
    for G in (0.1, 0.3, 1.0):
        case, ts, _ = runCase("channel", RUNS / f"channel_G{G}", f"G={G}", "n=40")
        c = casecheck.channel(case, G)
        nuApp = 2 * G / (3 * c["Q"])   # Newtonian Q = 2 G h^3 / (3 nu), h = 1
        nc, tn, _ = runCase("channel", RUNS / f"channelNewt_G{G}", f"G={G}", "n=40",
                                   "model=Stokes", f"nu={nuApp}")
        cs, cn = stepCost(case), stepCost(nc)
        sol = ref.channelSteady(p, G, 1.0)
        md.append(f"| {G:g} | {sol['gdot'][0]:.3g} | {c['Q']:.5e} | {c['Qref']:.5e} | {c['errQ']:.1e} "
                  f"| {c['errU']:.1e} | {ts:.2f} s | {1e3 * cs:.2f} ms | {1e3 * cn:.2f} ms | {cs / max(cn, 1e-12):.2f} |")
        line, = ax.plot(sol["u"] / sol["u"].max(), sol["y"], lw=1)
        ax.plot(sol["u"] / sol["u"].max(), 2 - sol["y"], lw=1, color=line.get_color())
        ax.plot(c["U"] / sol["u"].max(), c["y"], "o", ms=3, color=line.get_color(), label=f"G = {G:g}")
    ax.set(xlabel="u / u_centre (reference)", ylabel="y", title="channel: pimpleFoam vs reference")
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = OUT / "channel_profiles.png"
    fig.savefig(png, dpi=130)
    plt.close(fig)
    md.append(f"\nThe error is the mesh's (second order, see `studies/spatial/convergence.py`). "
              f"Plot: `{rel(png, OUT)}`.\n")
    return RUNS / "channel_G1.0"


def jamming(OUT, RUNS, md):
    J = ("phi=0.58", "jamming=limit", "chiMax=1e4")
    case, ts, _ = runCase("couetteTransient", RUNS / "jamming_couette", "gr=0.1", "strain1=1",
                                 "strain2=1", "n=10", *J)
    c = casecheck.couette(case, 0.1, 1, 1, phi=0.58, jamming="limit", chiMax=1e4)
    text = "".join(q.read_text() for q in sorted(case.glob("log.pimpleFoam*")))
    n = np.array([int(x) for x in re.findall(r"chi limited to chiMax in (\d+) cells", text)])
    md.append("### Jamming: Couette at phi = 0.58 (above frictional jamming 0.5732), `jamming limit; chiMax 1e4`\n")
    md.append(f"Start-up + reversal at gammaDot_r = 0.1, 10 cells: {np.count_nonzero(n)} of {n.size} steps "
              f"had capped cells (at most {n.max()} of 10); error against the reference with the same cap: "
              f"start-up {c['errStart']:.1e}, after reversal {c['errRevFirst']:.1e} (first step) and "
              f"{c['errRevLate']:.1e} (later); steady eta_r "
              f"{np.abs(c['tau'][np.argmin(np.abs(c['strain'] - 1))]) / 0.1 - 1:.0f} before the reversal; "
              f"run time {ts:.2f} s.\n")
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.4))
    ax[0].semilogy(c["strain"], np.abs(c["ref"]), "k-", lw=1, label="homogeneous reference, same cap")
    ax[0].semilogy(c["strain"][::4], np.abs(c["tau"][::4]), "o", ms=3, label="pimpleFoam")
    ax[0].set(xlabel="strain (reversal at 1)", ylabel="|wall shear stress|",
              title=r"$\phi$ = 0.58, $\chi_{max}$ = 1e4, $\dot\gamma_r$ = 0.1")
    ax[0].legend(fontsize=8)
    ax[1].plot(np.arange(n.size), n, "-")
    ax[1].set(xlabel="time step", ylabel="cells with chi capped (of 10)", title="jamming policy 'limit'")
    fig.tight_layout()
    fig.savefig(OUT / "jamming_couette.png", dpi=120)
    plt.close(fig)
    md.append(f"Plot: `{rel(OUT / 'jamming_couette.png', OUT)}`.\n")


def wideGapWedge(OUT, RUNS, md):
    """Axisymmetric wedge: profile at Omega = 0.1, torque curve, reversal (narrow and wide gap)."""
    from studies.spatial import widegap_check as wg
    md.append("### Wide-gap cylindrical Couette on an axisymmetric wedge (R2/R1 = 2, 2 degrees, 20 cells, "
              "800 steps per 1/Omega)\n")
    rows = casecheck.torqueCurve(RUNS / "widegap_wedge", omegas=(0.002, 0.02, 0.1, 0.4))
    md.append("| Omega | wall rates (inner..outer) | tau1 OpenFOAM | tau1 reference | rel. error | max error u_theta "
              "| apparent rate (narrow gap) | apparent eta_r | true eta_r there | run time |\n|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        md.append(f"| {r['Omega']:g} | {r['gInner']:.3g}..{r['gOuter']:.3g} | {r['tau1']:.5g} | {r['tau1Ref']:.5g} "
                  f"| {r['errTau']:.1e} | {r['errU']:.1e} | {r['gApp']:.3g} | {r['etaApp']:.1f} | {r['etaTrue']:.1f} "
                  f"| {r['time']:.2f} s |")
    png1 = wg.plotTorque(rows, OUT / "widegap_torque_curve.png")
    c = casecheck.wideGap(RUNS / "widegap_wedge" / "Om0.1")
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    ax[0].plot(c["sol"]["r"], c["sol"]["u"] / 0.1, "k-", lw=1, label="inverted flow curve")
    ax[0].plot(c["r"], c["ut"] / 0.1, "o", ms=3, label="pimpleFoam wedge")
    ax[0].set(xlabel="r / R1", ylabel=r"$u_\theta / (\Omega R_1)$", title=r"$\Omega$ = 0.1: profile")
    ax[0].legend(fontsize=8)
    rn = casecheck.wideGapReversal(runCase("wideGapCouette", RUNS / "widegap_rev_narrow", "Omega=0.005", "R2=1.05",
                                    "t1=0.2", "t2=0.3", "reversal=table", "stepsPerUnit=4000")[0])
    rw = casecheck.wideGapReversal(runCase("wideGapCouette", RUNS / "widegap_rev_wide", "Omega=0.1", "t1=0.5", "t2=1",
                                    "reversal=table", "stepsPerUnit=800")[0])
    for d, lab in ((rn, "R2/R1 = 1.05"), (rw, "R2/R1 = 2")):
        line, = ax[1].semilogy(d["strain"], d["ref"], lw=1)
        ax[1].semilogy(d["strain"][::8], d["tau"][::8], "o", ms=2.5, color=line.get_color(),
                       label=f"{lab} (mid-gap rate {d['gMid']:.3g})")
    ax[1].set(xlabel="strain since reversal (mid-gap rate)", ylabel="stress at mid-gap",
              title="reversal: wedge (points) vs homogeneous (lines)")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    png2 = OUT / "widegap_profile_reversal.png"
    fig.savefig(png2, dpi=130)
    plt.close(fig)
    md.append(f"\nThe steady torque does not depend on the time step (balanced split of the nn update and "
              f"its advection): what is left is the mesh error. The narrow-gap formula (rate Omega Rm/(R2 - R1), "
              f"stress at Rm) underestimates eta_r of this gap by 18-34 %. Reversal: narrow gap within "
              f"{rn['err'].max():.1e} of the homogeneous reversal (relative to the steady stress); wide gap drops "
              f"from {rw['tauBefore']:.1f} to {rw['minTau']:.3f} at strain {rw['strainMin']:.3f} (homogeneous "
              f"{rw['minRef']:.3f} at {rw['strainMinRef']:.3f}) and recovers faster. "
              f"Plots: `{rel(png1, OUT)}`, `{rel(png2, OUT)}`; command: "
              f"`.venv/bin/python studies/spatial/widegap_check.py`.\n")


def wideGap(OUT, RUNS, md):
    md.append("### Wide-gap Couette on the full 2D annulus (20 x 96 cells, Omega = 0.01: wall rates 0.022 to 0.0077)\n")
    try:
        case, ts, _ = runCase("wideGapCouette", RUNS / "widegap", "Omega=0.01", "t1=2", "mesh=annulus",
                                     timeout=300)
    except RuntimeError as e:
        lines = str(e).splitlines()
        i = next((k for k, ln in enumerate(lines) if "FATAL" in ln), len(lines) - 2)
        why = " ".join(ln.strip() for ln in lines[i + 1:i + 2])[:300]
        md.append(f"Does not run to the end: `{why}`\n")
        return None
    c = casecheck.wideGap(case)
    md.append("Thickened (Omega = 0.1) the annulus shear-jams: in-plane modes that are not simple shear have "
              "negative stiffness there (`shearthickening.tangent`), so the 2D problem is ill-posed; the wedge "
              "above is the well-posed 1D flow.\n")
    md.append(f"Started from the reference's steady state and run for t1 = 2/Omega: inner-wall stress from "
              f"the torque {c['tau1']:.5g}, reference {c['tau1Ref']:.5g} (rel. error {c['errTau']:.1e}); "
              f"outer/inner torque balance {c['torqueBalance']:.1e}; max error of u_theta {c['errU']:.1e} and "
              f"largest radial velocity {c['urMax']:.1e} (both of Omega R1); run time {ts:.2f} s.\n")
    return case


def renderings(OUT, md, cases):
    from studies.spatial import export, render
    md.append("### Renderings (pyvista, offscreen) and export (meshio)\n")
    for name, case, title in cases:
        if case is None:
            continue
        png = render.render(case, OUT / f"render_{name}.png", title)
        md.append(f"- {title}: `{rel(png, OUT)}`")
    ch = next((c for n, c, _ in cases if n == "channel" and c is not None), None)
    if ch is not None:
        r = export.export(ch, OUT / "export")
        md.append(f"- channel exported to `{rel(r['xdmf'], OUT)}` (+ `.h5`) and {len(r['vtu'])} VTU file(s); "
                  f"largest relative difference to the OpenFOAM fields {r['check']:.1e} (foamToVTK's 32-bit floats)")
    md.append("")


def run(OUT, RUNS):
    OUT = Path(OUT) / "spatial"
    RUNS = Path(RUNS) / "spatial"
    OUT.mkdir(parents=True, exist_ok=True)
    RUNS.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    md = ["Spatial cases with pimpleFoam and the library against answers of the Python "
          "reference (reduced units nu = PiStar = 1, phi = 0.56 unless stated). Run times are "
          "pimpleFoam's wall time on this machine.\n"]
    cases = {}
    for name, fn in (("couette", couette), ("sweep", couetteSweep), ("channel", channel),
                     ("channelSeries", channelSeries), ("convergence", convergence),
                     ("jamming", jamming), ("widegapWedge", wideGapWedge), ("widegap", wideGap)):
        t = time.perf_counter()
        try:
            cases[name] = fn(OUT, RUNS, md)
        except Exception:  # one broken part must not hide the others
            md.append(f"**{name} failed:**\n```\n{traceback.format_exc()[-1500:]}\n```\n")
        print(f"   spatial/{name}: {time.perf_counter() - t:.1f} s", flush=True)
    try:
        renderings(OUT, md, [("couette", cases.get("couette"), "Couette gammaDot_r = 0.1 after reversal"),
                             ("channel", cases.get("channel"), "channel G = 1"),
                             ("widegap", cases.get("widegap"), "wide gap Omega = 0.01")])
    except Exception:
        md.append(f"**renderings failed:**\n```\n{traceback.format_exc()[-1500:]}\n```\n")
    md.append(f"Spatial section: {time.perf_counter() - t0:.0f} s.")
    return "\n".join(md)


if __name__ == "__main__":
    out = ROOT / "output"
    text = run(out, out / "runs")
    (out / "spatial" / "summary_spatial.md").write_text(text)
    print(text)
