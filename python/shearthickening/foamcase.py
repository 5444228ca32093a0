"""Reading, writing and running OpenFOAM cases, on top of PyFoam.

Copy a shipped tutorial, change its entries (PyFoam's ParsedParameterFile),
run utilities in the current environment (`. etc/bashrc` of the checkout
first), read fields and function-object output back.  The homogeneous
driver's cases and the steady Couette case are built here too, since the
library tests use them.
"""
import os
import re
import shutil
import subprocess
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from PyFoam.Basics.DataStructures import BoolProxy, FixedLength
from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

from .flows import shearL  # noqa: F401  (the cases' callers use it from here)
from .params import MODEL_ENTRIES


def tutorials():
    """The folder of the library's tutorials, $STS_DIR/cases: the checkout's etc/bashrc sets STS_DIR
    (as OpenFOAM's etc/bashrc sets FOAM_TUTORIALS); the package itself may be installed anywhere."""
    d = os.environ.get("STS_DIR")
    if not d:
        raise RuntimeError("STS_DIR is not set: source etc/bashrc of the shearThickeningStress checkout "
                           "(it also puts the library and its driver on the paths)")
    return Path(d) / "cases"


def __getattr__(name):   # CASES: the tutorials at the time of use (PEP 562)
    if name == "CASES":
        return tutorials()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


NCOMP = {"scalar": 1, "vector": 3, "symmTensor": 6, "tensor": 9}
OUTPUTS = ("log.*", "postProcessing", "processor*", "[1-9]*", "0.[0-9]*", "polyMesh", "runs", "VTK",
           "PyFoam*")

# PyFoam writes the vectors and tensors it has parsed with %g (6 digits); an
# edited case must keep every value it did not change exactly
FixedLength.__str__ = lambda self: "(" + " ".join(repr(v) for v in self.vals) + ")"


