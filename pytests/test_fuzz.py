"""Fuzz test of the inputs: seeded mutations of the coefficients, the fields, the time controls and
flowHistory, each run for real through the homogeneous driver (one cell) or pimpleFoam (a 3-cell Couette).

Whatever the input, a run must either stop with OpenFOAM's fatal message (a clear error) or finish with
every output present and finite. It must never die by a signal (SIGFPE from a trapped overflow, SIGABRT),
hang, or exit 0 with a NaN, an infinity or a missing output.

Not among the mutations, as OpenFOAM v1912 itself fails on them before or outside the library: values
beyond the double range (1e400: its parser traps while reading any dictionary) and paths under /proc
(its mkDir recurses without end there).
"""
import math
import os
import random
import re
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
import numpy as np
import pytest
from studies import ROOT
from shearthickening.foamcase import (homogeneousCase, couetteCase, shearL, setEntry, removeEntry, addCoeff, readCsv, run)

pytestmark = pytest.mark.foam   # runs OpenFOAM

N_DRIVER = 280   # mutations through the homogeneous driver (0.1 to 0.4 s each)
N_PIMPLE = 40    # through pimpleFoam (about 0.5 s each)
SEED = 13

BAD_SCALARS = ["nan", "inf", "-inf", "1e300", "-1e300", "1e308", "1e-300", "-1e-300", "0", "-0", "-1", "-0.5",
               "1e30", "1e-30", "abc", "(1 2)", "1 2", '"text"', "yes", "{ a 1; }", "()", ""]
BAD_WORDS = ["maybe", "0", "1.5", "(a b)", '"exact"', "", "nan", "EXACT"]
COEFFS = ["alpha", "chi0", "beta", "phi", "PiStar", "xiJ1", "xiJ2", "phiJ1", "phiJ2", "chiMax", "stabilisation",
          "maxTangentGain", "implicitMaxStrainStep", "fFixed", "gammaXi", "ell", "illPosedCheck"]
CHOICES = ["jamming", "integration", "advection", "tangent", "velocityGradient", "stabilisationStencil", "planar",
           "friction", "initialNN", "regularisation", "illPosed"]
NUMERICS = {"tangent", "velocityGradient", "stabilisationStencil"}   # in numerics { } (params.NUMERICS)
CHOICE_GOOD = {"jamming": ["stop", "limit"], "integration": ["exact", "implicit"], "advection": ["on", "off"],
               "friction": ["pressure", "fixed"], "initialNN": ["read", "steady", "isotropic", "zero"],
               "planar": ["auto", "yes", "no"], "regularisation": ["none", "xiRelaxation"],
               "illPosed": ["warn", "stop", "off"]}
TENSOR_BAD = ["(nan 0 0 0 0 0)", "(inf 0 0 0 0 0)", "(1e300 0 0 1e300 0 1e300)", "(-0.1 0 0 0.33 0 0.33)",
              "(0 1 0 0 0 0)", "(1 2 3)", "(0 0 0 0 0 0 0 0 0)", "1", "(1e-300 0 0 1e-300 0 1e-300)",
              "(0.2 0 0 0.2 0 0.2)", "(0.186 0.05 0 0.186 0 0.186)"]
DIMS_BAD = ["[0 1 0 0 0 0 0]", "[0 2 -2 0 0 0 0]", "[1 0 0 0 0 0 0]", "[0 0 0 0 0 0 0]", "[0 1 -1 0 0 0 0]"]
L_BAD = ["nan", "inf", "1e160", "1e300", "-1e300", "1e18", "3e17", "1e-300", "0", "1"]


def mutate_text(path, pattern, repl):
    p = Path(path)
    text = p.read_text()
    new = re.sub(pattern, repl, text, count=1, flags=re.M)
    p.write_text(new)
    return new != text


def field_file(case, name, cls, dims, value):
    (case / "0" / name).write_text(
        "FoamFile { version 2.0; format ascii; class %s; object %s; }\n"
        "dimensions %s;\ninternalField uniform %s;\n"
        "boundaryField { \".*\" { type zeroGradient; } \"(left|right)\" { type cyclic; }"
        " frontAndBack { type empty; } }\n" % (cls, name, dims, value))


