/*---------------------------------------------------------------------------*\
    shearThickening: construction, read(), validate() and the time step,
    correct().  The pieces live in files of one concern each, included
    here (template class):
      shearThickeningCoeffs.C            choice names, readCoeffs() and checks
      shearThickeningInitial.C           initialNN, checks of the start state
      shearThickeningChecks.C            checks of deltaT, nu and L per step
      shearThickeningVelocityGradient.C  L seen by the model
      shearThickeningUpdate.C            steps 1 and 3 of correct() per cell
      shearThickeningCoupling.C          R(), devRhoReff(), divDevRhoReff()
      shearThickeningWellPosedness.C     the ill-posedness diagnostic
      shearThickeningRegularisation.C    the regularised model's xi
\*---------------------------------------------------------------------------*/

#include "shearThickening.H"
#include "fvc.H"
#include "fvm.H"
#include "wordRes.H"
#include "gaussGrad.H"
#include "coeffReader.H"
#include "functionObject.H"

#include "shearThickeningCoeffs.C"
#include "shearThickeningInitial.C"
#include "shearThickeningChecks.C"
#include "shearThickeningVelocityGradient.C"
#include "shearThickeningWallGradient.C"
#include "shearThickeningUpdate.C"
#include "shearThickeningCoupling.C"
#include "shearThickeningWellPosedness.C"
#include "shearThickeningRegularisation.C"

