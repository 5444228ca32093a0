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


def splitE(E):
    """Compressive and extensional parts of a symmetric strain rate: E = Ec + Ee."""
    lam, V = np.linalg.eigh(E)
    Vt = np.swapaxes(V, -1, -2)
    Ec = (V * np.minimum(lam, 0.0)[..., None, :]) @ Vt
    Ee = (V * np.maximum(lam, 0.0)[..., None, :]) @ Vt
    return Ec, Ee


def jammingCoordinate(A, Ec):
    """xi = -A:Ec / |Ec| (eq. 40); 0 where Ec = 0 (no flow: the contact term vanishes)."""
    nEc = np.sqrt(ddot(Ec, Ec))
    num = -ddot(A, Ec)
    return np.divide(num, nEc, out=np.zeros_like(num), where=nEc > 0)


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
