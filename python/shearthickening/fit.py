"""Fit the model's parameters to rheometer data (bounded least squares, several starts).

Units: the data are dimensional (SI); the model runs in its own reduced units
with etaS (solvent viscosity, given, Pa s) and PiStar (onset stress of
friction, fitted or fixed, Pa), so a measured rate gammaDot is the reduced
rate gammaDot etaS / PiStar and a total viscosity is etaS (1 + eta_r).

Residuals (all dimensionless; one common variance, or with noise levels per data
set, Data.noise, each divided by its level: weights, the variance still fitted):
* steady flow curve under controlled rate, reversal transients, wide-gap
  torque: the log of model over measured (a relative error); at a rate with
  several steady roots (an S-shaped curve) the root nearest the measured
  viscosity in log;
* steady flow curve under controlled stress: the log of the model's rate at the
  imposed stress over the measured rate (the residual in the measured variable,
  so the S's steep part is asked at the right place); of several rates at one
  stress the nearest in log rate (rateAtStress);
* normal-stress differences: (model - measured) over the model's shear stress
  at that rate (an error in N/sigma_xy, finite where N changes sign), on the
  lowest root.
A trial point where the model is shear jammed at a data point (no finite
root) gets the residual JAMMED there: bounded, so the optimiser retreats.

Fit variables (where the least-squares linearisation is made):
log(alpha), log(chi0), log(PiStar), log(beta - 3); phi and phiJ1 as they are,
bounded by (0, 1); xiJ1 as log(xiJ1) (log(xiJ1 - xiJ2) when xiJ2 is fixed);
xiJ2 (phiJ2) as the ratio xiJ2/xiJ1 (phiJ2/phiJ1) in (0, 1). Every point
inside those bounds is a valid Parameters (params.py's ranges), alpha = 0
excepted. Covariance: s^2 (J^T J)^-1 in the fit variables, with J the
residuals' Jacobian at the optimum (central differences) and s^2 = RSS/(m - n);
mapped to the parameters by the delta method, C = D C_x D^T, D = d(param)/dx.
Undetermined: a direction of J below 1e-8 of the largest singular value, or a
fit variable whose deviation is a factor e (log variables) or a quarter of its
range (bounded ones) or more; at bound: within 1e-6 of a bound of its range.
"""
from dataclasses import dataclass, field
import math

import numpy as np
from scipy.optimize import least_squares

from .params import Parameters, ParameterError
from .pressure import JammingError
from . import protocols

KINDS = ("flow", "reversal", "normal", "torque")   # data sets, as Data names them (and --noise)
FITTABLE = ("phi", "alpha", "chi0", "beta", "PiStar", "xiJ1", "xiJ2", "phiJ1", "phiJ2")
# Evaluation limit of each start, per (free parameters + 1); a start that reaches it is
# either far away or wandering on a jammed plateau; only the best one is continued
# (to 200 per parameter). Converging starts take 8 to 35 (3 parameters, the tests' data).
SCREEN = 20
JAMMED = 10.0   # residual where the trial model is jammed (a factor e^10 in viscosity)


class FitError(ValueError):
    """Bad fit request (unknown or conflicting parameter, no data); names the entry."""


@dataclass
class Data:
    """What to fit: any of the readers' results (rheodata) and the wide-gap geometry."""
    flow: object = None          # rheodata.FlowCurve
    reversal: object = None      # rheodata.Reversal
    normal: object = None        # rheodata.NormalStress
    torque: object = None        # rheodata.Torque
    R1: float = None             # wide gap: inner and outer radius [m], height [m]
    R2: float = None
    height: float = None
    noise: dict = field(default_factory=dict)   # KINDS -> noise level (residual units); weights 1/level


# ------------------------------------------------------------ fit variables
def _exp(x):
    """exp that gives inf past the float range (Parameters then rejects the trial point)."""
    return math.exp(x) if x < 709.0 else math.inf