def mutate_coeffs(rng, case):
    tp = case / "constant" / "turbulenceProperties"
    op = rng.choice(["remove", "scalar", "scalar", "choice", "misspell", "unknown", "subdict", "regularised"])
    if op == "regularised":   # the regularised model (xi a state) with good or bad parameters
        g, l = rng.choice(["0.1", "1", "0", "-1", "nan", "1e300"]), rng.choice(["0", "0.1", "-1", "1e300"])
        addCoeff(tp, f"regularisation xiRelaxation; gammaXi {g}; ell {l};")
        return f"regularised gammaXi {g} ell {l}"
    if op == "remove":
        key = rng.choice(COEFFS[:7] + CHOICES[:2])
        removeEntry(tp, key)
        return f"remove {key}"
    if op == "scalar":
        key, val = rng.choice(COEFFS), rng.choice(BAD_SCALARS)
    elif op == "choice":
        key = rng.choice(CHOICES)
        val = rng.choice(BAD_WORDS + CHOICE_GOOD.get(key, []))
        if key in NUMERICS:
            addCoeff(tp, f"numerics {{ {key} {val}; }}")
            return f"numerics {key} {val!r}"
    elif op == "misspell":
        key = rng.choice(COEFFS[:7] + CHOICES)
        i = rng.randrange(len(key) - 1)
        bad = key[:i] + key[i + 1] + key[i] + key[i + 2:]
        addCoeff(tp, f"{bad} 1;")
        return f"misspelt {bad}"
    elif op == "unknown":
        key, val = rng.choice(["foo", "integraton", "Alpha", "xiJ3", "beta2"]), rng.choice(["1", "on", "x"])
    else:
        val = rng.choice(["shearThickeningCoefs", "ShearThickeningCoeffs", "coeffs"])
        mutate_text(tp, r"shearThickeningCoeffs", val)
        return f"subdict renamed {val}"
    try:
        setEntry(tp, key, val)
    except KeyError:
        addCoeff(tp, f"{key} {val};")
    return f"{key} {val!r}"


def mutate_field(rng, case, pimple):
    name = rng.choice(["nn", "nn", "Pi", "U"])
    op = rng.choice(["value", "value", "dims", "remove", "size", "class"])
    f = case / "0" / name
    if name == "Pi" and not f.exists():
        field_file(case, "Pi", "volScalarField", "[0 2 -2 0 0 0 0]", "0")
    if op == "remove":
        f.unlink()
        return f"remove 0/{name}"
    if op == "dims":
        d = rng.choice(DIMS_BAD)
        mutate_text(f, r"^dimensions\s+[^;]*;", f"dimensions {d};")
        return f"0/{name} dimensions {d}"
    if op == "class":
        c = rng.choice(["volScalarField", "volVectorField", "volTensorField", "surfaceScalarField"])
        mutate_text(f, r"class\s+\w+;", f"class {c};")
        return f"0/{name} class {c}"
    if op == "size":
        n = rng.choice([0, 2, 7])
        comp = {"nn": "(0 0 0 0 0 0)", "Pi": "1", "U": "(0 0 0)"}[name]
        kind = {"nn": "symmTensor", "Pi": "scalar", "U": "vector"}[name]
        val = f"nonuniform List<{kind}> {n}(" + " ".join([comp] * n) + ")"
    elif name == "nn":
        val = "uniform " + rng.choice(TENSOR_BAD)
    elif name == "Pi":
        val = "uniform " + rng.choice(BAD_SCALARS[:12])
    else:
        val = "uniform " + rng.choice(["(nan 0 0)", "(1e300 0 0)", "(0 1e160 0)", "(1 2)", "(0 0 0 0)", "(inf 0 0)"])
    mutate_text(f, r"^internalField\s+[^;]*;", f"internalField {val};")
    return f"0/{name} internalField {val}"


