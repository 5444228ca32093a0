#!/usr/bin/env python3
"""How much the regularised model (xi relaxing over the strain gammaXi) changes homogeneous
transients: largest relative difference in eta_r against the published model after reversal
and in start-up, beyond a few strains, for several gammaXi and rates; and the steady flow
curve difference. Writes output/regularised_transients.csv and prints the table.
"""
import csv
import numpy as np
import shearthickening as st
from shearthickening import protocols
from studies import ROOT

GAMMA_XI = (0.001, 0.002, 0.005, 0.01)
RATES = (0.01, 0.1, 1.0)
BEYOND = (0.01, 0.05, 0.2)


def maxRel(a, b, sel):
    return float(np.max(np.abs(a[sel] / b[sel] - 1)))


def main():
    out = ROOT / "output"
    out.mkdir(exist_ok=True)
    pub = st.Parameters()
    g = np.concatenate([[0.0], np.logspace(-5, np.log10(5), 2000)])
    rates = np.logspace(-3, 1, 200)
    fc0 = [r["eta_r"] for r in protocols.flowCurve(pub, rates)]
    rows = []
    for gx in GAMMA_XI:
        p = pub.with_(gammaXi=gx)
        fc = [r["eta_r"] for r in protocols.flowCurve(p, rates)]
        dfc = float(np.max(np.abs(np.array(fc) / np.array(fc0) - 1)))
        for gr in RATES:
            for proto in ("reversal", "startup"):
                a = getattr(protocols, proto)(p, gr, strain=g)["eta_r"]
                b = getattr(protocols, proto)(pub, gr, strain=g)["eta_r"]
                r = dict(gammaXi=gx, gammaDot_r=gr, protocol=proto, flowCurve=dfc)
                for s0 in BEYOND:
                    r[f"beyond_{s0:g}"] = maxRel(a, b, g > s0)
                rows.append(r)
                print(f"gammaXi {gx:6g} gammaDot_r {gr:5g} {proto:8s}: flow curve {dfc:.1e}; max |d eta_r|/eta_r "
                      + "  ".join(f"strain>{s0:g}: {r[f'beyond_{s0:g}']:.2e}" for s0 in BEYOND))
    with open(out / "regularised_transients.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
