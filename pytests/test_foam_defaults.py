"""The README's tables of parameters and optional entries against what the library does.

Every default in the tables must be the value the library prints and uses when the entry is missing,
every default the library prints must be in the tables, and every simple 'allowed' range must be
enforced with a fatal error naming the entry. The tables are read from README.md itself, so an edit
of either side without the other fails here.
"""
import re
import numpy as np
import pytest
from shearthickening.foamcase import ROOT, homogeneousCase, runHomogeneous, shearL, setEntry, removeEntry, addCoeff

README = (ROOT / "README.md").read_text()
NOT_IN_OPENFOAM = {"etaS"}   # the solvent viscosity is the transport model's nu (transportProperties)
PAPER = ["alpha", "chi0", "beta", "phi", "PiStar", "xiJ1", "xiJ2", "jamming", "integration", "advection"]


def table(header):
    """Rows (lists of cells) of the markdown table whose header row starts with header."""
    lines = README.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith(header))
    rows = []
    for l in lines[start + 2:]:
        if not l.startswith("|"):
            break
        rows.append([c.strip() for c in l.strip().strip("|").split("|")])
    return rows


def code(cell):
    return re.findall(r"`([^`]*)`", cell)


def readmeEntries():
    """{name: (default or None if required, allowed-range text, alternative?)} from both tables."""
    out = {}
    for name, _, allowed, default in table("| name | meaning | allowed | default"):
        names = code(name)
        alt = default.startswith("(")
        values = [v.strip() for v in default.strip("()").split(",")]
        for n, v in zip(names, values if len(values) == len(names) else [default] * len(names)):
            if n not in NOT_IN_OPENFOAM:
                out[n] = (None if v.startswith("none") else v, allowed, alt)
    for name, values, _ in table("| entry | values (default first)"):
        spans = code(values)
        first = spans[0] if spans and values.startswith("`") else values.split()[0]
        rng = re.search(r"\(([<>]=? [^)]*)\)", values)
        out[code(name)[0]] = (first, rng.group(1) if rng else "", False)
    return out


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


def test_readme_defaults_are_printed_and_used(tmp_path):
    """An empty shearThickeningCoeffs: each README default is printed with its value, nothing else is
    defaulted, and the run equals one with the paper's fit written out."""
    segs = [(1.0, shearL(1.0)), (1.0, shearL(-1.0))]
    full = homogeneousCase(tmp_path / "full", segs, 0.1, "exact")
    bare = homogeneousCase(tmp_path / "bare", segs, 0.1, "exact")
    emptyCoeffs(bare)
    _, a = runHomogeneous(full)
    _, b = runHomogeneous(bare)
    printed = printedDefaults((bare / "log.run").read_text())
    readme = readmeEntries()
    expected = {k: v[0] for k, v in readme.items() if v[0] is not None and not v[2]}
    assert set(PAPER) <= set(printed)
    missing = {k: v for k, v in expected.items() if k not in printed or not same(printed[k], v)}
    assert not missing, f"README default not what the library prints: {missing}, printed {printed}"
    undocumented = set(printed) - set(readme)
    assert not undocumented, f"defaults printed by the library but not in the README tables: {undocumented}"
    # the cases differ only in advection (off in the base case, on by default): on one cell with
    # uniform U its solve leaves nn unchanged up to the nn solver's tolerance 1e-12
    for k in a:
        assert np.allclose(a[k], b[k], rtol=1e-10, atol=1e-10), (k, abs(a[k] - b[k]).max())


def test_readme_required_entries_are_required(tmp_path):
    """Entries without a default in the README (chiMax 'none') and fFixed are needed only in their mode."""
    readme = readmeEntries()
    assert readme["chiMax"][0] is None
    for mode, key in ((("jamming", "limit"), "chiMax"), (("friction", "fixed"), "fFixed")):
        case = homogeneousCase(tmp_path / key, [(1.0, shearL(1.0))], 0.1, "exact")
        setOrAdd(case / "constant" / "turbulenceProperties", *mode)
        rc, log = runHomogeneous(case, check=False)
        assert rc == 1 and f"Entry {key} missing" in log, log[-2000:]


def test_readme_alternative_pair_defaults(tmp_path):
    """phiJ1, phiJ2 (the README's parenthesised alternative): one given, the other its README default."""
    readme = readmeEntries()
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    tp = case / "constant" / "turbulenceProperties"
    removeEntry(tp, "xiJ1")
    removeEntry(tp, "xiJ2")
    addCoeff(tp, "phiJ1 0.65;")
    runHomogeneous(case)
    printed = printedDefaults((case / "log.run").read_text())
    assert readme["phiJ2"][2] and same(printed["phiJ2"], readme["phiJ2"][0])


def outside(allowed):
    """A value just outside a README range of the form '> a', '>= a' or '(a, b)'; None for other forms."""
    m = re.fullmatch(r"(>=?) ([-0-9.e]+)( .*)?", allowed)
    if m:
        bound = float(m.group(2))
        return repr(bound - 1 if m.group(1) == ">=" else bound)
    m = re.fullmatch(r"\(([-0-9.e]+), ([-0-9.e]+)\)", allowed)
    return repr(float(m.group(2))) if m else None


CHECKED = sorted(k for k, v in readmeEntries().items() if outside(v[1]) is not None)


def test_readme_ranges_are_read():
    assert {"alpha", "chi0", "beta", "phi", "PiStar", "stabilisation", "maxTangentGain"} <= set(CHECKED)


@pytest.mark.parametrize("key", CHECKED)
def test_readme_range_is_enforced(tmp_path, key):
    bad = outside(readmeEntries()[key][1])
    case = homogeneousCase(tmp_path / "c", [(1.0, shearL(1.0))], 0.1, "exact")
    tp = case / "constant" / "turbulenceProperties"
    if key.startswith("phiJ"):
        removeEntry(tp, "xiJ1")
        removeEntry(tp, "xiJ2")
    setOrAdd(tp, key, bad)
    rc, log = runHomogeneous(case, check=False)
    assert rc == 1 and f"Coefficient {key} = " in log and "out of range" in log, log[-2000:]