def _encoders(free, start):
    """(name, to_x, from_x(x, values), lo, hi) per free parameter, in decoding order."""
    log = (lambda v, _: math.log(v), lambda x, _: _exp(x), -np.inf, np.inf)
    out = []
    order = [n for n in FITTABLE if n in free]
    for n in order:
        if n in ("alpha", "chi0", "PiStar"):
            enc = log
        elif n == "beta":
            enc = (lambda v, _: math.log(v - 3.0), lambda x, _: 3.0 + _exp(x), -np.inf, np.inf)
        elif n in ("phi",):
            enc = (lambda v, _: v, lambda x, _: x, 0.0, 1.0)
        elif n == "xiJ1":
            if "xiJ2" in free:
                enc = log
            else:
                enc = (lambda v, c: math.log(v - c["xiJ2"]), lambda x, c: c["xiJ2"] + _exp(x),
                       -np.inf, np.inf)
        elif n == "phiJ1":
            lo = 0.0 if "phiJ2" in free else start["phiJ2"]
            enc = (lambda v, _: v, lambda x, _: x, lo, 1.0)
        else:  # xiJ2, phiJ2: fraction of the first jamming point
            first = {"xiJ2": "xiJ1", "phiJ2": "phiJ1"}[n]
            enc = (lambda v, c, f=first: v / c[f], lambda x, c, f=first: x * c[f], 0.0, 1.0)
        out.append((n,) + enc)
    return out


class Problem:
    """Residuals of the data for the free parameters; the rest fixed at `start`."""

    def __init__(self, data, etaS, start, free):
        free = list(dict.fromkeys(free))
        for n in free:
            if n not in FITTABLE:
                raise FitError(f"cannot fit {n!r}: fittable parameters are {', '.join(FITTABLE)}")
        byXi = {"xiJ1", "xiJ2"} & set(free)
        byPhi = {"phiJ1", "phiJ2"} & set(free)
        if byXi and byPhi:
            raise FitError("fit the jamming points either as xiJ1/xiJ2 or as phiJ1/phiJ2, not both")
        if byPhi and (start.get("phiJ1") is None or start.get("phiJ2") is None):
            raise FitError("fitting phiJ1/phiJ2 needs starting values for both (--phiJ1, --phiJ2)")
        if all(x is None for x in (data.flow, data.reversal, data.normal, data.torque)):
            raise FitError("no data: give a flow curve, reversal transients, normal stresses or a torque curve")
        if data.torque is not None and None in (data.R1, data.R2, data.height):
            raise FitError("a torque curve needs the geometry: R1, R2 and height")
        if data.torque is not None and not 0 < data.R1 < data.R2:
            raise FitError(f"R1 = {data.R1}, R2 = {data.R2}: need 0 < R1 < R2")
        for k, v in data.noise.items():
            if k not in KINDS:
                raise FitError(f"noise level for {k!r}: data sets are {', '.join(KINDS)}")
            if getattr(data, k) is None:
                raise FitError(f"noise level for {k}: there are no {k} data")
            if not (math.isfinite(v) and v > 0):
                raise FitError(f"noise level {k}={v}: must be a number > 0")
        self.data, self.etaS, self.free = data, float(etaS), free
        p0 = Parameters(etaS=etaS, **start)   # checks the starting values
        self.start = {k: getattr(p0, k) for k in ("phi", "alpha", "chi0", "beta", "PiStar", "xiJ1", "xiJ2")}
        self.options = {k: getattr(p0, k) for k in ("chiMax", "gammaXi", "ell") if getattr(p0, k, None) is not None}
        if byPhi or (p0.phiJ1 is not None and not byXi):   # xiJ re-derived from phiJ (and beta)
            self.start.update(phiJ1=p0.phiJ1, phiJ2=p0.phiJ2)
            self.start.pop("xiJ1"), self.start.pop("xiJ2")
        self.enc = _encoders(free, self.start)
        self.nEval = 0
        self.kinds = {}   # part name -> data set (KINDS), filled by parts()

    # -- variables
    def values(self, x):
        v = dict(self.start)
        for (n, _, dec, _, _), xi in zip(self.enc, x):
            v[n] = dec(xi, v)
        return v

    def x0(self, values=None):
        v = dict(self.start, **(values or {}))
        return np.array([enc(v[n], v) for n, enc, _, _, _ in self.enc])

    def bounds(self):
        return (np.array([e[3] for e in self.enc], float), np.array([e[4] for e in self.enc], float))

    def params(self, x):
        return Parameters(etaS=self.etaS, **self.values(x), **self.options)

    # -- residuals
    def parts(self, x):
        """{name: (residuals, x-values, measured, model)} per data set; None: invalid parameters."""
        self.nEval += 1
        try:
            p = self.params(x)
        except ParameterError:
            return None
        out = {}
        d = self.data

        def put(name, rm, x, measured):
            out[name] = (rm[0], x, measured, rm[1])
            self.kinds[name] = kind
        kind = "flow"
        if d.flow is not None and d.flow.control == "stress":
            stress = d.flow.rate * d.flow.viscosity
            put("flow curve (imposed stress)", _stressControlResiduals(p, d.flow.rate, d.flow.viscosity),
                stress, d.flow.rate)
        elif d.flow is not None:
            put("flow curve", _flowResiduals(p, d.flow.rate, d.flow.viscosity), d.flow.rate, d.flow.viscosity)
        kind = "reversal"
        if d.reversal is not None:
            res = _reversalResiduals(p, d.reversal)
            for rate, strain, eta, rm in zip(d.reversal.rate, d.reversal.strain, d.reversal.viscosity, res):
                put(f"reversal {rate:g}/s", rm, strain, eta)
        kind = "normal"
        if d.normal is not None:
            for key in ("N1", "N2"):
                N = getattr(d.normal, key)
                if N is not None:
                    put(key, _normalResiduals(p, d.normal.rate, N, key), d.normal.rate, N)
        kind = "torque"
        if d.torque is not None:
            put("torque", _torqueResiduals(p, d), d.torque.Omega, d.torque.torque)
        return out

    def residuals(self, x):
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):   # jammed trial points
            try:
                parts = self.parts(x)
            except np.linalg.LinAlgError:   # rates out of the float range (PiStar -> 0)
                parts = None
        if parts is None:
            return np.full(self.size, JAMMED)
        r = np.concatenate([v[0] / self.data.noise.get(self.kinds[k], 1.0) for k, v in parts.items()])
        return np.where(np.isfinite(r), r, JAMMED)   # e.g. a viscosity <= 0 after a reversal

    @property
    def size(self):
        d = self.data
        n = 0 if d.flow is None else d.flow.rate.size
        n += 0 if d.reversal is None else sum(s.size for s in d.reversal.strain)
        if d.normal is not None:
            n += sum(getattr(d.normal, k).size for k in ("N1", "N2") if getattr(d.normal, k) is not None)
        n += 0 if d.torque is None else d.torque.Omega.size
        return n


