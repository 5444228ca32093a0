"""Fuzz of a case this project did not write: OpenFOAM v1912's planarContraction tutorial switched
to the model (pytests/stock.py), 300 seeded mutations of its dictionaries, each run for real (one
pimpleFoam step, 15 outer correctors).

Acceptable outcomes (test_fuzz.check): a fatal message, or a finished run with every field present
and finite. On top of that, here:
* no false diagnosis: a fatal message names what was mutated (the entry, the field or its file),
  or is about the physics the mutation changed (jamming for the model's jamming inputs);
* no exit 0 from a physically impossible input (a negative viscosity, phi outside (0, 1), an nn
  that is not positive semidefinite, ...).
"""
import random
import re
import shutil
from concurrent.futures import ThreadPoolExecutor

import pytest

import stock
from shearthickening.foamcase import run
from test_fuzz import BAD_SCALARS, CHOICE_GOOD, CHOICES, COEFFS, check, foamEnv

pytestmark = pytest.mark.foam

N = 300
SEED = 29

# inputs no suspension has: a run with one of these must not exit 0
IMPOSSIBLE_COEFF = {"alpha": lambda v: v < 0, "chi0": lambda v: v <= 0, "beta": lambda v: v <= 3,
                    "phi": lambda v: not 0 < v < 1, "PiStar": lambda v: v <= 0, "xiJ1": lambda v: v <= 0,
                    "xiJ2": lambda v: v <= 0, "gammaXi": lambda v: v <= 0, "ell": lambda v: v < 0}
JAMMING_INPUTS = {"phi", "xiJ1", "xiJ2", "phiJ1", "phiJ2", "chi0", "PiStar", "alpha", "beta", "nn", "chiMax",
                  "jamming", "Uinlet", "deltaT", "nu"}


def number(s):
    try:
        return float(s)
    except ValueError:
        return None


def mutateCoeff(rng, case):
    tp = case / "constant" / "turbulenceProperties"
    key = rng.choice(COEFFS + CHOICES)
    val = rng.choice(BAD_SCALARS + ["0.3", "0.7", "1e-3", "10"]) if key in COEFFS else \
        rng.choice(["maybe", "", "0"] + CHOICE_GOOD.get(key, []))
    text = tp.read_text()
    text = re.sub(rf"\b{key}\s+[^;]*;", "", text)
    tp.write_text(text.replace("initialNN", f"{key} {val}; initialNN", 1))
    v = number(val)
    impossible = key in IMPOSSIBLE_COEFF and v is not None and v == v and IMPOSSIBLE_COEFF[key](v)
    return [key], f"{key} {val!r}", impossible


def mutateNN(rng, case):
    f = case / "0" / "nn"
    op = rng.choice(["internal", "internal", "inlet", "dims", "bc"])
    if op == "internal":   # initialNN read, so that the file's value is what the model starts from
        v = rng.choice(["(0.2 0 0 0.2 0 0.2)", "(-0.1 0 0 0.3 0 0.3)", "(0 1 0 0 0 0)", "(nan 0 0 0 0 0)",
                        "(1e300 0 0 1e300 0 1e300)", "(0.3 0.1 0 0.2 0 0.1)", "(1 2 3)"])
        stock.sub(f, r"internalField\s+[^;]*;", f"internalField uniform {v};")
        tp = case / "constant" / "turbulenceProperties"
        tp.write_text(tp.read_text().replace("initialNN isotropic", "initialNN read"))
        return ["nn"], f"0/nn internalField {v}", v in ("(-0.1 0 0 0.3 0 0.3)", "(0 1 0 0 0 0)")
    if op == "inlet":
        v = rng.choice(["(0.2 0 0 0.2 0 0.2)", "(0.9 0 0 0.9 0 0.9)", "(-1 0 0 0 0 0)", "(nan 0 0 0 0 0)"])
        stock.sub(f, r"inlet\s*\{[^}]*\}", f"inlet {{ type fixedValue; value uniform {v}; }}")
        return ["nn", "inlet"], f"0/nn inlet {v}", v == "(-1 0 0 0 0 0)"
    if op == "dims":
        d = rng.choice(["[0 2 -2 0 0 0 0]", "[0 1 0 0 0 0 0]"])
        stock.sub(f, r"dimensions\s+[^;]*;", f"dimensions {d};")
        return ["nn"], f"0/nn dimensions {d}", False
    t = rng.choice(["fixedValue", "slip", "calculated", "nonsense"])
    stock.sub(f, r'"\.\*"\s*\{[^}]*\}', f'".*" {{ type {t}; }}')
    return ["nn"], f"0/nn boundaries {t}", False


def mutateSchemes(rng, case):
    fs = case / "system" / "fvSchemes"
    op = rng.choice(["remove nn", "remove dev2", "remove Sigma", "nn scheme", "ddt"])
    if op.startswith("remove"):
        key = {"remove nn": r"div\(phi,nn\)", "remove dev2": r"div\(\(nuEff\*dev2\(T\(grad\(U\)\)\)\)\)",
               "remove Sigma": r"div\(Sigma\)"}[op]
        stock.sub(fs, key + r"[^;]*;", "")
        return [re.sub(r"\\", "", key)], f"fvSchemes {op}", False
    if op == "nn scheme":
        s = rng.choice(["Gauss linear", "Gauss linearUpwind grad(nn)", "Gauss vanAlbada", "Gauss nonsense"])
        stock.sub(fs, r"div\(phi,nn\)[^;]*;", f"div(phi,nn) {s};")
        return ["div(phi,nn)", "nonsense"], f"div(phi,nn) {s}", False
    s = rng.choice(["Euler", "CrankNicolson 0.9", "steadyState"])
    stock.sub(fs, r"default\s+backward;", f"default {s};")
    return ["ddtSchemes", "steady"], f"ddt {s}", False


