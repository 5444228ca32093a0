#!/usr/bin/env python3
"""Benchmark of the Python reference: speed goals and error against wall time.

* a 200-rate steady flow curve and a 500-point reversal curve (median wall time);
* the reversal protocol (gammaDot_r = 0.1, strains 0..2, 500 points) with the
  exact matrix-exponential method against scipy's solve_ivp (RK45, Radau,
  LSODA) over tolerances; the error is the largest relative error in eta_r
  over the curve, measured against the exact solution, the exact solution's
  own error against an independent per-point scipy expm.
Writes output/bench_reference.csv and .png and prints a summary.
"""
import csv
import os
import sys
import time
import numpy as np
from scipy.linalg import expm as scipyExpm
import shearthickening as st
from shearthickening import flows, protocols
from shearthickening.microstructure import operator
from shearthickening.tensors import vec, mat

OUT = os.path.join(os.path.dirname(__file__), "..", "output")


def median_time(fn, repeat=15):
    fn()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts))


def main():
    os.makedirs(OUT, exist_ok=True)
    p = st.Parameters()
    rate = 0.1
    g = np.linspace(0, 2, 500)
    SH = flows.shear().Lhat
    A0 = st.steadyState(-SH, p.phi, p.beta)

    t_fc = median_time(lambda: protocols.flowCurve(p, np.logspace(-3, 2, 200)))
    t_rev = median_time(lambda: protocols.reversal(p, rate, strain=g))

    def eta_from(A):
        L = rate * SH
        E = 0.5 * (L + L.T)
        Ec, _ = st.splitE(E)
        roots, counts = st.solvePi(A, np.broadcast_to(E, A.shape), np.broadcast_to(Ec, A.shape), p)
        from shearthickening.pressure import followBranch
        return protocols.evaluate(A, L, followBranch(roots, counts, p.PiStar), p)["eta_r"]

    exact_eta = protocols.reversal(p, rate, strain=g)["eta_r"]
    # independent check of the exact method: one scipy expm per output point
    M, s = operator(SH, p.phi, p.beta)
    G = np.zeros((7, 7)); G[:6, :6] = M; G[:6, 6] = s
    x0 = np.append(vec(A0), 1.0)
    A_direct = mat(np.array([(scipyExpm(G * t) @ x0)[:6] for t in g]))
    err_exact = float(np.max(np.abs(eta_from(A_direct) - exact_eta) / np.abs(exact_eta)))
    t_exact_micro = median_time(lambda: st.propagate(SH, A0, g, p.phi, p.beta))

    rows = [dict(method="exact", rtol=0.0, error=err_exact, time_micro=t_exact_micro, time_total=t_rev)]
    for method in ("RK45", "Radau", "LSODA"):
        for rtol in 10.0 ** -np.arange(3, 14):
            run = lambda: st.integrateSmooth(lambda t: SH, A0, g, p.phi, p.beta, method=method,
                                             rtol=rtol, atol=rtol * 1e-3)
            try:
                t_micro = median_time(run, repeat=3)
                A = run()
            except RuntimeError:
                continue
            t_total = t_micro + (t_rev - t_exact_micro)  # same pressure and stress evaluation
            err = float(np.max(np.abs(eta_from(A) - exact_eta) / np.abs(exact_eta)))
            rows.append(dict(method=method, rtol=rtol, error=err, time_micro=t_micro, time_total=t_total))
            print(f"  {method:6s} rtol {rtol:.0e}: error {err:.2e}, {t_micro*1e3:8.2f} ms", file=sys.stderr)

    with open(os.path.join(OUT, "bench_reference.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    best = None
    for m in ("RK45", "Radau", "LSODA"):
        ok = [r for r in rows if r["method"] == m and r["error"] <= 1e-8]
        if ok:
            r = min(ok, key=lambda r: r["time_micro"])
            if best is None or r["time_micro"] < best["time_micro"]:
                best = r
    print(f"flow curve, 200 rates:          {t_fc*1e3:.2f} ms (goal < 50 ms)")
    print(f"reversal curve, 500 points:     {t_rev*1e3:.2f} ms (goal < 20 ms)")
    print(f"exact method: microstructure {t_exact_micro*1e3:.3f} ms, eta_r error {err_exact:.1e}")
    if best:
        print(f"best solve_ivp at error <= 1e-8: {best['method']} rtol {best['rtol']:.0e}, "
              f"{best['time_micro']*1e3:.1f} ms: exact is {best['time_micro']/t_exact_micro:.0f}x faster "
              f"(microstructure), {best['time_total']/t_rev:.1f}x (whole protocol incl. pressure solve)")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for m, mk in (("RK45", "o-"), ("Radau", "s-"), ("LSODA", "^-")):
        rr = [r for r in rows if r["method"] == m]
        ax.loglog([r["time_micro"] for r in rr], [max(r["error"], 1e-17) for r in rr], mk, label=m)
    ax.loglog([t_exact_micro], [max(err_exact, 1e-17)], "k*", ms=14, label="exact (expm)")
    ax.axhline(1e-8, color="grey", lw=0.8, ls=":")
    ax.set(xlabel="wall time of the microstructure integration [s]",
           ylabel=r"max relative error in $\eta_r$", title=r"reversal, $\dot\gamma_r$ = 0.1, 500 points")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "bench_reference.png"), dpi=120)


if __name__ == "__main__":
    main()
