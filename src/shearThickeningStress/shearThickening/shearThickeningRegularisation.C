/*---------------------------------------------------------------------------*\
    shearThickening: the regularised model's jamming coordinate (option
    'regularisation xiRelaxation'), a state
        Dxi/Dt = (gammaDot/gammaXi) [xi_inst - xi + ell^2 lap(xi)].
    The local relaxation is part of the exact (nn, xi) update
    (advanceLocal); here the start value and the transport step: advection
    by phi and the gradient term, backward Euler over the step after the
    local update, balanced as for nn (the local step carries the old
    transport T(xi0) as a source, the transport step T(xi) - T(xi0)).
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::initialiseXi(const bool force)
{
    using namespace shearThickeningLocal;

    if (!regularised() || (!force && (xiRead_ || xiSet_)))
    {
        return;
    }
    // No xi to start from: the instantaneous value (0 where E = 0)
    tmp<volTensorField> tgradU(velocityGradient());
    const volTensorField& gradU = tgradU();
    forAll(xi_, celli)
    {
        symmTensor Ec, Ee;
        splitE(symm(gradU[celli]), params_, Ec, Ee);
        xi_[celli] = jammingCoordinate(nn_[celli], Ec, params_);
    }
    xi_.correctBoundaryConditions();
    xiSet_ = true;      // once: later calls keep the state
}


template<class BasicTurbulenceModel>
bool shearThickening<BasicTurbulenceModel>::transportsXi() const
{
    return regularised() && (advection_ || params_.ell > 0);
}


template<class BasicTurbulenceModel>
tmp<volScalarField::Internal>
shearThickening<BasicTurbulenceModel>::xiRate
(
    const volTensorField& gradU
) const
{
    tmp<volScalarField::Internal> trate
    (
        new volScalarField::Internal
        (
            IOobject("xiRate", this->runTime_.timeName(), this->mesh_),
            this->mesh_,
            dimensionedScalar(inv(dimTime), Zero)
        )
    );
    volScalarField::Internal& rate = trate.ref();
    forAll(rate, celli)
    {
        rate[celli] =
            shearThickeningLocal::xiRelaxationRate(symm(gradU[celli]), params_);
    }
    return trate;
}


template<class BasicTurbulenceModel>
tmp<volScalarField::Internal>
shearThickening<BasicTurbulenceModel>::xiTransportOld
(
    const volScalarField::Internal& rate
) const
{
    // T(xi0) with the schemes (and names) of the implicit terms of
    // transportXi, so that it cancels them exactly at a steady state
    const volScalarField& xi0 = xi_.oldTime();
    tmp<volScalarField::Internal> tT
    (
        new volScalarField::Internal
        (
            IOobject("xiTransport0", this->runTime_.timeName(), this->mesh_),
            this->mesh_,
            dimensionedScalar(inv(dimTime), Zero)
        )
    );
    volScalarField::Internal& T = tT.ref();
    if (advection_)
    {
        const surfaceScalarField& phi = this->phi_;
        const word scheme("div(" + phi.name() + ',' + xi_.name() + ')');
        // in one pass over the faces where the scheme allows it, as nn's
        // (advectionOld)
        const tmp<scalarField> tconv
        (
            nnSolve_ == nnSolveType::fused
          ? fusedConvection::div(phi, xi0, scheme)
          : tmp<scalarField>()
        );
        if (tconv.valid())
        {
            T.field() +=
                tconv() - divPhi().primitiveField()*xi0.primitiveField();
        }
        else
        {
            T += fvc::div(phi, xi0, scheme)() - divPhi()()*xi0();
        }
    }
    if (params_.ell > 0)
    {
        const dimensionedScalar ell2("ell2", dimArea, sqr(params_.ell));
        T.field() -= rate.field()*xiLaplacianOld(ell2);
    }
    return tT;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::transportXi
(
    const volScalarField::Internal& rate,
    const DimensionedField<scalar, volMesh>& xiLocal,
    const volScalarField::Internal* transport0
)
{
    if (!transportsXi())
    {
        xi_.primitiveFieldRef() = xiLocal;
        xi_.correctBoundaryConditions();
        return;
    }

    // (xi - xiLocal)/dt + T(xi) = T(xi0), T(xi) = div(phi xi) - xi div(phi)
    // - r ell^2 lap(xi), backward Euler; T(xi0) (balanced split) moves the
    // old transport into the local step, so that a steady state is the
    // fixed point of the full equations whatever dt
    const scalar dt = this->runTime_.deltaTValue();
    const dimensionedScalar rDt("rDt", inv(dimTime), 1.0/dt);
    tmp<fvScalarMatrix> txiEqn;
    if (advection_)
    {
        // fvm::Sp(rDt, xi) - rDt xiLocal + (fvm::div(phi, xi) - fvm::Sp(div(phi),
        // xi)) assembled on the convection matrix, each coefficient summed
        // as those matrices' sums would sum it (the zeros they start from
        // included: the same bits), without the four further matrices
        txiEqn = fvm::div(this->phi_, xi_);
        fvScalarMatrix& eqn = txiEqn.ref();
        const scalarField& V = this->mesh_.V();
        const scalarField& dp = divPhi().primitiveField();
        const scalarField& xl = xiLocal.field();
        scalarField& diag = eqn.diag();
        scalarField& source = eqn.source();
        forAll(diag, i)
        {
            diag[i] = (0.0 + V[i]*rDt.value()) + (diag[i] - (0.0 + V[i]*dp[i]));
            source[i] = (0.0 + V[i]*(rDt.value()*xl[i])) + source[i];
        }
        forAll(eqn.internalCoeffs(), patchi)
        {
            eqn.internalCoeffs()[patchi] = 0.0 + eqn.internalCoeffs()[patchi];
            eqn.boundaryCoeffs()[patchi] = 0.0 + eqn.boundaryCoeffs()[patchi];
        }
    }
    else
    {
        txiEqn = fvm::Sp(rDt, xi_) - rDt*xiLocal;
    }
    fvScalarMatrix& xiEqn = txiEqn.ref();
    if (params_.ell > 0)
    {
        // (gammaDot/gammaXi) ell^2 lap(xi): the rate in front, as for the
        // relaxation, so that nothing evolves where the suspension is at
        // rest (and the steady state is the filter (1 - ell^2 lap) xi =
        // xi_inst whatever the rate)
        const dimensionedScalar ell2("ell2", dimArea, sqr(params_.ell));
        subtractXiLaplacian(xiEqn, rate, ell2);
    }
    if (transport0)
    {
        xiEqn -= *transport0;   // onto the right-hand side
    }
    xiEqn.solve();

    // An unbounded scheme for div(phi,xi) (linearUpwind, say) or a large ell
    // can undershoot below 0; the pressure takes such an xi as it is (chi
    // below chi0, never jammed): say where it happens
    label nNeg = 0;
    scalar xiMin = 0;
    forAll(xi_, celli)
    {
        if (xi_[celli] < 0)
        {
            ++nNeg;
            xiMin = min(xiMin, xi_[celli]);
        }
    }
    reduce(nNeg, sumOp<label>());
    if (nNeg)
    {
        reduce(xiMin, minOp<scalar>());
        Info<< "shearThickening: xi < 0 in " << nNeg << " cells (min "
            << xiMin << ") after its transport: an unbounded div(phi,xi)"
            << " scheme or a large ell" << endl;
    }
}

} // End namespace laminarModels
} // End namespace Foam
