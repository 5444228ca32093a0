/*---------------------------------------------------------------------------*\
    shearThickening: the regularised model's gradient term ell^2 lap(xi),
    as OpenFOAM's Gauss laplacian forms it (gaussLaplacianScheme: the
    snGrad scheme's face gradient and its non-orthogonal correction), with
    one change of where, not of what: the correction of the old xi, which
    the old transport T(xi0) needs, is kept for the implicit term, which
    needs that of the current xi, while the two are the same field values
    (the first outer corrector of every step).  The correction is a cell
    gradient interpolated to the faces, most of the term's cost.  Any
    laplacian scheme but Gauss: fvc/fvm::laplacian as they are.
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
tmp<fv::snGradScheme<scalar>>
shearThickening<BasicTurbulenceModel>::xiSnGradScheme() const
{
    // "Gauss <interpolation> <snGrad>", read as laplacianScheme::New and
    // gaussLaplacianScheme's constructor read it
    const fvMesh& mesh = this->mesh_;
    ITstream& is =
        mesh.laplacianScheme("laplacian(ell2," + xi_.name() + ')');
    is.rewind();
    const word type(is);
    if (type != fv::gaussLaplacianScheme<scalar, scalar>::typeName)
    {
        is.rewind();
        return tmp<fv::snGradScheme<scalar>>();
    }
    // (the interpolation of gamma, read past: gamma is uniform, ell^2)
    surfaceInterpolationScheme<scalar>::New(mesh, is);
    tmp<fv::snGradScheme<scalar>> tsg(fv::snGradScheme<scalar>::New(mesh, is));
    is.rewind();
    return tsg;
}


template<class BasicTurbulenceModel>
tmp<scalarField> shearThickening<BasicTurbulenceModel>::xiLaplacianOld
(
    const dimensionedScalar& ell2
) const
{
    const volScalarField& xi0 = xi_.oldTime();
    const tmp<fv::snGradScheme<scalar>> tsg(xiSnGradScheme());
    if (!tsg.valid())
    {
        return tmp<scalarField>
        (
            new scalarField
            (
                fvc::laplacian
                (
                    ell2, xi0, "laplacian(ell2," + xi_.name() + ')'
                )().primitiveField()
            )
        );
    }
    // fvc::laplacian(gamma, vf) = div((gamma snGrad(vf)) |Sf|), snGrad =
    // deltaCoeffs (vf_N - vf_P) plus its correction: each face's value and
    // flux and the sums over its cells in one pass over the faces, in the
    // order of OpenFOAM's field operations
    const fvMesh& mesh = this->mesh_;
    const fv::snGradScheme<scalar>& sg = tsg();
    const tmp<surfaceScalarField> tdc(sg.deltaCoeffs(xi0));
    const surfaceScalarField& dc = tdc();
    if (sg.corrected())
    {
        xiCorrection0_ = sg.correction(xi0);
    }
    const bool corrected = xiCorrection0_.valid();
    const scalar g = ell2.value();
    const scalarField& x = xi0.primitiveField();
    const scalarField& magSf = mesh.magSf();
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    tmp<scalarField> tlap(new scalarField(x.size(), Zero));
    scalarField& lap = tlap.ref();
    forAll(own, f)
    {
        scalar sn = dc[f]*(x[nei[f]] - x[own[f]]);
        if (corrected)
        {
            sn = sn + xiCorrection0_()[f];
        }
        const scalar h = (g*sn)*magSf[f];
        lap[own[f]] += h;
        lap[nei[f]] -= h;
    }
    forAll(mesh.boundary(), patchi)
    {
        const fvPatchScalarField& pxi = xi0.boundaryField()[patchi];
        scalarField psn
        (
            pxi.coupled() ? pxi.snGrad(dc.boundaryField()[patchi]) : pxi.snGrad()
        );
        if (corrected)
        {
            psn += xiCorrection0_().boundaryField()[patchi];
        }
        const scalarField ph((g*psn)*mesh.magSf().boundaryField()[patchi]);
        const labelUList& fc = mesh.boundary()[patchi].faceCells();
        forAll(ph, i)
        {
            lap[fc[i]] += ph[i];
        }
    }
    lap /= mesh.Vsc();
    return tlap;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::subtractXiLaplacian
(
    fvScalarMatrix& xiEqn,
    const volScalarField::Internal& rate,
    const dimensionedScalar& ell2
)
{
    const tmp<fv::snGradScheme<scalar>> tsg(xiSnGradScheme());
    // the old xi's correction, if the old transport formed one (not with a
    // plain split): taken over (a tmp's copy of an empty one is an error)
    tmp<surfaceScalarField> tcorr0;
    if (xiCorrection0_.valid())
    {
        tcorr0 = xiCorrection0_;
    }
    xiCorrection0_.clear();
    const fvMesh& mesh = this->mesh_;
    // (a flux-required xi would keep a face flux correction, which
    // OpenFOAM does not scale by the rate: it stops there as before)
    if (!tsg.valid() || mesh.fluxRequired(xi_.name()) || !xiEqn.asymmetric())
    {
        xiEqn -= rate*fvm::laplacian(ell2, xi_);
        return;
    }

    // xiEqn -= rate*fvm::laplacian(ell2, xi) on xiEqn's coefficients: the
    // laplacian of gaussLaplacianScheme<scalar, scalar>::fvmLaplacian
    // (fvmLaplacianUncorrected and the correction's source), scaled row by
    // row (fvMatrix::operator*=) and subtracted (fvMatrix::operator-=),
    // each coefficient by the same operations in the same order
    const surfaceScalarField Gamma
    (
        IOobject(ell2.name(), xi_.instance(), mesh), mesh, ell2
    );
    const surfaceScalarField gammaMagSf(Gamma*mesh.magSf());
    const tmp<surfaceScalarField> tdc(tsg().deltaCoeffs(xi_));
    const scalarField& dc = tdc();
    const scalarField& gms = gammaMagSf;
    const scalarField& r = rate.field();
    const labelUList& l = xiEqn.lduAddr().lowerAddr();
    const labelUList& u = xiEqn.lduAddr().upperAddr();
    scalarField& upper = xiEqn.upper();
    scalarField& lower = xiEqn.lower();
    scalarField lapDiag(xi_.size(), Zero);
    forAll(upper, f)
    {
        const scalar uf = dc[f]*gms[f];
        lapDiag[l[f]] -= uf;
        lapDiag[u[f]] -= uf;
        upper[f] -= uf*r[l[f]];
        lower[f] -= uf*r[u[f]];
    }
    lapDiag *= r;
    xiEqn.diag() -= lapDiag;

    if (tsg().corrected())
    {
        // the old xi's correction where it is this one's: the same values
        // (cells and boundary, bit for bit) and the same gradient scheme
        const volScalarField& xi0 = xi_.oldTime();
        auto same = [](const scalarField& a, const scalarField& b)
        {
            return
                a.size() == b.size()
             && std::memcmp(a.cdata(), b.cdata(), a.byteSize()) == 0;
        };
        bool reuse =
            tcorr0.valid()
         && static_cast<const tokenList&>
            (
                mesh.gradScheme("grad(" + xi_.name() + ')')
            )
         == static_cast<const tokenList&>
            (
                mesh.gradScheme("grad(" + xi0.name() + ')')
            )
         && same(xi_.primitiveField(), xi0.primitiveField());
        forAll(xi_.boundaryField(), patchi)
        {
            reuse = reuse
             && same(xi_.boundaryField()[patchi], xi0.boundaryField()[patchi]);
        }
        const tmp<surfaceScalarField> tcorr
        (
            reuse ? tcorr0 : tsg().correction(xi_)
        );
        scalarField lapSource(xi_.size(), Zero);
        lapSource -= mesh.V()*fvc::div(gammaMagSf*tcorr())().primitiveField();
        lapSource *= r;
        xiEqn.source() -= lapSource;
    }

    forAll(xi_.boundaryField(), patchi)
    {
        const fvPatchScalarField& pvf = xi_.boundaryField()[patchi];
        const fvsPatchScalarField& pGamma = gammaMagSf.boundaryField()[patchi];
        const fvsPatchScalarField& pdc = tdc().boundaryField()[patchi];
        scalarField ic
        (
            pvf.coupled()
          ? pGamma*pvf.gradientInternalCoeffs(pdc)
          : pGamma*pvf.gradientInternalCoeffs()
        );
        scalarField bc
        (
            pvf.coupled()
          ? -pGamma*pvf.gradientBoundaryCoeffs(pdc)
          : -pGamma*pvf.gradientBoundaryCoeffs()
        );
        const scalarField pr(mesh.boundary()[patchi].patchInternalField(r));
        ic *= pr;
        bc *= pr;
        xiEqn.internalCoeffs()[patchi] -= ic;
        xiEqn.boundaryCoeffs()[patchi] -= bc;
    }
}

} // End namespace laminarModels
} // End namespace Foam
