"""The lid-driven cavity's steady state (studies/cavity/cavity_convergence.py steady, steadytable,
irregular; runs: cavity.steadyRuns): the steady lid force per mesh, how settled each run is, the
observed and least-squares orders, and how the irregular part of the steady lid force shrinks with
the mesh. Each writes a markdown table to output/spatial/cavity/<study>.md (cavity.md)."""
import numpy as np

from studies import planar
from studies.cavity.cavity import OUT, TUTORIAL_DT, WINDOW, endOf, md, pyplot, settling, steadyName


def fitLine(ns, q):
    """The order and limit of the least-squares fit Q + C n^-p over all the meshes (planar.fittedOrder)."""
    if len(ns) < 4:   # 3 values fit Q, C and p exactly: no errors (planar.fittedOrder refuses them)
        return (f"least-squares fit Q + C n^-p (order free): none over {len(ns)} mesh{'es' * (len(ns) != 1)} "
                "(three parameters: it needs 4 meshes or more)")
    (p, Q), (dp, dQ), rms = planar.fittedOrder(ns, q)
    U, pu, Qu, sd, D, Fs = planar.uncertainty(ns, q)
    fit = (f"p = {p:.2f} +- {dp:.2f}, Q = {Q:.6g} +- {dQ:.2g} (standard errors), rms residual {rms:.1e} (relative)"
           if np.isfinite(p) else "no order between 0.1 and 20")
    return (f"least-squares fit Q + C n^-p over the {len(ns)} meshes (order free): {fit}; Eca & Hoekstra "
            f"(planar.uncertainty: order {pu:.2f}, safety factor {Fs:g}): finest {q[-1]:.6g} +- {U[-1]:.2g}")


def steadyTable(ns, end):
    """Steady lid force per mesh (each run up to t = end, or as far as it went), how settled it is,
    and the observed order of each consecutive triplet of meshes (any ratio of cells) with its
    Richardson value."""
    cols = [T for T in (400.0, 1000.0) if T < end - WINDOW]   # none on a run shorter than 450
    head = ["cells"] + [f"Fx at t = {T:g}" for T in cols] + [
        "run to t", "Fx there", f"change over the last {WINDOW:g}", f"steady estimate (Aitken, {WINDOW:g} apart)",
        f"the same, {4 * WINDOW:g} apart", "left to it", f"outer iterations per step, first 40 steps, last {WINDOW:g}",
        "steps at the cap", "pimpleFoam [CPU s]"]
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    q = []
    for n in ns:
        case = OUT / "runs" / steadyName(n)
        t, fx = endOf(case, end)
        drift, a, a4, left = settling(t, fx)
        q.append(a)
        to, outer = planar.outerIterations(case)
        at = [fx[int(np.argmin(abs(t - T)))] for T in cols]
        row = [f"{n} x {n}"] + [f"{x:.6g}" for x in at] + [
            f"{t[-1]:g}", f"{fx[-1]:.6g}", f"{drift:.1e}", f"{a:.6g}", f"{a4:.6g}", f"{left:.1e}",
            f"{np.mean(outer[:40]):.0f}, {np.mean(outer[to > t[-1] - WINDOW]):.0f}", f"{int(np.sum(outer >= 300))}",
            f"{planar.cpuSeconds(case):.0f}"]
        lines.append("| " + " | ".join(row) + " |")
        ax[0].plot(t, fx, label=f"{n} x {n}")
        ax[1].semilogy(t, np.abs(fx - a) / abs(a) + 1e-12, label=f"{n} x {n}")
    lines += ["", "| meshes | differences of the steady estimates | observed order | Richardson value |",
              "|---|---|---|---|"]
    for i in range(len(ns) - 2):
        p, rich = planar.observedOrder(q[i:i + 3], n=ns[i:i + 3])
        d = np.diff(q[i:i + 3])
        lines.append(f"| {', '.join(map(str, ns[i:i + 3]))} | {d[0]:.4g}, {d[1]:.4g} | " +
                     (f"{p:.2f} | {rich:.6g} |" if np.isfinite(p) else
                      "none (the differences do not shrink monotonically) | |"))
    lines.append("\n" + fitLine(ns, q))
    for case in sorted((OUT / "runs").glob("steady*_dt*")):   # the same mesh at another deltaT
        n = int(case.name[6:].partition("_")[0])
        if n in ns:
            a = settling(*endOf(case, end))[1]
            ref = q[ns.index(n)]
            lines.append(f"\n{n} x {n} at deltaT {case.name.partition('_dt')[2]}, run to t = "
                         f"{endOf(case, end)[0][-1]:g}: steady estimate {a:.6g}, {abs(a - ref) / abs(ref):.1e} "
                         f"from deltaT {TUTORIAL_DT:g}'s")
    md("steady", lines)
    ax[0].set(xlabel="t", ylabel="lid force Fx", title="regularised cavity, deltaT 0.5, from rest",
              ylim=(1.02 * min(q), 0.98 * max(q)))   # Fx < 0: the approach, not the start-up
    ax[1].set(xlabel="t", ylabel="|Fx - steady estimate| / |steady estimate|", ylim=(1e-8, 1))
    ax[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "steady.png", dpi=120)


def windows(ns):
    """The meshes split into windows of consecutive meshes (at most 2 cells apart)."""
    cut = np.flatnonzero(np.diff(ns) > 2) + 1
    return np.split(np.asarray(ns), cut)


