"""Why the lid-driven cavity's steady lid force has no observed order (studies/cavity/cavity_convergence.py
fields, sampling, refined, mapped; the steady runs: cavity.steadyRuns): the written fields cell by cell
(cavityfields), the residual from Q + C n^-2 against how the cells sample the steady state's features,
meshes refined around those features, and meshes started from another mesh's steady state. Each writes
a markdown table to output/spatial/cavity/<study>.md (cavity.md)."""
import re

import numpy as np

from studies.cavity import cavityfields as cf
from studies import planar
from studies.cavity.cavity import OUT, TUTORIAL_DT, endOf, lastWrite, md, pyplot, settling, steadyName
from studies.cavity.cavitysteady import fitLine
from shearthickening.foamcase import run as foamcaseRun


def fields(ns, time=None):
    """The steady fields of each mesh's steady run (its last write, or t = time), cell by cell:
    roots of the pressure equation (the reference's scan; the written Pi must be one of them),
    the response d ln Pi / d ln |Ec| at fixed nn and xi (large near a fold; where f > 0.01: where
    f = 0, in the corner eddies, Pi can be near 0 and its log-derivative large), the strain-free
    point of the primary vortex (E = 0, where the axes of E and the fabric turn) with the
    unthickened hole around it, and the largest jumps between neighbouring cells in the upper half
    (the primary vortex), within 2 cells of a sign change of the shear rate E_xy and elsewhere (2
    cells off the walls): a field resolved on the mesh has jumps that shrink like 1/n; in the lower
    half, the edges of the corner eddies (the strain also vanishes where the wall shear changes sign).
    none: a mesh without such cells or faces (8 x 8 has no strain-free point; a line under the table says so)."""
    lines = ["| cells | t | cells with 1 root (other) | written Pi against the nearest root | largest "
             "d ln Pi / d ln abs(Ec) where f > 0.01 | strain-free point (x, y), to the nearest cell centre [cells] | within 0.1 "
             "of it: smallest f, area with f < 0.5 | upper half, largest jump across a face within 2 cells of "
             "E_xy = 0 / elsewhere: f | nn_xy | E_xy | xi | lower half: largest jump of f |", "|---" * 11 + "|"]
    notes = []
    for n in ns:
        case = OUT / "runs" / steadyName(n)
        T = f"{time:g}" if time else lastWrite(case, "Pi")
        s = cf.state(case, T)
        p = cf.params(case)
        r, counts = cf.roots(s, p)
        Pi = s["Pi"].ravel()
        near = np.nanmin(np.abs(r - Pi[:, None]), axis=1) / np.maximum(np.abs(Pi), 1e-300)
        f = s["f"]
        z = cf.primaryZero(s)
        if z is None:
            notes.append(cf.noZero(s))
            zero = "none | none | "
        else:
            X, Y = np.meshgrid(s["x"], s["y"])
            dist = np.hypot(X - z[0], Y - z[1])
            around = (dist < 0.1) | (dist == dist.min())   # with the nearest cell: below 7 x 7 it may be further
            zero = (f"({z[0]:.4f}, {z[1]:.4f}), {z[2]:.2f} | "
                    f"{f[around].min():.3g}, {np.sum(s['area'][around & (f < 0.5)]):.2e} | ")
        _, faces = cf.nearReversal(s)
        upper = np.broadcast_to((s["y"] > 0.5)[:, None], f.shape)   # the primary vortex; below: corner eddies
        jump = [cf.faceJumps(s, q, faces, upper) for q in (f, s["A"][..., 0, 1], cf.shearRate(s), s["xi"])]
        low = max(np.abs(d)[m].max() for d, m in zip(cf.jumps(f), (upper[:, 1:] == 0, upper[1:] == 0)))
        thick = cf.gain(s, p)[f.ravel() > 0.01]
        lines.append(f"| {n} x {n} | {T} | {int(np.sum(counts == 1))} ({int(np.sum(counts != 1))}) | "
                     f"{np.nanmax(near):.1e} | {_g(np.nanmax(thick) if thick.size else np.nan)} | {zero}" +
                     " | ".join(f"{_g(a)} / {_g(b)}" for a, b in jump) + f" | {low:.3g} |")
    md("fields", lines + ([""] + notes if notes else []))


