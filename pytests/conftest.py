"""Markers of the suite and the OpenFOAM environment of the tests that run OpenFOAM.

    pytest -m "not foam"     the Python part (about a minute)
    ./Alltest                everything (builds the library, sources etc/bashrc)

Tests that run OpenFOAM are marked `foam` (a module's `pytestmark` or a test's decorator); long
ones also `slow`. A foam test run outside ./Alltest gets the checkout's etc/bashrc (the library
and its driver on the paths) sourced here, as Alltest does, so that `pytest pytests/test_x.py`
works from a plain shell.
"""
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# the tutorials (shearthickening.foamcase.tutorials) of this checkout, as etc/bashrc sets it
os.environ.setdefault("STS_DIR", str(ROOT))


def pytest_configure(config):
    config.addinivalue_line("markers", "foam: runs OpenFOAM (the library, a solver or a utility)")
    config.addinivalue_line("markers", "slow: takes more than about 30 s on one core")


def _sourceBashrc():
    """os.environ as after `. etc/bashrc` (the checkout's library and driver on the paths)."""
    out = subprocess.run(["bash", "-c", f". '{ROOT}/etc/bashrc' && env -0"], capture_output=True, check=True).stdout
    for item in out.split(b"\0"):
        k, sep, v = item.decode().partition("=")
        if sep and k not in ("_", "SHLVL", "PWD", "OLDPWD"):
            os.environ[k] = v


@pytest.fixture(autouse=True, scope="session")
def _openfoamEnvironment(request):
    if shutil.which("shearThickeningHomogeneousFoam") is None and any(
            item.get_closest_marker("foam") for item in request.session.items):
        _sourceBashrc()
