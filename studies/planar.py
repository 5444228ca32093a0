"""2D (planar) case studies: copy a 2D tutorial with entries changed, run it
serial or on MPI ranks, and read what a convergence study needs: the force
on a patch over time, the largest velocity, where the ill-posedness
diagnostic fired, whether and when the run diverged; then steady values
and the observed order of a quantity under refinement.

    from studies import planar
    case = planar.copy("cavityRegularised", "/tmp/c20", n=20, deltaT=0.2, endTime=40)
    planar.run(case)
    t, F = planar.force(case, "lidForce")

Used by the cavity study (cavity.py, studies/cavity/cavity_convergence.py) and
the cavity tests; any 2D tutorial whose blockMeshDict has an entry `n` (cells per
unit length or side) and forces / fieldMinMax function objects works the same way.
"""
import re
import time
from pathlib import Path

import numpy as np

from shearthickening import foamcase
from studies import CASES
from shearthickening.foamcase import addCoeff, copyCase, setEntries
from shearthickening.params import NUMERICS_ENTRIES

COEFFS = "constant/turbulenceProperties"


def copy(tutorial, dest, n=None, deltaT=None, endTime=None, writeInterval=None, np_=1, coeffs=None,
         entries=None):
    """Copy cases/<tutorial> to dest and set n (blockMeshDict), the run's times,
    shearThickeningCoeffs entries (value None removes one) and any {file: {key: value}}."""
    case = copyCase(CASES / tutorial, dest)
    e = dict(entries or {})
    if n is not None:
        e.setdefault("system/blockMeshDict", {})["n"] = int(n)
    cd = {k: float(v) for k, v in (("deltaT", deltaT), ("endTime", endTime), ("writeInterval", writeInterval))
          if v is not None}
    if cd:
        e.setdefault("system/controlDict", {}).update(cd)
    numerics = {k: v for k, v in (coeffs or {}).items() if k in NUMERICS_ENTRIES}   # into numerics { }
    coeffs = {k: v for k, v in (coeffs or {}).items() if k not in numerics}
    if coeffs:
        e.setdefault(COEFFS, {}).update({f"laminar/shearThickeningCoeffs/{k}": v for k, v in coeffs.items()})
    if np_ > 1:
        e.setdefault("system/decomposeParDict", {}).update({"numberOfSubdomains": int(np_),
                                                             "coeffs/n": f"({int(np_)} 1 1)"})
    for f, entries_ in e.items():
        setEntries(case / f, entries_)
    if numerics:
        addCoeff(case / COEFFS, "numerics { " + " ".join(f"{k} {v};" for k, v in numerics.items()) + " }")
    return case


def run(case, np_=1, timeout=3600, nice=10):
    """blockMesh and pimpleFoam (decomposed on np_ ranks, then reconstructed).
    Returns (returncode of pimpleFoam, its wall seconds); a failed run is not an
    exception here (a diverging case is a result)."""
    case = Path(case)
    foamcase.run("blockMesh > log.blockMesh 2>&1", case, timeout=timeout)
    solver = "pimpleFoam"
    if np_ > 1:
        foamcase.run("decomposePar -force > log.decomposePar 2>&1", case, timeout=timeout)
        solver = f"mpirun --allow-run-as-root --oversubscribe -np {int(np_)} pimpleFoam -parallel"
    t0 = time.perf_counter()
    r = foamcase.run(f"nice -n {int(nice)} {solver} > log.pimpleFoam 2>&1", case, check=False, timeout=timeout)
    wall = time.perf_counter() - t0
    if np_ > 1 and r.returncode == 0:
        foamcase.run("reconstructPar > log.reconstructPar 2>&1", case, timeout=timeout)
    return r.returncode, wall


