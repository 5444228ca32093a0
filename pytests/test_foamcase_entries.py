"""foamcase.setEntries (planar.copy and the studies' entries go through it) changes the entries given
and leaves the others' values and spelling: PyFoam writes every switch of a dictionary as yes/no,
so a user's `runTimeModifiable false;` or `advection off;` changed its spelling. The other
dictionaries the package rewrites (the contraction's 0.orig fields, the channel's setFieldsDict)
go through the same foamcase.editDictionary."""
import re
import shutil

from shearthickening import cases
from shearthickening.foamcase import CASES, setEntries
from studies.contraction import contraction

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


def test_the_rewritten_fields_and_setFieldsDict_keep_switches(tmp_path, monkeypatch):
    """The shipped files have no switch; one is added to each (PyFoam reads a top-level entry the
    same as a nested one, and the nesting is covered above)."""
    src = tmp_path / "cases"
    shutil.copytree(CASES / "contraction", src / "contraction")
    for field in ("U", "p", "nn"):
        with open(src / "contraction" / "0.orig" / field, "a") as f:
            f.write("\nuserSwitch off;\n")
    monkeypatch.setattr(contraction, "CASES", src)
    # ends and inlet rewrite 0.orig/p and nn; the periodic column rewrites U, p and nn
    for case in (contraction.contractionCase(tmp_path / "a", n=4, ends="uniform", inlet="developed"),
                 contraction.columnCase(tmp_path / "b", n=4, periodic=True)):
        for field in ("U", "p", "nn"):
            assert ("userSwitch", "off") in SWITCH.findall((case / "0.orig" / field).read_text()), (case, field)
    assert "uniformJump" in (tmp_path / "b" / "0.orig" / "p").read_text()   # the rewrite happened
    f = tmp_path / "system" / "setFieldsDict"
    f.parent.mkdir()
    f.write_text((CASES / "channel" / "system" / "setFieldsDict").read_text() + "\nuserSwitch true;\n")
    cases.channelSetFields(tmp_path, [[0.3, 0.1, 0], [0.1, 0.3, 0], [0, 0, 0.4]], 1.0)
    assert SWITCH.findall(f.read_text()) == [("userSwitch", "true")] and "(-1e9 1.0 -1e9)" in f.read_text()


def test_pasted_block_carries_every_model_entry(tmp_path):
    """pasteCoeffs takes every model entry of the table (the regularisation, its lengths, the jamming
    limit as well as the coefficients), so the pasted case runs the model of the block."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    from shearthickening.foamcase import copyCase, pasteCoeffs
    from shearthickening.params import Parameters, fromCoeffsDict, toCoeffsDict
    p = Parameters(phi=0.55, alpha=100.0, PiStar=2.0, chiMax=1e3, gammaXi=0.05, ell=0.1, phiJ1=0.64, phiJ2=0.58)
    case = copyCase(CASES / "couette", tmp_path / "c")
    block = "shearThickeningCoeffs\n{\n" + "".join(f"    {k} {v};\n" for k, v in toCoeffsDict(p).items()) + "}\n"
    pasteCoeffs(case, block)
    coeffs = ParsedParameterFile(str(case / "constant" / "turbulenceProperties")).content["laminar"]["shearThickeningCoeffs"]
    assert "xiJ1" not in coeffs and fromCoeffsDict(dict(coeffs)) == p   # the case's options are read and ignored