U_TABLE = np.logspace(-3.0, 9.0, 1000)   # Pi/PiStar: f = 0 exactly below, 1 - 1e-9 above


def steadyShear(p, gammaDot_r, keys=("eta_r",)):
    """Steady shear observables at the rates: ({key: (N, K)} per root, counts (N,)).

    A single-valued curve is tabulated over U_TABLE (protocols.steadyShearCurve,
    no root finding) and interpolated by a cubic spline in log-log, 1e-9
    relative at 1000 points (measured against the root solve, pytests/test_fit.py),
    constant outside the table, where the model is at its f = 0 or f = 1 plateau;
    an S-shaped or jamming curve goes to the root solve (protocols.steadyShearRoots)."""
    from scipy.interpolate import CubicSpline
    c = protocols.steadyShearCurve(p, U_TABLE)
    g = c["gammaDot_r"]
    if not (np.all(g > 0) and np.all(np.diff(g) > 0)):
        return protocols.steadyShearRoots(p, gammaDot_r, keys)
    lg = np.log(g)
    q = np.clip(np.log(gammaDot_r), lg[0], lg[-1])
    out = {}
    for k in keys:
        y = np.log1p(c[k]) if k == "eta_r" else c[k]
        v = CubicSpline(lg, y)(q)
        out[k] = (np.expm1(v) if k == "eta_r" else v)[:, None]
    return out, np.ones(q.size, int)