def resume(case, endTime, deltaT=None, timeout=3600, nice=10):
    """Continue a serial run from its latest written time to endTime, at a new deltaT if given
    (the balanced split's steady state does not depend on it); each continuation logs to its own
    file, log.pimpleFoam.resume, log.pimpleFoam.resume2, ..."""
    case = Path(case)
    e = {"endTime": float(endTime), "startFrom": "latestTime"}
    if deltaT is not None:
        e["deltaT"] = float(deltaT)
    setEntries(case / "system" / "controlDict", e)
    k = len(logs(case))
    log = "log.pimpleFoam.resume" + (str(k) if k > 1 else "")
    r = foamcase.run(f"nice -n {int(nice)} pimpleFoam > {log} 2>&1", case, check=False, timeout=timeout)
    return r.returncode


def logs(case):
    """pimpleFoam's logs of a run in the order they were written (the run, then its continuations)."""
    case = Path(case)
    more = sorted(case.glob("log.pimpleFoam.resume*"), key=lambda f: int(f.name[21:] or 1))
    return [f for f in [case / "log.pimpleFoam", *more] if f.exists()]


def outerIterations(case):
    """(time, outer iterations) of every time step over the run and its continuations (a step at
    the cap of nOuterCorrectors counts as the cap: its velocity is not converged to the tolerance)."""
    out = {}
    for f in logs(case):
        for t, k in re.findall(r"^Time = ([0-9.e+-]+)\n.*?PIMPLE: (?:converged in|not converged within) (\d+)",
                               f.read_text(), flags=re.M | re.S):
            out[float(t)] = int(k)
    t = np.array(sorted(out))
    return t, np.array([out[x] for x in t])


def _rows(path):
    """Numbers of a function-object .dat file; words (field names) dropped."""
    out = []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        w = line.replace("(", " ").replace(")", " ").split()
        out.append([float(x) for x in w if not re.match(r"^[A-Za-z]", x)])
    n = min(len(r) for r in out)
    return np.array([r[:n] for r in out])


def force(case, fo="lidForce"):
    """(times, total force vectors) of a forces function object over the run."""
    d = _series(case, fo, "force.dat")
    return d[:, 0], d[:, 1:4]


def _series(case, fo, file):
    parts = sorted((Path(case) / "postProcessing" / fo).iterdir(), key=lambda p: float(p.name))
    d = np.vstack([_rows(p / file) for p in parts])
    _, idx = np.unique(d[:, 0], return_index=True)
    return d[idx]


def umax(case, fo="Umax"):
    """(times, largest |U|) of a fieldMinMax function object (mode magnitude)."""
    d = _series(case, fo, "fieldMinMax.dat")
    return d[:, 0], d[:, 5]   # time, min, min location (3), max


def diagnostic(case, uRef, factor=10.0):
    """What a run did: the first ill-posedness warning (time, cells, smallest stiffness),
    the most cells flagged in one check, the time |U| first exceeded factor*uRef, the fatal
    message (if any) and the last time."""
    log = (Path(case) / "log.pimpleFoam").read_text()
    ill = re.search(r"negative in (\d+) cells at time ([0-9.e+-]+)", log)
    counts = [(int(a), int(b), float(q)) for a, b, q in
              re.findall(r"ill-posed in (\d+) of (\d+) cells; smallest mode stiffness ([-0-9.e+]+)", log)]
    fatal = re.search(r"--> FOAM FATAL (?:IO )?ERROR[^\n]*\n\s*(.+)", log)
    fpe = "sigFpe::sigHandler" in log
    t, u = umax(case)
    big = np.flatnonzero(u > factor * uRef)
    return {"illPosedAt": float(ill.group(2)) if ill else None,
            "illPosedCells": int(ill.group(1)) if ill else None,
            "illPosedMost": max(counts) if counts else None,   # (cells, of cells, smallest stiffness)
            "blowUpAt": float(t[big[0]]) if big.size else None,
            "fatal": (fatal.group(1).strip() if fatal else ("floating-point exception" if fpe else None)),
            "lastTime": float(t[-1]), "UmaxEnd": float(u[-1])}


def steady(t, q, window):
    """Last value of q(t) and its relative change over the last `window` of time."""
    i = np.searchsorted(t, t[-1] - window)
    return float(q[-1]), float(abs(q[-1] - q[i]) / max(abs(q[-1]), 1e-300))


