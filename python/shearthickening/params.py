"""Model parameters, their checks, and jamming points from volume fractions."""
from dataclasses import dataclass, replace
import math


class ParameterError(ValueError):
    """A parameter is missing, out of range or inconsistent; the message names it."""


def _positive(name, value, strict=True):
    if value is None or not math.isfinite(value) or (value <= 0 if strict else value < 0):
        rng = "> 0" if strict else ">= 0"
        raise ParameterError(f"{name} = {value!r}: must be a finite number {rng}")


@dataclass(frozen=True)
class Parameters:
    """Coefficients of the model (paper's fit at phi = 0.56 by default).

    etaS and PiStar set the units: with the defaults (1, 1) a rate is already
    the reduced rate gammaDot_r = gammaDot etaS / PiStar. Jamming points are
    given either as xiJ1/xiJ2 or as phiJ1/phiJ2 (converted through the steady
    simple-shear jamming coordinate, as in the paper). chiMax = None means
    jamming is reported (no finite root); a number caps chi ("limit" policy).

    gammaXi = None is the published model. A number selects the regularised
    model (option "xiRelaxation"): the jamming coordinate is a state that
    relaxes to its instantaneous value -A:Ec/|Ec| over the strain gammaXi,
    Dxi/Dt = (gammaDot/gammaXi)(xi_inst - xi + ell^2 lap xi); ell is the length
    of the gradient term (used by spatial flows and the tangent analysis only:
    a homogeneous state has lap xi = 0).
    """
    phi: float = 0.56
    alpha: float = 120.0
    chi0: float = 2.4
    beta: float = 50.0
    xiJ1: float | None = None
    xiJ2: float | None = None
    phiJ1: float | None = None
    phiJ2: float | None = None
    PiStar: float = 1.0
    etaS: float = 1.0
    chiMax: float | None = None
    gammaXi: float | None = None
    ell: float = 0.0

    @property
    def regularised(self):
        return self.gammaXi is not None

    def __post_init__(self):
        if not (self.phi is not None and 0 < self.phi < 1):
            raise ParameterError(f"phi = {self.phi!r}: the volume fraction must lie in (0, 1)")
        if not (self.beta is not None and math.isfinite(self.beta) and self.beta > 3):
            raise ParameterError(
                f"beta = {self.beta!r}: must be > 3 (the model oscillates unphysically for beta <= 3)")
        _positive("alpha", self.alpha, strict=False)
        _positive("chi0", self.chi0)
        _positive("PiStar", self.PiStar)
        _positive("etaS", self.etaS)
        if self.chiMax is not None:
            _positive("chiMax", self.chiMax)
            if self.chiMax < self.chi0:
                raise ParameterError(f"chiMax = {self.chiMax}: must be >= chi0 = {self.chi0}")
        if self.gammaXi is not None:
            _positive("gammaXi", self.gammaXi)
        _positive("ell", self.ell, strict=False)
        if self.ell > 0 and self.gammaXi is None:
            raise ParameterError(f"ell = {self.ell}: the gradient length needs the regularised model (set gammaXi)")
        byXi = self.xiJ1 is not None or self.xiJ2 is not None
        byPhi = self.phiJ1 is not None or self.phiJ2 is not None
        if byXi and byPhi:
            raise ParameterError("give the jamming points either as xiJ1/xiJ2 or as phiJ1/phiJ2, not both")
        if byPhi:
            for n in ("phiJ1", "phiJ2"):
                v = getattr(self, n)
                if v is None or not 0 < v < 1:
                    raise ParameterError(f"{n} = {v!r}: must lie in (0, 1)")
            if self.phiJ2 >= self.phiJ1:
                raise ParameterError(
                    f"phiJ2 = {self.phiJ2} must be < phiJ1 = {self.phiJ1} (friction lowers the jamming point)")
            from .microstructure import xiSteadyShear
            xiHat = xiSteadyShear(1.0, self.beta)  # xi_inf is linear in phi
            object.__setattr__(self, "xiJ1", self.phiJ1 * xiHat)
            object.__setattr__(self, "xiJ2", self.phiJ2 * xiHat)
        elif not byXi:
            object.__setattr__(self, "xiJ1", 0.88)  # paper's rounded values
            object.__setattr__(self, "xiJ2", 0.78)  # for phiJ = 0.65, 0.57
        for n in ("xiJ1", "xiJ2"):
            _positive(n, getattr(self, n))
        if self.xiJ2 >= self.xiJ1:
            raise ParameterError(
                f"xiJ2 = {self.xiJ2} must be < xiJ1 = {self.xiJ1} (friction lowers the jamming point)")

    def with_(self, **kw):
        """A copy with some entries changed; derived jamming points are re-derived."""
        if self.phiJ1 is not None:
            if "xiJ1" in kw or "xiJ2" in kw:
                kw.setdefault("phiJ1", None)
                kw.setdefault("phiJ2", None)
            else:
                kw.update(xiJ1=None, xiJ2=None)
        return replace(self, **kw)
