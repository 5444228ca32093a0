"""Rheometer data for the fit, read from the text files instruments export.

Each reader returns a small dataclass of arrays in SI units (1/s, Pa, Pa s,
rad/s, N m); any problem (a missing file or column, a non-number, a
non-positive value, an unknown unit, imposed values not strictly increasing)
raises DataError with one line naming the file, the column and the row (the
line number in the file).

What is read (Anton Paar RheoCompass, TA TRIOS, Malvern rSpace exports and
hand-made CSV alike):
* encodings: UTF-8 with or without a byte-order mark, UTF-16 with one,
  else Windows-1252 (then Latin-1);
* separators: tab, ';' or ',' (the one that splits the most lines into the
  same number of cells; ties in that order); with tab or ';' a decimal comma;
* a free-text preamble: the header is the first line with two cells that
  name known columns (else the line above the first all-numeric one); '#' lines
  and blank lines are skipped anywhere;
* units in the header ('Shear Rate [1/s]', 'Viscosity (mPa·s)') or in a row
  of their own under it ('[1/s]' or '1/s'), converted to SI (UNITS); a column
  without a unit is taken as SI; `--units NAME=FACTOR` overrides the file.

Columns are found by a canonical name; the header may use any of the aliases
(ALIASES; case, units, '_', '.' and extra spaces ignored), or a mapping
{canonical: header} chooses them explicitly (`--columns rate="Shear Rate"`,
the header with or without its unit). Two columns that read as the same name,
or one column mapped to two names, are an error naming both.
"""
import codecs
import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ALIASES = {
    "rate": ("rate", "shear rate", "shearrate", "gammadot", "gamma dot", "γ̇", "shear rate γ̇"),
    "stress": ("stress", "shear stress", "shearstress", "tau", "τ", "shear stress τ"),
    "viscosity": ("viscosity", "eta", "η", "shear viscosity", "apparent viscosity", "dynamic viscosity",
                  "viscosity η"),
    "strain": ("strain", "gamma", "γ", "shear strain", "deformation", "strain since reversal",
               "strain since the reversal"),
    "N1": ("n1", "first normal stress difference", "normal stress difference n1", "normal stress difference 1"),
    "N2": ("n2", "second normal stress difference", "normal stress difference n2", "normal stress difference 2"),
    "Omega": ("omega", "ω", "rotation rate", "angular velocity", "angular speed", "speed", "rotational speed",
              "rotation speed"),
    "torque": ("torque", "moment"),
}

_PA = {"pa": 1.0, "mpa": 1e-3, "kpa": 1e3}
_PER_S = {"1/s": 1.0, "s-1": 1.0, "s^-1": 1.0, "s⁻¹": 1.0, "/s": 1.0}
UNITS = {   # canonical -> {unit as written (see _unitKey): factor to SI}
    "rate": _PER_S,
    "stress": _PA, "N1": _PA, "N2": _PA,
    "viscosity": {"pas": 1.0, "mpas": 1e-3, "cp": 1e-3, "p": 0.1},
    "strain": {"": 1.0, "-": 1.0, "1": 1.0, "%": 0.01},
    "Omega": dict(_PER_S, **{"rad/s": 1.0, "rpm": 2 * math.pi / 60, "1/min": 2 * math.pi / 60,
                             "min-1": 2 * math.pi / 60, "min^-1": 2 * math.pi / 60, "rps": 2 * math.pi}),
    "torque": {"nm": 1.0, "mnm": 1e-3, "µnm": 1e-6, "μnm": 1e-6, "unm": 1e-6},
}
_UNITS_SHOWN = {"rate": "1/s", "stress": "Pa, mPa, kPa", "N1": "Pa, mPa, kPa", "N2": "Pa, mPa, kPa",
                "viscosity": "Pa s, mPa s, cP, P", "strain": "none, %", "Omega": "rad/s, 1/s, rpm, 1/min",
                "torque": "N m, mN m, µN m"}
_UNIT = re.compile(r"^(.*?)\s*[\[(]([^\[\]()]*)[\])]\s*$")
_DECIMAL_COMMA = re.compile(r"^[-+]?\d*,\d+([eE][-+]?\d+)?$")


class DataError(ValueError):
    """A data file is unusable; the message names the file, column and row."""


def _nameKey(text):
    """Header as the aliases are written: lower case, no unit, '_' '.' '-' as spaces."""
    m = _UNIT.match(text.strip())
    name = m.group(1) if m else text
    return " ".join(re.sub(r"[_.\-:]", " ", name.strip().lower()).split())


def _unitKey(text):
    """Unit as UNITS writes it: lower case, brackets, spaces and product dots dropped."""
    u = text.strip().strip("[]()").strip().lower()
    return re.sub(r"[\s·⋅*.]", "", u)


