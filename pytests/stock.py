"""OpenFOAM v1912's own planarContraction tutorial (pimpleFoam, laminar Maxwell) switched to the
shearThickening model the way a user does it: the library in controlDict, the laminar block, the
nn field, the schemes and solvers of nn. Used by the tests of cases this project did not write.
"""
import os
import re
import shutil
from pathlib import Path

from studies import ROOT

TUTORIALS = Path(os.environ.get("FOAM_TUTORIALS") or ROOT / "build" / "openfoam-src" / "tutorials")
PLANAR_CONTRACTION = TUTORIALS / "incompressible" / "pimpleFoam" / "laminar" / "planarContraction"

# thickening at the tutorial's scale: U ~ 0.04 m/s over ~3 mm, nu = 1e-5 m2/s, so nu gammaDot ~ 1e-4
COEFFS = "alpha 120; chi0 2.4; beta 50; phi 0.56; PiStar 1e-4; xiJ1 0.88; xiJ2 0.78;"


def sub(path, pattern, repl, flags=re.S):
    text = path.read_text()
    new, n = re.subn(pattern, repl, text, count=1, flags=flags)
    assert n == 1, (path, pattern)
    path.write_text(new)


def planarContraction(dest, steps=2, coeffs=COEFFS, initialNN="isotropic"):
    """A copy of the stock tutorial in dest, switched to shearThickening, for `steps` time steps."""
    dest = Path(dest)
    shutil.copytree(PLANAR_CONTRACTION, dest)
    cd = dest / "system" / "controlDict"
    sub(cd, r"^endTime\s+[^;]*;", f"endTime {steps * 2e-4!r};", re.M)
    sub(cd, r"^writeInterval\s+[^;]*;", f"writeInterval {steps * 2e-4!r};", re.M)
    sub(cd, r"functions\s*\{.*?\}\s*", 'libs ("libshearThickeningStress.so");\n')
    sub(dest / "constant" / "turbulenceProperties", r"laminar\s*\{.*\}",
        "laminar\n{\n    laminarModel shearThickening;\n    shearThickeningCoeffs\n    {\n        "
        f"{coeffs} initialNN {initialNN};\n    }}\n}}\n")
    nn = (dest / "0" / "sigma").read_text()
    nn = nn.replace("object      sigma;", "object      nn;").replace("[0 2 -2 0 0 0 0]", "[0 0 0 0 0 0 0]")
    (dest / "0" / "nn").write_text(nn)
    (dest / "0" / "sigma").unlink()
    fs = dest / "system" / "fvSchemes"
    sub(fs, r"div\(phi,sigma\)[^;]*;", "div(phi,nn)      Gauss upwind;")
    sub(fs, r"div\(sigma\)", "div(Sigma)")
    sub(fs, r"div\(\(nuM\*grad\(U\)\)\)[^;]*;", "div((nuEff*dev2(T(grad(U))))) Gauss linear;")
    fv = dest / "system" / "fvSolution"
    fv.write_text(fv.read_text().replace('"(U|sigma)', '"(U|nn)'))
    return dest
