"""The planar 2:1 contraction (cases/contraction) as parameterised runs.

    case = contractionCase(dest, n=12, model="published", deltaT=0.025)
    rc, log, seconds = runContraction(case, np_=2)
    t, Q = flowRate(case)

copies the tutorial, sets the mesh (n cells across, 9 n^2 in all), the model
(the tutorial's regularised one, the published one, or a Newtonian fluid of a
given viscosity), the time step and end time, then runs blockMesh and
pimpleFoam (serial or decomposed on np_ ranks and reconstructed).  The
global quantity is the flow rate through the outlet (half channel, depth
0.1) at the fixed pressure drop of the tutorial.
"""
import math
import re
from pathlib import Path

import numpy as np
from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

from studies import CASES

from shearthickening.foamcase import addCoeff, copyCase, editDictionary, setEntries, runAllrun, runContinued
from shearthickening.params import COEFFS, NUMERICS_ENTRIES

MODELS = ("regularised", "published", "newtonian")
RAMP = "table ((0 0) (10 1000))"   # the tutorial's pressure drop over time
# inlet and outlet pressure: only the mean fixed (the tutorial's), or uniform
# fixed values (the tutorial's before; no observed order, README)
ENDS = {"fixedMean": ({"type": "fixedMean", "meanValue": RAMP, "value": "uniform 0"},
                      {"type": "fixedMean", "meanValue": "0", "value": "uniform 0"}),
        "uniform": ({"type": "uniformFixedValue", "uniformValue": RAMP, "value": "uniform 0"},
                    {"type": "fixedValue", "value": "uniform 0"})}


def gradingRatio(n, stretch):
    """blockMesh's expansion ratio (last cell over first) of n cells whose points
    sit at y/h = (stretch^s - 1)/(stretch - 1), s = i/n: one mapping for every n,
    so that a mesh family is refined uniformly (in s); stretch is the ratio of the
    wall cell to the axis cell as n grows (1: uniform)."""
    if not stretch > 0:
        raise ValueError(f"grading (stretch) must be > 0, not {stretch!r}")
    return float(stretch) ** ((n - 1) / n)


def twoSided(axis, wall, split=0.5):
    """Regions (see yGrading) of a mapping fine at both ends: the cells at the
    axis and at the wall are `axis` and `wall` times those of a uniform mesh of
    as many cells (finer on average: e.g. both at most 1); the first `split` of the cells grow
    geometrically from the axis, the rest shrink towards the wall, and the cell
    size is continuous where they meet (the peak size, found here, is what makes
    the two lengths add up to the half-width)."""
    from scipy.optimize import brentq
    # a geometric region whose cells go from density a to b (cell size times n) over
    # the fraction N of the cells is N (b - a) / ln(b / a) long
    length = lambda N, a, b: N * (b - a) / math.log(b / a) if b != a else N * a
    excess = lambda g: length(split, axis, g) + length(1 - split, g, wall) - 1
    if not (axis > 0 and wall > 0 and 0 < split < 1 and excess(max(axis, wall)) < 0):
        raise ValueError(f"two-sided grading: axis and wall cells > 0, finer than the uniform ones on average "
                         f"(e.g. both <= 1), and split in (0, 1), not {axis!r}, {wall!r}, {split!r}")
    peak = brentq(excess, max(axis, wall), 1e3)
    L = length(split, axis, peak)
    return ((L, split, peak / axis), (1 - L, 1 - split, wall / peak))


def yGrading(n, grading):
    """blockMesh's y grading of n cells: grading a stretch s (gradingRatio) or
    regions ((length fraction, cell fraction, stretch), ...) from the axis to the
    wall, blockMesh's multi-grading with gradingRatio in each region, so that
    every n samples one mapping; each region's cells must be a whole number."""
    if np.ndim(grading) == 0:
        return gradingRatio(n, grading)
    regions = [tuple(float(x) for x in r) for r in grading]
    cells = [N * n for _, N, _ in regions]
    if (any(len(r) != 3 or min(r) <= 0 for r in regions) or abs(sum(r[0] for r in regions) - 1) > 1e-9
            or abs(sum(r[1] for r in regions) - 1) > 1e-9):
        raise ValueError(f"grading regions: (length, cells, stretch) > 0, fractions summing to 1, not {grading!r}")
    if any(abs(c - round(c)) > 1e-9 or round(c) < 1 for c in cells):
        raise ValueError(f"grading regions: their cell fractions of n = {n} must be whole numbers, not {cells}")
    return "(" + " ".join(f"({L!r} {N!r} {gradingRatio(round(N * n), s)!r})" for L, N, s in regions) + ")"


