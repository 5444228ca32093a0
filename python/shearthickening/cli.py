"""Command line: shearthickening {flow-curve, reversal, startup, history, fit} [options]."""
import argparse
import dataclasses
import math
import sys
import numpy as np
from .params import COEFFS, Parameters, ParameterError
from .pressure import JammingError
from .segments import readSegments, SegmentError
from . import flows, protocols, fitcli


def _paramArgs(ap):
    _modelArgs(ap)
    ap.add_argument("-o", "--output", default="-", help="CSV file (default: standard output)")
    ap.add_argument("--png", default=None, help="also plot to this PNG file")


def _modelArgs(ap):
    """--NAME for every Parameters field: the dictionary's entries (params.COEFFS, with their meaning
    and range as help) and the solvent viscosity etaS; defaults those of Parameters."""
    g = ap.add_argument_group("model parameters (defaults: the paper's fit at phi = 0.56)")
    defaults = {f.name: f.default for f in dataclasses.fields(Parameters)}
    for e in COEFFS:
        if e.field:
            g.add_argument(f"--{e.field}", type=float, default=defaults[e.field],
                           help=f"{e.meaning}; {e.allowed}" + (f" [{e.unit}]" if e.unit != "-" else ""))
    g.add_argument("--threeD", action="store_true",
                   help="with --gammaXi: the 3D option (regularisation xiRelaxation3D, docs/threeD.md)")
    g.add_argument("--etaS", type=float, default=defaults["etaS"],
                   help="solvent viscosity (OpenFOAM: the transport model's nu); > 0")


def _flowArgs(ap):
    ap.add_argument("--flow", default="shear", choices=("shear", "planar", "uniaxial"))
    ap.add_argument("--plane", default="xy", help="shear plane 'ij': v_i = gammaDot x_j")
    ap.add_argument("--rotate", nargs=4, type=float, metavar=("AX", "AY", "AZ", "DEG"),
                    help="view the flow in a frame rotated by DEG degrees about axis (AX, AY, AZ)")


def _flow(a):
    fl = flows.byName(a.flow, a.plane)
    if a.rotate:
        fl = flows.rotated(fl, a.rotate[:3], math.radians(a.rotate[3]))
    return fl


def _params(a):
    kw = {f.name: getattr(a, f.name) for f in dataclasses.fields(Parameters)}
    return Parameters(**kw)


def _strain(a):
    if a.log_strain:
        return np.concatenate([[0.0], np.logspace(math.log10(a.strain_max) - 4, math.log10(a.strain_max), a.points - 1)])
    return np.linspace(0.0, a.strain_max, a.points)


def _write(table, path):
    keys = list(table[0].keys())
    out = sys.stdout if path == "-" else open(path, "w")
    out.write(",".join(keys) + "\n")
    for row in table:
        out.write(",".join(repr(float(row[k])) if not isinstance(row[k], (int, np.integer)) else str(row[k])
                           for k in keys) + "\n")
    if out is not sys.stdout:
        out.close()


def _rows(cols, extra=None):
    n = len(cols["strain"])
    keys = list(cols)
    return [{**(extra or {}), **{k: cols[k][i] for k in keys}} for i in range(n)]


