"""cavityfields reads the meshes cases/cavityRegularised makes, uniform or graded (blockMesh's one
n x n block, simpleGrading), from the written cell centres, and refuses any other mesh with a
ValueError that says what it reads (the uniform mesh's check: test_spatial_cavity.py)."""
import re

import numpy as np
import pytest

from studies.cavity import cavityfields as cf

from studies import planar
from shearthickening.foamcase import run

pytestmark = pytest.mark.foam   # runs OpenFOAM


def graded(case, grading):
    bm = case / "system" / "blockMeshDict"
    text, k = re.subn(r"simpleGrading\s*\(\s*1\s+1\s+1\s*\)", f"simpleGrading ({grading})", bm.read_text())
    assert k == 1, "the tutorial's block is no longer simpleGrading (1 1 1)"
    bm.write_text(text)
    return case


def test_graded_mesh_pressure_is_the_reference_root_in_every_cell(tmp_path):
    """Cells 4 times larger at one wall than at the other, fine at the lid and on the right: the
    gradient rebuilt from the cell widths and the linear weights gives the written Pi as the only
    root in every cell. Measured 9e-14 (12 x 12, t = 5), as on the uniform mesh; 1e-9 keeps the
    margin of test_spatial_cavity's uniform check; the uniform reading (h = 1/n, the mean for the
    face value) missed by 2.3 (relative) here."""
    case = graded(planar.copy("cavityRegularised", tmp_path / "c", n=12, endTime=5, writeInterval=10), "0.25 4 1")
    assert planar.run(case)[0] == 0, (case / "log.pimpleFoam").read_text()[-2000:]
    s = cf.state(case, "5")
    roots, counts = cf.roots(s)
    Pi = s["Pi"].ravel()
    assert np.all(counts == 1), np.bincount(counts)
    assert np.max(np.abs(roots[:, 0] - Pi) / np.abs(Pi)) < 1e-9
    assert s["dx"][0] / s["dx"][-1] == pytest.approx(4) and s["dy"][-1] / s["dy"][0] == pytest.approx(4)
    assert s["area"].sum() == pytest.approx(1, abs=1e-14)   # the unit square, to round-off


def test_other_meshes_are_refused_with_what_is_read(tmp_path):
    case = planar.copy("cavityRegularised", tmp_path / "c", n=8)
    bm = case / "system" / "blockMeshDict"
    bm.write_text(re.sub(r"\$n\s+\$n\s+1", "$n 6 1", bm.read_text()))   # 8 x 6 cells
    run("blockMesh > log.blockMesh 2>&1", case)
    with pytest.raises(ValueError, match=r"reads blockMesh's single n x n block .* this mesh's 48 cells are not one"):
        cf.state(case, "0")
