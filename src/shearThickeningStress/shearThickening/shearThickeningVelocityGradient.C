/*---------------------------------------------------------------------------*\
    shearThickening: the velocity gradient seen by the model
    (velocityGradient fluxConsistent | cellCentred)
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

#include "wedgeFluxVelocity.H"

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
tmp<volTensorField>
shearThickening<BasicTurbulenceModel>::velocityGradient() const
{
    const volVectorField& U = this->U_;
    if (gradient_ == velocityGradientType::cellCentred)
    {
        tmp<volTensorField> tgrad(fvc::grad(U));
        if (wallGradient_ == wallGradientType::quadratic)
        {
            correctWallGradient(tgrad.ref(), false);
        }
        return tgrad;
    }

    // Face velocity: tangential part interpolated, normal part from phi
    const fvMesh& mesh = this->mesh_;
    const surfaceVectorField nf(mesh.Sf()/mesh.magSf());
    surfaceVectorField Uf(fvc::interpolate(U));

    // Wedge faces: the rotated cell velocity with its in-plane part from
    // the flux (wedgeFluxVelocity.H: no spurious hoop strain u_r/r)
    {
        const vectorField Ubar(wedgeFluxVelocity(U, this->phi_));
        surfaceVectorField::Boundary& Ufb = Uf.boundaryFieldRef();
        forAll(Ufb, patchi)
        {
            const fvPatch& pp = mesh.boundary()[patchi];
            if (isA<wedgeFvPatch>(pp))
            {
                Ufb[patchi] = transform
                (
                    refCast<const wedgeFvPatch>(pp).faceT(),
                    vectorField(Ubar, pp.faceCells())
                );
            }
        }
    }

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
    if (wallGradient_ == wallGradientType::quadratic)
    {
        correctWallGradient(grad, true);
    }
    return tgrad;
}

} // End namespace laminarModels
} // End namespace Foam
