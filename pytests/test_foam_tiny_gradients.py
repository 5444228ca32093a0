"""Velocity gradients of any finite size, from denormal 1e-320 to 1e+49 (the input check stops at
1e50), through the per-cell model.

A planar cell (one empty direction) takes the planar eigen-split, a 3D gradient the Jacobi
decomposition; published and regularised, the pressure root and the jamming functions. The
microstructure depends on strain only (rate independence), so a step of L = s L0 over dt = g/s
must give the nn of L0 over g for every s whose dt is representable, to round-off (1e-12: the
exponential of M dt, with M dt the same matrix up to the rounding of s and 1/s). The particle
pressure is s times its low-rate value while f = exp(-PiStar/Pi) is 0 (s <= 1e-50), and s times
its high-rate value once f = 1 (s >= 1e40). OpenFOAM reads no number near 1e-300 or below from a
dictionary, so the rates below 1e-200 come from the driver's gradientScale (a product in the code). Before the exact scaling of the split, a planar cell
with |L| near 1e-158 died of SIGFPE (1/(v0^2 + v1^2) overflowed).
"""
import numpy as np
import pytest

from shearthickening.foamcase import homogeneousCase, runHomogeneous

pytestmark = pytest.mark.foam

NN = ["nn_xx", "nn_xy", "nn_xz", "nn_yy", "nn_yz", "nn_zz"]
NN0 = [0.2, -0.05, 0.01, 0.15, 0.005, 0.1]  # an anisotropic, positive-definite fabric
SHEAR = np.array([[0, 1, 0], [0, 0, 0], [0, 0, 0]], float)
GRAD3D = np.array([[0.3, 1, 0.2], [-0.1, -0.5, 0.4], [0.25, 0, 0.2]], float)
SCALES = [1e-320, 1e-310, 1e-300, 1e-250, 1e-200, 1e-162, 1e-158, 1e-154, 1e-120, 1e-50, 1.0, 1e40, 1e49]
STRAIN = 0.05  # per step
REG = {"regularisation": "xiRelaxation", "gammaXi": 0.05, "ell": 0}


def planar(case):
    """The driver's cube with its two z faces an empty patch: the planar split's path."""
    bm = case / "system" / "blockMeshDict"
    bm.write_text(bm.read_text().replace(
        "faces ((0 3 2 1) (4 5 6 7) (0 1 5 4) (2 3 7 6) (0 4 7 3) (1 2 6 5));\n    }",
        "faces ((0 1 5 4) (2 3 7 6) (0 4 7 3) (1 2 6 5));\n    }\n"
        "    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }"))
    for f in ("U", "nn"):
        p = case / "0" / f
        p.write_text(p.read_text().replace("boundaryField {", "boundaryField { frontAndBack { type empty; }"))


def runScaled(tmp, s, L0, nn0, coeffs, isPlanar):
    dt = STRAIN / s if s >= 1e-300 else 1e298  # OpenFOAM reads no number above 1e300
    # OpenFOAM reads no number near 1e-300 or below (strtod's range): those rates come
    # from the driver's gradientScale, a product in the code
    scale = 1e-200 if s < 1e-200 else 1.0
    c = homogeneousCase(tmp / f"s{s:g}", [(2 * dt, (s / scale) * L0)], dt, "exact", nn0=nn0, coeffs=coeffs)
    fh = c / "system" / "flowHistory"
    fh.write_text(fh.read_text() + f"gradientScale {scale!r};\n")
    if isPlanar:
        planar(c)
    rc, out = runHomogeneous(c, check=False)
    assert rc == 0, f"|L| = {s:g}: {out[-2000:]}"
    return out


CASES = {
    "planar published": (SHEAR, [NN0[0], NN0[1], 0, NN0[3], 0, NN0[5]], {}, True),
    "planar regularised": (SHEAR, [NN0[0], NN0[1], 0, NN0[3], 0, NN0[5]], REG, True),
    "3D published": (GRAD3D, NN0, {}, False),
    "3D regularised": (GRAD3D, NN0, REG, False),
}


