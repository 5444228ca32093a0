"""foamcase.setEntries (planar.copy and the studies' entries go through it) changes the entries given
and leaves the others' values and spelling: PyFoam writes every switch of a dictionary as yes/no,
so a user's `runTimeModifiable false;` or `advection off;` changed its spelling."""
import re
import shutil

from shearthickening.foamcase import CASES, setEntries

SWITCH = re.compile(r"^\s*(\w+)\s+(on|off|true|false|yes|no)\s*;", re.M)


def test_switches_keep_their_spelling(tmp_path):
    for name in ("controlDict", "fvSolution"):   # false at the top and in sub-dictionaries
        f = tmp_path / name
        shutil.copy(CASES / "channel" / "system" / name, f)
        before = SWITCH.findall(f.read_text())
        setEntries(f, {"endTime": 7.0} if name == "controlDict" else {"PIMPLE/nOuterCorrectors": 3})
        assert SWITCH.findall(f.read_text()) == before and "false" in dict(before).values(), name
    assert re.search(r"^endTime\s+7\.0;", (tmp_path / "controlDict").read_text(), re.M)
    f = tmp_path / "turbulenceProperties"   # the model's switches, two levels down
    f.write_text("FoamFile { version 2.0; format ascii; class dictionary; object turbulenceProperties; }\n"
                 "simulationType laminar;\nlaminar { model shearThickening; shearThickeningCoeffs "
                 "{ advection off; writeStress on; phi 0.5; } }\n")
    setEntries(f, {"laminar/shearThickeningCoeffs/phi": 0.55, "laminar/shearThickeningCoeffs/advection": "on"})
    assert SWITCH.findall(f.read_text()) == [("advection", "on"), ("writeStress", "on")]
    assert re.search(r"phi\s+0\.55;", f.read_text())
