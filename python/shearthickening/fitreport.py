"""What a fit hands on: a summary, JSON, an OpenFOAM coefficients block, a residual plot."""
import json
import math

import numpy as np

from . import fitchecks
from .params import Parameters, toCoeffsDict

ORDER = ("phi", "alpha", "chi0", "beta", "PiStar", "xiJ1", "xiJ2", "phiJ1", "phiJ2")


def _num(x):
    return f"{x:.10g}"


def summary(res, tolerance=fitchecks.TOLERANCE):
    lines = [f"{'parameter':<10} {'value':>14} {'std':>12} {'rel':>8}"]
    for n in ORDER:
        if n not in res.values:
            continue
        v = res.values[n]
        if n in res.free:
            s = res.std[n]
            rel = f"{100 * s / abs(v):7.2f}%" if math.isfinite(s) and v else "      -"
            lines.append(f"{n:<10} {v:>14.6g} {s:>12.3g} {rel:>8}")
        else:
            lines.append(f"{n:<10} {v:>14.6g} {'fixed':>12}")
    lines.append(f"residual rms {math.sqrt(res.s2):.4g} (relative), {res.dof} degrees of freedom, "
                 f"{sum(1 for s in res.starts if s['cost'] is not None and s['cost'] <= res.cost * (1 + 1e-6))}"
                 f" of {len(res.starts)} starts reached the best cost, {res.seconds:.2f} s")
    lines.append(fitchecks.goodness(res, tolerance)["text"])
    if res.undetermined:
        lines.append("not determined by these data (fix them): " + ", ".join(res.undetermined))
    if res.atBound:
        lines.append("at the edge of their range: " + ", ".join(res.atBound))
    strong = [(a, b, res.corr[i, j]) for i, a in enumerate(res.free) for j, b in enumerate(res.free)
              if j > i and abs(res.corr[i, j]) > 0.95]
    for a, b, c in strong:
        lines.append(f"strongly correlated: {a}, {b} ({c:+.3f})")
    return "\n".join(lines)


def toDict(res, etaS, density=None, sources=None, warnings=None, tolerance=fitchecks.TOLERANCE):
    free = res.free
    out = {
        "parameters": {n: res.values[n] for n in ORDER if n in res.values},
        "fitted": free,
        "std": {n: res.std[n] for n in free},
        "correlation": {"names": free, "matrix": np.where(np.isfinite(res.corr), res.corr, None).tolist()},
        "fit_variables": "log(alpha), log(chi0), log(PiStar), log(beta - 3), log(xiJ1) "
                         "(log(xiJ1 - xiJ2) with xiJ2 fixed), xiJ2/xiJ1, phiJ2/phiJ1, phi, phiJ1",
        "std_fit_variables": res.stdFit,
        "etaS_Pa_s": etaS,
        "PiStar_Pa": res.values["PiStar"],
        "rss": res.cost, "residual_rms": math.sqrt(res.s2), "dof": res.dof,
        "undetermined": res.undetermined, "at_bound": res.atBound,
        "noise": res.noise,
        "goodness": fitchecks.goodness(res, tolerance),
        "warnings": list(warnings or []),
        "starts": res.starts, "evaluations": res.nEval, "seconds": res.seconds,
        "data": sources or [],
    }
    if density is not None:
        out.update(density_kg_m3=density, nu_m2_s=etaS / density, PiStar_kinematic=res.values["PiStar"] / density)
    return out


def writeJson(res, path, etaS, density=None, sources=None, warnings=None, tolerance=fitchecks.TOLERANCE):
    text = json.dumps(toDict(res, etaS, density, sources, warnings, tolerance), indent=2, default=float)
    if path == "-":
        print(text)
    else:
        with open(path, "w") as f:
            f.write(text + "\n")


def kinematic(p, density):
    """The Parameters OpenFOAM runs: etaS -> nu = etaS/density, PiStar -> PiStar/density."""
    kw = {k: getattr(p, k) for k in ("phi", "alpha", "chi0", "beta", "chiMax", "gammaXi", "ell")}
    jam = dict(phiJ1=p.phiJ1, phiJ2=p.phiJ2) if p.phiJ1 is not None else dict(xiJ1=p.xiJ1, xiJ2=p.xiJ2)
    return Parameters(etaS=p.etaS / density, PiStar=p.PiStar / density, **kw, **jam)


def coeffsBlock(res, etaS, density):
    """shearThickeningCoeffs for constant/turbulenceProperties, in OpenFOAM's kinematic units:
    every entry of the fitted model (params.toCoeffsDict: the jamming points as fitted,
    jamming stop/limit and chiMax, regularisation and gammaXi, ell)."""
    d = toCoeffsDict(kinematic(res.params, density))
    lines = [f"// shearthickening fit: etaS {_num(etaS)} Pa s, density {_num(density)} kg/m^3, "
             f"fitted {' '.join(res.free)}",
             f"// constant/transportProperties:  nu {_num(etaS / density)};   // etaS/density [m^2/s]",
             "shearThickeningCoeffs",
             "{"]
    for k, v in d.items():
        text = _num(v) if isinstance(v, float) else str(v)
        note = f"   // kinematic [m^2/s^2]: {_num(res.values['PiStar'])} Pa / density" if k == "PiStar" else ""
        lines.append(f"    {k:<15}{text};{note}")
    lines += ["}", ""]
    return "\n".join(lines)


def plot(res, path):
    """Per data set: measured and fitted (top), residual (bottom)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = list(res.parts)
    fig, axes = plt.subplots(2, len(names), figsize=(3.6 * len(names), 5.4), squeeze=False,
                             sharex="col", gridspec_kw={"height_ratios": [2, 1]})
    labels = {"flow curve": ("shear rate [1/s]", "viscosity [Pa s]", True),
              "flow curve (imposed stress)": ("shear stress [Pa]", "shear rate [1/s]", True),
              "N1": ("shear rate [1/s]", "N1 [Pa]", False), "N2": ("shear rate [1/s]", "N2 [Pa]", False),
              "torque": ("Omega [rad/s]", "torque [N m]", True)}
    for j, n in enumerate(names):
        r, x, meas, model = res.parts[n]
        xl, yl, logy = labels.get(n, ("strain after reversal", "viscosity [Pa s]", False))
        ax = axes[0, j]
        ax.plot(x, meas, "o", ms=3, label="data")
        ax.plot(x, model, "-", lw=1.2, label="fit")
        ax.set(ylabel=yl, title=n, yscale="log" if logy else "linear",
               xscale="log" if n in labels else "linear")
        ax.legend(fontsize=7)
        axes[1, j].axhline(0, color="k", lw=0.6)
        axes[1, j].plot(x, r, "o", ms=3)
        axes[1, j].set(xlabel=xl, ylabel="residual" if n in ("N1", "N2") else "log(model/data)")
    fig.suptitle(f"shearthickening fit: residual rms {math.sqrt(res.s2):.3g}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
