"""A solver's -postProcess on a written time reports the wall stress of the run.

`pimpleFoam -postProcess` builds the fields and the model at each selected
time and runs the function objects without calling validate(); the model
then evaluates the read state's stress in its constructor, as validate()
does at the start of a run.  The function objects in the run at a write time
T see the stress of step T's last correct(); the written state (U, phi, nn,
Pi, Pi_0, dnnds at writePrecision 17: the doubles themselves) rebuilds that
stress exactly, as the bit-for-bit restart tests check (test_spatial_pipe.py,
test_foam_parallel_restart.py).  The same function object on the same
numbers writes the same text, so the rows at T must be equal text, not
merely close.  Without the constructor's evaluation the post-processed
stress is the solvent's alone: on the Couette's bottom wall at t = 0.25
-1.127 against the run's -9.325, on the cavity's lid at 0.75 an x force
-0.083 against -1.443.
Cases: a Couette start-up (wallShearStress, mid-transient, two write times
in one -postProcess), the steady Couette in simpleFoam, the published cavity and the regularised one (lid
force, forces; xi read back), and the regularised cavity on 2 ranks
(-parallel).
"""
from pathlib import Path

import pytest

from studies import planar
from shearthickening.foamcase import couetteCase, run, setEntries

from studies.spatial import steady_check  # noqa: E402

pytestmark = pytest.mark.foam   # runs OpenFOAM


def rows(path, t):
    """The text rows of a function object's .dat file at time name t."""
    return [l for l in path.read_text().splitlines() if l.split("\t")[0].strip() == t]


def check(case, fo, file, times, cmd):
    """Rows at each written time in the run's output (postProcessing/<fo>/0) equal those of
    the post-processing (its own directory beside it, named by a selected time)."""
    run(f"{cmd} > log.postProcess 2>&1", case)
    inRun = case / "postProcessing" / fo / "0" / file
    post = [d / file for d in (case / "postProcessing" / fo).iterdir() if d.name != "0"]
    assert len(post) == 1, post
    post = post[0]
    for t in times:
        want = rows(inRun, t)
        assert want, (t, inRun.read_text()[-2000:])
        assert rows(post, t) == want, t


def test_couette_wall_shear_stress(tmp_path):
    # gammaDot 1, deltaT 1/32 (times exact in binary), strain 0.5: the
    # particle stress is 12 times the solvent's and still rising
    case = couetteCase(tmp_path / "c", 1.0, nCells=8, strainPerStep=0.03125, strain=0.5)
    setEntries(case / "system" / "controlDict", {"writeInterval": 0.25})
    run("blockMesh > log.blockMesh 2>&1 && pimpleFoam > log.pimpleFoam 2>&1", case)
    assert (case / "0.25" / "phi").is_file() and (case / "0.5" / "Pi_0").is_file()
    check(case, "wallShearStress", "wallShearStress.dat", ["0.25", "0.5"],
          "pimpleFoam -postProcess -func wallShearStress -time 0.25:0.5")


def test_steady_couette_wall_shear_stress(tmp_path):
    # simpleFoam (the steady path), 10 iterations: written mid-iteration
    case = steady_check.toSimple(couetteCase(tmp_path / "c", 1.0, nCells=8), 10)
    run("blockMesh > log.blockMesh 2>&1 && simpleFoam > log.simpleFoam 2>&1", case)
    check(case, "wallShearStress", "wallShearStress.dat", ["10"],
          "simpleFoam -postProcess -func wallShearStress -time 10")


@pytest.mark.parametrize("tutorial", ["cavity", "cavityRegularised"])
def test_cavity_lid_force(tmp_path, tutorial):
    # 8 x 8 cells, 6 steps of 1/4 (times exact in binary), written at steps 3 and 6
    case = planar.copy(tutorial, tmp_path / "c", n=8, deltaT=0.25, endTime=1.5, writeInterval=3)
    assert planar.run(case)[0] == 0
    check(case, "lidForce", "force.dat", ["0.75", "1.5"], "pimpleFoam -postProcess -time 0.75:1.5")


def test_cavity_lid_force_parallel(tmp_path):
    # the regularised cavity (the tutorial with a decomposeParDict) on 2 ranks: processor
    # faces in the constructor's stress evaluation
    case = planar.copy("cavityRegularised", tmp_path / "c", n=8, deltaT=0.25, endTime=1.5, writeInterval=6,
                       np_=2)
    assert planar.run(case, np_=2)[0] == 0
    check(case, "lidForce", "force.dat", ["1.5"],
          "mpirun --allow-run-as-root --oversubscribe -np 2 pimpleFoam -postProcess -parallel -time 1.5")
