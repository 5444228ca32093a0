"""dictionary::digest() of the OpenFOAM libraries the cases run with (run for real).

functionObjectList calls it for every entry under `functions`; Debian 13's
GCC 14 build of v1912 fails there, so where dictionaryDigestCheck shows that
failure Allwmake builds a replacement (src/dictionaryDigestFix) that etc/bashrc
puts on LD_LIBRARY_PATH. Every case test with a function object relies on it."""
from studies import ROOT
from shearthickening.foamcase import run
import pytest

pytestmark = pytest.mark.foam   # runs OpenFOAM


def test_digest_works_with_the_project_environment(tmp_path):
    r = run("dictionaryDigestCheck", tmp_path, check=False)
    # 0: the SHA1 of the entries as written; 2: Debian 12's build, which drops the quote
    # characters without an error (left as it is); 1: the failure that stops a run
    assert r.returncode in (0, 2), r.stdout + r.stderr
    if (ROOT / "platforms" / "lib" / "dictionaryDigestFix" / "libOpenFOAM.so").exists():
        assert r.returncode == 0, r.stdout + r.stderr