def _corr(a, b):
    """Correlation over the meshes where both are known (the distance: on those with a strain-free
    point), or what is missing."""
    k = np.isfinite(a) & np.isfinite(b)
    if k.sum() < 3:
        return "none (fewer than 3 meshes with it)"
    return f"{np.corrcoef(a[k], b[k])[0, 1]:+.2f}" + ("" if k.all() else f" ({k.sum()} meshes)")


def _g(v):
    """A table entry: none where the mesh has no such cells or faces (NaN)."""
    return "none" if np.isnan(v) else f"{v:.3g}"


def sampling(ns, end):
    """Steady lid force on consecutive meshes (e.g. 20 to 30 cells, each run from rest to t = end)
    against what the cells make of the steady state's features: the unthickened area (f < 0.5:
    the corner eddies below y = 0.5, the hole around the primary vortex's strain-free point
    above), that point's distance to the nearest cell centre (cavityfields.strainZeros), and
    the contact stiffness chi along the lid (its first row of cells, mean), which the lid force
    follows; the residual of Fx from the least-squares fit Q + C n^-2 (the scheme's order) over
    these meshes and its correlation with each; a figure."""
    p = None
    rows, notes = [], []
    for n in ns:
        case = OUT / "runs" / steadyName(n)
        t, fx = endOf(case, end)
        s = cf.state(case, f"{t[-1]:g}")
        p = p or cf.params(case)
        z = cf.primaryZero(s)
        if z is None:
            notes.append(cf.noZero(s))
            z = np.full(3, np.nan)
        low = np.broadcast_to((s["y"] < 0.5)[:, None], s["f"].shape)
        area = [np.sum(s["area"][(s["f"] < 0.5) & m]) for m in (low, ~low)]
        xiJ = p.xiJ1 - s["f"][-1] * (p.xiJ1 - p.xiJ2)
        chi = np.mean(p.chi0 / (1 - s["xi"][-1] / xiJ) ** 2)
        drift, steady = settling(t, fx)[:2]
        rows.append((n, steady, drift, *area, z[2], chi))
    r = np.array(rows)
    n, q = r[:, 0], r[:, 1]
    if len(ns) < 3:   # two meshes fit Q + C n^-2 exactly: no residual to correlate
        Q, C, res = np.nan, np.nan, np.full(len(ns), np.nan)
    else:
        Q, C, res = planar.fixedOrderFit(n, q)
    lines = ["| cells | steady estimate of Fx (Aitken, 50 apart) | change over the last 50 | difference from the "
             "previous mesh | residual from Q + C n^-2 (relative) | area with f < 0.5, lower half (corner eddies) | "
             "upper half (hole) | strain-free point to the nearest cell centre [cells] | chi along the lid (mean "
             "of the first row) |", "|---" * 9 + "|"]
    for k, (m, a, drift, aLow, aUp, d, chi) in enumerate(rows):
        lines.append(f"| {m:.0f} x {m:.0f} | {a:.6g} | {drift:.1e} | {'' if k == 0 else f'{a - rows[k - 1][1]:+.4g}'} | "
                     f"{'' if np.isnan(res[k]) else f'{res[k]:+.1e}'} | {aLow:.4f} | {aUp:.4f} | "
                     f"{'none' if np.isnan(d) else f'{d:.2f}'} | {chi:.4g} |")
    lines += ([""] + notes) if notes else []
    if len(ns) < 3:
        lines.append(f"\n{len(ns)} mesh{'es' if len(ns) > 1 else ''}: no fit (Q + C n^-2 needs 3 meshes or more)")
    else:
        corr = {name: _corr(res, r[:, c]) for name, c in (("the lower half's unthickened area", 3), ("the hole's", 4),
                                                          ("the distance", 5), ("chi along the lid", 6))}
        lines.append(f"\nfit: Q = {Q:.6g}, C = {C:.4g}; residuals {np.std(res):.1e} (rms, relative); "
                     "correlation of the residual with " + ", ".join(f"{k} {v}" for k, v in corr.items()))
        lines.append("\n" + fitLine(n, q))
    md("sampling", lines)
    fig, ax = pyplot().subplots(1, 2, figsize=(10, 3.6))
    ax[0].plot(n, q, "o-", label="steady lid force")
    nf = np.linspace(n.min(), n.max(), 100)
    if np.isfinite(Q):
        ax[0].plot(nf, Q + C * nf ** -2, "--", label="Q + C n^-2 (least squares)")
    ax[0].set(xlabel="cells n", ylabel="Fx", title="regularised cavity, steady, deltaT 0.5")
    ax[0].legend(fontsize=7)
    ax[1].plot(r[:, 4], res, "o")
    for m, x, y in zip(n, r[:, 4], res):
        ax[1].annotate(f"{m:.0f}", (x, y), fontsize=7)
    ax[1].set(xlabel="area with f < 0.5 in the upper half (the hole at the strain-free point)",
              ylabel="residual of Fx (relative)")
    fig.tight_layout()
    fig.savefig(OUT / "sampling.png", dpi=120)


