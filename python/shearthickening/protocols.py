"""Protocols: steady flow curve, start-up, reversal, and any piecewise-constant L(t).

The microstructure is rate independent: for a given flow shape it depends on
the strain only, so it is computed once per protocol and reused for every rate.
So is the regularised model's xi (it relaxes over a strain, gammaXi): with
p.gammaXi set every protocol carries it as a state beside A.
"""
import numpy as np
from .local import (modelSplit, modelXi, jammingPoint, contactStiffness, particleStress, frictionFraction,
                    particlePressure)
from .microstructure import steadyState, propagate, propagateXi, operatorXi
from .pressure import solvePi, followBranch
from .tensors import ddot, trace, vec, mat as _mat
from . import flows as _flows

SIGMA_COLS = [f"Sigma_{c}" for c in ("xx", "xy", "xz", "yy", "yz", "zz")]
NN_COLS = [f"nn_{c}" for c in ("xx", "xy", "xz", "yy", "yz", "zz")]


def xiOptions(p):
    """(width, quadratic) of operatorXi/propagateXi for the model of p."""
    return (p.splitWidth, True) if p.threeD else (0.0, False)


def evaluate(A, L, Pi, p, flow=None, xi=None):
    """Every observable of states A (N,3,3) under gradients L (3x3 or N,3,3) at pressures Pi
    (xi: the regularised model's state; None: xi_inst)."""
    L = np.broadcast_to(np.asarray(L, float), A.shape)
    E = 0.5 * (L + np.swapaxes(L, -1, -2))
    Ec, _ = modelSplit(E, p)
    if xi is None:
        xi = modelXi(A, Ec, p)
    xi = np.broadcast_to(np.asarray(xi, float), A.shape[:-2])
    f = frictionFraction(Pi, p.PiStar)
    chi = contactStiffness(xi, jammingPoint(f, p), p)
    Sigma = particleStress(A, E, Ec, chi, p)
    EE = ddot(E, E)
    diss = ddot(Sigma, E)
    out = {
        "xi": xi, "f": f, "chi": chi, "Pi": np.asarray(Pi, float),
        # frame-invariant reduced viscosity; equals Sigma_xy/(etaS gammaDot) in simple shear
        "eta_r": np.divide(diss, 2 * p.etaS * EE, out=np.zeros_like(diss), where=EE > 0),
        "Pi_over_PiStar": np.asarray(Pi, float) / p.PiStar,
        "xi_over_xiJ1": xi / p.xiJ1,
        "Sigma": Sigma, "A": A,
    }
    if flow is not None and flow.frame is not None:
        i, j, k = flow.frame
        S, Af = Sigma, A
        if flow.R is not None:  # observables in the flow's own axes
            S = flow.R.T @ Sigma @ flow.R
            Af = flow.R.T @ A @ flow.R
        sxy = S[..., i, j]
        out["N1_ratio"] = _byShear(S[..., i, i] - S[..., j, j], sxy)
        out["N2_ratio"] = _byShear(S[..., j, j] - S[..., k, k], sxy)
        trA = trace(Af)  # zero only for an empty microstructure, whose anisotropy is reported as 0
        out["A_xy_over_trA"] = np.divide(Af[..., i, j], trA, out=np.zeros_like(trA), where=trA != 0)
    return out


def _byShear(N, sxy):
    """A normal-stress difference over the shear stress; NaN where the shear stress is zero (no
    microstructure yet, e.g. a start-up from nn = 0): the ratio is undefined there, not infinite."""
    N, sxy = np.broadcast_arrays(np.asarray(N, float), np.asarray(sxy, float))
    return np.divide(N, sxy, out=np.full(N.shape, np.nan), where=sxy != 0)


def _rate(gammaDot_r, p):
    return np.asarray(gammaDot_r, float) * p.PiStar / p.etaS