def aliasHelp():
    """The aliases and units, one line per column name (for --help and the docs)."""
    return "; ".join(f"{k}: {', '.join(v)} [{_UNITS_SHOWN[k]}]" for k, v in ALIASES.items())


@dataclass
class Table:
    path: str
    header: list
    rows: list          # list of lists of strings
    mapping: dict
    scale: dict         # canonical name -> factor to SI given by the user (--units)
    lines: list = field(default_factory=list)   # line number in the file of each row
    units: list = field(default_factory=list)   # unit text per column ('' where none)
    decimalComma: bool = False

    def __post_init__(self):
        self.lines = self.lines or list(range(2, len(self.rows) + 2))
        self.units = self.units or [(_UNIT.match(h).group(2) if _UNIT.match(h) else "") for h in self.header]
        self.columns = self._resolve()

    def _resolve(self):
        """{canonical: column index}: explicit mapping first, then aliases; ambiguities are errors."""
        out, by = {}, {}
        for name, want in self.mapping.items():
            hits = [j for j, h in enumerate(self.header) if h == want] or \
                   [j for j, h in enumerate(self.header) if _nameKey(h) == _nameKey(want)]
            if not hits:
                continue                     # reported when the column is asked for (find)
            j = hits[0]
            if j in by:
                raise DataError(f"{self.path}: column '{self.header[j]}' is mapped to both {by[j]} and {name} "
                                f"(--columns): map it to one")
            out[name], by[j] = j, name
        for name, aliases in ALIASES.items():
            if name in self.mapping:
                continue
            hits = [j for j, h in enumerate(self.header) if _nameKey(h) in aliases and j not in by]
            if len(hits) > 1:
                a, b = (self.header[j] for j in hits[:2])
                raise DataError(f"{self.path}: columns '{a}' and '{b}' both read as {name}: choose one with "
                                f"--columns {name}=HEADER")
            if hits:
                out[name], by[hits[0]] = hits[0], name
        return out

    def find(self, name):
        """Header of the column for a canonical name, or None."""
        if name in self.mapping and name not in self.columns:
            raise DataError(f"{self.path}: no column '{self.mapping[name]}' (mapped to {name}); "
                            f"columns are {', '.join(self.header)}")
        j = self.columns.get(name)
        return None if j is None else self.header[j]

    def factor(self, name):
        """Factor to SI of a column: --units, else its unit in the file, else 1."""
        if name in self.scale:
            return self.scale[name]
        j = self.columns[name]
        unit = self.units[j] if j < len(self.units) else ""
        key = _unitKey(unit)
        if not key and name != "strain":
            return 1.0
        table = UNITS.get(name, {})
        if key not in table:
            raise DataError(f"{self.path}: column '{self.header[j]}': unit '{unit}' is not known for {name} "
                            f"(known: {_UNITS_SHOWN.get(name, 'SI')}); give the factor to SI with "
                            f"--units {name}=FACTOR")
        return table[key]

    def number(self, text):
        t = text.replace(",", ".") if self.decimalComma else text
        return float(t)

    def column(self, name, positive=True, required=True):
        h = self.find(name)
        if h is None:
            if required:
                raise DataError(f"{self.path}: no column for {name} (accepted names: "
                                f"{', '.join(ALIASES.get(name, (name,)))}; or map one with "
                                f"--columns {name}=HEADER); columns are {', '.join(self.header)}")
            return None
        j = self.columns[name]
        out = np.empty(len(self.rows))
        for i, row in enumerate(self.rows):
            where = f"{self.path}: column '{h}', row {self.lines[i]}"
            try:
                out[i] = self.number(row[j])
            except (ValueError, IndexError):
                raise DataError(f"{where}: {row[j] if j < len(row) else ''!r} is not a number") from None
            if not np.isfinite(out[i]):
                raise DataError(f"{where}: {row[j]!r} is not a finite number")
            if positive and out[i] <= 0:
                raise DataError(f"{where}: {row[j]} must be > 0")
        return out * self.factor(name)

    def increasing(self, name, values, groups=None, label=None, hint=""):
        """Strictly increasing values (within each group, e.g. per rate of a reversal)."""
        h = label or self.find(name)
        keys = np.zeros(len(values)) if groups is None else groups
        for g in np.unique(keys):
            idx = np.nonzero(keys == g)[0]
            bad = np.nonzero(np.diff(values[idx]) <= 0)[0]
            if bad.size:
                k = idx[bad[0] + 1]
                what = "duplicated" if values[k] == values[idx[bad[0]]] else "not increasing"
                raise DataError(f"{self.path}: column '{h}', row {self.lines[k]}: {values[k]:g} is {what} "
                                f"(sort the {name}s; one row per {name}{hint})")


