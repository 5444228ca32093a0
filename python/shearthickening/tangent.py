"""Instantaneous tangent of the stress and the well-posedness of spatial flows.

At a fixed microstructure A the stress is algebraic in the strain rate, but
non-linear: the eigen-split of E and, above all, chi(Pi(E)) through the
self-consistent particle pressure. A velocity perturbation u exp(i k.x) with
u perpendicular to k (incompressible) perturbs the strain rate by
dE = sym(u k^T), and the momentum equation damps it only if the mode
stiffness Q = dE : dSigma/dE : dE, solvent included, is positive. Q < 0 for
some (u, k) means the equations lose ellipticity: the flow is ill-posed and
grid-scale modes grow fastest (a Hadamard instability of the constitutive
law, not of any numerical scheme).

In a one-dimensional shear flow (plane Couette, channel, an axisymmetric
annulus) only u along the flow and k along the gradient can exist: dE is a
simple shear and Q is the differential viscosity along the flow curve,
which is positive. In two and three dimensions other (u, k) pairs are allowed.
"""
import numpy as np
from .local import splitE, jammingCoordinate, contactStiffness, jammingPoint, frictionFraction, particleStress
from .pressure import solvePi, selectBranch


def stress(A, E, p, PiPrev=None):
    """Total deviatoric-relevant stress: particle stress plus the solvent's 2 etaS E (nearest root to PiPrev)."""
    Ec, _ = splitE(E)
    roots, counts = solvePi(A[None], E[None], Ec[None], p)
    prev = None if PiPrev is None else np.array([PiPrev])
    Pi = selectBranch(roots, counts, p.PiStar, prev)[0]
    chi = contactStiffness(jammingCoordinate(A, Ec), jammingPoint(frictionFraction(Pi, p.PiStar), p), p)
    return particleStress(A, E, Ec, chi, p) + 2 * p.etaS * E, Pi


def modeStiffness(A, E, p, u, k, rel=1e-6):
    """Q = dE : dSigma : dE for dE = sym(u k^T) (unit u perpendicular to unit k), central differences."""
    u, k = np.asarray(u, float), np.asarray(k, float)
    dE = 0.5 * (np.outer(u, k) + np.outer(k, u))
    _, Pi0 = stress(A, E, p)
    h = rel * np.sqrt(np.sum(E * E))
    Sp, _ = stress(A, E + h * dE, p, Pi0)
    Sm, _ = stress(A, E - h * dE, p, Pi0)
    return float(np.sum((Sp - Sm) / (2 * h) * dE))


def minModeStiffness(A, E, p, dim=2, n=72):
    """Smallest Q over incompressible modes: dim 2 keeps u, k in the x-y plane; dim 3 samples all."""
    best = (np.inf, None, None)
    if dim == 2:
        for th in np.linspace(0, np.pi, n, endpoint=False):
            k = np.array([np.cos(th), np.sin(th), 0.0])
            u = np.array([-np.sin(th), np.cos(th), 0.0])
            q = modeStiffness(A, E, p, u, k)
            best = min(best, (q, u, k), key=lambda b: b[0])
        return best
    rng = np.random.default_rng(0)
    for _ in range(n * 6):
        k = rng.normal(size=3); k /= np.linalg.norm(k)
        u = np.cross(k, rng.normal(size=3)); u /= np.linalg.norm(u)
        q = modeStiffness(A, E, p, u, k)
        best = min(best, (q, u, k), key=lambda b: b[0])
    return best
