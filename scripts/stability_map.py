#!/usr/bin/env python3
"""Stability and accuracy map of the homogeneous driver (issue: stress-test numerical stability).

Sweeps beta, phi, gammaDot_r, strain per step, protocol (start-up, steady,
reversal) and integration choice, with the jamming points given as volume
fractions (those that give the paper's xiJ at beta = 50: 0.6467, 0.5732), so
they move with beta; every run is a one-cell OpenFOAM case
compared with the Python reference. Records per run: finished or stopped
(with the first line of the fatal message), NaN/inf in the output, the
smallest eigenvalue of nn over the run, the largest relative error in eta_r
against the reference (where the reference finishes too) and the wall time.
Writes output/stability/stability_map.csv and two PNG maps.

  scripts/stability_map.py            the full sweep (about 2400 runs)
  scripts/stability_map.py --quick    a coarse subset (used by the tests' choice of cases)
  scripts/stability_map.py --couette  a coarse plane Couette sweep (pimpleFoam, 108 runs)
"""
import argparse
import csv
import itertools
import re
import shutil
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
import numpy as np
import shearthickening as st
from shearthickening import protocols
from shearthickening.pressure import JammingError
from shearthickening.foamcase import ROOT, homogeneousCase, run, readCsv, shearL

# the volume fractions at which beta = 50 gives the paper's xiJ1 = 0.88, xiJ2 = 0.78, so that phi = 0.57
# lies on the S-shaped flow curve just below frictional jamming and 0.575, 0.6 above it for every beta
PHIJ1, PHIJ2 = 0.88 / st.xiSteadyShear(1.0, 50.0), 0.78 / st.xiSteadyShear(1.0, 50.0)
NN = ["nn_xx", "nn_xy", "nn_xz", "nn_yy", "nn_yz", "nn_zz"]
FULL = dict(beta=(3.5, 5.0, 50.0, 500.0), phi=(0.40, 0.56, 0.57, 0.575, 0.60),
            gr=(1e-4, 1e-2, 1e-1, 1.0, 1e2), ds=(1e-3, 1e-2, 0.1, 1.0, 10.0),
            protocol=("startup", "steady", "reversal"), integration=("exact", "implicit"))
QUICK = dict(beta=(3.5, 500.0), phi=(0.40, 0.56, 0.60), gr=(1e-2, 1.0), ds=(1e-2, 1.0, 10.0),
             protocol=("startup", "reversal"), integration=("exact", "implicit"))


def setup(cfg):
    """Segments, initial nn and steady flag of one configuration."""
    gr, ds = cfg["gr"], cfg["ds"]
    # jamming points from volume fractions, so that they move with beta as in the paper
    p = st.Parameters(phi=cfg["phi"], beta=cfg["beta"], phiJ1=PHIJ1, phiJ2=PHIJ2)
    if cfg["protocol"] == "startup":
        segs, A0, steady = [(max(5.0, ds) / gr, shearL(gr))], protocols.isotropicState(p), False
    elif cfg["protocol"] == "steady":
        segs, A0, steady = [(max(1.0, ds) / gr, shearL(gr))], None, True
    else:
        segs, A0, steady = [(max(1.0, ds) / gr, shearL(-gr)), (max(3.0, ds) / gr, shearL(gr))], None, True
    if steady:
        A0 = st.steadyState(segs[0][1], p.phi, p.beta)
    return p, segs, A0, steady