def _decode(path, raw):
    """Text of the file: UTF-16 with a byte-order mark, UTF-8 (BOM or not), else Windows-1252, else Latin-1."""
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        try:
            return raw.decode("utf-16")
        except UnicodeDecodeError as e:
            raise DataError(f"{path}: starts as UTF-16 but byte {e.start} is not ({e.reason})") from None
    if b"\x00" in raw[:4096]:
        raise DataError(f"{path}: a binary file (a spreadsheet or the instrument's own format?): "
                        f"export it as text (CSV or tab-separated)")
    for enc in ("utf-8-sig", "cp1252"):
        try:
            return raw.decode(enc)
        except UnicodeDecodeError:
            pass
    return raw.decode("latin-1")


def _split(lines, sep):
    return [next(csv.reader([ln], delimiter=sep)) if ln else [] for ln in lines]


def _separator(lines):
    """The separator that splits the most lines into the same number (>= 2) of cells."""
    best, score = ",", -1
    for sep in ("\t", ";", ","):
        n = [len(c) for c in _split([ln for ln in lines if ln], sep)]
        counts = {}
        for k in n:
            if k >= 2:
                counts[k] = counts.get(k, 0) + 1
        s = max(counts.values(), default=0)
        if s > score:
            best, score = sep, s
    return best


def _isNumber(text, comma):
    try:
        float(text.replace(",", ".") if comma else text)
        return True
    except ValueError:
        return False


def readTable(path, mapping=None, scale=None):
    path = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as e:
        raise DataError(f"{path}: cannot read ({e.strerror})") from None
    text = _decode(path, raw).replace("\ufeff", "")
    lines = [ln.strip() for ln in text.splitlines()]
    skip = [not ln or ln.startswith("#") for ln in lines]
    kept = [ln if not sk else "" for ln, sk in zip(lines, skip)]
    sep = _separator(kept)
    cells = [[c.strip() for c in r] for r in _split(kept, sep)]
    comma = sep != "," and any(_DECIMAL_COMMA.match(c) for r in cells for c in r)
    mapped = {_nameKey(v) for v in (mapping or {}).values()}
    known = {a for v in ALIASES.values() for a in v} | mapped
    head = next((i for i, r in enumerate(cells) if sum(_nameKey(c) in known for c in r) >= 2), None)
    if head is None:   # no known names: the line above the first all-numeric one
        first = next((i for i, r in enumerate(cells) if len(r) >= 2 and all(_isNumber(c, comma) for c in r)),
                     None)
        head = next((i for i in range(first - 1, -1, -1) if cells[i]), None) if first else None
    if head is None:
        raise DataError(f"{path}: needs a header row and at least one data row")
    header = cells[head]
    units = [(_UNIT.match(h).group(2) if _UNIT.match(h) else "") for h in header]
    body = [i for i in range(head + 1, len(cells)) if cells[i]]
    if body and not any(_isNumber(c, comma) for c in cells[body[0]]):   # a units row
        row = cells[body[0]]
        units = [u or (row[j] if j < len(row) else "") for j, u in enumerate(units)]
        body = body[1:]
    if not body:
        raise DataError(f"{path}: needs a header row and at least one data row")
    return Table(path, header, [cells[i] for i in body], dict(mapping or {}), dict(scale or {}),
                 lines=[i + 1 for i in body], units=units, decimalComma=comma)


@dataclass
class FlowCurve:
    """Steady shear: rate [1/s] and total viscosity [Pa s] at each point."""
    path: str
    rate: np.ndarray
    viscosity: np.ndarray
    control: str        # "rate" or "stress": which column was the imposed one


CONSISTENT = 0.01   # |stress / (rate x viscosity) - 1| allowed with all three columns (exports round)


