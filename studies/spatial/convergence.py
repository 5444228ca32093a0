"""Convergence studies of the spatial cases (writes output/spatial/convergence/).

    .venv/bin/python studies/spatial/convergence.py [couetteDt] [couetteMesh] [channelMesh] [channelDt]

couetteDt   plane Couette (h = 0.1, 10 cells), start-up + table reversal at
            gammaDot_r = 0.1: largest relative error of the wall stress
            against the homogeneous reference (start-up from strain 0.2; the
            first step after the reversal, where the wall speed ramps; every
            later step) against the strain per step.
couetteMesh inertial gap (h = 30, gammaDot_r = 1, Re ~ 2 on the thickened
            viscosity): the top-wall stress at strain 1, while momentum is
            still crossing the gap, against the number of cells; the
            reference is the Richardson extrapolation of the three finest
            (or the finest when the differences are not asymptotic).
channelMesh steady channel, G = 1: error of Q against the inverted flow curve.
channelDt   channel, G = 1, 40 cells: Q at one diffusion time (transient,
            against the finest step) and at the end (12 diffusion times of
            the zero-rate viscosity) against dt; the end value is the steady
            one only where its drift per step is small.

Each prints a table with the observed order log2(e_h / e_h/2) and run time,
saves a CSV and a PNG (error against resolution and against run time).
"""
import csv
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from shearthickening import spatial as ref, casecheck  # noqa: E402
from shearthickening.cases import runCase  # noqa: E402
from studies import ROOT  # noqa: E402
from shearthickening.foamcase import readSeries

OUT = ROOT / "output" / "spatial" / "convergence"


def orders(x, e):
    """Observed order between successive rows: log(e_i/e_{i+1}) / log(x_i/x_{i+1})."""
    return [np.nan] + [np.log(e[i] / e[i + 1]) / np.log(x[i] / x[i + 1]) if e[i] > 0 and e[i + 1] > 0
                       else np.nan for i in range(len(e) - 1)]