# the box around the primary vortex's strain-free point (0.44 to 0.48, 0.75 to 0.77 on 20 to 67 cells) and
# the hole along E_xy = 0 next to it, refined by 2 per level in x and y (refineMesh: split hexes)
HOLE_BOX = ((0.30, 0.66, -1.0), (0.62, 0.86, 1.0))
# the bottom corners: the fronts of f between the corner eddies and the primary vortex, from the
# eddies' separation points on the bottom wall (x about 0.22 and 0.79) to the side walls (y about 0.25)
CORNER_BOXES = (((0.0, 0.0, -1.0), (0.36, 0.36, 1.0)), ((0.64, 0.0, -1.0), (1.0, 0.36, 1.0)))
REFINE_MESH_DICT = """FoamFile { version 2.0; format ascii; class dictionary; object refineMeshDict; }
set hole;
coordinateSystem global;
globalCoeffs { tan1 (1 0 0); tan2 (0 1 0); }
directions (tan1 tan2);
useHexTopology yes;
geometricCut no;
writeMesh no;
"""


def refinedName(n, levels, corners=0):
    return f"refined{n}_l{levels}" + (f"_c{corners}" if corners else "")


def refined(ns, end, levels=2, corners=0):
    """The tutorial on n x n cells with the box around the strain-free point (HOLE_BOX) refined
    `levels` times (cell size h / 2^levels there, hanging faces at its edge), from rest to t = end
    (continued if shorter): if the lid force's irregular part is the hole's sampling, it shrinks
    against the uniform meshes' (sampling); the same table and fit. corners: the bottom corners
    (CORNER_BOXES) refined that many times as well."""
    for n in ns:
        case = OUT / "runs" / refinedName(n, levels, corners)
        if not planar.finished(case, 1e-9):
            planar.copy("cavityRegularised", case, n=n, endTime=end, writeInterval=round(20 / TUTORIAL_DT))
            (case / "system" / "refineMeshDict").write_text(REFINE_MESH_DICT)
            foamcaseRun("blockMesh > log.blockMesh 2>&1", case)
            for k in range(max(levels, corners)):
                boxes = ([HOLE_BOX] if k < levels else []) + (list(CORNER_BOXES) if k < corners else [])
                (case / "system" / "topoSetDict").write_text(
                    "FoamFile { version 2.0; format ascii; class dictionary; object topoSetDict; }\n"
                    "actions ( { name hole; type cellSet; action new; source boxToCell; boxes ("
                    + " ".join(f"({lo[0]} {lo[1]} {lo[2]}) ({hi[0]} {hi[1]} {hi[2]})" for lo, hi in boxes)
                    + "); } );\n")
                foamcaseRun(f"topoSet > log.topoSet{k} 2>&1 && refineMesh -overwrite > log.refineMesh{k} 2>&1", case)
            foamcaseRun("nice -n 10 pimpleFoam > log.pimpleFoam 2>&1", case, check=False, timeout=36000)
        elif not planar.finished(case, end):
            planar.resume(case, end, timeout=36000)
    lines = ["| cells | uniform mesh: steady lid force | refined around the hole | apart (relative) | cells of the refined mesh |",
             "|---|---|---|---|---|"]
    q, qu = [], []
    for n in ns:
        a = settling(*endOf(OUT / "runs" / refinedName(n, levels, corners), end))[1]
        u = OUT / "runs" / steadyName(n)
        b = settling(*endOf(u, end))[1] if planar.finished(u, 1e-9) else float("nan")
        q.append(a)
        qu.append(b)
        owner = (OUT / "runs" / refinedName(n, levels, corners) / "constant" / "polyMesh" / "owner").read_text()
        cells = int(re.search(r"nCells:\s*(\d+)", owner).group(1))
        lines.append(f"| {n} x {n} | {b:.6g} | {a:.6g} | {(a - b) / abs(b):+.1e} | {cells} |")
    for name, v in (("uniform", np.array(qu)),
                    (f"refined {levels} levels" + (f", corners {corners}" if corners else ""), np.array(q))):
        if np.all(np.isfinite(v)) and len(v) > 2:
            Q, C, res = planar.fixedOrderFit(ns, v)
            lines.append(f"\n{name}: fit Q + C n^-2: Q = {Q:.6g}, C = {C:.4g}, residuals "
                         f"{np.std(res):.1e} rms (relative)")
    for i in range(len(ns) - 2):   # observed order of each consecutive triplet of the refined meshes
        p, rich = planar.observedOrder(q[i:i + 3], n=ns[i:i + 3])
        lines.append(f"\nrefined {', '.join(map(str, ns[i:i + 3]))}: differences "
                     f"{q[i + 1] - q[i]:.4g}, {q[i + 2] - q[i + 1]:.4g}; " +
                     (f"order {p:.2f}, Richardson value {rich:.6g}" if np.isfinite(p) else "no order (not monotone)"))
    md(f"refined_l{levels}" + (f"_c{corners}" if corners else "") + "_" + "_".join(map(str, ns)), lines)


