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
    a homogeneous state has lap xi = 0). threeD (option "xiRelaxation3D", with
    gammaXi) adds the 3D changes of docs/threeD.md: xi = A:(Ec.Ec)/(Ec:Ec) and the
    eigen-split ramped smoothly over splitWidth |E|.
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
    threeD: bool = False
    splitWidth: float = 0.1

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
        if self.threeD and self.gammaXi is None:
            raise ParameterError("threeD: the 3D option is a regularised model (set gammaXi)")
        if not (self.splitWidth is not None and 0 < self.splitWidth <= 0.2):
            raise ParameterError(f"splitWidth = {self.splitWidth!r}: must lie in (0, 0.2]")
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


# ------------------------------------------------- the OpenFOAM dictionary
BIG = 1e50   # maxMagnitude of the C++ (shearThickeningLocal.H): products stay inside double precision


@dataclass(frozen=True)
class Entry:
    """One entry of shearThickeningCoeffs, as the C++ reader (shearThickeningCoeffs.C) reads it.

    default: the value printed and used when the entry is missing (a number or a word); None: the
    entry has no default and is required in the mode `needs` names ((entry, word)). Scalars have
    the bounds lo < (<=) v < (<=) hi; words and switches their allowed words. alternative: read
    instead of another pair (phiJ1, phiJ2 instead of xiJ1, xiJ2), so not defaulted in an empty
    dictionary. field: the Parameters attribute it sets (None: a numerical option).
    """
    name: str
    default: object
    unit: str
    meaning: str
    lo: float | None = None
    loIncl: bool = True
    hi: float | None = None
    hiIncl: bool = True
    words: tuple = ()
    kind: str = "scalar"          # scalar | integer | word | switch | words
    field: str | None = None
    needs: tuple | None = None
    alternative: bool = False

    @property
    def allowed(self):
        """The allowed values as text (for scalars the C++ reader's own wording)."""
        if self.kind == "integer":
            return f"an integer >= {_num(self.lo)}"
        if self.kind == "scalar":
            lo = f"{_num(self.lo)} {'<=' if self.loIncl else '<'} "
            hi = f" {'<=' if self.hiIncl else '<'} {_num(self.hi)}"
            return lo + self.name + hi
        if self.kind == "switch":
            return "on off yes no true false"
        if self.kind == "words":
            return "a list of: " + " ".join(self.words)
        return " | ".join(self.words)

    def inRange(self, v, chi0=0.0):
        """Whether the number v is allowed (scalars and integers; a bound named chi0 is chi0)."""
        lo = chi0 if self.lo == "chi0" else self.lo
        return ((v >= lo if self.loIncl else v > lo) and (v <= self.hi if self.hiIncl else v < self.hi)
                and (self.kind != "integer" or v == math.floor(v)))


def _num(x):
    """A bound as the C++ messages write it (1e50, not 1e+50; chi0 by name)."""
    return x if isinstance(x, str) else f"{x:g}".replace("e+", "e")


def _s(name, default, lo, loIncl, hi, hiIncl, unit, meaning, **kw):
    return Entry(name, default, unit, meaning, lo, loIncl, hi, hiIncl, **kw)


def _w(name, words, meaning, **kw):
    return Entry(name, words[0], "-", meaning, words=tuple(words), kind="word", **kw)


