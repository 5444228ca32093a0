"""shearthickening.spatial's steady inversions, and the homogeneous Couette history, in units
where nu != PiStar; the callers that pass the units on (cases, casecheck).

The reference here never reduces anything: the total steady shear stress at a
physical rate gammaDot, nu gammaDot + Sigma_xy, comes from the package's local
model (steady microstructure, own brentq on Pi) with etaS = nu and the given
PiStar; a wall rate is found by brentq, and each flow integral is turned by
parts into an integral over the rate of that explicit stress, done by quad:

    channel centre  u(h)  = (gw tw - int_0^gw tau dg) / G
    channel flow    Q     = (2/G^2) (gw tw^2 - int_0^gw tau^2 dg) / 2
    pipe            Ubar  = (8/(G^3 R^2)) (gw tw^3 - int_0^gw tau^3 dg) / 3
    wide gap        Omega = (1/2) (g1 ln t1 - g2 ln t2 - int_g2^g1 ln tau dg)

(tw, gw: wall stress and rate; t1, t2 the stresses at R1, R2 = t1 (R1/R2)^2.)
quad is asked for 1e-12 and brentq for 1e-14, so the reference is good to about
1e-11. The package interpolates a 20001-point log-log table of the reduced flow
curve (PCHIP, third order in the spacing 1.5e-3 of ln gammaDot_r) and integrates
by Simpson on 4001 points: measured 2.7e-10 in the rate, 6e-11 in the channel
and pipe integrals, 2.2e-10 in the wide-gap tau1 (bisected to 1e-14), so TOL =
1e-8. wideGapTorque inverts Omega(tau1) by a cubic spline on 4000 points:
measured 3e-8 (as in test_fit), so 1e-6 there. Reducing the stress by nu
instead of PiStar (the bug this guards) was wrong by 57 % to a factor 75.
"""
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from shearthickening import Parameters, casecheck, cases, flows, local, microstructure, spatial
from shearthickening.foamcase import setEntries

ROOT = Path(__file__).resolve().parents[1]

PAIRS = [(0.1, 1.0), (1.0, 0.1), (3.0, 0.4)]   # (nu, PiStar), all nu != PiStar
TOL = 1e-8         # the inversions (see above)
TOL_TORQUE = 1e-6  # wideGapTorque's spline


def physical(nu, PiStar):
    return Parameters(phi=0.56, xiJ1=0.88, xiJ2=0.78, PiStar=PiStar, etaS=nu)


def stress(gd, nu, PiStar):
    """Total steady shear stress nu gd + Sigma_xy at the physical rate gd (no reduction)."""
    p = physical(nu, PiStar)
    Lh = flows.shear().Lhat
    A = microstructure.steadyState(Lh, p.phi, p.beta)
    L = gd * Lh
    E = 0.5 * (L + L.T)
    Ec, _ = local.splitE(E)
    xi = local.jammingCoordinate(A, Ec)

    def chi(Pi):
        return local.contactStiffness(xi, local.jammingPoint(local.frictionFraction(Pi, PiStar), p), p)

    # the pressure lies between its frictionless (f = 0) and fully frictional (f = 1) values
    lo = local.particlePressure(A, E, Ec, p.chi0 / (1 - xi / p.xiJ1) ** 2, p)
    hi = local.particlePressure(A, E, Ec, p.chi0 / (1 - xi / p.xiJ2) ** 2, p)
    Pi = brentq(lambda P: P - local.particlePressure(A, E, Ec, chi(P), p), lo, hi, xtol=1e-300, rtol=1e-15)
    return nu * gd + local.particleStress(A, E, Ec, chi(Pi), p)[0, 1]


def rate(tau, nu, PiStar):
    return math.exp(brentq(lambda s: stress(math.exp(s), nu, PiStar) - tau, -60.0, 60.0, xtol=1e-14))


def moment(k, gw, nu, PiStar):
    """int_0^gw tau(g)^k dg"""
    return quad(lambda g: stress(g, nu, PiStar) ** k, 0.0, gw, epsabs=0.0, epsrel=1e-12, limit=200)[0]


def reduced(PiStar):
    """spatial.params() with PiStar changed: etaS = 1, so the solvent nu must be passed."""
    return Parameters(phi=0.56, xiJ1=0.88, xiJ2=0.78, PiStar=PiStar)


@pytest.mark.parametrize("nu,PiStar", PAIRS)
def test_rate_from_stress_is_the_physical_rate(nu, PiStar):
    # reduced stresses 1e-3 (Newtonian plateau) to 30 (thickened); both ways of giving nu
    tau = PiStar * np.array([1e-3, 0.03, 1.0, 30.0])
    want = np.array([rate(t, nu, PiStar) for t in tau])
    for got in (spatial.rateFromStress(physical(nu, PiStar), tau),
                spatial.rateFromStress(reduced(PiStar), tau, nu),
                -spatial.rateFromStress(physical(nu, PiStar), -tau)):
        assert np.max(np.abs(got / want - 1)) < TOL, got / want - 1