def flowCurve(p, gammaDot_r, flow=None):
    """Steady states at each reduced rate; every root of the pressure equation.

    Returns a list of dicts (one per rate and root). A rate with no finite root
    (shear jammed) gives one row with jammed = 1 and infinite stresses.
    """
    flow = flow or _flows.shear()
    rates = np.atleast_1d(_rate(gammaDot_r, p))
    if np.any(rates <= 0):
        raise ValueError("gammaDot_r must be > 0 for a flow curve")
    A, xi, L, roots, counts = _steadyRoots(p, rates, flow)
    rows = []
    for k in range(max(1, roots.shape[1])):
        sel = counts > k
        if not sel.any():
            continue
        obs = evaluate(A[sel], L[sel], roots[sel, k], p, flow, None if xi is None else xi[sel])
        for n, idx in enumerate(np.nonzero(sel)[0]):
            rows.append(_row(gammaDot_r, idx, obs, n, k, counts[idx], jammed=0))
    for idx in np.nonzero(counts == 0)[0]:
        # shear jammed: the microstructure is finite, every stress is infinite
        obs = evaluate(A[idx:idx + 1], L[idx:idx + 1], np.zeros(1), p, flow,
                       None if xi is None else xi[idx:idx + 1])
        xiJam = obs["xi"]
        for key in ("eta_r", "N1_ratio", "N2_ratio", "Pi_over_PiStar", "chi"):
            obs[key] = np.full(1, np.inf)
        obs["f"] = np.clip((p.xiJ1 - xiJam) / (p.xiJ1 - p.xiJ2), 0, 1)  # where chi diverges
        rows.append(_row(gammaDot_r, idx, obs, 0, -1, 0, jammed=1))
    rows.sort(key=lambda r: (r["gammaDot_r"], r["branch"]))
    return rows


def _steady(Lhat, p):
    """Steady A and, for the regularised model, steady xi from the 7-component system
    (equal to xi_inst of that A, which is why the flow curve does not change)."""
    if not p.regularised:
        return steadyState(Lhat, p.phi, p.beta), None
    M, s = operatorXi(Lhat, p.phi, p.beta, p.gammaXi, *xiOptions(p))
    x = np.linalg.solve(M, -s)
    return _mat(x[:6]), float(x[6])


def _steadyRoots(p, rates, flow):
    """The steady state of flow at each rate (one A: it does not depend on the rate)
    and every root of its pressure equation: A, xi, L per rate, roots, counts."""
    A1, xi1 = _steady(flow.Lhat, p)
    A = np.broadcast_to(A1, (rates.size, 3, 3))
    xi = None if xi1 is None else np.full(rates.size, xi1)
    L = rates[:, None, None] * flow.Lhat
    E = 0.5 * (L + np.swapaxes(L, -1, -2))
    Ec, _ = modelSplit(E, p)
    roots, counts = solvePi(A, E, Ec, p, xi)
    return A, xi, L, roots, counts


def steadyShearRoots(p, gammaDot_r, keys=("eta_r",)):
    """Steady simple shear as arrays for fitting: {key: (N, K)} per rate and root
    (ascending Pi, NaN-padded) and the root counts (N,); 0 roots: shear jammed."""
    flow = _flows.shear()
    A, xi, L, roots, counts = _steadyRoots(p, np.atleast_1d(_rate(gammaDot_r, p)), flow)
    out = {k: np.full(roots.shape, np.nan) for k in keys}
    for k in range(roots.shape[1]):
        sel = counts > k
        if sel.any():
            obs = evaluate(A[sel], L[sel], roots[sel, k], p, flow, None if xi is None else xi[sel])
            for key in keys:
                out[key][sel, k] = obs[key]
    return out, counts


