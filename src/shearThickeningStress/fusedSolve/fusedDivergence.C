/*---------------------------------------------------------------------------*\
    fusedDivergence: see the header.
\*---------------------------------------------------------------------------*/

#include "fusedDivergence.H"
#include "extrapolatedCalculatedFvPatchFields.H"

namespace Foam
{
namespace fusedDivergence
{

tmp<volVectorField> stressFlux
(
    const volTensorField& T,
    const surfaceScalarField& nuf,
    const surfaceVectorField& flux
)
{
    const fvMesh& mesh = T.mesh();
    tmp<volVectorField> tvf
    (
        new volVectorField
        (
            IOobject
            (
                "surfaceIntegrate(stressFlux)", T.instance(), mesh,
                IOobject::NO_READ, IOobject::NO_WRITE
            ),
            mesh,
            dimensioned<vector>
            (
                mesh.Sf().dimensions()*T.dimensions()/dimVol, Zero
            ),
            extrapolatedCalculatedFvPatchField<vector>::typeName
        )
    );
    vectorField& ivf = tvf.ref().primitiveFieldRef();

    const surfaceScalarField& w = mesh.weights();
    const vectorField& Sf = mesh.Sf();
    const tensorField& Ti = T;
    const scalarField& wi = w;
    const scalarField& nui = nuf;
    const vectorField& fi = flux;
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    forAll(own, f)
    {
        const label P = own[f], N = nei[f];
        const vector F =
            (Sf[f] & (wi[f]*(Ti[P] - Ti[N]) + Ti[N])) - nui[f]*fi[f];
        ivf[P] += F;
        ivf[N] -= F;
    }

    forAll(mesh.boundary(), patchi)
    {
        const fvPatchTensorField& pT = T.boundaryField()[patchi];
        const vectorField& pSf = mesh.Sf().boundaryField()[patchi];
        const scalarField& pw = w.boundaryField()[patchi];
        const vectorField pF
        (
            (
                pT.coupled()
              ? pSf
              & (pw*pT.patchInternalField() + (1.0 - pw)*pT.patchNeighbourField())
              : pSf & pT
            )
          - nuf.boundaryField()[patchi]*flux.boundaryField()[patchi]
        );
        const labelUList& faceCells = mesh.boundary()[patchi].faceCells();
        forAll(pF, i)
        {
            ivf[faceCells[i]] += pF[i];
        }
    }

    ivf /= mesh.Vsc();
    tvf.ref().correctBoundaryConditions();
    return tvf;
}

} // End namespace fusedDivergence
} // End namespace Foam