def cellSizes(n, stretch=1.0):
    """(axis cell, wall cell) across the channel as fractions of the local
    half-width, of the mapping yGrading samples: stretch a number (gradingRatio;
    uniform: 1/n each) or regions."""
    n = int(n)
    regions = ((1.0, 1.0, stretch),) if np.ndim(stretch) == 0 else stretch
    (L0, N0, s0), (L1, N1, s1) = regions[0], regions[-1]
    first = lambda L, m, s: L / m if s == 1.0 else L * (s ** (1.0 / m) - 1) / (s - 1)   # of m cells
    return first(L0, round(N0 * n), s0), first(L1, round(N1 * n), 1.0 / s1)


def wallPart(q, meshes, reference):
    """Split the mesh error of Q into a wall part c h_wall^p and the rest, a
    function of the axis cell: q[k] on meshes[k] = (n, stretch); reference: three
    of them with (about) the same axis cell and different wall cells, whose
    observed order in the wall cell (planar.observedOrder with n = 1/h_wall)
    gives p and c.  Returns p, the reference's Richardson value, c and, per
    mesh, (axis cell, wall cell, q - c h_wall^p)."""
    from studies.planar import observedOrder
    sizes = [cellSizes(*m) for m in meshes]
    k = [list(meshes).index(tuple(r)) for r in reference]
    hw = np.array([sizes[i][1] for i in k])
    p, rich = observedOrder([q[i] for i in k], n=1 / hw)
    if not np.isfinite(p):
        raise ValueError(f"the reference meshes {reference} have no observed order in the wall cell")
    c = (q[k[-1]] - rich) / hw[-1] ** p
    return p, rich, c, [(a, w, qi - c * w ** p) for (a, w), qi in zip(sizes, q)]


def wallEdges(kind="spline", segments=20):
    """blockMesh's two curved wall edges (z = 0 and 0.1), y = 0.75 + 0.25 cos(pi x)
    for x from 0 to 1 through segments + 1 points (ends included, equally spaced
    in x), as `kind` (spline: OpenFOAM's Catmull-Rom, whose end tangents are the
    end chords, so it meets the straight walls with a kink and lies off the
    cosine by O(h^2) in its end segments; polyLine: chords, off by y'' h^2 / 8)."""
    if kind not in ("spline", "polyLine") or int(segments) < 2:
        raise ValueError(f"wall edge: spline or polyLine with >= 2 segments, not {kind!r} {segments!r}")
    x = np.linspace(0.0, 1.0, int(segments) + 1)[1:-1]
    y = 0.75 + 0.25 * np.cos(np.pi * x)
    return "\n".join(f"    {kind} {a} {b} ({' '.join(f'({xi:.9f} {yi:.9f} {z})' for xi, yi in zip(x, y))})"
                      for a, b, z in ((5, 6, 0), (13, 14, 0.1)))


def setWall(blockMeshDict, kind, segments):
    """Replace the tutorial's wall edges by wallEdges(kind, segments)."""
    text = Path(blockMeshDict).read_text()
    new, k = re.subn(r"^edges\s*\(.*?^\s*\);", lambda m: f"edges\n(\n{wallEdges(kind, segments)}\n);", text,
                     count=1, flags=re.M | re.S)
    if k != 1:
        raise KeyError(f"no edges list in {blockMeshDict}")
    Path(blockMeshDict).write_text(new)


