/*---------------------------------------------------------------------------*\
    fusedPBiCGStab::blockMatrix: one lduMatrix for the slots of a block
    field (blockField.H): the off-diagonal shared, the diagonal per slot
    (with its component's boundary part), DILU's reciprocal diagonal per
    slot.  Amul, precondition and sumA are lduMatrix::Amul,
    DILUPreconditioner::precondition and lduMatrix::sumA, the same
    operations in the same order for each slot, over all slots at once.
\*---------------------------------------------------------------------------*/

#ifndef fusedPBiCGStabBlockMatrix_H
#define fusedPBiCGStabBlockMatrix_H

#include "blockField.H"
#include "lduMatrix.H"
#include "PtrList.H"

namespace Foam
{
namespace fusedPBiCGStab
{

// W: the slots per cell (4 or 6), fixed at compile time so that the
// loops over a cell's slots unroll
template<direction W_>
class blockMatrix
{
    const lduMatrix& m_;
    const blockLayout& layout_;
    const label nCells_;
    const label nFaces_;
    const label* const __restrict__ l_;
    const label* const __restrict__ u_;
    const label* const __restrict__ losort_;
    const scalar* const __restrict__ lower_;
    const scalar* const __restrict__ upper_;
    const blockField& diag_;
    blockField& rD_;
    const lduInterfaceFieldPtrsList& interfaces_;
    const PtrList<FieldField<Field, scalar>>& bouCoeffs_;  // by component

    // Coupled patches through OpenFOAM's interface updates, a slot at a
    // time, over copies of the cells they read or write
    labelList coupled_;
    mutable scalarField xc_;
    mutable scalarField yc_;

    // ... except where every coupled patch is a cyclic without a
    // transform: its update y_P -= coeff x_N (cyclicFvPatchField's) done
    // here for all slots at once, the patches in their order
    struct cyclicCoupling
    {
        const labelUList& cells;
        const labelUList& nbrCells;
        blockField coeffs;
    };
    PtrList<cyclicCoupling> cyclics_;

    void setCoupling();

    //- y -= the coupled patches' coefficients times x across them
    void coupledUpdate(const blockField& x, blockField& y) const;

public:

    blockMatrix
    (
        const lduMatrix& m,
        const blockLayout& layout,
        const blockField& diag,
        const lduInterfaceFieldPtrsList& interfaces,
        const PtrList<FieldField<Field, scalar>>& bouCoeffs,
        blockField& rD      // DILU's reciprocal diagonal: the caller's storage
    );

    //- y = A x, coupled patches included
    void Amul(const blockField& x, blockField& y) const;

    //- b -= the explicit part of the coupled patches at x (the update
    //  fvMatrix::solveSegregated makes to each component's source)
    void coupledSource(const blockField& x, blockField& b) const
    {
        coupledUpdate(x, b);
    }

    //- w = M^-1 r, DILU: forward sweep in losort order, then backward
    void precondition(const blockField& r, blockField& w) const;

    //- Row sums, coupled coefficients included
    void sumA(blockField& s) const;
};

} // End namespace fusedPBiCGStab
} // End namespace Foam

#endif
