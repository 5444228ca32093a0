"""studies/spatial/render.py's picture of the full annulus (wideGapCouette mesh=annulus) on a
coarse mesh: its ellipses come from shearthickening.render.gridCells, the rule the planar
renderer uses, and every cell of a 4 x 16 annulus gets one. Before, the script kept the cell
nearest each point of a 20 x 20 grid if within half a spacing: 56 of the 64 cells, and on
8 x 32 cells 160 of the 196 grid points inside the annulus (the shown 20 x 96 mesh is fine
enough for either rule); the shared rule at the median cell's spacing picked 53 of the 64.
A real run: 4 x 16 cells at Omega = 0.01 to t1 = 2 (about 2 s)."""
from pathlib import Path

import pytest

from shearthickening import render as planarRender
from shearthickening.cases import runCase

from studies.spatial import render  # noqa: E402

pytestmark = pytest.mark.foam   # runs OpenFOAM


@pytest.fixture(scope="module")
def annulus(tmp_path_factory):
    case, _, _ = runCase("wideGapCouette", tmp_path_factory.mktemp("annulus") / "c", "Omega=0.01", "t1=2",
                         "mesh=annulus", "n=4", "nTheta=16")
    return case


def test_annulus_picture_puts_an_ellipse_in_every_cell_of_a_coarse_mesh(annulus, tmp_path, monkeypatch):
    picks = []

    def spy(g, n):   # the script must pick through the shared rule, not a copy of its own
        pick, sp = gridCells(g, n)
        picks.append((g.n_cells, pick.size))
        return pick, sp

    gridCells = planarRender.gridCells
    monkeypatch.setattr(planarRender, "gridCells", spy)
    png = render.render(annulus, tmp_path / "annulus.png", "4 x 16")
    assert Path(png).stat().st_size > 0
    assert picks == [(64, 64)]   # distinct cells (np.unique), one ellipse each
