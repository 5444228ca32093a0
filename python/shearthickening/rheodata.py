"""Rheometer data for the fit, read from CSV in SI units (1/s, Pa, Pa s, rad/s, N m).

Each reader returns a small dataclass of arrays; any problem (a missing file
or column, a non-number, a non-positive value, rates not strictly increasing)
raises DataError with one line naming the file, the column and the row
(rows counted as in a spreadsheet: the header is row 1).

Columns are found by a canonical name; the header may use any of the
aliases below (case and surrounding spaces ignored), or a mapping
{canonical: header} chooses them explicitly (`--columns rate="Shear Rate"`);
a column in other units is scaled to SI by a factor (`--units viscosity=1e-3`
for mPa s).
"""
import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ALIASES = {
    "rate": ("rate", "shear rate", "shearrate", "gammadot"),
    "stress": ("stress", "shear stress", "shearstress", "tau"),
    "viscosity": ("viscosity", "eta"),
    "strain": ("strain", "gamma"),
    "N1": ("n1", "first normal stress difference"),
    "N2": ("n2", "second normal stress difference"),
    "Omega": ("omega", "rotation rate", "angular velocity"),
    "torque": ("torque",),
}


class DataError(ValueError):
    """A data file is unusable; the message names the file, column and row."""


@dataclass
class Table:
    path: str
    header: list
    rows: list          # list of lists of strings
    mapping: dict
    scale: dict         # canonical name -> factor to SI (e.g. viscosity in mPa s: 1e-3)

    def find(self, name):
        """Header of the column for a canonical name, or None."""
        if name in self.mapping:
            want = self.mapping[name]
            if want not in self.header:
                raise DataError(f"{self.path}: no column '{want}' (mapped to {name}); "
                                f"columns are {', '.join(self.header)}")
            return want
        for h in self.header:
            if h.strip().lower() in ALIASES.get(name, (name.lower(),)):
                return h
        return None

    def column(self, name, positive=True, required=True):
        h = self.find(name)
        if h is None:
            if required:
                raise DataError(f"{self.path}: no column for {name} (accepted names: "
                                f"{', '.join(ALIASES.get(name, (name,)))}; or map one with "
                                f"--columns {name}=HEADER); columns are {', '.join(self.header)}")
            return None
        j = self.header.index(h)
        out = np.empty(len(self.rows))
        for i, row in enumerate(self.rows):
            where = f"{self.path}: column '{h}', row {i + 2}"
            try:
                out[i] = float(row[j])
            except (ValueError, IndexError):
                raise DataError(f"{where}: {row[j] if j < len(row) else ''!r} is not a number") from None
            if not np.isfinite(out[i]):
                raise DataError(f"{where}: {row[j]!r} is not a finite number")
            if positive and out[i] <= 0:
                raise DataError(f"{where}: {row[j]} must be > 0")
        return out * self.scale.get(name, 1.0)

    def increasing(self, name, values, groups=None):
        """Strictly increasing values (within each group, e.g. per rate of a reversal)."""
        h = self.find(name)
        keys = np.zeros(len(values)) if groups is None else groups
        for g in np.unique(keys):
            idx = np.nonzero(keys == g)[0]
            bad = np.nonzero(np.diff(values[idx]) <= 0)[0]
            if bad.size:
                k = idx[bad[0] + 1]
                what = "duplicated" if values[k] == values[idx[bad[0]]] else "not increasing"
                raise DataError(f"{self.path}: column '{h}', row {k + 2}: {values[k]:g} is {what} "
                                f"(sort the {name}s; one row per {name})")


def readTable(path, mapping=None, scale=None):
    path = str(path)
    try:
        text = Path(path).read_text()
    except OSError as e:
        raise DataError(f"{path}: cannot read ({e.strerror})") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if len(lines) < 2:
        raise DataError(f"{path}: needs a header row and at least one data row")
    rows = list(csv.reader(lines))
    header = [h.strip() for h in rows[0]]
    return Table(path, header, [[c.strip() for c in r] for r in rows[1:]], dict(mapping or {}), dict(scale or {}))


@dataclass
class FlowCurve:
    """Steady shear: rate [1/s] and total viscosity [Pa s] at each point."""
    path: str
    rate: np.ndarray
    viscosity: np.ndarray
    control: str        # "rate" or "stress": which column was the imposed one


def _rateAndViscosity(t, control):
    """Any two of rate, stress, viscosity give the other (stress = viscosity * rate)."""
    has = {n: t.find(n) is not None for n in ("rate", "stress", "viscosity")}
    if has["rate"] and has["viscosity"]:
        rate, eta = t.column("rate"), t.column("viscosity")
    elif has["rate"] and has["stress"]:
        rate = t.column("rate")
        eta = t.column("stress") / rate
    elif has["stress"] and has["viscosity"]:
        eta = t.column("viscosity")
        rate = t.column("stress") / eta
    else:
        raise DataError(f"{t.path}: needs two of the columns rate, stress, viscosity "
                        f"(or map them with --columns); columns are {', '.join(t.header)}")
    if control == "stress" and has["stress"]:
        t.increasing("stress", eta * rate)
    else:
        t.increasing("rate", rate)
    return rate, eta


def readFlowCurve(path, mapping=None, scale=None, control=None):
    """Steady flow curve. control: which quantity the rheometer imposed, "rate" or
    "stress" (default: "stress" when the file has a stress column and no rate
    column, else "rate"); the imposed column must be strictly increasing."""
    t = readTable(path, mapping, scale)
    if control is None:
        control = "stress" if t.find("stress") is not None and t.find("rate") is None else "rate"
    if control not in ("rate", "stress"):
        raise DataError(f"{path}: control must be rate or stress, not {control!r}")
    rate, eta = _rateAndViscosity(t, control)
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
