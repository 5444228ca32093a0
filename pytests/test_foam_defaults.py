"""The one table of dictionary entries (shearthickening.params.COEFFS) against what the library does.

Every default in the table must be the value the library prints and uses when the entry is missing,
every default the library prints must be in the table, and every range must be enforced with a
fatal error naming the entry. The C++ reader is written apart from the table, so an edit of either
side without the other fails here.
"""
import re
import numpy as np
import pytest
from shearthickening.foamcase import homogeneousCase, runHomogeneous, shearL, setEntry, removeEntry, addCoeff
from shearthickening.params import COEFFS, ENTRIES, NUMERICS

pytestmark = pytest.mark.foam
PAPER = ["alpha", "chi0", "beta", "phi", "PiStar", "xiJ1", "xiJ2", "jamming", "integration", "advection"]


def printedDefaults(log):
    return dict(re.findall(r"^\s*shearThickening: (\w+) not given, default (.*)$", log, re.M))


def same(a, b):
    try:
        return float(a) == float(b)
    except ValueError:
        return a == b


def setOrAdd(path, key, value):
    try:
        setEntry(path, key, value)
    except KeyError:
        addCoeff(path, f"{key} {value};")


def emptyCoeffs(case):
    tp = case / "constant" / "turbulenceProperties"
    tp.write_text(re.sub(r"shearThickeningCoeffs\s*\{[^}]*\}", "shearThickeningCoeffs {}", tp.read_text()))


def test_table_defaults_are_printed_and_used(tmp_path):
    """An empty shearThickeningCoeffs: each default of the table is printed with its value, nothing
    else is defaulted, and the run equals one with the paper's fit written out."""
    segs = [(1.0, shearL(1.0)), (1.0, shearL(-1.0))]
    full = homogeneousCase(tmp_path / "full", segs, 0.1, "exact")
    bare = homogeneousCase(tmp_path / "bare", segs, 0.1, "exact")
    emptyCoeffs(bare)
    _, a = runHomogeneous(full)
    _, b = runHomogeneous(bare)
    printed = printedDefaults((bare / "log.run").read_text())
    # entries read only in a mode (splitWidth) are not defaulted in an empty dictionary
    expected = {e.name: str(e.default) for e in COEFFS
                if e.default is not None and not e.alternative and not e.needs}
    assert set(PAPER) <= set(printed)
    missing = {k: v for k, v in expected.items() if k not in printed or not same(printed[k], v)}
    assert not missing, f"table default not what the library prints: {missing}, printed {printed}"
    undocumented = set(printed) - set(ENTRIES)
    assert not undocumented, f"defaults printed by the library but not in the table: {undocumented}"
    # the cases differ only in advection (off in the base case, on by default): on one cell with
    # uniform U its solve leaves nn unchanged up to the nn solver's tolerance 1e-12
    for k in a:
        assert np.allclose(a[k], b[k], rtol=1e-10, atol=1e-10), (k, abs(a[k] - b[k]).max())


def test_required_entries_are_required(tmp_path):
    """Entries without a default in the table (chiMax, fFixed) are needed only in their mode."""
    required = {e.name: e.needs for e in COEFFS if e.default is None}
    assert {"chiMax", "fFixed"} <= set(required)
    for key in ("chiMax", "fFixed"):
        mode = required[key]
        case = homogeneousCase(tmp_path / key, [(1.0, shearL(1.0))], 0.1, "exact")
        setOrAdd(case / "constant" / "turbulenceProperties", *mode)
        rc, log = runHomogeneous(case, check=False)
        assert rc == 1 and f"Entry {key} missing" in log, log[-2000:]


def test_alternative_pair_defaults(tmp_path):
    """phiJ1, phiJ2 (the table's alternative to xiJ1, xiJ2): one given, the other its table default."""
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    tp = case / "constant" / "turbulenceProperties"
    removeEntry(tp, "xiJ1")
    removeEntry(tp, "xiJ2")
    addCoeff(tp, "phiJ1 0.65;")
    runHomogeneous(case)
    printed = printedDefaults((case / "log.run").read_text())
    assert ENTRIES["phiJ2"].alternative and same(printed["phiJ2"], str(ENTRIES["phiJ2"].default))


def outside(e):
    """A value just outside a table entry's range: its upper bound where that is exclusive and below
    the 1e50 guard, else its lower bound (minus one where that is allowed)."""
    if e.hi < 1e50 and not e.hiIncl:
        return repr(float(e.hi))
    return repr(float(e.lo - 1 if e.loIncl else e.lo))