def contractionCase(dest, n=8, model="regularised", deltaT=None, endTime=None, np_=1, nu=None, advection=None,
                    grading=None, ends=None, wall=None, along=None, inlet=None, **coeffs):
    """Copy cases/contraction to dest.  model: regularised (as shipped), published
    (regularisation entries removed) or newtonian (laminar Stokes model, nu, default
    the tutorial's nu); advection: the scheme of nn and xi after 'Gauss' (default
    the tutorial's, e.g. "upwind", "limitedLinear 1"); grading: the y grading of
    yGrading (a stretch, or regions, e.g. twoSided(0.12, 0.5)), the same in all
    three blocks (default the tutorial's, uniform); ends: the inlet and outlet pressures (the drop ramped alike),
    "fixedMean" (the tutorial's, default) fixes only their mean, so that their
    profiles can carry the suspension's normal stresses, "uniform" fixes
    uniform values (the tutorial's before, kept for comparison); wall:
    (kind, segments) of wallEdges for the curved wall (default the tutorial's);
    along: the cells along the flow (3, 2, 4 times it in the three blocks) those of
    `along` cells across, or three such counts, one per block (default n);
    inlet: "developed" fixes the inflowing nn to the start's, the steady nn of
    simple shear (rate-independent, so that of the developed channel at every
    y), instead of the tutorial's zero gradient;
    coeffs go to shearThickeningCoeffs (e.g. ell=0.05)."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, not {model!r}")
    dest = copyCase(CASES / "contraction", dest)
    n = int(n)
    # the cells along the flow of each block are those of m cells across
    m = (n,) * 3 if along is None else tuple(int(a) for a in (along if np.ndim(along) else (along,) * 3))
    if len(m) != 3 or min(m) < 1:
        raise ValueError(f"along: one count or three (upstream, contraction, downstream), not {along!r}")
    mesh = {"n": n, "nUp": 3 * m[0], "nCon": 2 * m[1], "nDown": 4 * m[2]}
    if grading is not None:
        mesh["gy"] = yGrading(n, grading)
    setEntries(dest / "system" / "blockMeshDict", mesh)
    if wall is not None:   # (kind, segments) of wallEdges
        setWall(dest / "system" / "blockMeshDict", *wall)
    # four written times (reconstructPar needs one)
    control = {"deltaT": deltaT, "endTime": endTime, "writeInterval": None if endTime is None else endTime / 4}
    setEntries(dest / "system" / "controlDict", {k: float(v) for k, v in control.items() if v is not None})
    props = dest / "constant" / "turbulenceProperties"
    sub = "laminar/shearThickeningCoeffs/"
    if model == "published":   # the regularisation's entries removed: the library's default, none
        setEntries(props, {sub + e.name: None for e in COEFFS
                           if e.name == "regularisation" or e.needs == ("regularisation", "xiRelaxation")})
    if model == "newtonian":
        setEntries(props, {"laminar/laminarModel": "Stokes"})
        if nu is not None:
            setEntries(dest / "constant" / "transportProperties", {"nu": float(nu)})
    numerics = {k: v for k, v in coeffs.items() if k in NUMERICS_ENTRIES}   # into numerics { }
    if len(numerics) < len(coeffs):
        setEntries(props, {sub + k: v for k, v in coeffs.items() if k not in numerics})   # the library checks them
    if numerics:
        addCoeff(props, "numerics { " + " ".join(f"{k} {v};" for k, v in numerics.items()) + " }")
    if advection is not None:
        setEntries(dest / "system" / "fvSchemes", {f"divSchemes/div(phi,{f})": f"Gauss {advection}" for f in ("nn", "xi")})
    if ends is not None:
        if ends not in ENDS:
            raise ValueError(f"ends must be one of {tuple(ENDS)} or None (the tutorial's, fixedMean), not {ends!r}")
        with editDictionary(dest / "0.orig" / "p") as f:
            f["boundaryField"]["inlet"], f["boundaryField"]["outlet"] = ENDS[ends]
    if inlet is not None:
        if inlet != "developed":
            raise ValueError(f"inlet must be 'developed' or None (the tutorial's, zero-gradient nn), not {inlet!r}")
        with editDictionary(dest / "0.orig" / "nn") as f:   # a named entry wins over the tutorial's pattern
            f["boundaryField"]["inlet"] = {"type": "fixedValue", "value": f["internalField"]}
    setEntries(dest / "system" / "decomposeParDict", {"numberOfSubdomains": int(np_), "coeffs/n": f"({int(np_)} 1 1)"})
    return dest


COLUMN = """FoamFile {{ version 2.0; format ascii; class dictionary; object blockMeshDict; }}
// the developed channel of the contraction (studies.contraction.contraction.columnCase):
// axis (symmetry plane) y = 0, wall y = h, one cell of length {L} along the flow
scale 1;
vertices ((0 0 0) ({L} 0 0) ({L} {h} 0) (0 {h} 0) (0 0 0.1) ({L} 0 0.1) ({L} {h} 0.1) (0 {h} 0.1));
blocks (hex (0 1 2 3 4 5 6 7) (1 {n} 1) simpleGrading (1 {gy} 1));
boundary
(
    inlet      {{ {inlet} faces ((0 4 7 3)); }}
    outlet     {{ {outlet} faces ((1 2 6 5)); }}
    wall       {{ type wall; faces ((3 7 6 2)); }}
    centreline {{ type symmetryPlane; faces ((0 1 5 4)); }}
    frontAndBack {{ type empty; faces ((0 3 2 1) (4 5 6 7)); }}
);
"""


def columnCase(dest, n=12, G=1.0, h=1.0, grading=1.0, periodic=False, **kw):
    """The contraction's developed channel (half-width h, pressure gradient G) as a
    1D column of n cells from the axis to the wall: the tutorial with one cell
    along the flow and the drop G L ramped like the tutorial's; kw as
    contractionCase (model, deltaT, endTime, coeffs).  Inlet and outlet have
    uniform fixed pressures (contractionCase's ends="uniform", which a fluid
    with normal stresses cannot meet without a flow across the channel;
    fixedMean at both ends of one cell is degenerate, both ends follow the
    same cell, and jams), or, periodic, are cyclic with the drop a jump of p
    across them (uniformJump).  Its outlet flow rate is the half channel's per
    depth 0.1, like the contraction's."""
    dest = contractionCase(dest, n=n, ends="uniform", **kw)
    L = 0.1
    ends = ("type patch;", "type patch;") if not periodic else \
        ("type cyclic; neighbourPatch outlet;", "type cyclic; neighbourPatch inlet;")
    (dest / "system" / "blockMeshDict").write_text(COLUMN.format(L=L, h=float(h), n=int(n), inlet=ends[0], outlet=ends[1],
                                                                  gy=repr(gradingRatio(int(n), grading))))
    if not periodic:
        setEntries(dest / "0.orig" / "p", {"boundaryField/inlet/uniformValue": f"table ((0 0) (10 {G * L!r}))"})
        return dest
    for field in ("U", "p", "nn"):   # a named entry wins over the tutorial's patterns
        with editDictionary(dest / "0.orig" / field) as f:
            for end in ("inlet", "outlet"):
                f["boundaryField"][end] = {"type": "cyclic"}
            if field == "p":   # the drop as a jump across the cyclic pair, ramped like the tutorial's
                f["boundaryField"]["inlet"] = {"type": "uniformJump", "patchType": "cyclic", "value": "uniform 0",
                                               "jumpTable": f"table ((0 0) (10 {-G * L!r}))"}
                f["boundaryField"]["outlet"] = {"type": "uniformJump", "patchType": "cyclic", "value": "uniform 0"}
    setEntries(dest / "system" / "fvSolution", {"PIMPLE/pRefCell": 0, "PIMPLE/pRefValue": 0.0})
    return dest


