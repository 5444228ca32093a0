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

} // End anonymous namespace


tmp<symmTensorField> div
(
    const surfaceScalarField& phi,
    const volSymmTensorField& vf,
    const word& scheme
)
{
    const fvMesh& mesh = vf.mesh();
    const tmp<fv::convectionScheme<symmTensor>> tcs
    (
        fv::convectionScheme<symmTensor>::New(mesh, phi, mesh.divScheme(scheme))
    );
    typedef fv::gaussConvectionScheme<symmTensor> gaussScheme;
    if (typeid(tcs()) != typeid(gaussScheme))
    {
        return tmp<symmTensorField>();
    }
    const surfaceInterpolationScheme<symmTensor>& is =
        refCast<const gaussScheme>(tcs()).interpScheme();
    const word& type = is.type();
    if (type != "linear" && type != "upwind" && type != "linearUpwind")
    {
        return tmp<symmTensorField>();
    }

    // surfaceInterpolationScheme::interpolate(vf): the weights, then the
    // explicit correction where the scheme has one
    const tmp<surfaceScalarField> tw(is.weights(vf));
    const surfaceScalarField& w = tw();
    tmp<surfaceSymmTensorField> tcorr;
    if (is.corrected())
    {
        tcorr = is.correction(vf);
    }

    tmp<symmTensorField> tdiv(new symmTensorField(vf.size(), Zero));
    symmTensorField& d = tdiv.ref();
    if (tcorr.valid())
    {
        internalFaces<true>(phi, w, vf, tcorr().primitiveField(), d);
    }
    else
    {
        internalFaces<false>(phi, w, vf, symmTensorField::null(), d);
    }
    forAll(mesh.boundary(), patchi)
    {
        const fvPatchSymmTensorField& pvf = vf.boundaryField()[patchi];
        const scalarField& pw = w.boundaryField()[patchi];
        symmTensorField sf
        (
            pvf.coupled()
          ? symmTensorField
            (
                pw*pvf.patchInternalField()
              + (1.0 - pw)*pvf.patchNeighbourField()
            )
          : symmTensorField(pvf)
        );
        if (tcorr.valid())
        {
            sf += tcorr().boundaryField()[patchi];
        }
        const symmTensorField flux(phi.boundaryField()[patchi]*sf);
        const labelUList& fc = mesh.boundary()[patchi].faceCells();
        forAll(fc, i)
        {
            d[fc[i]] += flux[i];
        }
    }
    d /= mesh.Vsc();
    return tdiv;
}

} // End namespace fusedConvection
} // End namespace Foam
