"""Independent answers for the spatial flows, built from the homogeneous reference only.

* homogeneous start-up / reversal (Couette in the low-Reynolds limit):
  the exact transient of the reference under piecewise-constant shear;
* steady profiles by inverting the steady flow curve: the total shear
  stress tau = nu gammaDot (1 + eta_r(gammaDot nu/PiStar)) is known in space
  (1/r^2 in cylindrical Couette, linear in a channel) and the local rate is
  its inverse, integrated for the velocity.

Stresses are kinematic (OpenFOAM's units) with PiStar = p.PiStar and the solvent
viscosity nu = p.etaS unless nu is passed; spatial.params() gives the reduced
units nu = PiStar = 1 of the project's cases.
"""
from functools import lru_cache

import numpy as np
from scipy.integrate import cumulative_simpson
from scipy.interpolate import PchipInterpolator

from .params import Parameters
from . import protocols, flows
from .flows import shearL  # noqa: F401  (part of this module's interface)
from .microstructure import steadyState


def params(phi=0.56, jamming="stop", chiMax=1e4):
    return Parameters(phi=float(phi), xiJ1=0.88, xiJ2=0.78,
                         chiMax=float(chiMax) if jamming == "limit" else None)


def steadyNN(p, L):
    return steadyState(np.asarray(L, float), p.phi, p.beta)


def isoNN(p):
    return protocols.isotropicState(p)


def etaZero(p):
    """Particle viscosity in the limit of zero rate (friction off)."""
    return protocols.flowCurve(p, [1e-9])[0]["eta_r"]


# ---------------------------------------------------------------- flow curve
@lru_cache(maxsize=8)
def _curve(p, lo=-9.0, hi=4.0, n=20001):
    # keyed on all of p (a frozen dataclass): every coefficient shapes the curve
    g = np.logspace(lo, hi, n)
    rows = protocols.flowCurve(p, g)
    if len(rows) != n:
        raise ValueError("flow curve is not single valued (S-shaped or jammed): no inversion")
    eta = np.array([r["eta_r"] for r in rows])
    tau = g * (1 + eta)
    if np.any(np.diff(tau) <= 0):
        raise ValueError("stress is not monotone in the rate: no inversion")
    return g, eta, tau


def flowCurve(p, gdot):
    """eta_r at the reduced rates gdot = gammaDot etaS/PiStar (steady simple shear)."""
    return np.array([r["eta_r"] for r in protocols.flowCurve(p, np.atleast_1d(gdot))])


def rateFromStress(p, tau, nu=None):
    """Local shear rate gammaDot where the total steady shear stress is tau (kinematic, any sign).

    tau = nu gammaDot (1 + eta_r(gammaDot_r)) with gammaDot_r = gammaDot nu/PiStar, so
    tau/PiStar = gammaDot_r (1 + eta_r(gammaDot_r)) is the reduced curve _curve tabulates:
    the stress is reduced by PiStar (not nu) and the rate found is reduced, then scaled
    back by PiStar/nu. nu: the solvent viscosity, p.etaS unless given."""
    nu = p.etaS if nu is None else float(nu)
    if not (np.isfinite(nu) and nu > 0):
        raise ValueError(f"nu = {nu!r}: the solvent viscosity must be a finite number > 0")
    g, eta, t = _curve(p)
    tau = np.asarray(tau, float)
    a = np.abs(tau) / p.PiStar
    out = np.empty_like(a)
    low = a <= t[0]
    out[low] = a[low] / (1 + eta[0])  # Newtonian plateau below the table
    inv = PchipInterpolator(np.log(t), np.log(g))
    out[~low] = np.exp(inv(np.log(a[~low])))
    return np.sign(tau) * out * (p.PiStar / nu)