def run(cmd, cwd, check=True, timeout=900):
    """Run a shell command in the current environment (OpenFOAM's and the library's: `. etc/bashrc`
    of the checkout first); returns CompletedProcess."""
    r = subprocess.run(["bash", "-c", cmd], cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if check and r.returncode != 0:
        raise RuntimeError(f"'{cmd}' failed in {cwd} (exit {r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    return r


def runAllrun(case, np_=1, timeout=1800):
    """A tutorial's Allrun (serial), or its steps on np_ ranks (decomposed, then
    reconstructed); returns (returncode, text of log.pimpleFoam, seconds)."""
    t0 = time.perf_counter()
    if np_ > 1:
        cmd = ("./Allclean && cp -r 0.orig 0 && blockMesh > log.blockMesh 2>&1 && "
               "decomposePar > log.decomposePar 2>&1 && "
               f"mpirun --allow-run-as-root --oversubscribe -np {np_} pimpleFoam -parallel > log.pimpleFoam 2>&1 && "
               "reconstructPar > log.reconstructPar 2>&1")
    else:
        cmd = "./Allrun"
    r = run(cmd, case, check=False, timeout=timeout)
    log = Path(case) / "log.pimpleFoam"
    return r.returncode, (log.read_text() if log.exists() else ""), time.perf_counter() - t0


def runContinued(case, np_=1, decompose=True, log="log.pimpleFoam.2", timeout=1800):
    """Continue a case from its latest written time (startFrom latestTime): serial,
    or on np_ ranks, from processor*/ as they are (decompose False: a decomposed
    run's restart) or decomposed from the latest reconstructed time (decompose
    True); not reconstructed.  Returns (returncode, text of the log)."""
    if np_ > 1:
        cmd = (("decomposePar -latestTime -force > log.decomposePar 2>&1 && " if decompose else "")
               + f"mpirun --allow-run-as-root --oversubscribe -np {np_} pimpleFoam -parallel > {log} 2>&1")
    else:
        cmd = f"pimpleFoam > {log} 2>&1"
    r = run(cmd, case, check=False, timeout=timeout)
    path = Path(case) / log
    return r.returncode, (path.read_text() if path.exists() else "")


def copyCase(src, dest):
    """Fresh copy of a case without its results; 0.orig (if any) becomes 0."""
    src, dest = Path(src), Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    outputs = shutil.ignore_patterns(*OUTPUTS)

    def ignore(d, names):  # a 0 next to 0.orig is output as well
        return outputs(d, names) | ({"0"} if "0.orig" in names else set())
    shutil.copytree(src, dest, ignore=ignore)
    if (dest / "0.orig").is_dir():
        shutil.copytree(dest / "0.orig", dest / "0")
    return dest


# ------------------------------------------------------------------ entries
def foamValue(v):
    """An OpenFOAM entry value as text: floats exact, arrays as (a b c), bools as yes/no."""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, np.ndarray):
        return "(" + " ".join(foamValue(x) for x in v.ravel()) + ")"
    return str(v)


def _keepSpelling(d):
    """The on/off/true/false entries of a parsed dictionary (and its sub-dictionaries) as their text:
    PyFoam writes a dictionary's switches as yes/no whatever their spelling (FoamFileGenerator.strDict,
    PyFoam 2026.6), so a user's `runTimeModifiable false;` would come back as `no`."""
    for k in list(d):
        if isinstance(d[k], BoolProxy):
            d[k] = str(d[k])   # the spelling read (BoolProxy.textual)
        elif isinstance(d[k], dict):
            _keepSpelling(d[k])


@contextmanager
def editDictionary(path):
    """A dictionary file's parsed content to change in place, written back on leaving the block (not
    where it raises): every dictionary the package rewrites goes through here, so that its switches
    keep their spelling (_keepSpelling); PyFoam rewrites the layout and drops the comments."""
    f = ParsedParameterFile(str(path))
    _keepSpelling(f.content)
    yield f.content
    f.writeFile()


def setEntries(path, entries):
    """Set entries of a dictionary file; keys are paths 'sub/dict/key'; None removes the entry; the
    other entries keep their values and switches their spelling (editDictionary)."""
    with editDictionary(path) as content:
        for key, v in entries.items():
            *parents, last = key.split("/")
            d = content
            for p in parents:
                d = d[p]
            if v is None:
                if last in d:
                    del d[last]
            else:
                d[last] = foamValue(v)


# Text edits that keep a file as it is written, for values PyFoam would not read
# back (the bad-input and fuzz tests write NaN, wrong types, malformed lists)
def setEntry(path, key, value):
    """Replace the value of the first 'key value;' entry (at the start of a line) in a dictionary file."""
    text = Path(path).read_text()
    new, n = re.subn(rf"(^\s*{re.escape(key)}\s+)[^;]*;", lambda m: f"{m.group(1)}{foamValue(value)};", text,
                     count=1, flags=re.M)
    if n == 0:
        raise KeyError(f"{key} not found in {path}")
    Path(path).write_text(new)


def removeEntry(path, key):
    text = Path(path).read_text()
    Path(path).write_text(re.sub(rf"^\s*{re.escape(key)}\s+[^;]*;.*\n", "", text, count=1, flags=re.M))


def addCoeff(path, line):
    """Append an entry to shearThickeningCoeffs."""
    text = Path(path).read_text()
    Path(path).write_text(re.sub(r"(shearThickeningCoeffs\s*\{)", lambda m: f"{m.group(1)}\n        {line}", text,
                                 count=1))


COEFF_KEYS = MODEL_ENTRIES   # the model's entries of the one table (params.COEFFS)


def pasteCoeffs(case, block):
    """Put the model coefficients of a shearThickeningCoeffs block (as `shearthickening fit
    --coeffs` writes it) into the case's constant/turbulenceProperties, keeping its other
    entries (numerical options); the block's `nu` comment line sets transportProperties."""
    tp = Path(case) / "constant" / "turbulenceProperties"
    entries = dict(re.findall(r"^\s*(\w+)\s+([^;\s]+);", block, flags=re.M))
    coeffs = {k: v for k, v in entries.items() if k in COEFF_KEYS}
    byPhi = "phiJ1" in coeffs
    for k in (("xiJ1", "xiJ2") if byPhi else ("phiJ1", "phiJ2")):   # one way of giving the jamming points
        removeEntry(tp, k)
    for k, v in coeffs.items():
        try:
            setEntry(tp, k, v)
        except KeyError:
            addCoeff(tp, f"{k} {v};")
    nu = re.search(r"transportProperties:\s*nu\s+([^;]+);", block)
    if nu:
        setEntry(Path(case) / "constant" / "transportProperties", "nu", nu.group(1))
    return coeffs


def coeffsEntries(**coeffs):
    """Entry paths in constant/turbulenceProperties for model coefficients."""
    return {f"laminar/shearThickeningCoeffs/{k}": v for k, v in coeffs.items()}


def symmStr(A):
    """A symmetric 3x3 tensor in OpenFOAM's component order (xx xy xz yy yz zz)."""
    A = np.asarray(A, float)
    return "(" + " ".join(repr(float(A[i, j])) for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))) + ")"