def save(name, header, rows, plots, xlabel):
    OUT.mkdir(parents=True, exist_ok=True)
    with open(OUT / f"{name}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    for label, x, e, t in plots:
        a.loglog(x, e, "o-", label=label)
        b.loglog(t, e, "o-", label=label)
    a.set(xlabel=xlabel, ylabel="relative error")
    b.set(xlabel="pimpleFoam run time [s]", ylabel="relative error")
    a.legend(fontsize=8)
    fig.suptitle(name)
    fig.tight_layout()
    fig.savefig(OUT / f"{name}.png", dpi=120)
    plt.close(fig)
    print(f"-> {OUT / name}.csv, .png")


def table(header, rows):
    print(" | ".join(header))
    for r in rows:
        print(" | ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in r))


def couetteDt(runs):
    gr, rows = 0.1, []
    for sps in (10, 20, 50, 100, 200, 400, 800):  # integer steps to the reversal
        case, ts, _ = runCase("couetteTransient", runs / f"cdt{sps:g}", f"gr={gr}", "strain1=1",
                                     "strain2=1", "n=10", f"stepsPerStrain={sps}")
        c = casecheck.couette(case, gr, 1, 1)
        rows.append([1 / sps, c["errStart"], c["errRevFirst"], c["errRevLate"], ts])
    ds = [r[0] for r in rows]
    o1, o2 = orders(ds, [r[1] for r in rows]), orders(ds, [r[3] for r in rows])
    rows = [r[:4] + [a, b, r[4]] for r, a, b in zip(rows, o1, o2)]
    h = ["strain per step", "err start-up", "err 1st step after reversal", "err later", "order start-up",
         "order later", "time s"]
    table(h, rows)
    save("couette_timestep", h, rows, [("start-up (strain > 0.2)", ds, [r[1] for r in rows], [r[6] for r in rows]),
                                       ("first step after reversal", ds, [r[2] for r in rows], [r[6] for r in rows]),
                                       ("later steps after reversal", ds, [r[3] for r in rows], [r[6] for r in rows])],
         "strain per step")
    return rows


def couetteMesh(runs):
    gr, h, rows, tau = 1.0, 30.0, [], []
    ns = (5, 10, 20, 40, 80, 160)
    for n in ns:
        try:
            case, ts, _ = runCase("couetteTransient", runs / f"cmesh{n}", f"gr={gr}", f"h={h}",
                                         f"n={n}", "strain1=1", "stepsPerStrain=200")
        except RuntimeError as e:   # 160 cells shear-jammed with the cell-centred gradient
            print(f"{n} cells: fails: " + next((ln for ln in str(e).splitlines() if "jammed" in ln), "?"))
            break
        d = readSeries(case, "tauTop", "surfaceFieldValue.dat")
        tau.append(d[-1, 1])
        rows.append([n, d[-1, 1], ts])
    ns = ns[:len(tau)]
    d1, d2 = tau[-3] - tau[-2], tau[-2] - tau[-1]
    if d1 * d2 > 0 and abs(d2) < abs(d1):   # asymptotic: Richardson from the three finest
        p = np.log2(d1 / d2)
        exact = tau[-1] + d2 / (2 ** p - 1)
        how = f"Richardson from the three finest (order {p:.3f})"
    else:
        exact, how = tau[-1], "finest mesh (differences not monotone: Richardson not applicable)"
    err = [abs(t / exact - 1) for t in tau]
    o = orders([1 / n for n in ns], err)
    rows = [[r[0], float(r[1]), e, q, r[2]] for r, e, q in zip(rows, err, o)]
    hd = ["cells", "tau top at strain 1", "err vs reference", "order", "time s"]
    print(" | ".join(hd))
    for r in rows:
        print(f"{r[0]} | {r[1]:.10g} | {r[2]:.3g} | {r[3]:.3g} | {r[4]:.3g}")
    print(f"reference: {how}, tau {exact:.10g}; steady flow-curve value "
          f"{1 + ref.flowCurve(ref.params(), [gr])[0]:.6g}")
    m = [e > 0 for e in err]
    save("couette_mesh", hd, rows, [("top-wall stress, strain 1", [1 / n for n, k in zip(ns, m) if k],
                                     [e for e, k in zip(err, m) if k], [r[4] for r, k in zip(rows, m) if k])],
         "cell size / gap")
    return rows


def channelMesh(runs, G=1.0):
    rows = []
    for n in (10, 20, 40, 80):
        case, ts, _ = runCase("channel", runs / f"chmesh{n}", f"G={G}", f"n={n}")
        c = casecheck.channel(case, G)
        rows.append([n, c["errQ"], c["errU"], ts])
    o = orders([1 / r[0] for r in rows], [r[1] for r in rows])
    rows = [r[:3] + [q, r[3]] for r, q in zip(rows, o)]
    hd = ["cells", "err Q", "err u", "order Q", "time s"]
    table(hd, rows)
    save("channel_mesh", hd, rows, [("Q", [1 / r[0] for r in rows], [r[1] for r in rows], [r[4] for r in rows]),
                                    ("u profile", [1 / r[0] for r in rows], [r[2] for r in rows],
                                     [r[4] for r in rows])], "cell size / 2h")
    return rows


def channelDt(runs, G=1.0):
    spd = (5, 10, 20, 40, 80, 320)
    qT, drift, times, errSteady = [], [], [], []
    for s in spd:
        case, ts, _ = runCase("channel", runs / f"chdt{s}", f"G={G}", "n=40", f"stepsPerDiff={s}")
        m = readSeries(case, "meanU", "volFieldValue.dat")
        tEnd = m[-1, 0]
        tau = tEnd / 12.0                      # nDiff = 12 diffusion times (shearthickening.cases default)
        i = np.argmin(np.abs(m[:, 0] - tau))
        qT.append(m[i, 1])
        c = casecheck.channel(case, G)
        errSteady.append(c["errQ"])
        drift.append(c["drift"])   # per-step change of Q at the end: not steady yet if large
        times.append(ts)
    err = [abs(q / qT[-1] - 1) for q in qT[:-1]]
    dts = [1 / s for s in spd[:-1]]
    o = orders(dts, err)
    rows = [[d, e, q, es, dr, t] for d, e, q, es, dr, t in zip(dts, err, o, errSteady, drift, times)]
    hd = ["dt / tau", "err Q(tau) vs finest", "order", "end err Q vs reference", "end drift per step", "time s"]
    table(hd, rows)
    print(f"finest: {spd[-1]} steps per diffusion time, steady err Q {errSteady[-1]:.3g}")
    save("channel_timestep", hd, rows, [("Q at one diffusion time", dts, err, times[:-1]),
                                        ("steady Q (mesh error)", dts, errSteady[:-1], times[:-1])],
         "dt / diffusion time")
    return rows


if __name__ == "__main__":
    which = sys.argv[1:] or ["couetteDt", "couetteMesh", "channelMesh", "channelDt"]
    runs = OUT / "runs"
    for w in which:
        print(f"== {w}")
        globals()[w](runs)
