/*---------------------------------------------------------------------------*\
    shearThickening: the per-cell update of correct().  Step 1: the local
    microstructure update over the step with L frozen (advanceLocal, with
    the accuracy guard of backward Euler, checkImplicitStep), or on the
    steady path its steady state (steadyLocal).  Step 3: the stress, Pi and
    diagnostics in cells and on boundary faces (evaluatePoint,
    evaluateStress, updateStress).
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace laminarModels
{

// * * * * * * * * * * * * * Step 1: microstructure * * * * * * * * * * * * //

namespace
{

// A dimensionless zero internal field for one step's intermediate values
template<class Type>
DimensionedField<Type, volMesh> stepField(const word& name, const fvMesh& mesh)
{
    return DimensionedField<Type, volMesh>
    (
        IOobject(name, mesh.time().timeName(), mesh),
        mesh,
        dimensioned<Type>(dimless, Zero)
    );
}

// The field a tmp holds, or nullptr
template<class T>
const T* orNull(const tmp<T>& t)
{
    return t.valid() ? &t() : nullptr;
}

} // End anonymous namespace


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::checkImplicitStep
(
    const volTensorField& gradU,
    const scalar dt
) const
{
    const Time& runTime = this->runTime_;

    // Backward Euler's error in eta_r is about beta*gammaDot*dt/2 (first
    // order in the strain per step): stop rather than lose it silently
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
    // the worst cell's label in the undecomposed mesh, known on every rank
    label worstGlobal = (worst == worstAll && worstCell >= 0) ? globalCell(worstCell) : -1;
    reduce(worstGlobal, maxOp<label>());
    if (worstAll > implicitMaxStrainStep_)
    {
        FatalErrorInFunction
            << "Implicit integration step too large at cell "
            << worstGlobal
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


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::advanceLocal
(
    const volTensorField& gradU,
    const cellSplit& split,
    const scalar dt,
    DimensionedField<symmTensor, volMesh>& nnLocal,
    DimensionedField<symmTensor, volMesh>& dAds,
    DimensionedField<scalar, volMesh>& xiLocal,
    const volSymmTensorField* adv0,
    const volScalarField::Internal* xiT0,
    const volScalarField::Internal* xiRate
) const
{
    using namespace shearThickeningLocal;

    const volSymmTensorField& nn0 = nn_.oldTime();
    const bool exact = (integration_ == integrationMethod::exact);
    const bool consistent = (tangent_ == tangentType::consistent);
    if (!exact)
    {
        checkImplicitStep(gradU, dt);
    }
    if (regularised())
    {
        // (A, xi) together: the 8x8 exact update (exact integration only)
        const volScalarField& xi0 = xi_.oldTime();
        forAll(nnLocal, celli)
        {
            const tensor L(gradU[celli].T());
            symmTensor* d = consistent ? &dAds[celli] : nullptr;
            nnLocal[celli] = advanceExactXi
            (
                nn0[celli], xi0[celli], L, split.Ec[celli], split.Ee[celli],
                dt, params_, xiLocal[celli], d,
                adv0 ? symmTensor(-(*adv0)[celli]) : symmTensor::zero,
                xiT0 ? -(*xiT0)[celli] : 0,
                xiRate ? &(*xiRate)[celli] : nullptr
            );
        }
        return;
    }
    forAll(nnLocal, celli)
    {
        const tensor L(gradU[celli].T());
        symmTensor* d = consistent ? &dAds[celli] : nullptr;
        const symmTensor c(adv0 ? -(*adv0)[celli] : symmTensor::zero);
        const symmTensor& Ec = split.Ec[celli];
        const symmTensor& Ee = split.Ee[celli];
        nnLocal[celli] =
            exact
          ? advanceExact(nn0[celli], L, Ec, Ee, dt, params_, d, c)
          : advanceImplicit(nn0[celli], L, Ec, Ee, dt, params_, d, c);
    }
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::steadyLocal
(
    const volTensorField& gradU,
    const tmp<volSymmTensorField>& adv0
)
{
    // Each iteration (simpleFoam) puts nn at the steady state of its cell's
    // L, M nn + s = [div(phi nn) - nn div(phi)] of the previous iterate: one
    // 6x6 solve per cell, exact where nothing is advected (in simple shear
    // nn does not depend on the rate, so the consistent tangent's dAds is
    // zero), a fixed-point iteration along with SIMPLE's where something
    // is.  A cell with E = 0 (no relaxation) keeps its nn.
    const volSymmTensorField& nn0 = nn_.oldTime();
    forAll(nn_, celli)
    {
        const symmTensor c
        (
            adv0.valid() ? symmTensor(-adv0()[celli]) : symmTensor::zero
        );
        symmTensor A(nn0[celli]);
        shearThickeningLocal::steadyMicrostructure
        (
            gradU[celli].T(), params_, c, A
        );
        nn_[celli] = A;
    }
    nn_.correctBoundaryConditions();
}


// * * * * * * * * * * * * * * * Step 3: stress * * * * * * * * * * * * * * //

template<class BasicTurbulenceModel>
bool shearThickening<BasicTurbulenceModel>::evaluatePoint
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
) const
{
    using namespace shearThickeningLocal;

    const symmTensor E(symm(L));
    // regularised: xi comes in as the state; published: xi_inst goes out
    const scalar* xiState = regularised() ? &xi : nullptr;
    if (!xiState)
    {
        xi = jammingCoordinate(A, Ec, params_);
    }

    const pressureState st =
        solvePressure(A, E, Ec, nuS, PiPrev, havePrev, params_, xiState);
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
        tangentViscosity
        (
            A, E, Ec, st, nuS, params_, maxTangentGain_, dAds, xiState
        )
    );
    return true;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::evaluateStress
(
    const volTensorField& gradU,
    const cellSplit& split,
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

    // patchi < 0: cell i; else face i of that patch, whose nn (and xi) is
    // the boundary condition's: no option of the model applies there
    auto jammedError = [&](const label patchi, const label i, const scalar xi)
    {
        const word patch
        (
            patchi < 0 ? word::null : this->mesh_.boundary()[patchi].name()
        );
        const string where
        (
            patchi < 0 ? "cell " + Foam::name(globalCell(i))
          : "face " + Foam::name(i) + " of patch " + patch
        );
        FatalErrorInFunction
            << "Shear jammed at " << where.c_str()
            << ": xi = " << xi << " has no self-consistent particle pressure"
            << " with finite contact stiffness (xiJ1 = " << params_.xiJ1
            << ", xiJ2 = " << params_.xiJ2 << ") at time "
            << runTime.timeName() << nl;
        if (patchi >= 0)
        {
            FatalError
                << "    The value is the boundary condition's: set nn"
                << (regularised() ? " (and xi)" : "") << " on patch " << patch
                << " to a microstructure below jamming (xi < xiJ2), e.g."
                << " zeroGradient, or the steady nn of the inflow";
        }
        else
        {
            if (steady_)
            {
                // simpleFoam's iterates are not flows: a loosely solved one
                // can jam where the converged flow does not
                FatalError
                    << "    On the steady path an unconverged iterate can"
                    << " jam: solve U and p tightly (relTol 0, tolerance"
                    << " 1e-10 or less, as cases/pipeSteady's fvSolution)"
                    << nl;
            }
            FatalError
                << "    Use 'jamming limit; chiMax <value>;' to cap chi (then"
                << " keep the Courant number below 1: a capped flow is"
                << " stiff), or a volume fraction phi below jamming";
        }
        FatalError << exit(FatalError);
    };

    forAll(nn_, celli)
    {
        scalar Pi, xi = xi_[celli], f, chi, nuP, nuStab;
        symmTensor S;
        bool limited;
        const bool ok = evaluatePoint
        (
            nn_[celli], gradU[celli].T(), split.Ec[celli], split.Ee[celli],
            nu[celli], Pi0[celli], havePrev,
            dAds[celli], S, Pi, xi, f, chi, nuP, nuStab, limited
        );
        if (!ok)
        {
            jammedError(-1, celli, xi);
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
            scalar Pi, xi = xi_.boundaryField()[patchi][facei];
            scalar f, chi, nuP, nuStab;
            symmTensor S, Ec, Ee;
            bool limited;
            splitE(symm(gUp[facei].T()), params_, Ec, Ee);
            const bool ok = evaluatePoint
            (
                nnp[facei], gUp[facei].T(), Ec, Ee, nup[facei], Pi0p[facei],
                havePrev, dAds[faceCells[facei]],
                S, Pi, xi, f, chi, nuP, nuStab, limited
            );
            if (!ok)
            {
                jammedError(patchi, facei, xi);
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
    // The branch as in correct(): from the old-time Pi if it was read
    updateStress(PiRead_);
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::updateStress
(
    const bool continueBranch
)
{
    initialiseXi();
    tmp<volTensorField> tgradU(velocityGradient());
    checkInputs(tgradU(), this->nu()(), this->runTime_.deltaTValue());
    const DimensionedField<symmTensor, volMesh> frozen
    (
        IOobject("dnnds", this->runTime_.timeName(), this->mesh_),
        this->mesh_,
        dimensionedSymmTensor(dimless, Zero)
    );
    evaluateStress
    (
        tgradU(), cellSplit(tgradU(), params_), frozen, continueBranch
    );
}

} // End namespace laminarModels
} // End namespace Foam
