"""The lid-driven cavity (cases/cavityRegularised, cases/cavity): mesh convergence
of the regularised model's lid force, its time-step dependence, 2 ranks
against serial, and the published model on the same meshes.

    .venv/bin/python studies/cavity/cavity_convergence.py [pu] [mesh] [table] [steady] [dt] [parallel]
                          [published] [render] [fields] [sampling] [irregular] [mapped] [--n 20 40 80] [--end 20] [--dt 0.5]
                          [--map 20:24] [refined] [--levels 2 1] [--families 14:20:28]
                          [--schemes linearUpwind vanAlbada limitedLinear upwind quadraticWall compactStencil] [--reuse]

mesh       the tutorial at fixed ell and deltaT on n x n cells (default 20, 40, 80) to t = end
           (default 20), with nn and xi transported by each of the schemes (default: the
           tutorial's linearUpwind, vanAlbada, limitedLinear 1, upwind; by name only: quadraticWall,
           linearUpwind with wallGradient quadratic, and compactStencil, with stabilisationStencil
           compact); a finished run is kept, a shorter one continued
pu         pressure-velocity settings on 40 x 40 (PISO with 4 to 80 correctors, the
           tutorial's PIMPLE): the Newtonian twin (nu = 450) to t = 10 and the
           regularised tutorial to t = 24 (when its lid force collapses); `twin`: the twin only
table      the lid force Fx at t = end per scheme and mesh, its step-to-step chatter, the
           smallest eigenvalue of nn, the observed order and Richardson value; the series as a PNG
           (--end 10: the same runs at t = 10, output/spatial/cavity/mesh_t10.md)
steady     the tutorial on each mesh (--n, e.g. 20 28 40 57 80; ratio about sqrt(2)) to t = 400 (--end),
           at deltaT 0.5 (--dt: one for all meshes or one per mesh; another deltaT is a run of its
           own, steady<n>_dt<d>, compared with 0.5's in the table); a run cut short or shorter is
           continued from its last write (every 20 time units); then the table:
           the lid force over the last 100 time units, its change over the last 50, Aitken's
           steady value from the points 50 apart and the distance to it, the observed order of
           each consecutive triplet of meshes and its Richardson value (steadytable: the table only,
           of each run as far as it went unless --end)
dt         20 x 20 at deltaT 1, 0.5 (the tutorial's), 0.25, 0.125: the lid force at t = end,
           and 40 x 40 at 0.25 against the mesh run (--reuse: finished runs kept)
parallel   20 x 20 on 2 MPI ranks against serial to t = 10 (largest difference in Fx over time)
published  the published model (cases/cavity with the regularised lid and the
           tutorial's pressure-velocity settings, and as shipped) on the same meshes to t = 10:
           when the ill-posedness diagnostic fires, when |U| passes 10 lid speeds,
           how the run ends
render     pictures of the finest regularised run at t = end and of the published one (pyvista)
fields     the steady runs' last written fields (or t = --end) cell by cell: roots of the pressure
           equation, the strain-free point of the primary vortex and the jumps of f, nn, E, xi between
           neighbouring cells (studies/cavity/cavityfields.py)
irregular  the steady runs in windows of consecutive meshes (--n 11 12 ... 16 20 21 ... 30 40 41 ... 46, to
           t = --end): the irregular part's amplitude per window, its order, the least-squares order by
           the meshes given, and the Eca & Hoekstra uncertainty of families refined by a constant ratio
           (--families 14:20:28:40:56 ..., planar.uncertainty)
sampling   the steady runs of consecutive meshes (--n 20 21 ... 30, to t = --end): the lid force's
           residual from Q + C n^-2 against the unthickened areas and chi along the lid
refined    the tutorial with the box around the strain-free point refined --levels times (default 2;
           a second number: the bottom corners too, that many times), from rest to t = --end, against
           the uniform mesh (--n 20 21 ... 30)
mapped     mesh b started from mesh a's steady state (--map a:b ..., mapFields), to t = --end (default
           400), against b from rest
Output: output/spatial/cavity/ (run directories, PNG figures, a markdown table per study). -h, --help: this text.
The studies live in the package: studies/cavity/cavity.py (the runs), cavitytransient.py
(pu, mesh's table, dt, parallel, published, render), cavitysteady.py (steady, steadytable, irregular)
and cavitysampling.py (fields, sampling, refined, mapped); this script only reads the command line.
"""
import sys

