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

    // Face velocity: tangential part interpolated, normal part from phi,
    // Uf += nf (Un - nf.Uf) with nf = Sf/|Sf| and Un = phi/|Sf|; and its
    // Gauss gradient (gaussGrad::gradf) in the same pass over the faces,
    // face by face the operations of those field expressions
    const fvMesh& mesh = this->mesh_;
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

    const auto fluxNormal = []
    (
        const vector& S, const scalar magS, const scalar phi, vector& u
    )
    {
        const vector n(S/magS);
        u += n*(phi/magS - (n & u));
    };
    tmp<volTensorField> tgrad
    (
        new volTensorField
        (
            IOobject
            (
                "grad(" + U.name() + ')',
                Uf.instance(),
                mesh,
                IOobject::NO_READ,
                IOobject::NO_WRITE
            ),
            mesh,
            dimensioned<tensor>(Uf.dimensions()/dimLength, Zero),
            extrapolatedCalculatedFvPatchField<tensor>::typeName
        )
    );
    volTensorField& grad = tgrad.ref();
    tensorField& ig = grad.primitiveFieldRef();
    {
        const labelUList& own = mesh.owner();
        const labelUList& nei = mesh.neighbour();
        const vectorField& Sf = mesh.Sf();
        const scalarField& magSf = mesh.magSf();
        const scalarField& phi = this->phi_;
        vectorField& iUf = Uf.primitiveFieldRef();
        forAll(own, facei)
        {
            fluxNormal(Sf[facei], magSf[facei], phi[facei], iUf[facei]);
            const tensor SfUf(Sf[facei]*iUf[facei]);
            ig[own[facei]] += SfUf;
            ig[nei[facei]] -= SfUf;
        }
        surfaceVectorField::Boundary& Ufb = Uf.boundaryFieldRef();
        forAll(Ufb, patchi)
        {
            const vectorField& pSf = mesh.Sf().boundaryField()[patchi];
            const scalarField& pmagSf = mesh.magSf().boundaryField()[patchi];
            const scalarField& pphi = this->phi_.boundaryField()[patchi];
            vectorField& pUf = Ufb[patchi];
            forAll(pUf, i)
            {
                fluxNormal(pSf[i], pmagSf[i], pphi[i], pUf[i]);
            }
        }
        forAll(Ufb, patchi)
        {
            const labelUList& fc = mesh.boundary()[patchi].faceCells();
            const vectorField& pSf = mesh.Sf().boundaryField()[patchi];
            const vectorField& pUf = Ufb[patchi];
            forAll(pUf, i)
            {
                ig[fc[i]] += pSf[i]*pUf[i];
            }
        }
        ig /= mesh.V();
        grad.correctBoundaryConditions();
    }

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
