/*---------------------------------------------------------------------------*\
    fusedPBiCGStab: the components of a symmetric-tensor fvMatrix solved
    together, by BiCGStab (van der Vorst, SIAM J. Sci. Stat. Comput. 13,
    1992) preconditioned by DILU, where OpenFOAM's segregated solve runs
    PBiCGStab once per component over the same matrix.

    One pass over the faces serves all the components OpenFOAM solves (six
    in 3D, four on a 2D or 1D mesh): each face's addresses and coefficients
    are loaded once, and a cell's values lie side by side, two to a vector
    register (blockField.H, blockMatrix.H).  The
    arithmetic is OpenFOAM's, operation for operation and in the same order
    per component (products, sweeps, sums, the convergence tests and
    norms), so the solution, residuals and iteration counts are those of
    fvMatrix::solve() with the same controls, bit for bit.  Coupled
    patches (cyclic, processor) go through OpenFOAM's own interface
    updates, one component at a time, over the cells they touch (plain
    cyclics in the fused pass).

    handles() says whether the controls ask for exactly this solver
    (solver PBiCGStab, preconditioner DILU, segregated, maxIter not 0) on a
    matrix with off-diagonal terms; anything else stays with OpenFOAM.
\*---------------------------------------------------------------------------*/

#ifndef fusedPBiCGStab_H
#define fusedPBiCGStab_H

#include "fvMatrices.H"
#include "scalarField.H"
#include "PtrList.H"

namespace Foam
{
namespace fusedPBiCGStab
{

//- The block fields of a solve, kept from one solve to the next.  A field
//  of six components a cell is large enough that malloc hands it back to
//  the system when it is freed, so a solve that allocated its own would
//  meet every page of them afresh, a page fault each: kernel time that
//  instruction counts do not show (the 8000-cell box's 40 steps: 53 200
//  faults, 12 900 with the workspace, Newtonian's run 19 200; docs/cost.md)
class workspace
{
    PtrList<scalarField> fields_;

public:

    //- Field i, of the given size (its contents are the last solve's)
    scalarField& get(const label i, const label size);
};

//- Whether solve() does what eqn.solve(controls) would
bool handles(const fvSymmTensorMatrix& eqn, const dictionary& controls);

//- Solve eqn for its field, in place of eqn.solve(controls), in ws's fields
SolverPerformance<symmTensor> solve
(
    fvSymmTensorMatrix& eqn,
    const dictionary& controls,
    workspace& ws
);

} // End namespace fusedPBiCGStab
} // End namespace Foam

#endif
