"""Parameter series driven from Python with PyFoam.

    .venv/bin/python studies/spatial/sweep.py couette [outdir]   # gammaDot_r 0.01 .. 1
    .venv/bin/python studies/spatial/sweep.py channel [outdir]   # flow rate vs G

For every member the tutorial is copied and its entries are set with PyFoam's
ParsedParameterFile (shearthickening.cases.setup), then blockMesh, setFields
and pimpleFoam run under PyFoam's BasicRunner, printing progress (simulated
time) as the solver runs.

couette: plane Couette (h = 0.1, 10 cells) started from the steady <nn> and
run to strain 3; the steady top-wall stress gives eta_r = tau/gammaDot - 1,
compared with the reference flow curve.
channel: flow rate Q against the driving force G, compared with the
inverted flow curve (shearthickening.spatial.channelSteady).
"""
import os
import re
import sys
import time
from pathlib import Path

import numpy as np
from PyFoam.Execution.BasicRunner import BasicRunner

from shearthickening import spatial as ref, casecheck, cases
from studies import CASES, ROOT
from shearthickening.foamcase import copyCase, readSeries


def foamEnv():
    """What etc/bashrc sets, for the runner's child processes."""
    os.environ["STS_DIR"] = str(ROOT)
    os.environ.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    for var, d in (("PATH", "bin"), ("LD_LIBRARY_PATH", "lib")):
        p = str(ROOT / "platforms" / d)
        if p not in os.environ.get(var, "").split(":"):
            os.environ[var] = p + (":" + os.environ[var] if os.environ.get(var) else "")


class ProgressRunner(BasicRunner):
    """BasicRunner that prints the simulated time every tenth of endTime."""

    def __init__(self, argv, endTime, label, quiet=False):
        super().__init__(argv=argv, silent=True, logname="PyFoamRunner." + argv[0], noLog=False)
        self.endTime, self.label, self.quiet, self.next = endTime, label, quiet, 0.1

    def lineHandle(self, line):
        m = re.match(r"^Time = ([0-9.eE+-]+)", line)
        if m and not self.quiet and float(m.group(1)) >= self.next * self.endTime * (1 - 1e-9):
            print(f"\r  {self.label}: t = {float(m.group(1)):.4g} / {self.endTime:.4g} "
                  f"[{'#' * int(10 * self.next + 0.5):<10}]", end="", flush=True)
            self.next += 0.1


def member(kind, dest, *settings):
    """A copy of the tutorial with the entries of these settings; returns (case, endTime)."""
    case = copyCase(CASES / kind, dest)
    s = cases.settings(kind, *settings)
    cases.setup(kind, case, s)
    return case, cases.ENTRIES[kind](s)[0]["system/controlDict"]["endTime"]


def stopTimers(runner):
    """End the polling timers of a finished PyFoam run.

    PyFoam's FoamThread re-arms its memory and stop-file timers from their own callbacks
    (every 5 s). One that fires while the run ends arms a new timer after stopTimer() has
    cancelled the old one, and that chain then runs for ever: it keeps printing "Getting LinuxMem"
    for the dead process, and its non-daemon threads keep the interpreter from exiting (the
    showcase once hung there). So cancel and join them until no callback re-arms one."""
    thread = runner.run
    while True:
        timers = [getattr(thread, name, None) for name in ("timer", "timer2")]
        for t in timers:
            if t is not None:
                t.cancel()
                t.join()
        if [getattr(thread, name, None) for name in ("timer", "timer2")] == timers:
            return


def runMember(case, endTime, label, quiet=False):
    case = str(case)
    for util in ("blockMesh", "setFields"):
        if util == "setFields" and not (Path(case) / "system" / "setFieldsDict").exists():
            continue
        r = BasicRunner(argv=[util, "-case", case], silent=True, logname="PyFoamRunner." + util)
        r.start()
        stopTimers(r)
        if not r.runOK():
            raise RuntimeError(f"{util} failed in {case}")
    t0 = time.perf_counter()
    r = ProgressRunner(["pimpleFoam", "-case", case], endTime, label, quiet)
    r.start()
    stopTimers(r)
    wall = time.perf_counter() - t0
    if not quiet:
        print(f"  {'ok' if r.runOK() else 'FAILED'} in {wall:.2f} s", flush=True)
    if not r.runOK():
        raise RuntimeError(f"pimpleFoam failed in {case} (see PyFoamRunner.pimpleFoam.logfile)")
    return wall


