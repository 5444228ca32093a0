/*---------------------------------------------------------------------------*\
    shearThickeningLocal: the microstructure equation dA/dt = M(L) A + s(L)
    for frozen L: its matrices, the exact and backward-Euler updates over a
    step and the steady state (python/shearthickening/microstructure.py)
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"
#include "denseI.H"
#include "error.H"

namespace Foam
{
namespace shearThickeningLocal
{

namespace
{

// Linear part of the right-hand side, applied to A
inline symmTensor linearRate
(
    const symmTensor& A,
    const tensor& L,
    const symmTensor& E,
    const symmTensor& Ee,
    const scalar beta
)
{
    return twoSymm(L & A) - 2.0*closureContract(E, A)
      - beta*closureContract(Ee, A);
}

inline symmTensor sourceRate(const symmTensor& Ec, const parameters& p)
{
    return (-p.beta*p.phi/15.0)*(2.0*Ec + tr(Ec)*symmTensor::I);
}

// A sum of terms some of which are absent (known at compile time once the
// loops are unrolled), added in order
struct termSum
{
    scalar v = 0;
    bool any = false;
    void add(const bool present, const scalar x)
    {
        if (present)
        {
            v = any ? v + x : x;
            any = true;
        }
    }
    scalar value() const { return v; }
};

} // End anonymous namespace


void microstructureSystem
(
    const tensor& L,
    const parameters& p,
    Mat6& M,
    Vec6& s
)
{
    symmTensor Ec, Ee;
    splitE(symm(L), p, Ec, Ee);
    microstructureSystem(L, Ec, Ee, p, M, s);
}


void microstructureSystem
(
    const tensor& L,
    const symmTensor& Ec,
    const symmTensor& Ee,
    const parameters& p,
    Mat6& M,
    Vec6& s
)
{
    const symmTensor E(symm(L));

    // Column j is linearRate of the unit symmTensor e_j, written out: with
    // B = 2E + beta Ee the two closure terms are one, -B:Q(A), and for
    // A = e_j (components (pj, qj), weight w = 1/2 on the diagonal)
    //   (L.A + A.L^T)_ab = w (L_ap d_bq + L_aq d_bp + d_ap L_bq + d_aq L_bp)
    //   (B.A + A.B)_ab   likewise with B,  A:B = 2w B_pq,  trA = d_pq
    // (the generic contraction on e_j cost 4 times the products)
    const symmTensor Bs(2*E + p.beta*Ee);
    const scalar Lf[3][3] =
    {
        {L.xx(), L.xy(), L.xz()},
        {L.yx(), L.yy(), L.yz()},
        {L.zx(), L.zy(), L.zz()}
    };
    const scalar Bf[3][3] =
    {
        {Bs.xx(), Bs.xy(), Bs.xz()},
        {Bs.xy(), Bs.yy(), Bs.yz()},
        {Bs.xz(), Bs.yz(), Bs.zz()}
    };
    const scalar trB = tr(Bs);
    // constant index tables and fully unrolled loops: the compiler folds
    // the index tests, and the terms a zero Kronecker delta removes are
    // not formed at all (x*0 and x + 0 are not foldable in IEEE
    // arithmetic; leaving them out changes at most the sign of a zero)
    static constexpr label row[6] = {0, 0, 0, 1, 1, 2};
    static constexpr label col[6] = {0, 1, 2, 1, 2, 2};
    #pragma GCC unroll 6
    for (label j = 0; j < 6; ++j)
    {
        const label pj = row[j], qj = col[j];
        const bool diagJ = (pj == qj);
        const scalar w = diagJ ? 0.5 : 1;
        const scalar AB = 2*w*Bf[pj][qj];
        #pragma GCC unroll 6
        for (label i = 0; i < 6; ++i)
        {
            const label a = row[i], b = col[i];
            const bool dab = (a == b);
            const bool dbq = (b == qj), dbp = (b == pj);
            const bool dap = (a == pj), daq = (a == qj);
            // w (X_a,pj d_bq + X_a,qj d_bp + d_ap X_b,qj + d_aq X_b,pj)
            auto pairs = [&](const scalar X[3][3])
            {
                termSum t;
                t.add(dbq, X[a][pj]);
                t.add(dbp, X[a][qj]);
                t.add(dap, X[b][qj]);
                t.add(daq, X[b][pj]);
                return w*t.value();
            };
            const scalar LA = pairs(Lf);
            const scalar BA = pairs(Bf);
            const scalar Aab = w*((dap && dbq ? 1 : 0) + (daq && dbp ? 1 : 0));
            // -(trA/35)(trB d_ab + 2 B_ab) + (trB A_ab + 2 B.A + A:B d_ab)/7
            termSum t2;
            t2.add(Aab != 0, trB*Aab);
            t2.add(true, 2*BA);
            t2.add(dab, AB);
            scalar BQ = (1.0/7.0)*t2.value();
            if (diagJ)
            {
                BQ = -(1.0/35.0)*(dab ? trB + 2*Bf[a][b] : 2*Bf[a][b]) + BQ;
            }
            M[i][j] = LA - BQ;
        }
    }
    const symmTensor src(sourceRate(Ec, p));
    for (direction i = 0; i < 6; ++i)
    {
        s[i] = src.component(i);
    }
}


symmTensor microstructureRate
(
    const symmTensor& A,
    const tensor& L,
    const parameters& p
)
{
    const symmTensor E(symm(L));
    symmTensor Ec, Ee;
    splitE(E, p, Ec, Ee);
    return linearRate(A, L, E, Ee, p.beta) + sourceRate(Ec, p);
}


namespace
{

// 1-norm of [[X, x], [0, 0]] (largest column sum): it sets the degree
scalar augmentedNorm(const Mat6& X, const Vec6& x)
{
    constexpr label n = 6;
    scalar nrm = 0;
    for (label j = 0; j < n; ++j)
    {
        scalar c = 0;
        for (label i = 0; i < n; ++i) c += mag(X[i][j]);
        nrm = max(nrm, c);
    }
    scalar c = 0;
    for (label i = 0; i < n; ++i) c += mag(x[i]);
    return max(nrm, c);
}


// exp([[X, x], [0, 0]]) = [[R, r], [0, 1]] for a 6x6 X: the 7x7 algorithm
// of expm() (same norm, degree, Horner and squaring, same summation order)
// on the blocks, skipping the zero last row; results are identical to
// expm(.., 7) bit for bit at about 60% of its products
void expmAugmented6(const Mat6& X, const Vec6& x, Mat6& R, Vec6& r)
{
    constexpr label n = 6;
    const scalar nrm = augmentedNorm(X, x);
    label sq, degree;
    scalar scale;
    scalingAndDegree(nrm, sq, scale, degree);

    scalar Y[n][n], y[n];
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j) Y[i][j] = X[i][j]*scale;
        y[i] = x[i]*scale;
    }

    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j) R[i][j] = (i == j ? 1 : 0);
        r[i] = 0;
    }
    scalar T[n][n], t[n];
    for (label deg = degree; deg >= 1; --deg)
    {
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j)
            {
                scalar sum = 0;
                for (label k = 0; k < n; ++k) sum += Y[i][k]*R[k][j];
                T[i][j] = sum/deg + (i == j ? 1 : 0);
            }
            scalar sum = 0;
            for (label k = 0; k < n; ++k) sum += Y[i][k]*r[k];
            sum += y[i];
            t[i] = sum/deg;
        }
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j) R[i][j] = T[i][j];
            r[i] = t[i];
        }
    }

    for (label q = 0; q < sq; ++q)
    {
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j)
            {
                scalar sum = 0;
                for (label k = 0; k < n; ++k) sum += R[i][k]*R[k][j];
                T[i][j] = sum;
            }
            scalar sum = 0;
            for (label k = 0; k < n; ++k) sum += R[i][k]*r[k];
            sum += r[i];
            t[i] = sum;
        }
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j) R[i][j] = T[i][j];
            r[i] = t[i];
        }
    }
}


} // End anonymous namespace


// exp([[X, x], [0, 0]]) [a0; 1]: the new state without forming the
// exponential where that is cheaper (norm <= maxVectorNorm, denseI.H):
// m steps of the Taylor series of exp(G/m), G = [[X, x], [0, 0]], applied
// to the 6-vector (the augmented last component stays 1), 36
// multiply-adds a term, against 12 products of 6x6 matrices for
// expmAugmented6; larger norms use it.  The series is summed forward and
// stops where its remainder is certainly below round-off: after term t_j,
// |t_(j+i)| <= |t_j| theta^i/(j+1)^i (1-norms, theta = |G/m|_1), so the
// rest is at most |t_j| theta/(j + 1 - theta).  Near a steady state
// (G [a; 1] = 0: the local rate vanishes) the terms vanish at once and a
// few are summed; never more than the degree the norm alone would need
void expmAugmented6Apply
(
    const Mat6& X,
    const Vec6& x,
    const Vec6& a0,
    Vec6& a,
    const scalar nrmGiven
)
{
    constexpr label n = 6;
    const scalar nrm = nrmGiven < 0 ? augmentedNorm(X, x) : nrmGiven;
    label m, degree;
    if (!substepsAndDegree(nrm, m, degree))
    {
        Mat6 R;
        Vec6 r;
        expmAugmented6(X, x, R, r);
        for (label i = 0; i < n; ++i)
        {
            scalar sum = r[i];
            for (label j = 0; j < n; ++j) sum += R[i][j]*a0[j];
            a[i] = sum;
        }
        return;
    }

    // Rows in pairs, two to a vector register (GCC's vector extension:
    // the same operations on each row as scalar code)
    typedef scalar pair __attribute__((vector_size(2*sizeof(scalar))));
    const scalar h = 1.0/m;
    const scalar theta = nrm*h;
    pair Y[n][3], y[3], v[3], t[3];
    scalar u[n];
    for (label r = 0; r < 3; ++r)
    {
        for (label j = 0; j < n; ++j)
        {
            Y[j][r] = pair{X[2*r][j]*h, X[2*r + 1][j]*h};
        }
        y[r] = pair{x[2*r]*h, x[2*r + 1]*h};
        v[r] = pair{a0[2*r], a0[2*r + 1]};
    }
    // Y u (+ y for the first term, the only one with the augmented 1),
    // summed in pairs: three short chains instead of one of six
    auto product = [&](const label r, const pair& first)
    {
        return
            (first + Y[0][r]*u[0])
          + (Y[1][r]*u[1] + Y[2][r]*u[2])
          + (Y[3][r]*u[3] + Y[4][r]*u[4] + Y[5][r]*u[5]);
    };
    const pair zero = {0, 0};
    for (label step = 0; step < m; ++step)
    {
        scalar size = 1;    // |[v; 1]|_1
        for (label i = 0; i < n; ++i)
        {
            u[i] = v[i/2][i%2];
            size += mag(u[i]);
        }
        // the terms summed apart and added to v once (v's rounding once,
        // not once a term)
        pair sum[3];
        for (label r = 0; r < 3; ++r)
        {
            t[r] = product(r, y[r]);
            sum[r] = t[r];
        }
        for (label k = 2; k <= degree; ++k)
        {
            scalar tk = 0;
            for (label i = 0; i < n; ++i)
            {
                u[i] = t[i/2][i%2];
                tk += mag(u[i]);
            }
            if (seriesConverged(tk, theta, size, k))
            {
                break;
            }
            const scalar rk = 1.0/k;
            for (label r = 0; r < 3; ++r)
            {
                t[r] = product(r, zero)*rk;
                sum[r] += t[r];
            }
        }
        for (label r = 0; r < 3; ++r) v[r] += sum[r];
    }
    for (label i = 0; i < n; ++i) a[i] = v[i/2][i%2];
}


symmTensor advanceExact
(
    const symmTensor& A0,
    const tensor& L,
    const symmTensor& Ec,
    const symmTensor& Ee,
    const scalar dt,
    const parameters& p,
    symmTensor* dAds,
    const symmTensor& source
)
{
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, Ec, Ee, p, M, s);

    // [[M s+source],[0 0]] dt: its exponential carries the forced response too
    Mat6 X;
    Vec6 x, a0, a;
    for (label i = 0; i < 6; ++i)
    {
        for (label j = 0; j < 6; ++j) X[i][j] = M[i][j]*dt;
        x[i] = (s[i] + source.component(i))*dt;
        a0[i] = A0.component(i);
    }
    expmAugmented6Apply(X, x, a0, a);

    symmTensor A;
    for (direction i = 0; i < 6; ++i) A.component(i) = a[i];
    if (dAds)
    {
        // d/ds exp(s X) = X exp(s X): dt (M A + s) at the new state, plus
        // the source: the local step's own rate, which vanishes at a
        // steady state with advection as in a homogeneous one (so nuStab,
        // and the steady state, do not depend on dt; see
        // shearThickeningLocal.H)
        for (direction i = 0; i < 6; ++i)
        {
            scalar sum = s[i] + source.component(i);
            for (direction j = 0; j < 6; ++j) sum += M[i][j]*A.component(j);
            dAds->component(i) = dt*sum;
        }
    }
    return A;
}


symmTensor advanceImplicit
(
    const symmTensor& A0,
    const tensor& L,
    const symmTensor& Ec,
    const symmTensor& Ee,
    const scalar dt,
    const parameters& p,
    symmTensor* dAds,
    const symmTensor& source
)
{
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, Ec, Ee, p, M, s);

    scalar a[36], b[6], x[6];
    for (label i = 0; i < 6; ++i)
    {
        for (label j = 0; j < 6; ++j) a[i*6 + j] = (i == j ? 1 : 0) - dt*M[i][j];
        b[i] = A0.component(i) + dt*(s[i] + source.component(i));
    }
    if (!solveDense(a, b, x, 6))
    {
        FatalErrorInFunction
            << "Singular backward-Euler matrix for L = " << L
            << " dt = " << dt << exit(FatalError);
    }
    symmTensor A;
    for (direction i = 0; i < 6; ++i) A.component(i) = x[i];
    if (dAds)
    {
        // (I - dt M) dA/ds = dt (M A + s + source), same matrix as the
        // update (source: as in advanceExact)
        scalar r[6], y[6];
        for (label i = 0; i < 6; ++i)
        {
            scalar sum = s[i] + source.component(i);
            for (label j = 0; j < 6; ++j) sum += M[i][j]*x[j];
            r[i] = dt*sum;
        }
        solveDense(a, r, y, 6);
        for (direction i = 0; i < 6; ++i) dAds->component(i) = y[i];
    }
    return A;
}


bool steadyMicrostructure
(
    const tensor& L,
    const parameters& p,
    const symmTensor& source,
    symmTensor& A
)
{
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, p, M, s);
    scalar a[36], b[6], x[6];
    for (label i = 0; i < 6; ++i)
    {
        for (label j = 0; j < 6; ++j) a[i*6 + j] = M[i][j];
        b[i] = -s[i] - source.component(i);
    }
    if (!solveDense(a, b, x, 6))
    {
        return false;
    }
    for (direction i = 0; i < 6; ++i) A.component(i) = x[i];
    return true;
}


symmTensor steadyMicrostructure(const tensor& L, const parameters& p)
{
    symmTensor A(Zero);
    if (!steadyMicrostructure(L, p, symmTensor::zero, A))
    {
        FatalErrorInFunction
            << "No unique steady microstructure for L = " << L
            << exit(FatalError);
    }
    return A;
}


scalar steadyShearXi(const scalar beta, const scalar phiV)
{
    parameters p{0, 0, beta, phiV, 1, 1, 0.5, false, 0, -1, false, 0, 0, 0, 0, false};
    tensor L(Zero);
    L.xy() = 1;
    const symmTensor A(steadyMicrostructure(L, p));
    symmTensor Ec, Ee;
    splitE(symm(L), Ec, Ee);
    return jammingCoordinate(A, Ec);
}

} // End namespace shearThickeningLocal
} // End namespace Foam
