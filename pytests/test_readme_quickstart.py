"""The README's quick start, exactly as printed, turns a stock OpenFOAM v1912 tutorial into a case of
the model: its blocks are added to OpenFOAM's own planarContraction (pimpleFoam, laminar Maxwell) and
the case runs a few steps, published and (its commented line switched on) regularised.

Each block of the README's quick start begins `// <file>: ...`; a block for a file the tutorial has
is appended to it (OpenFOAM merges a repeated sub-dictionary such as divSchemes into the first), one
for a file it lacks (0/nn, 0/xi) is the file."""
import re
import shutil
from pathlib import Path

import pytest

from shearthickening.foamcase import readField, run, setEntry

pytestmark = pytest.mark.foam
ROOT = Path(__file__).resolve().parents[1]
TUTORIAL = "incompressible/pimpleFoam/laminar/planarContraction"
SOURCES = (ROOT / "build" / "openfoam-src" / "tutorials", Path("/usr/share/doc/openfoam-examples/examples"))
REGULARISED = "// regularisation xiRelaxation;"


def quickStart():
    """[(file, block text)] of the README's quick start, in order."""
    text = (ROOT / "README.md").read_text()
    section = re.search(r"^## Quick start.*?$(.*?)^## ", text, re.M | re.S).group(1)
    blocks = re.findall(r"^```[a-z]*\n(.*?)^```", section, re.M | re.S)
    return [(re.match(r"// ([\w/]+):", b).group(1), b) for b in blocks]


def stockTutorial(dest):
    src = next((s / TUTORIAL for s in SOURCES if (s / TUTORIAL).is_dir()), None)
    assert src is not None, f"OpenFOAM's {TUTORIAL} not found in {[str(s) for s in SOURCES]}"
    return shutil.copytree(src, dest)


def test_quick_start_covers_every_file():
    files = [f for f, _ in quickStart()]
    assert files == ["system/controlDict", "constant/turbulenceProperties", "system/fvSchemes",
                     "system/fvSolution", "0/nn", "0/xi"]
    blocks = dict(quickStart())
    assert "div((nuEff*dev2(T(grad(U)))))" in blocks["system/fvSchemes"]
    assert '"(nn|xi)Final"' in blocks["system/fvSolution"]
    assert REGULARISED in blocks["constant/turbulenceProperties"]


@pytest.mark.parametrize("model", ["published", "regularised"])
def test_quick_start_runs_a_stock_tutorial(tmp_path, model):
    case = stockTutorial(tmp_path / model)
    for f, block in quickStart():
        if f == "0/xi" and model == "published":
            continue
        if model == "regularised":
            block = block.replace(REGULARISED, REGULARISED[3:])
        path = case / f
        path.write_text((path.read_text() + "\n" if path.exists() else "") + block)
    setEntry(case / "system" / "controlDict", "endTime", 5 * 2e-4)      # five of the tutorial's steps
    setEntry(case / "system" / "controlDict", "writeInterval", 5 * 2e-4)
    run("blockMesh > log.blockMesh 2>&1", case)
    r = run("pimpleFoam > log.pimpleFoam 2>&1", case, check=False, timeout=600)
    log = (case / "log.pimpleFoam").read_text()
    assert r.returncode == 0, log[-3000:]
    assert "Selecting laminar stress model shearThickening" in log
    assert "not given, default" in log and "nan" not in log.lower()
    assert log.count("\nTime = ") == 5 and "End" in log
    nn = readField(case / "0.001" / "nn")
    assert nn.shape[1] == 6 and abs(nn).max() > 0
    which = "xiRelaxation" if model == "regularised" else "none"
    assert re.search(rf"shearThickening: xiJ1 .* regularisation {which}\b", log)
    assert ("shearThickening: regularisation not given" in log) == (model == "published")