def observedOrder(q, r=None, n=None):
    """Order p and Richardson value from three values on meshes refined by r each,
    or of n cells across (any ratios): q = Q + C n^-p through the three; (nan, nan)
    where the differences change sign or their ratio fits no order in (0.001, 50) (not
    in the asymptotic range).  With unequal refinement ratios the second difference may
    be the larger at a positive order (18/24/36 at p < 1: ln(4/3) < ln(3/2)), so the
    ratio of the differences, not their sizes, decides.
    A time step halved each time is r = 2 (n = 1/deltaT)."""
    n = np.asarray(n if n is not None else (1.0, r, r * r), float)
    d1, d2 = q[0] - q[1], q[1] - q[2]
    if d1 * d2 <= 0:
        return np.nan, np.nan   # not in the asymptotic range

    def ratio(p):   # (q1 - q2) / (q2 - q3) of the model, rising with p
        h = n ** -p
        return (h[0] - h[1]) / (h[1] - h[2])
    lo, hi = 1e-3, 50.0
    if not ratio(lo) < d1 / d2 < ratio(hi):
        return np.nan, np.nan
    for _ in range(200):   # bisection: ratio is monotone in p
        p = 0.5 * (lo + hi)
        lo, hi = (p, hi) if ratio(p) < d1 / d2 else (lo, p)
    h = n ** -p
    return p, q[2] - d2 * h[2] / (h[1] - h[2])


def fixedOrderFit(n, q, p=2.0):
    """Least-squares fit q = Q + C n^-p at a given order p (the scheme's): Q, C and the residuals
    relative to |Q|, one per mesh."""
    n, q = np.asarray(n, float), np.asarray(q, float)
    M = np.stack([np.ones_like(n), n ** -p], axis=1)
    (Q, C), *_ = np.linalg.lstsq(M, q, rcond=None)
    return Q, C, (q - M @ (Q, C)) / abs(Q)


def fittedOrder(n, q, sigma=None):
    """Least-squares fit q = Q + C n^-p with the order p free, over any number of meshes of n cells
    across (Eca & Hoekstra, J. Comput. Phys. 262, 2014: the estimate for values that scatter about
    the asymptotic behaviour, where triplets give no order): (p, Q), their standard errors from the
    fit's covariance, and the rms residual relative to |Q|; nan where the values do not fix an
    order between 0.1 and 20 (the fit ends on a bound). sigma: the scatter expected of each value
    (relative), for a weighted fit (e.g. n^-2 where the scatter shrinks like the smooth error).
    ValueError for fewer than 4 values: 3 fit the three parameters exactly, with no residual to
    give their errors (curve_fit's covariance is then infinite)."""
    from scipy.optimize import curve_fit
    n, q = np.asarray(n, float), np.asarray(q, float)
    if len(n) < 4:
        raise ValueError(f"fittedOrder: a fit of Q + C n^-p with the order free needs 4 values or more, not {len(n)}")
    model = lambda m, Q, C, p: Q + C * m ** -p   # noqa: E731
    lo, hi = 0.1, 20.0
    try:
        x, cov = curve_fit(model, n, q, p0=(q[np.argmax(n)], (q[np.argmin(n)] - q[np.argmax(n)]) * n.min() ** 2, 2.0),
                           bounds=([-np.inf, -np.inf, lo], [np.inf, np.inf, hi]), sigma=sigma)
    except RuntimeError:   # no minimum found: the values fix no order either
        x = np.full(3, np.nan)
    if not lo * 1.001 < x[2] < hi * 0.999:
        return (np.nan, np.nan), (np.nan, np.nan), np.nan
    err = np.sqrt(np.diag(cov))
    res = q - model(n, *x)
    return (x[2], x[0]), (err[2], err[0]), float(np.sqrt(np.mean(res ** 2)) / abs(x[0]))