# ------------------------------------------------------ homogeneous transients
def couetteHistory(p, gr, strain1, strain2, strainsOut, A0):
    """Shear stress (total, signed) under the reduced rate +gr for strain1, then -gr for strain2, from A0.

    strainsOut: accumulated |strain| at which to report.  Returns the total
    sigma_xy = PiStar gr_signed (the solvent's nu gammaDot) + Sigma_xy (particle),
    in the units of p.
    """
    s = np.asarray(strainsOut, float)
    pos, neg = flows.shear(), flows.Flow("shear-neg", -flows.shear().Lhat, (0, 1, 2))
    s1 = s[s <= strain1 + 1e-12]
    r1 = protocols.transient(p, gr, pos, A0, np.append(s1, strain1))
    sxy = list(r1["Sigma_xy"][:-1] + p.PiStar * gr)
    if strain2 > 0 and s.size > s1.size:
        A1 = np.array([[r1["nn_xx"][-1], r1["nn_xy"][-1], r1["nn_xz"][-1]],
                       [r1["nn_xy"][-1], r1["nn_yy"][-1], r1["nn_yz"][-1]],
                       [r1["nn_xz"][-1], r1["nn_yz"][-1], r1["nn_zz"][-1]]])
        r2 = protocols.transient(p, gr, neg, A1, s[s.size - (s.size - s1.size):] - strain1)
        sxy += list(r2["Sigma_xy"] - p.PiStar * gr)
    sxy = np.array(sxy)
    return sxy


# ------------------------------------------------------------ steady profiles
def wideGapSteady(p, Omega, R1, R2, nu=None, n=4001):
    """Cylindrical Couette, inner cylinder at Omega, outer at rest.

    tau(r) = tau1 (R1/r)^2 (torque balance); gammaDot(r) = -r d(omega)/dr is
    the inverse flow curve of tau(r); omega(r) = int_r^R2 gammaDot/s ds; tau1
    solves omega(R1) = Omega.  Returns r, u_theta, gdot, tau and tau1.
    """
    r = np.linspace(R1, R2, n)

    def omegaOf(tau1):
        gd = rateFromStress(p, tau1 * (R1 / r) ** 2, nu)
        w = cumulative_simpson(gd / r, x=r, initial=0.0)
        return w[-1] - w, gd

    lo, hi = 1e-12, 1.0
    while omegaOf(hi)[0][0] < Omega:
        hi *= 4
    while omegaOf(lo)[0][0] > Omega:   # a bracket in any units (tau1 below 1e-12)
        lo /= 4
    for _ in range(200):  # bisection in log tau1 to round-off
        mid = np.sqrt(lo * hi)
        if omegaOf(mid)[0][0] < Omega:
            lo = mid
        else:
            hi = mid
        if hi / lo - 1 < 1e-14:
            break
    tau1 = np.sqrt(lo * hi)
    w, gd = omegaOf(tau1)
    return {"r": r, "u": r * w, "gdot": gd, "tau": tau1 * (R1 / r) ** 2, "tau1": tau1}


def channelSteady(p, G, h, nu=None, n=4001):
    """Channel between walls y = 0 and 2h, driving force G per unit mass along x.

    tau(y) = G (h - y); u(y) = int_0^y gammaDot(tau) dy (symmetric); returns
    y (lower half), u, gdot, the flow rate per unit depth Q and the wall stress.
    """
    y = np.linspace(0.0, h, n)
    gd = rateFromStress(p, G * (h - y), nu)
    u = cumulative_simpson(gd, x=y, initial=0.0)
    Q = 2 * float(cumulative_simpson(u, x=y, initial=0.0)[-1])
    return {"y": y, "u": u, "gdot": gd, "Q": Q, "tauW": G * h}


def pipeSteady(p, G, R=1.0, nu=None, n=4001):
    """Pipe of radius R, driving force G per unit mass along the axis.

    tau(r) = G r/2 (force balance on the cylinder of radius r); u(r) =
    int_r^R gammaDot(tau(s)) ds; returns r, u, gdot, the mean velocity
    Ubar = Q/(pi R^2) and the wall stress.
    """
    r = np.linspace(0.0, R, n)
    gd = rateFromStress(p, G * r / 2, nu)
    c = cumulative_simpson(gd, x=r, initial=0.0)
    u = c[-1] - c
    Ubar = 2 / R ** 2 * float(cumulative_simpson(u * r, x=r, initial=0.0)[-1])
    return {"r": r, "u": u, "gdot": gd, "Ubar": Ubar, "tauW": G * R / 2}