# Every entry of shearThickeningCoeffs, in the order the C++ reads them; defaults: the fit of
# Gillissen et al. (2019) at phi = 0.56. The solvent viscosity etaS is not an entry: it is the
# transport model's nu (constant/transportProperties).
COEFFS = (
    _s("alpha", 120, 0, True, BIG, True, "-", "lubrication prefactor (0 skips the lubrication term)",
       field="alpha"),
    _s("chi0", 2.4, 0, False, BIG, True, "-", "contact prefactor", field="chi0"),
    _s("beta", 50, 3, False, BIG, True, "-", "pair creation and destruction per unit strain (the model "
       "oscillates unphysically for beta <= 3)", field="beta"),
    _s("phi", 0.56, 0, False, 1, False, "-", "solid volume fraction", field="phi"),
    _s("PiStar", 1, 1 / BIG, True, BIG, True, "m2/s2", "onset stress of friction, kinematic like p "
       "(the stress divided by the density); may carry dimensions [0 2 -2 0 0 0 0]", field="PiStar"),
    _s("xiJ1", 0.88, 0, False, BIG, True, "-", "frictionless jamming point (in xi); must exceed xiJ2",
       field="xiJ1"),
    _s("xiJ2", 0.78, 0, False, BIG, True, "-", "frictional jamming point (in xi); must be below xiJ1",
       field="xiJ2"),
    _s("phiJ1", 0.65, 0, False, 1, False, "-", "frictionless jamming point as a volume fraction, instead "
       "of xiJ1 (converted through steady simple shear)", field="phiJ1", alternative=True),
    _s("phiJ2", 0.57, 0, False, 1, False, "-", "frictional jamming point as a volume fraction, instead "
       "of xiJ2; must be below phiJ1", field="phiJ2", alternative=True),
    _w("jamming", ("stop", "limit"), "no finite-stiffness root: stop naming the cell, xi, xiJ and the "
       "time; or cap chi at chiMax and report the number of limited cells each step"),
    _s("chiMax", None, "chi0", False, BIG, True, "-", "cap on chi (required with jamming limit; must "
       "exceed chi0)", field="chiMax", needs=("jamming", "limit")),
    _w("integration", ("exact", "implicit"), "update of nn over a step: exact (no time error for a "
       "frozen velocity gradient at any step) or implicit (backward Euler, first order)"),
    _w("regularisation", ("none", "xiRelaxation", "xiRelaxation3D"), "none: the published model; "
       "xiRelaxation: the regularised model, xi a state relaxing over the strain gammaXi with a gradient "
       "term of length ell (needs integration exact; 0/xi is read if present, else xi starts at its "
       "instantaneous value); xiRelaxation3D: that model with xi = A:(Ec.Ec)/(Ec:Ec) and a smooth "
       "eigen-split, well-posed in 3D (docs/threeD.md; needs gammaXi and ell too)"),
    _s("gammaXi", None, 0, False, BIG, True, "-", "strain over which xi relaxes (required with "
       "regularisation xiRelaxation)", field="gammaXi", needs=("regularisation", "xiRelaxation")),
    _s("ell", None, 0, True, BIG, True, "m", "length of the gradient term of xi, 0: none (required with "
       "regularisation xiRelaxation)", field="ell", needs=("regularisation", "xiRelaxation")),
    _s("splitWidth", 0.1, 0, False, 0.2, True, "-", "regularisation xiRelaxation3D: the eigen-split's "
       "ramp width as a fraction of |E| (0.12 for flows near simple shear such as a duct; the flow "
       "curve moves by 3e-4 at 0.1, 3e-3 at 0.12)", field="splitWidth", needs=("regularisation",
       "xiRelaxation3D")),
    Entry("advection", "on", "-", "transport of nn (and xi) with the flow; off where nothing is advected",
          words=("on", "off"), kind="switch"),
    _w("steadyState", ("auto", "yes", "no"), "steady path: nn at its local steady state each iteration "
       "(auto: when ddt(U) is steadyState, e.g. simpleFoam); the regularised model marches in pseudo "
       "time there instead (yes stops)"),
    _s("stabilisation", 1, 0, False, BIG, True, "-", "factor on nuStab, the viscosity added implicitly "
       "and removed explicitly"),
    _s("maxTangentGain", 100, 1, True, BIG, True, "-", "bound on the pressure gain inside the "
       "differential viscosity (it diverges at the fold of an S-curve)"),
    _w("wallGradient", ("linear", "quadratic"), "dU/dn on walls that fix U: one-sided (u_w - u_P)/d, or "
       "the parabola through the wall and the first two cells (second order)"),
    _s("implicitMaxStrainStep", 0.02, 0, False, BIG, True, "-", "integration implicit stops, naming the "
       "cell, when beta gammaDot deltaT exceeds it"),
    _w("planar", ("auto", "yes", "no"), "2x2 eigen-split on meshes with one empty direction; yes on a "
       "3D mesh stops"),
    _w("friction", ("pressure", "fixed"), "f from the particle pressure, or fixed at fFixed (skips the "
       "pressure solve)"),
    _s("fFixed", None, 0, True, 1, True, "-", "the friction fraction f with friction fixed (required "
       "there)", needs=("friction", "fixed")),
    _w("illPosed", ("warn", "stop", "off"), "ill-posedness diagnostic: count the cells whose frozen-"
       "state mode stiffness is negative; warn logs them, stop ends the run naming the cell"),
    _s("illPosedCheck", 10, 1, True, 2**31 - 1, True, "steps", "check at steps 1, 2, 4, 8, ... below "
       "it, then every illPosedCheck steps", kind="integer"),
    _w("initialNN", ("read", "steady", "isotropic", "zero"), "nn at the case's first time: read from "
       "0/nn, the local steady state of the initial velocity gradient, phi/3 I, or 0"),
    Entry("writeFields", "()", "-", "diagnostic fields to write", kind="words",
          words=("Sigma", "xi", "f", "chi", "nuP", "nuStab", "jammed", "wellPosed", "modeStiffness")),
)
# The optional subdictionary numerics { } of shearThickeningCoeffs: switches that exist to compare a
# numerical choice with its default (developers and studies, docs/numerics.md). No default is printed;
# an unknown entry there is an error. Written at the top level (before they moved) they are still read,
# with a warning.
NUMERICS = (
    _w("split", ("balanced", "plain"), "how the local update and the transport share a step: balanced, "
       "the steady state does not depend on the step; plain, the Lie split, only to compare (its steady "
       "state is O(deltaT) off)"),
    _w("nnSolve", ("fused", "segregated"), "nn's transport: fused, its components in one pass over the "
       "faces (the solve where nn's solver is PBiCGStab with DILU, the old state's Gauss convection of nn "
       "and of the regularised model's xi); segregated, OpenFOAM's operations (fvMatrix::solve, fvc::div), "
       "only to compare: the same bits"),
    _w("tangent", ("consistent", "frozen"), "whether the differential viscosity includes the response "
       "of nn over the step"),
    _w("velocityGradient", ("fluxConsistent", "cellCentred"), "L from face velocities whose normal part "
       "is the flux per face area (a 1D flow sees no spurious extension), or OpenFOAM's cell gradient"),
    _w("stabilisationStencil", ("wide", "compact"), "explicit side of the stabilisation pair from the "
       "cell gradient (damps odd-even modes) or the face gradient"),
)
ENTRIES = {e.name: e for e in COEFFS}
NUMERICS_ENTRIES = {e.name: e for e in NUMERICS}
MODEL_ENTRIES = tuple(e.name for e in COEFFS if e.field or e.name in ("jamming", "regularisation"))


