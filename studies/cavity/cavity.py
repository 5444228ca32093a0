"""The lid-driven cavity study's runs (studies/cavity/cavity_convergence.py): the tutorial
cases/cavityRegularised copied to output/spatial/cavity/runs/<name> with entries changed, run or
continued, and read back; the study's tables are in cavitytransient (the lid force at t = 20, time
step, parallel, published model, pressure-velocity settings), cavitysteady (the steady state and its
order) and cavitysampling (why there is no order: fields, sampling, refined and mapped meshes).

    from studies.cavity import cavity
    case = cavity.runReg("mesh20", n=20, endTime=20)[0]
    t, fx = cavity.endOf(case, 20)
"""
import re
from pathlib import Path

import numpy as np

from studies import planar
from studies import ROOT
from shearthickening.foamcase import setEntry, readField

OUT = ROOT / "output" / "spatial" / "cavity"
LID = 0.1

# transport of nn and xi: the tutorial's (first), and the schemes it is compared with
# ({f}: the field's name)
SCHEMES = {"linearUpwind": "Gauss linearUpwind grad({f})", "vanAlbada": "Gauss vanAlbada",
           "limitedLinear": "Gauss limitedLinear 1", "upwind": "Gauss upwind"}
TUTORIAL = next(iter(SCHEMES))
TUTORIAL_DT = 0.5
# variants by name only (--schemes quadraticWall compactStencil): the tutorial's transport with
# entries of the model changed, for the mesh study: the second-order wall gradient, and the
# stabilisation pair's explicit side from the face gradient (cancels the implicit side exactly)
VARIANTS = {"quadraticWall": {"wallGradient": "quadratic"},
            "compactStencil": {"stabilisationStencil": "compact"}}
SCHEMES_MORE = {k: SCHEMES[TUTORIAL] for k in VARIANTS}

STEADY_END = 400.0
WINDOW = 50.0   # time units between the points of the settling measures


def pyplot():
    """matplotlib's pyplot without a display (an optional dependency: imported where a figure is drawn)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def runName(n, scheme=TUTORIAL):
    return f"mesh{n}" + ("" if scheme == TUTORIAL else f"_{scheme}")


def runReg(name, reuse=False, scheme=TUTORIAL, **kw):
    """The tutorial with entries kw (and nn, xi transported by `scheme`) in runs/<name>;
    reuse: keep a run already there."""
    case = OUT / "runs" / name
    if reuse and planar.finished(case, kw.get("endTime", 40.0)):
        return case, 0, float("nan"), *planar.force(case)[:1], planar.force(case)[1][:, 0]
    if scheme in VARIANTS:
        kw["coeffs"] = {**kw.get("coeffs", {}), **VARIANTS[scheme]}
    case = planar.copy("cavityRegularised", case, **kw)
    for f in ("nn", "xi"):
        setEntry(case / "system" / "fvSchemes", f"div(phi,{f})", {**SCHEMES, **SCHEMES_MORE}[scheme].format(f=f))
    rc, wall = planar.run(case, np_=kw.get("np_", 1), timeout=36000)
    t, F = planar.force(case)
    return case, rc, wall, t, F[:, 0]


def md(name, lines):
    """Write a study's table to OUT/<name>.md and print it."""
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{name}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines), flush=True)


def mesh(ns, end, schemes):
    """Run the tutorial on each mesh to t = end (skipped where a finished run is there), for each scheme."""
    for scheme in schemes:
        for n in ns:
            case = OUT / "runs" / runName(n, scheme)
            if planar.finished(case, end):
                continue
            if planar.finished(case, 1e-9):    # a shorter run of this mesh: continue it
                planar.resume(case, end)
            else:
                runReg(runName(n, scheme), scheme=scheme, n=n, endTime=end)


def steadyName(n, d=TUTORIAL_DT):
    """A steady run from rest at the tutorial's deltaT, or at another (the same steady state, if the
    steady state is unique: the balanced split makes it free of deltaT)."""
    return f"steady{n}" + ("" if d == TUTORIAL_DT else f"_dt{d:g}")


def steadyRuns(ns, end, dts):
    """The tutorial on each mesh (deltaT per mesh, dts) from rest to t = end: a run cut short or
    shorter is continued from its last written time (every 20 time units), at the given deltaT."""
    for n, d in zip(ns, dts):
        case = OUT / "runs" / steadyName(n, d)
        if not planar.finished(case, 1e-9):
            runReg(case.name, n=n, deltaT=d, endTime=end, writeInterval=round(20 / d))
        elif not planar.finished(case, end):
            planar.resume(case, end, deltaT=d, timeout=36000)


def settling(t, fx):
    """How far a run is from its steady lid force: the change over the last WINDOW, Aitken's
    steady value from the last three points WINDOW and 4 WINDOW apart (a monotone exponential
    approach; where the two agree, the slowest mode dominates; the last value where the approach is
    not monotone, or the run shorter than 2 WINDOW), and what is left from the last value to the first
    (relative)."""
    a, a4 = planar.aitken(t, fx, WINDOW, last=True), planar.aitken(t, fx, 4 * WINDOW, last=True)
    return planar.steady(t, fx, WINDOW)[1], a, a4, abs(fx[-1] - a) / abs(a)


def endOf(case, end):
    """(t, Fx) of a run up to t = end."""
    t, F = planar.force(case)
    k = np.flatnonzero(t <= end * (1 + 1e-9))
    return t[k], F[k, 0]


def lastWrite(case, field=None):
    """The name of a run's last written time directory (0 included: a run's start is a write too),
    of those holding `field` if given."""
    return max((d.name for d in Path(case).iterdir() if re.fullmatch(r"[0-9.]+", d.name)
                and (field is None or (d / field).exists())), key=float)


def minEigenNN(case, T):
    """Smallest eigenvalue of nn over the cells at t = T (nn must stay positive semidefinite);
    nan where that time was not written."""
    f = Path(case) / f"{T:g}" / "nn"
    if not f.exists():
        return float("nan")
    nn = readField(f)
    A = nn[:, [0, 1, 2, 1, 3, 4, 2, 4, 5]].reshape(-1, 3, 3)   # xx xy xz yy yz zz
    return float(np.linalg.eigvalsh(A).min())