# the ranged entries with a default (the required ones are read only in their mode)
CHECKED = sorted(e.name for e in COEFFS if e.kind in ("scalar", "integer") and e.default is not None)


def test_table_ranges_are_read():
    assert {"alpha", "chi0", "beta", "phi", "PiStar", "stabilisation", "maxTangentGain"} <= set(CHECKED)


@pytest.mark.parametrize("key", CHECKED)
def test_table_range_is_enforced(tmp_path, key):
    bad = outside(ENTRIES[key])
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    tp = case / "constant" / "turbulenceProperties"
    if key.startswith("phiJ"):
        removeEntry(tp, "xiJ1")
        removeEntry(tp, "xiJ2")
    setOrAdd(tp, key, bad)
    rc, log = runHomogeneous(case, check=False)
    assert rc == 1 and f"Coefficient {key} = " in log and "out of range" in log, log[-2000:]


# ---------------------------------------------------------------- numerics { }
NUMERICS_ENTRIES = {e.name: e for e in NUMERICS}


def test_numerics_table_is_apart():
    """The developers' switches are in params.NUMERICS, not in the user's table."""
    assert {"split", "nnSolve", "tangent", "velocityGradient", "stabilisationStencil"} == set(NUMERICS_ENTRIES)
    assert not set(NUMERICS_ENTRIES) & set(ENTRIES)


@pytest.mark.parametrize("key", sorted(NUMERICS_ENTRIES))
def test_numerics_words_are_checked(tmp_path, key):
    """In numerics { }: each word of the table runs and is echoed when not the default; any other
    word stops naming the entry and the allowed words."""
    e = NUMERICS_ENTRIES[key]
    for w in e.words[1:]:
        case = homogeneousCase(tmp_path / w, [(0.2, shearL(1.0))], 0.1, "exact")
        addCoeff(case / "constant" / "turbulenceProperties", f"numerics {{ {key} {w}; }}")
        runHomogeneous(case)
        text = (case / "log.run").read_text()
        assert f"shearThickening: numerics {{ {key} {w}; }}" in text and "belongs in" not in text, text[-2000:]
        assert key not in printedDefaults(text)
    case = homogeneousCase(tmp_path / "bad", [(0.2, shearL(1.0))], 0.1, "exact")
    addCoeff(case / "constant" / "turbulenceProperties", f"numerics {{ {key} bogus; }}")
    rc, log = runHomogeneous(case, check=False)
    allowed = re.search(rf"{key} bogus: unknown; allowed: (.*)$", log, re.M)
    assert rc == 1 and allowed and set(allowed.group(1).split()) == set(e.words), log[-2000:]


def test_numerics_unknown_entry_is_an_error(tmp_path):
    """A mistyped comparison would run the default: an error naming the closest entry."""
    case = homogeneousCase(tmp_path / "c", [(0.2, shearL(1.0))], 0.1, "exact")
    addCoeff(case / "constant" / "turbulenceProperties", "numerics { spilt plain; }")
    rc, log = runHomogeneous(case, check=False)
    assert rc == 1 and "numerics: unknown entry spilt; did you mean split?" in log, log[-2000:]
    case = homogeneousCase(tmp_path / "d", [(0.2, shearL(1.0))], 0.1, "exact")
    addCoeff(case / "constant" / "turbulenceProperties", "numerics plain;")
    rc, log = runHomogeneous(case, check=False)
    assert rc == 1 and "Entry numerics must be a dictionary" in log, log[-2000:]


def test_numerics_old_spelling_is_read_with_a_warning(tmp_path):
    """tangent frozen at the top level (its place before issue 24): read, with a warning saying where
    it belongs, and the run is bit for bit the one with numerics { tangent frozen; }."""
    segs = [(0.5, shearL(1.0)), (0.5, shearL(-1.0))]
    old = homogeneousCase(tmp_path / "old", segs, 0.1, "exact", coeffs={"tangent": "frozen"})
    new = homogeneousCase(tmp_path / "new", segs, 0.1, "exact")
    addCoeff(new / "constant" / "turbulenceProperties", "numerics { tangent frozen; }")
    _, a = runHomogeneous(old)
    _, b = runHomogeneous(new)
    text = (old / "log.run").read_text()
    assert ("tangent in shearThickeningCoeffs is read, but belongs in its subdictionary numerics: "
            "write it as numerics { tangent frozen; }") in text, text[-2000:]
    assert "unknown entry" not in text
    for t in (text, (new / "log.run").read_text()):
        assert "shearThickening: numerics { tangent frozen; }" in t
    for k in a:
        assert np.array_equal(a[k], b[k]), k
