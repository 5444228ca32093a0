/*---------------------------------------------------------------------------*\
    fusedPBiCGStab: see the header.  A "block" field holds a cell's six
    components side by side (Field<symmTensor>, read as scalars [6 cell +
    c]); every per-component scalar of the iteration (rho, alpha, omega,
    the norms) is a symmTensor of six, reduced over processors at once.
\*---------------------------------------------------------------------------*/

#include "fusedPBiCGStab.H"
#include "scalarIOField.H"
#include "bitSet.H"
#include "cyclicFvPatchField.H"

namespace Foam
{
namespace fusedPBiCGStab
{

namespace
{

constexpr direction N = pTraits<symmTensor>::nComponents;

// lduMatrix::solver's default maxIter (protected there)
constexpr label defaultMaxIter = 1000;

typedef Field<symmTensor> blockField;

inline scalar* data(blockField& f)
{
    return reinterpret_cast<scalar*>(f.begin());
}

inline const scalar* data(const blockField& f)
{
    return reinterpret_cast<const scalar*>(f.begin());
}


// Two components in one vector register (SSE2 on x86-64; GCC lowers it to
// scalars elsewhere).  Its products, sums and quotients are IEEE's, lane
// by lane, so each lane has the bits of the scalar code.  A cell's six
// components are three pairs; unaligned, since a cell is 48 bytes
typedef scalar pair
    __attribute__((vector_size(2*sizeof(scalar)), aligned(sizeof(scalar))));

constexpr direction P = N/2;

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

// A per-component coefficient (rho, alpha, ...) as P pairs
struct cmptCoeffs
{
    pair v[P];

