/*---------------------------------------------------------------------------*\
    fusedPBiCGStab: see the header.  The set-up is fvMatrix::solveSegregated's
    (the boundary source, each component's diagonal and explicit coupled
    part), the iteration PBiCGStab's with each slot's scalars of its own;
    a slot whose component has converged keeps its solution while the
    others go on with its coefficients zero.
\*---------------------------------------------------------------------------*/

#include "fusedPBiCGStab.H"
#include "blockMatrix.H"
#include "scalarIOField.H"

namespace Foam
{
namespace fusedPBiCGStab
{

namespace
{

// lduMatrix::solver's default maxIter (protected there)
constexpr label defaultMaxIter = 1000;

// lduMatrix::setResidualField for one slot, if a function object asked
// for the field (the slot is copied out only then)
void setResidual
(
    const fvSymmTensorMatrix& eqn,
    const blockField& r,
    const direction W,
    const direction j,
    const word& name,
    const bool initial
)
{
    const word lookup((initial ? "initialResidual:" : "residual:") + name);
    if (eqn.psi().mesh().thisDb().foundObject<scalarIOField>(lookup))
    {
        scalarField rj(r.size()/W);
        forAll(rj, i)
        {
            rj[i] = r[W*i + j];
        }
        eqn.setResidualField(rj, name, initial);
    }
}


// The source of fvMatrix::solveSegregated: every patch's boundary source
// (coupled ones from their neighbour values); and the diagonal with each
// component's boundary part.  As blocks (the explicit part of the coupled
// patches then follows from blockMatrix::coupledSource)
template<direction W>
void assemble
(
    const fvSymmTensorMatrix& eqn,
    const blockLayout& layout,
    blockField& b,
    blockField& d
)
{
    // (the additions of addBoundarySource, component by component, on
    // the blocks)
    const volSymmTensorField& psi = eqn.psi();
    layout.gather<W>(eqn.source(), b);
    forAll(psi.boundaryField(), patchi)
    {
        const fvPatchSymmTensorField& ptf = psi.boundaryField()[patchi];
        const Field<symmTensor>& pbc = eqn.boundaryCoeffs()[patchi];
        const labelUList& addr = eqn.lduAddr().patchAddr(patchi);
        const tmp<Field<symmTensor>> tpnf
        (
            ptf.coupled() ? ptf.patchNeighbourField() : tmp<Field<symmTensor>>()
        );
        forAll(addr, i)
        {
            const symmTensor s
            (
                ptf.coupled()
              ? symmTensor(cmptMultiply(pbc[i], tpnf()[i])) : pbc[i]
            );
            for (direction j = 0; j < W; ++j)
            {
                b[W*addr[i] + j] += s[layout.cmpt[j]];
            }
        }
    }
    const scalarField& diag = eqn.diag();
    forAll(diag, i)
    {
        for (direction j = 0; j < W; ++j)
        {
            d[W*i + j] = diag[i];
        }
    }
    forAll(eqn.internalCoeffs(), patchi)
    {
        const labelUList& addr = eqn.lduAddr().patchAddr(patchi);
        const Field<symmTensor>& ic = eqn.internalCoeffs()[patchi];
        for (direction j = 0; j < W; ++j)
        {
            const direction c = layout.cmpt[j];
            forAll(addr, i)
            {
                d[W*addr[i] + j] += ic[i].component(c);
            }
        }
    }
}


// lduMatrix::solver::normFactor per slot: sum |A x - A xRef| + |b - A xRef|
// + small, xRef the slot's average of x
template<direction W>
slots normFactor
(
    const blockMatrix<W>& A,
    const blockField& x,
    const blockField& Ax,
    const blockField& b,
    const label comm,
    blockField& sumA
)
{
    const label n = x.size()/W;
    slots xSum(Zero);
    for (label i = 0; i < n; ++i)
    {
        for (direction j = 0; j < W; ++j)
        {
            xSum[j] += x[W*i + j];
        }
    }
    label nTotal = n;
    sumReduce(xSum, nTotal, UPstream::msgType(), comm);
    const slots xRef(xSum/nTotal);

    // A xRef, the terms and their sums in one pass (the products, the
    // differences and the sums in cell order: normFactor's bits)
    A.sumA(sumA);
    const slotPairs ref(xRef);
    const scalar* __restrict__ ps = sumA.cdata();
    const scalar* __restrict__ pAx = Ax.cdata();
    const scalar* __restrict__ pb = b.cdata();
    const auto magPair = [](const pair a) { return pair{mag(a[0]), mag(a[1])}; };
    pair sum[3] = {both(0), both(0), both(0)};
    forPairs<W>(n, [&](const label i, const direction q)
    {
        const pair AxRef = at(ps + i)*ref.v[q];
        sum[q] += magPair(at(pAx + i) - AxRef) + magPair(at(pb + i) - AxRef);
    });
    slots r(Zero);
    for (direction q = 0; q < W/2; ++q)
    {
        r[2*q] = sum[q][0];
        r[2*q + 1] = sum[q][1];
    }
    reduce(r, sumOp<slots>(), UPstream::msgType(), comm);
    return r + slots::one*solverPerformance::small_;
}

} // End anonymous namespace


bool handles(const fvSymmTensorMatrix& eqn, const dictionary& controls)
{
    // the components OpenFOAM solves: six, or four on a 2D or 1D mesh
    const direction W =
        blockLayout(eqn.psi().mesh().validComponents<symmTensor>()).W;
    label maxIter = -1;
    controls.readIfPresent("maxIter", maxIter);
    return
        !eqn.diagonal()
     && maxIter != 0
     && controls.lookupOrDefault<word>("type", "segregated") == "segregated"
     && controls.get<word>("solver") == "PBiCGStab"
     && controls.found("preconditioner")
     && lduMatrix::preconditioner::getName(controls) == "DILU"
     && (W == 4 || W == 6);
}


namespace
{

// The solve for W slots per cell
template<direction W>
SolverPerformance<symmTensor> solveBlock
(
    fvSymmTensorMatrix& eqn,
    const dictionary& controls,
    const blockLayout& layout,
    workspace& ws
)
{
    volSymmTensorField& psi = const_cast<volSymmTensorField&>(eqn.psi());
    const fvMesh& mesh = psi.mesh();
    const label comm = mesh.comm();
    const label n = psi.size();

    // lduMatrix::solver's controls, read as it reads them
    const label maxIter =
        controls.lookupOrDefault<label>("maxIter", defaultMaxIter);
    const label minIter = controls.lookupOrDefault<label>("minIter", 0);
    const scalar tolerance =
        controls.lookupOrDefault<scalar>("tolerance", 1e-6);
    const scalar relTol = controls.lookupOrDefault<scalar>("relTol", 0);

    const lduInterfaceFieldPtrsList interfaces =
        psi.boundaryField().scalarInterfaces();
    PtrList<FieldField<Field, scalar>> bouCoeffs(6);
    forAll(bouCoeffs, c)
    {
        bouCoeffs.set
        (
            c, new FieldField<Field, scalar>(eqn.boundaryCoeffs().component(c))
        );
    }
    // the block fields, ws's (written before they are read)
    label nFields = 0;
    const auto field = [&]() -> blockField& { return ws.get(nFields++, W*n); };
    blockField& b = field();
    blockField& d = field();
    assemble<W>(eqn, layout, b, d);
    const blockMatrix<W> A(eqn, layout, d, interfaces, bouCoeffs, field());

    List<solverPerformance> perf(W);
    List<bool> active(W, false);
    for (direction j = 0; j < W; ++j)
    {
        perf[j] = solverPerformance
        (
            "fusedDILUPBiCGStab",
            psi.name() + pTraits<symmTensor>::componentNames[layout.cmpt[j]]
        );
    }

    blockField& x = field();
    layout.gather<W>(psi.primitiveField(), x);
    A.coupledSource(x, b);
    blockField& xDone = field();    // a slot's solution, kept once it converges
    xDone = x;
    const auto finish = [&](const direction j)
    {
        active[j] = false;
        for (label i = 0; i < n; ++i)
        {
            xDone[W*i + j] = x[W*i + j];
        }
    };
    const auto anyActive = [&active]()
    {
        for (const bool a : active) { if (a) return true; }
        return false;
    };

    blockField& yA = field();
    A.Amul(x, yA);
    blockField& rA = field();
    for (label k = 0; k < W*n; ++k)
    {
        rA[k] = b[k] - yA[k];
    }
    for (direction j = 0; j < W; ++j)
    {
        setResidual(eqn, rA, W, j, perf[j].fieldName(), true);
    }
    const slots norm(normFactor(A, x, yA, b, comm, field()));
    const slots r0(slotSum<W, magOp>(rA, rA, comm));
    for (direction j = 0; j < W; ++j)
    {
        perf[j].initialResidual() = r0[j]/norm[j];
        perf[j].finalResidual() = perf[j].initialResidual();
        active[j] =
            minIter > 0 || !perf[j].checkConvergence(tolerance, relTol);
    }

    if (anyActive())
    {
        // (each written before it is read: pA = rA first, AyA by Amul)
        blockField& pA = field();
        blockField& AyA = field();
        blockField& sA = field();
        blockField& zA = field();
        blockField& tA = field();
        blockField& rA0 = field();
        rA0 = rA;
        slots rA0rA(Zero);
        slots alpha(Zero);
        slots omega(Zero);
        label iter = 0;

        do
        {
            const slots rA0rAold = rA0rA;
            rA0rA = slotSum<W, prodOp>(rA0, rA, comm);
            for (direction j = 0; j < W; ++j)
            {
                if (active[j] && perf[j].checkSingularity(mag(rA0rA[j])))
                {
                    finish(j);
                    setResidual(eqn, rA, W, j, perf[j].fieldName(), false);
                }
            }

            if (iter == 0)
            {
                pA = rA;
            }
            else
            {
                // pA = rA + beta (pA - omega AyA)
                slots beta(Zero);
                slots om(Zero);
                for (direction j = 0; j < W; ++j)
                {
                    if (!active[j]) continue;
                    if (perf[j].checkSingularity(mag(omega[j])))
                    {
                        finish(j);
                        setResidual(eqn, rA, W, j, perf[j].fieldName(), false);
                        continue;
                    }
                    beta[j] = (rA0rA[j]/rA0rAold[j])*(alpha[j]/omega[j]);
                    om[j] = omega[j];
                }
                const slotPairs k(beta);
                const slotPairs m(om);
                scalar* __restrict__ pp = pA.data();
                const scalar* __restrict__ pr = rA.cdata();
                const scalar* __restrict__ pv = AyA.cdata();
                forPairs<W>(n, [&](const label i, const direction q)
                {
                    at(pp + i) =
                        at(pr + i) + k.v[q]*(at(pp + i) - m.v[q]*at(pv + i));
                });
            }
            if (!anyActive()) break;

            A.precondition(pA, yA);
            A.Amul(yA, AyA);
            const slots rA0AyA = slotSum<W, prodOp>(rA0, AyA, comm);
            alpha = Zero;
            for (direction j = 0; j < W; ++j)
            {
                if (active[j]) alpha[j] = rA0rA[j]/rA0AyA[j];
            }
            {
                // sA = rA - alpha AyA
                const slotPairs a(alpha);
                scalar* __restrict__ ps = sA.data();
                const scalar* __restrict__ pr = rA.cdata();
                const scalar* __restrict__ pv = AyA.cdata();
                forPairs<W>(n, [&](const label i, const direction q)
                {
                    at(ps + i) = at(pr + i) - a.v[q]*at(pv + i);
                });
            }

            // converged on sA: x += alpha yA, and this slot is done
            const slots sNorm = slotSum<W, magOp>(sA, sA, comm);
            for (direction j = 0; j < W; ++j)
            {
                if (!active[j]) continue;
                perf[j].finalResidual() = sNorm[j]/norm[j];
                if
                (
                    iter >= minIter
                 && perf[j].checkConvergence(tolerance, relTol)
                )
                {
                    for (label i = 0; i < n; ++i)
                    {
                        x[W*i + j] += alpha[j]*yA[W*i + j];
                    }
                    perf[j].nIterations() = iter + 1;
                    finish(j);
                    alpha[j] = 0;
                }
            }
            if (!anyActive()) break;

            A.precondition(sA, zA);
            A.Amul(zA, tA);
            const slots tAtA = slotSum<W, prodOp>(tA, tA, comm);
            const slots tAsA = slotSum<W, prodOp>(tA, sA, comm);
            omega = Zero;
            for (direction j = 0; j < W; ++j)
            {
                if (active[j]) omega[j] = tAsA[j]/tAtA[j];
            }
            {
                // x += alpha yA + omega zA, rA = sA - omega tA
                const slotPairs a(alpha);
                const slotPairs o(omega);
                scalar* __restrict__ px = x.data();
                scalar* __restrict__ pr = rA.data();
                const scalar* __restrict__ py = yA.cdata();
                const scalar* __restrict__ pz = zA.cdata();
                const scalar* __restrict__ ps = sA.cdata();
                const scalar* __restrict__ pt = tA.cdata();
                forPairs<W>(n, [&](const label i, const direction q)
                {
                    at(px + i) =
                        at(px + i) + (a.v[q]*at(py + i) + o.v[q]*at(pz + i));
                    at(pr + i) = at(ps + i) - o.v[q]*at(pt + i);
                });
            }
            const slots rNorm = slotSum<W, magOp>(rA, rA, comm);

            ++iter;
            for (direction j = 0; j < W; ++j)
            {
                if (!active[j]) continue;
                perf[j].finalResidual() = rNorm[j]/norm[j];
                perf[j].nIterations() = iter;
                const bool more =
                    (
                        iter < maxIter
                     && !perf[j].checkConvergence(tolerance, relTol)
                    )
                 || iter < minIter;
                if (!more)
                {
                    finish(j);
                    setResidual(eqn, rA, W, j, perf[j].fieldName(), false);
                }
            }
        } while (anyActive());
    }
    else
    {
        for (direction j = 0; j < W; ++j)
        {
            setResidual(eqn, rA, W, j, perf[j].fieldName(), false);
        }
    }

    layout.scatter<W>(xDone, psi.primitiveFieldRef());
    psi.correctBoundaryConditions();

    SolverPerformance<symmTensor> perfVec
    (
        "fvMatrix<Type>::solveSegregated", psi.name()
    );
    for (direction j = 0; j < W; ++j)
    {
        if (SolverPerformance<symmTensor>::debug)
        {
            perf[j].print(Info.masterStream(comm));
        }
        perfVec.replace(layout.cmpt[j], perf[j]);
        perfVec.solverName() = perf[j].solverName();
    }
    mesh.setSolverPerformance(psi.name(), perfVec);
    return perfVec;
}

} // End anonymous namespace


scalarField& workspace::get(const label i, const label size)
{
    if (fields_.size() <= i)
    {
        fields_.resize(i + 1);
    }
    if (!fields_.set(i))
    {
        fields_.set(i, new scalarField(size));
    }
    fields_[i].setSize(size);
    return fields_[i];
}


SolverPerformance<symmTensor> solve
(
    fvSymmTensorMatrix& eqn,
    const dictionary& controls,
    workspace& ws
)
{
    const blockLayout layout(eqn.psi().mesh().validComponents<symmTensor>());
    return layout.W == 6
        ? solveBlock<6>(eqn, controls, layout, ws)
        : solveBlock<4>(eqn, controls, layout, ws);
}

} // End namespace fusedPBiCGStab
} // End namespace Foam
