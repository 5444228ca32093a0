"""The regularised lid-driven cavity (cases/cavityRegularised): a thickened 2D
flow that runs and converges under refinement, and the same case in parallel.

Before (docs/cavity.md, What diverged) the 40 x 40 cavity diverged with
PISO and 4 correctors, and on 40 x 40 even 30 correctors let a step-to-step
oscillation grow until the thickened interior collapsed (t = 13 to 25):
the coupling was left unconverged within the step. The tutorial iterates
SIMPLEC outer correctors to a residual of 1e-6 and transports nn and xi with
linearUpwind (second order, unlimited).

The reference is the lid force at t = 20 (deltaT 0.5) on 80 x 80 cells
(studies/cavity/cavity_convergence.py mesh table): -10.3069, -10.6216,
-10.8193, -10.9151, -10.8548 on 20, 28, 40, 57, 80 cells, not monotone (57
is beyond 80), so there is no Richardson value; the test runs the 20 x 20
mesh, whose difference from the 80 x 80 value was measured as ERR20 (the
57 and 80 meshes are 5.5e-3 apart, a tenth of it), and allows 1.5 times
that; it also fails if |U| anywhere exceeds the lid speed or nn loses
positive semidefiniteness (linearUpwind is not bounded).
"""
import numpy as np
import pytest

from studies import planar
from shearthickening.foamcase import readField

FX20 = -10.8548   # Fx at t = 20, deltaT 0.5, on 80 x 80 (the 20 x 20 mesh gives -10.3069)
ERR20 = 0.0505    # relative difference of the 20 x 20 mesh from it
LID = 0.1
TOL = 1e-5


@pytest.mark.foam
def test_regularised_cavity_lid_force_within_mesh_error(tmp_path):
    case = planar.copy("cavityRegularised", tmp_path / "c", endTime=20)
    rc, _ = planar.run(case)
    assert rc == 0, (case / "log.pimpleFoam").read_text()[-2000:]
    t, U = planar.umax(case)
    assert t[-1] == pytest.approx(20.0) and np.all(U <= LID * (1 + 1e-9))   # no velocity above the lid's
    t, F = planar.force(case)
    assert abs(F[-1, 0] - FX20) < 1.5 * ERR20 * abs(FX20), (F[-1, 0], FX20)
    nn = readField(case / "20" / "nn")[:, [0, 1, 2, 1, 3, 4, 2, 4, 5]].reshape(-1, 3, 3)
    assert np.linalg.eigvalsh(nn).min() > 0


@pytest.mark.foam
def test_regularised_cavity_two_ranks_equal_serial(tmp_path):
    """Both runs end each step's outer loop at initial residuals below 1e-6 and, taking the
    same number of outer iterations, differ by the linear solvers' 1e-10 only (measured
    3.1e-9 of the lid force over 20 steps, cavity_convergence.py parallel). TOL = 1e-5
    allows one outer iteration more or less at the tolerance (a change of about 1e-6 per
    iteration) and still catches a decomposition error, which would be of the order of the
    mesh error."""
    # 10 steps; writeInterval 10: the last one is written (reconstructPar needs a time)
    s = planar.copy("cavityRegularised", tmp_path / "s", endTime=5, writeInterval=10)
    p = planar.copy("cavityRegularised", tmp_path / "p", endTime=5, writeInterval=10, np_=2)
    assert planar.run(s)[0] == 0 and planar.run(p, np_=2)[0] == 0
    _, Fs = planar.force(s)
    _, Fp = planar.force(p)
    assert Fs.shape == Fp.shape
    assert np.max(np.abs(Fs[:, 0] - Fp[:, 0])) < TOL * np.max(np.abs(Fs[:, 0]))


@pytest.mark.foam
def test_cavity_pressure_is_the_reference_root_in_every_cell(tmp_path):
    """The written Pi of every cell is a root of the reference's pressure equation (pressure.py)
    for that cell's nn, xi and the velocity gradient rebuilt from the written U and phi
    (cavityfields.state: the library's flux-consistent Gauss gradient), and the only one.
    Measured 9e-14 (20 x 20, t = 1000) and 1.4e-12 (67 x 67, t = 20): the Newton solve's and the
    ascii write's round-off; 1e-9 keeps that margin and still fails for the plain Gauss gradient
    (normal part interpolated instead of taken from phi: O(1) somewhere). One root per cell is
    what the steady study found on every mesh (docs/cavity.md, Why there is no order); a second
    root would make the branch history matter."""
    from studies.cavity import cavityfields as cf
    case = planar.copy("cavityRegularised", tmp_path / "c", endTime=5, writeInterval=10)
    assert planar.run(case)[0] == 0
    s = cf.state(case, "5")
    roots, counts = cf.roots(s)
    Pi = s["Pi"].ravel()
    assert np.all(counts == 1), np.bincount(counts)
    assert np.max(np.abs(roots[:, 0] - Pi) / np.abs(Pi)) < 1e-9