def columnExact(G, h=1.0, phi=0.56):
    """The column's steady flow rate from the reference (spatial.channelSteady,
    the published model: in developed shear the steady A, hence xi_inst, is
    uniform, so the regularised xi is too and the two models agree)."""
    from shearthickening import spatial
    return 0.05 * spatial.channelSteady(spatial.params(phi), G, h, n=20001)["Q"]   # half channel, depth 0.1


def axisGradient(case, time=None):
    """(x, -dp/dx, f) along the row of cells next to the axis at a written time
    (default the latest): the pressure gradient that drives the channel parts.
    blockMesh numbers each block's cells along x first, so the axis row is the
    first nUp, nCon and nDown cells of the three blocks."""
    from shearthickening.foamcase import run, latestTime, readField
    t = time or latestTime(case)
    run(f"postProcess -func writeCellCentres -time {t}", case)
    d = ParsedParameterFile(str(Path(case) / "system" / "blockMeshDict"))
    n, rows = int(d["n"]), [int(d[k]) for k in ("nUp", "nCon", "nDown")]
    first = np.cumsum([0] + [r * n for r in rows[:-1]])
    axis = np.concatenate([k + np.arange(r) for k, r in zip(first, rows)])
    C, p, f = (readField(Path(case) / t / k) for k in ("C", "p", "f"))
    x = C[axis, 0]
    return x, -np.gradient(p[axis], x), f[axis]


