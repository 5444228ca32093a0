#!/usr/bin/env python3
"""Write docs/dictionary.md, the reference of every shearThickeningCoeffs entry, from the one table
shearthickening.params.COEFFS, and of its subdictionary numerics { } from params.NUMERICS
(pytests/test_dictionary_reference.py checks the committed page is what this writes).

    python scripts/dictionary_reference.py [OUTPUT]      # default: docs/dictionary.md of the cwd
"""
import sys
from pathlib import Path

from shearthickening.params import COEFFS, MODEL_ENTRIES, NUMERICS

HEAD = """# The dictionary `shearThickeningCoeffs`

Every entry the library reads from `constant/turbulenceProperties`,
`laminar { laminarModel shearThickening; shearThickeningCoeffs { ... } }`.
This page is generated from the table `shearthickening.params.COEFFS` by
`scripts/dictionary_reference.py`; `pytests/test_foam_defaults.py` runs
OpenFOAM with an empty dictionary and checks that the library prints and uses
each default below and refuses a value outside each range.

A missing entry takes its default, which the model prints (`shearThickening:
beta not given, default 50`), so `shearThickeningCoeffs {}` is the paper's fit
at `phi = 0.56`. An entry without a default is required in the mode named in
its meaning. A value out of range, a word not allowed or a value that cannot
be read is a fatal error naming the entry and what is allowed; an unknown
entry (a misspelling) is a warning naming the closest known one. The solvent
viscosity is not an entry: it is the transport model's `nu`
(`constant/transportProperties`). Every magnitude is bounded by 1e50 so that
the products the model forms stay within double precision.

In Python, `shearthickening.params.toCoeffsDict(p)` gives the model entries of
`Parameters` p and `fromCoeffsDict(d)` reads them back.
"""

NUMERICS_HEAD = """## For developers: `numerics { }`

An optional subdictionary of `shearThickeningCoeffs` with switches that
exist to compare a numerical choice of the library with its default; a
case has no need of them ([numerics.md](numerics.md)). Their defaults are
not printed, and an entry the library does not know there is a fatal
error. Written at the top level of `shearThickeningCoeffs` (their place
before issue 24) they are still read, with a warning. This table is
`shearthickening.params.NUMERICS`.

"""


def cell(x):
    return "" if x is None else str(x).replace("|", "\\|")


def table(entries):
    rows = ["| entry | default | allowed | unit | meaning |", "|---|---|---|---|---|"]
    for e in entries:
        default = "required" if e.default is None else f"`{e.default}`"
        if e.alternative:
            default += " (alternative)"
        rows.append(f"| `{e.name}` | {default} | {cell(e.allowed)} | {cell(e.unit)} | {cell(e.meaning)} |")
    return "\n".join(rows)


def page():
    model = [e for e in COEFFS if e.name in MODEL_ENTRIES]
    options = [e for e in COEFFS if e.name not in MODEL_ENTRIES]
    return (HEAD + "\n## The model\n\n" + table(model) + "\n\n## Numerical options and diagnostics\n\n"
            + table(options) + "\n\n" + NUMERICS_HEAD + table(NUMERICS) + "\n")


def main(argv):
    out = Path(argv[0] if argv else "docs/dictionary.md")
    out.write_text(page())
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
