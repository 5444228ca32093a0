/*---------------------------------------------------------------------------*\
    fusedConvection: see the header.
\*---------------------------------------------------------------------------*/

#include "fusedConvection.H"
#include "blockField.H"
#include "gaussConvectionScheme.H"

namespace Foam
{
namespace fusedConvection
{

namespace
{

// The internal faces: lambda (vP - vN) + vN [+ the correction], times phi,
// added to the owner and taken from the neighbour
template<bool corrected>
void internalFaces
(
    const surfaceScalarField& phi,
    const surfaceScalarField& w,
    const volSymmTensorField& vf,
    const symmTensorField& corr,
    symmTensorField& d
)
{
    using namespace fusedPBiCGStab;     // pair, at, both
    const fvMesh& mesh = vf.mesh();
    scalar* __restrict__ pd = reinterpret_cast<scalar*>(d.data());
    const scalar* __restrict__ pv =
        reinterpret_cast<const scalar*>(vf.primitiveField().cdata());
    const scalar* __restrict__ pc = reinterpret_cast<const scalar*>(corr.cdata());
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    const scalarField& wi = w;
    const scalarField& phii = phi;
    forAll(own, f)
    {
        const pair l = both(wi[f]);
        const pair fl = both(phii[f]);
        const scalar* __restrict__ vP = pv + 6*own[f];
        const scalar* __restrict__ vN = pv + 6*nei[f];
        scalar* __restrict__ dP = pd + 6*own[f];
        scalar* __restrict__ dN = pd + 6*nei[f];
        for (direction q = 0; q < 6; q += 2)
        {
            pair sf = l*(at(vP + q) - at(vN + q)) + at(vN + q);
            if (corrected)
            {
                sf = sf + at(pc + 6*f + q);
            }
            const pair flux = fl*sf;
            at(dP + q) = at(dP + q) + flux;
            at(dN + q) = at(dN + q) - flux;
        }
    }
}

// The same for a scalar field, face by face
template<bool corrected>
void internalFaces
(
    const surfaceScalarField& phi,
    const surfaceScalarField& w,
    const volScalarField& vf,
    const scalarField& corr,
    scalarField& d
)
{
    const fvMesh& mesh = vf.mesh();
    const scalarField& v = vf.primitiveField();
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    const scalarField& wi = w;
    const scalarField& phii = phi;
    forAll(own, f)
    {
        const label P = own[f], N = nei[f];
        scalar sf = wi[f]*(v[P] - v[N]) + v[N];
        if (corrected)
        {
            sf = sf + corr[f];
        }
        const scalar flux = phii[f]*sf;
        d[P] += flux;
        d[N] -= flux;
    }
}

} // End anonymous namespace


template<class Type>
tmp<Field<Type>> divOf
(
    const surfaceScalarField& phi,
    const GeometricField<Type, fvPatchField, volMesh>& vf,
    const word& scheme
)
{
    const fvMesh& mesh = vf.mesh();
    const tmp<fv::convectionScheme<Type>> tcs
    (
        fv::convectionScheme<Type>::New(mesh, phi, mesh.divScheme(scheme))
    );
    typedef fv::gaussConvectionScheme<Type> gaussScheme;
    if (typeid(tcs()) != typeid(gaussScheme))
    {
        return tmp<Field<Type>>();
    }
    const surfaceInterpolationScheme<Type>& is =
        refCast<const gaussScheme>(tcs()).interpScheme();
    const word& type = is.type();
    if (type != "linear" && type != "upwind" && type != "linearUpwind")
    {
        return tmp<Field<Type>>();
    }

    // surfaceInterpolationScheme::interpolate(vf): the weights, then the
    // explicit correction where the scheme has one
    const tmp<surfaceScalarField> tw(is.weights(vf));
    const surfaceScalarField& w = tw();
    tmp<GeometricField<Type, fvsPatchField, surfaceMesh>> tcorr;
    if (is.corrected())
    {
        tcorr = is.correction(vf);
    }

    tmp<Field<Type>> tdiv(new Field<Type>(vf.size(), Zero));
    Field<Type>& d = tdiv.ref();
    if (tcorr.valid())
    {
        internalFaces<true>(phi, w, vf, tcorr().primitiveField(), d);
    }
    else
    {
        internalFaces<false>(phi, w, vf, Field<Type>::null(), d);
    }
    forAll(mesh.boundary(), patchi)
    {
        const fvPatchField<Type>& pvf = vf.boundaryField()[patchi];
        const scalarField& pw = w.boundaryField()[patchi];
        Field<Type> sf
        (
            pvf.coupled()
          ? Field<Type>
            (
                pw*pvf.patchInternalField()
              + (1.0 - pw)*pvf.patchNeighbourField()
            )
          : Field<Type>(pvf)
        );
        if (tcorr.valid())
        {
            sf += tcorr().boundaryField()[patchi];
        }
        const Field<Type> flux(phi.boundaryField()[patchi]*sf);
        const labelUList& fc = mesh.boundary()[patchi].faceCells();
        forAll(fc, i)
        {
            d[fc[i]] += flux[i];
        }
    }
    d /= mesh.Vsc();
    return tdiv;
}



tmp<symmTensorField> div
(
    const surfaceScalarField& phi,
    const volSymmTensorField& vf,
    const word& scheme
)
{
    return divOf(phi, vf, scheme);
}


tmp<scalarField> div
(
    const surfaceScalarField& phi,
    const volScalarField& vf,
    const word& scheme
)
{
    return divOf(phi, vf, scheme);
}

} // End namespace fusedConvection
} // End namespace Foam
