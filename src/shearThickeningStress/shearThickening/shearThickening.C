#include "shearThickening.H"
#include "fvc.H"
#include "fvm.H"
#include "wordRes.H"
#include "gaussGrad.H"

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::jammingPolicy>
shearThickening<BasicTurbulenceModel>::jammingPolicyNames
({
    { jammingPolicy::stop, "stop" },
    { jammingPolicy::limit, "limit" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::integrationMethod>
shearThickening<BasicTurbulenceModel>::integrationMethodNames
({
    { integrationMethod::exact, "exact" },
    { integrationMethod::implicit, "implicit" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::tangentType>
shearThickening<BasicTurbulenceModel>::tangentTypeNames
({
    { tangentType::frozen, "frozen" },
    { tangentType::consistent, "consistent" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::velocityGradientType>
shearThickening<BasicTurbulenceModel>::velocityGradientTypeNames
({
    { velocityGradientType::fluxConsistent, "fluxConsistent" },
    { velocityGradientType::cellCentred, "cellCentred" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::stabilisationStencil>
shearThickening<BasicTurbulenceModel>::stabilisationStencilNames
({
    { stabilisationStencil::wide, "wide" },
    { stabilisationStencil::compact, "compact" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::planarMode>
shearThickening<BasicTurbulenceModel>::planarModeNames
({
    { planarMode::automatic, "auto" },
    { planarMode::yes, "yes" },
    { planarMode::no, "no" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::frictionModel>
shearThickening<BasicTurbulenceModel>::frictionModelNames
({
    { frictionModel::pressure, "pressure" },
    { frictionModel::fixed, "fixed" },
});


namespace
{

// Read a scalar coefficient and check lo <(=) value <(=) hi
inline scalar readChecked
(
    const dictionary& d,
    const word& key,
    const scalar lo,
    const bool loIncl,
    const scalar hi,
    const bool hiIncl,
    const char* range
)
{
    const scalar v = d.get<scalar>(key);
    const bool ok =
        (loIncl ? v >= lo : v > lo) && (hiIncl ? v <= hi : v < hi);
    if (!ok)
    {
        FatalIOErrorInFunction(d)
            << "Coefficient " << key << " = " << v
            << " is out of range; allowed: " << range
            << exit(FatalIOError);
    }
    return v;
}

// "a b c" for error messages (Enum's own output is "3(a b c)")
inline string joinWords(const UList<word>& words)
{
    string out;
    for (const word& w : words)
    {
        out += (out.empty() ? "" : " ") + w;
    }
    return out;
}

// Read a word choice; OpenFOAM's Enum error does not name the entry, so
// the word is read here and checked: "key word: unknown; allowed: ..."
template<class EnumType>
inline EnumType readChoice
(
    const dictionary& d,
    const word& key,
    const Enum<EnumType>& names,
    const EnumType deflt,
    const bool required
)
{
    if (!d.found(key))
    {
        if (required)
        {
            FatalIOErrorInFunction(d)
                << "Entry " << key << " missing; allowed: "
                << joinWords(names.toc()) << exit(FatalIOError);
        }
        return deflt;
    }
    const word w(d.get<word>(key));
    if (!names.found(w))
    {
        FatalIOErrorInFunction(d)
            << key << ' ' << w << ": unknown; allowed: "
            << joinWords(names.toc()) << exit(FatalIOError);
    }
    return names[w];
}

// Switch with the same kind of message
inline Switch readSwitch(const dictionary& d, const word& key, const bool deflt)
{
    if (!d.found(key))
    {
        return Switch(deflt);
    }
    const word w(d.get<word>(key));
    const Switch sw(w, true);
    if (!sw.valid())
    {
        FatalIOErrorInFunction(d)
            << key << ' ' << w << ": unknown; allowed: on off yes no"
            << " true false" << exit(FatalIOError);
    }
    return sw;
}

const wordList diagnosticNames
({"Sigma", "xi", "f", "chi", "nuP", "nuStab", "jammed"});

inline IOobject diagnosticIO(const word& name, const fvMesh& mesh)
{
    return IOobject
    (
        name,
        mesh.time().timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    );
}

} // End anonymous namespace


// * * * * * * * * * * * * * * Private Functions * * * * * * * * * * * * * //

template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::readCoeffs()
{
    const dictionary& d = this->coeffDict();
    shearThickeningLocal::parameters& p = params_;

    p.alpha = readChecked(d, "alpha", 0, true, VGREAT, true, "alpha >= 0");
    p.chi0 = readChecked(d, "chi0", 0, false, VGREAT, true, "chi0 > 0");
    p.beta = readChecked(d, "beta", 3, false, VGREAT, true, "beta > 3");
    p.phi = readChecked(d, "phi", 0, false, 1, false, "0 < phi < 1");

    const dimensionedScalar PiStar("PiStar", sqr(dimVelocity), d);
    if (!(PiStar.value() > 0))
    {
        FatalIOErrorInFunction(d)
            << "Coefficient PiStar = " << PiStar.value()
            << " is out of range; allowed: PiStar > 0 [m2/s2, kinematic]"
            << exit(FatalIOError);
    }
    p.PiStar = PiStar.value();

    const bool byXi = d.found("xiJ1") || d.found("xiJ2");
    const bool byPhi = d.found("phiJ1") || d.found("phiJ2");
    if (byXi == byPhi)
    {
        FatalIOErrorInFunction(d)
            << "Give the jamming points either as xiJ1, xiJ2 or as"
            << " phiJ1, phiJ2 (exactly one pair)" << exit(FatalIOError);
    }
    if (byXi)
    {
        p.xiJ1 = readChecked(d, "xiJ1", 0, false, VGREAT, true, "xiJ1 > 0");
        p.xiJ2 = readChecked(d, "xiJ2", 0, false, VGREAT, true, "xiJ2 > 0");
        if (!(p.xiJ2 < p.xiJ1))
        {
            FatalIOErrorInFunction(d)
                << "xiJ2 = " << p.xiJ2 << " must be < xiJ1 = " << p.xiJ1
                << " (frictional jamming before frictionless)"
                << exit(FatalIOError);
        }
    }
    else
    {
        const scalar phiJ1 =
            readChecked(d, "phiJ1", 0, false, 1, false, "0 < phiJ1 < 1");
        const scalar phiJ2 =
            readChecked(d, "phiJ2", 0, false, 1, false, "0 < phiJ2 < 1");
        if (!(phiJ2 < phiJ1))
        {
            FatalIOErrorInFunction(d)
                << "phiJ2 = " << phiJ2 << " must be < phiJ1 = " << phiJ1
                << exit(FatalIOError);
        }
        // Steady simple-shear A is proportional to phi, so xi_inf(phiJ)
        // is one steady 6x6 solve per jamming point
        p.xiJ1 = shearThickeningLocal::steadyShearXi(p.beta, phiJ1);
        p.xiJ2 = shearThickeningLocal::steadyShearXi(p.beta, phiJ2);
        Info<< "    shearThickening: phiJ1 " << phiJ1 << " -> xiJ1 " << p.xiJ1
            << ", phiJ2 " << phiJ2 << " -> xiJ2 " << p.xiJ2 << endl;
    }

    jamming_ = readChoice
    (
        d, "jamming", jammingPolicyNames, jammingPolicy::stop, true
    );
    p.limit = (jamming_ == jammingPolicy::limit);
    p.chiMax = VGREAT;
    if (p.limit)
    {
        p.chiMax = readChecked
        (
            d, "chiMax", p.chi0, false, VGREAT, true, "chiMax > chi0"
        );
    }

    integration_ = readChoice
    (
        d, "integration", integrationMethodNames, integrationMethod::exact,
        false
    );
    advection_ = readSwitch(d, "advection", true);
    stabilisation_ = d.getOrDefault<scalar>("stabilisation", 1);
    if (!(stabilisation_ >= 0))
    {
        FatalIOErrorInFunction(d)
            << "Coefficient stabilisation = " << stabilisation_
            << " is out of range; allowed: stabilisation >= 0"
            << exit(FatalIOError);
    }
    maxTangentGain_ = d.getOrDefault<scalar>("maxTangentGain", 100);
    if (!(maxTangentGain_ >= 1) || !std::isfinite(maxTangentGain_))
    {
        FatalIOErrorInFunction(d)
            << "Coefficient maxTangentGain = " << maxTangentGain_
            << " is out of range; allowed: finite, >= 1"
            << exit(FatalIOError);
    }
    tangent_ = readChoice
    (
        d, "tangent", tangentTypeNames, tangentType::consistent, false
    );
    gradient_ = readChoice
    (
        d, "velocityGradient", velocityGradientTypeNames,
        velocityGradientType::fluxConsistent, false
    );
    stencil_ = readChoice
    (
        d, "stabilisationStencil", stabilisationStencilNames,
        stabilisationStencil::wide, false
    );

    implicitMaxStrainStep_ =
        d.getOrDefault<scalar>("implicitMaxStrainStep", 0.02);
    if (!(implicitMaxStrainStep_ > 0) || !std::isfinite(implicitMaxStrainStep_))
    {
        FatalIOErrorInFunction(d)
            << "Coefficient implicitMaxStrainStep = " << implicitMaxStrainStep_
            << " is out of range; allowed: finite, > 0"
            << exit(FatalIOError);
    }

    // Planar split: only with exactly one empty direction (nSolutionD 2;
    // a wedge is 2D in geometry but solves the hoop component)
    planar_ = readChoice
    (
        d, "planar", planarModeNames, planarMode::automatic, false
    );
    const fvMesh& mesh = this->mesh_;
    const bool mesh2D = (mesh.nSolutionD() == 2);
    if (planar_ == planarMode::yes && !mesh2D)
    {
        FatalIOErrorInFunction(d)
            << "planar yes: needs a 2D mesh (one empty direction), but this"
            << " mesh has " << mesh.nGeometricD() << " geometric and "
            << mesh.nSolutionD() << " solution directions; use planar auto"
            << " or no" << exit(FatalIOError);
    }
    p.emptyAxis = -1;
    if (planar_ != planarMode::no && mesh2D)
    {
        const Vector<label>& sd = mesh.solutionD();
        for (direction k = 0; k < 3; ++k)
        {
            if (sd[k] == -1) p.emptyAxis = k;
        }
    }

    friction_ = readChoice
    (
        d, "friction", frictionModelNames, frictionModel::pressure, false
    );
    p.fixedFriction = (friction_ == frictionModel::fixed);
    p.fFixed = 0;
    if (p.fixedFriction)
    {
        p.fFixed = readChecked(d, "fFixed", 0, true, 1, true, "0 <= fFixed <= 1");
    }

    const wordList wf(d.getOrDefault<wordList>("writeFields", wordList()));
    for (const word& w : wf)
    {
        if (!diagnosticNames.found(w))
        {
            FatalIOErrorInFunction(d)
                << "Unknown writeFields entry " << w << "; allowed: "
                << diagnosticNames << exit(FatalIOError);
        }
    }
    auto setWrite = [&wf](regIOobject& fld, const word& name)
    {
        fld.writeOpt() =
            wf.found(name) ? IOobject::AUTO_WRITE : IOobject::NO_WRITE;
    };
    setWrite(Sigma_, "Sigma");
    setWrite(xi_, "xi");
    setWrite(f_, "f");
    setWrite(chi_, "chi");
    setWrite(nuP_, "nuP");
    setWrite(nuStab_, "nuStab");
    setWrite(jammed_, "jammed");
}


template<class BasicTurbulenceModel>
bool shearThickening<BasicTurbulenceModel>::evaluatePoint
(
    const symmTensor& A,
    const tensor& L,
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
) const
{
    using namespace shearThickeningLocal;

    const symmTensor E(symm(L));
    symmTensor Ec, Ee;
    splitE(E, params_.emptyAxis, Ec, Ee);
    xi = jammingCoordinate(A, Ec);

    const pressureState st =
        solvePressure(A, E, Ec, nuS, PiPrev, havePrev, params_);
    Pi = st.Pi;
    f = st.f;
    limited = st.limited;
    if (st.jammed)
    {
        chi = 0;
        Sigma = Zero;
        nuP = 0;
        nuStab = 0;
        return false;
    }
    chi = st.chi;
    Sigma = particleStress(A, E, Ec, chi, nuS, params_);

    const scalar EE = E && E;
    nuP = EE > VSMALL ? max((Sigma && E)/(2*EE), 0) : 0;
    nuStab = max
    (
        nuP,
        tangentViscosity(A, E, Ec, st, nuS, params_, maxTangentGain_, dAds)
    );
    return true;
}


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
    tangent_(tangentType::consistent),
    gradient_(velocityGradientType::fluxConsistent),
    stencil_(stabilisationStencil::wide),
    implicitMaxStrainStep_(0.02),
    planar_(planarMode::automatic),
    friction_(frictionModel::pressure),
    nn_
    (
        IOobject
        (
            IOobject::groupName("nn", alphaRhoPhi.group()),
            this->runTime_.timeName(),
            this->mesh_,
            IOobject::MUST_READ,
            IOobject::AUTO_WRITE
        ),
        this->mesh_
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
    Sigma_
    (
        diagnosticIO("Sigma", this->mesh_),
        this->mesh_,
        dimensionedSymmTensor(sqr(dimVelocity), Zero)
    ),
    xi_(diagnosticIO("xi", this->mesh_), this->mesh_, dimensionedScalar(dimless, Zero)),
    f_(diagnosticIO("f", this->mesh_), this->mesh_, dimensionedScalar(dimless, Zero)),
    chi_(diagnosticIO("chi", this->mesh_), this->mesh_, dimensionedScalar(dimless, Zero)),
    nuP_(diagnosticIO("nuP", this->mesh_), this->mesh_, dimensionedScalar(dimViscosity, Zero)),
    nuStab_(diagnosticIO("nuStab", this->mesh_), this->mesh_, dimensionedScalar(dimViscosity, Zero)),
    jammed_(diagnosticIO("jammed", this->mesh_), this->mesh_, dimensionedScalar(dimless, Zero)),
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

    // Keep old-time copies: each correct() restarts from the old state, so
    // repeated calls within one time step (outer correctors) are consistent
    nn_.oldTime();
    Pi_.oldTime();

    readCoeffs();

    if (type == typeName)
    {
        this->printCoeffs(type);
        Info<< "    shearThickening: xiJ1 " << params_.xiJ1
            << " xiJ2 " << params_.xiJ2
            << " jamming " << jammingPolicyNames[jamming_]
            << " integration " << integrationMethodNames[integration_]
            << " advection " << advection_
            << " tangent " << tangentTypeNames[tangent_]
            << " velocityGradient " << velocityGradientTypeNames[gradient_]
            << " stabilisationStencil " << stabilisationStencilNames[stencil_]
            << " planar " << planarModeNames[planar_]
            << (params_.emptyAxis >= 0 ? " (2x2 split)" : " (3D split)")
            << " friction " << frictionModelNames[friction_]
            << (PiRead_ ? " (Pi read: continuing its branch)" : "")
            << endl;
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
tmp<volTensorField>
shearThickening<BasicTurbulenceModel>::velocityGradient() const
{
    const volVectorField& U = this->U_;
    if (gradient_ == velocityGradientType::cellCentred)
    {
        return fvc::grad(U);
    }

    // Face velocity: tangential part interpolated, normal part from phi
    const fvMesh& mesh = this->mesh_;
    const surfaceVectorField nf(mesh.Sf()/mesh.magSf());
    surfaceVectorField Uf(fvc::interpolate(U));
    surfaceScalarField Un(this->phi_/mesh.magSf());
    Un.setOriented();   // a driver's phi may be built unoriented
    Uf += nf*(Un - (nf & Uf));

    tmp<volTensorField> tgrad
    (
        fv::gaussGrad<vector>::gradf(Uf, "grad(" + U.name() + ')')
    );
    volTensorField& grad = tgrad.ref();

    // Boundary faces: as Gauss (snGrad for dU/dn) but for the tangential
    // part only; d(U.n)/dn from snGrad would bring back the spurious
    // normal component of the cell value
    volTensorField::Boundary& gbf = grad.boundaryFieldRef();
    forAll(gbf, patchi)
    {
        const fvPatchVectorField& Up = U.boundaryField()[patchi];
        if (Up.coupled() || Up.empty())
        {
            continue;
        }
        const vectorField n
        (
            mesh.Sf().boundaryField()[patchi]/mesh.magSf().boundaryField()[patchi]
        );
        vectorField corr(Up.snGrad() - (n & gbf[patchi]));
        corr -= n*(n & corr);
        gbf[patchi] += n*corr;
    }
    return tgrad;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::validate()
{
    laminarModel<BasicTurbulenceModel>::validate();
    // Stress of the initial state, so that the first momentum solve (and
    // the first after a restart) does not run with Sigma = 0
    updateStress();
}


template<class BasicTurbulenceModel>
tmp<volSymmTensorField> shearThickening<BasicTurbulenceModel>::R() const
{
    return tmp<volSymmTensorField>
    (
        new volSymmTensorField
        (
            IOobject
            (
                IOobject::groupName("R", this->alphaRhoPhi_.group()),
                this->runTime_.timeName(),
                this->mesh_
            ),
            -Sigma_
        )
    );
}


template<class BasicTurbulenceModel>
tmp<volSymmTensorField>
shearThickening<BasicTurbulenceModel>::devRhoReff() const
{
    return tmp<volSymmTensorField>
    (
        new volSymmTensorField
        (
            IOobject
            (
                IOobject::groupName("devRhoReff", this->alphaRhoPhi_.group()),
                this->runTime_.timeName(),
                this->mesh_
            ),
            this->alpha_*this->rho_
           *(
              - dev(Sigma_)
              - this->nu()*dev(twoSymm(fvc::grad(this->U_)))
            )
        )
    );
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::updateStabFlux
(
    const volTensorField& gradU
)
{
    const fvMesh& mesh = this->mesh_;
    const volVectorField& U = this->U_;
    if (stencil_ == stabilisationStencil::compact)
    {
        stabFlux_ = mesh.magSf()*fvc::snGrad(U);
    }
    else
    {
        // wide: face-normal gradient interpolated from the model's cell
        // gradient, the stencil the particle stress sees.  An odd-even
        // mode of U has no cell gradient, so the implicit side damps it
        // instead of cancelling it.  Non-coupled boundary faces: compact
        // snGrad, so the pair cancels exactly there at convergence.
        stabFlux_ = mesh.Sf() & fvc::interpolate(gradU);
        surfaceVectorField::Boundary& bf = stabFlux_.boundaryFieldRef();
        forAll(bf, patchi)
        {
            const fvPatchVectorField& Up = U.boundaryField()[patchi];
            if (!Up.coupled() && !Up.empty())
            {
                bf[patchi] = mesh.magSf().boundaryField()[patchi]*Up.snGrad();
            }
        }
    }
    stabFluxValid_ = true;
}


template<class BasicTurbulenceModel>
tmp<volVectorField> shearThickening<BasicTurbulenceModel>::stabilisationExplicit
(
    const surfaceScalarField& nuPf,
    const volVectorField& U
) const
{
    // From the state of the last stress update (U, its boundary values and
    // gradient), like Sigma: the momentum equation then sees
    // Sigma(U_old) + nuStab (grad U - grad U_old), a linearisation about
    // the state the stress was evaluated at.  A wall velocity changed since
    // (a reversal through a table) acts through the implicit side at once
    // instead of being cancelled by a gradient that already contains it.
    if (!stabFluxValid_)
    {
        const_cast<shearThickening<BasicTurbulenceModel>&>(*this)
            .updateStabFlux(velocityGradient());
    }
    return fvc::surfaceIntegrate(nuPf*stabFlux_);
}


template<class BasicTurbulenceModel>
tmp<fvVectorMatrix>
shearThickening<BasicTurbulenceModel>::divDevRhoReff(volVectorField& U) const
{
    // nuStab (times the stabilisation factor) implicit on one side
    // (compact) and explicit on the other (stabilisationStencil)
    const surfaceScalarField nuPf
    (
        stabilisation_*fvc::interpolate(this->alpha_*this->rho_*nuStab_)
    );
    return
    (
      - fvc::div(this->alpha_*this->rho_*dev(Sigma_), "div(Sigma)")
      - fvc::div((this->alpha_*this->rho_*this->nuEff())*dev2(T(fvc::grad(U))))
      - fvm::laplacian(this->alpha_*this->rho_*this->nuEff(), U)
      - fvm::laplacian(nuPf, U)
      + stabilisationExplicit(nuPf, U)
    );
}


template<class BasicTurbulenceModel>
tmp<fvVectorMatrix>
shearThickening<BasicTurbulenceModel>::divDevRhoReff
(
    const volScalarField& rho,
    volVectorField& U
) const
{
    const surfaceScalarField nuPf
    (
        stabilisation_*fvc::interpolate(this->alpha_*rho*nuStab_)
    );
    return
    (
      - fvc::div(this->alpha_*rho*dev(Sigma_), "div(Sigma)")
      - fvc::div((this->alpha_*rho*this->nuEff())*dev2(T(fvc::grad(U))))
      - fvm::laplacian(this->alpha_*rho*this->nuEff(), U)
      - fvm::laplacian(nuPf, U)
      + stabilisationExplicit(nuPf, U)
    );
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::correct()
{
    using namespace shearThickeningLocal;

    laminarModel<BasicTurbulenceModel>::correct();

    const Time& runTime = this->runTime_;
    if (firstTimeIndex_ < 0)
    {
        firstTimeIndex_ = runTime.timeIndex();
    }
    // The previous Pi selects the branch; without it the smallest root
    const bool havePrev = PiRead_ || runTime.timeIndex() > firstTimeIndex_;
    const scalar dt = runTime.deltaTValue();

    tmp<volTensorField> tgradU(velocityGradient());
    const volTensorField& gradU = tgradU();

    // 1. Local microstructure update from the old state, L frozen
    const volSymmTensorField& nn0 = nn_.oldTime();
    DimensionedField<symmTensor, volMesh> nnLocal
    (
        IOobject("nnLocal", runTime.timeName(), this->mesh_),
        this->mesh_,
        dimensionedSymmTensor(dimless, Zero)
    );
    // dnn/ds of the update under L -> sL, for the consistent tangent
    DimensionedField<symmTensor, volMesh> dAds
    (
        IOobject("dnnds", runTime.timeName(), this->mesh_),
        this->mesh_,
        dimensionedSymmTensor(dimless, Zero)
    );
    const bool exact = (integration_ == integrationMethod::exact);
    const bool consistent = (tangent_ == tangentType::consistent);

    // Backward Euler's error in eta_r is about beta*gammaDot*dt/2 (first
    // order in the strain per step): stop rather than lose it silently
    if (!exact)
    {
        scalar worst = -1;
        label worstCell = -1;
        forAll(gradU, celli)
        {
            const symmTensor E(symm(gradU[celli]));
            const scalar s = params_.beta*Foam::sqrt(2*(E && E))*dt;
            if (s > worst)
            {
                worst = s;
                worstCell = celli;
            }
        }
        scalar worstAll = worst;
        reduce(worstAll, maxOp<scalar>());
        if (worstAll > implicitMaxStrainStep_)
        {
            FatalErrorInFunction
                << "Implicit integration step too large at cell "
                << (worst == worstAll ? worstCell : -1)
                << (Pstream::parRun() && worst != worstAll
                    ? " (of another processor)" : "")
                << ": beta*gammaDot*deltaT = " << worstAll
                << " > implicitMaxStrainStep = " << implicitMaxStrainStep_
                << " (expected first-order error in eta_r about "
                << 50*worstAll << " %) at time " << runTime.timeName() << nl
                << "    Use 'integration exact;' (exact for any step),"
                << " a smaller deltaT (<= "
                << dt*implicitMaxStrainStep_/worstAll
                << "), or raise implicitMaxStrainStep" << exit(FatalError);
        }
    }
    forAll(nnLocal, celli)
    {
        const tensor L(gradU[celli].T());
        symmTensor* d = consistent ? &dAds[celli] : nullptr;
        nnLocal[celli] =
            exact
          ? advanceExact(nn0[celli], L, dt, params_, d)
          : advanceImplicit(nn0[celli], L, dt, params_, d);
    }

    // 2. Advection, split after the local step: (nn - nnLocal)/dt
    //    + div(phi nn) - nn div(phi) = 0, backward Euler over the step
    if (advection_)
    {
        const dimensionedScalar rDt("rDt", inv(dimTime), 1.0/dt);
        const surfaceScalarField& phi = this->phi_;
        fvSymmTensorMatrix nnEqn
        (
            fvm::Sp(rDt, nn_)
          + fvm::div(phi, nn_)
          - fvm::Sp(fvc::div(phi), nn_)
         ==
            rDt*nnLocal
        );
        nnEqn.relax();
        nnEqn.solve();
    }
    else
    {
        nn_.primitiveFieldRef() = nnLocal;
        nn_.correctBoundaryConditions();
    }

    // 3. Stress in cells and on non-coupled boundary faces
    evaluateStress(gradU, dAds, havePrev);
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::evaluateStress
(
    const volTensorField& gradU,
    const DimensionedField<symmTensor, volMesh>& dAds,
    const bool havePrev
)
{
    using namespace shearThickeningLocal;

    const Time& runTime = this->runTime_;
    tmp<volScalarField> tnu(this->nu());
    const volScalarField& nu = tnu();

    const volScalarField& Pi0 = Pi_.oldTime();
    label nLimited = 0;

    auto jammedError = [&](const word& where, const label i, const scalar xi)
    {
        FatalErrorInFunction
            << "Shear jammed at " << where << ' ' << i
            << ": xi = " << xi << " has no self-consistent particle pressure"
            << " with finite contact stiffness (xiJ1 = " << params_.xiJ1
            << ", xiJ2 = " << params_.xiJ2 << ") at time "
            << runTime.timeName() << nl
            << "    Use 'jamming limit; chiMax <value>;' to cap chi"
            << exit(FatalError);
    };

    forAll(nn_, celli)
    {
        scalar Pi, xi, f, chi, nuP, nuStab;
        symmTensor S;
        bool limited;
        const bool ok = evaluatePoint
        (
            nn_[celli], gradU[celli].T(), nu[celli], Pi0[celli], havePrev,
            dAds[celli], S, Pi, xi, f, chi, nuP, nuStab, limited
        );
        if (!ok)
        {
            jammedError("cell", celli, xi);
        }
        Sigma_[celli] = S;
        Pi_[celli] = Pi;
        xi_[celli] = xi;
        f_[celli] = f;
        chi_[celli] = chi;
        nuP_[celli] = nuP;
        nuStab_[celli] = nuStab;
        jammed_[celli] = limited ? 1 : 0;
        nLimited += limited;
    }

    forAll(this->mesh_.boundary(), patchi)
    {
        if (Sigma_.boundaryField()[patchi].coupled())
        {
            continue;
        }
        const fvPatchSymmTensorField& nnp = nn_.boundaryField()[patchi];
        const fvPatchTensorField& gUp = gradU.boundaryField()[patchi];
        const fvPatchScalarField& nup = nu.boundaryField()[patchi];
        const fvPatchScalarField& Pi0p = Pi0.boundaryField()[patchi];
        // faces take the sensitivity of their cells
        const labelUList& faceCells = this->mesh_.boundary()[patchi].faceCells();

        forAll(nnp, facei)
        {
            scalar Pi, xi, f, chi, nuP, nuStab;
            symmTensor S;
            bool limited;
            const bool ok = evaluatePoint
            (
                nnp[facei], gUp[facei].T(), nup[facei], Pi0p[facei],
                havePrev, dAds[faceCells[facei]],
                S, Pi, xi, f, chi, nuP, nuStab, limited
            );
            if (!ok)
            {
                jammedError
                (
                    "face of patch " + this->mesh_.boundary()[patchi].name(),
                    facei,
                    xi
                );
            }
            Sigma_.boundaryFieldRef()[patchi][facei] = S;
            Pi_.boundaryFieldRef()[patchi][facei] = Pi;
            xi_.boundaryFieldRef()[patchi][facei] = xi;
            f_.boundaryFieldRef()[patchi][facei] = f;
            chi_.boundaryFieldRef()[patchi][facei] = chi;
            nuP_.boundaryFieldRef()[patchi][facei] = nuP;
            nuStab_.boundaryFieldRef()[patchi][facei] = nuStab;
            jammed_.boundaryFieldRef()[patchi][facei] = limited ? 1 : 0;
        }
    }

    // Coupled patches (cyclic, processor) from the neighbouring cells
    Sigma_.correctBoundaryConditions();
    Pi_.correctBoundaryConditions();
    xi_.correctBoundaryConditions();
    f_.correctBoundaryConditions();
    chi_.correctBoundaryConditions();
    nuP_.correctBoundaryConditions();
    nuStab_.correctBoundaryConditions();
    jammed_.correctBoundaryConditions();

    updateStabFlux(gradU);

    if (params_.limit)
    {
        reduce(nLimited, sumOp<label>());
        Info<< "shearThickening: chi limited to chiMax in " << nLimited
            << " cells" << endl;
    }
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::updateStress()
{
    tmp<volTensorField> tgradU(velocityGradient());
    const DimensionedField<symmTensor, volMesh> frozen
    (
        IOobject("dnnds", this->runTime_.timeName(), this->mesh_),
        this->mesh_,
        dimensionedSymmTensor(dimless, Zero)
    );
    // The branch as in correct(): from the old-time Pi if it was read
    evaluateStress(tgradU(), frozen, PiRead_);
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::updateStress
(
    const bool continueBranch
)
{
    tmp<volTensorField> tgradU(velocityGradient());
    const DimensionedField<symmTensor, volMesh> frozen
    (
        IOobject("dnnds", this->runTime_.timeName(), this->mesh_),
        this->mesh_,
        dimensionedSymmTensor(dimless, Zero)
    );
    evaluateStress(tgradU(), frozen, continueBranch);
}

} // End namespace laminarModels
} // End namespace Foam
