"""The stability and accuracy map: one-cell OpenFOAM runs of the homogeneous
driver (and plane Couette runs of pimpleFoam) over beta, phi, gammaDot_r,
strain per step, protocol and integration, each against the reference.

sweep(grid) runs the one-cell cases, classify(row) names the outcome;
sweepCouette(grid) the Couette runs.  studies/stability/stability_map.py writes the maps,
pytests/test_stability.py runs QUICK.
"""
import itertools
import shutil
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
import numpy as np
from shearthickening import protocols
from shearthickening.params import Parameters
from shearthickening.microstructure import steadyState, xiSteadyShear
from shearthickening.pressure import JammingError
from shearthickening.tensors import mat
from shearthickening.foamcase import (homogeneousCase, couetteCase, run, readCsv, shearL, wallShearStress, setEntry,
                       removeEntry, addCoeff)

# the volume fractions at which beta = 50 gives the paper's xiJ1 = 0.88, xiJ2 = 0.78, so that phi = 0.57
# lies on the S-shaped flow curve just below frictional jamming and 0.575, 0.6 above it for every beta
PHIJ1, PHIJ2 = 0.88 / xiSteadyShear(1.0, 50.0), 0.78 / xiSteadyShear(1.0, 50.0)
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
    p = Parameters(phi=cfg["phi"], beta=cfg["beta"], phiJ1=PHIJ1, phiJ2=PHIJ2)
    if cfg["protocol"] == "startup":
        segs, A0, steady = [(max(5.0, ds) / gr, shearL(gr))], protocols.isotropicState(p), False
    elif cfg["protocol"] == "steady":
        segs, A0, steady = [(max(1.0, ds) / gr, shearL(gr))], None, True
    else:
        segs, A0, steady = [(max(1.0, ds) / gr, shearL(-gr)), (max(3.0, ds) / gr, shearL(gr))], None, True
    if steady:
        A0 = steadyState(segs[0][1], p.phi, p.beta)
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
            A = mat(np.stack([res[c] for c in NN], 1))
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
    p = Parameters(phi=cfg["phi"], beta=cfg["beta"], phiJ1=PHIJ1, phiJ2=PHIJ2)
    case = couetteCase(Path(tmp) / f"u{cfg['id']}", cfg["gr"], strainPerStep=cfg["ds"],
                       integration=cfg["integration"])
    tp = case / "constant" / "turbulenceProperties"
    for k, v in (("beta", cfg["beta"]), ("phi", cfg["phi"])):
        setEntry(tp, k, v)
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
