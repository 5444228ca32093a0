/*---------------------------------------------------------------------------*\
    shearThickening: construction, read(), validate() and the time step,
    correct().  The pieces live in files of one concern each, included
    here (template class):
      shearThickeningCoeffs.C            choice names, readCoeffs() and checks
      shearThickeningInitial.C           initialNN, checks of the start state
      shearThickeningChecks.C            checks of deltaT, nu and L per step
      shearThickeningVelocityGradient.C  L seen by the model
      shearThickeningUpdate.C            steps 1 and 3 of correct() per cell
      shearThickeningTransport.C         step 2 for nn, the balanced split
      shearThickeningCoupling.C          R(), devRhoReff(), divDevRhoReff()
      shearThickeningWellPosedness.C     the ill-posedness diagnostic
      shearThickeningRegularisation.C    the regularised model's xi
\*---------------------------------------------------------------------------*/

#include "shearThickening.H"
#include "fvc.H"
#include "fvm.H"
#include "wordRes.H"
#include "gaussGrad.H"
#include "linear.H"
#include "gaussLaplacianScheme.H"
#include "snGradScheme.H"
#include "coeffReader.H"
#include "fusedPBiCGStab.H"
#include "fusedConvection.H"
#include "fusedDivergence.H"
#include "functionObject.H"

#include "shearThickeningCoeffs.C"
#include "shearThickeningInitial.C"
#include "shearThickeningChecks.C"
#include "shearThickeningVelocityGradient.C"
#include "shearThickeningWallGradient.C"
#include "shearThickeningUpdate.C"
#include "shearThickeningTransport.C"
#include "shearThickeningCoupling.C"
#include "shearThickeningWellPosedness.C"
#include "shearThickeningRegularisation.C"
#include "shearThickeningXiLaplacian.C"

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
    stabilisation_(1),
    maxTangentGain_(100),
    split_(splitType::balanced),
    nnSolve_(nnSolveType::fused),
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
    cellAddressing_(),
    growthTimeIndex_(-1),
    stepStrain_(scalar(0)),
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

    // decomposePar's map to the undecomposed mesh, for messages
    if (Pstream::parRun())
    {
        IOobject addrIO
        (
            "cellProcAddressing", this->mesh_.facesInstance(),
            polyMesh::meshSubDir, this->mesh_,
            IOobject::READ_IF_PRESENT, IOobject::NO_WRITE, false
        );
        if (addrIO.typeHeaderOk<labelIOList>(true))
        {
            cellAddressing_ = labelIOList(addrIO);
        }
    }

    readCoeffs();
    readRestartState();
    initialiseNN(nnFound);
    // Boundary values from the cells, whatever was read: decomposePar gives
    // a processor face that was on a cyclic the owner cell's value instead
    // of the neighbour's, so an unevaluated nn differs from the serial one
    // there (docs/numerics.md).  Idempotent on a restart: written values
    // are evaluated.
    nn_.correctBoundaryConditions();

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
    checkStartState();

    if (type == typeName)
    {
        this->printCoeffs(type);
        Info<< "    shearThickening: xiJ1 " << params_.xiJ1
            << " xiJ2 " << params_.xiJ2
            << " jamming " << jammingPolicyNames[jamming_]
            << " integration " << integrationMethodNames[integration_]
            << " advection " << advection_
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
        const string numerics(numericsSummary());
        if (!numerics.empty())
        {
            Info<< "    shearThickening: numerics { " << numerics.c_str()
                << " }" << endl;
        }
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
    evaluateStress(tgradU(), cellSplit(tgradU(), params_), dnnds_, PiRead_);
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::correct()
{
    laminarModel<BasicTurbulenceModel>::correct();
    initialiseXi();
    divPhi_.clear();    // phi is this call's
    xiCorrection0_.clear();

    // The previous Pi selects the branch; without it the smallest root
    const bool havePrev = havePreviousPi();
    const scalar dt = this->runTime_.deltaTValue();

    // L = T(grad U) seen by the model, frozen over the step
    tmp<volTensorField> tgradU(velocityGradient());
    const volTensorField& gradU = tgradU();
    checkInputs(gradU, this->nu()(), dt);
    resetStepState(havePrev);
    const bool checkDue =
        !steady_ && wellPosednessDue(this->runTime_.timeIndex());
    const cellSplit split(gradU, params_, checkDue);

    // The old state's transports: the balanced split's sources (and nn's,
    // the steady path's right-hand side)
    const tmp<volSymmTensorField> tadv0(advectionOld());
    const tmp<volScalarField::Internal> txiRate
    (
        regularised() ? xiRate(gradU) : tmp<volScalarField::Internal>()
    );
    const tmp<volScalarField::Internal> txiT0(xiTransportBalance(txiRate));

    if (steady_)
    {
        // Steady path (simpleFoam): nn at its local steady state replaces
        // steps 1 and 2, so each iteration is a fixed-point step
        steadyLocal(gradU, tadv0);
        evaluateStress(gradU, split, dnnds_, havePrev);
        return;
    }

    // 1. nn (and xi) over dt with L frozen, from the old state, so that
    //    repeated calls within a step (outer correctors) agree
    auto nnLocal(stepField<symmTensor>("nnLocal", this->mesh_));
    auto xiLocal(stepField<scalar>("xiLocal", this->mesh_));
    advanceLocal
    (
        gradU, split, dt, nnLocal, dnnds_, xiLocal, orNull(tadv0),
        orNull(txiT0), orNull(txiRate)
    );

    // 2. Transport of nn and xi from the local state: implicit, so no
    //    Courant limit; balanced, so a steady state does not depend on dt
    transportNN(nnLocal, tadv0);
    if (regularised())
    {
        transportXi(txiRate(), xiLocal, orNull(txiT0));
    }

    // 3. Stress and nuStab from the new nn, in cells and on non-coupled
    //    boundary faces, so that wall stresses are the model's
    evaluateStress(gradU, split, dnnds_, havePrev);

    // 4. Where grid-scale modes can grow (the ill-posedness diagnostic),
    //    at the steps it is due
    if (checkDue)
    {
        checkWellPosedness(gradU, split);
    }
}


template<class BasicTurbulenceModel>
bool shearThickening<BasicTurbulenceModel>::havePreviousPi()
{
    const label n = this->runTime_.timeIndex();
    if (firstTimeIndex_ < 0)
    {
        firstTimeIndex_ = n;
    }
    return PiRead_ || n > firstTimeIndex_;
}


} // End namespace laminarModels
} // End namespace Foam
