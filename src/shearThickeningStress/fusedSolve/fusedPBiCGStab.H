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

namespace Foam
{
namespace fusedPBiCGStab
{

//- Whether solve() does what eqn.solve(controls) would
bool handles(const fvSymmTensorMatrix& eqn, const dictionary& controls);

//- Solve eqn for its field, in place of eqn.solve(controls)
SolverPerformance<symmTensor> solve
(
    fvSymmTensorMatrix& eqn,
    const dictionary& controls
);

} // End namespace fusedPBiCGStab
} // End namespace Foam

#endif
