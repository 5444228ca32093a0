"""studies/cavity/cavity_convergence.py reads its command line into jobs without running any: every
job the README and the docs (the cavity's study record docs/cavity.md among them) quote after the script's name is one
it knows, the options reach the jobs, and an unknown job stops before anything runs (a typo would
otherwise stop a long study half way)."""
import re
from pathlib import Path

import pytest

from studies.cavity import cavity_convergence as cc

ROOT = Path(__file__).resolve().parents[1]


def test_quoted_jobs_are_known():
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    quotes = {p.name: re.findall(r"cavity_convergence\.py\s+([a-z]+)", p.read_text()) for p in pages}
    assert quotes["cavity.md"], "docs/cavity.md quotes no cavity_convergence.py job"
    for page, quoted in quotes.items():
        for job in quoted:
            assert [j for j, _ in cc.jobs([job])] == [job], f"{page}: {job}"


def test_options_and_defaults():
    todo, opt = cc.parse("steady --n 20 21 --dt 0.25 --reuse mapped --map 20:24 --end 1000".split())
    # after an option, the words are its values up to the next option or flag; after a flag, jobs again
    assert todo == ["steady", "mapped"] and opt["--n"] == ["20", "21"] and opt["--dt"] == ["0.25"]
    assert opt["--map"] == ["20:24"] and opt["--end"] == ["1000"]
    assert cc.parse([])[0] == cc.DEFAULT_JOBS
    # a job right after an option's values is a job, not a value
    todo, opt = cc.parse("mesh --n 20 28 table --schemes compactStencil steady".split())
    assert todo == ["mesh", "table", "steady"] and opt["--n"] == ["20", "28"] and opt["--schemes"] == ["compactStencil"]


def test_unknown_job_stops_before_any_runs():
    with pytest.raises(SystemExit, match="unknown job tabel"):
        cc.jobs(["mesh", "tabel"])
