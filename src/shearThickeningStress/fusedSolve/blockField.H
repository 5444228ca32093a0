/*---------------------------------------------------------------------------*\
    fusedPBiCGStab: the fields of the fused solve.  A block field holds the
    components OpenFOAM solves of a symmetric tensor (its valid components:
    six in 3D, four on a 2D or 1D mesh) side by side per cell, slot j of
    cell i at [W i + j] holding component cmpt[j].  Two slots go in one
    vector register: GCC's vector extension, SSE2 on x86-64 and scalars
    elsewhere, whose products, sums and quotients are IEEE's lane by lane,
    so that each lane has the bits of the scalar code.  Per-slot scalars
    (rho, alpha, omega, norms) are symmTensors used as six slots.
\*---------------------------------------------------------------------------*/

#ifndef fusedPBiCGStabBlockField_H
#define fusedPBiCGStabBlockField_H

#include "scalarField.H"
#include "symmTensorField.H"
#include "PstreamReduceOps.H"

namespace Foam
{
namespace fusedPBiCGStab
{

typedef scalarField blockField;
typedef symmTensor slots;

typedef scalar pair
    __attribute__((vector_size(2*sizeof(scalar)), aligned(sizeof(scalar))));

// unaligned: a cell's slots need not start on 16 bytes
inline pair& at(scalar* p)
{
    return *reinterpret_cast<pair*>(p);
}

inline const pair& at(const scalar* p)
{
    return *reinterpret_cast<const pair*>(p);
}

inline pair both(const scalar a)
{
    return pair{a, a};
}


// Which component each slot holds
struct blockLayout
{
    direction W;
    direction cmpt[pTraits<symmTensor>::nComponents];

    explicit blockLayout(const symmTensor::labelType& valid)
    :
        W(0)
    {
        for (direction c = 0; c < pTraits<symmTensor>::nComponents; ++c)
        {
            if (valid[c] != -1)
            {
                cmpt[W++] = c;
            }
        }
    }

    template<direction W_>
    void gather(const UList<symmTensor>& f, blockField& b) const
    {
        forAll(f, i)
        {
            for (direction j = 0; j < W_; ++j)
            {
                b[W_*i + j] = f[i][cmpt[j]];
            }
        }
    }

    template<direction W_>
    void scatter(const blockField& b, UList<symmTensor>& f) const
    {
        forAll(f, i)
        {
            for (direction j = 0; j < W_; ++j)
            {
                f[i][cmpt[j]] = b[W_*i + j];
            }
        }
    }
};


// y = a x, scalar by scalar
inline void multiply(const blockField& a, const blockField& x, blockField& y)
{
    const scalar* __restrict__ pa = a.cdata();
    const scalar* __restrict__ px = x.cdata();
    scalar* __restrict__ py = y.data();
    const label n = y.size();
    for (label k = 0; k < n; ++k)
    {
        py[k] = pa[k]*px[k];
    }
}


// A per-slot coefficient as pairs of slots
struct slotPairs
{
    pair v[3];

    explicit slotPairs(const slots& t)
    {
        for (direction q = 0; q < 3; ++q)
        {
            v[q] = pair{t[2*q], t[2*q + 1]};
        }
    }
};


// body(j, q) for each pair of slots of each cell: j its first scalar, q
// its place in the cell
template<direction W, class Body>
inline void forPairs(const label nCells, const Body& body)
{
    for (label i = 0; i < nCells; ++i)
    {
        for (direction q = 0; q < W/2; ++q)
        {
            body(W*i + 2*q, q);
        }
    }
}


struct prodOp
{
    static pair apply(const pair a, const pair b) { return a*b; }
};

struct magOp
{
    static pair apply(const pair a, const pair)
    {
        return pair{mag(a[0]), mag(a[1])};
    }
};

struct valueOp
{
    static pair apply(const pair a, const pair) { return a; }
};


// Per slot, the sum over cells of op(a, b) in cell order (the order of
// OpenFOAM's sum, sumProd, sumMag and sumSqr), reduced over processors
template<direction W, class Op>
slots slotSum(const blockField& a, const blockField& b, const label comm)
{
    const scalar* __restrict__ pa = a.cdata();
    const scalar* __restrict__ pb = b.cdata();
    pair s[3] = {both(0), both(0), both(0)};
    forPairs<W>(a.size()/W, [&](const label j, const direction q)
    {
        s[q] += Op::apply(at(pa + j), at(pb + j));
    });
    slots r(Zero);
    for (direction q = 0; q < W/2; ++q)
    {
        r[2*q] = s[q][0];
        r[2*q + 1] = s[q][1];
    }
    reduce(r, sumOp<slots>(), UPstream::msgType(), comm);
    return r;
}

} // End namespace fusedPBiCGStab
} // End namespace Foam

#endif