def _powerFit(n, q, w, orders):
    """Weighted least-squares fit q = Q + sum_k C_k n^-p_k (orders fixed, or None: one term with
    p free): (Q, p or nan, the fit at n, the standard deviation of the fit), the deviation as
    Eca & Hoekstra (2014) define it, sqrt(N sum w r^2 / (N - parameters)), weights summing to 1."""
    from scipy.optimize import least_squares
    sw = np.sqrt(w)
    if orders is None:
        model = lambda x: x[0] + x[1] * n ** -x[2]   # noqa: E731
        x0 = (q[np.argmax(n)], (q[np.argmin(n)] - q[np.argmax(n)]) * n.min() ** 2, 2.0)
        x = least_squares(lambda x: sw * (model(x) - q), x0, bounds=([-np.inf, -np.inf, 0.05], [np.inf, np.inf, 20.0])).x
        fit, k, p = model(x), 3, x[2]
    else:
        M = np.stack([np.ones_like(n)] + [n ** -o for o in orders], axis=1)
        x = np.linalg.lstsq(M * sw[:, None], q * sw, rcond=None)[0]
        fit, k, p = M @ x, M.shape[1], np.nan
    return x[0], p, fit, float(np.sqrt(len(n) * np.sum(w * (q - fit) ** 2) / (len(n) - k)))


def uncertainty(n, q):
    """Numerical uncertainty of each value q_i on meshes of n_i cells across from a grid-refinement
    study whose values scatter about the asymptotic behaviour, after Eca & Hoekstra (J. Comput. Phys.
    262, 2014, section 4): fit Q + C n^-p (order free) unweighted and weighted by n (the finer
    meshes), keep the one with the smaller standard deviation s; if 0.5 <= p < 2.1, that fit, else
    (simplified: the paper chooses among fixed-order fits of orders 1 and 2) the fit at the scheme's
    order 2, Q + C n^-2, unweighted or weighted, whichever has the smaller s; error estimate
    e_i = |fit_i - Q|; data range D = (max q - min q) / (N - 1); safety factor 1.25 where
    0.5 <= p < 2.1 and s < D, else 3; U_i = Fs e_i + s + |q_i - fit_i| where s < D, else
    3 s / D (e_i + s + |q_i - fit_i|). Returns (U per mesh, p, Q, s, D, Fs). ValueError for fewer than
    4 meshes: the free-order fit's deviation divides by N - 3."""
    n, q = np.asarray(n, float), np.asarray(q, float)
    if len(n) < 4:
        raise ValueError(f"uncertainty: the Eca & Hoekstra procedure needs 4 meshes or more, not {len(n)}")
    w = n / n.sum()
    fits = [min((_powerFit(n, q, wt, o) for wt in (np.full_like(n, 1 / len(n)), w)), key=lambda f: f[3])
            for o in (None, (2.0,))]
    p = fits[0][1]
    ok = 0.5 <= p < 2.1
    Q, _, fit, s = fits[0] if ok else fits[1]
    D = (q.max() - q.min()) / (len(n) - 1)
    e = np.abs(fit - Q)
    Fs = 1.25 if ok and s < D else 3.0
    U = Fs * e + s + np.abs(q - fit) if s < D else 3 * s / D * (e + s + np.abs(q - fit))
    return U, p, Q, s, D, Fs


def zigzag(q):
    """The rms amplitude of the part of q (values on consecutive, equally spaced meshes) that changes
    irregularly from one mesh to the next, from its second differences: for independent deviations of
    rms a the second difference has rms sqrt(6) a, while a smooth part's is of the order of the
    mesh spacing squared times its curvature (subtract a smooth fit first to remove even that)."""
    return float(np.sqrt(np.mean(np.diff(np.asarray(q, float), 2) ** 2) / 6))


def aitken(t, q, dt, last=False):
    """Steady value of a monotone exponential approach from q at t_end - 2 dt, t_end - dt, t_end
    (Aitken's delta-squared); q itself where it did not change. Where the approach is not monotone
    (the two differences change sign: an oscillation, planar.dampedLimit's case; or do not shrink)
    there is no such value: NaN, or with last the last value (the cavity's tables, cavity.settling,
    whose 'left to it' then reads 0)."""
    i = [int(np.argmin(abs(t - (t[-1] - k * dt)))) for k in (2, 1, 0)]
    a, b, c = (float(q[k]) for k in i)
    d1, d2 = b - a, c - b
    if d1 == 0 and d2 == 0:
        return c
    if d1 == 0 or d1 * d2 <= 0 or abs(d2) >= abs(d1):
        return c if last else float("nan")
    return c - d2 * d2 / (d2 - d1)