def interpProfile(x, xs, us):
    return PchipInterpolator(xs, us)(x)


# ------------------------------------------------- wide-gap torque, vectorised
def wideGapOmega(p, n=1000):
    """The integral of the flow curve from which the wide-gap rotation rate follows.

    With tau(r) = tau1 (R1/r)^2, dr/r = -dln(tau)/2 turns the rotation rate
    Omega = int_R1^R2 gammaDot/r dr into (1/2) int_{tau1 k^2}^{tau1} gammaDot(tau) dln(tau),
    k = R1/R2: one integral of the flow curve, G(s) = int_-inf^s gammaDot ds over
    s = ln tau, then Omega(tau1) = (G(ln tau1) - G(ln tau1 + 2 ln k))/2 for
    every radius ratio. The flow curve is tabulated in Pi
    (protocols.steadyShearCurve, all parameters of p), G by Simpson's rule and
    evaluated by a cubic Hermite spline with its exact slope gammaDot;
    Newtonian beyond the table (f = 0 exactly below it, f = 1 - 1e-9 above).
    Returns (G, the table's s), with s = ln(tau_r), tau_r = tau/PiStar and
    G in units of gammaDot_r = gammaDot etaS/PiStar.
    Raises ValueError when the stress is not increasing with the rate (S-shaped
    or jamming flow curve: no steady wide-gap solution).
    """
    from scipy.interpolate import CubicHermiteSpline
    c = protocols.steadyShearCurve(p, np.logspace(-3.0, 9.0, n))
    g = c["gammaDot_r"]
    tau = g * (1.0 + c["eta_r"])
    if not (np.all(g > 0) and np.all(np.isfinite(tau)) and np.all(np.diff(tau) > 0) and np.all(np.diff(g) > 0)):
        raise ValueError("the steady shear stress does not increase with the rate (S-shaped or jamming "
                         "flow curve): no steady wide-gap solution")
    s = np.log(tau)
    G = g[0] + cumulative_simpson(g, x=s, initial=0.0)   # below the table: gammaDot = tau/(1 + eta_r(0))
    spline = CubicHermiteSpline(s, G, g)

    def Gof(x):
        x = np.asarray(x, float)
        inside = spline(np.clip(x, s[0], s[-1]))
        low = np.exp(x) / (1.0 + c["eta_r"][0])
        high = G[-1] + (np.exp(x) - tau[-1]) / (1.0 + c["eta_r"][-1])
        return np.where(x < s[0], low, np.where(x > s[-1], high, inside))
    return Gof, s


def wideGapTorque(p, Omega, R1, R2, height=1.0):
    """Steady torque on the inner cylinder [N m, with p.etaS in Pa s and p.PiStar in Pa]
    at the rotation rates Omega [rad/s] of the inner cylinder (outer at rest):
    T = 2 pi R1^2 height tau1, tau1 the inner-wall stress that gives Omega
    (wideGapOmega), found for all Omega at once by inverting the monotone
    Omega(tau1) with a cubic spline in log-log."""
    from scipy.interpolate import CubicSpline
    Gof, s = wideGapOmega(p)
    lk2 = 2.0 * np.log(R1 / R2)
    Om_r = np.asarray(Omega, float) * p.etaS / p.PiStar
    # grid of inner-wall stresses wide enough for every Omega (Newtonian ends are exact lines in log-log)
    lo = min(s[0], np.log(Om_r.min()) - 5.0)
    hi = max(s[-1] - lk2, np.log(Om_r.max()) + 5.0)
    x = np.linspace(lo, hi, 4000)
    om = 0.5 * (Gof(x) - Gof(x + lk2))
    ltau1 = CubicSpline(np.log(om), x)(np.log(Om_r))
    return 2.0 * np.pi * R1 ** 2 * height * p.PiStar * np.exp(ltau1)