def _rateAndViscosity(t, control):
    """Any two of rate, stress, viscosity give the other (stress = viscosity * rate); with
    all three, the stress must be rate x viscosity (else a column is in other units)."""
    has = {n: t.find(n) is not None for n in ("rate", "stress", "viscosity")}
    if has["rate"] and has["viscosity"]:
        rate, eta = t.column("rate"), t.column("viscosity")
        if has["stress"]:
            tau = t.column("stress")
            off = tau / (rate * eta) - 1
            i = int(np.argmax(np.abs(off)))
            if abs(off[i]) > CONSISTENT:
                raise DataError(f"{t.path}: row {t.lines[i]}: stress {tau[i]:.5g} Pa is not rate x viscosity "
                                f"({rate[i] * eta[i]:.5g} Pa; off by {100 * off[i]:+.3g} %): is a column in "
                                f"other units (viscosity in mPa s?)? Fix its unit (--units) or read two of "
                                f"the three (--columns)")
    elif has["rate"] and has["stress"]:
        rate = t.column("rate")
        eta = t.column("stress") / rate
    elif has["stress"] and has["viscosity"]:
        eta = t.column("viscosity")
        rate = t.column("stress") / eta
    else:
        raise DataError(f"{t.path}: needs two of the columns rate, stress, viscosity "
                        f"(or map them with --columns); columns are {', '.join(t.header)}")
    if control is None:
        control = "rate" if has["rate"] else "stress"
    if control == "stress":
        t.increasing("stress", eta * rate, label=t.find("stress") or "stress (rate x viscosity)")
    else:
        t.increasing("rate", rate, hint=" or, if the stress was imposed, --control stress"
                     if np.all(np.diff(rate * eta) > 0) else "")
    return rate, eta, control


def readFlowCurve(path, mapping=None, scale=None, control=None):
    """Steady flow curve. control: which quantity the rheometer imposed, "rate" or
    "stress" (default: "stress" when the file has no rate column, else "rate"); the
    imposed quantity must be strictly increasing."""
    if control not in (None, "rate", "stress"):
        raise DataError(f"{path}: control must be rate or stress, not {control!r}")
    t = readTable(path, mapping, scale)
    rate, eta, control = _rateAndViscosity(t, control)
    return FlowCurve(str(path), rate, eta, control)


@dataclass
class Reversal:
    """Viscosity after a reversal, one block per rate: strain since the reversal (>= 0)."""
    path: str
    rate: np.ndarray      # (K,) distinct rates [1/s]
    strain: list          # K arrays
    viscosity: list       # K arrays [Pa s]


def readReversal(path, mapping=None, scale=None):
    t = readTable(path, mapping, scale)
    rate = t.column("rate")
    strain = t.column("strain", positive=False)
    if t.find("viscosity") is not None:
        eta = t.column("viscosity")
    else:
        eta = t.column("stress") / rate
    h = t.find("strain")
    for i, s in enumerate(strain):
        if s < 0:
            raise DataError(f"{path}: column '{h}', row {i + 2}: {s:g} must be >= 0 (strain since the reversal)")
    t.increasing("strain", strain, groups=rate)
    rates = np.unique(rate)
    return Reversal(str(path), rates, [strain[rate == r] for r in rates], [eta[rate == r] for r in rates])


@dataclass
class NormalStress:
    """Normal-stress differences [Pa] (either may be None) with the rate [1/s]."""
    path: str
    rate: np.ndarray
    N1: np.ndarray | None
    N2: np.ndarray | None


def readNormalStress(path, mapping=None, scale=None):
    t = readTable(path, mapping, scale)
    rate = t.column("rate")
    t.increasing("rate", rate)
    N1 = t.column("N1", positive=False, required=False)
    N2 = t.column("N2", positive=False, required=False)
    if N1 is None and N2 is None:
        raise DataError(f"{path}: no column for N1 or N2 (or map one with --columns N1=HEADER); "
                        f"columns are {', '.join(t.header)}")
    return NormalStress(str(path), rate, N1, N2)


@dataclass
class Torque:
    """Wide-gap Couette: inner cylinder at Omega [rad/s], torque [N m] on it."""
    path: str
    Omega: np.ndarray
    torque: np.ndarray


def readTorque(path, mapping=None, scale=None):
    t = readTable(path, mapping, scale)
    Om = t.column("Omega")
    t.increasing("Omega", Om)
    return Torque(str(path), Om, t.column("torque"))


def parseMapping(items, option="--columns", what="HEADER"):
    """['rate=Shear Rate', ...] -> {'rate': 'Shear Rate'}; unknown canonical names are errors."""
    out = {}
    for it in items or []:
        k, sep, v = it.partition("=")
        k = k.strip()
        if not sep or not v.strip():
            raise DataError(f"{option} {it!r}: expected NAME={what}")
        if k not in ALIASES:
            raise DataError(f"{option} {it!r}: unknown name {k!r}; names are {', '.join(ALIASES)}")
        out[k] = v.strip()
    return out


def parseScale(items):
    """['viscosity=1e-3', ...] -> {'viscosity': 1e-3}: factors that turn a column into SI units."""
    out = {}
    for k, v in parseMapping(items, "--units", "FACTOR").items():
        try:
            out[k] = float(v)
        except ValueError:
            out[k] = math.nan
        if not (math.isfinite(out[k]) and out[k] > 0):
            raise DataError(f"--units {k}={v}: the factor must be a number > 0")
    return out
