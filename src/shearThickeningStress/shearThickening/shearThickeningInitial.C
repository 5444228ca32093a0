/*---------------------------------------------------------------------------*\
    shearThickening: the start state.  nn is read from the start time if
    present (its boundary conditions with it), else zero with zeroGradient
    patches.  initialNN sets its cell values at the case's first time:
      read       (default) the values of <time>/nn, which must exist
      steady     the local steady state of the initial velocity gradient
                 (rate independent; phi/3 I where the strain rate is zero)
      isotropic  phi/3 I
      zero       0 (no contacts)
    so that 0/nn can be a uniform placeholder or absent.  A run from a later
    written time always reads nn (a restart continues exactly); only where
    nn is absent there is it initialised.  Then the start state is checked.
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

#include "zeroGradientFvPatchFields.H"

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
tmp<volSymmTensorField> shearThickening<BasicTurbulenceModel>::readOrZeroNN
(
    const IOobject& io,
    const fvMesh& mesh
)
{
    // Not registered: the model's own nn (same name) copies it
    IOobject rio(io.name(), io.instance(), mesh, IOobject::MUST_READ,
        IOobject::NO_WRITE, false);
    // Header only, whatever its class: a file of the wrong class is read
    // and fails with OpenFOAM's message rather than being ignored
    if (rio.typeHeaderOk<volSymmTensorField>(false))
    {
        return tmp<volSymmTensorField>::New(rio, mesh);
    }
    rio.readOpt() = IOobject::NO_READ;
    return tmp<volSymmTensorField>::New
    (
        rio, mesh, dimensionedSymmTensor(dimless, Zero),
        zeroGradientFvPatchSymmTensorField::typeName
    );
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::resetStepState
(
    const bool havePrev
)
{
    // Restart state written with the fields, so that validate() can
    // rebuild this step's stress exactly: Pi_0 where the branch came from
    // the old Pi, dnnds where it is not zero
    dnnds_ = dimensionedSymmTensor(dimless, Zero);
    Pi_.oldTime().writeOpt() =
        havePrev ? IOobject::AUTO_WRITE : IOobject::NO_WRITE;
    dnnds_.writeOpt() =
        tangent_ == tangentType::consistent && !steady_
      ? IOobject::AUTO_WRITE : IOobject::NO_WRITE;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::readRestartState()
{
    // dnnds: written at each write time with the consistent tangent
    // (correct()); used only by validate() to rebuild the last step's nuStab
    IOobject io
    (
        dnnds_.name(), this->runTime_.timeName(), this->mesh_,
        IOobject::MUST_READ, IOobject::NO_WRITE, false
    );
    if
    (
        tangent_ == tangentType::consistent && !steady_
     && io.typeHeaderOk<DimensionedField<symmTensor, volMesh>>(true)
    )
    {
        dnnds_.field() =
            DimensionedField<symmTensor, volMesh>(io, this->mesh_).field();
    }

    // wellPosed, modeStiffness (when written): between checks they hold
    // the last check's values, so a write before the restarted run's first
    // check writes what the uninterrupted run does
    for (volScalarField* fld : {&wellPosed_, &modeStiffness_})
    {
        IOobject fio
        (
            fld->name(), this->runTime_.timeName(), this->mesh_,
            IOobject::MUST_READ, IOobject::NO_WRITE, false
        );
        if
        (
            fld->writeOpt() == IOobject::AUTO_WRITE
         && fio.typeHeaderOk<volScalarField>(true)
        )
        {
            *fld == volScalarField(fio, this->mesh_);
        }
    }
}


template<class BasicTurbulenceModel>
bool shearThickening<BasicTurbulenceModel>::startsAtFirstTime() const
{
    const Time& runTime = this->runTime_;
    scalar first = VGREAT;
    for (const instant& t : runTime.times())
    {
        if (t.name() != runTime.constant())
        {
            first = min(first, t.value());
        }
    }
    return !(runTime.value() > first);
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::initialiseNN(const bool nnFound)
{
    const Time& runTime = this->runTime_;
    if (initialNN_ == initialNNType::read || (nnFound && !startsAtFirstTime()))
    {
        if (!nnFound)
        {
            FatalErrorInFunction
                << "Field nn missing at time " << runTime.timeName()
                << " (initialNN read, the default).  Write "
                << runTime.timeName() << "/nn, or set initialNN steady,"
                << " isotropic or zero in shearThickeningCoeffs"
                << exit(FatalError);
        }
        return;
    }

    using namespace shearThickeningLocal;
    const symmTensor iso(params_.phi/3*symmTensor::I);
    symmTensorField& nnI = nn_.primitiveFieldRef();
    if (initialNN_ == initialNNType::steady)
    {
        tmp<volTensorField> tgradU(velocityGradient());
        const volTensorField& gradU = tgradU();
        forAll(nnI, celli)
        {
            // The steady state does not depend on the rate: solve it for
            // L/max|L_ij| (no overflow); no strain rate, no structure built
            const tensor& G = gradU[celli];
            const scalar s = cmptMax(cmptMag(G));
            if (!(s <= maxMagnitude))
            {
                FatalErrorInFunction
                    << "initialNN steady: velocity gradient at cell " << celli
                    << " not finite or beyond 1e50: " << G
                    << exit(FatalError);
            }
            const tensor L(s > 0 ? G.T()/s : tensor::zero);
            const symmTensor E(symm(L));
            nnI[celli] = iso;
            if
            (
                cmptMax(cmptMag(E)) > 1e-12
             && !steadyMicrostructure(L, params_, symmTensor::zero, nnI[celli])
            )
            {
                FatalErrorInFunction
                    << "initialNN steady: no unique steady microstructure"
                    << " at cell " << globalCell(celli) << " for the"
                    << " velocity gradient there, L/max|L_ij| = " << L
                    << " at time " << runTime.timeName() << nl
                    << "    (a flow without a steady structure, such as the"
                    << " first cells of an inflow into fluid at rest)."
                    << "  Use initialNN isotropic or zero, or write "
                    << runTime.timeName() << "/nn" << exit(FatalError);
            }
        }
    }
    else
    {
        nnI = (initialNN_ == initialNNType::isotropic) ? iso : symmTensor::zero;
    }
    Info<< "    shearThickening: nn initialised (initialNN "
        << initialNNNames[initialNN_] << ") at time " << runTime.timeName()
        << endl;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::checkStartState() const
{
    using namespace shearThickeningLocal;
    const Time& runTime = this->runTime_;
    if (nn_.dimensions() != dimless)
    {
        FatalErrorInFunction
            << "Field nn has dimensions " << nn_.dimensions()
            << "; it is dimensionless ([0 0 0 0 0 0 0])" << exit(FatalError);
    }
    // A solver would abort (a signal) on a velocity of wrong dimensions
    // in its first equation; name the field here instead
    if (this->U_.dimensions() != dimVelocity)
    {
        FatalErrorInFunction
            << "Field " << this->U_.name() << " has dimensions "
            << this->U_.dimensions() << "; the model needs a velocity"
            << " ([0 1 -1 0 0 0 0])" << exit(FatalError);
    }
    if (PiRead_ && Pi_.dimensions() != sqr(dimVelocity))
    {
        FatalErrorInFunction
            << "Field Pi has dimensions " << Pi_.dimensions()
            << "; it is a kinematic pressure like p ([0 2 -2 0 0 0 0])"
            << exit(FatalError);
    }

    // <nn> is a second moment of unit vectors (times a pair density): its
    // eigenvalues cannot be negative.  Round-off of a written state allows
    // -1e-10 of the trace.
    auto checkNN = [&](const symmTensor& A, const string& where)
    {
        if (!(cmptMax(cmptMag(A)) <= maxMagnitude))
        {
            FatalErrorInFunction
                << "nn at " << where.c_str() << " is not finite or beyond 1e50: " << A << " at time "
                << runTime.timeName() << exit(FatalError);
        }
        symmTensor Aneg, Apos;
        splitE(A, Aneg, Apos);
        if (mag(tr(Aneg)) > 1e-10*mag(tr(Apos)) + VSMALL)
        {
            FatalErrorInFunction
                << "nn at " << where.c_str() << " = " << A
                << " is not positive semidefinite (negative eigenvalues sum"
                << " to " << tr(Aneg) << ") at time " << runTime.timeName()
                << ": a second moment of unit vectors cannot be" << nl
                << "    Use a valid nn, or initialNN steady, isotropic or zero"
                << exit(FatalError);
        }
    };
    forAll(nn_, celli)
    {
        checkNN(nn_[celli], "cell " + Foam::name(celli));
    }
    forAll(nn_.boundaryField(), patchi)
    {
        const fvPatchSymmTensorField& nnp = nn_.boundaryField()[patchi];
        forAll(nnp, facei)
        {
            checkNN
            (
                nnp[facei],
                "face " + Foam::name(facei) + " of patch " + nnp.patch().name()
            );
        }
    }
    // A read xi (regularised model): below xiJ1, or the start is jammed;
    // slightly negative values are what an unbounded div(phi,xi) scheme
    // writes (a restart must take them), far negative ones are an error
    if (regularised() && xiRead_)
    {
        label nNeg = 0;
        scalar xiMin = 0;
        forAll(xi_, celli)
        {
            const scalar x = xi_[celli];
            if (!(x < params_.xiJ1 && x >= -params_.xiJ1))
            {
                FatalErrorInFunction
                    << "xi at cell " << globalCell(celli) << " = " << x
                    << " (file " << xi_.objectPath() << ") at time "
                    << runTime.timeName() << "; allowed: -xiJ1 <= xi < xiJ1 = "
                    << params_.xiJ1 << " (xi >= xiJ1 is jammed without"
                    << " friction)" << nl
                    << "    Remove the file to start from the instantaneous"
                    << " xi of nn and the flow" << exit(FatalError);
            }
            if (x < 0)
            {
                ++nNeg;
                xiMin = min(xiMin, x);
            }
        }
        reduce(nNeg, sumOp<label>());
        reduce(xiMin, minOp<scalar>());
        if (nNeg)
        {
            WarningInFunction
                << "xi < 0 in " << nNeg << " cells of " << xi_.name()
                << " (min " << xiMin << "): taken as it is (chi below chi0,"
                << " never jammed)" << endl;
        }
    }
    if (PiRead_)
    {
        const scalar bound = pow3(maxMagnitude);
        forAll(Pi_, celli)
        {
            if (!(mag(Pi_[celli]) <= bound))
            {
                FatalErrorInFunction
                    << "Pi at cell " << celli << " = " << Pi_[celli]
                    << " is not finite or beyond 1e150 at time "
                    << runTime.timeName() << exit(FatalError);
            }
        }
    }
}

} // End namespace laminarModels
} // End namespace Foam