import numpy as np

from studies.cavity import cavity, cavitysampling, cavitysteady, cavitytransient

OPTIONS = ("--n", "--end", "--schemes", "--dt", "--map", "--levels", "--families")
JOBS = ("pu", "twin", "mesh", "table", "dt", "parallel", "steady", "steadytable", "mapped", "sampling", "irregular",
        "refined", "fields", "published", "render")
DEFAULT_JOBS = ["pu", "mesh", "table", "dt", "parallel", "published", "render"]


def parse(args):
    """The jobs in order and each option's values (words after it up to the next option, flag or job
    name: no option takes a job's name as a value)."""
    opt = {k: [] for k in OPTIONS}
    key, todo = None, []
    for a in args:
        if a in opt:
            key = a
        elif a.startswith("--"):   # a flag (--reuse)
            key = None
        elif key and a not in JOBS:
            opt[key].append(a)
        else:
            key = None
            todo.append(a)
    return todo or DEFAULT_JOBS, opt


def jobs(args):
    """Each job name with what it runs (the job functions of cavity, cavitytransient, cavitysteady and
    cavitysampling, given the options)."""
    todo, opt = parse(args)
    ns = [int(x) for x in opt["--n"]] or [20, 40, 80]
    end = float(opt["--end"][0]) if opt["--end"] else 20.0
    schemes = opt["--schemes"] or list(cavity.SCHEMES)
    steadyEnd = float(opt["--end"][0]) if opt["--end"] else cavity.STEADY_END
    dts = [float(x) for x in opt["--dt"]] or [cavity.TUTORIAL_DT]
    dts = dts * len(ns) if len(dts) == 1 else dts   # one deltaT per mesh, or one for all
    tr, st, sa = cavitytransient, cavitysteady, cavitysampling
    run = {"pu": tr.pu, "twin": lambda: tr.pu(False), "mesh": lambda: cavity.mesh(ns, end, schemes),
           "table": lambda: tr.table(ns, end, schemes), "dt": lambda: tr.dt(end, "--reuse" in args),
           "parallel": tr.parallel,
           "steady": lambda: (cavity.steadyRuns(ns, steadyEnd, dts), st.steadyTable(ns, steadyEnd)),
           "steadytable": lambda: st.steadyTable(ns, steadyEnd if opt["--end"] else np.inf),   # all of each run
           "mapped": lambda: sa.mapped([tuple(map(int, m.split(":"))) for m in opt["--map"]], steadyEnd),
           "sampling": lambda: sa.sampling(ns, steadyEnd),
           "irregular": lambda: st.irregular(ns, steadyEnd, [[int(x) for x in f.split(":")] for f in opt["--families"]]),
           "refined": lambda: sa.refined(ns, steadyEnd, *[int(x) for x in opt["--levels"]] or [2]),
           "fields": lambda: sa.fields(ns, float(opt["--end"][0]) if opt["--end"] else None),
           "published": lambda: tr.published(ns), "render": lambda: tr.render(ns, end)}
    assert tuple(run) == JOBS   # parse knows them all
    unknown = [j for j in todo if j not in run]
    if unknown:   # before any job runs: a typo would otherwise stop a long study half way
        sys.exit(f"cavity_convergence.py: unknown job {', '.join(unknown)}; the jobs: {', '.join(run)}")
    return [(j, run[j]) for j in todo]


if __name__ == "__main__":
    if {"-h", "--help"} & set(sys.argv[1:]):
        print(__doc__)
        sys.exit()
    for _, job in jobs(sys.argv[1:]):
        job()