# wall stress 3 PiStar (thickened at the wall); last: issue 25's channel (before the fix 0.0681, not 0.2591)
@pytest.mark.parametrize("nu,PiStar,G,h", [(nu, Ps, 6.0 * Ps, 0.5) for nu, Ps in PAIRS] + [(0.1, 1.0, 5.0, 1.0)])
def test_channel_centre_velocity_and_flow_rate(nu, PiStar, G, h):
    tw = G * h
    gw = rate(tw, nu, PiStar)
    uc = (gw * tw - moment(1, gw, nu, PiStar)) / G
    Q = (gw * tw ** 2 - moment(2, gw, nu, PiStar)) / G ** 2
    for sol in (spatial.channelSteady(physical(nu, PiStar), G, h),
                spatial.channelSteady(reduced(PiStar), G, h, nu=nu)):
        assert abs(sol["u"][-1] / uc - 1) < TOL
        assert abs(sol["Q"] / Q - 1) < TOL
        assert abs(sol["gdot"][0] / gw - 1) < TOL


@pytest.mark.parametrize("nu,PiStar", PAIRS)
def test_pipe_mean_velocity(nu, PiStar):
    G, R = 4.0 * PiStar, 1.5                 # wall stress 3 PiStar
    tw = G * R / 2
    gw = rate(tw, nu, PiStar)
    Ubar = 8.0 / (G ** 3 * R ** 2) * (gw * tw ** 3 - moment(3, gw, nu, PiStar)) / 3.0
    sol = spatial.pipeSteady(physical(nu, PiStar), G, R)
    assert abs(sol["Ubar"] / Ubar - 1) < TOL


def wideGap(t1, R1, R2, nu, PiStar):
    """Omega of the inner cylinder whose wall stress is t1, and the rate at the outer wall."""
    t2 = t1 * (R1 / R2) ** 2
    g1, g2 = rate(t1, nu, PiStar), rate(t2, nu, PiStar)
    lnTau = quad(lambda g: math.log(stress(g, nu, PiStar)), g2, g1, epsabs=0.0, epsrel=1e-12, limit=200)[0]
    return 0.5 * (g1 * math.log(t1) - g2 * math.log(t2) - lnTau), g2


@pytest.mark.parametrize("nu,PiStar", PAIRS)
def test_wide_gap_inner_stress_and_torque(nu, PiStar):
    R1, R2 = 1.0, 2.0
    t1 = 3.0 * PiStar
    Omega, _ = wideGap(t1, R1, R2, nu, PiStar)
    p = physical(nu, PiStar)
    assert abs(spatial.wideGapSteady(p, Omega, R1, R2)["tau1"] / t1 - 1) < TOL
    assert abs(spatial.wideGapSteady(reduced(PiStar), Omega, R1, R2, nu=nu)["tau1"] / t1 - 1) < TOL
    # the vectorised torque (units from p.etaS, p.PiStar), height 1: T = 2 pi R1^2 t1
    assert abs(spatial.wideGapTorque(p, [Omega], R1, R2)[0] / (2 * math.pi * R1 ** 2 * t1) - 1) < TOL_TORQUE


def test_bad_solvent_viscosity_is_named():
    with pytest.raises(ValueError, match="nu = 0.0"):
        spatial.rateFromStress(reduced(1.0), [1.0], nu=0.0)


def test_wide_gap_tutorial_runs_to_steady_state_at_its_own_nu():
    # cases.wideGapT1 (and the steady start U0 = steady, same call) used the profile at nu = 1
    # whatever the case's nu: the end time is 5 strains of the outer wall's true rate
    t1, nu = 3.0, 0.1                        # the tutorial's PiStar is 1
    Omega, g2 = wideGap(t1, 1.0, 2.0, nu, 1.0)
    s = cases.settings("wideGapCouette", f"Omega={Omega!r}", f"nu={nu!r}")
    assert abs(cases.wideGapT1(s) / (5.0 / g2 * Omega) - 1) < TOL


@pytest.mark.parametrize("nu,PiStar", PAIRS)
def test_couette_history_ends_on_the_steady_stress(nu, PiStar):
    # the transient is the exact matrix exponential; the structure relaxes over a strain
    # ~1/beta, so at strain 10 after the start and after the reversal it is steady to
    # round-off and the total stress is +-nu gammaDot (1 + eta_r), solvent nu gammaDot =
    # PiStar gammaDot_r included. Measured within 2e-12 of the reference.
    p, gr = physical(nu, PiStar), 0.03
    sxy = spatial.couetteHistory(p, gr, 10.0, 10.0, [10.0, 20.0], spatial.isoNN(p))
    want = stress(gr * PiStar / nu, nu, PiStar)
    assert np.max(np.abs(sxy / np.array([want, -want]) - 1)) < TOL


def test_casecheck_takes_the_units_of_the_case(tmp_path):
    # casecheck compares a finished case with these references in the case's own units: its nu
    # (also in the dimensioned form) becomes etaS and its PiStar is read, so a case at nu 0.1
    # is not compared with the nu = 1 answer
    for case in ("channel", "pipe", "wideGapCouette", "couetteTransient"):
        assert casecheck.caseParams(ROOT / "cases" / case, 0.56) == spatial.params()
    c = tmp_path / "c"
    shutil.copytree(ROOT / "cases" / "channel" / "constant", c / "constant")
    setEntries(c / "constant" / "transportProperties", {"nu": "[0 2 -1 0 0 0 0] 0.1"})
    setEntries(c / "constant" / "turbulenceProperties", {"laminar/shearThickeningCoeffs/PiStar": 0.4})
    p = casecheck.caseParams(c, 0.56)
    assert (p.etaS, p.PiStar) == (0.1, 0.4)
    # the same answer as nu passed by hand (to round-off: the table is built at another etaS)
    Q = spatial.channelSteady(reduced(0.4), 3.0, 0.5, nu=0.1)["Q"]
    assert abs(spatial.channelSteady(p, 3.0, 0.5)["Q"] / Q - 1) < 1e-12