def steadyShearCurve(p, u):
    """Steady simple shear parametrised by u = Pi/PiStar > 0 instead of the rate.

    The steady A does not depend on the rate, and at a given Pi the friction,
    chi and the stress per unit rate are known, so the rate follows
    explicitly: gammaDot = Pi / Pi_1 with Pi_1 the pressure at unit rate. No
    root finding: a whole curve costs a few array operations (the fit and the
    wide-gap torque tabulate it). Where chi diverges (jammed) the rate is 0.
    The regularised model's steady xi is xi_inst, so the same curve holds for it.
    Returns {gammaDot_r, eta_r, N1_ratio, N2_ratio, chi} as arrays like u.
    """
    flow = _flows.shear()
    A = steadyState(flow.Lhat, p.phi, p.beta, xiOptions(p)[0])
    E1 = 0.5 * (flow.Lhat + flow.Lhat.T)     # unit rate
    Ec1, _ = modelSplit(E1, p)
    u = np.asarray(u, float)
    chi = contactStiffness(modelXi(A, Ec1, p), jammingPoint(frictionFraction(u, 1.0), p), p)
    fin = np.isfinite(chi)
    chiF = np.where(fin, chi, 0.0)
    Pi1 = particlePressure(A, E1, Ec1, chiF, p)
    S1 = particleStress(A, E1, Ec1, chiF, p)
    rate = np.where(fin, u * p.PiStar / Pi1, 0.0)
    sxy = S1[..., 0, 1]
    return {"gammaDot_r": rate * p.etaS / p.PiStar, "eta_r": np.where(fin, sxy / p.etaS, np.inf),
            "N1_ratio": _byShear(S1[..., 0, 0] - S1[..., 1, 1], sxy),
            "N2_ratio": _byShear(S1[..., 1, 1] - S1[..., 2, 2], sxy),
            "chi": chi}


def _row(gammaDot_r, idx, obs, n, branch, nroots, jammed):
    r = {"gammaDot_r": float(np.atleast_1d(gammaDot_r)[idx]), "branch": branch,
         "n_roots": int(nroots), "jammed": jammed}
    for key in ("eta_r", "N1_ratio", "N2_ratio", "A_xy_over_trA", "xi_over_xiJ1", "f",
                "Pi_over_PiStar", "xi", "chi"):
        if key in obs:
            r[key] = float(obs[key][n])
    return r


def isotropicState(p, flow=None):
    """Isotropic A with the trace of the steady state of `flow` (default simple shear)."""
    flow = flow or _flows.shear()
    tr = trace(steadyState(flow.Lhat, p.phi, p.beta))
    return np.eye(3) * tr / 3.0


def _columns(strain, time, obs):
    cols = {"time": time, "strain": strain}
    for c, v in zip(SIGMA_COLS, vec(obs["Sigma"]).T):
        cols[c] = v
    for c, v in zip(NN_COLS, vec(obs["A"]).T):
        cols[c] = v
    for key in ("xi", "f", "chi", "Pi", "eta_r", "Pi_over_PiStar", "xi_over_xiJ1",
                "N1_ratio", "N2_ratio", "A_xy_over_trA"):
        if key in obs:
            cols[key] = obs[key]
    return cols


def transient(p, gammaDot_r, flow, A0, strain, xi0=None):
    """States at the given strains under the constant flow `flow` at rate gammaDot_r from A0
    (regularised model: from xi0, by default xi_inst(A0) under this flow)."""
    strain = np.asarray(strain, float)
    rate = float(_rate(gammaDot_r, p))
    L = rate * flow.Lhat
    E = 0.5 * (L + L.T)
    Ec, _ = modelSplit(E, p)
    xi = None
    if p.regularised:
        xi0 = float(modelXi(A0, Ec, p)) if xi0 is None else xi0
        A, xi = propagateXi(flow.Lhat, A0, xi0, strain, p.phi, p.beta, p.gammaXi, *xiOptions(p))
    else:
        A = propagate(flow.Lhat, A0, strain, p.phi, p.beta)  # strain-parametrised
    Eb = np.broadcast_to(E, A.shape)
    roots, counts = solvePi(A, Eb, np.broadcast_to(Ec, A.shape), p, xi)
    Pi = followBranch(roots, counts, p.PiStar, label=lambda k: f"strain {strain[k]:.6g}")
    return _columns(strain, strain / rate, evaluate(A, L, Pi, p, flow, xi))


def startup(p, gammaDot_r, flow=None, strain=None, A0=None):
    """Start-up from an isotropic state (trace of steady shear unless A0 is given)."""
    flow = flow or _flows.shear()
    strain = np.linspace(0, 5, 501) if strain is None else strain
    A0 = isotropicState(p) if A0 is None else A0
    return transient(p, gammaDot_r, flow, A0, strain)


def reversal(p, gammaDot_r, flow=None, strain=None):
    """Pre-shear at -gammaDot to steady state, then +gammaDot from strain 0."""
    flow = flow or _flows.shear()
    strain = np.linspace(0, 2, 500) if strain is None else strain
    A0, xi0 = _steady(-flow.Lhat, p)
    return transient(p, gammaDot_r, flow, A0, strain, xi0)


