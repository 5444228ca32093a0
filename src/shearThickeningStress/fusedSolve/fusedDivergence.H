/*---------------------------------------------------------------------------*\
    fusedDivergence: the momentum terms' explicit divergence,
        fvc::surfaceIntegrate((Sf & linear(T)) - nuf*flux),
    in one pass over the faces: each face's interpolated stress, its flux
    less the given one and the contributions to its two cells follow one
    another, every operation linear::dotInterpolate's, the product, the
    difference and fvc::surfaceIntegrate's in their order, so the result
    is OpenFOAM's bit for bit without the three face fields between them.
\*---------------------------------------------------------------------------*/

#ifndef fusedDivergence_H
#define fusedDivergence_H

#include "volFields.H"
#include "surfaceFields.H"

namespace Foam
{
namespace fusedDivergence
{

//- fvc::surfaceIntegrate(linear<tensor>(mesh).dotInterpolate(Sf, T)
//  - nuf*flux)
tmp<volVectorField> stressFlux
(
    const volTensorField& T,
    const surfaceScalarField& nuf,
    const surfaceVectorField& flux
);

} // End namespace fusedDivergence
} // End namespace Foam

#endif
