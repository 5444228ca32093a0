/*---------------------------------------------------------------------------*\
Class
    Foam::laminarModels::shearThickening

Description
    Laminar stress model for dense shear-thickening suspensions
    (Gillissen, Ness, Peterson, Wilson & Cates, PRL 2019), for
    incompressible solvers (kinematic units).

    State: the microstructure nn = <nn> (volSymmTensorField; read, or set
    at the case's first time by initialNN: see shearThickeningInitial.C) and
    the particle pressure Pi (READ_IF_PRESENT, always written: it selects
    the branch of the self-consistent friction solve, so an exact restart
    needs it).  Restart state, written at write times: Pi_0 (old-time Pi)
    and dnnds (the consistent tangent's dnn/ds), with which validate()
    rebuilds the last step's stress exactly, so a restart continues bit for
    bit.  The pointwise physics is in localModel/shearThickeningLocal.

    Per time step (correct(), in shearThickening.C):
      1. local update of nn over dt with L = T(grad U) frozen
         (integration exact: matrix exponential; implicit: backward Euler)
         (advanceLocal)
      2. optional advection of nn (and xi), backward Euler, balanced with
         step 1 so that a steady state does not depend on dt
         (transportNN, transportXi)
      3. per cell and boundary face: eigen-split of E, jamming coordinate,
         Pi solve, particle stress Sigma and effective viscosity nuP
         (evaluateStress)
      4. at some steps, the ill-posedness diagnostic (checkWellPosedness)

    Source files (one concern each, included by shearThickening.C):
      shearThickening.C                  constructor, read, validate, correct
      shearThickeningCoeffs.C            choice names, readCoeffs() and checks
                                         (entries read by coeffReader.H)
      shearThickeningInitial.C           initialNN, checks of the start state
      shearThickeningChecks.C            checks of deltaT, nu and L per step
      shearThickeningVelocityGradient.C  velocityGradient()
      shearThickeningWallGradient.C      wallGradient quadratic
      shearThickeningUpdate.C            steps 1 and 3 of correct()
      shearThickeningTransport.C         step 2 for nn, the balanced split
      shearThickeningRegularisation.C    the regularised model's xi
      shearThickeningXiLaplacian.C       xi's gradient term, ell^2 lap(xi)
      shearThickeningWellPosedness.C     step 4
      shearThickeningCoupling.C          R(), devRhoReff(), divDevRhoReff()

    Momentum: Sigma enters explicitly; a stabilising viscosity nuStab is
    added implicitly and removed explicitly with the same face values (as
    Maxwell does with nuM), so a large particle viscosity does not restrict
    the time step.  nuStab = stabilisation*max(nuP, nu_d): nuP is the secant
    viscosity Sigma:E/(2E:E), nu_d the differential (tangent) one along E
    (shearThickeningLocal::tangentViscosity), which includes the response
    of nn to the rate over the step (the consistent tangent: without it the
    lagged nn feedback oscillates in Couette start-up).  On the steep part
    of the flow curve nu_d > nuP, and the explicit remainder of the stress
    is stable only if the implicit coefficient exceeds about nu_d/2.  The
    explicit side is div(nuStab grad U) with the face gradient interpolated
    from the model's cell gradient, so that an odd-even mode of U, which
    the cell-gradient stress does not see, is damped.  R() and devRhoReff()
    are the negative of the physical stress (OpenFOAM convention), so
    wallShearStress and forces report true wall stresses.

    L comes from face velocities whose face-normal component is the
    solver's flux phi/|Sf| (tangential part interpolated from U),
    Gauss-integrated, so tr(L) = div(phi) and a 1D shear flow sees no
    spurious extension, which a model with negative tangent stiffness
    against extension would amplify.

    fvSchemes needs div(Sigma) (e.g. Gauss linear), and div(phi,nn) with
    advection on.  Only dev(Sigma) enters the momentum equation; the
    solver's p therefore contains the particle pressure.

    The numerics {} subdictionary holds switches that exist to compare
    numerical choices with the defaults (split, tangent, velocityGradient,
    stabilisationStencil; docs/numerics.md).  It is optional, prints no
    defaults, and an unknown entry there is an error.

Usage (constant/turbulenceProperties)
    simulationType laminar;
    laminar
    {
        laminarModel    shearThickening;
        shearThickeningCoeffs
        {
            alpha       120;     // >= 0 (0: the lubrication closure
                                 // term is skipped, not multiplied by 0)
            chi0        2.4;     // > 0
            beta        50;      // > 3
            phi         0.56;    // (0,1)
            PiStar      1;       // [m2/s2] > 0
            xiJ1 0.88; xiJ2 0.78;        // or: phiJ1 0.65; phiJ2 0.57;
            jamming     stop;    // stop | limit (then chiMax <value>;)
            integration exact;   // exact | implicit
            implicitMaxStrainStep 0.02;  // optional, > 0: implicit stops
                                 // when beta*gammaDot*deltaT exceeds it
                                 // (eta_r error about half that value)
            planar      auto;    // auto | yes | no: closed-form 2x2 split
                                 // of E on 2D meshes (auto: when the mesh
                                 // has one empty direction)
            friction    pressure;    // pressure (self-consistent Pi) |
                                 // fixed (then fFixed <0..1>;): no Pi solve
            advection   on;      // transport of nn (off: homogeneous flows)
            stabilisation 1;     // factor on nuStab (both-sides term)
            wallGradient linear; // | quadratic: dU/dn on walls fixing U,
                                 // one-sided (first order at the face) or
                                 // through two cells (second order)
            steadyState auto;    // auto | yes | no: steady path, nn at
                                 // its local steady state each iteration
                                 // (auto: when ddt(U) is steadyState)
            maxTangentGain 100;  // cap on the pressure gain in nu_d (fold
                                 // of an S-curve); optional, >= 1
            regularisation none; // none | xiRelaxation (then gammaXi, ell):
                                 // xi a state relaxing over the strain
                                 // gammaXi, gradient term of length ell
            illPosed    warn;    // warn | stop | off: count the cells whose
            illPosedCheck 10;    // frozen-state mode stiffness is negative,
                                 // every 10 steps (and at steps 1, 2, 4,
                                 // 8) (optional)
            writeFields (Sigma xi f chi nuP nuStab jammed wellPosed
                         modeStiffness);   // optional
            initialNN   read;    // read | steady | isotropic | zero: nn at
                                 // the case's first time (optional)
            numerics    { }      // developers' comparisons (optional)
        }
    }
    Every entry is optional: the coefficients default to the paper's fit
    at phi = 0.56, the choices to their first word, each default used is
    printed; chiMax (jamming limit) and fFixed (friction fixed) have none.
    Unknown entries are reported with the closest known name (coeffReader).

    Ill-posedness diagnostic (shearThickeningWellPosedness.C): at frozen
    state a velocity mode u exp(i k.x) is damped only if its mode stiffness
    Q = dE:dSigma/dE:dE (dE = sym(u k^T)) is positive; where some mode the
    mesh can carry has Q < 0 the equations have lost ellipticity there and
    grid-scale modes grow (docs/wellposedness.md).  At steps 1, 2, 4, 8 ...
    below illPosedCheck, then every illPosedCheck steps, the smallest Q of
    each cell is evaluated
    (shearThickeningLocal::minModeStiffness) and the count logged; warn
    (default): a warning the first time and a log line at every check
    that finds any; stop: a fatal error naming the cell, the time and Q.
    Modes: wavevectors along the mesh directions with more than one layer
    of cells (all non-empty directions on a one-cell mesh), velocities in
    the solved components.
\*---------------------------------------------------------------------------*/