def one(cfg, tmp, mesh):
    p, segs, A0, steady = setup(cfg)
    dt = cfg["ds"] / cfg["gr"]
    case = homogeneousCase(Path(tmp) / f"c{cfg['id']}", segs, dt, cfg["integration"],
                           nn0=A0[[0, 0, 0, 1, 1, 2], [0, 1, 2, 1, 2, 2]], steady=steady,
                           coeffs={"beta": cfg["beta"], "phi": cfg["phi"], "xiJ1": None, "xiJ2": None,
                                   "phiJ1": repr(PHIJ1), "phiJ2": repr(PHIJ2)})
    shutil.copytree(mesh, case / "constant" / "polyMesh")
    t0 = time.perf_counter()
    r = run("shearThickeningHomogeneousFoam > log.run 2>&1", case, check=False)
    wall = time.perf_counter() - t0
    log = (case / "log.run").read_text(errors="replace")
    out = dict(cfg, finished=int(r.returncode == 0), message="", reference="", nan=0, min_eig_nn=np.nan,
               error=np.nan, wall_s=round(wall, 3))
    if r.returncode != 0:
        msg = log.split("FOAM FATAL", 1)[1].split("\n")[1:3] if "FOAM FATAL" in log else \
            [l for l in log.splitlines() if l.strip()][-1:]
        out["message"] = " ".join(m.strip() for m in msg)[:160] or f"exit {r.returncode}"
    if r.returncode != 0:  # does the reference stop too?
        try:
            protocols.history(p, segs, A0, [int(round(d / dt)) for d, _ in segs])
            out["reference"] = "finishes"
        except JammingError:
            out["reference"] = "jams"
    csvp = case / "postProcessing" / "homogeneous.csv"
    if csvp.exists() and csvp.stat().st_size > 0:
        try:
            res = readCsv(csvp)
            vals = np.concatenate([np.atleast_1d(v) for v in res.values()])
            out["nan"] = int(not np.all(np.isfinite(vals)))
            A = st.tensors.mat(np.stack([res[c] for c in NN], 1))
            out["min_eig_nn"] = float(np.linalg.eigvalsh(A).min())
            if r.returncode == 0:
                try:
                    ref = protocols.history(p, segs, A0, [int(round(d / dt)) for d, _ in segs])
                    k = np.rint(res["time"] / dt).astype(int)
                    kr = np.rint(ref["time"] / dt).astype(int)
                    _, i_f, i_r = np.intersect1d(k, kr, return_indices=True)
                    er = ref["eta_r"][i_r]
                    out["error"] = float(np.max(np.abs(res["eta_r"][i_f] - er) /
                                                np.maximum(np.abs(er), 1e-9 * np.abs(er).max())))
                    out["reference"] = "finishes"
                except JammingError:
                    out["reference"] = "jams"
        except ValueError:
            out["nan"] = 1  # unreadable numbers
    shutil.rmtree(case, ignore_errors=True)
    return out


def sweep(grid, jobs=2, progress=True):
    keys = list(grid)
    cfgs = [dict(zip(keys, v), id=i) for i, v in enumerate(itertools.product(*grid.values()))]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        mesh = Path(tmp) / "mesh"
        base = homogeneousCase(Path(tmp) / "base", [(1.0, shearL(1.0))], 0.1)
        run("blockMesh > log.blockMesh 2>&1", base)
        shutil.copytree(base / "constant" / "polyMesh", mesh)
        with ThreadPoolExecutor(jobs) as ex:
            for n, row in enumerate(ex.map(lambda c: one(c, tmp, mesh), cfgs), 1):
                rows.append(row)
                if progress and (n % 25 == 0 or n == len(cfgs)):
                    print(f"\r{n}/{len(cfgs)} runs", end="", file=sys.stderr, flush=True)
    if progress:
        print(file=sys.stderr)
    return rows


GUARD = "Implicit integration step too large at cell"  # the library's accuracy guard for implicit


def classify(r):
    if r["nan"]:
        return "NaN or inf"
    if r["message"].startswith(GUARD):
        return "accuracy stop"
    if r["finished"] != (r["reference"] == "finishes"):
        return "disagrees with reference"
    if not r["finished"]:
        return "clear stop" if r["message"] and "FOAM" not in r["message"][:4] and "exit" not in r["message"] \
            else "crash"
    return "finished"


COUETTE = dict(beta=(3.5, 50.0, 500.0), phi=(0.40, 0.56, 0.60), gr=(0.01, 1.0), ds=(0.01, 0.1, 1.0),
               integration=("exact", "implicit"))


