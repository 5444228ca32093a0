"""The cavity study's field tools on meshes too coarse to resolve the primary vortex
(studies/cavity/cavity_convergence.py fields, sampling, render): a table row and a line
saying what the mesh lacks, not a traceback; the steady table of a run too short for its
Fx at t = 400 and 1000 columns (steady --end 20). Real runs of cases/cavityRegularised: 8 x 8
to t = 20 (40 steps, about 3 s), and a 10 x 10 mesh for the picture's ellipses."""
import pytest

from studies.cavity import cavity

from studies.cavity import cavityfields as cf

from studies.cavity import cavitysampling

from studies.cavity import cavitysteady

from studies import planar
from shearthickening.foamcase import run

pytestmark = pytest.mark.foam   # runs OpenFOAM


@pytest.fixture(scope="module")
def out8(tmp_path_factory):
    """An output folder holding the steady run of 8 x 8 to t = 20 (written there), as the study lays it out."""
    out = tmp_path_factory.mktemp("cavity")
    case = planar.copy("cavityRegularised", out / "runs" / cavity.steadyName(8), n=8, endTime=20,
                       writeInterval=round(20 / cavity.TUTORIAL_DT))
    assert planar.run(case)[0] == 0, (case / "log.pimpleFoam").read_text()[-2000:]
    return out


@pytest.fixture
def study(out8, monkeypatch):
    """The study's tables written to out8 (md writes to cavity.OUT, the jobs read cavitysampling.OUT)."""
    monkeypatch.setattr(cavity, "OUT", out8)
    monkeypatch.setattr(cavitysampling, "OUT", out8)
    monkeypatch.setattr(cavitysteady, "OUT", out8)
    return out8


def test_8x8_has_no_strain_free_point(out8):
    # why the jobs below must cope: no square of four cell centres brackets E = 0 on 8 x 8
    # (9 x 9 to 14 x 14 find it at x 0.46 to 0.49, y 0.73 to 0.75:
    # cavity_convergence.py steady fields --n 9 10 11 12 13 14 --end 20)
    assert cf.primaryZero(cf.state(out8 / "runs" / "steady8", "20")) is None


def test_fields_on_8x8_gives_its_row_and_says_why(study):
    cavitysampling.fields([8], 20.0)
    text = (study / "fields.md").read_text()
    row = next(ln for ln in text.splitlines() if ln.startswith("| 8 x 8 | 20 |"))
    assert "| 64 (0) |" in row and "| none | none |" in row   # one root in each of the 64 cells; no point
    assert "8 x 8 (steady8): no strain-free point found" in text


def test_sampling_on_8x8_gives_its_row_and_says_why(study):
    cavitysampling.sampling([8], 20.0)
    text = (study / "sampling.md").read_text()
    assert next(ln for ln in text.splitlines() if ln.startswith("| 8 x 8 |")).count("| none |") == 1
    assert "8 x 8 (steady8): no strain-free point found" in text
    assert "1 mesh: no fit (Q + C n^-2 needs 3 meshes or more)" in text


def test_steady_table_of_a_short_run_has_no_empty_column(study):
    """To t = 20 no run reaches 400 + 50: the Fx at t = 400 and 1000 columns are left out, so
    the header, separator and row have the same cells (before: an empty header cell, 11 cells
    over a separator of 10)."""
    cavitysteady.steadyTable([8], 20.0)
    head, sep, row = (study / "steady.md").read_text().splitlines()[:3]
    assert head.startswith("| cells | run to t | Fx there |") and "Fx at t" not in head
    assert head.count("|") == sep.count("|") == row.count("|") == 11   # 10 cells
    assert row.startswith("| 8 x 8 | 20 | ")


@pytest.mark.parametrize("n, picked", [(10, 100), (40, 400)])
def test_render_puts_an_ellipse_in_every_cell_of_a_coarse_mesh(tmp_path, n, picked):
    """20 ellipses along the side: on 10 x 10 one per cell (before: none, the grid's points all
    more than half a spacing from every centre), on 40 x 40 one per 2 x 2 cells as before."""
    from shearthickening.render import gridCells, readPlanar
    case = planar.copy("cavityRegularised", tmp_path / "c", n=n)
    run("blockMesh > log.blockMesh 2>&1", case)
    pick, _ = gridCells(readPlanar(case, 0)[1], 20)
    assert pick.size == picked   # distinct cells (gridCells: np.unique)