def mutateSolution(rng, case):
    fv = case / "system" / "fvSolution"
    op = rng.choice(["remove nn", "relTol", "outer"])
    if op == "remove nn":
        fv.write_text(fv.read_text().replace('"(U|nn)', '"(U)'))
        return ["nn"], "fvSolution without the nn solver", False
    if op == "relTol":
        v = rng.choice(["0.5", "0.9", "0", "-1"])
        stock.sub(fv, r"relTol\s+0\.1;", f"relTol {v};")
        return ["relTol"], f"U/nn relTol {v}", False
    v = rng.choice(["1", "2", "50", "0"])
    stock.sub(fv, r"nOuterCorrectors\s+15;", f"nOuterCorrectors {v};")
    return ["nOuterCorrectors"], f"nOuterCorrectors {v}", False


def mutateFlow(rng, case):
    op = rng.choice(["nu", "nu", "Uinlet", "deltaT"])
    if op == "nu":
        v = rng.choice(["0", "-1e-5", "1e-3", "1e-8", "nan", "1e300"])
        stock.sub(case / "constant" / "transportProperties", r"nu\s+[^;]*;", f"nu {v};")
        return ["nu"], f"nu {v}", number(v) is not None and not number(v) > 0
    if op == "Uinlet":
        v = rng.choice(["(0.4 0 0)", "(4 0 0)", "(-0.04 0 0)", "(1e30 0 0)", "(nan 0 0)"])
        stock.sub(case / "0" / "U", r"Uinlet\s+[^;]*;", f"Uinlet {v};")
        return ["Uinlet", "U"], f"Uinlet {v}", False
    v = rng.choice(["2e-3", "2e-2", "1e-6", "0", "-2e-4"])
    cd = case / "system" / "controlDict"
    stock.sub(cd, r"^deltaT\s+[^;]*;", f"deltaT {v};", re.M)
    end = abs(number(v)) or 2e-4
    stock.sub(cd, r"^endTime\s+[^;]*;", f"endTime {end!r};", re.M)
    stock.sub(cd, r"^writeInterval\s+[^;]*;", f"writeInterval {end!r};", re.M)
    return ["deltaT"], f"deltaT {v}", False


def mutation(rng, case):
    kinds = [mutateCoeff, mutateCoeff, mutateCoeff, mutateNN, mutateNN, mutateSchemes, mutateSolution, mutateFlow,
             mutateFlow]
    keys, what, impossible = [], [], False
    for _ in range(rng.choice([1, 1, 1, 2])):
        k, w, imp = rng.choice(kinds)(rng, case)
        keys += k
        what.append(w)
        impossible |= imp
    return keys, "; ".join(what), impossible


def fatalMessage(text):
    m = re.search(r"FOAM FATAL[^\n]*\n(.*?)(?:\n\s*From function|\nFOAM exiting|\nFOAM aborting)", text, re.S)
    return m.group(1) if m else ""


def diagnosis(text, keys):
    """'' if the fatal message names one of the mutated keys or the jamming it may cause, else why not."""
    msg = fatalMessage(text)
    if not msg:
        return ""
    if any(re.search(rf"(?<![A-Za-z]){re.escape(k)}(?![A-Za-z])", msg) for k in keys):  # as a word
        return ""
    if ("Shear jammed" in msg or "diverging" in msg) and JAMMING_INPUTS & set(keys):
        return ""
    return "fatal message names none of " + ", ".join(keys) + ": " + " ".join(msg.split())[:300]


@pytest.fixture(scope="module")
def template(tmp_path_factory):
    c = stock.planarContraction(tmp_path_factory.mktemp("stockfuzz") / "template", steps=1)
    run("blockMesh > log.blockMesh 2>&1", c)
    return c


def test_fuzz_stock_tutorial(template):
    env = foamEnv()
    jobs = []
    for i in range(N):
        rng = random.Random(SEED * 100003 + i)
        case = template.parent / f"m{i:03d}"
        shutil.copytree(template, case)
        jobs.append((i, case) + mutation(rng, case))
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda j: check(j[1], "pimpleFoam", env), jobs))
    bad = []
    finished = 0
    for (i, case, keys, what, impossible), res in zip(jobs, results):
        text = (case / "log.run").read_text(errors="replace")
        stopped = "FOAM FATAL" in text
        finished += not stopped and not res
        if not res:
            res = diagnosis(text, keys)
        if not res and impossible and not stopped:
            res = "exit 0 with a physically impossible input"
        if res:
            bad.append(f"#{i} [{what}]: {res}")
    print(f"{N} mutated runs of planarContraction: {finished} ran to the end, {len(bad)} unacceptable")
    assert not bad, "\n".join(bad)
    assert finished >= 30  # the mutations leave many runnable cases, not only rejected ones