def mutate_time(rng, case, pimple):
    cd = case / "system" / "controlDict"
    key = rng.choice(["deltaT", "deltaT", "deltaT", "writeInterval", "startTime", "writeControl", "timePrecision",
                      "startFrom"] + ([] if pimple else ["endTime"]))
    vals = {"deltaT": ["0", "-0.1", "nan", "1e-300", "1e300", "abc", "0.3", "1e-320", "inf"],
            "writeInterval": ["0", "-1", "nan", "1e-300", "abc"],
            "startTime": ["-1", "nan", "1e300", "abc"],
            "endTime": ["0", "-1", "nan", "1e300"],
            "writeControl": ["sometimes", "0"],
            "timePrecision": ["0", "-1", "100", "abc"],
            "startFrom": ["nowhere", "startTime", "firstTime"]}[key]
    val = rng.choice(vals)
    setEntry(cd, key, val)
    return f"controlDict {key} {val}"


def mutate_history(rng, case):
    fh = case / "system" / "flowHistory"
    text = fh.read_text()
    op = rng.choice(["duration", "L", "L", "Lsize", "remove", "empty", "csv", "switch", "trace"])
    if op == "duration":
        v = rng.choice(["0", "-1", "nan", "inf", "1e12", "1e300", "1e-300", "0.05", "abc"])
        text = re.sub(r"\(\s*0\.5 \(", f"({v} (", text, count=1)
    elif op == "L":
        v = rng.choice(L_BAD)
        text = re.sub(r"\((0\.0) (-?1\.0)", f"(\\1 {v}", text, count=1)
    elif op == "trace":
        text = re.sub(r"\(0\.0 (-?1\.0) ", r"(0.5 \1 ", text, count=1)
    elif op == "Lsize":
        text = re.sub(r"\(0\.0 (-?1\.0)[^)]*\)", rng.choice(["(0 1 0 0)", "(0 1 0 0 0 0 0 0 0 0)", "()", "1"]),
                      text, count=1)
    elif op == "remove":
        key = rng.choice(["segments", "csvFile", "initialSteadyState"])
        text = re.sub(rf"^{key}\b[^;]*;", "", text, count=1, flags=re.M | re.S)
    elif op == "empty":
        text = re.sub(r"segments\s*\(.*\);", "segments ();", text, flags=re.S)
    elif op == "csv":
        (case / "aFile").write_text("x")
        v = rng.choice(['"aFile/h.csv"', f'"{case}/abs/h.csv"', '""', '"."', '"postProcessing"', "123",
                        '"aFile"', '"$FOAM_CASE/x/h.csv"'])
        text = re.sub(r'csvFile\s+[^;]*;', f"csvFile {v};", text)
    else:
        key = rng.choice(["initialSteadyState", "steadyOnly"])
        v = rng.choice(["maybe", "yes", "2", "nan"])
        text = re.sub(rf"^{key}\b[^;]*;", "", text, flags=re.M) + f"{key} {v};\n"
        op = f"{key} {v}"
    fh.write_text(text)
    return f"flowHistory {op}: {v if op in ('duration', 'L', 'csv') else ''}"


def mutate_transport(rng, case):
    v = rng.choice(["0", "-1", "nan", "1e300", "1e-300", "abc", "[0 1 0 0 0 0 0] 1", "1e-30"])
    setEntry(case / "constant" / "transportProperties", "nu", v)
    return f"nu {v}"


def mutation(rng, case, pimple):
    kinds = [mutate_coeffs, mutate_coeffs, mutate_field, mutate_time, mutate_transport]
    if not pimple:
        kinds += [mutate_history, mutate_history]
    done = []
    for _ in range(rng.choice([1, 1, 1, 2])):
        k = rng.choice(kinds)
        done.append(k(rng, case) if k in (mutate_coeffs, mutate_history, mutate_transport) else k(rng, case, pimple))
    return "; ".join(done)


def foamEnv():
    out = run("env -0", ROOT).stdout
    return dict(kv.split("=", 1) for kv in out.split("\0") if "=" in kv)


