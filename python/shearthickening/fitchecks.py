"""Is the fit to be trusted? Unit sanity of the data before the fit, goodness of fit after it.

Each check returns sentences naming what is wrong and its likely cause;
`shearthickening fit` prints them as warnings and then exits 3 without writing
an OpenFOAM block or case (unless --accept-poor-fit; undetermined parameters:
--write-undetermined).

Goodness of fit: with a noise level stated for every data set (--noise), the
weighted residual sum of squares against chi^2 with the fit's degrees of
freedom (poor below p = 1e-3); without, the residuals against their own
point-to-point scatter: s_d^2 = sum (r_{i+1} - r_i)^2 / (2 (pairs)) within each
data set in the order of its x. Noise alone gives rms/s_d near 1 (von Neumann:
for 30 points about 1 +- 0.1); a smooth misfit the model cannot follow raises
the rms and not the differences, so rms/s_d > 2 is poor; so is an rms over a
stated tolerance (--tolerance, default 0.1: 10 % where the residual is relative),
which catches a misfit that jumps between branches of an S-shaped curve.
"""
import math

import numpy as np
from scipy.stats import chi2

POOR_RATIO = 2.0       # residual rms over the point-to-point scatter
POOR_P = 1e-3          # chi^2 test with stated noise levels
TOLERANCE = 0.1        # residual rms (unweighted) above which a fit is poor
FAR_FROM_SOLVENT = 1e3  # lowest viscosity over etaS above which a unit mistake is likely
MAX_RADIUS = 1.0       # m: no rheometer geometry is larger
STRAIN_START = 0.5     # strain since the reversal: the first point of each rate below this


def _lowViscosity(what, eta, etaS, hint):
    lo = float(np.min(eta))
    if lo < etaS:
        return [f"{what}: the viscosity falls to {lo:.4g} Pa s, below the solvent's etaS = {etaS:.4g} Pa s, "
                f"which the model never does: {hint}"]
    if lo > FAR_FROM_SOLVENT * etaS:
        return [f"{what}: the lowest viscosity {lo:.4g} Pa s is {lo / etaS:.3g} times the solvent's "
                f"etaS = {etaS:.4g} Pa s: {hint}"]
    return []


def dataWarnings(data, etaS):
    """Likely unit mistakes in the data (after the readers' conversions), as sentences."""
    out = []
    hint = ("is the viscosity in mPa s (a header '[mPa s]' or --units viscosity=1e-3), or etaS not in Pa s?")
    if data.flow is not None:
        out += _lowViscosity(f"{data.flow.path} (flow curve)", data.flow.viscosity, etaS, hint)
    if data.reversal is not None:
        rev = data.reversal
        out += _lowViscosity(f"{rev.path} (reversal)", np.concatenate(rev.viscosity), etaS, hint)
        for r, s in zip(rev.rate, rev.strain):
            if s[0] > STRAIN_START:
                out.append(f"{rev.path} (reversal): at rate {r:g} 1/s the strain starts at {s[0]:g}: the strain "
                           f"since the reversal is wanted (from 0), not the total strain")
            if s[-1] > 100:
                out.append(f"{rev.path} (reversal): at rate {r:g} 1/s the strain reaches {s[-1]:g}: "
                           f"in % (a header '[%]' or --units strain=0.01)?")
    if data.torque is not None and data.R1 and data.R2 and data.height:
        R1, R2, H = data.R1, data.R2, data.height
        T, Om = data.torque.torque[0], data.torque.Omega[0]
        eta = T * (R2 ** 2 - R1 ** 2) / (4 * math.pi * Om * R1 ** 2 * R2 ** 2 * H)   # Newtonian gap
        out += _lowViscosity(f"{data.torque.path} (torque, Newtonian reading of its lowest Omega)", [eta], etaS,
                             "is the torque in mN m (a header '[mN m]' or --units torque=1e-3), Omega in rpm "
                             "(a header '[rpm]' or --units Omega=0.104719755), or a radius or the height "
                             "not in metres?")
    return out


def geometryErrors(R1, R2, height):
    """Radii or height larger than a metre: millimetres given as metres (an error, not a warning)."""
    for name, v in (("R1", R1), ("R2", R2), ("height", height)):
        if v is not None and v > MAX_RADIUS and not (name == "height" and v == 1.0):
            return (f"--{name} {v:g}: larger than {MAX_RADIUS:g} m; lengths are in metres "
                    f"({v:g} mm is {v * 1e-3:g} m)")
    return None


def goodness(res, tolerance=TOLERANCE):
    """{'test', 'statistic', 'limit', 'poor', 'text'} for the fit's residuals."""
    stated = [v for v in res.noise.values()]
    if stated and all(v is not None for v in stated):
        p = float(chi2.sf(res.cost, res.dof))
        rms = math.sqrt(res.cost / res.dof)
        return {"test": "chi2 with the stated noise", "statistic": rms, "limit": POOR_P, "p": p,
                "poor": p < POOR_P,
                "text": f"weighted residual rms {rms:.3g} times the stated noise (chi^2 {res.cost:.4g} for "
                        f"{res.dof} degrees of freedom, p = {p:.2g})"}
    num, pairs = 0.0, 0
    for name, (r, x, _, _) in res.parts.items():
        level = res.noise.get(name) or 1.0
        r = np.asarray(r, float)[np.argsort(x, kind="stable")] / level
        num += float(np.sum(np.diff(r) ** 2))
        pairs += max(r.size - 1, 0)
    rms = math.sqrt(res.s2)
    over = f"; over the tolerance {tolerance:g}" if rms > tolerance else ""
    if pairs < 5 or num == 0:
        return {"test": "tolerance", "statistic": rms, "limit": tolerance, "poor": rms > tolerance,
                "text": f"residual rms {rms:.3g}{over} (too few points for the scatter check)"}
    ratio = math.sqrt(res.s2 / (num / (2 * pairs)))
    return {"test": "rms over point-to-point scatter, and tolerance", "statistic": ratio, "limit": POOR_RATIO,
            "tolerance": tolerance, "poor": ratio > POOR_RATIO or rms > tolerance,
            "text": f"residual rms {rms:.3g} is {ratio:.3g} times the point-to-point scatter "
                    f"of the residuals (noise alone: about 1; poor above {POOR_RATIO:g}){over}"}


def resultWarnings(res, tolerance=TOLERANCE):
    """(poor-fit warnings, undetermined-parameter warnings) of a fit, as sentences."""
    poor, und = [], []
    g = goodness(res, tolerance)
    if g["poor"]:
        poor.append(f"poor fit: {g['text']}; the model does not follow these data (units? the wrong "
                    f"--control? parameters fixed at wrong values?)")
    for k in ("xiJ1", "xiJ2"):
        v = res.values.get(k)
        if k in res.free and v is not None and v >= 1.0:
            poor.append(f"{k} = {v:.4g} >= 1: the jamming coordinate never reaches 1, so the data lie below the "
                        f"viscosity that phi, alpha and chi0 give at any jamming point: are the rates (rpm?) "
                        f"or the viscosities in other units, or phi, alpha, chi0 too large?")
    if res.undetermined:
        und.append("not determined by these data: " + ", ".join(
            f"{k} = {res.values[k]:.4g} +- {res.std[k]:.3g}" for k in res.undetermined)
            + " (fix them with --NAME VALUE, or add data that reach them)")
    if res.atBound:
        und.append("at the edge of the allowed range: " + ", ".join(res.atBound)
                   + " (the data want a value the model does not allow, or do not fix it)")
    return poor, und
