/*---------------------------------------------------------------------------*\
    shearThickening: the regularised model's jamming coordinate (option
    'regularisation xiRelaxation'), a state
        Dxi/Dt = (gammaDot/gammaXi) [xi_inst - xi + ell^2 lap(xi)].
    The local relaxation is part of the exact (nn, xi) update
    (advanceLocal); here the start value and the transport step: advection
    by phi and the gradient term, backward Euler over the step, split after
    the local update as for nn.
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
        splitE(symm(gradU[celli]), params_.emptyAxis, Ec, Ee);
        xi_[celli] = jammingCoordinate(nn_[celli], Ec);
    }
    xi_.correctBoundaryConditions();
    xiSet_ = true;      // once: later calls keep the state
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::transportXi
(
    const volTensorField& gradU,
    const DimensionedField<scalar, volMesh>& xiLocal
)
{
    const fvMesh& mesh = this->mesh_;
    const scalar dt = this->runTime_.deltaTValue();
    const bool diffuse = params_.ell > 0;
    if (!advection_ && !diffuse)
    {
        xi_.primitiveFieldRef() = xiLocal;
        xi_.correctBoundaryConditions();
        return;
    }

    const dimensionedScalar rDt("rDt", inv(dimTime), 1.0/dt);
    fvScalarMatrix xiEqn(fvm::Sp(rDt, xi_) - rDt*xiLocal);
    if (advection_)
    {
        const surfaceScalarField& phi = this->phi_;
        xiEqn += fvm::div(phi, xi_) - fvm::Sp(fvc::div(phi), xi_);
    }
    if (diffuse)
    {
        // (gammaDot/gammaXi) ell^2 lap(xi): the rate in front, as for the
        // relaxation, so that nothing evolves where the suspension is at
        // rest (and the steady state is the filter (1 - ell^2 lap) xi =
        // xi_inst whatever the rate)
        volScalarField::Internal rate
        (
            IOobject("xiRate", this->runTime_.timeName(), mesh),
            mesh,
            dimensionedScalar(inv(dimTime), Zero)
        );
        forAll(rate, celli)
        {
            rate[celli] =
                shearThickeningLocal::xiRelaxationRate(symm(gradU[celli]), params_);
        }
        const dimensionedScalar ell2("ell2", dimArea, sqr(params_.ell));
        xiEqn -= rate*fvm::laplacian(ell2, xi_);
    }
    xiEqn.solve();
}

} // End namespace laminarModels
} // End namespace Foam