def irregular(ns, end, families=()):
    """How the irregular part of the steady lid force scales with the mesh: the steady runs (each to
    t = end) in windows of consecutive meshes (e.g. 11 to 16, 20 to 30, 40 to 46), the smooth part one
    least-squares fit Q + C n^-2 over all of them; the irregular part per window from the second
    differences of the residuals (planar.zigzag: free of the smooth part whatever its form, which a
    global fit over a wide range of meshes misses by a smooth amount in each window), and the rms
    residual as a check; its order from window to window (log amplitude against log n, least squares
    weighted by the windows' sampling errors, about 1/sqrt(k) in the log for k second differences);
    the least-squares order (planar.fittedOrder) over all meshes and from each window on; the
    numerical uncertainty after Eca & Hoekstra (planar.uncertainty) of each family of meshes refined
    by a constant ratio (families: lists of n), for which that procedure is made."""
    ns = sorted(ns)
    st = [settling(*endOf(OUT / "runs" / steadyName(n), end)) for n in ns]
    q = np.array([x[1] for x in st])
    Q, C, res = planar.fixedOrderFit(ns, q)
    later = len(windows(ns)[0])   # the coarsest window may lie outside the range where n^-2 holds
    res2 = np.r_[np.full(later, np.nan), planar.fixedOrderFit(ns[later:], q[later:])[2]]
    lines = ["| meshes | steady lid force (Aitken, 50 apart; largest change over the last 50) | mean n | "
             "smooth error C n^-2 / Q there | irregular part from second differences (rms, relative) | "
             "rms residual from Q + C n^-2 | the same, the fit without the coarsest window | irregular / smooth |",
             "|---" * 8 + "|"]
    amp, nbar, k = [], [], []
    for w in windows(ns):
        i = [ns.index(m) for m in w]
        nb, z = float(np.mean(w)), planar.zigzag(res[i]) if len(i) > 2 else np.nan
        amp.append((z, np.sqrt(np.mean(res[i] ** 2)), np.sqrt(np.mean(res2[i] ** 2))))
        nbar.append(nb)
        k.append(len(i) - 2)
        smooth = abs(C) * nb ** -2 / abs(Q)
        lines.append(f"| {w[0]} to {w[-1]} ({len(w)}) | " + ", ".join(f"{x:.6g}" for x in q[i]) +
                     f" ({max(st[m][0] for m in i):.0e}) | {nb:.1f} | {smooth:.1e} | {z:.1e} +- {z / np.sqrt(max(k[-1], 1)):.0e} | "
                     f"{amp[-1][1]:.1e} | {amp[-1][2]:.1e} | {z / smooth:.2f} |")
    amp, x, wt = np.array(amp), np.log(nbar), np.sqrt(np.maximum(k, 0))
    ok = np.isfinite(amp[:, 0]) & (wt > 0)
    xm = np.sum(wt[ok] ** 2 * x[ok]) / np.sum(wt[ok] ** 2)
    slope = np.polyfit(x[ok], np.log(amp[ok, 0]), 1, w=wt[ok])[0]
    err = 1 / np.sqrt(np.sum(wt[ok] ** 2 * (x[ok] - xm) ** 2))
    lines.append(f"\nsmooth part: Q + C n^-2 over the {len(ns)} meshes, Q = {Q:.6g}, C = {C:.4g}")
    lines.append(f"order of the irregular part (second differences, from window to window): {-slope:.2f} +- {err:.2f}; "
                 f"of the rms residual: {-np.polyfit(x, np.log(amp[:, 1]), 1)[0]:.2f}")
    if ok.sum() > 2:   # without the coarsest window
        sl, cv = np.polyfit(x[ok][1:], np.log(amp[ok, 0][1:]), 1, w=wt[ok][1:], cov="unscaled")
        lines.append(f"the same from the second window on: {-sl[0]:.2f} +- {np.sqrt(cv[0, 0]):.2f}; of the rms residual "
                     f"from the fit without the coarsest window: {-np.polyfit(x[1:], np.log(amp[1:, 2]), 1)[0]:.2f}")
    lines.append("\nleast-squares order with the order free (planar.fittedOrder), by the meshes it is given, unweighted "
                 "/ weighted by a scatter n^-2 (an irregular part that shrinks like the smooth error):")
    for w in windows(ns):
        i = [m for m in range(len(ns)) if ns[m] >= w[0]]
        if len(i) >= 4:
            m = np.array(ns, float)[i]
            fits = [planar.fittedOrder(m, q[i], sigma) for sigma in (None, m ** -2)]
            lines.append(f"- from {w[0]} cells on ({len(i)} meshes): " + " / ".join(
                f"p = {p:.2f} +- {dp:.2f}, Q = {Qp:.6g} +- {dQp:.2g}, rms residual {rms:.1e}"
                if np.isfinite(p) else "no order between 0.1 and 20" for (p, Qp), (dp, dQp), rms in fits))
    for fam in families:
        if len(fam) < 4:
            lines.append(f"\nEca & Hoekstra uncertainty, meshes {', '.join(map(str, fam))}: none (its free-order fit "
                         "needs 4 meshes or more)")
            continue
        i = [ns.index(m) for m in fam]
        U, p, Qu, sd, D, Fs = planar.uncertainty(fam, q[i])
        lines.append(f"\nEca & Hoekstra uncertainty, meshes {', '.join(map(str, fam))}: least-squares order {p:.2f} " +
                     ("(used)" if 0.5 <= p < 2.1 else "(outside 0.5..2.1: the second-order fit used)") +
                     f", limit {Qu:.6g}, standard deviation of the fit {sd:.3g}, data range {D:.3g}, safety factor "
                     f"{Fs:g}: " + ", ".join(f"{m}: {v:.6g} +- {u:.2g} ({u / abs(v):.1%})" for m, v, u in zip(fam, q[i], U)))
    md("irregular_" + "_".join(map(str, ns)), lines)