def _closest(name, names):
    import difflib
    near = difflib.get_close_matches(name, names, n=1, cutoff=0)
    return near[0] if near else "?"


def checkEntry(name, value):
    """The value of an entry as the C++ reads it (a float, or the word), or ParameterError naming the
    entry and its allowed values."""
    e = ENTRIES.get(name, NUMERICS_ENTRIES.get(name))   # a numerics entry: its old top-level spelling
    if e is None:
        raise ParameterError(f"unknown entry {name!r} of shearThickeningCoeffs; did you mean "
                             f"{_closest(name, list(ENTRIES))!r}?")
    if e.kind in ("scalar", "integer"):
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"{name} {value!r}: expected a number") from None
        if not e.inRange(v):   # chiMax > chi0: checked with the value of chi0 in fromCoeffsDict
            raise ParameterError(f"{name} = {value!r} is out of range; allowed: {e.allowed}")
        return v
    if e.kind == "switch":
        w = {True: "on", False: "off"}.get(value, str(value)) if isinstance(value, bool) else str(value)
        if w not in ("on", "off", "yes", "no", "true", "false"):
            raise ParameterError(f"{name} {value!r}: unknown; allowed: {e.allowed}")
        return w
    if e.kind == "words":
        ws = value.strip("() ").split() if isinstance(value, str) else [str(w) for w in value]
        bad = [w for w in ws if w not in e.words]
        if bad:
            raise ParameterError(f"unknown {name} entry {bad[0]!r}; allowed: {' '.join(e.words)}")
        return "(" + " ".join(ws) + ")"
    if str(value) not in e.words:
        raise ParameterError(f"{name} {value!r}: unknown; allowed: {' '.join(e.words)}")
    return str(value)


