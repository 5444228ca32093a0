"""`shearthickening fit`: the command line of fit.fit (arguments, reading, writing)."""
import math
import sys
from pathlib import Path

from . import fit as _fit, fitchecks, fitreport, rheodata


def addParser(sub, modelArgs):
    f = sub.add_parser("fit", help="fit parameters to rheometer data (instrument exports)",
                       description="Fit any subset of the parameters to a steady flow curve, reversal "
                                   "transients, normal-stress differences and/or a wide-gap torque "
                                   "curve; the other parameters stay at their given values "
                                   "(also the first start of the fit). Guide: docs/fitting.md.",
                       epilog="exit status: 0 a trusted fit (outputs written); 2 bad input (one line naming "
                              "it); 3 the fit is not trusted (poor fit, likely unit mistake, undetermined "
                              "parameters: warnings on stderr, --json and --png written, no --coeffs or "
                              "--case)")
    d = f.add_argument_group(
        "data", "text files as rheometers export them: a header row (after any free-text preamble), "
                "separated by tab, ';' or ',' (decimal comma with tab or ';'), UTF-8/UTF-16/Windows-1252; "
                "units from the header ('Viscosity [mPa·s]') or a units row under it, converted to SI "
                "(1/s, Pa, Pa s, rad/s, N m); no unit: SI. Column names recognised (any case; "
                "NAME: aliases [units]): " + rheodata.aliasHelp())
    d.add_argument("--flow-curve", metavar="CSV", help="steady shear: two of rate, stress, viscosity")
    d.add_argument("--control", choices=("rate", "stress"), default=None,
                   help="imposed quantity of the flow curve (default: stress if it has no rate column, "
                        "else rate). Under stress the fit "
                        "compares the model's rate at each imposed stress with the measured rate")
    d.add_argument("--reversal", metavar="CSV", help="after a reversal: rate, strain, viscosity (or stress)")
    d.add_argument("--normal-stress", metavar="CSV", help="rate with N1 and/or N2")
    d.add_argument("--torque", metavar="CSV", help="wide-gap Couette: Omega [rad/s], torque [N m] on the inner cylinder")
    d.add_argument("--R1", type=float, help="inner radius [m] (with --torque)")
    d.add_argument("--R2", type=float, help="outer radius [m] (with --torque)")
    d.add_argument("--height", type=float, help="immersed height [m] (with --torque; 1 for torque per unit length)")
    d.add_argument("--columns", nargs="+", metavar="NAME=HEADER", default=[],
                   help=f"the header of a column, where its name is none of the aliases "
                        f"(NAME: {', '.join(rheodata.ALIASES)})")
    d.add_argument("--units", nargs="+", metavar="NAME=FACTOR", default=[],
                   help="factor that turns a column into SI, e.g. viscosity=1e-3 for mPa s, torque=1e-3 for "
                        "mN m; replaces the unit the file gives")
    g = f.add_argument_group("fit")
    g.add_argument("--fit", required=True, metavar="P1,P2,...",
                   help=f"parameters to fit, from {', '.join(_fit.FITTABLE)}")
    g.add_argument("--starts", type=int, default=8, help="number of starts (the given values and random ones)")
    g.add_argument("--seed", type=int, default=0, help="seed of the random starts")
    g.add_argument("--noise", nargs="+", metavar="DATA=LEVEL", default=[],
                   help=f"noise level per data set ({', '.join(_fit.KINDS)}), in the residual's units "
                        "(relative: 0.01 for 1 %%; normal stresses: of N/sigma): weights of the joint fit, "
                        "and the goodness check becomes a chi^2 test when every data set has one")
    g.add_argument("--tolerance", type=float, default=fitchecks.TOLERANCE,
                   help="largest residual rms of a good fit without --noise (relative; default %(default)g)")
    g.add_argument("--accept-poor-fit", action="store_true",
                   help="write the block/case and exit 0 despite a poor fit or a likely unit mistake")
    g.add_argument("--write-undetermined", action="store_true",
                   help="write the block/case even with parameters the data do not fix or at a bound")
    o = f.add_argument_group("output")
    o.add_argument("--json", default=None, help="fitted parameters, uncertainties, correlations (JSON; '-': stdout)")
    o.add_argument("--coeffs", default=None, help="shearThickeningCoeffs block for OpenFOAM (needs --density)")
    o.add_argument("--density", type=float, default=None,
                   help="suspension density [kg/m^3]: OpenFOAM's nu = etaS/density, PiStar = PiStar[Pa]/density")
    o.add_argument("--png", default=None, help="data, fit and residuals")
    o.add_argument("--case", metavar="DIR", default=None,
                   help="write a ready OpenFOAM case (needs --density): wide-gap Couette at the torque data's "
                        "radii (its mesh and initial fields made here: needs OpenFOAM's environment), else plane "
                        "Couette; the fitted model's every entry, nu; run it with DIR/Allrun; DIR/case.json: "
                        "what the fitted model predicts there")
    o.add_argument("--case-at", type=float, default=None, metavar="RATE",
                   help="shear rate [1/s] (Couette) or Omega [rad/s] (wide gap) of the case "
                        "(default: the data's first point)")
    o.add_argument("--gap", type=float, default=1e-3, help="gap of the plane Couette case [m] (default 1 mm)")
    modelArgs(f)
    f.set_defaults(etaS=None, PiStar=None)   # etaS must be given; PiStar starts from the data