namespace Foam
{
namespace laminarModels
{

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

template<class BasicTurbulenceModel>
shearThickening<BasicTurbulenceModel>::shearThickening
(
    const alphaField& alpha,
    const rhoField& rho,
    const volVectorField& U,
    const surfaceScalarField& alphaRhoPhi,
    const surfaceScalarField& phi,
    const transportModel& transport,
    const word& propertiesName,
    const word& type
)
:
    laminarModel<BasicTurbulenceModel>
    (
        type, alpha, rho, U, alphaRhoPhi, phi, transport, propertiesName
    ),
    params_(),
    jamming_(jammingPolicy::stop),
    integration_(integrationMethod::exact),
    advection_(true),
    split_(splitType::balanced),
    stabilisation_(1),
    maxTangentGain_(100),
    tangent_(tangentType::consistent),
    gradient_(velocityGradientType::fluxConsistent),
    stencil_(stabilisationStencil::wide),
    wallGradient_(wallGradientType::linear),
    implicitMaxStrainStep_(0.02),
    planar_(planarMode::automatic),
    friction_(frictionModel::pressure),
    steady_(false),
    initialNN_(initialNNType::read),
    regularisation_(regularisationType::none),
    xiRead_(false),
    xiSet_(false),
    illPosed_(illPosedPolicy::warn),
    illPosedCheck_(10),
    modes_(),
    illPosedWarned_(false),
    nn_
    (
        IOobject
        (
            IOobject::groupName("nn", alphaRhoPhi.group()),
            this->runTime_.timeName(),
            this->mesh_,
            IOobject::NO_READ,
            IOobject::AUTO_WRITE
        ),
        readOrZeroNN
        (
            IOobject
            (
                IOobject::groupName("nn", alphaRhoPhi.group()),
                this->runTime_.timeName(),
                this->mesh_
            ),
            this->mesh_
        )
    ),
    Pi_
    (
        IOobject
        (
            IOobject::groupName("Pi", alphaRhoPhi.group()),
            this->runTime_.timeName(),
            this->mesh_,
            IOobject::READ_IF_PRESENT,
            IOobject::AUTO_WRITE
        ),
        this->mesh_,
        dimensionedScalar(sqr(dimVelocity), Zero)
    ),
    PiRead_(false),
    firstTimeIndex_(-1),
    dnnds_
    (
        IOobject
        (
            IOobject::groupName("dnnds", alphaRhoPhi.group()),
            this->runTime_.timeName(),
            this->mesh_,
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        this->mesh_,
        dimensionedSymmTensor(dimless, Zero)
    ),
    Sigma_
    (
        diagnosticIO("Sigma", this->mesh_),
        this->mesh_,
        dimensionedSymmTensor(sqr(dimVelocity), Zero)
    ),
    xi_
    (
        diagnosticIO("xi", this->mesh_),
        this->mesh_,
        dimensionedScalar(dimless, Zero),
        xiPatchType(this->coeffDict())
    ),
    f_(diagnosticIO("f", this->mesh_), this->mesh_, dimensionedScalar(dimless, Zero)),
    chi_(diagnosticIO("chi", this->mesh_), this->mesh_, dimensionedScalar(dimless, Zero)),
    nuP_(diagnosticIO("nuP", this->mesh_), this->mesh_, dimensionedScalar(dimViscosity, Zero)),
    nuStab_(diagnosticIO("nuStab", this->mesh_), this->mesh_, dimensionedScalar(dimViscosity, Zero)),
    jammed_(diagnosticIO("jammed", this->mesh_), this->mesh_, dimensionedScalar(dimless, Zero)),
    wellPosed_(diagnosticIO("wellPosed", this->mesh_), this->mesh_, dimensionedScalar("one", dimless, 1)),
    modeStiffness_
    (
        diagnosticIO("modeStiffness", this->mesh_),
        this->mesh_,
        dimensionedScalar("great", dimViscosity, GREAT)
    ),
    stabFlux_
    (
        diagnosticIO("stabFlux", this->mesh_),
        this->mesh_,
        dimensionedVector(dimVelocity*dimLength, Zero)
    ),
    stabFluxValid_(false)
{
    PiRead_ = IOobject
    (
        Pi_.name(),
        this->runTime_.timeName(),
        this->mesh_,
        IOobject::MUST_READ
    ).typeHeaderOk<volScalarField>(true);

    const bool nnFound = IOobject
    (
        nn_.name(),
        this->runTime_.timeName(),
        this->mesh_,
        IOobject::MUST_READ
    ).typeHeaderOk<volSymmTensorField>(false);

    readCoeffs();
    readRestartState();
    initialiseNN(nnFound);
    // Boundary values from the cells, whatever was read: decomposePar gives
    // a processor face that was on a cyclic the owner cell's value instead
    // of the neighbour's, so an unevaluated nn differs from the serial one
    // there (2e-5 after one step in a box split across its periodic flow
    // direction).  Idempotent on a restart: written values are evaluated.
    nn_.correctBoundaryConditions();
    checkStartState();

    // Keep old-time copies: each correct() restarts from the old state, so
    // repeated calls within one time step (outer correctors) are consistent
    nn_.oldTime();
    Pi_.oldTime();

    // Regularised model: xi is state, read if present (else xi_inst of
    // the first state evaluated, initialiseXi())
    if (regularised())
    {
        IOobject xiIO
        (
            xi_.name(), this->runTime_.timeName(), this->mesh_,
            IOobject::MUST_READ, IOobject::NO_WRITE, false
        );
        xiRead_ = xiIO.typeHeaderOk<volScalarField>(true);
        if (xiRead_)
        {
            xi_ == volScalarField(xiIO, this->mesh_);
            xi_.correctBoundaryConditions();    // as nn above
        }
        xi_.oldTime();
    }

    if (type == typeName)
    {
        this->printCoeffs(type);
        Info<< "    shearThickening: xiJ1 " << params_.xiJ1
            << " xiJ2 " << params_.xiJ2
            << " jamming " << jammingPolicyNames[jamming_]
            << " integration " << integrationMethodNames[integration_]
            << " advection " << advection_
            << " split " << splitTypeNames[split_]
            << " tangent " << tangentTypeNames[tangent_]
            << " velocityGradient " << velocityGradientTypeNames[gradient_]
            << " stabilisationStencil " << stabilisationStencilNames[stencil_]
            << " wallGradient " << wallGradientTypeNames[wallGradient_]
            << " planar " << planarModeNames[planar_]
            << (params_.emptyAxis >= 0 ? " (2x2 split)" : " (3D split)")
            << " friction " << frictionModelNames[friction_]
            << (steady_ ? " steadyState yes" : "")
            << " initialNN " << initialNNNames[initialNN_]
            << " regularisation " << regularisationTypeNames[regularisation_]
            << (regularised() && xiRead_ ? " (xi read)" : "")
            << " illPosed " << illPosedPolicyNames[illPosed_]
            << (PiRead_ ? " (Pi read: continuing its branch)" : "")
            << endl;
        if (wallGradient_ == wallGradientType::quadratic)
        {
            const wordList walls(quadraticWallPatches());
            if (walls.empty())
            {
                WarningInFunction
                    << "wallGradient quadratic: no wall patch fixes U,"
                    << " so it applies nowhere" << endl;
            }
            Info<< "    shearThickening: wallGradient quadratic on "
                << walls << endl;
        }
    }

    // A solver's -postProcess (OpenFOAM's postProcess.H) builds the model at
    // each selected time and runs the function objects without calling
    // validate(): evaluate the read state's stress here as validate() does,
    // so that wallShearStress and forces see the particle stress of the run
    if (functionObject::postProcess)
    {
        shearThickening<BasicTurbulenceModel>::validate();
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

template<class BasicTurbulenceModel>
bool shearThickening<BasicTurbulenceModel>::read()
{
    if (laminarModel<BasicTurbulenceModel>::read())
    {
        readCoeffs();
        return true;
    }
    return false;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::validate()
{
    laminarModel<BasicTurbulenceModel>::validate();
    // Stress of the initial state, so that the first momentum solve (and
    // the first after a restart) does not run with Sigma = 0.  On a restart
    // from a written time with Pi_0 and dnnds: the last correct()'s stress
    // exactly (same nn, U, phi, old Pi and tangent), so the run continues
    // bit for bit; without them: Pi re-solved from the read one, the
    // tangent frozen (round-off away from the uninterrupted run)
    initialiseXi();
    tmp<volTensorField> tgradU(velocityGradient());
    checkInputs(tgradU(), this->nu()(), this->runTime_.deltaTValue());
    evaluateStress(tgradU(), dnnds_, PiRead_);
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::correct()
{
    laminarModel<BasicTurbulenceModel>::correct();
    initialiseXi();

    const Time& runTime = this->runTime_;
    if (firstTimeIndex_ < 0)
    {
        firstTimeIndex_ = runTime.timeIndex();
    }
    // The previous Pi selects the branch; without it the smallest root
    const bool havePrev = PiRead_ || runTime.timeIndex() > firstTimeIndex_;
    const scalar dt = runTime.deltaTValue();

    // L = T(gradU) seen by the model, frozen over the step
    tmp<volTensorField> tgradU(velocityGradient());
    const volTensorField& gradU = tgradU();
    checkInputs(gradU, this->nu()(), dt);

    DimensionedField<symmTensor, volMesh> nnLocal
    (
        IOobject("nnLocal", runTime.timeName(), this->mesh_),
        this->mesh_,
        dimensionedSymmTensor(dimless, Zero)
    );
    // dnn/ds of the update under L -> sL, for the consistent tangent
    DimensionedField<symmTensor, volMesh>& dAds = dnnds_;
    dAds = dimensionedSymmTensor(dimless, Zero);
    // Restart state written with the fields: Pi_0 where the branch came
    // from the old Pi, dnnds where it is not zero
    Pi_.oldTime().writeOpt() =
        havePrev ? IOobject::AUTO_WRITE : IOobject::NO_WRITE;
    dAds.writeOpt() =
        tangent_ == tangentType::consistent && !steady_
      ? IOobject::AUTO_WRITE : IOobject::NO_WRITE;
    // Balanced splitting (Speth, Green, MacNamara & Strang, SIAM J. Numer.
    // Anal. 51, 2013): the local step carries minus the advection of the
    // old state as a constant source, the transport step only the change
    // of the advection over the step.  A plain split (local step, then
    // transport) has a steady state that depends on dt: the exact local
    // relaxation over dt and the implicit transport over dt do not cancel,
    // an O(beta gammaDot dt) error wherever nn is advected (the wide-gap
    // wedge's steady torque was 10 % low at 50 steps per 1/Omega).  Here,
    // at a steady state (nn = nn.oldTime()) the transport step is the
    // identity and the local step's fixed point is M nn + s = div(phi nn)
    // - nn div(phi), the discrete steady equation, whatever dt.  Transients
    // stay first order in dt.  The regularised model balances xi likewise,
    // with its whole transport step T(xi) (advection and the implicit
    // gradient term, whose plain split would scale ell^2 at a steady state
    // by r dt/(1 - exp(-r dt)), r = gammaDot/gammaXi).  'split plain'
    // keeps the Lie split, to measure what the balancing costs and changes.
    const surfaceScalarField& phi = this->phi_;
    const word divScheme("div(" + phi.name() + ',' + nn_.name() + ')');
    const bool balanced = advection_ && split_ == splitType::balanced;
    tmp<volSymmTensorField> tadv0;
    if (balanced || (steady_ && advection_))
    {
        const volSymmTensorField& nn0 = nn_.oldTime();
        tadv0 = fvc::div(phi, nn0, divScheme) - fvc::div(phi)*nn0;
        tadv0.ref().rename("advection0");
    }
    // regularised: xi over the step, L frozen
    DimensionedField<scalar, volMesh> xiLocal
    (
        IOobject("xiLocal", runTime.timeName(), this->mesh_),
        this->mesh_,
        dimensionedScalar(dimless, Zero)
    );

    if (steady_)
    {
        // Steady path (simpleFoam): each iteration puts nn at the steady
        // state of its cell's L, M nn + s = [div(phi nn) - nn div(phi)] of
        // the previous iterate: one 6x6 solve per cell, exact where nothing
        // is advected (simple shear: nn does not depend on the rate, so
        // the consistent tangent's dAds is zero), a fixed-point iteration
        // along with the SIMPLE one where something is.  A cell with E = 0
        // (no relaxation) keeps its nn.
        const volSymmTensorField& nn0 = nn_.oldTime();
        forAll(nn_, celli)
        {
            const symmTensor c
            (
                advection_ ? symmTensor(-tadv0()[celli]) : symmTensor::zero
            );
            symmTensor A(nn0[celli]);
            shearThickeningLocal::steadyMicrostructure
            (
                gradU[celli].T(), params_, c, A
            );
            nn_[celli] = A;
        }
        nn_.correctBoundaryConditions();
        evaluateStress(gradU, dAds, havePrev);
        return;
    }

    // 1. Local microstructure update from the old state, L frozen (minus
    //    the old state's advection as a constant source)
    tmp<volSymmTensorField> tsource;
    if (balanced)
    {
        tsource = -tadv0();
    }
    tmp<volScalarField::Internal> txiRate, txiT0, txiSource;
    if (regularised())
    {
        txiRate = xiRate(gradU);
        if (transportsXi())
        {
            if (split_ == splitType::balanced)
            {
                txiT0 = xiTransportOld(txiRate());
                txiSource = -txiT0();
            }
        }
    }
    advanceLocal
    (
        gradU, dt, nnLocal, dAds, xiLocal,
        balanced ? &tsource() : nullptr,
        txiSource.valid() ? &txiSource() : nullptr
    );

    // 2. Advection: (nn - nnLocal)/dt + div(phi nn) - nn div(phi)
    //    = [div(phi nn) - nn div(phi)] of the old state, backward Euler
    if (advection_)
    {
        const dimensionedScalar rDt("rDt", inv(dimTime), 1.0/dt);
        fvSymmTensorMatrix nnEqn
        (
            fvm::Sp(rDt, nn_)
          + fvm::div(phi, nn_, divScheme)
          - fvm::Sp(fvc::div(phi), nn_)
         ==
            rDt*nnLocal
        );
        if (balanced)
        {
            nnEqn -= tadv0();   // onto the right-hand side
        }
        nnEqn.relax();
        nnEqn.solve();
    }
    else
    {
        nn_.primitiveFieldRef() = nnLocal;
        nn_.correctBoundaryConditions();
    }

    if (regularised())
    {
        transportXi
        (
            txiRate(), xiLocal, txiT0.valid() ? &txiT0() : nullptr
        );
    }

    // 3. Stress in cells and on non-coupled boundary faces
    evaluateStress(gradU, dAds, havePrev);

    // 4. The ill-posedness diagnostic at steps 1, 2, 4, 8, ... below
    //    illPosedCheck (a start-up is where thickening first appears), then
    //    every illPosedCheck steps, counted by the time index (read back
    //    from uniform/time on a restart), so that a restarted run checks,
    //    warns and stops at the steps of the uninterrupted one
    const label n = runTime.timeIndex();
    if
    (
        illPosed_ != illPosedPolicy::off
     && (((n & (n - 1)) == 0 && n < illPosedCheck_) || n % illPosedCheck_ == 0)
    )
    {
        checkWellPosedness(gradU);
    }
}

} // End namespace laminarModels
} // End namespace Foam