def oneCouette(cfg, tmp):
    """Plane Couette (pimpleFoam, 20 cells) from rest and nn = 0 to strain 10: the wall stress
    against the homogeneous start-up of the same parameters."""
    from shearthickening.foamcase import couetteCase, wallShearStress, setEntry
    p = st.Parameters(phi=cfg["phi"], beta=cfg["beta"], phiJ1=PHIJ1, phiJ2=PHIJ2)
    case = couetteCase(Path(tmp) / f"u{cfg['id']}", cfg["gr"], strainPerStep=cfg["ds"],
                       integration=cfg["integration"])
    tp = case / "constant" / "turbulenceProperties"
    for k, v in (("beta", cfg["beta"]), ("phi", cfg["phi"])):
        setEntry(tp, k, v)
    from shearthickening.foamcase import removeEntry, addCoeff
    removeEntry(tp, "xiJ1"); removeEntry(tp, "xiJ2")
    addCoeff(tp, f"phiJ1 {PHIJ1!r}; phiJ2 {PHIJ2!r};")
    t0 = time.perf_counter()
    r = run("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.run 2>&1", case, check=False)
    wall = time.perf_counter() - t0
    log = (case / "log.run").read_text(errors="replace") if (case / "log.run").exists() else ""
    out = dict(cfg, case="couette", finished=int(r.returncode == 0), message="", reference="", nan=0,
               min_eig_nn=np.nan, error=np.nan, wall_s=round(wall, 3))
    if r.returncode != 0:
        out["message"] = (" ".join(l.strip() for l in log.split("FOAM FATAL", 1)[1].split("\n")[1:3])[:160]
                          if "FOAM FATAL" in log else "exit %d" % r.returncode)
    out["nan"] = int("nan" in log.lower().replace("nonan", ""))
    try:
        # low Reynolds number: the gap is homogeneous once momentum has diffused, so the reference is
        # the homogeneous start-up from nn = 0 at strain 10 (not the flow curve: at beta = 3.5 the
        # structure is still relaxing there)
        ref = protocols.startup(p, cfg["gr"], strain=np.array([0.0, 10.0]), A0=np.zeros((3, 3)))
        out["reference"] = "finishes"
        if r.returncode == 0:
            tau = wallShearStress(case)["top"][1][-1, 0]
            want = cfg["gr"] * (1 + ref["eta_r"][-1])
            out["error"] = float(abs(tau - want) / want)
    except JammingError:
        out["reference"] = "jams"
    except Exception as e:  # a missing output file is a failure of the run, reported as such
        out["message"] = out["message"] or f"no output: {e}"[:160]
    shutil.rmtree(case, ignore_errors=True)
    return out


def sweepCouette(grid, jobs=2, progress=True):
    keys = list(grid)
    cfgs = [dict(zip(keys, v), id=i, protocol="startup") for i, v in enumerate(itertools.product(*grid.values()))]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        with ThreadPoolExecutor(jobs) as ex:
            for n, row in enumerate(ex.map(lambda c: oneCouette(c, tmp), cfgs), 1):
                rows.append(row)
                if progress:
                    print(f"\rCouette {n}/{len(cfgs)} runs", end="", file=sys.stderr, flush=True)
    if progress:
        print(file=sys.stderr)
    return rows