def run(a):
    if a.etaS is None:
        raise ValueError("--etaS: the solvent viscosity [Pa s] is required for dimensional data")
    for opt, v in (("--coeffs", a.coeffs), ("--case", a.case)):
        if v and a.density is None:
            raise ValueError(f"{opt} needs --density [kg/m^3]: OpenFOAM works in kinematic units "
                             "(nu = etaS/density, PiStar/density)")
    if a.case and Path(a.case).exists() and any(Path(a.case).iterdir()):
        raise ValueError(f"--case {a.case}: exists and is not empty; give a new directory")
    if a.case:
        from .foamcase import tutorials
        try:
            tutorials()
        except RuntimeError as e:   # the case is made from the checkout's tutorials
            raise ValueError(f"--case {a.case}: {e}") from None
    if not (math.isfinite(a.gap) and 0 < a.gap <= fitchecks.MAX_RADIUS):
        raise ValueError(f"--gap {a.gap}: must be > 0 and at most {fitchecks.MAX_RADIUS:g} m (metres)")
    if a.density is not None and not (math.isfinite(a.density) and a.density > 0):
        raise ValueError(f"--density {a.density}: must be > 0")
    if a.starts < 1:
        raise ValueError(f"--starts {a.starts}: must be >= 1")
    if not (math.isfinite(a.tolerance) and a.tolerance > 0):
        raise ValueError(f"--tolerance {a.tolerance}: must be > 0")
    bad = fitchecks.geometryErrors(a.R1, a.R2, a.height)
    if bad:
        raise ValueError(bad)
    cols = rheodata.parseMapping(a.columns)
    scale = rheodata.parseScale(a.units)
    data = _fit.Data(R1=a.R1, R2=a.R2, height=a.height)
    sources = []
    if a.flow_curve:
        data.flow = rheodata.readFlowCurve(a.flow_curve, cols, scale=scale, control=a.control)
        sources.append(a.flow_curve)
    if a.reversal:
        data.reversal = rheodata.readReversal(a.reversal, cols, scale=scale)
        sources.append(a.reversal)
    if a.normal_stress:
        data.normal = rheodata.readNormalStress(a.normal_stress, cols, scale=scale)
        sources.append(a.normal_stress)
    if a.torque:
        data.torque = rheodata.readTorque(a.torque, cols, scale=scale)
        sources.append(a.torque)
    start = {k: getattr(a, k) for k in ("phi", "alpha", "chi0", "beta", "xiJ1", "xiJ2", "phiJ1", "phiJ2", "chiMax",
                                      "gammaXi", "ell")}
    start = {k: v for k, v in start.items() if v is not None}
    start["PiStar"] = a.PiStar if a.PiStar is not None else _fit.stressScale(data)
    free = [w.strip() for w in a.fit.split(",") if w.strip()]
    data.noise = parseNoise(a.noise)
    warnings = fitchecks.dataWarnings(data, a.etaS)
    res = _fit.fit(data, a.etaS, free, start, nStarts=a.starts, seed=a.seed)
    print(fitreport.summary(res, a.tolerance))
    poor, undetermined = fitchecks.resultWarnings(res, a.tolerance)
    warnings += poor
    for w in warnings + undetermined:
        print(f"shearthickening fit: warning: {w}", file=sys.stderr)
    if a.json:
        fitreport.writeJson(res, a.json, a.etaS, a.density, sources, warnings + undetermined, a.tolerance)
    if a.png:
        fitreport.plot(res, a.png)
    refused = (warnings and not a.accept_poor_fit) or (undetermined and not a.write_undetermined)
    if refused:
        why = []
        if warnings and not a.accept_poor_fit:
            why.append("--accept-poor-fit")
        if undetermined and not a.write_undetermined:
            why.append("--write-undetermined")
        print(f"shearthickening fit: the fit is not trusted (warnings above): no OpenFOAM block or case "
              f"written, exit 3 ({' and '.join(why)} to write them anyway)", file=sys.stderr)
        return 3
    if a.coeffs:
        with open(a.coeffs, "w") as fh:
            fh.write(fitreport.coeffsBlock(res, a.etaS, a.density))
    if a.case:
        from . import fitcase
        try:
            case, info = fitcase.write(res, data, a.density, a.case, at=a.case_at, gap=a.gap)
        except RuntimeError as e:   # blockMesh or postProcess failed (no OpenFOAM environment?)
            raise ValueError(f"--case {a.case}: {str(e).splitlines()[0]} (its logs are in {a.case})") from None
        for w in info.get("warnings", []):
            print(f"shearthickening fit: warning: {w}", file=sys.stderr)
        print(f"OpenFOAM case {case}: {case}/Allrun runs it; the fitted model predicts "
              + ", ".join(f"{k} {v:.6g}" for k, v in info.items() if k in ("wall_shear_stress_Pa", "torque_Nm")))
    return 0


def parseNoise(items):
    """['flow=0.01', ...] -> {'flow': 0.01}; unknown data sets and non-positive levels are errors."""
    out = {}
    for it in items or []:
        k, sep, v = it.partition("=")
        k = k.strip()
        if not sep or k not in _fit.KINDS:
            raise ValueError(f"--noise {it!r}: expected DATA=LEVEL with DATA one of {', '.join(_fit.KINDS)}")
        try:
            out[k] = float(v)
        except ValueError:
            out[k] = math.nan
        if not (math.isfinite(out[k]) and out[k] > 0):
            raise ValueError(f"--noise {it}: the level must be a number > 0")
    return out
