"""Regularised model of the reference (Parameters.gammaXi): xi relaxes to -A:Ec/|Ec| over a strain."""
import math
import numpy as np
import pytest
from scipy.integrate import solve_ivp
import shearthickening as st
from shearthickening import protocols
from shearthickening.microstructure import operatorXi, propagateXi, propagateLinear, augmentedPropagator
from shearthickening.tensors import vec, mat

PUB = st.Parameters()
REG = PUB.with_(gammaXi=0.005)
SH = st.flows.shear().Lhat


@pytest.mark.parametrize("kw, name", [
    (dict(gammaXi=0.0), "gammaXi"), (dict(gammaXi=-1e-3), "gammaXi"), (dict(gammaXi=math.nan), "gammaXi"),
    (dict(gammaXi=0.005, ell=-0.1), "ell"), (dict(gammaXi=0.005, ell=math.inf), "ell"),
    (dict(ell=0.01), "ell")])
def test_bad_parameters(kw, name):
    with pytest.raises(st.ParameterError, match=name):
        st.Parameters(**kw)


def test_off_by_default():
    assert not PUB.regularised and PUB.ell == 0 and REG.regularised


def test_steady_flow_curve_unchanged():
    """Steady xi from the 7-component system is xi_inst of the steady A, so the flow curve is
    the published one up to the round-off of a 7x7 against a 6x6 solve (1e-12)."""
    rates = np.logspace(-3, 2, 200)
    a, b = protocols.flowCurve(REG, rates), protocols.flowCurve(PUB, rates)
    assert len(a) == len(b)
    for ra, rb in zip(a, b):
        for key in ("eta_r", "N1_ratio", "N2_ratio", "Pi_over_PiStar", "xi"):
            assert ra[key] == pytest.approx(rb[key], rel=1e-12)


def test_exact_update_against_an_integrator():
    """Reversal from the steady state under -L: the closed form against Radau at rtol 1e-12,
    agreement to 1e-8 (the integrator's error; the closed form is exact)."""
    A0 = st.steadyState(-SH, 0.56, 50)
    xi0 = float(st.jammingCoordinate(A0, st.splitE(-0.5 * (SH + SH.T))[0]))
    g = np.linspace(0, 0.3, 31)
    A, xi = propagateXi(SH, A0, xi0, g, 0.56, 50, 0.005)
    M, s = operatorXi(SH, 0.56, 50, 0.005)
    sol = solve_ivp(lambda t, x: M @ x + s, (0, g[-1]), np.append(vec(A0), xi0), method="Radau",
                    t_eval=g, rtol=1e-12, atol=1e-14, jac=lambda t, x: M)
    assert np.max(np.abs(sol.y[:6].T - vec(A))) < 1e-8
    assert np.max(np.abs(sol.y[6] - xi)) < 1e-8
    # xi_inst jumps at the reversal, the state does not (xi[0] through exp(0 M): a few ulp)
    assert xi[0] == pytest.approx(xi0, rel=1e-15) and xi[1] < xi0


def test_two_exact_paths_agree():
    """Eigen-decomposition path against stepping with the augmented 8x8 exponential: 1e-12."""
    M, s = operatorXi(SH, 0.56, 50, 0.002)
    x0 = np.append(vec(st.steadyState(-SH, 0.56, 50)), 0.5)
    times = np.linspace(0, 1, 11)
    ref = propagateLinear(M, s, x0, times)
    x, P = np.append(x0, 1.0), augmentedPropagator(M, s, 0.1)
    for k in range(1, 11):
        x = P @ x
        assert np.max(np.abs(x[:-1] - ref[k])) < 1e-12


def test_xi_frozen_at_rest_and_jumps_nowhere():
    """At E = 0 the relaxation rate gammaDot/gammaXi is 0: A and xi stay as they are; a
    history carries xi across segments."""
    A0 = st.steadyState(SH, 0.56, 50)
    segs = [(1.0, 0.1 * SH), (2.0, np.zeros((3, 3))), (1.0, 0.1 * SH)]
    h = protocols.history(REG, segs, A0, nOut=20)
    rest = (h["time"] > 1.0) & (h["time"] <= 3.0)
    assert np.ptp(h["xi"][rest]) == 0.0
    i = int(np.argmax(h["time"] > 1.0 - 1e-12))
    assert h["xi"][i] == pytest.approx(h["xi"][i - 1], rel=1e-14)
    assert np.all(h["nn_xy"][rest] == h["nn_xy"][i])


def test_reversal_close_to_published_beyond_small_strain():
    """The difference is first order in gammaXi (about 4 gammaXi in eta_r beyond strain 0.01,
    scripts/regularised_transients.py) and vanishes at steady state; in the first strain
    gammaXi after the reversal the lagged xi (still that of the old direction) keeps chi high,
    and the contact term, now working against the old fabric, lowers eta_r by 14 %."""
    g = np.concatenate([[0.0], np.logspace(-5, np.log10(5), 600)])
    b = protocols.reversal(PUB, 0.1, strain=g)["eta_r"]
    d = {}
    for gx in (0.002, 0.005, 0.01):
        a = protocols.reversal(PUB.with_(gammaXi=gx), 0.1, strain=g)["eta_r"]
        d[gx] = np.max(np.abs(a / b - 1)[g > 0.01])
        assert abs(a[-1] / b[-1] - 1) < 1e-6
        assert abs(a[0] / b[0] - 1) > 0.1  # at the reversal: 10.1 against 11.7
    assert d[0.002] < 0.01 and d[0.005] < 0.025 and d[0.01] < 0.05
    assert d[0.01] / d[0.005] == pytest.approx(2, rel=0.1)


def test_command_line(tmp_path, capsys):
    """--gammaXi selects the regularised model; a bad value is one line naming it, status 2."""
    from shearthickening.cli import main
    out = tmp_path / "rev.csv"
    main(["reversal", "--rate", "0.1", "--gammaXi", "0.005", "--strain-max", "1", "--points", "11",
          "-o", str(out)])
    ref = protocols.reversal(REG, 0.1, strain=np.linspace(0, 1, 11))["eta_r"]
    got = np.genfromtxt(out, delimiter=",", names=True)["eta_r"]
    assert np.allclose(got, ref, rtol=1e-14)
    assert main(["reversal", "--rate", "0.1", "--gammaXi", "0"]) == 2
    assert "gammaXi = 0.0" in capsys.readouterr().err