def toCoeffsDict(p):
    """The shearThickeningCoeffs entries that make OpenFOAM run the model of p: every model entry
    written out (jamming points as p gives them: xiJ or phiJ), numbers as floats, choices as words.
    OpenFOAM's PiStar is kinematic: with these entries set nu = etaS (density 1, the reduced units
    of p); in SI divide PiStar and etaS by the density."""
    d = dict(alpha=float(p.alpha), chi0=float(p.chi0), beta=float(p.beta), phi=float(p.phi),
             PiStar=float(p.PiStar))
    if p.phiJ1 is not None:
        d.update(phiJ1=float(p.phiJ1), phiJ2=float(p.phiJ2))
    else:
        d.update(xiJ1=float(p.xiJ1), xiJ2=float(p.xiJ2))
    d["jamming"] = "stop" if p.chiMax is None else "limit"
    if p.chiMax is not None:
        d["chiMax"] = float(p.chiMax)
    d["regularisation"] = ("xiRelaxation3D" if p.threeD else "xiRelaxation") if p.regularised else "none"
    if p.regularised:
        d.update(gammaXi=float(p.gammaXi), ell=float(p.ell))
    if p.threeD:
        d["splitWidth"] = float(p.splitWidth)
    return d


def fromCoeffsDict(d, etaS=1.0):
    """The Parameters of a shearThickeningCoeffs dictionary ({entry: value}, values numbers or their
    text), read as the C++ reads it: a missing entry takes its default, chiMax is read with jamming
    limit only, gammaXi and ell with regularisation xiRelaxation only (both required there).
    Numerical options are checked and otherwise ignored; friction fixed has no counterpart in the
    reference (ParameterError). etaS: the transport model's nu."""
    v = {k: checkEntry(k, x) for k, x in d.items()}
    if ("xiJ1" in v or "xiJ2" in v) and ("phiJ1" in v or "phiJ2" in v):
        raise ParameterError("give the jamming points either as xiJ1/xiJ2 or as phiJ1/phiJ2, not both")
    if v.get("friction", "pressure") == "fixed":
        raise ParameterError("friction fixed: the Python reference has no fixed-friction model")

    def get(name):
        return v.get(name, ENTRIES[name].default)

    kw = {k: float(get(k)) for k in ("alpha", "chi0", "beta", "phi", "PiStar")}
    pair = ("phiJ1", "phiJ2") if ("phiJ1" in v or "phiJ2" in v) else ("xiJ1", "xiJ2")
    kw.update({k: float(get(k)) for k in pair})
    regularised = ("xiRelaxation", "xiRelaxation3D")
    for mode, entry in ((("jamming", ("limit",)), "chiMax"), (("regularisation", regularised), "gammaXi"),
                        (("regularisation", regularised), "ell")):
        if get(mode[0]) in mode[1]:
            if entry not in v:
                raise ParameterError(f"entry {entry} missing: needed with {mode[0]} {' or '.join(mode[1])}; "
                                     f"allowed: {ENTRIES[entry].allowed}")
            kw[entry] = v[entry]
    if get("regularisation") == "xiRelaxation3D":
        kw.update(threeD=True, splitWidth=float(get("splitWidth")))
    if "chiMax" in kw and not ENTRIES["chiMax"].inRange(kw["chiMax"], kw["chi0"]):
        raise ParameterError(f"chiMax = {kw['chiMax']} is out of range; allowed: {ENTRIES['chiMax'].allowed}")
    return Parameters(etaS=etaS, **kw)
