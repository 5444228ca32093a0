"""The shipped cases are plain tutorials: each Allrun runs a copy as it is, and
the spatial ones hold exactly the defaults of shearthickening.cases, so a run
with settings changes only what its settings say.

Numbers are compared to 1e-12 relative: the tutorials write rounded
forms of values the runner computes (0.01 for 0.1 * 0.1)."""
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from shearthickening import cases
from shearthickening.foamcase import CASES, copyCase, readField, run

pytestmark = pytest.mark.foam   # runs OpenFOAM

NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
SWITCH = {"on": "yes", "true": "yes", "off": "no", "false": "no"}  # foamValue writes a setting's bool as yes/no


def tokens(path, skip=()):
    """A dictionary file as tokens: comments dropped, numbers as floats, switches as yes/no,
    without the entries named in skip."""
    text = re.sub(r"//.*", "", re.sub(r"/\*.*?\*/", "", Path(path).read_text(), flags=re.S))
    for k in skip:
        text = re.sub(rf"\b{k}\b[^;]*;", "", text, flags=re.S)
    out = []
    for t in re.findall(r"[^\s()\[\];{}]+|[()\[\];{}]", text):
        t = SWITCH.get(t, t)
        out.append(float(t) if NUMBER.match(t) else t)
    return out


def same(a, b):
    return len(a) == len(b) and all(np.isclose(x, y, rtol=1e-12, atol=0) if isinstance(x, float) and
                                    isinstance(y, float) else x == y for x, y in zip(a, b))


@pytest.mark.parametrize("kind", sorted(cases.DEFAULTS))
def test_tutorial_holds_the_defaults(tmp_path, kind):
    shipped = CASES / kind
    case = copyCase(shipped, tmp_path / kind)
    cases.setup(kind, case, cases.settings(kind))
    files = [p.relative_to(case) for p in case.rglob("*") if p.is_file() and p.parent.name in ("system", "constant", "0")]
    assert len(files) >= 10
    for f in files:
        orig = shipped / ("0.orig" if f.parts[0] == "0" else f.parts[0]) / Path(*f.parts[1:])
        skip = ("internalField",) if kind == "wideGapCouette" and f.parts[0] == "0" else ()
        assert same(tokens(orig, skip), tokens(case / f, skip)), f
    if kind == "wideGapCouette":  # the per-cell start: the reference's steady state on this mesh
        run("blockMesh > log.blockMesh 2>&1", case)
        cases.wideGapInitialFields(case, cases.settings(kind))
        for f in ("U", "nn"):
            assert np.allclose(readField(case / "0" / f), readField(shipped / "0.orig" / f), rtol=0, atol=1e-15)


@pytest.mark.parametrize("name", ["homogeneous", "couette", "couetteTransient", "channel", "contraction", "pipe", "pipeSteady",
                                  "wideGapCouette", "jamming", "cavityRegularised"])
def test_tutorial_runs_as_shipped(tmp_path, name):
    # a copy of cases/ (jamming copies its neighbours), with the project's environment sourced (run)
    shutil.copytree(CASES, tmp_path / "cases", ignore=shutil.ignore_patterns("runs", "postProcessing", "log.*"))
    dest = tmp_path / "cases" / name
    r = run("./Allrun", dest, check=False, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert "nan" not in r.stdout.lower()
    if name != "jamming":
        assert (dest / f"{name}.foam").exists()          # ParaView opens the case from this file
        assert list((dest / "postProcessing").iterdir())
    run("./Allclean", dest)
    left = {p.name for p in dest.iterdir()}
    assert left == {p.name for p in (CASES / name).iterdir()}, left
