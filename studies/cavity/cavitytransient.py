"""The lid-driven cavity's transient studies (studies/cavity/cavity_convergence.py; runs:
cavity.py): the lid force at t = end per mesh and transport scheme, the time step, 2 MPI ranks
against serial, the published model on the same meshes, the pressure-velocity settings and the
pictures. Each writes a markdown table to output/spatial/cavity/<study>.md (cavity.md)."""
import shutil

import numpy as np

from studies import planar
from studies.cavity.cavity import (OUT, LID, SCHEMES, SCHEMES_MORE, TUTORIAL, TUTORIAL_DT, endOf, md, minEigenNN,
                     pyplot, runName, runReg)
from studies import CASES
from shearthickening.foamcase import setEntries


def table(ns, end, schemes):
    """Lid force at t = end on every mesh, per scheme: its step-to-step chatter (third
    differences in time, relative to Fx; a smooth transient's are of order dt^3 d3Fx/dt3, small), the
    smallest eigenvalue of nn, the cost, and the observed order with the Richardson value of each
    consecutive triplet of meshes (any ratios)."""
    lines = ["| scheme (nn, xi) | cells | Fx at t = " + f"{end:g}" + " | error against the Richardson value of "
             "the finest three (none there: difference from the finest mesh) | "
             "chatter: largest third difference over the last 5 | smallest eigenvalue of nn | "
             "pimpleFoam [CPU s per step] |", "|---|---|---|---|---|---|---|"]
    notes, series = [], {}
    for scheme in schemes:
        q, rows = [], []
        for n in ns:
            case = OUT / "runs" / runName(n, scheme)
            if scheme == TUTORIAL and not case.exists():   # the steady run: the same run, longer
                case = OUT / "runs" / f"steady{n}"
            t, fx = endOf(case, end)
            series[(scheme, n)] = (t, fx)
            q.append(fx[-1])
            last = t >= t[-1] - 5.0
            chatter = float(np.max(np.abs(np.diff(fx[last], 3))) / abs(fx[-1]))   # a smooth transient: ~0
            rows.append((n, fx[-1], chatter, minEigenNN(case, t[-1]), planar.secondsPerStep(case, t[-1])))
        orders = [(ns[i:i + 3], *planar.observedOrder(q[i:i + 3], n=ns[i:i + 3])) for i in range(len(q) - 2)]
        ref = orders[-1][2] if orders and np.isfinite(orders[-1][2]) else q[-1]
        for n, f, ch, ev, sec in rows:
            lines.append(f"| {scheme} | {n} x {n} | {f:.6g} | {abs(f - ref) / abs(ref):.1e} | {ch:.1e} | "
                         f"{ev:.3g} | {sec:.2g} |")
        notes.append(f"{scheme}: differences " + ", ".join(f"{x:.4g}" for x in np.diff(q)) + "; " + (
            "; ".join(f"{'/'.join(map(str, m))}: " + (f"order {p:.2f}, Richardson value {r:.6g}" if np.isfinite(p)
                                                     else "no order (not monotone)") for m, p, r in orders)
            or "fewer than 3 meshes"))
    md("mesh" if end == 20.0 else f"mesh_t{end:g}", lines + [""] + notes)
    if end != 20.0:   # an earlier time of the same runs: the table only
        return
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for (scheme, n), (t, fx) in series.items():   # colour: mesh; line: scheme
        ax.plot(t, fx, label=f"{scheme}, {n} x {n}", color=f"C{ns.index(n)}",
                ls=("-", "--", ":", "-.", (0, (5, 1)))[list({**SCHEMES, **SCHEMES_MORE}).index(scheme) % 5])
    ax.set(xlabel="t", ylabel="lid force Fx (kinematic)",
           title=f"regularised cavity, gammaXi 0.05, ell 0.1, deltaT {TUTORIAL_DT:g}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "lid_force.png", dpi=120)


def dt(end, reuse=False):
    """20 x 20 at twice the tutorial's deltaT and at 1, 1/2, 1/4 of it: the lid force at t = end
    (or where and why a run stopped), the order in deltaT from the last three. reuse: finished runs kept."""
    rows = []
    for d in (2 * TUTORIAL_DT, TUTORIAL_DT, TUTORIAL_DT / 2, TUTORIAL_DT / 4):
        case, rc, wall, t, fx = runReg(f"dt{d:g}", reuse=reuse, n=20, deltaT=d, endTime=end,
                                       writeInterval=round(10 / d))
        fatal = planar.diagnostic(case, LID)["fatal"] if t[-1] < end * (1 - 1e-9) else None
        rows.append((d, fx[-1], planar.steady(t, fx, 5.0)[1], planar.secondsPerStep(case) * len(t),
                     fatal and f"stops at t = {t[-1] + d:g}: {fatal.split(':')[0]}"))
    lines = [f"| deltaT | lid force Fx at t = {end:g} | change over the last 5 time units | pimpleFoam [CPU s] |",
             "|---|---|---|---|"]
    lines += [f"| {d:g} | {stop or f'{q:.6g}'} | {'' if stop else f'{dr:.1e}'} | {w:.0f} |"
              for d, q, dr, w, stop in rows]
    p, rich = planar.observedOrder([r[1] for r in rows[1:]], r=2)   # deltaT halved each time
    lines.append(f"\norder in deltaT {p:.2f}, extrapolated {rich:.6g}; deltaT {TUTORIAL_DT:g} is "
                 f"{abs(rows[1][1] - rich) / abs(rich):.1e} from it" if np.isfinite(p) else "\nno order in deltaT")
    # the same pair of steps on 40 x 40 (Courant number twice as large): is the time error mesh-independent?
    half = runReg("dt_n40", reuse=reuse, n=40, deltaT=TUTORIAL_DT / 2, endTime=end)[4][-1]
    t, F = planar.force(OUT / "runs" / runName(40))
    full = F[np.flatnonzero(np.isclose(t, end))[0], 0]
    lines.append(f"\n40 x 40: deltaT {TUTORIAL_DT:g} {full:.6g} (mesh run), {TUTORIAL_DT / 2:g} {half:.6g}: "
                 f"{abs(full - half) / abs(half):.1e} apart "
                 f"(20 x 20: {abs(rows[1][1] - rows[2][1]) / abs(rows[2][1]):.1e})")
    md("dt", lines)


def parallel():
    """20 x 20 on 2 MPI ranks against serial to t = 10: the largest difference in Fx over time."""
    _, rc1, w1, t1, f1 = runReg("serial", n=20, endTime=10)
    _, rc2, w2, t2, f2 = runReg("np2", n=20, endTime=10, np_=2)
    d = float(np.max(np.abs(f1 - f2)) / np.max(np.abs(f1)))
    md("parallel", [f"20 x 20, 2 ranks against serial: largest relative difference in Fx over {len(t1)} steps "
                    f"{d:.1e} (serial {w1:.0f} s, 2 ranks {w2:.0f} s)"])


def published(ns):
    """cases/cavity with the tutorial's lid, p-U settings, nn transport and deltaT (so only the model
    differs), and as shipped."""
    lines = ["| cells | setup | ill-posed warning at t (cells) | most cells flagged (smallest Q) | "
             "abs(U) > 10 lid at t | end | Fx at the end |", "|---|---|---|---|---|---|---|"]
    for n in ns:
        for setup in ("tutorial's lid, PIMPLE, linearUpwind, deltaT 0.5", "as shipped (uniform lid, PISO 4)"):
            tag = f"pub{n}" + ("" if setup.startswith("tut") else "shipped")
            case = planar.copy("cavity", OUT / "runs" / tag, n=n, endTime=10)
            if setup.startswith("tut"):   # the tutorial's lid, coupling, transport scheme and deltaT
                for src, f in (("0.orig/U", "0/U"), ("system/fvSolution", "system/fvSolution"),
                               ("system/fvSchemes", "system/fvSchemes")):
                    shutil.copy(CASES / "cavityRegularised" / src, case / f)
                setEntries(case / "system" / "controlDict", {"deltaT": TUTORIAL_DT, "writeInterval": 20})
                # where the diagnostic fires, for the picture
                setEntries(case / "constant" / "turbulenceProperties",
                           {"laminar/shearThickeningCoeffs/writeFields": "(xi f wellPosed)"})
            if not planar.finished(case, 1e-9):   # kept from an earlier call
                planar.run(case)
            d = planar.diagnostic(case, LID)
            fatal = d["fatal"] and (d["fatal"].split(":")[0] + ", t = " + d["fatal"].rsplit("at time", 1)[-1].strip()
                                    if "at time" in d["fatal"] else d["fatal"])
            end = fatal or f"ran to t = {d['lastTime']:g}, max abs(U) {d['UmaxEnd']:.3g}"
            fx = planar.force(case)[1][-1, 0]
            most = d["illPosedMost"]
            most = f"{most[0]} of {most[1]} ({most[2]:.3g})" if most else ""
            lines.append(f"| {n} x {n} | {setup} | {d['illPosedAt']} ({d['illPosedCells']}) | {most} | "
                         f"{d['blowUpAt'] or 'no'} | {end[:80]} | {fx:.5g} |")
    md("published", lines)


PISO = lambda k: {"PIMPLE/nOuterCorrectors": 1, "PIMPLE/nCorrectors": k, "PIMPLE/consistent": "no",  # noqa: E731
                  "relaxationFactors/equations/U": 1, "relaxationFactors/equations/UFinal": 1}


def collapse(t, fx, after=5.0):
    """First time after `after` at which |Fx| falls below half its largest value so far."""
    run = np.maximum.accumulate(np.abs(fx))
    k = np.flatnonzero((t > after) & (np.abs(fx) < 0.5 * run))
    return float(t[k[0]]) if k.size else None


def pu(regularised=True):
    """Pressure-velocity settings on 40 x 40: the Newtonian twin (nu = 450, the thickened
    apparent viscosity; uniform lid, t = 10) and the regularised tutorial (t = 24)."""
    lines = ["| case | coupling | Fx at the end | largest change over the last 5 steps | collapse at t | "
             "pimpleFoam [s per step] |", "|---|---|---|---|---|---|"]
    twin = {"constant/transportProperties": {"nu": 450.0},
            "constant/turbulenceProperties": {"laminar/laminarModel": "Stokes"}}
    setups = [("PISO, nCorrectors 4", PISO(4)), ("PISO, 15", PISO(15)), ("PISO, 30", PISO(30)),
              ("PISO, 80", PISO(80)), ("PIMPLE, SIMPLEC to 1e-6 (tutorial)", {})]
    for kind in ("Newtonian twin", "regularised") if regularised else ("Newtonian twin",):
        for name, e in setups:
            if kind == "Newtonian twin":
                if "80" in name:
                    continue
                case = planar.copy("cavity", OUT / "runs" / f"twin{len(lines)}", n=40, endTime=10)
                shutil.copy(CASES / "cavityRegularised" / "system" / "fvSolution", case / "system" / "fvSolution")
                e = {**e, **twin}
            else:
                if "15" in name:
                    continue
                case = planar.copy("cavityRegularised", OUT / "runs" / f"pu{len(lines)}", n=40, endTime=24)
            files = {k: v for k, v in e.items() if isinstance(v, dict)}          # the twin's files
            files["system/fvSolution"] = {k: v for k, v in e.items() if not isinstance(v, dict)}
            for f, fe in files.items():
                if fe:
                    setEntries(case / f, fe)
            rc, _ = planar.run(case)
            t, F = planar.force(case)
            fx = F[:, 0]
            osc = float(np.max(np.abs(np.diff(fx[-6:]))) / abs(fx[-1]))
            c = collapse(t, fx) if kind == "regularised" else None
            lines.append(f"| {kind} | {name} | {fx[-1]:.6g}{'' if rc == 0 else ' (failed)'} | {osc:.1e} | {c} | "
                         f"{planar.secondsPerStep(case):.2g} |")
    md("pu", lines)


def render(ns, end):
    """Pictures (pyvista) of the finest regularised mesh run to t = end and of the published run on the coarsest."""
    from shearthickening.render import renderPlanar
    done = [n for n in ns if planar.finished(OUT / "runs" / runName(n), end)] or ns
    n = done[-1]   # the finest mesh run to t = end
    renderPlanar(OUT / "runs" / runName(n), OUT / "cavity_regularised.png", time=end,
                 title=f"regularised, {n} x {n}")
    pub = OUT / "runs" / f"pub{ns[0]}"
    if (pub / "log.pimpleFoam").exists():
        renderPlanar(pub, OUT / "cavity_published.png", title=f"published, {ns[0]} x {ns[0]}", logU=True,
                     extra="wellPosed")