# ------------------------------------------------------------------- fields
def readField(path):
    """internalField of an ASCII volField as an (N, ncomp) or (N,) array (uniform -> 1 row)."""
    text = Path(path).read_text()
    m = re.search(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(", text)
    if not m:
        u = re.search(r"internalField\s+uniform\s+([^;]+);", text).group(1)
        return np.array([float(x) for x in u.strip("() ").split()])
    kind, n = m.group(1), int(m.group(2))
    depth, end = 1, m.end()
    while depth:  # the list's own closing bracket (short lists are on one line)
        depth += {"(": 1, ")": -1}.get(text[end], 0)
        end += 1
    vals = np.array(text[m.end():end - 1].replace("(", " ").replace(")", " ").split(), float)
    return vals.reshape(n, NCOMP[kind]) if NCOMP[kind] > 1 else vals


def writeInternalField(path, A, kind):
    """Replace the internalField of an existing field file (A: (N,3,3) for symmTensor)."""
    text = Path(path).read_text()
    if kind == "symmTensor":
        rows = [symmStr(a) for a in A]
    elif kind == "scalar":
        rows = [repr(float(a)) for a in A]
    else:
        rows = ["(" + " ".join(repr(float(x)) for x in np.atleast_1d(a)) + ")" for a in A]
    new = f"internalField   nonuniform List<{kind}>\n{len(rows)}\n(\n" + "\n".join(rows) + "\n)\n;"
    text = re.sub(r"internalField\s+[^;]*;", lambda _: new, text, count=1)
    Path(path).write_text(text)


def latestTime(case):
    times = [p.name for p in Path(case).iterdir()
             if p.is_dir() and re.fullmatch(r"[0-9.eE+-]+", p.name) and p.name != "0"]
    return max(times, key=float)


def cellCentres(case, timeDir="0"):
    if not (Path(case) / timeDir / "C").exists():
        run(f"postProcess -func writeCellCentres -time {timeDir} > log.cellCentres 2>&1", case)
    return readField(Path(case) / timeDir / "C")


# --------------------------------------------------------- function objects
def readCsv(path):
    """Columns of a CSV with a header row; a last line cut short (a run stopped mid-write) is dropped."""
    lines = Path(path).read_text().splitlines()
    n = lines[0].count(",")
    while len(lines) > 1 and lines[-1].count(",") != n:
        lines.pop()
    data = np.genfromtxt(lines, delimiter=",", names=True)
    return {k: np.atleast_1d(data[k]) for k in data.dtype.names}


def readDat(path):
    """Rows of a function-object .dat file: first column time, then numbers (brackets dropped)."""
    rows = []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        rows.append([float(x) for x in line.replace("(", " ").replace(")", " ").split()])
    return np.array(rows)


def readSeries(case, fo, file):
    """Concatenate postProcessing/<fo>/<start>/<file> over restarts (time-sorted, unique)."""
    parts = sorted((Path(case) / "postProcessing" / fo).iterdir(), key=lambda p: float(p.name))
    d = np.vstack([readDat(p / file) for p in parts])
    _, idx = np.unique(d[:, 0], return_index=True)
    return d[idx]


def wallShearStress(case):
    """{patch: (times, traction vectors)} from the wallShearStress function object."""
    out = {}
    for line in (Path(case) / "postProcessing" / "wallShearStress" / "0" / "wallShearStress.dat").read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        w = line.replace("(", " ").replace(")", " ").split()
        t, patch, vmin = float(w[0]), w[1], [float(x) for x in w[2:5]]
        out.setdefault(patch, ([], []))
        out[patch][0].append(t)
        out[patch][1].append(vmin)
    return {k: (np.array(a), np.array(b)) for k, (a, b) in out.items()}


# ------------------------------------------------------ the library's cases
def fmtL(L):
    return "(" + " ".join(repr(float(x)) for x in np.asarray(L).ravel()) + ")"


def homogeneousCase(dest, segments, deltaT, integration="exact", nn0=None, steady=False, coeffs=None,
                    nCells=1):
    """A copy of cases/homogeneous in dest (nCells^3 identical cells; one is enough):
    segments = [(duration, L 3x3)], nn0 = 6 components; coeffs: value None removes the entry."""
    dest = copyCase(tutorials() / "homogeneous", dest)
    setEntry(dest / "system" / "controlDict", "deltaT", float(deltaT))
    if nn0 is not None:
        setEntry(dest / "0" / "nn", "internalField", "uniform (" + " ".join(repr(float(x)) for x in nn0) + ")")
    if nCells != 1:
        setEntry(dest / "system" / "blockMeshDict", "blocks",
                 f"(hex (0 1 2 3 4 5 6 7) ({nCells} {nCells} {nCells}) simpleGrading (1 1 1))")
    tp = dest / "constant" / "turbulenceProperties"
    for k, v in dict(integration=integration, **(coeffs or {})).items():
        if v is None:
            removeEntry(tp, k)
            continue
        try:
            setEntry(tp, k, v)
        except KeyError:
            addCoeff(tp, f"{k} {foamValue(v)};")
    fh = dest / "system" / "flowHistory"
    setEntry(fh, "initialSteadyState", bool(steady))
    setEntry(fh, "segments", "(\n" + "\n".join(f"    ({float(d)!r} {fmtL(L)})" for d, L in segments) + "\n)")
    return dest


def runHomogeneous(case, check=True):
    run("blockMesh > log.blockMesh 2>&1", case)
    r = run("shearThickeningHomogeneousFoam > log.run 2>&1", case, check=False)
    if check and r.returncode != 0:
        raise RuntimeError((Path(case) / "log.run").read_text()[-3000:])
    if r.returncode != 0:
        return r.returncode, (Path(case) / "log.run").read_text()
    return 0, readCsv(Path(case) / "postProcessing" / "homogeneous.csv")


def couetteCase(dest, gammaDot_r, nCells=20, strainPerStep=0.005, strain=10.0, **coeffs):
    """Plane Couette (gap 1, nu = PiStar = 1) from cases/couette in dest; coeffs go to
    shearThickeningCoeffs (integration, advection, stabilisation, ...)."""
    dest = copyCase(tutorials() / "couette", dest)
    T = strain / gammaDot_r
    cd = dest / "system" / "controlDict"
    for k, v in (("endTime", T), ("deltaT", strainPerStep / gammaDot_r), ("writeInterval", T)):
        setEntry(cd, k, float(v))
    setEntry(dest / "system" / "blockMeshDict", "blocks",
             f"(hex (0 1 2 3 4 5 6 7) (1 {nCells} 1) simpleGrading (1 1 1))")
    U = dest / "0" / "U"
    U.write_text(U.read_text().replace("value uniform (1 0 0)", f"value uniform ({float(gammaDot_r)!r} 0 0)"))
    for k, v in coeffs.items():
        setEntry(dest / "constant" / "turbulenceProperties", k, v)
    return dest