def couetteRates(out, png=None, rates=(0.01, 0.03, 0.1, 0.3, 1.0), strain=3.0, h=0.1, quiet=False):
    foamEnv()
    out = Path(out)
    p = ref.params()
    rows = []
    for k, g in enumerate(rates):
        case, T = member("couetteTransient", out / f"gr{g:g}", f"gr={g}", f"h={h}", "n=10",
                         f"strain1={strain}", "stepsPerStrain=100", "nn0=steady")
        wall = runMember(case, T, f"[{k + 1}/{len(rates)}] Couette gammaDot_r = {g:g}", quiet)
        tau = readSeries(case, "tauTop", "surfaceFieldValue.dat")[-1, 1]
        eta, etaRef = tau / g - 1, ref.flowCurve(p, [g])[0]
        rows.append({"gr": g, "eta": eta, "etaRef": etaRef, "err": abs(eta / etaRef - 1), "time": wall})
    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        gg = np.logspace(-3, 1, 200)
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.loglog(gg, ref.flowCurve(p, gg), "k-", lw=1, label="reference flow curve")
        ax.loglog([r["gr"] for r in rows], [r["eta"] for r in rows], "o", label="pimpleFoam Couette")
        ax.set(xlabel=r"$\dot\gamma_r$", ylabel=r"$\eta_r$ (particle)", title="steady Couette wall stress")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(png, dpi=130)
        plt.close(fig)
    return rows, png


def channelForces(out, png=None, forces=(0.1, 0.3, 1.0, 3.0, 10.0), n=20, quiet=False, **kw):
    foamEnv()
    out = Path(out)
    p = ref.params()
    extra = [f"{k}={v}" for k, v in kw.items()]
    rows = []
    for k, G in enumerate(forces):
        case, T = member("channel", out / f"G{G:g}", f"G={G}", f"n={n}", *extra)
        try:
            wall = runMember(case, T, f"[{k + 1}/{len(forces)}] channel G = {G:g}", quiet)
            c = casecheck.channel(case, G)
            rows.append({"G": G, "Q": c["Q"], "Qref": c["Qref"], "errQ": c["errQ"], "errU": c["errU"],
                         "gw": ref.channelSteady(p, G, 1.0)["gdot"][0], "time": wall, "ok": c["finite"]})
        except RuntimeError as e:
            if not quiet:
                print(f"\n  G = {G:g}: {str(e).splitlines()[0]}")
            rows.append({"G": G, "Q": np.nan, "Qref": ref.channelSteady(p, G, 1.0)["Q"], "errQ": np.nan,
                         "errU": np.nan, "gw": ref.channelSteady(p, G, 1.0)["gdot"][0], "time": np.nan,
                         "ok": False})
    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        GG = np.logspace(-1.2, 1.2, 40)
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.loglog(GG, [ref.channelSteady(p, G, 1.0, n=801)["Q"] for G in GG], "k-", lw=1,
                  label="inverted flow curve")
        ok = [r for r in rows if r["ok"]]
        ax.loglog([r["G"] for r in ok], [r["Q"] for r in ok], "o", label=f"pimpleFoam, {n} cells")
        ax.set(xlabel="G (driving force per mass)", ylabel="Q (flow rate per depth)",
               title="channel: flow rate vs pressure gradient")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(png, dpi=130)
        plt.close(fig)
    return rows, png


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "couette"
    out = Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "output" / "spatial" / "sweep"
    out.mkdir(parents=True, exist_ok=True)
    if what == "couette":
        rows, png = couetteRates(out / "couette", out / "couette_rate_sweep.png")
        for r in rows:
            print(f"gammaDot_r {r['gr']:<5g} eta_r {r['eta']:.6g} reference {r['etaRef']:.6g} "
                  f"rel. error {r['err']:.1e}  {r['time']:.2f} s")
    elif what == "channel":
        rows, png = channelForces(out / "channel", out / "channel_Q_vs_G.png")
        for r in rows:
            print(f"G {r['G']:<5g} wall rate {r['gw']:.3g} Q {r['Q']:.6g} reference {r['Qref']:.6g} "
                  f"rel. error {r['errQ']:.1e}  {r['time']:.2f} s")
    else:
        raise SystemExit(__doc__)
    print(f"plot: {png}")