#ifndef shearThickening_H
#define shearThickening_H

#include "laminarModel.H"
#include "Enum.H"
#include "shearThickeningLocal.H"
#include "fusedPBiCGStab.H"

namespace Foam
{

class coeffReader;

namespace laminarModels
{

// One wall face's second point for wallGradient quadratic: across the
// internal face `face` (patch -1), or face patchFace of patch `patch`
// (coupled: the neighbour cell; else that face); u2 its velocity
struct wallGradientStencil
{
    label face;
    label patch;
    label patchFace;
    vector u2;
    scalar cw, cP, c2;
};

} // End namespace laminarModels


namespace laminarModels
{

template<class BasicTurbulenceModel>
class shearThickening
:
    public laminarModel<BasicTurbulenceModel>
{
public:

    enum class jammingPolicy { stop, limit };
    enum class integrationMethod { exact, implicit };
    enum class tangentType { frozen, consistent };
    enum class velocityGradientType { fluxConsistent, cellCentred };
    enum class stabilisationStencil { wide, compact };
    enum class wallGradientType { linear, quadratic };
    enum class planarMode { automatic, yes, no };
    enum class frictionModel { pressure, fixed };
    enum class steadyMode { automatic, yes, no };
    enum class splitType { balanced, plain };
    enum class nnSolveType { fused, segregated };
    enum class initialNNType { read, steady, isotropic, zero };
    enum class illPosedPolicy { warn, stop, off };
    enum class regularisationType { none, xiRelaxation, xiRelaxation3D };

    static const Enum<jammingPolicy> jammingPolicyNames;
    static const Enum<integrationMethod> integrationMethodNames;
    static const Enum<tangentType> tangentTypeNames;
    static const Enum<velocityGradientType> velocityGradientTypeNames;
    static const Enum<stabilisationStencil> stabilisationStencilNames;
    static const Enum<wallGradientType> wallGradientTypeNames;
    static const Enum<planarMode> planarModeNames;
    static const Enum<frictionModel> frictionModelNames;
    static const Enum<steadyMode> steadyModeNames;
    static const Enum<splitType> splitTypeNames;
    static const Enum<nnSolveType> nnSolveTypeNames;
    static const Enum<initialNNType> initialNNNames;
    static const Enum<illPosedPolicy> illPosedPolicyNames;
    static const Enum<regularisationType> regularisationTypeNames;

protected:

    // Coefficients
    shearThickeningLocal::parameters params_;
    jammingPolicy jamming_;
    integrationMethod integration_;
    Switch advection_;
    scalar stabilisation_;  // factor on nuStab in the both-sides term
    scalar maxTangentGain_; // bound of the pressure gain in nu_d
    // numerics {}: comparisons with the defaults (docs/numerics.md)
    splitType split_;       // local step / transport: balanced or plain
    nnSolveType nnSolve_;   // nn's transport fused, or OpenFOAM's operations
    tangentType tangent_;   // nn's response over dt in nu_d, or none
    velocityGradientType gradient_;  // L seen by the model
    stabilisationStencil stencil_;   // explicit side of the nuStab pair
    wallGradientType wallGradient_;  // dU/dn on walls: one-sided or quadratic
    scalar implicitMaxStrainStep_;   // bound on beta*gammaDot*dt (implicit)
    planarMode planar_;              // 2x2 split of E on 2D meshes
    frictionModel friction_;         // self-consistent or fixed f
    bool steady_;                    // steady path: nn at its steady state
    initialNNType initialNN_;        // nn at the case's first time
    regularisationType regularisation_;  // none: the published model
    bool xiRead_;                    // regularised: xi read at the start
    bool xiSet_;                     // ... or set to xi_inst since
    illPosedPolicy illPosed_;        // ill-posedness diagnostic
    label illPosedCheck_;            // ... every so many steps
    shearThickeningLocal::modeSpace modes_;  // modes the mesh can carry
    bool illPosedWarned_;            // the warning header given once
    labelList cellAddressing_;       // parallel: undecomposed cell labels
    mutable label growthTimeIndex_;  // checkGrowth: the step of ...
    mutable FixedList<scalar, 3> stepStrain_;  // ... the last 3 strains per step

    // State
    volSymmTensorField nn_;
    volScalarField Pi_;
    bool PiRead_;           // Pi was read: previous value valid from step 1
    label firstTimeIndex_;  // time index of the first correct()

    // Restart state: what the last correct() used besides the written
    // fields, so that validate() on a restart rebuilds its stress exactly.
    // Pi_0 (the old-time Pi, Newton's start and branch) is written by
    // GeometricField as U_0 is and read with Pi; dnnds, the response of nn
    // to the rate over the step (consistent tangent, in nuStab), here
    DimensionedField<symmTensor, volMesh> dnnds_;

    // Derived fields (written on request)
    volSymmTensorField Sigma_;
    volScalarField xi_;
    volScalarField f_;
    volScalarField chi_;
    volScalarField nuP_;
    volScalarField nuStab_;   // max(nuP, nu_d), before the factor
    volScalarField jammed_;
    volScalarField wellPosed_;      // 1: every mode stiffness positive
    volScalarField modeStiffness_;  // smallest mode stiffness (GREAT: none)

    // Explicit side of the nuStab pair, |Sf| dU/dn at the faces, from the
    // state of the last stress update
    surfaceVectorField stabFlux_;
    bool stabFluxValid_;

    // div(phi) of the current correct() call, formed once for the
    // transports of nn and xi (divPhi())
    mutable tmp<volScalarField> divPhi_;

    // The fused nn solve's block fields, kept between steps
    fusedPBiCGStab::workspace nnWorkspace_;
    const volScalarField& divPhi() const;

    void updateStabFlux(const volTensorField& gradU);

    // stabFlux_, updated first if no stress update has set it
    const surfaceVectorField& stabFlux() const;

    // The coefficient subdictionary (fatal error naming it if missing)
    const dictionary& coeffsSubDict() const;

    // Read and check the coefficients
    void readCoeffs();

    // Read numerics {} (or, with a warning, its entries at the top level)
    void readNumerics(coeffReader& d);

    // The numerics entries that differ from their defaults, for the log
    string numericsSummary() const;

    // Warn for a volume fraction at or above jamming, and for an ell
    // larger than the mesh or smaller than every cell
    void warnPhysicalScales() const;

    // nn read from the start time, or zero with zeroGradient patches
    static tmp<volSymmTensorField> readOrZeroNN
    (
        const IOobject& io,
        const fvMesh& mesh
    );

    // Restart state read from the start time if written there: dnnds
    // (consistent tangent), wellPosed and modeStiffness (when written)
    void readRestartState();

    // Whether the run starts at the case's first time
    bool startsAtFirstTime() const;

    // Set nn by initialNN (at the first time, or where nn was not found)
    void initialiseNN(const bool nnFound);

    // The label of a local cell in the undecomposed mesh (the one a user
    // finds in the case); the local label where none was written
    label globalCell(const label celli) const;

    // Stop on a start state no run can use: nn of wrong dimensions, not
    // finite or not positive semidefinite; Pi or U of wrong dimensions
    void checkStartState() const;

    // Stop on deltaT <= 0, a solvent viscosity out of range, or a velocity
    // gradient that is not finite or beyond maxMagnitude (diverging flow),
    // naming the cell and the time
    void checkInputs
    (
        const volTensorField& gradU,
        const volScalarField& nu,
        const scalar dt
    ) const;
    // Stop a diverging flow: the largest strain per step (gdtLocal, at
    // local cell celli) unresolved and doubling twice in a row
    void checkGrowth(const scalar gdtLocal, const label celli) const;

    // Read illPosed, illPosedCheck; the modes of this mesh
    void readIllPosed(coeffReader& d);

    // Whether step 4 (checkWellPosedness) runs at time index n
    bool wellPosednessDue(const label n) const;

    // E = symm(L) of each cell split into Ec and Ee (splitE), once per
    // correct() for the update, the stress and the diagnostic (each doing
    // its own split cost 7 % of correct(), docs/cost.md); at a step the
    // diagnostic runs (keepEigen), E's eigen-decomposition as well, where
    // the split computed one, which the diagnostic would repeat
    struct cellSplit
    {
        symmTensorField Ec, Ee;
        List<shearThickeningLocal::eigenPairs> eigen;

        cellSplit
        (
            const volTensorField& gradU,
            const shearThickeningLocal::parameters& p,
            const bool keepEigen = false
        )
        :
            Ec(gradU.size()),
            Ee(gradU.size()),
            eigen(keepEigen ? gradU.size() : 0)
        {
            forAll(gradU, celli)
            {
                shearThickeningLocal::eigenPairs* eig = nullptr;
                if (keepEigen)
                {
                    eig = &eigen[celli];
                    eig->valid = false;
                }
                shearThickeningLocal::splitE
                (
                    symm(gradU[celli]), p, Ec[celli], Ee[celli], eig
                );
            }
        }
    };

    // Every illPosedCheck steps: the smallest mode stiffness per cell,
    // the count of cells with a negative one, warn or stop
    void checkWellPosedness
    (
        const volTensorField& gradU,
        const cellSplit& split
    );

    // Stop if backward Euler's expected error exceeds implicitMaxStrainStep
    void checkImplicitStep(const volTensorField& gradU, const scalar dt) const;

    // Whether the old Pi is valid (read, or a step done since the start),
    // so that it selects the branch of the Pi solve
    bool havePreviousPi();

    // Before a step: dnnds zeroed; Pi_0 and dnnds written with the
    // fields where the step uses them (restart state)
    void resetStepState(const bool havePrev);

    // The old state's advection div(phi nn0) - nn0 div(phi), where the
    // balanced split or the steady path uses it; else invalid
    tmp<volSymmTensorField> advectionOld() const;

    // Regularised model: xi's old transport T(xi0) where the split
    // balances it (rate: xi's relaxation rate); else invalid
    tmp<volScalarField::Internal> xiTransportBalance
    (
        const tmp<volScalarField::Internal>& rate
    ) const;

    // Steady path: nn at the local steady state of each cell's L, with
    // the old advection adv0 (if valid) as its right-hand side
    void steadyLocal
    (
        const volTensorField& gradU,
        const tmp<volSymmTensorField>& adv0
    );

    // Step 1 of correct(): nn (and xi) from the old state over dt with L
    // frozen, and its response dAds to the rate (consistent tangent; else
    // zero).  adv0, xiT0: the old transports, which the local step carries
    // as constant sources with the opposite sign (balanced split; null:
    // none); xiRate: the regularised model's relaxation rate (xiRate())
    void advanceLocal
    (
        const volTensorField& gradU,
        const cellSplit& split,
        const scalar dt,
        DimensionedField<symmTensor, volMesh>& nnLocal,
        DimensionedField<symmTensor, volMesh>& dAds,
        DimensionedField<scalar, volMesh>& xiLocal,
        const volSymmTensorField* adv0 = nullptr,
        const volScalarField::Internal* xiT0 = nullptr,
        const volScalarField::Internal* xiRate = nullptr
    ) const;

    // Step 2 of correct(): the transport of nn from the local update
    // nnLocal, backward Euler over the step (minus adv0 where valid)
    void transportNN
    (
        const DimensionedField<symmTensor, volMesh>& nnLocal,
        const tmp<volSymmTensorField>& adv0
    );

    // Regularised model: whether xi has a transport step (advection or
    // the gradient term)
    bool transportsXi() const;

    // Regularised model: the relaxation rate gammaDot/gammaXi per cell
    tmp<volScalarField::Internal> xiRate(const volTensorField& gradU) const;

    // Regularised model: the old state's transport of xi, T(xi0) =
    // div(phi xi0) - xi0 div(phi) - rate ell^2 lap(xi0) (balanced split)
    tmp<volScalarField::Internal> xiTransportOld
    (
        const volScalarField::Internal& rate
    ) const;

    // Regularised model: the gradient term's Gauss laplacian of xi
    // (shearThickeningXiLaplacian.C): its snGrad scheme (invalid for
    // another laplacian scheme), fvc::laplacian(ell2, xi0) (its cell
    // values) and xiEqn -= rate*fvm::laplacian(ell2, xi), the latter on
    // xiEqn's coefficients, reusing the former's non-orthogonal correction
    // while xi holds xi0's values
    tmp<fv::snGradScheme<scalar>> xiSnGradScheme() const;
    tmp<scalarField> xiLaplacianOld(const dimensionedScalar& ell2) const;
    void subtractXiLaplacian
    (
        fvScalarMatrix& xiEqn,
        const volScalarField::Internal& rate,
        const dimensionedScalar& ell2
    );
    mutable tmp<surfaceScalarField> xiCorrection0_;

    // Regularised model: transport and gradient term of xi, implicit
    // over the step, from the local update xiLocal (minus transport0,
    // the old transport, where the split is balanced)
    void transportXi
    (
        const volScalarField::Internal& rate,
        const DimensionedField<scalar, volMesh>& xiLocal,
        const volScalarField::Internal* transport0
    );


    // grad U for the model (transpose of L): fluxConsistent or cellCentred
    tmp<volTensorField> velocityGradient() const;

    // wallGradient quadratic applies on this patch (a wall fixing U)
    bool quadraticWall(const label patchi) const;

    // Per wall face of patchi: the second point and the weights of the
    // parabola's outward gradient, cw u_w - cP u_P + c2 u_2
    List<wallGradientStencil> wallStencils(const label patchi) const;

    // Quadratic minus linear snGrad(U) on patch patchi (zero where
    // quadraticWall is false)
    tmp<vectorField> wallSnGradCorrection(const label patchi) const;

    // Add n (quadratic - linear) to the wall values of a gradient whose
    // wall-normal part is the linear snGrad (tangentialOnly: that part of it)
    void correctWallGradient
    (
        volTensorField& gradU,
        const bool tangentialOnly
    ) const;

    // Minus the (quadratic - linear) wall flux of laplacian(gamma +
    // gammaStab, U), implicit
    tmp<fvVectorMatrix> wallGradientCorrection
    (
        const volScalarField& gamma,
        const surfaceScalarField& gammaStab,
        const volVectorField& U
    ) const;

    // Names of the patches quadraticWall applies on
    wordList quadraticWallPatches() const;

    // The solvent's laplacian plus the stabilisation's implicit side
    tmp<fvVectorMatrix> viscousLaplacian
    (
        const tmp<volScalarField>& tgamma,
        const surfaceScalarField& nuPf,
        volVectorField& U
    ) const;

    // The momentum equation's stress terms given the particle and the
    // solvent's explicit stresses and gamma = alpha rho nuEff
    tmp<fvVectorMatrix> momentumTerms
    (
        const tmp<volSymmTensorField>& tparticle,
        const tmp<volTensorField>& tsolvent,
        const tmp<volScalarField>& tgamma,
        const surfaceScalarField& nuPf,
        volVectorField& U
    ) const;

    // Explicit side of the stabilisation pair, div(nuPf grad U)
    tmp<volVectorField> stabilisationExplicit
    (
        const surfaceScalarField& nuPf,
        const volVectorField& U
    ) const;

    // Evaluate the local model at one point; returns false if jammed
    bool evaluatePoint
    (
        const symmTensor& A,
        const tensor& L,
        const symmTensor& Ec,
        const symmTensor& Ee,
        const scalar nuS,
        const scalar PiPrev,
        const bool havePrev,
        const symmTensor& dAds,
        symmTensor& Sigma,
        scalar& Pi,
        scalar& xi,
        scalar& f,
        scalar& chi,
        scalar& nuP,
        scalar& nuStab,
        bool& limited
    ) const;

    // Stress, Pi and diagnostics from the current nn and grad U (step 3
    // of correct()); dAds: response of nn to the rate over the step
    void evaluateStress
    (
        const volTensorField& gradU,
        const cellSplit& split,
        const DimensionedField<symmTensor, volMesh>& dAds,
        const bool havePrev
    );

public:

    typedef typename BasicTurbulenceModel::alphaField alphaField;
    typedef typename BasicTurbulenceModel::rhoField rhoField;
    typedef typename BasicTurbulenceModel::transportModel transportModel;

    TypeName("shearThickening");

    shearThickening
    (
        const alphaField& alpha,
        const rhoField& rho,
        const volVectorField& U,
        const surfaceScalarField& alphaRhoPhi,
        const surfaceScalarField& phi,
        const transportModel& transport,
        const word& propertiesName = turbulenceModel::propertiesName,
        const word& type = typeName
    );

    virtual ~shearThickening() = default;

    virtual bool read();

    //- Evaluate the stress of the initial state
    virtual void validate();

    const shearThickeningLocal::parameters& parameters() const
    {
        return params_;
    }

    //- The regularised model (xi a relaxing state) is selected
    bool regularised() const
    {
        return regularisation_ != regularisationType::none;
    }

    //- Physical particle stress (kinematic, tension positive)
    const volSymmTensorField& Sigma() const { return Sigma_; }

    //- Microstructure <nn>
    const volSymmTensorField& nn() const { return nn_; }
    volSymmTensorField& nn() { return nn_; }

    //- Particle pressure, jamming coordinate, friction fraction, stiffness
    const volScalarField& Pi() const { return Pi_; }
    const volScalarField& xi() const { return xi_; }
    const volScalarField& f() const { return f_; }
    const volScalarField& chi() const { return chi_; }
    const volScalarField& nuP() const { return nuP_; }
    const volScalarField& nuStab() const { return nuStab_; }

    //- Reynolds-stress analogue: minus the physical particle stress
    virtual tmp<volSymmTensorField> R() const;

    //- Minus the physical deviatoric stress (solvent + particles)
    virtual tmp<volSymmTensorField> devRhoReff() const;

    virtual tmp<fvVectorMatrix> divDevRhoReff(volVectorField& U) const;

    virtual tmp<fvVectorMatrix> divDevRhoReff
    (
        const volScalarField& rho,
        volVectorField& U
    ) const;

    //- Advance nn over the current time step and update the stress
    virtual void correct();

    //- Regularised model: xi = xi_inst of the current nn and U where no xi
    //  was read (once), or always with force (a driver that sets nn)
    void initialiseXi(const bool force = false);

    //- Regularised model: xi was read from the start time
    bool xiRead() const { return xiRead_; }

    //- Update the stress from the current nn and U without advancing nn
    //  (e.g. to output the initial state); nn response taken as frozen
    void updateStress();

    //- As updateStress(), choosing the Pi branch nearest the old-time Pi
    //  (continueBranch) or the smallest root
    void updateStress(const bool continueBranch);
};

} // End namespace laminarModels
} // End namespace Foam

#ifdef NoRepository
    #include "shearThickening.C"
#endif

#endif