def rateAtStress(p, stress_r):
    """Steady shear rates at imposed reduced stresses stress_r = sigma_xy/PiStar (solvent
    included): ({"gammaDot_r": (N, K)} per root, ascending, NaN-padded; counts (N,)).

    From the same Pi-parametrised table as steadyShear: sigma(u) and gammaDot(u)
    are explicit in u = Pi/PiStar, so the rates at a stress are the roots u of
    sigma(u) = stress (on an S-shaped curve the rate at one stress is still one
    number for this model, sigma growing with u; the roots are searched in general).
    Where sigma is monotonic in u: a cubic spline of log rate over log stress;
    below the table (f = 0) and above it (f = 1 - 1e-9) the viscosity is constant.
    A stress above the largest the model reaches before it jams has no root."""
    from scipy.interpolate import CubicSpline
    c = protocols.steadyShearCurve(p, U_TABLE)
    g, fin = c["gammaDot_r"], np.isfinite(c["eta_r"]) & (c["gammaDot_r"] > 0)
    t = np.log(np.asarray(stress_r, float))
    if not fin.any():
        return {"gammaDot_r": np.full((t.size, 1), np.nan)}, np.zeros(t.size, int)
    lu = np.log(U_TABLE[fin])
    lg = np.log(g[fin])
    ls = lg + np.log1p(c["eta_r"][fin])
    jammed = not fin[-1]
    if np.all(np.diff(ls) > 0) and np.all(fin[:np.count_nonzero(fin)]):
        q = CubicSpline(ls, lg)(np.clip(t, ls[0], ls[-1]))
        q = np.where(t < ls[0], t - (ls[0] - lg[0]), q)
        q = np.where(t > ls[-1], t - (ls[-1] - lg[-1]), q)
        counts = np.where(jammed & (t > ls[-1]), 0, 1)
        return {"gammaDot_r": np.where(counts > 0, np.exp(q), np.nan)[:, None]}, counts
    sS, sG = CubicSpline(lu, ls), CubicSpline(lu, lg)
    roots = []
    for ti in t:
        u = sS.solve(ti, extrapolate=False)
        u = u[np.isfinite(u)]
        r = list(np.exp(sG(u)))
        if ti < ls[0]:
            r.insert(0, math.exp(ti - (ls[0] - lg[0])))
        if ti > ls[-1] and not jammed:
            r.append(math.exp(ti - (ls[-1] - lg[-1])))
        roots.append(r)
    K = max(1, max(len(r) for r in roots))
    out = np.full((t.size, K), np.nan)
    for i, r in enumerate(roots):
        out[i, :len(r)] = r
    return {"gammaDot_r": out}, np.array([len(r) for r in roots])


def _nearestRoot(logModel, logData):
    """Per rate, the root whose log viscosity is nearest the data; NaN where none."""
    d = np.where(np.isnan(logModel), np.inf, np.abs(logModel - logData[:, None]))
    k = np.argmin(d, axis=1)
    return np.take_along_axis(logModel, k[:, None], axis=1)[:, 0], k


def _stressControlResiduals(p, rate, eta):
    """Imposed stress, measured rate: log(model rate / measured rate) at the imposed
    stress; of several rates at that stress the nearest in log rate."""
    obs, counts = rateAtStress(p, rate * eta / p.PiStar)
    logModel = np.log(obs["gammaDot_r"] * p.PiStar / p.etaS)
    m, _ = _nearestRoot(logModel, np.log(rate))
    r = np.where(counts > 0, m - np.log(rate), JAMMED)
    return r, np.exp(m)


def _flowResiduals(p, rate, eta):
    obs, counts = steadyShear(p, rate * p.etaS / p.PiStar)
    logModel = np.log(p.etaS * (1.0 + obs["eta_r"]))
    m, _ = _nearestRoot(logModel, np.log(eta))
    r = np.where(counts > 0, m - np.log(eta), JAMMED)
    return r, np.exp(m)


def _reversalResiduals(p, rev):
    """Residuals per rate of the reversal data (one pressure solve for all of them)."""
    try:
        cols = protocols.reversals(p, rev.rate * p.etaS / p.PiStar, rev.strain)
    except JammingError:
        return [(np.full(s.size, JAMMED), np.full(s.size, np.nan)) for s in rev.strain]
    out = []
    for c, eta in zip(cols, rev.viscosity):
        model = p.etaS * (1.0 + c["eta_r"])
        with np.errstate(invalid="ignore", divide="ignore"):
            out.append((np.where(model > 0, np.log(model / eta), JAMMED), model))
    return out


def _normalResiduals(p, rate, N, key):
    obs, counts = steadyShear(p, rate * p.etaS / p.PiStar, ("eta_r", f"{key}_ratio"))
    k = np.zeros(rate.size, int)  # lowest root (the branch reached by raising the rate)
    eta_r = obs["eta_r"][np.arange(rate.size), k]
    ratio = obs[f"{key}_ratio"][np.arange(rate.size), k]
    tau = p.etaS * rate * (1.0 + eta_r)
    model = ratio * p.etaS * rate * eta_r
    r = np.where(counts > 0, (model - N) / tau, JAMMED)
    return r, model


