"""The local (per-state) model: every function is vectorised over leading axes.

Equation numbers are those of Gillissen et al., PRL 2019.
"""
import numpy as np
from .tensors import I3, trace, ddot


def closureContract(B, A):
    """B : <nnnn> with the linear (Hinch-Leal) closure of eq. (3), for symmetric B.

    (B:Q(A))_ij = -(trA/35)(trB I + 2B)_ij + (1/7)(trB A + 2(B.A + A.B) + (A:B) I)_ij
    """
    trA = trace(A)[..., None, None]
    trB = trace(B)[..., None, None]
    AB = ddot(A, B)[..., None, None]
    return (-(trA / 35.0) * (trB * I3 + 2.0 * B)
            + (trB * A + 2.0 * (B @ A + A @ B) + AB * I3) / 7.0)


def splitE(E, width=0.0):
    """Compressive and extensional parts of a symmetric strain rate: E = Ec + Ee.

    width 0: the published split, min(lambda, 0). width > 0: the 3D option's smooth split,
    Ec = sum g(lambda) e e, g = lambda (1 - tanh(lambda/delta))/2, delta = width |E|."""
    lam, V = np.linalg.eigh(E)
    Vt = np.swapaxes(V, -1, -2)
    if width > 0:
        delta = width * np.sqrt(ddot(E, E))[..., None]
        with np.errstate(invalid="ignore", divide="ignore"):
            g = np.where(delta > 0, 0.5 * lam * (1.0 - np.tanh(lam / np.where(delta > 0, delta, 1.0))), 0.0)
        Ec = (V * g[..., None, :]) @ Vt
        return Ec, E - Ec
    Ec = (V * np.minimum(lam, 0.0)[..., None, :]) @ Vt
    Ee = (V * np.maximum(lam, 0.0)[..., None, :]) @ Vt
    return Ec, Ee


def jammingCoordinate(A, Ec, quadratic=False):
    """xi = -A:Ec / |Ec| (eq. 40); 0 where Ec = 0 (no flow: the contact term vanishes).

    quadratic (the 3D option): xi = A:(Ec.Ec)/(Ec:Ec), the mean of A over the compressive
    directions weighted by lambda^2; the same as eq. 40 where one eigenvalue is compressive."""
    if quadratic:
        den = ddot(Ec, Ec)
        num = ddot(A, Ec @ Ec)
        return np.divide(num, den, out=np.zeros_like(num), where=den > 0)
    nEc = np.sqrt(ddot(Ec, Ec))
    num = -ddot(A, Ec)
    return np.divide(num, nEc, out=np.zeros_like(num), where=nEc > 0)


def modelSplit(E, p):
    """splitE as the model of p splits (the 3D option's smooth split, else the published one)."""
    return splitE(E, p.splitWidth if p.threeD else 0.0)


def modelXi(A, Ec, p):
    """The instantaneous xi of the model of p."""
    return jammingCoordinate(A, Ec, p.threeD)


def frictionFraction(Pi, PiStar):
    """f = exp(-PiStar/Pi) for Pi > 0, 0 otherwise (eq. 8)."""
    Pi = np.asarray(Pi, dtype=float)
    with np.errstate(divide="ignore", over="ignore"):
        return np.where(Pi > 0, np.exp(-PiStar / np.where(Pi > 0, Pi, 1.0)), 0.0)


def jammingPoint(f, p):
    """xiJ(f) = (1-f) xiJ1 + f xiJ2 (eq. 8)."""
    return (1.0 - f) * p.xiJ1 + f * p.xiJ2


def contactStiffness(xi, xiJ, p):
    """chi = chi0 (1 - xi/xiJ)^-2 (eq. 31) for xi < xiJ; inf (jammed) otherwise,
    or chiMax under the limit policy (p.chiMax set)."""
    xi, xiJ = np.broadcast_arrays(np.asarray(xi, float), np.asarray(xiJ, float))
    gap = 1.0 - xi / xiJ
    with np.errstate(divide="ignore"):
        chi = np.where(gap > 0, p.chi0 / np.where(gap > 0, gap, 1.0) ** 2, np.inf)
    if p.chiMax is not None:
        chi = np.minimum(chi, p.chiMax)
    return chi


def particleStress(A, E, Ec, chi, p):
    """Sigma = etaS [alpha E:Q(A) + chi Ec:Q(A)] (eq. 1), tension positive."""
    chi = np.asarray(chi, float)[..., None, None]
    return p.etaS * (p.alpha * closureContract(E, A) + chi * closureContract(Ec, A))


def particlePressure(A, E, Ec, chi, p):
    """Pi = -tr(Sigma)/3 = (etaS/3)(-alpha A:E + chi xi |Ec|), by tr(B:Q(A)) = A:B."""
    return -(p.etaS / 3.0) * (p.alpha * ddot(A, E) + np.asarray(chi, float) * ddot(A, Ec))