def test_fitted_order_recovers_a_known_order():
    """planar.fittedOrder (the least-squares order of the steady study): values exactly
    Q + C n^-2 give p = 2 and Q to the fit's convergence (1e-6 relative is far looser than
    it reaches, 1e-9); with an alternating error of 1e-3 on top (a zig-zag like the cavity's)
    p and Q stay within their standard errors of the true 2 and -13.4: the errors the fit
    reports cover what the zig-zag does to it."""
    n = np.array([20, 28, 40, 57, 80.0])
    q = -13.4 + 500.0 * n ** -2
    (p, Q), (dp, dQ), rms = planar.fittedOrder(n, q)
    assert abs(p - 2) < 1e-6 and abs(Q + 13.4) < 1e-6 * 13.4 and rms < 1e-9
    (p, Q), (dp, dQ), rms = planar.fittedOrder(n, q + 1e-3 * np.array([1, -1, 1, -1, 1]))
    assert abs(Q + 13.4) < dQ and abs(p - 2) < dp
    # weighted by a scatter n^-2 (cavity_convergence.py irregular): exact values still give p = 2
    (p, Q), _, rms = planar.fittedOrder(n, q, sigma=n ** -2)
    assert abs(p - 2) < 1e-6 and abs(Q + 13.4) < 1e-6 * 13.4


def test_free_order_fit_needs_four_meshes():
    """Three values fit Q, C and p exactly: no residual is left for the standard errors (curve_fit
    gave p = 17.21 +- inf and an OptimizeWarning on 8, 9, 10 cells); fittedOrder refuses them and
    the steady and sampling tables' line (cavitysteady.fitLine) says so, without a warning."""
    import warnings

    from studies.cavity.cavitysteady import fitLine
    n = np.array([20, 28, 40, 57.0])
    q = -13.4 + 500.0 * n ** -2
    with pytest.raises(ValueError, match="needs 4 values or more, not 3"):
        planar.fittedOrder(n[:3], q[:3])
    with pytest.raises(ValueError, match="needs 4 meshes or more, not 3"):   # its deviation: 0 / 0
        planar.uncertainty(n[:3], q[:3])
    with warnings.catch_warnings():
        warnings.simplefilter("error")   # curve_fit's OptimizeWarning (covariance not estimated) fails the test
        line = fitLine(list(n[:3]), list(q[:3]))
        assert line == ("least-squares fit Q + C n^-p (order free): none over 3 meshes (three parameters: "
                        "it needs 4 meshes or more)")
        assert "p = 2.00 +- 0.00, Q = -13.4 +- " in fitLine(list(n), list(q))   # 4 meshes: the fit as before
    # the steady lid forces of 8 to 11 cells at t = 20 zig-zag: the fit ends on a bound of p, said in words
    zig = fitLine([8, 9, 10, 11], [-7.84596, -8.34725, -8.04547, -8.76424])
    assert "(order free): no order between 0.1 and 20; Eca" in zig and "nan" not in zig


def test_uncertainty_follows_eca_hoekstra():
    """planar.uncertainty (Eca & Hoekstra 2014): on values exactly Q + C n^-2 the fitted order is 2
    (inside 0.5..2.1), the fit's deviation 0, so U = 1.25 |C n^-2| on every mesh (to the fit's
    convergence; 1e-6 is far looser); on exactly Q + C n^-3 the order is outside that range, so the
    procedure falls back to the second-order fit with the safety factor 3, and U still covers the
    true error; with an irregular part of 1e-3 |Q| on top (seeded) U covers the true error on the
    finest mesh."""
    n = np.array([20, 24, 28, 34, 40, 48, 57.0])
    q = -13.4 + 500.0 * n ** -2
    U, p, Q, s, D, Fs = planar.uncertainty(n, q)
    assert abs(p - 2) < 1e-6 and abs(Q + 13.4) < 1e-6 and s < 1e-6 and Fs == 1.25
    assert np.allclose(U, 1.25 * 500.0 * n ** -2, rtol=1e-5)
    q3 = -13.4 + 5000.0 * n ** -3
    U, p, Q, s, D, Fs = planar.uncertainty(n, q3)
    assert p > 2.1 and Fs == 3.0 and np.all(U >= np.abs(q3 + 13.4))
    noisy = q + 1e-3 * 13.4 * np.random.default_rng(1).standard_normal(n.size)
    U = planar.uncertainty(n, noisy)[0]
    assert U[-1] > abs(noisy[-1] + 13.4)


def test_zigzag_measures_an_irregular_part():
    """planar.zigzag on the residuals of the fit Q + C n^-2 (as cavity_convergence.py irregular uses
    it): independent deviations of rms a on consecutive meshes (seeded, 4000 of them: the estimate's
    sampling error is about 2 % there) on top of a smooth Q + C n^-2 are measured as a to 6 %; an
    alternating +-a (the sharpest zig-zag) as 4 a / sqrt(6); the smooth part alone as 0."""
    n = np.arange(20, 4020.0)
    smooth = -13.4 + 500.0 * n ** -2
    a = 1e-2
    for dev, expect in ((a * np.random.default_rng(2).standard_normal(n.size), a),
                        (a * (-1.0) ** n, 4 * a / np.sqrt(6))):
        res = planar.fixedOrderFit(n, smooth + dev)[2] * 13.4
        assert abs(planar.zigzag(res) / expect - 1) < 0.06
    assert planar.zigzag(planar.fixedOrderFit(n, smooth)[2]) < 1e-12