def runContraction(case, np_=1, timeout=1800):
    """Allrun (serial) or the same steps on np_ ranks; returns (returncode, log text, seconds)."""
    return runAllrun(case, np_, timeout)


def flowRate(case, start="0"):
    """(t, Q): the outlet flow rate of every step (postProcessing/flowRate) of the
    run that started at time start (its directory name)."""
    d = np.loadtxt(Path(case) / "postProcessing" / "flowRate" / start / "surfaceFieldValue.dat", comments="#")
    return d[:, 0], d[:, 1]


def continueRun(case, deltaT, endTime, timeout=1800):
    """Continue a finished serial run from its last written time at another
    deltaT (the start-up needs deltaT 0.1; the steady state does not depend on
    it); returns (returncode, text of log.pimpleFoam.2).  Four writes, the last
    at endTime: runTime writes count from the start time (endTime / 4 from
    t = 40 left t = 250 unwritten, and a further continuation repeated steps)."""
    from shearthickening.foamcase import latestTime
    start = float(latestTime(case))
    if not float(endTime) > start:
        raise ValueError(f"continueRun: endTime must be after the last written time {start:g}, not {endTime!r}")
    setEntries(Path(case) / "system" / "controlDict",
               {"deltaT": float(deltaT), "endTime": float(endTime), "writeInterval": (float(endTime) - start) / 4})
    return runContinued(case, timeout=timeout)


def flowRateSeries(case):
    """(t, Q) of every step of a run and its continuations, in time order; empty
    for a run that stopped before its first step (bad input).  A continuation
    from an earlier written time than the last step repeats steps: the later
    run's are kept."""
    out = Path(case) / "postProcessing" / "flowRate"
    starts = sorted((d.name for d in out.iterdir()), key=float) if out.is_dir() else []
    if not starts:
        return np.array([]), np.array([])
    t, q = zip(*(flowRate(case, s) for s in starts))
    ends = [float(s) for s in starts[1:]] + [math.inf]
    keep = [ti <= e + 1e-9 * max(1.0, abs(e)) for ti, e in zip(t, ends)]   # steps up to the next run's start
    return np.concatenate([ti[k] for ti, k in zip(t, keep)]), np.concatenate([qi[k] for qi, k in zip(q, keep)])


def settled(t, q, window):
    """Mean, half the peak-to-peak range and the drift (last half against first half
    of the window, relative) of q over the last `window` of time."""
    sel = t >= t[-1] - window
    w, half = q[sel], np.count_nonzero(sel) // 2
    return float(w.mean()), 0.5 * float(w.max() - w.min()), float((w[half:].mean() - w[:half].mean()) / w.mean())


def settledFrom(t, q, tol):
    """The first time from which q stays within tol (relative) of its last value,
    nan if only the last step does: a steady run is settled to tol from then on."""
    inside = np.abs(q - q[-1]) <= tol * abs(q[-1])
    k = len(q) - np.argmin(inside[::-1]) if not inside.all() else 0
    return float(t[k]) if k < len(q) - 1 else math.nan
