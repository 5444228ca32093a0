"""Momentum-coupled check: plane Couette with stock pimpleFoam and the library loaded.

At steady state the shear stress is uniform across the gap, so the linear
velocity profile is exact on any mesh and the wall stress (wallShearStress)
must be the flow-curve stress nu gammaDot (1 + eta_r). After strain 10 the
slowest structural mode has decayed by exp(-3.1*10) ~ 1e-13 and momentum has
diffused long since: the tolerance 1e-6 covers the solver tolerances.
"""
import numpy as np
import pytest
import shearthickening as st
from shearthickening import protocols
from shearthickening.foamcase import couetteCase, run, wallShearStress

pytestmark = pytest.mark.foam   # runs OpenFOAM


@pytest.mark.parametrize("gr", [0.01, 0.1, 1.0])
def test_steady_wall_stress_is_the_flow_curve(tmp_path, gr):
    case = couetteCase(tmp_path / "c", gr)
    run("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1", case)
    want = gr * (1.0 + protocols.flowCurve(st.Parameters(), [gr])[0]["eta_r"])
    tau = wallShearStress(case)
    top = tau["top"][1][-1, 0]          # traction on the fluid side: +x on the moving wall
    bottom = -tau["bottom"][1][-1, 0]
    assert top == pytest.approx(want, rel=1e-6) and bottom == pytest.approx(want, rel=1e-6)
    assert "nan" not in (case / "log.pimpleFoam").read_text().lower()