def mapped(pairs, end):
    """Mesh b started from mesh a's steady state (mapFields -consistent from a's last write: U, p,
    nn, xi and Pi, whose old value picks the branch; the last step's restart state Pi_0 and dnnds
    dropped), run at the tutorial's deltaT to t = end (continued if shorter): does it settle
    where b settles from rest? pairs: (a, b), ..."""
    lines = ["| start | run to t | Fx at t = 20 | Fx there | change over the last 50 | steady estimate (Aitken, "
             "50 apart) | the same, 200 apart | from rest (steady run of the mesh) | apart | pimpleFoam [CPU s] |",
             "|---" * 10 + "|"]
    for a, b in pairs:
        case = OUT / "runs" / f"mapped{a}to{b}"
        if not planar.finished(case, 1e-9):
            src = OUT / "runs" / steadyName(a)
            T = lastWrite(src)
            planar.copy("cavityRegularised", case, n=b, endTime=end, writeInterval=round(20 / TUTORIAL_DT))
            foamcaseRun("blockMesh > log.blockMesh 2>&1", case)
            foamcaseRun(f"mapFields {src} -consistent -sourceTime {T} > log.mapFields 2>&1", case)
            for f in ("Pi_0", "dnnds"):
                (case / "0" / f).unlink(missing_ok=True)
            planar.run(case, timeout=36000)
        elif not planar.finished(case, end):
            planar.resume(case, end, timeout=36000)
        t, fx = endOf(case, end)
        drift, q, q4, _ = settling(t, fx)
        rest = OUT / "runs" / steadyName(b)
        ref = settling(*endOf(rest, np.inf))[1] if planar.finished(rest, 1e-9) else float("nan")
        f20 = fx[int(np.argmin(abs(t - 20)))]
        lines.append(f"| {a} x {a} -> {b} x {b} | {t[-1]:g} | {f20:.6g} | {fx[-1]:.6g} | {drift:.1e} | {q:.6g} | "
                     f"{q4:.6g} | {ref:.6g} | {abs(q - ref) / abs(ref):.1e} | {planar.cpuSeconds(case):.0f} |")
    md("mapped", lines)
