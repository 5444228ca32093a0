"""Small readers/writers for ASCII OpenFOAM fields and function-object output,
and the runner the drivers and tests share (bash with etc/bashrc sourced)."""
import re
import shutil
import time
from pathlib import Path

import numpy as np

from shearthickening.foamcase import ROOT, run as bash  # the runner the tests use too

NCOMP = {"scalar": 1, "vector": 3, "symmTensor": 6, "tensor": 9}


def runCase(name, dest, *settings, timeout=900):
    """Copy cases/<name> to dest (fresh) and run its Allrun with key=value settings.

    Returns (dest, wall seconds of the solver runs as the case Allrun timed them)."""
    dest = Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(ROOT / "cases" / name, dest, ignore=shutil.ignore_patterns(
        "log.*", "postProcessing", "processor*", "[1-9]*", "0.[0-9]*", "polyMesh", "runs"))
    t0 = time.perf_counter()
    bash("./Allrun " + " ".join(settings), dest, timeout=timeout)
    wall = time.perf_counter() - t0
    solver = sum(float(x) for x in (dest / "log.time").read_text().split())
    return dest, solver, wall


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
        rows = ["(" + " ".join(repr(float(a[i, j])) for i, j in
                             ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))) + ")" for a in A]
    else:
        rows = ["(" + " ".join(repr(float(x)) for x in np.atleast_1d(a)) + ")" for a in A]
    new = f"internalField   nonuniform List<{kind}>\n{len(rows)}\n(\n" + "\n".join(rows) + "\n)\n;"
    text = re.sub(r"internalField\s+[^;]*;", lambda _: new, text, count=1)
    Path(path).write_text(text)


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


def latestTime(case):
    times = [p.name for p in Path(case).iterdir()
             if p.is_dir() and re.fullmatch(r"[0-9.eE+-]+", p.name) and p.name != "0"]
    return max(times, key=float)


def cellCentres(case, timeDir="0"):
    if not (Path(case) / timeDir / "C").exists():
        bash(f"postProcess -func writeCellCentres -time {timeDir} > log.cellCentres 2>&1", case)
    return readField(Path(case) / timeDir / "C")
