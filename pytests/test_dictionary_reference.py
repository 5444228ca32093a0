"""docs/dictionary.md is what scripts/dictionary_reference.py writes from the parameter table."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_committed_page_is_generated(tmp_path):
    out = tmp_path / "dictionary.md"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "dictionary_reference.py"), str(out)], check=True,
                   capture_output=True)
    assert out.read_text() == (ROOT / "docs" / "dictionary.md").read_text(), \
        "docs/dictionary.md is stale: run scripts/dictionary_reference.py"
