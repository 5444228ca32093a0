"""The one table of shearThickeningCoeffs entries (params.COEFFS) against Parameters, and the one
mapping between them (toCoeffsDict, fromCoeffsDict). The C++ reader is tested against the same
table in test_foam_defaults.py."""
import dataclasses
import math

import pytest

from shearthickening.params import (COEFFS, ENTRIES, MODEL_ENTRIES, Parameters, ParameterError, checkEntry,
                                    fromCoeffsDict, toCoeffsDict)

FIELDS = {f.name: f for f in dataclasses.fields(Parameters)}
CASES = [Parameters(), Parameters(phi=0.52, alpha=0.0, beta=30.0, PiStar=2.5),
         Parameters(phiJ1=0.64, phiJ2=0.58), Parameters(chiMax=1e4), Parameters(gammaXi=0.05, ell=0.1),
         Parameters(phi=0.5, chiMax=50.0, gammaXi=0.005, ell=0.0, xiJ1=0.9, xiJ2=0.7)]


@pytest.mark.parametrize("p", CASES)
def test_round_trip(p):
    d = toCoeffsDict(p)
    assert set(d) <= set(MODEL_ENTRIES)
    assert fromCoeffsDict(d) == p
    assert fromCoeffsDict({k: str(v) for k, v in d.items()}) == p        # as text, read from a file


def test_the_fitted_options_reach_the_dictionary():
    """The regularisation, its lengths and the jamming limit are written (issue 24: they were not)."""
    d = toCoeffsDict(Parameters(gammaXi=0.05, ell=0.2, chiMax=100.0))
    assert (d["regularisation"], d["gammaXi"], d["ell"], d["jamming"], d["chiMax"]) == \
        ("xiRelaxation", 0.05, 0.2, "limit", 100.0)


def test_every_parameter_has_an_entry_with_its_default():
    """Each Parameters field but etaS (OpenFOAM's nu) and threeD (the word xiRelaxation3D of the
    entry regularisation) is a table entry; a field's default is the table's (None: derived or
    required)."""
    assert set(FIELDS) - {"etaS", "threeD"} == {e.field for e in COEFFS if e.field}
    assert "xiRelaxation3D" in ENTRIES["regularisation"].words
    for e in COEFFS:
        if e.field and e.default is not None and not e.name[:4] in ("xiJ1", "xiJ2", "phiJ"):
            assert FIELDS[e.field].default == e.default, e.name
    # the jamming pairs default as a pair: xiJ to the paper's, phiJ (an alternative) to none
    assert FIELDS["phiJ1"].default is None and ENTRIES["phiJ1"].alternative
    p = Parameters()
    assert (p.xiJ1, p.xiJ2) == (ENTRIES["xiJ1"].default, ENTRIES["xiJ2"].default)
    assert fromCoeffsDict({}) == p


def outside(e):
    """A value just outside an entry's range: its upper bound where that is finite and not the
    1e50 guard, else its lower bound (minus one where allowed)."""
    if e.hi is not None and e.hi < 1e50 and not e.hiIncl:
        return e.hi
    return e.lo - 1 if e.loIncl else e.lo


RANGED = [e for e in COEFFS if e.kind in ("scalar", "integer") and e.lo != "chi0"]


@pytest.mark.parametrize("e", RANGED, ids=lambda e: e.name)
def test_range_is_the_tables(e):
    assert not e.inRange(outside(e))
    with pytest.raises(ParameterError, match=rf"{e.name} = .* out of range; allowed: "):
        checkEntry(e.name, outside(e))


@pytest.mark.parametrize("e", [e for e in RANGED if e.field], ids=lambda e: e.name)
def test_parameters_refuse_what_the_table_refuses(e):
    """Parameters checks its fields itself; it refuses every value the table refuses at the table's
    lower bound (the bound below which a value is unphysical; 1e50 is a guard of the C++ only)."""
    bad = e.lo - 1 if e.loIncl else e.lo
    pair = {"xiJ1": dict(xiJ1=0.88, xiJ2=0.78), "xiJ2": dict(xiJ1=0.88, xiJ2=0.78), "phiJ": dict(phiJ1=0.65, phiJ2=0.57)}.get(e.name[:4], {})
    kw = {**pair, e.field: bad}
    if e.name == "ell":
        kw["gammaXi"] = 0.05
    with pytest.raises(ParameterError, match=e.name):
        Parameters(**kw)


def test_modes_need_their_entries():
    for d, missing in (({"jamming": "limit"}, "chiMax"), ({"regularisation": "xiRelaxation", "ell": 0.1}, "gammaXi"),
                       ({"regularisation": "xiRelaxation", "gammaXi": 0.05}, "ell")):
        with pytest.raises(ParameterError, match=f"entry {missing} missing"):
            fromCoeffsDict(d)
    # read only in their mode, as the C++ does
    assert fromCoeffsDict({"chiMax": 10.0, "gammaXi": 0.05}) == Parameters()
    with pytest.raises(ParameterError, match="chiMax = 2.0 is out of range"):
        fromCoeffsDict({"jamming": "limit", "chiMax": 2.0})


def test_bad_dictionaries_are_named():
    with pytest.raises(ParameterError, match="unknown entry 'chiMx'.*'chiMax'"):
        fromCoeffsDict({"chiMx": 10})
    with pytest.raises(ParameterError, match="integration 'euler': unknown; allowed: exact implicit"):
        fromCoeffsDict({"integration": "euler"})
    with pytest.raises(ParameterError, match="either as xiJ1/xiJ2 or as phiJ1/phiJ2"):
        fromCoeffsDict({"xiJ1": 0.9, "phiJ2": 0.57})
    with pytest.raises(ParameterError, match="friction fixed"):
        fromCoeffsDict({"friction": "fixed", "fFixed": 0.5})
    with pytest.raises(ParameterError, match="illPosedCheck = 2.5 is out of range"):
        checkEntry("illPosedCheck", 2.5)
    assert checkEntry("writeFields", ["xi", "f"]) == "(xi f)" and checkEntry("advection", "off") == "off"


def test_table_is_consistent():
    for e in COEFFS:
        assert e.meaning and e.unit
        if e.needs:   # read only in that mode; required there unless it has a default
            assert e.needs[1] in ENTRIES[e.needs[0]].words, e.name
            assert e.default is None or e.inRange(e.default), e.name
        elif e.kind in ("scalar", "integer"):
            assert e.inRange(e.default), e.name
        elif e.kind == "word":
            assert e.default == e.words[0], e.name
    assert math.isfinite(ENTRIES["PiStar"].lo) and ENTRIES["PiStar"].lo > 0