def dampedLimit(t, q, t0, t1):
    """Steady value of an approach that may oscillate: least squares q = L + e^{-a (t - t1)} (B cos w t
    + C sin w t) over t0 <= t <= t1 (w = 0: a monotone exponential, where aitken works too).  The model
    is linear in L, B, C, so those are solved for exactly on a grid of (a, w) and the best pair refined
    (variable projection: no starting guess for the amplitudes).  Returns (L, a, period, rms residual
    relative to |L|); period inf for a monotone approach, a may come out <= 0 (not decaying: then L
    means nothing)."""
    from scipy.optimize import minimize
    s = (t >= t0) & (t <= t1)
    tt, qq = np.asarray(t, float)[s], np.asarray(q, float)[s]
    if tt.size < 8:
        raise ValueError(f"dampedLimit: {tt.size} values in [{t0:g}, {t1:g}], need at least 8")
    scale, x = qq[-1], tt - t1

    def solve(a, w):   # the amplitudes (L, B, C) and the residual at fixed decay rate and frequency
        e = np.exp(-a * x)
        A = np.column_stack([np.ones_like(x), e * np.cos(w * tt), e * np.sin(w * tt)] if w > 0
                            else [np.ones_like(x), e])
        c, *_ = np.linalg.lstsq(A, qq / scale, rcond=None)
        return c, float(np.sqrt(np.mean((A @ c - qq / scale) ** 2)))
    span = tt[-1] - tt[0]
    rates = np.log([1.05, 1.3, 2, 4, 10, 30]) / 20   # decay per 20 time units 0.95 .. 0.03
    freqs = [0.0] + list(2 * np.pi / np.geomspace(2 * span / tt.size * 4, 4 * span, 24))
    best = min(((a, w) for a in rates for w in freqs), key=lambda p: solve(*p)[1])
    if best[1] == 0:
        r = minimize(lambda p: solve(p[0], 0.0)[1], [best[0]], method="Nelder-Mead",
                     options=dict(xatol=1e-10, fatol=1e-16, maxiter=2000))
        a, w = float(r.x[0]), 0.0
    else:
        r = minimize(lambda p: solve(*p)[1], list(best), method="Nelder-Mead",
                     options=dict(xatol=1e-10, fatol=1e-16, maxiter=4000))
        a, w = float(r.x[0]), abs(float(r.x[1]))
    c, rms = solve(a, w)
    return float(c[0] * scale), a, (2 * np.pi / w if w > 0 else np.inf), float(rms * abs(scale / (c[0] * scale)))


def finished(case, end):
    """Whether a run in case has reached t = end (its lid force file says so)."""
    try:
        t, _ = force(case)
    except (FileNotFoundError, ValueError, StopIteration):
        return False
    return bool(t.size) and t[-1] >= end * (1 - 1e-9)


def secondsPerStep(case, upTo=None):
    """pimpleFoam's ExecutionTime (CPU seconds) per time step of a run (of its steps to t = upTo)."""
    log = (Path(case) / "log.pimpleFoam").read_text()
    if upTo is not None:   # the log up to the step that ends at upTo
        end = re.search(rf"^Time = {float(upTo):g}\n.*?^ExecutionTime[^\n]*\n", log, flags=re.M | re.S)
        log = log[:end.end()] if end else log
    ex = re.findall(r"ExecutionTime = ([0-9.e+]+) s", log)
    return float(ex[-1]) / max(len(ex), 1) if ex else float("nan")


def cpuSeconds(case):
    """pimpleFoam's CPU seconds over a run and its continuations (the last ExecutionTime of each log)."""
    ex = [re.findall(r"ExecutionTime = ([0-9.e+]+) s", f.read_text()) for f in logs(case)]
    return sum(float(e[-1]) for e in ex if e)
