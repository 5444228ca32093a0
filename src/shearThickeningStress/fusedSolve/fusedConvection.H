/*---------------------------------------------------------------------------*\
    fusedConvection: fvc::div(phi, vf, scheme) of a symmetric tensor (or a
    scalar) in one pass over the faces, where the scheme is Gauss with a linear, upwind or
    linearUpwind interpolation.  OpenFOAM forms the face values, then the
    face fluxes, then their surface integral, each a field of its own; here
    each face's value, flux and contribution to its two cells follow one
    another, the components two to a vector register (blockField.H), every
    operation gaussConvectionScheme::fvcDiv's in its order (the weights and
    linearUpwind's correction are the scheme's own), so the result is
    OpenFOAM's bit for bit.  Any other scheme: an invalid tmp (the caller
    then uses fvc::div).
\*---------------------------------------------------------------------------*/

#ifndef fusedConvection_H
#define fusedConvection_H

#include "volFields.H"
#include "surfaceFields.H"

namespace Foam
{
namespace fusedConvection
{

//- The internal field of fvc::div(phi, vf, scheme), or invalid
tmp<symmTensorField> div
(
    const surfaceScalarField& phi,
    const volSymmTensorField& vf,
    const word& scheme
);

//- The same for a scalar (the regularised model's xi), face by face
tmp<scalarField> div
(
    const surfaceScalarField& phi,
    const volScalarField& vf,
    const word& scheme
);

} // End namespace fusedConvection
} // End namespace Foam

#endif