    explicit cmptCoeffs(const symmTensor& t)
    {
        for (direction q = 0; q < P; ++q)
        {
            v[q] = pair{t[2*q], t[2*q + 1]};
        }
    }
};


// body(j, q) for each pair of each cell: j its first scalar, q its slot
template<class Body>
inline void forPairs(const label nCells, const Body& body)
{
    for (label i = 0; i < nCells; ++i)
    {
        for (direction q = 0; q < P; ++q)
        {
            body(N*i + 2*q, q);
        }
    }
}


// Per component, the sum over cells of op(a, b) in cell order (the order
// of OpenFOAM's sumProd, sumMag, sumSqr), reduced over processors
template<class Op>
symmTensor cmptSum(const blockField& a, const blockField& b, const label comm)
{
    const scalar* __restrict__ pa = data(a);
    const scalar* __restrict__ pb = data(b);
    pair s[P] = {both(0), both(0), both(0)};
    forPairs(a.size(), [&](const label j, const direction q)
    {
        s[q] += Op::apply(at(pa + j), at(pb + j));
    });
    symmTensor r;
    for (direction q = 0; q < P; ++q)
    {
        r[2*q] = s[q][0];
        r[2*q + 1] = s[q][1];
    }
    reduce(r, sumOp<symmTensor>(), UPstream::msgType(), comm);
    return r;
}

// y = a x, scalar by scalar
void product(const blockField& a, const blockField& x, blockField& y)
{
    const scalar* __restrict__ pa = data(a);
    const scalar* __restrict__ px = data(x);
    scalar* __restrict__ py = data(y);
    for (label k = 0; k < N*y.size(); ++k)
    {
        py[k] = pa[k]*px[k];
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


// The matrix of one component per slot: the shared off-diagonal, the
// diagonal with each component's boundary part, DILU's reciprocal diagonal
class blockMatrix
{
    const lduMatrix& m_;
    const label nCells_;
    const label nFaces_;
    const label* const __restrict__ l_;
    const label* const __restrict__ u_;
    const label* const __restrict__ losort_;
    const scalar* const __restrict__ lower_;
    const scalar* const __restrict__ upper_;
    const blockField& diag_;
    blockField rD_;
    const lduInterfaceFieldPtrsList& interfaces_;
    const PtrList<FieldField<Field, scalar>>& bouCoeffs_;
    const List<bool>& valid_;
    labelList coupled_;         // the cells coupled patches read or write
    mutable scalarField xc_;    // one component at those cells
    mutable scalarField yc_;

    // Where every coupled patch is a cyclic without a transform, its
    // update y_P -= coeff x_N (cyclicFvPatchField's) is done here for all
    // six components at once, the patches in their order
    struct cyclicCoupling
    {
        const labelUList& cells;
        const labelUList& nbrCells;
        blockField coeffs;
    };
    PtrList<cyclicCoupling> cyclics_;

public:

    blockMatrix
    (
        const lduMatrix& m,
        const blockField& diag,
        const lduInterfaceFieldPtrsList& interfaces,
        const PtrList<FieldField<Field, scalar>>& bouCoeffs,
        const List<bool>& valid
    )
    :
        m_(m),
        nCells_(diag.size()),
        nFaces_(m.upper().size()),
        l_(m.lduAddr().lowerAddr().begin()),
        u_(m.lduAddr().upperAddr().begin()),
        losort_(m.lduAddr().losortAddr().begin()),
        lower_(m.lower().begin()),
        upper_(m.upper().begin()),
        diag_(diag),
        rD_(diag),
        interfaces_(interfaces),
        bouCoeffs_(bouCoeffs),
        valid_(valid),
        xc_(nCells_, Zero),
        yc_(nCells_, Zero)
    {
        // DILU: rD_u -= (upper lower)/rD_l face by face, then 1/rD
        scalar* __restrict__ rD = data(rD_);
        for (label f = 0; f < nFaces_; ++f)
        {
            const pair ul = both(upper_[f]*lower_[f]);
            scalar* __restrict__ ru = rD + N*u_[f];
            const scalar* __restrict__ rl = rD + N*l_[f];
            for (direction q = 0; q < N; q += 2)
            {
                at(ru + q) = at(ru + q) - ul/at(rl + q);
            }
        }
        for (label k = 0; k < N*nCells_; ++k)
        {
            rD[k] = 1.0/rD[k];
        }

        bitSet seen(nCells_);
        DynamicList<label> cells;
        forAll(interfaces_, patchi)
        {
            if (interfaces_.set(patchi))
            {
                for (const label i : m_.lduAddr().patchAddr(patchi))
                {
                    if (seen.set(i))
                    {
                        cells.append(i);
                    }
                }
            }
        }
        coupled_.transfer(cells);

        typedef cyclicFvPatchField<symmTensor> cyclicField;
        bool allCyclic = true;
        forAll(interfaces_, patchi)
        {
            if (interfaces_.set(patchi))
            {
                const lduInterfaceField& f = interfaces_[patchi];
                allCyclic = allCyclic
                    && typeid(f) == typeid(cyclicField)
                    && !refCast<const cyclicField>(f).doTransform();
            }
        }
        if (!allCyclic)
        {
            return;
        }
        forAll(interfaces_, patchi)
        {
            if (!interfaces_.set(patchi))
            {
                continue;
            }
            const cyclicField& f = refCast<const cyclicField>(interfaces_[patchi]);
            const labelUList& cells = m_.lduAddr().patchAddr(patchi);
            blockField coeffs(cells.size(), Zero);
            for (direction c = 0; c < N; ++c)
            {
                if (valid_[c])
                {
                    coeffs.replace(c, bouCoeffs_[c][patchi]);
                }
            }
            cyclics_.append
            (
                new cyclicCoupling
                {
                    cells,
                    f.cyclicPatch().cyclicPatch().neighbPatch().faceCells(),
                    coeffs
                }
            );
        }
        coupled_.clear();
    }

    //- y = A x, coupled patches included (lduMatrix::Amul's order)
    void Amul(const blockField& x, blockField& y) const
    {
        product(diag_, x, y);
        const scalar* __restrict__ px = data(x);
        scalar* __restrict__ py = data(y);
        for (label f = 0; f < nFaces_; ++f)
        {
            const scalar* __restrict__ xl = px + N*l_[f];
            const scalar* __restrict__ xu = px + N*u_[f];
            scalar* __restrict__ yl = py + N*l_[f];
            scalar* __restrict__ yu = py + N*u_[f];
            const pair lo = both(lower_[f]);
            const pair up = both(upper_[f]);
            for (direction q = 0; q < N; q += 2)
            {
                at(yu + q) = at(yu + q) + lo*at(xl + q);
            }
            for (direction q = 0; q < N; q += 2)
            {
                at(yl + q) = at(yl + q) + up*at(xu + q);
            }
        }
        for (const cyclicCoupling& cc : cyclics_)
        {
            const scalar* __restrict__ pc = data(cc.coeffs);
            forAll(cc.cells, i)
            {
                scalar* __restrict__ yP = py + N*cc.cells[i];
                const scalar* __restrict__ xN = px + N*cc.nbrCells[i];
                const scalar* __restrict__ ci = pc + N*i;
                for (direction q = 0; q < N; q += 2)
                {
                    at(yP + q) = at(yP + q) - at(ci + q)*at(xN + q);
                }
            }
        }
        if (coupled_.empty())
        {
            return;
        }
        for (direction c = 0; c < N; ++c)
        {
            if (!valid_[c])
            {
                continue;
            }
            for (const label i : coupled_)
            {
                xc_[i] = px[N*i + c];
                yc_[i] = py[N*i + c];
            }
            m_.initMatrixInterfaces
            (
                true, bouCoeffs_[c], interfaces_, xc_, yc_, c
            );
            m_.updateMatrixInterfaces
            (
                true, bouCoeffs_[c], interfaces_, xc_, yc_, c
            );
            for (const label i : coupled_)
            {
                py[N*i + c] = yc_[i];
            }
        }
    }

    //- w = M^-1 r, DILU: forward sweep in losort order, then backward
    void precondition(const blockField& r, blockField& w) const
    {
        product(rD_, r, w);
        scalar* __restrict__ pw = data(w);
        const scalar* __restrict__ rD = data(rD_);
        for (label face = 0; face < nFaces_; ++face)
        {
            const label f = losort_[face];
            const pair lo = both(lower_[f]);
            const scalar* __restrict__ wl = pw + N*l_[f];
            scalar* __restrict__ wu = pw + N*u_[f];
            const scalar* __restrict__ du = rD + N*u_[f];
            for (direction q = 0; q < N; q += 2)
            {
                at(wu + q) = at(wu + q) - at(du + q)*lo*at(wl + q);
            }
        }
        for (label f = nFaces_ - 1; f >= 0; --f)
        {
            const pair up = both(upper_[f]);
            scalar* __restrict__ wl = pw + N*l_[f];
            const scalar* __restrict__ wu = pw + N*u_[f];
            const scalar* __restrict__ dl = rD + N*l_[f];
            for (direction q = 0; q < N; q += 2)
            {
                at(wl + q) = at(wl + q) - at(dl + q)*up*at(wu + q);
            }
        }
    }

    //- Row sums, coupled coefficients included (lduMatrix::sumA)
    void sumA(blockField& s) const
    {
        s = diag_;
        scalar* __restrict__ ps = data(s);
        for (label f = 0; f < nFaces_; ++f)
        {
            scalar* __restrict__ su = ps + N*u_[f];
            scalar* __restrict__ sl = ps + N*l_[f];
            const pair lo = both(lower_[f]);
            const pair up = both(upper_[f]);
            for (direction q = 0; q < N; q += 2)
            {
                at(su + q) = at(su + q) + lo;
            }
            for (direction q = 0; q < N; q += 2)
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
            for (direction c = 0; c < N; ++c)
            {
                if (valid_[c])
                {
                    const scalarField& pc = bouCoeffs_[c][patchi];
                    forAll(pa, i)
                    {
                        ps[N*pa[i] + c] -= pc[i];
                    }
                }
            }
        }
    }
};


// lduMatrix::setResidualField for one component, if a function object
// asked for the field (its component is copied out only then)
void setResidual
(
    const fvSymmTensorMatrix& eqn,
    const blockField& r,
    const direction c,
    const word& name,
    const bool initial
)
{
    const word lookup((initial ? "initialResidual:" : "residual:") + name);
    if (eqn.psi().mesh().thisDb().foundObject<scalarIOField>(lookup))
    {
        eqn.setResidualField(r.component(c)(), name, initial);
    }
}

} // End anonymous namespace


bool handles(const fvSymmTensorMatrix& eqn, const dictionary& controls)
{
    label maxIter = -1;
    controls.readIfPresent("maxIter", maxIter);
    return
        !eqn.diagonal()
     && maxIter != 0
     && controls.lookupOrDefault<word>("type", "segregated") == "segregated"
     && controls.get<word>("solver") == "PBiCGStab"
     && controls.found("preconditioner")
     && lduMatrix::preconditioner::getName(controls) == "DILU";
}


SolverPerformance<symmTensor> solve
(
    fvSymmTensorMatrix& eqn,
    const dictionary& controls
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

    // As fvMatrix::solveSegregated: the boundary source of every patch,
    // then per component the diagonal's boundary part and the source less
    // the explicit part of the coupled patches
    blockField source(eqn.source());
    forAll(psi.boundaryField(), patchi)
    {
        const fvPatchSymmTensorField& ptf = psi.boundaryField()[patchi];
        const Field<symmTensor>& pbc = eqn.boundaryCoeffs()[patchi];
        const labelUList& addr = eqn.lduAddr().patchAddr(patchi);
        if (!ptf.coupled())
        {
            forAll(addr, i)
            {
                source[addr[i]] += pbc[i];
            }
        }
        else
        {
            const tmp<Field<symmTensor>> tpnf = ptf.patchNeighbourField();
            const Field<symmTensor>& pnf = tpnf();
            forAll(addr, i)
            {
                source[addr[i]] += cmptMultiply(pbc[i], pnf[i]);
            }
        }
    }

    const symmTensor::labelType validCmpts =
        mesh.validComponents<symmTensor>();
    const lduInterfaceFieldPtrsList interfaces =
        psi.boundaryField().scalarInterfaces();
    List<bool> valid(N);
    List<bool> active(N, false);
    PtrList<FieldField<Field, scalar>> bouCoeffs(N);
    List<solverPerformance> perf(N);
    blockField diag(n);
    for (direction c = 0; c < N; ++c)
    {
        valid[c] = validCmpts[c] != -1;
        perf[c] = solverPerformance
        (
            "fusedDILUPBiCGStab",
            psi.name() + pTraits<symmTensor>::componentNames[c]
        );
        bouCoeffs.set
        (
            c, new FieldField<Field, scalar>(eqn.boundaryCoeffs().component(c))
        );
        scalarField d(eqn.diag());
        if (valid[c])
        {
            forAll(eqn.internalCoeffs(), patchi)
            {
                const labelUList& addr = eqn.lduAddr().patchAddr(patchi);
                const Field<symmTensor>& ic = eqn.internalCoeffs()[patchi];
                forAll(addr, i)
                {
                    d[addr[i]] += ic[i].component(c);
                }
            }
            scalarField sc(source.component(c));
            const scalarField xc(psi.primitiveField().component(c));
            eqn.initMatrixInterfaces(true, bouCoeffs[c], interfaces, xc, sc, c);
            eqn.updateMatrixInterfaces
            (
                true, bouCoeffs[c], interfaces, xc, sc, c
            );
            source.replace(c, sc);
        }
        diag.replace(c, d);
    }

    const blockMatrix A(eqn, diag, interfaces, bouCoeffs, valid);

    // Solved in place; a component's solution is kept once it converges,
    // since the others' iterations then update it with zero coefficients
    blockField& x = psi.primitiveFieldRef();
    blockField xDone(x);
    const auto finish = [&](const direction c)
    {
        active[c] = false;
        xDone.replace(c, x.component(c));
    };

    blockField yA(n);
    A.Amul(x, yA);
    blockField rA(source - yA);
    for (direction c = 0; c < N; ++c)
    {
        if (valid[c])
        {
            setResidual(eqn, rA, c, perf[c].fieldName(), true);
        }
    }

    // lduMatrix::solver::normFactor: sum |A x - A xRef| + |b - A xRef|
    symmTensor normFactor;
    {
        blockField AxRef(n);
        A.sumA(AxRef);
        symmTensor xSum = sum(x);
        label nTotal = n;
        sumReduce(xSum, nTotal, UPstream::msgType(), comm);
        AxRef = cmptMultiply(AxRef, xSum/nTotal);
        const blockField terms(cmptMag(yA - AxRef) + cmptMag(source - AxRef));
        normFactor = sum(terms);
        reduce(normFactor, sumOp<symmTensor>(), UPstream::msgType(), comm);
        normFactor += symmTensor::one*solverPerformance::small_;
    }

    const symmTensor r0 = cmptSum<magOp>(rA, rA, comm);
    bool any = false;
    for (direction c = 0; c < N; ++c)
    {
        perf[c].initialResidual() = r0[c]/normFactor[c];
        perf[c].finalResidual() = perf[c].initialResidual();
        active[c] =
            valid[c]
         && (minIter > 0 || !perf[c].checkConvergence(tolerance, relTol));
        any = any || active[c];
    }

    if (any)
    {
        blockField pA(n, Zero);
        blockField AyA(n, Zero);
        blockField sA(n);
        blockField zA(n);
        blockField tA(n);
        const blockField rA0(rA);
        symmTensor rA0rA(Zero);
        symmTensor alpha(Zero);
        symmTensor omega(Zero);
        label iter = 0;

        const auto anyActive = [&active]()
        {
            for (const bool a : active) { if (a) return true; }
            return false;
        };

        do
        {
            const symmTensor rA0rAold = rA0rA;
            rA0rA = cmptSum<prodOp>(rA0, rA, comm);
            for (direction c = 0; c < N; ++c)
            {
                if (active[c] && perf[c].checkSingularity(mag(rA0rA[c])))
                {
                    finish(c);
                    setResidual(eqn, rA, c, perf[c].fieldName(), false);
                }
            }

            if (iter == 0)
            {
                pA = rA;
            }
            else
            {
                symmTensor beta(Zero);
                symmTensor om(Zero);
                for (direction c = 0; c < N; ++c)
                {
                    if (!active[c]) continue;
                    if (perf[c].checkSingularity(mag(omega[c])))
                    {
                        finish(c);
                        setResidual(eqn, rA, c, perf[c].fieldName(), false);
                        continue;
                    }
                    beta[c] = (rA0rA[c]/rA0rAold[c])*(alpha[c]/omega[c]);
                    om[c] = omega[c];
                }
                // pA = rA + beta (pA - omega AyA)
                const cmptCoeffs k(beta);
                const cmptCoeffs m(om);
                scalar* __restrict__ pp = data(pA);
                const scalar* __restrict__ pr = data(rA);
                const scalar* __restrict__ pv = data(AyA);
                forPairs(n, [&](const label j, const direction q)
                {
                    at(pp + j) =
                        at(pr + j) + k.v[q]*(at(pp + j) - m.v[q]*at(pv + j));
                });
            }
            if (!anyActive()) break;

            A.precondition(pA, yA);
            A.Amul(yA, AyA);
            const symmTensor rA0AyA = cmptSum<prodOp>(rA0, AyA, comm);
            alpha = Zero;
            for (direction c = 0; c < N; ++c)
            {
                if (active[c]) alpha[c] = rA0rA[c]/rA0AyA[c];
            }
            {
                // sA = rA - alpha AyA
                const cmptCoeffs a(alpha);
                scalar* __restrict__ ps = data(sA);
                const scalar* __restrict__ pr = data(rA);
                const scalar* __restrict__ pv = data(AyA);
                forPairs(n, [&](const label j, const direction q)
                {
                    at(ps + j) = at(pr + j) - a.v[q]*at(pv + j);
                });
            }

            // converged on sA: x += alpha y, and this component is done
            const symmTensor sNorm = cmptSum<magOp>(sA, sA, comm);
            for (direction c = 0; c < N; ++c)
            {
                if (!active[c]) continue;
                perf[c].finalResidual() = sNorm[c]/normFactor[c];
                if
                (
                    iter >= minIter
                 && perf[c].checkConvergence(tolerance, relTol)
                )
                {
                    scalar* __restrict__ px = data(x);
                    const scalar* __restrict__ py = data(yA);
                    for (label i = 0; i < n; ++i)
                    {
                        px[N*i + c] += alpha[c]*py[N*i + c];
                    }
                    perf[c].nIterations() = iter + 1;
                    finish(c);
                    alpha[c] = 0;
                }
            }
            if (!anyActive()) break;

            A.precondition(sA, zA);
            A.Amul(zA, tA);
            const symmTensor tAtA = cmptSum<prodOp>(tA, tA, comm);
            const symmTensor tAsA = cmptSum<prodOp>(tA, sA, comm);
            omega = Zero;
            for (direction c = 0; c < N; ++c)
            {
                if (active[c]) omega[c] = tAsA[c]/tAtA[c];
            }
            {
                scalar* __restrict__ px = data(x);
                scalar* __restrict__ pr = data(rA);
                const scalar* __restrict__ py = data(yA);
                const scalar* __restrict__ pz = data(zA);
                const scalar* __restrict__ ps = data(sA);
                const scalar* __restrict__ pt = data(tA);
                const cmptCoeffs a(alpha);
                const cmptCoeffs o(omega);
                forPairs(n, [&](const label j, const direction q)
                {
                    at(px + j) =
                        at(px + j) + (a.v[q]*at(py + j) + o.v[q]*at(pz + j));
                    at(pr + j) = at(ps + j) - o.v[q]*at(pt + j);
                });
            }
            const symmTensor rNorm = cmptSum<magOp>(rA, rA, comm);

            ++iter;
            for (direction c = 0; c < N; ++c)
            {
                if (!active[c]) continue;
                perf[c].finalResidual() = rNorm[c]/normFactor[c];
                perf[c].nIterations() = iter;
                const bool more =
                    (
                        iter < maxIter
                     && !perf[c].checkConvergence(tolerance, relTol)
                    )
                 || iter < minIter;
                if (!more)
                {
                    finish(c);
                    setResidual(eqn, rA, c, perf[c].fieldName(), false);
                }
            }
        } while (anyActive());
    }
    else
    {
        for (direction c = 0; c < N; ++c)
        {
            if (valid[c])
            {
                setResidual(eqn, rA, c, perf[c].fieldName(), false);
            }
        }
    }

    x = xDone;
    psi.correctBoundaryConditions();

    SolverPerformance<symmTensor> perfVec
    (
        "fvMatrix<Type>::solveSegregated", psi.name()
    );
    for (direction c = 0; c < N; ++c)
    {
        if (!valid[c]) continue;
        if (SolverPerformance<symmTensor>::debug)
        {
            perf[c].print(Info.masterStream(comm));
        }
        perfVec.replace(c, perf[c]);
        perfVec.solverName() = perf[c].solverName();
    }
    mesh.setSolverPerformance(psi.name(), perfVec);
    return perfVec;
}

} // End namespace fusedPBiCGStab
} // End namespace Foam
