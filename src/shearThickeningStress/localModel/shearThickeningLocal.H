/*---------------------------------------------------------------------------*\
    shearThickeningLocal

    Pointwise (per cell / per face) part of the Gillissen et al. (PRL 2019)
    shear-thickening model: pure functions of the microstructure A = <nn>,
    the velocity gradient L (L_ij = dv_i/dx_j) and the coefficients.
    No fields, no mesh: the same names are used by the Python reference.

    Sign convention: Sigma is the physical particle stress (tension
    positive), kinematic (divided by density).

    Matrices: a symmTensor is a 6-vector in OpenFOAM component order
    (xx xy xz yy yz zz).  For frozen L the microstructure equation is
    dA/dt = M(L) A + s(L).

    Files, named after the Python modules of python/shearthickening:
      localI.H, local.C   closure, eigen-split, jamming functions, stress
                          (local.py; the small functions inline, they sit
                          in the inner loop of the pressure solve)
      pressure.C          the self-consistent Pi solve (pressure.py)
      tangent.C           tangent viscosity (tangent.py)
      xiRelaxation.C      the regularised model's exact (A, xi) update
      modeStiffness.C     stress tangent at frozen state and the smallest
                          mode stiffness: the ill-posedness diagnostic
                          (tangent.py)
      microstructure.C    M(L), s(L), exact (augmented 6x6 exponential) and
                          backward-Euler updates, steady state
                          (microstructure.py)
      dense.C, denseI.H   matrix exponential (n <= 8) and LU solve (n <= 7)
\*---------------------------------------------------------------------------*/

#ifndef shearThickeningLocal_H
#define shearThickeningLocal_H

#include <cmath>
#include "symmTensor.H"
#include "tensor.H"

