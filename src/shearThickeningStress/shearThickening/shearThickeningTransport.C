/*---------------------------------------------------------------------------*\
    shearThickening: step 2 of correct(), the transport of nn, and the
    balanced split that joins it to the local step 1 (Speth, Green,
    MacNamara & Strang, SIAM J. Numer. Anal. 51, 2013).  The local step
    carries minus the old state's transport as a constant source and the
    transport step only its change over the step, so that at a steady state
    the transport step is the identity and the local step's fixed point is
    the discrete steady equation, whatever dt; a plain split's steady state
    is O(beta gammaDot dt) off (docs/numerics.md).  The regularised model's
    xi is balanced the same way (shearThickeningRegularisation.C).
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
const volScalarField& shearThickening<BasicTurbulenceModel>::divPhi() const
{
    if (!divPhi_.valid())
    {
        divPhi_ = fvc::div(this->phi_);
    }
    return divPhi_();
}


template<class BasicTurbulenceModel>
tmp<volSymmTensorField>
shearThickening<BasicTurbulenceModel>::advectionOld() const
{
    if (!advection_ || (split_ != splitType::balanced && !steady_))
    {
        return tmp<volSymmTensorField>();
    }
    // the scheme of transportNN's implicit term, so that the two cancel
    // exactly at a steady state
    const surfaceScalarField& phi = this->phi_;
    const volSymmTensorField& nn0 = nn_.oldTime();
    const word scheme("div(" + phi.name() + ',' + nn_.name() + ')');
    // Gauss linear, upwind or linearUpwind: the convection in one pass
    // over the faces (fusedConvection.H, OpenFOAM's value bit for bit)
    const tmp<symmTensorField> tconv
    (
        nnSolve_ == nnSolveType::fused
      ? fusedConvection::div(phi, nn0, scheme)
      : tmp<symmTensorField>()
    );
    if (!tconv.valid())
    {
        tmp<volSymmTensorField> tadv0
        (
            fvc::div(phi, nn0, scheme) - divPhi()*nn0
        );
        tadv0.ref().rename("advection0");
        return tadv0;
    }
    // Only the cell values are used (the local step's source, the
    // transport's right-hand side); the boundary extrapolates them
    tmp<volSymmTensorField> tadv0
    (
        new volSymmTensorField
        (
            IOobject("advection0", this->runTime_.timeName(), this->mesh_),
            this->mesh_,
            dimensioned<symmTensor>(phi.dimensions()/dimVol, Zero),
            extrapolatedCalculatedFvPatchField<symmTensor>::typeName
        )
    );
    tadv0.ref().primitiveFieldRef() =
        tconv() - divPhi().primitiveField()*nn0.primitiveField();
    tadv0.ref().correctBoundaryConditions();
    return tadv0;
}


template<class BasicTurbulenceModel>
tmp<volScalarField::Internal>
shearThickening<BasicTurbulenceModel>::xiTransportBalance
(
    const tmp<volScalarField::Internal>& rate
) const
{
    if (!transportsXi() || split_ != splitType::balanced)
    {
        return tmp<volScalarField::Internal>();
    }
    return xiTransportOld(rate());
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::transportNN
(
    const DimensionedField<symmTensor, volMesh>& nnLocal,
    const tmp<volSymmTensorField>& adv0
)
{
    if (!advection_)
    {
        nn_.primitiveFieldRef() = nnLocal;
        nn_.correctBoundaryConditions();
        return;
    }
    // (nn - nnLocal)/dt + div(phi nn) - nn div(phi) = that of the old state
    // (balanced) or 0 (plain), backward Euler
    const surfaceScalarField& phi = this->phi_;
    const word scheme("div(" + phi.name() + ',' + nn_.name() + ')');
    const dimensionedScalar rDt
    (
        "rDt", inv(dimTime), 1.0/this->runTime_.deltaTValue()
    );
    // Assembled on the convection matrix, term for term as
    // fvm::Sp(rDt, nn) + fvm::div(phi, nn) - fvm::Sp(div(phi), nn) ==
    // rDt nnLocal would sum them (the same bits), without the three
    // further matrices
    tmp<fvSymmTensorMatrix> tnnEqn(fvm::div(phi, nn_, scheme));
    fvSymmTensorMatrix& nnEqn = tnnEqn.ref();
    const scalarField& V = this->mesh_.V();
    nnEqn.diag() += V*rDt.value();
    nnEqn.diag() -= V*divPhi().primitiveField();
    nnEqn.source() += V*(rDt.value()*nnLocal.field());
    if (adv0.valid())
    {
        nnEqn -= adv0();    // onto the right-hand side
    }
    nnEqn.relax();
    // Start the solver from the local update, one step's transport from
    // the solution, instead of the old state (the matrix, and any limiter
    // in its scheme, stay the old state's).  The boundary values follow,
    // so that a processor patch's explicit coupling, which the solver
    // cancels with the internal values, is the new start's too
    nn_.primitiveFieldRef() = nnLocal;
    nn_.correctBoundaryConditions();
    // PBiCGStab with DILU: the six components in one pass (the same
    // arithmetic, bit for bit, at a fraction of the instructions)
    const dictionary& controls = nnEqn.solverDict();
    if
    (
        nnSolve_ == nnSolveType::fused
     && fusedPBiCGStab::handles(nnEqn, controls)
    )
    {
        fusedPBiCGStab::solve(nnEqn, controls, nnWorkspace_);
    }
    else
    {
        nnEqn.solve(controls);
    }
}

} // End namespace laminarModels
} // End namespace Foam