@pytest.mark.parametrize("name", CASES)
def test_any_finite_gradient(tmp_path, name):
    L0, nn0, coeffs, isPlanar = CASES[name]
    runs = {s: runScaled(tmp_path, s, L0, nn0, coeffs, isPlanar) for s in SCALES}
    for s, out in runs.items():
        for k in NN + ["Pi", "xi"]:
            assert np.all(np.isfinite(out[k])), (s, k)
    ref = np.array([runs[1.0][k][-1] for k in NN])
    for s in SCALES:
        if s < 1e-300:  # two steps of dt = 1e298: strain 2 s dt at most 2e-12, nn changes by about that
            got = np.array([runs[s][k][-1] for k in NN])
            assert np.max(np.abs(got - nn0)) < 10 * s * 1e298, (s, got)
            continue
        got = np.array([runs[s][k][-1] for k in NN])
        assert np.max(np.abs(got - ref)) < 1e-12 * np.abs(ref).max(), (s, got - ref)
    # Pi/s: the low-rate value (f = 0) and the high-rate one (f = 1). The root is found in
    # u = ln Pi to 1e-14 |u|, so to 1e-14 |ln Pi| relative in Pi (7e-12 at Pi = 1e-300), on
    # both sides of each comparison
    def tol(Pi):
        return 1e-14 * abs(np.log(abs(Pi))) + 1e-13

    low = runs[1e-50]["Pi"][-1] / 1e-50
    for s in (1e-300, 1e-250, 1e-200, 1e-162, 1e-158, 1e-154, 1e-120):
        Pi = runs[s]["Pi"][-1]
        assert abs(Pi / s - low) <= (tol(Pi) + tol(low * 1e-50)) * abs(low), (s, Pi / s, low)
    high = runs[1e40]["Pi"][-1] / 1e40
    assert abs(runs[1e49]["Pi"][-1] / 1e49 - high) <= (tol(runs[1e49]["Pi"][-1]) + tol(high * 1e40)) * abs(high)
    # the denormal gradients: Pi is s times the same value or underflows to zero, never more
    for s in (1e-310, 1e-320):
        assert abs(runs[s]["Pi"][-1]) <= 2 * s * abs(low) + 1e-323


def test_couette_from_exact_rest(tmp_path):
    """Plane Couette start-up from U = 0 and nn = 0 on 400 cells: the first implicit steps leave
    gradients of every size down to underflow across the gap. Published and regularised."""
    from shearthickening.foamcase import couetteCase, run, wallShearStress
    for name, coeffs in (("published", {}), ("regularised", {"regularisation": "xiRelaxation",
                                                             "gammaXi": 0.05, "ell": 0.01})):
        c = couetteCase(tmp_path / name, 1.0, nCells=400, strainPerStep=0.005, strain=0.02)
        tp = c / "constant" / "turbulenceProperties"
        text = tp.read_text()
        for k, v in coeffs.items():
            text = text.replace("shearThickeningCoeffs\n    {", f"shearThickeningCoeffs\n    {{\n        {k} {v};", 1)
        tp.write_text(text)
        if coeffs:  # the regularised model transports xi too
            fs = c / "system" / "fvSchemes"
            fs.write_text(fs.read_text().replace("div(phi,nn)     Gauss upwind;",
                                                 "div(phi,nn)     Gauss upwind;\n    div(phi,xi)     Gauss upwind;"))
            fv = c / "system" / "fvSolution"
            fv.write_text(fv.read_text().replace('"(U|nn)', '"(U|nn|xi)'))
        run("blockMesh > log.blockMesh 2>&1", c)
        r = run("pimpleFoam > log.pimpleFoam 2>&1", c, check=False)
        assert r.returncode == 0, (name, (c / "log.pimpleFoam").read_text()[-2000:])
        assert "nan" not in (c / "log.pimpleFoam").read_text().lower()