namespace Foam
{
namespace shearThickeningLocal
{

// Coefficients of the model (kinematic units)
struct parameters
{
    scalar alpha;   // lubrication prefactor
    scalar chi0;    // contact prefactor
    scalar beta;    // pair creation/destruction rate per unit strain
    scalar phi;     // solid volume fraction
    scalar PiStar;  // onset (kinematic) pressure of friction
    scalar xiJ1;    // frictionless jamming point
    scalar xiJ2;    // frictional jamming point
    bool limit;     // jamming policy: cap chi at chiMax (else: jammed)
    scalar chiMax;
    label emptyAxis;    // -1: general 3D split of E; 0, 1, 2: 2D mesh,
                        // this axis out of plane (closed-form 2x2 split)
    bool fixedFriction; // f = fFixed whatever Pi: no pressure solve
    scalar fFixed;
    scalar gammaXi;     // regularised model: strain scale of the xi
                        // relaxation; 0: the published model
    scalar ell;         // regularised model: length of the gradient term
    scalar splitWidth;  // 3D option: the eigen-split's ramp width as a
                        // fraction of |E|; 0: the published kink
    bool quadraticXi;   // 3D option: xi = A:(Ec.Ec)/(Ec:Ec); false:
                        // the published -A:Ec/|Ec|
};

// Returned by contactStiffness when xi >= xiJ (jammed).  A finite sentinel,
// not inf, so that OpenFOAM's floating-point traps never fire; callers test
// for it instead of using it in arithmetic.
static const scalar jammedChi = VGREAT;

// Bound on the magnitude of the inputs (coefficients, nu, the components
// of L, nn): the model forms products of a few of them (nu chi |E|^2 in
// the stress power, beta |L| dt in the exponential), which stay far inside
// double precision below it; larger inputs are refused, not computed
static const scalar maxMagnitude = 1e50;

typedef scalar Mat6[6][6];
typedef scalar Vec6[6];


// * * * * * * * * * * * * * * local.C, localI.H * * * * * * * * * * * * * //

//- B:Q(A), the closed form of B:<nnnn> (Hinch & Leal); B symmetric
inline symmTensor closureContract(const symmTensor& B, const symmTensor& A);

//- Eigenvalues lambda[k] and unit eigenvectors (rows of V) of E by cyclic
//  Jacobi rotations (exact for E = 0 and repeated eigenvalues)
void eigenDecompose(const symmTensor& E, scalar lambda[3], tensor& V);

//- eigenDecompose's result for E, kept by a split that computed it, so
//  that the diagnostic (minModeStiffness) of the same E need not repeat it
struct eigenPairs
{
    scalar lambda[3];
    tensor V;
    bool valid;     // set by the split where it decomposed E itself
};

//- Split E into compressive (Ec <= 0) and extensional (Ee >= 0) parts
//  through a Jacobi eigen-decomposition (exact for E = 0 and repeated
//  eigenvalues); eig: where to keep that decomposition
void splitE
(
    const symmTensor& E,
    symmTensor& Ec,
    symmTensor& Ee,
    eigenPairs* eig = nullptr
);

//- splitE for planar flow: with emptyAxis k >= 0 and E_ik = 0 (i != k)
//  the axis k is an eigenvector, so the in-plane 2x2 block is split in
//  closed form; otherwise (k < 0, or a nonzero coupling) the Jacobi split
void splitE
(
    const symmTensor& E,
    const label emptyAxis,
    symmTensor& Ec,
    symmTensor& Ee,
    eigenPairs* eig = nullptr
);

//- The model's split: the published kink (splitE above) or, with
//  p.splitWidth > 0, the smooth split of the 3D option,
//      Ec = sum_k g(lambda_k) e_k e_k,  g = lambda (1 - tanh(lambda/delta))/2,
//  delta = splitWidth |E|, Ee = E - Ec (docs/threeD.md: the kink's
//  one-sided response at a zero eigenvalue becomes the mean of its two
//  branches)
void splitE
(
    const symmTensor& E,
    const parameters& p,
    symmTensor& Ec,
    symmTensor& Ee,
    eigenPairs* eig = nullptr
);

//- xi = -A:Ec/|Ec|, 0 when Ec = 0
inline scalar jammingCoordinate(const symmTensor& A, const symmTensor& Ec);

//- The model's xi = A:W(Ec): W = -Ec/|Ec| (published), or with
//  p.quadraticXi W = Ec.Ec/(Ec:Ec), the mean of A over the compressive
//  directions weighted by lambda^2: equal to the published xi where one
//  eigenvalue is compressive (1D, 2D, simple shear), second order in a
//  second compressive eigenvalue (docs/threeD.md); W = 0 when Ec = 0
inline symmTensor jammingWeights(const symmTensor& Ec, const parameters& p);
inline scalar jammingCoordinate(const symmTensor& A, const symmTensor& Ec, const parameters& p);

//- f = exp(-PiStar/Pi) for Pi > 0, else 0
inline scalar frictionFraction(const scalar Pi, const scalar PiStar);

//- xiJ = (1-f) xiJ1 + f xiJ2
inline scalar jammingPoint(const scalar f, const parameters& p);

//- chi0 (1 - xi/xiJ)^-2 for xi < xiJ; jammedChi otherwise.
//  Not capped: the limit policy is applied by cappedStiffness.
inline scalar contactStiffness(const scalar xi, const scalar xiJ, const scalar chi0);

//- contactStiffness with the limit policy applied (min(chi, chiMax))
inline scalar cappedStiffness(const scalar xi, const scalar xiJ, const parameters& p);

//- Sigma = nuS [alpha E:Q(A) + chi Ec:Q(A)]
symmTensor particleStress
(
    const symmTensor& A,
    const symmTensor& E,
    const symmTensor& Ec,
    const scalar chi,
    const scalar nuS,
    const parameters& p
);

//- Pi_model = (nuS/3)(-alpha A:E + chi xi |Ec|) = -tr(Sigma)/3
scalar particlePressure
(
    const symmTensor& A,
    const symmTensor& E,
    const scalar xi,
    const scalar magEc,
    const scalar chi,
    const scalar nuS,
    const parameters& p
);


// * * * * * * * * * * * * * * * * pressure.C * * * * * * * * * * * * * * * //

//- Result of the self-consistent particle-pressure solve
struct pressureState
{
    scalar Pi;
    scalar f;
    scalar xiJ;
    scalar chi;
    bool limited;   // chi capped at chiMax (limit policy)
    bool jammed;    // no root with finite chi (stop policy)
};

//- Solve Pi = Pi_model(f(Pi)).  With p.fixedFriction f = p.fFixed and
//  Pi = Pi_model(fFixed) explicitly (no root search).  Branch rule: with a previous value
//  (havePrev) the root nearest to PiPrev in log Pi (expanding search from
//  PiPrev, then safeguarded Newton); otherwise the smallest root.
//  A non-positive root (f = 0) exists iff Pi_model(f=0) <= 0; it is
//  preferred when PiPrev <= 0 or no positive root exists.
pressureState solvePressure
(
    const symmTensor& A,
    const symmTensor& E,
    const symmTensor& Ec,
    const scalar nuS,
    const scalar PiPrev,
    const bool havePrev,
    const parameters& p,
    const scalar* xiState = nullptr
);


// * * * * * * * * * * * * * * * * tangent.C  * * * * * * * * * * * * * * * //

//- dchi/dPi of the (capped) contact stiffness at a solved state: through
//  f(Pi) and xiJ(f); 0 where chi does not depend on Pi (Pi <= 0, chi capped
//  by the limit policy, jammed)
scalar stiffnessSlope(const pressureState& st, const scalar xi, const parameters& p);

//- Differential (tangent) particle viscosity along the current strain-rate
//  direction, nu_d = d/ds [Sigma(A(s), sE)] : E / (2 E:E) at s = 1, with
//  Sigma(A, sE) = nuS s [alpha E:Q(A) + chi(Pi(s)) Ec:Q(A)].
//  dA = dA/ds is the response of the microstructure to the scaling of L
//  over the time step (advance*'s dAds; Zero: frozen microstructure, the
//  instantaneous tangent).  The pressure follows from implicit
//  differentiation of Pi = P(A, s, chi), chi = C(Pi, xi(A)):
//      dPi/ds = gain (Pi + P_A:dA + P_chi C_xi dxi),  gain = 1/(1 - P_chi C_Pi)
//  The gain diverges at the fold of an S-shaped flow curve and is negative
//  on its middle branch; there (gain < 1 or > maxGain, or not finite) it is
//  replaced by maxGain (>= 1), so the result stays finite; a non-finite
//  result (overflow next to jamming) falls back to the secant viscosity.
//  Returns 0 for E = 0 or a jammed state.
scalar tangentViscosity
(
    const symmTensor& A,
    const symmTensor& E,
    const symmTensor& Ec,
    const pressureState& st,
    const scalar nuS,
    const parameters& p,
    const scalar maxGain,
    const symmTensor& dA = symmTensor::zero,
    const scalar* xiState = nullptr
);


// * * * * * * * * * * * * * * * xiRelaxation.C  * * * * * * * * * * * * * //

//- Regularised model (p.gammaXi > 0): xi is a state relaxing to
//  xi_inst = -A:Ec/|Ec| over the strain gammaXi,
//      dxi/dt = r (xi_inst - xi),  r = gammaDot/gammaXi, gammaDot = sqrt(2 E:E)
//  (the gradient term r ell^2 lap(xi) is the transport step's).  For a
//  frozen L, xi_inst is linear in A, so [a, xi] is a linear system: the
//  exact update over dt is the exponential of the augmented 8x8 matrix
//  [[M, 0, s + sourceA], [r c, -r, sourceXi], [0, 0, 0]], with constant
//  sources (the balanced split's old transport; zero: the local model
//  alone, bit for bit).  At E = 0, r = 0 and xi moves by sourceXi dt only.
//  Returns A (as advanceExact, with dAds likewise) and sets xi.  Ec, Ee:
//  splitE of E = symm(L), which the caller does once per step; rate: r
//  (xiRelaxationRate of E) where the caller has it.
symmTensor advanceExactXi
(
    const symmTensor& A0,
    const scalar xi0,
    const tensor& L,
    const symmTensor& Ec,
    const symmTensor& Ee,
    const scalar dt,
    const parameters& p,
    scalar& xi,
    symmTensor* dAds = nullptr,
    const symmTensor& sourceA = symmTensor::zero,
    const scalar sourceXi = 0,
    const scalar* rate = nullptr
);

//- The relaxation rate r = gammaDot/gammaXi for the strain rate E
scalar xiRelaxationRate(const symmTensor& E, const parameters& p);


// * * * * * * * * * * * * * * * modeStiffness.C * * * * * * * * * * * * * //

//- The perturbation modes u exp(i k.x) a mesh can carry: the axes a
//  wavevector k may use (kAxis: directions along which the mesh has more
//  than one cell) and the solved velocity components (uAxis)
struct modeSpace
{
    bool kAxis[3];
    bool uAxis[3];
};

//- Frozen state of a point: A, E, the solved pressure state and the xi that
//  enters chi (the regularised model's state when xiState, else xi_inst)
struct frozenState
{
    symmTensor A;
    symmTensor E;
    symmTensor Ec;
    pressureState st;
    scalar xi;
    bool xiState;
    scalar nuS;
    const eigenPairs* eig;  // E's decomposition where the split kept it
};

//- Smallest mode stiffness Q = dE : dSigma/dE : dE, dE = sym(u k^T), over
//  unit k and unit u perpendicular to k in the mode space, at frozen A (and
//  frozen xi when xiState): the stress tangent of the total stress
//  (particles + solvent 2 nuS E) with Pi self-consistent, in closed form.
//  Where an eigenvalue of E is zero (simple shear in 3D: the vorticity
//  axis) the eigen-split has a kink; both one-sided tangents (that
//  eigenvalue counted compressive or extensional) are searched, each over
//  all modes (Q is even in dE, and one of +-dE lies on either branch).
//  k and u in the plane of a 2D mesh: the exact minimum of a 2x2 form;
//  otherwise a search over k (grid plus pattern refinement) with the exact
//  minimum over u for each k.  GREAT where there is no mode, E = 0 or the
//  state is jammed.  exact = false: the search may stop once the sign is
//  certain, at its grid (30 degrees apart) when it finds a negative value
//  there or when the tangent is positive definite on traceless tensors; the
//  value is then the grid's smallest, an upper bound of the minimum.
scalar minModeStiffness
(
    const frozenState& fs,
    const parameters& p,
    const modeSpace& modes,
    const bool exact = true
);


// * * * * * * * * * * * * * * * microstructure.C * * * * * * * * * * * * * //

//- M(L) and s(L) of dA/dt = M A + s
void microstructureSystem
(
    const tensor& L,
    const parameters& p,
    Mat6& M,
    Vec6& s
);

//- The same from the split Ec, Ee of E = symm(L) the caller already has
void microstructureSystem
(
    const tensor& L,
    const symmTensor& Ec,
    const symmTensor& Ee,
    const parameters& p,
    Mat6& M,
    Vec6& s
);

//- dA/dt for given A and L (direct evaluation of the right-hand side)
symmTensor microstructureRate
(
    const symmTensor& A,
    const tensor& L,
    const parameters& p
);

//- exp([[X, x], [0, 0]]) [a0; 1] for a 6x6 X: the augmented exponential
//  applied to a state (substeps on the vector, or scaling and squaring);
//  nrm: the caller's augmentedNorm(X, x) where it has it
void expmAugmented6Apply
(
    const Mat6& X,
    const Vec6& x,
    const Vec6& a0,
    Vec6& a,
    const scalar nrm = -1
);

//- Exact update over dt with L frozen (augmented 7x7 matrix exponential;
//  valid for singular M, e.g. E = 0).  source: a constant rate added to
//  dA/dt over the step (the balancing term of the split with advection)
//  Ec, Ee: splitE of E = symm(L), which the caller does once per step
symmTensor advanceExact
(
    const symmTensor& A0,
    const tensor& L,
    const symmTensor& Ec,
    const symmTensor& Ee,
    const scalar dt,
    const parameters& p,
    symmTensor* dAds = nullptr,
    const symmTensor& source = symmTensor::zero
);

//- Backward-Euler update: (I - dt M) A = A0 + dt s
//  Both updates optionally return dAds, the response of the update to
//  L -> sL at s = 1 (M and s are linear in L): exact: dt (M A + s);
//  backward Euler: (I - dt M)^-1 dt (M A + s); with a source, the local
//  step's rate M A + s + source in place of M A + s.  That drops the
//  source's own response (about -dt source): at a steady state with
//  advection dAds is then zero, as in a homogeneous one, so nuStab does not
//  depend on dt there; with it, the stabilisation pair (which does not
//  cancel exactly with the wide stencil) left an O(dt) steady error
//  (docs/numerics.md).
//  Ec, Ee: splitE of E = symm(L), which the caller does once per step
symmTensor advanceImplicit
(
    const symmTensor& A0,
    const tensor& L,
    const symmTensor& Ec,
    const symmTensor& Ee,
    const scalar dt,
    const parameters& p,
    symmTensor* dAds = nullptr,
    const symmTensor& source = symmTensor::zero
);

//- Steady state M A + s = 0 (FatalError if M is singular)
symmTensor steadyMicrostructure(const tensor& L, const parameters& p);

//- Steady state M A + s + source = 0 in A; false (A untouched) if M is
//  singular (E = 0: no relaxation)
bool steadyMicrostructure
(
    const tensor& L,
    const parameters& p,
    const symmTensor& source,
    symmTensor& A
);

//- Steady simple-shear jamming coordinate at volume fraction phiV
//  (rate independent); used to convert phiJ to xiJ
scalar steadyShearXi(const scalar beta, const scalar phiV);


// * * * * * * * * * * * * * * * * * dense.C  * * * * * * * * * * * * * * * //

//- exp(X) for a dense n x n matrix (n <= 8), scaling and squaring with
//  a Taylor polynomial of degree <= 12 chosen from the scaled 1-norm (first
//  neglected term below 1e-16); X and result row-major n*n
void expm(const scalar* X, scalar* expX, const label n);

//- Solve a x = b (n <= 7) by LU with partial pivoting; false if singular
bool solveDense(const scalar* a, const scalar* b, scalar* x, const label n);

} // End namespace shearThickeningLocal
} // End namespace Foam

#include "localI.H"

#endif
