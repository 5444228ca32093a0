/*---------------------------------------------------------------------------*\
    fusedPBiCGStab::blockMatrix: see the header.
\*---------------------------------------------------------------------------*/

#include "blockMatrix.H"
#include "bitSet.H"
#include "cyclicFvPatchField.H"

namespace Foam
{
namespace fusedPBiCGStab
{

template<direction W_>
blockMatrix<W_>::blockMatrix
(
    const lduMatrix& m,
    const blockLayout& layout,
    const blockField& diag,
    const lduInterfaceFieldPtrsList& interfaces,
    const PtrList<FieldField<Field, scalar>>& bouCoeffs,
    blockField& rDStorage
)
:
    m_(m),
    layout_(layout),
    nCells_(diag.size()/W_),
    nFaces_(m.upper().size()),
    l_(m.lduAddr().lowerAddr().begin()),
    u_(m.lduAddr().upperAddr().begin()),
    losort_(m.lduAddr().losortAddr().begin()),
    lower_(m.lower().begin()),
    upper_(m.upper().begin()),
    diag_(diag),
    rD_(rDStorage),
    interfaces_(interfaces),
    bouCoeffs_(bouCoeffs),
    xc_(nCells_, Zero),
    yc_(nCells_, Zero)
{
    // DILU: rD_u -= (upper lower)/rD_l face by face, then 1/rD
    rD_ = diag;
    scalar* __restrict__ rD = rD_.data();
    for (label f = 0; f < nFaces_; ++f)
    {
        const pair ul = both(upper_[f]*lower_[f]);
        scalar* __restrict__ ru = rD + W_*u_[f];
        const scalar* __restrict__ rl = rD + W_*l_[f];
        for (direction q = 0; q < W_; q += 2)
        {
            at(ru + q) = at(ru + q) - ul/at(rl + q);
        }
    }
    const label nk = rD_.size();
    for (label k = 0; k < nk; ++k)
    {
        rD[k] = 1.0/rD[k];
    }
    setCoupling();
}


template<direction W_>
void blockMatrix<W_>::setCoupling()
{
    typedef cyclicFvPatchField<symmTensor> cyclicField;
    bool allCyclic = true;
    bitSet seen(nCells_);
    DynamicList<label> cells;
    forAll(interfaces_, patchi)
    {
        if (!interfaces_.set(patchi))
        {
            continue;
        }
        const lduInterfaceField& f = interfaces_[patchi];
        allCyclic = allCyclic
            && typeid(f) == typeid(cyclicField)
            && !refCast<const cyclicField>(f).doTransform();
        for (const label i : m_.lduAddr().patchAddr(patchi))
        {
            if (seen.set(i))
            {
                cells.append(i);
            }
        }
    }
    if (!allCyclic)
    {
        coupled_.transfer(cells);
        return;
    }
    forAll(interfaces_, patchi)
    {
        if (!interfaces_.set(patchi))
        {
            continue;
        }
        const cyclicField& f = refCast<const cyclicField>(interfaces_[patchi]);
        const labelUList& faceCells = m_.lduAddr().patchAddr(patchi);
        blockField coeffs(W_*faceCells.size());
        for (direction j = 0; j < W_; ++j)
        {
            const scalarField& c = bouCoeffs_[layout_.cmpt[j]][patchi];
            forAll(c, i)
            {
                coeffs[W_*i + j] = c[i];
            }
        }
        cyclics_.append
        (
            new cyclicCoupling
            {
                faceCells,
                f.cyclicPatch().cyclicPatch().neighbPatch().faceCells(),
                coeffs
            }
        );
    }
}


template<direction W_>
void blockMatrix<W_>::Amul(const blockField& x, blockField& y) const
{
    multiply(diag_, x, y);
    const scalar* __restrict__ px = x.cdata();
    scalar* __restrict__ py = y.data();
    for (label f = 0; f < nFaces_; ++f)
    {
        const scalar* __restrict__ xl = px + W_*l_[f];
        const scalar* __restrict__ xu = px + W_*u_[f];
        scalar* __restrict__ yl = py + W_*l_[f];
        scalar* __restrict__ yu = py + W_*u_[f];
        const pair lo = both(lower_[f]);
        const pair up = both(upper_[f]);
        for (direction q = 0; q < W_; q += 2)
        {
            at(yu + q) = at(yu + q) + lo*at(xl + q);
        }
        for (direction q = 0; q < W_; q += 2)
        {
            at(yl + q) = at(yl + q) + up*at(xu + q);
        }
    }
    coupledUpdate(x, y);
}


template<direction W_>
void blockMatrix<W_>::coupledUpdate(const blockField& x, blockField& y) const
{
    const scalar* __restrict__ px = x.cdata();
    scalar* __restrict__ py = y.data();
    for (const cyclicCoupling& cc : cyclics_)
    {
        const scalar* __restrict__ pc = cc.coeffs.cdata();
        forAll(cc.cells, i)
        {
            scalar* __restrict__ yP = py + W_*cc.cells[i];
            const scalar* __restrict__ xN = px + W_*cc.nbrCells[i];
            const scalar* __restrict__ ci = pc + W_*i;
            for (direction q = 0; q < W_; q += 2)
            {
                at(yP + q) = at(yP + q) - at(ci + q)*at(xN + q);
            }
        }
    }

    for (direction j = 0; j < W_ && !coupled_.empty(); ++j)
    {
        const direction c = layout_.cmpt[j];
        for (const label i : coupled_)
        {
            xc_[i] = px[W_*i + j];
            yc_[i] = py[W_*i + j];
        }
        m_.initMatrixInterfaces(true, bouCoeffs_[c], interfaces_, xc_, yc_, c);
        m_.updateMatrixInterfaces
        (
            true, bouCoeffs_[c], interfaces_, xc_, yc_, c
        );
        for (const label i : coupled_)
        {
            py[W_*i + j] = yc_[i];
        }
    }
}


template<direction W_>
void blockMatrix<W_>::precondition(const blockField& r, blockField& w) const
{
    multiply(rD_, r, w);
    scalar* __restrict__ pw = w.data();
    const scalar* __restrict__ rD = rD_.cdata();
    for (label face = 0; face < nFaces_; ++face)
    {
        const label f = losort_[face];
        const pair lo = both(lower_[f]);
        const scalar* __restrict__ wl = pw + W_*l_[f];
        scalar* __restrict__ wu = pw + W_*u_[f];
        const scalar* __restrict__ du = rD + W_*u_[f];
        for (direction q = 0; q < W_; q += 2)
        {
            at(wu + q) = at(wu + q) - at(du + q)*lo*at(wl + q);
        }
    }
    for (label f = nFaces_ - 1; f >= 0; --f)
    {
        const pair up = both(upper_[f]);
        scalar* __restrict__ wl = pw + W_*l_[f];
        const scalar* __restrict__ wu = pw + W_*u_[f];
        const scalar* __restrict__ dl = rD + W_*l_[f];
        for (direction q = 0; q < W_; q += 2)
        {
            at(wl + q) = at(wl + q) - at(dl + q)*up*at(wu + q);
        }
    }
}


template<direction W_>
void blockMatrix<W_>::sumA(blockField& s) const
{
    s = diag_;
    scalar* __restrict__ ps = s.data();
    for (label f = 0; f < nFaces_; ++f)
    {
        scalar* __restrict__ su = ps + W_*u_[f];
        scalar* __restrict__ sl = ps + W_*l_[f];
        const pair lo = both(lower_[f]);
        const pair up = both(upper_[f]);
        for (direction q = 0; q < W_; q += 2)
        {
            at(su + q) = at(su + q) + lo;
        }
        for (direction q = 0; q < W_; q += 2)
        {
            at(sl + q) = at(sl + q) + up;
        }
    }
    forAll(interfaces_, patchi)
    {
        if (!interfaces_.set(patchi))
        {
            continue;
        }
        const labelUList& pa = m_.lduAddr().patchAddr(patchi);
        for (direction j = 0; j < W_; ++j)
        {
            const scalarField& pc = bouCoeffs_[layout_.cmpt[j]][patchi];
            forAll(pa, i)
            {
                ps[W_*pa[i] + j] -= pc[i];
            }
        }
    }
}

template class blockMatrix<4>;
template class blockMatrix<6>;

} // End namespace fusedPBiCGStab
} // End namespace Foam
