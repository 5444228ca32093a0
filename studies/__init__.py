"""The studies of the checkout, apart from the package shearthickening: each topic a folder with its
module and its script (cavity, contraction, box3d, stability, wellposedness, spatial). They write to
output/ of the checkout.

Run a study from the checkout root with the project's venv, after `. etc/bashrc` for those that run
OpenFOAM, e.g. `.venv/bin/python studies/cavity/cavity_convergence.py steady` (scripts/setup-venv
puts the checkout on the venv's path, so `import studies` works from anywhere; pytest gets it from
the `pythonpath` option in pyproject.toml).
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]   # the checkout
CASES = ROOT / "cases"                        # its tutorials
OUTPUT = ROOT / "output"