def _torqueResiduals(p, d):
    from .spatial import wideGapTorque
    try:
        T = wideGapTorque(p, d.torque.Omega, d.R1, d.R2, d.height)
    except ValueError:   # S-shaped or jammed flow curve: no steady wide-gap solution
        return np.full(d.torque.Omega.size, JAMMED), np.full(d.torque.Omega.size, np.nan)
    return np.log(T / d.torque.torque), T


# ------------------------------------------------------------ the fit
@dataclass
class Result:
    params: Parameters
    free: list
    values: dict                 # every parameter (free and fixed)
    std: dict                    # free: one standard deviation (delta method)
    corr: np.ndarray             # correlations of the free parameters
    stdFit: dict                 # free: standard deviation of its fit variable
    cost: float                  # sum of squared residuals
    s2: float                    # residual variance RSS/(m - n)
    dof: int
    starts: list                 # per start: start values, final cost, status
    parts: dict                  # per data set: residuals, x, measured, model
    undetermined: list = field(default_factory=list)   # parameters the data do not fix
    atBound: list = field(default_factory=list)        # parameters at the edge of their range
    noise: dict = field(default_factory=dict)          # part name -> stated noise level or None
    nEval: int = 0
    seconds: float = 0.0


def stressRange(data):
    """Smallest and largest shear stress in the data [Pa] (the span PiStar is drawn from)."""
    s = []
    if data.flow is not None:
        s.append(data.flow.rate * data.flow.viscosity)
    if data.reversal is not None:
        s += [r * e for r, e in zip(data.reversal.rate, data.reversal.viscosity)]
    if data.torque is not None and data.R1 and data.height:
        s.append(data.torque.torque / (2 * math.pi * data.R1 ** 2 * data.height))
    if not s:
        return None
    s = np.concatenate(s)
    return float(s.min()), float(s.max())


def stressScale(data):
    """A starting PiStar [Pa]: the geometric mean of the data's stress range (1 without data)."""
    r = stressRange(data)
    return 1.0 if r is None else math.sqrt(r[0] * r[1])


def _draw(problem, rng, dataStress):
    """A random start around the starting values (log spread for scales)."""
    v = dict(problem.start)
    for n, enc, dec, lo, hi in problem.enc:
        if n == "PiStar" and dataStress is not None:
            v[n] = math.exp(rng.uniform(math.log(dataStress[0]), math.log(dataStress[1])))
        elif n in ("alpha", "chi0"):
            v[n] = problem.start[n] * 10.0 ** rng.uniform(-1, 1)
        elif n == "beta":
            v[n] = 3.0 + (problem.start[n] - 3.0) * 10.0 ** rng.uniform(-1, 1)
        elif n in ("phi", "phiJ1"):
            lo = max(lo, problem.start[n] - 0.05)
            v[n] = rng.uniform(lo, min(hi, problem.start[n] + 0.05))
        elif n == "xiJ1":
            v[n] = problem.start[n] * rng.uniform(0.95, 1.1)
        else:   # second jamming point as a fraction of the first
            first = {"xiJ2": "xiJ1", "phiJ2": "phiJ1"}[n]
            v[n] = v[first] * rng.uniform(0.8, 0.97)
    return problem.x0(v)


def _jacobian(fun, x, r0, lo, hi, h=1e-5):
    """Central differences (one-sided next to a bound)."""
    J = np.empty((r0.size, x.size))
    for j in range(x.size):
        e = np.zeros_like(x)
        e[j] = h * max(1.0, abs(x[j])) if not np.isfinite(lo[j]) else h * max(1e-3, abs(x[j]))
        up, dn = x + e, x - e
        if up[j] >= hi[j]:
            J[:, j] = (r0 - fun(dn)) / e[j]
        elif dn[j] <= lo[j]:
            J[:, j] = (fun(up) - r0) / e[j]
        else:
            J[:, j] = (fun(up) - fun(dn)) / (2 * e[j])
    return J


