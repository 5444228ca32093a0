/*---------------------------------------------------------------------------*\
Function
    Foam::laminarModels::wedgeFluxVelocity

Description
    Cell velocity for the wedge faces of the flux-consistent velocity
    gradient on an axisymmetric mesh.

    A wedge face carries the cell value rotated by half the wedge angle.
    Its hoop component is the face-normal one (replaced by the face flux, as
    on every face); the in-plane (radial, axial) components are tangential
    to the face, so interpolation gives the cell's.  Through the wedge faces
    the radial one gives the hoop strain u_r/r.  The cell-centred radial
    velocity of the pressure-velocity coupling is not the flux's (the
    Rhie-Chow difference, where the radial flux is zero), and in the prism
    cells on the axis (r = 2 dr/3) that becomes a large hoop strain, which
    the fabric follows to jamming (docs/numerics.md).
    The radial velocity of a wedge cell is the normal velocity of its radial
    faces, so, like d(u_r)/dr, it is taken from the flux: the in-plane
    components are the least-squares fit to phi over the cell's faces other
    than wedge and empty ones (fvc::reconstruct restricted to those faces);
    the components those faces cannot resolve (the wedge normal, an empty
    direction) stay the cell value.  Returns U itself where the mesh has no
    wedge patch.
\*---------------------------------------------------------------------------*/

#ifndef wedgeFluxVelocity_H
#define wedgeFluxVelocity_H

#include "volFields.H"
#include "surfaceFields.H"
#include "wedgeFvPatch.H"
#include "emptyFvPatch.H"

namespace Foam
{
namespace laminarModels
{

inline tmp<vectorField> wedgeFluxVelocity
(
    const volVectorField& U,
    const surfaceScalarField& phi
)
{
    const fvMesh& mesh = U.mesh();
    tmp<vectorField> tUc(new vectorField(U.primitiveField()));

    bool wedge = false;
    forAll(mesh.boundary(), patchi)
    {
        wedge = wedge || isA<wedgeFvPatch>(mesh.boundary()[patchi]);
    }
    if (!wedge)
    {
        return tUc;
    }

    // sum over the cell's faces of n n |Sf| and n phi (the same for owner
    // and neighbour: both signs flip)
    symmTensorField M(mesh.nCells(), Zero);
    vectorField b(mesh.nCells(), Zero);
    const vectorField& Sf = mesh.Sf().primitiveField();
    const scalarField& magSf = mesh.magSf().primitiveField();
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    forAll(own, facei)
    {
        const vector n(Sf[facei]/magSf[facei]);
        const symmTensor nn(sqr(n)*magSf[facei]);
        const vector bn(n*phi[facei]);
        M[own[facei]] += nn;
        M[nei[facei]] += nn;
        b[own[facei]] += bn;
        b[nei[facei]] += bn;
    }
    forAll(mesh.boundary(), patchi)
    {
        const fvPatch& pp = mesh.boundary()[patchi];
        if (isA<wedgeFvPatch>(pp) || isA<emptyFvPatch>(pp))
        {
            continue;
        }
        const labelUList& fc = pp.faceCells();
        const vectorField& pSf = pp.Sf();
        const scalarField& pmagSf = pp.magSf();
        const scalarField& pphi = phi.boundaryField()[patchi];
        forAll(fc, facei)
        {
            const vector n(pSf[facei]/pmagSf[facei]);
            M[fc[facei]] += sqr(n)*pmagSf[facei];
            b[fc[facei]] += n*pphi[facei];
        }
    }

    // Directions no remaining face resolves (the wedge normal, an empty
    // direction) keep the cell value
    // (geometricD marks the wedge normal but not an empty direction)
    const Vector<label>& gd = mesh.geometricD();
    const Vector<label>& sd = mesh.solutionD();
    vectorField& Uc = tUc.ref();
    forAll(Uc, celli)
    {
        const scalar s = tr(M[celli]);
        for (direction k = 0; k < vector::nComponents; ++k)
        {
            if (gd[k] == -1 || sd[k] == -1)
            {
                vector e(Zero);
                e[k] = 1;
                M[celli] += s*sqr(e);
                b[celli] += s*e*Uc[celli][k];
            }
        }
        Uc[celli] = inv(M[celli]) & b[celli];
    }
    return tUc;
}

} // End namespace laminarModels
} // End namespace Foam

#endif