def reversals(p, gammaDot_r, strains, flow=None):
    """reversal() at several rates, each with its own strains, in one pressure solve.

    The microstructure after the reversal depends on the strain only, so it is
    propagated once for all the strains; returns one column dict per rate."""
    flow = flow or _flows.shear()
    strains = [np.asarray(s, float) for s in strains]
    if p.regularised:   # xi is a state that depends on the rate's history: one transient per rate
        return [reversal(p, g, flow, s) for g, s in zip(np.atleast_1d(gammaDot_r), strains)]
    allS, inv = np.unique(np.concatenate(strains), return_inverse=True)
    Aall = propagate(flow.Lhat, steadyState(-flow.Lhat, p.phi, p.beta), allS, p.phi, p.beta)
    A = Aall[inv]
    rates = np.concatenate([np.full(s.size, float(_rate(g, p))) for g, s in zip(np.atleast_1d(gammaDot_r), strains)])
    L = rates[:, None, None] * flow.Lhat
    E = 0.5 * (L + np.swapaxes(L, -1, -2))
    Ec, _ = modelSplit(E, p)
    roots, counts = solvePi(A, E, Ec, p)
    ends = np.cumsum([0] + [s.size for s in strains])
    Pi = np.concatenate([followBranch(roots[a:b], counts[a:b], p.PiStar,
                                      label=lambda k, g=g, s=s: f"rate {g:g}, strain {s[k]:.6g}")
                         for g, s, a, b in zip(np.atleast_1d(gammaDot_r), strains, ends[:-1], ends[1:])])
    obs = evaluate(A, L, Pi, p, flow)
    return [_columns(s, s / rates[a], {k: v[a:b] for k, v in obs.items()})
            for s, a, b in zip(strains, ends[:-1], ends[1:])]


def history(p, segments, A0, nOut=50, xi0=None):
    """Piecewise-constant L(t): segments = [(duration, L 3x3), ...]; nOut points per segment
    (one number, or one per segment).

    Times and L are physical (1/s with etaS, PiStar as given). Returns columns.
    Regularised model: xi starts from xi0, by default xi_inst(A0) under the first segment.
    """
    A_all, L_all, t_all, g_all, xi_all = [], [], [], [], []
    t0, g0, A = 0.0, 0.0, np.asarray(A0, float)
    if p.regularised and xi0 is None:
        L0 = np.asarray(segments[0][1], float)
        xi0 = float(modelXi(A, modelSplit(0.5 * (L0 + L0.T), p)[0], p))
    xi = xi0
    nOuts = np.broadcast_to(np.asarray(nOut, dtype=int), (len(segments),))
    for k, ((dur, L), nOut) in enumerate(zip(segments, nOuts)):
        L = np.asarray(L, float)
        E = 0.5 * (L + L.T)
        rate = np.sqrt(2 * ddot(E, E))
        tl = np.linspace(0, dur, nOut + 1)[1:] if k else np.linspace(0, dur, nOut + 1)
        if p.regularised:
            As, xis = propagateXi(L, A, xi, tl, p.phi, p.beta, p.gammaXi, *xiOptions(p))
            xi_all.append(xis)
            xi = xis[-1]
        else:
            As = propagate(L, A, tl, p.phi, p.beta)
        A_all.append(As)
        L_all.append(np.broadcast_to(L, As.shape))
        t_all.append(t0 + tl)
        g_all.append(g0 + rate * tl)
        A, t0, g0 = As[-1], t0 + dur, g0 + rate * dur
    A, L = np.concatenate(A_all), np.concatenate(L_all)
    t, g = np.concatenate(t_all), np.concatenate(g_all)
    E = 0.5 * (L + np.swapaxes(L, -1, -2))
    Ec, _ = modelSplit(E, p)
    xi = np.concatenate(xi_all) if p.regularised else None
    roots, counts = solvePi(A, E, Ec, p, xi)
    Pi = followBranch(roots, counts, p.PiStar, label=lambda k: f"time {t[k]:.6g}")
    return _columns(g, t, evaluate(A, L, Pi, p, xi=xi))
