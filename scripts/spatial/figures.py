"""Couette stress-strain curves and channel profiles against the reference, and
the cost against a Newtonian fluid of the same apparent viscosity (channel).

    .venv/bin/python scripts/spatial/figures.py      -> output/spatial/*.png
"""
import sys
from pathlib import Path
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
sys.path.insert(0, str(Path(__file__).resolve().parent))
import foamio, couette_check, channel_check  # noqa: E402

OUT = foamio.ROOT / "output" / "spatial"
OUT.mkdir(parents=True, exist_ok=True)

fig, ax = plt.subplots(figsize=(6, 4))
for gr in (0.01, 0.1, 1):
    case, ts, _ = foamio.runCase("couetteTransient", OUT / "runs" / f"couette_gr{gr}", f"gr={gr}",
                                 "strain1=1", "strain2=1", "n=10")
    c = couette_check.compare(case, gr, 1, 1)
    eta = np.abs(c["tau"]) / gr - 1
    ax.semilogy(c["strain"], eta, lw=2, label=f"pimpleFoam, gr={gr}")
    ax.semilogy(c["strain"], np.abs(c["ref"]) / gr - 1, "k--", lw=1)
    print(f"couette gr={gr}: errStart {c['errStart']:.2e} errRev {c['errRev']:.2e} solver {ts:.2f} s")
ax.set_xlabel("strain (reversal at 1)"); ax.set_ylabel("eta_r from wall stress"); ax.legend()
ax.set_title("Couette start-up and reversal (dashed: reference)")
fig.tight_layout(); fig.savefig(OUT / "couette_stress_strain.png", dpi=120)

fig, ax = plt.subplots(figsize=(6, 4))
for G in (0.1, 0.3, 1.0):
    case, ts, _ = foamio.runCase("channel", OUT / "runs" / f"channel_G{G}", f"G={G}", "n=40")
    c = channel_check.compare(case, G)
    ax.plot(c["U"] / c["uRef"].max(), c["y"], "o", ms=3, label=f"G={G}")
    ax.plot(c["uRef"] / c["uRef"].max(), c["y"], "k-", lw=0.8)
    # Newtonian twin with the apparent viscosity giving the same flow rate
    nuApp = 2 * G / (3 * c["Q"])  # Q = 2 G h^3 / (3 nu)
    nc, tn, _ = foamio.runCase("channel", OUT / "runs" / f"channelNewt_G{G}", f"G={G}", "n=40",
                               "model=Stokes", f"nu={nuApp}")
    cn = channel_check.compare(nc, G)
    print(f"channel G={G} n=40: errQ {c['errQ']:.2e}, solver {ts:.2f} s; Newtonian nu={nuApp:.3g}: "
          f"{tn:.2f} s, Q/Q_model {cn['Q'] / c['Q']:.4f}, cost ratio {ts / tn:.2f}")
ax.set_xlabel("u / u_centre(reference)"); ax.set_ylabel("y"); ax.legend()
ax.set_title("Channel steady profiles (lines: inverted flow curve)")
fig.tight_layout(); fig.savefig(OUT / "channel_profiles.png", dpi=120)