def fit(data, etaS, free, start=None, nStarts=8, seed=0):
    """Least-squares fit of the free parameters; start: starting/fixed values (paper's by default;
    PiStar: the geometric mean of the data's stresses).

    Returns a Result (best of nStarts starts: the given start and nStarts - 1
    random ones, seeded)."""
    import time
    t0 = time.perf_counter()
    start = dict(start or {})
    start.setdefault("PiStar", stressScale(data))
    problem = Problem(data, etaS, start, free)
    if not problem.free:
        raise FitError("nothing to fit: name at least one parameter (--fit alpha,chi0,...)")
    m, n = problem.size, len(problem.free)
    if m <= n:
        raise FitError(f"{m} data points for {n} parameters: need more points than parameters")
    lo, hi = problem.bounds()
    margin = np.where(np.isfinite(hi - lo), 1e-9 * (hi - lo), 0.0)
    stress = stressRange(data)
    rng = np.random.default_rng(seed)
    starts, best = [], None
    for k in range(nStarts):
        x0 = problem.x0() if k == 0 else None
        for _ in range(50):   # a start where the model is jammed at the data gives no gradient
            x0 = x0 if x0 is not None else _draw(problem, rng, stress)
            x0 = np.clip(x0, lo + margin, hi - margin)   # trf starts strictly inside
            if not np.any(problem.residuals(x0) == JAMMED):
                break
            x0 = None
        if x0 is None:
            starts.append({"start": None, "cost": None, "status": "no start without jamming found"})
            continue
        sol = least_squares(problem.residuals, x0, bounds=(lo, hi), method="trf", x_scale="jac",
                            xtol=1e-10, ftol=1e-12, gtol=1e-10, max_nfev=SCREEN * (n + 1))
        starts.append({"start": {k_: float(v) for k_, v in problem.values(x0).items()},
                       "cost": float(2 * sol.cost), "status": sol.message, "nfev": int(sol.nfev)})
        if best is None or sol.cost < best.cost:
            best, bestStart = sol, starts[-1]
    if best is None:
        raise FitError("every start is shear jammed at the data: give starting values (--xiJ1, ...) "
                       "that reproduce the data's low-rate viscosity")
    if best.status == 0:   # the best start stopped at the screening limit: carry it on
        best = least_squares(problem.residuals, best.x, bounds=(lo, hi), method="trf", x_scale="jac",
                             xtol=1e-10, ftol=1e-12, gtol=1e-10, max_nfev=200 * (n + 1))
        bestStart.update(cost=float(2 * best.cost), status="continued: " + best.message,
                         nfev=bestStart["nfev"] + int(best.nfev))
    x = best.x
    r = problem.residuals(x)
    J = _jacobian(problem.residuals, x, r, lo, hi)
    rss = float(r @ r)
    s2 = rss / (m - n)
    U, sv, Vt = np.linalg.svd(J, full_matrices=False)
    tiny = sv < 1e-8 * sv[0]
    inv = np.where(tiny, 0.0, 1.0 / np.where(tiny, 1.0, sv) ** 2)
    Cx = s2 * (Vt.T * inv) @ Vt
    undetermined = {problem.free[int(np.argmax(np.abs(Vt[i])))] for i in np.nonzero(tiny)[0]}
    # a fit variable whose deviation spans its natural scale is not fixed by the data
    # either: a factor e for a log variable, a quarter of a bounded range
    width = np.where(np.isfinite(hi - lo), 0.25 * (hi - lo), 1.0)
    undetermined |= {k for i, k in enumerate(problem.free) if not math.sqrt(Cx[i, i]) < width[i]}
    undetermined = [k for k in problem.free if k in undetermined]
    edge = 1e-6 * np.where(np.isfinite(hi - lo), hi - lo, 1.0)
    atBound = [k for i, k in enumerate(problem.free) if x[i] - lo[i] < edge[i] or hi[i] - x[i] < edge[i]]
    # delta method: D = d(param)/dx by differencing the decoder
    v0 = problem.values(x)
    D = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1e-7 * max(1.0, abs(x[j]))
        vp, vm = problem.values(x + e), problem.values(x - e)
        D[:, j] = [(vp[k] - vm[k]) / (2 * e[j]) for k in problem.free]
    C = D @ Cx @ D.T
    sd = np.sqrt(np.diag(C))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = C / np.outer(sd, sd)
    std = {k: (math.inf if k in undetermined else float(s)) for k, s in zip(problem.free, sd)}
    return Result(params=problem.params(x), free=problem.free, values={k: float(v) for k, v in v0.items()},
                  std=std, corr=corr, stdFit={k: float(math.sqrt(Cx[i, i])) for i, k in enumerate(problem.free)},
                  cost=rss, s2=s2, dof=m - n, starts=starts, parts=problem.parts(x),
                  undetermined=undetermined, atBound=atBound,
                  noise={k: data.noise.get(v) for k, v in problem.kinds.items()},
                  nEval=problem.nEval, seconds=time.perf_counter() - t0)