def plots(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    prots = sorted({r["protocol"] for r in rows})
    integs = sorted({r["integration"] for r in rows})
    grs = sorted({r["gr"] for r in rows})
    dss = sorted({r["ds"] for r in rows})
    fig, axes = plt.subplots(len(integs), len(prots), figsize=(3.8 * len(prots) + 1, 3.2 * len(integs)),
                             squeeze=False, layout="constrained")
    for i, integ in enumerate(integs):
        for j, prot in enumerate(prots):
            ax = axes[i, j]
            E = np.full((len(grs), len(dss)), np.nan)
            for r in rows:
                if (r["integration"], r["protocol"], r["phi"], r["beta"]) == (integ, prot, 0.56, 50.0):
                    E[grs.index(r["gr"]), dss.index(r["ds"])] = np.log10(max(r["error"], 1e-16))
            im = ax.imshow(E, origin="lower", cmap="viridis", vmin=-15, vmax=0, aspect="auto")
            ax.set_xticks(range(len(dss)), [f"{d:g}" for d in dss])
            ax.set_yticks(range(len(grs)), [f"{g:g}" for g in grs])
            ax.set(xlabel="strain per step", ylabel=r"$\dot\gamma_r$", title=f"{integ}, {prot}")
    fig.colorbar(im, ax=axes, label=r"log$_{10}$ max rel. error in $\eta_r$ ($\phi$=0.56, $\beta$=50)")
    fig.savefig(out / "accuracy_map.png", dpi=110)
    plt.close(fig)

    phis = sorted({r["phi"] for r in rows})
    betas = sorted({r["beta"] for r in rows})
    fig, ax = plt.subplots(figsize=(6.4, 4))
    F = np.zeros((len(betas), len(phis)))
    for b, ph in itertools.product(betas, phis):
        rr = [r for r in rows if r["beta"] == b and r["phi"] == ph]
        ex = [r for r in rr if r["integration"] == "exact"]
        F[betas.index(b), phis.index(ph)] = np.mean([classify(r) == "finished" for r in ex])
        jam = sum(classify(r) == "clear stop" for r in rr)
        acc = sum(classify(r) == "accuracy stop" for r in rr)
        bad = sum(classify(r) in ("crash", "NaN or inf", "disagrees with reference") for r in rr)
        ax.text(phis.index(ph), betas.index(b), f"{jam} jammed\n{acc} implicit guard\n{bad} bad", ha="center",
                va="center", fontsize=6.5, color="w" if F[betas.index(b), phis.index(ph)] < 0.5 else "k")
    im = ax.imshow(F, origin="lower", cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(phis)), [f"{x:g}" for x in phis])
    ax.set_yticks(range(len(betas)), [f"{x:g}" for x in betas])
    ax.set(xlabel=r"$\phi$", ylabel=r"$\beta$",
           title="colour: fraction of exact runs that finish; text: stops (both integrations)")
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(out / "stability_map.png", dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--couette", action="store_true", help="the coarse plane Couette sweep instead")
    a = ap.parse_args()
    if a.couette:
        out = ROOT / "output" / "stability"
        out.mkdir(parents=True, exist_ok=True)
        t0 = time.perf_counter()
        rows = sweepCouette(COUETTE, a.jobs)
        with open(out / "stability_couette.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        kinds = {}
        for r in rows:
            k = "finished" if r["finished"] and not r["nan"] else ("stop: " + r["message"][:60] if r["message"] else "failed")
            kinds[k] = kinds.get(k, 0) + 1
        print(f"{len(rows)} Couette runs in {time.perf_counter() - t0:.0f} s")
        for k, v in sorted(kinds.items(), key=lambda x: -x[1]):
            print(f"{v:4d} x {k}")
        for r in rows:
            print(f"beta {r['beta']:5g} phi {r['phi']:.3f} gr {r['gr']:5g} ds {r['ds']:5g} {r['integration']:8s} "
                  f"finished {r['finished']} ref {r['reference']:8s} error {r['error']:.1e} {r['wall_s']:6.2f} s "
                  f"{r['message'][:50]}")
        return
    out = ROOT / "output" / "stability"
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows = sweep(QUICK if a.quick else FULL, a.jobs)
    with open(out / "stability_map.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    plots(rows, out)
    kinds = {}
    for r in rows:
        kinds[classify(r)] = kinds.get(classify(r), 0) + 1
    print(f"{len(rows)} runs in {time.perf_counter() - t0:.0f} s: " + ", ".join(f"{v} {k}" for k, v in kinds.items()))
    for r in rows:
        if classify(r) in ("crash", "NaN or inf", "disagrees with reference"):
            print("BAD", {k: r[k] for k in ("beta", "phi", "gr", "ds", "protocol", "integration", "message")})
    msgs = {}
    for r in rows:
        if r["message"]:
            m = re.sub(r"[-+]?\d[\d.eE+-]*", "#", r["message"])[:90]  # group by wording
            msgs[m] = msgs.get(m, 0) + 1
    for m, n in sorted(msgs.items(), key=lambda x: -x[1])[:8]:
        print(f"{n:5d} x {m}")
    ex = [r for r in rows if r["integration"] == "exact" and r["finished"] and np.isfinite(r["error"])]
    if ex:
        print(f"exact: largest error over finished runs {max(r['error'] for r in ex):.1e}")


if __name__ == "__main__":
    main()