def _plot(path, x, ys, xlabel, ylabel, logx=False, logy=False, labels=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for y, lab in zip(ys, labels or [None] * len(ys)):
        ax.plot(x, y, label=lab)
    ax.set(xlabel=xlabel, ylabel=ylabel, xscale="log" if logx else "linear", yscale="log" if logy else "linear")
    if labels:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="shearthickening", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    fc = sub.add_parser("flow-curve", help="steady flow curve, every root of the pressure equation")
    fc.add_argument("--rates", nargs=3, type=float, default=(1e-3, 1e2, 200), metavar=("LO", "HI", "N"),
                    help="reduced rates gammaDot_r, log-spaced")
    _flowArgs(fc)
    rv = sub.add_parser("reversal", help="pre-shear at -gammaDot, then +gammaDot")
    st = sub.add_parser("startup", help="start-up from an isotropic state")
    for s in (rv, st):
        s.add_argument("--rate", nargs="+", type=float, default=[0.01, 0.03, 0.1, 1.0], help="gammaDot_r")
        s.add_argument("--strain-max", type=float, default=2.0 if s is rv else 5.0)
        s.add_argument("--points", type=int, default=500)
        s.add_argument("--log-strain", action="store_true", help="log-spaced strains (plus 0)")
    _flowArgs(st)
    hi = sub.add_parser("history", help="piecewise-constant L(t) from a segments file")
    hi.add_argument("segments", help="file: one line 'duration Lxx Lxy Lxz Lyx Lyy Lyz Lzx Lzy Lzz' per segment")
    hi.add_argument("--points-per-segment", type=int, default=100)
    hi.add_argument("--initial", default="isotropic",
                    help="'isotropic' (trace of steady shear), 'steady' (steady state of the first segment) "
                         "or six numbers 'xx xy xz yy yz zz'")
    for s in (fc, rv, st, hi):
        _paramArgs(s)
    fitcli.addParser(sub, _modelArgs)
    a = ap.parse_args(argv)
    try:
        return _run(a)
    except (ParameterError, SegmentError, JammingError, ValueError) as e:
        print(f"shearthickening {a.cmd}: error: {e}", file=sys.stderr)
        return 2


def _run(a):
    if a.cmd == "fit":
        return fitcli.run(a)
    p = _params(a)
    if a.cmd == "flow-curve":
        lo, hi_, n = a.rates
        if not (0 < lo < hi_) or n < 1 or n != int(n):
            raise ValueError("--rates LO HI N needs 0 < LO < HI and a whole N >= 1")
        rows = protocols.flowCurve(p, np.logspace(math.log10(lo), math.log10(hi_), int(n)), _flow(a))
        _write(rows, a.output)
        if a.png:
            _plot(a.png, [r["gammaDot_r"] for r in rows], [[r["eta_r"] for r in rows]],
                  r"$\dot\gamma_r$", r"$\eta_r$", logx=True, logy=True)
        return 0
    if a.cmd in ("reversal", "startup"):
        if a.points < 2 or a.strain_max <= 0:
            raise ValueError("--points must be >= 2 and --strain-max > 0")
        strain = _strain(a)
        table, curves = [], []
        for r in a.rate:
            if r <= 0:
                raise ValueError(f"--rate {r}: reduced rates must be > 0")
            cols = (protocols.reversal(p, r, strain=strain) if a.cmd == "reversal"
                    else protocols.startup(p, r, _flow(a), strain=strain))
            table += _rows(cols, {"gammaDot_r": r})
            curves.append(cols["eta_r"])
        _write(table, a.output)
        if a.png:
            _plot(a.png, strain, curves, r"strain $\gamma$", r"$\eta_r$", logx=a.log_strain,
                  labels=[rf"$\dot\gamma_r$={r:g}" for r in a.rate])
        return 0
    segs = readSegments(a.segments)
    if a.initial == "isotropic":
        A0 = protocols.isotropicState(p)
    elif a.initial == "steady":
        from .microstructure import steadyState
        A0 = steadyState(segs[0][1], p.phi, p.beta)
    else:
        from .tensors import mat
        try:
            v = [float(w) for w in a.initial.split()]
        except ValueError:
            v = []
        if len(v) != 6:
            raise ValueError("--initial must be 'isotropic', 'steady' or six numbers 'xx xy xz yy yz zz'")
        A0 = mat(v)
    cols = protocols.history(p, segs, A0, a.points_per_segment)
    _write(_rows(cols), a.output)
    if a.png:
        _plot(a.png, cols["time"], [cols["eta_r"]], "time", r"$\eta_r$")
    return 0


if __name__ == "__main__":
    sys.exit(main())