def finite_field(path):
    """False if an ASCII field file holds a nan or inf."""
    return not re.search(r"\b(nan|-?inf)\b", Path(path).read_text(), re.I)


def check(case, solver, env):
    """'' if the run is acceptable, else what went wrong."""
    try:
        with open(case / "log.run", "w") as log:
            rc = subprocess.run([solver, "-case", str(case)], stdout=log, stderr=subprocess.STDOUT, env=env,
                                timeout=60).returncode
    except subprocess.TimeoutExpired:
        return "hung (60 s)"
    text = (case / "log.run").read_text(errors="replace")
    if rc < 0 or rc >= 128:
        # pimpleFoam (not ours) aborts with SIGABRT after its own fatal message on some bad input (wrong
        # dimensions of nu, say); the library and the driver never do
        upstream = re.search(r"FOAM FATAL.*?From function ([^\n]*)\n.*FOAM aborting", text, re.S)
        if solver == "pimpleFoam" and rc == -6 and upstream and "shearThickening" not in upstream.group(1):
            return ""
        return f"died by a signal (rc {rc})"
    if rc != 0:
        return "" if "FOAM FATAL" in text else f"exit {rc} without a fatal message"
    if solver == "pimpleFoam":
        times = [d for d in case.iterdir() if d.is_dir() and re.fullmatch(r"[-+.eE0-9]+", d.name)]
        last = max(times, key=lambda d: float(d.name))
        for fld in ("nn", "Pi", "U"):
            if not (last / fld).exists():
                return f"exit 0 without {last.name}/{fld}"
            if not finite_field(last / fld):
                return f"exit 0 with a NaN/inf in {last.name}/{fld}"
        return ""
    m = re.search(r"^CSV: (.*)$", text, re.M)
    if not m or not Path(m.group(1).strip('"')).is_file():
        return "exit 0 without the CSV"
    lines = Path(m.group(1).strip('"')).read_text().splitlines()
    n = re.search(r"^(?:Steps|Steady states) (\d+)", text, re.M)
    if not n or len(lines) - 1 != int(n.group(1)) + (0 if "Steady states" in n.group(0) else 1):
        return f"exit 0 with {len(lines) - 1} CSV rows ({n.group(0) if n else 'no step count'})"
    data = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    if not np.all(np.isfinite(data)):
        return "exit 0 with a NaN/inf in the CSV"
    return ""


@pytest.fixture(scope="module")
def templates(tmp_path_factory):
    base = tmp_path_factory.mktemp("fuzz")
    drv = homogeneousCase(base / "driver", [(0.5, shearL(1.0)), (0.5, shearL(-1.0))], 0.1, "exact")
    run("blockMesh > log.blockMesh 2>&1", drv)
    cou = couetteCase(base / "couette", 1.0, nCells=3, strainPerStep=0.1, strain=0.5)
    run("blockMesh > log.blockMesh 2>&1", cou)
    return base, drv, cou


@pytest.mark.slow
def test_fuzz_inputs(templates, capsys):
    base, drv, cou = templates
    env = foamEnv()
    jobs = []
    for i in range(N_DRIVER + N_PIMPLE):
        pimple = i >= N_DRIVER
        rng = random.Random(SEED * 100003 + i)
        case = base / f"m{i:03d}"
        shutil.copytree(cou if pimple else drv, case)
        jobs.append((i, case, "pimpleFoam" if pimple else "shearThickeningHomogeneousFoam",
                     mutation(rng, case, pimple)))
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda j: check(j[1], j[2], env), jobs))
    bad = [f"#{i} {solver} [{what}]: {res}" for (i, _, solver, what), res in zip(jobs, results) if res]
    stopped = sum("FOAM FATAL" in (c / "log.run").read_text(errors="replace") for _, c, _, _ in jobs)
    print(f"{len(jobs)} mutated runs: {stopped} stopped with a fatal message, {len(jobs) - stopped - len(bad)} ran"
          f" to the end, {len(bad)} unacceptable")
    assert not bad, "\n".join(bad)
    # the mutations must not all be rejected at the first entry: some runs must finish
    assert len(jobs) - stopped >= 20
