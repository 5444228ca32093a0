"""Running the project's OpenFOAM cases from Python: copy a case, set entries, run, read CSV."""
import re
import shutil
import subprocess
from pathlib import Path
import numpy as np

from .flows import shearL  # noqa: F401  (the cases' callers use it from here)

ROOT = Path(__file__).resolve().parents[2]  # the repository (editable install)
HOMOGENEOUS_BASE = ROOT / "cases" / "homogeneous" / "base"


def run(cmd, cwd, check=True, timeout=900):
    """Run a shell command with the project's OpenFOAM environment; returns CompletedProcess."""
    r = subprocess.run(["bash", "-c", f". '{ROOT}/etc/bashrc' && {cmd}"], cwd=cwd, capture_output=True,
                       text=True, timeout=timeout)
    if check and r.returncode != 0:
        raise RuntimeError(f"'{cmd}' failed in {cwd} (exit {r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    return r


def readCsv(path):
    """Columns of a CSV with a header row; a last line cut short (a run stopped mid-write) is dropped."""
    lines = Path(path).read_text().splitlines()
    n = lines[0].count(",")
    while len(lines) > 1 and lines[-1].count(",") != n:
        lines.pop()
    data = np.genfromtxt(lines, delimiter=",", names=True)
    return {k: np.atleast_1d(data[k]) for k in data.dtype.names}


def setEntry(path, key, value):
    """Replace the value of a 'key value;' entry in an OpenFOAM dictionary file (first match)."""
    text = Path(path).read_text()
    new, n = re.subn(rf"(^\s*{re.escape(key)}\s+)[^;]*;", rf"\g<1>{value};", text, count=1, flags=re.M)
    if n == 0:
        raise KeyError(f"{key} not found in {path}")
    Path(path).write_text(new)


def removeEntry(path, key):
    text = Path(path).read_text()
    Path(path).write_text(re.sub(rf"^\s*{re.escape(key)}\s+[^;]*;.*\n", "", text, count=1, flags=re.M))


def addCoeff(path, line):
    """Append an entry to shearThickeningCoeffs."""
    text = Path(path).read_text()
    Path(path).write_text(re.sub(r"(shearThickeningCoeffs\s*\{)", rf"\1\n        {line}", text, count=1))


COEFF_KEYS = ("phi", "alpha", "chi0", "beta", "PiStar", "xiJ1", "xiJ2", "phiJ1", "phiJ2")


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


def fmtL(L):
    return "(" + " ".join(repr(float(x)) for x in np.asarray(L).ravel()) + ")"


def homogeneousCase(dest, segments, deltaT, integration="exact", nn0=None, steady=False, coeffs=None,
                    nCells=1):
    """A homogeneous case in dest (nCells^3 identical cells; one is enough):
    segments = [(duration, L 3x3)], nn0 = 6 components."""
    dest = Path(dest)
    shutil.copytree(HOMOGENEOUS_BASE, dest)
    nn0 = "(0 0 0 0 0 0)" if nn0 is None else "(" + " ".join(repr(float(x)) for x in nn0) + ")"
    for f, tok, val in (("system/controlDict", "DELTAT", repr(float(deltaT))),
                        ("constant/turbulenceProperties", "INTEGRATION", integration),
                        ("0/nn", "NN0", nn0)):
        p = dest / f
        p.write_text(p.read_text().replace(tok, val))
    if nCells != 1:
        bm = dest / "system" / "blockMeshDict"
        bm.write_text(bm.read_text().replace("(1 1 1) simpleGrading", f"({nCells} {nCells} {nCells}) simpleGrading"))
    tp = dest / "constant" / "turbulenceProperties"
    for k, v in (coeffs or {}).items():
        if v is None:  # drop the entry
            removeEntry(tp, k)
            continue
        try:
            setEntry(tp, k, v)
        except KeyError:
            addCoeff(tp, f"{k} {v};")
    seg = "\n".join(f"    ({float(d)!r} {fmtL(L)})" for d, L in segments)
    (dest / "system" / "flowHistory").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object flowHistory; }\n"
        f"initialSteadyState {'yes' if steady else 'no'};\n"
        'csvFile "postProcessing/homogeneous.csv";\n'
        f"segments\n(\n{seg}\n);\n")
    return dest


def runHomogeneous(case, check=True):
    run("blockMesh > log.blockMesh 2>&1", case)
    r = run("shearThickeningHomogeneousFoam > log.run 2>&1", case, check=False)
    if check and r.returncode != 0:
        raise RuntimeError((Path(case) / "log.run").read_text()[-3000:])
    if r.returncode != 0:
        return r.returncode, (Path(case) / "log.run").read_text()
    return 0, readCsv(Path(case) / "postProcessing" / "homogeneous.csv")


COUETTE = ROOT / "cases" / "couette"


def couetteCase(dest, gammaDot_r, nCells=20, strainPerStep=0.005, strain=10.0, **settings):
    """Plane Couette (gap 1, nu = PiStar = 1) from cases/couette in dest; settings go to caseSettings
    (integration, advection, stabilisation, ...)."""
    dest = Path(dest)
    shutil.copytree(COUETTE, dest, ignore=shutil.ignore_patterns("0", "[1-9]*", "log.*", "postProcessing"))
    shutil.copytree(dest / "0.orig", dest / "0")
    s = dict(Uwall=gammaDot_r, nCells=nCells, endTime=strain / gammaDot_r, deltaT=strainPerStep / gammaDot_r,
             writeInterval=strain / gammaDot_r, integration="exact", advection="on", stabilisation=1)
    s.update(settings)
    (dest / "system" / "caseSettings").write_text("".join(f"{k} {v};\n" for k, v in s.items()))
    return dest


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
