/*---------------------------------------------------------------------------*\
    shearThickeningLocal: the regularised model's exact update of the
    microstructure and the relaxing jamming coordinate over a step with L
    frozen (python/shearthickening/microstructure.py: operatorXi,
    propagateXi)
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"
#include "denseI.H"

namespace Foam
{
namespace shearThickeningLocal
{

scalar xiRelaxationRate(const symmTensor& E, const parameters& p)
{
    // gammaDot = sqrt(2 E:E); E:E underflows below |E| = 1e-154
    if (scaleExponent(E) == 0)
    {
        return Foam::sqrt(2*(E && E))/p.gammaXi;
    }
    return Foam::sqrt(2.0)*magnitude(E)/p.gammaXi;
}


namespace
{

// The exponential of the augmented 8x8 matrix by scaling and squaring on
// its blocks (the algorithm of expm()), applied to [A0, xi0, 1]: for norms
// where substeps on the vector cost more (advanceExactXi)
void propagateXiSquaring
(
    const Mat6& X,
    const Vec6& x,
    const Vec6& wv,
    const scalar rho,
    const scalar sx,
    const scalar nrm,
    const symmTensor& A0,
    const scalar xi0,
    symmTensor& A,
    scalar& xi
)
{
    constexpr label n = 6;
    label sq, degree;
    scalar scale;
    scalingAndDegree(nrm, sq, scale, degree);

    scalar Y[n][n], y[n], yw[n];
    const scalar yq = rho*scale;
    const scalar ys = sx*scale;
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j) Y[i][j] = X[i][j]*scale;
        y[i] = x[i]*scale;
        yw[i] = wv[i]*scale;
    }
    // R = [[R11, 0, r1], [r2, r22, r23], [0, 0, 1]], from I
    scalar R11[n][n], r1[n], r2[n], r22 = 1, r23 = 0;
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j) R11[i][j] = (i == j ? 1 : 0);
        r1[i] = 0;
        r2[i] = 0;
    }
    scalar T[n][n], t1[n], t2[n];
    for (label deg = degree; deg >= 1; --deg)
    {
        // R <- I + Y R/deg
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j)
            {
                scalar sum = 0;
                for (label k = 0; k < n; ++k) sum += Y[i][k]*R11[k][j];
                T[i][j] = sum/deg + (i == j ? 1 : 0);
            }
            scalar sum = y[i];
            for (label k = 0; k < n; ++k) sum += Y[i][k]*r1[k];
            t1[i] = sum/deg;
        }
        for (label j = 0; j < n; ++j)
        {
            scalar sum = yq*r2[j];
            for (label k = 0; k < n; ++k) sum += yw[k]*R11[k][j];
            t2[j] = sum/deg;
        }
        scalar wr = yq*r23 + ys;
        for (label k = 0; k < n; ++k) wr += yw[k]*r1[k];
        r23 = wr/deg;
        r22 = 1 + yq*r22/deg;
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j) R11[i][j] = T[i][j];
            r1[i] = t1[i];
            r2[i] = t2[i];
        }
    }
    for (label q = 0; q < sq; ++q)
    {
        // R <- R R
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j)
            {
                scalar sum = 0;
                for (label k = 0; k < n; ++k) sum += R11[i][k]*R11[k][j];
                T[i][j] = sum;
            }
            scalar sum = r1[i];
            for (label k = 0; k < n; ++k) sum += R11[i][k]*r1[k];
            t1[i] = sum;
        }
        for (label j = 0; j < n; ++j)
        {
            scalar sum = r22*r2[j];
            for (label k = 0; k < n; ++k) sum += r2[k]*R11[k][j];
            t2[j] = sum;
        }
        scalar zr = r22*r23 + r23;
        for (label k = 0; k < n; ++k) zr += r2[k]*r1[k];
        r23 = zr;
        r22 = r22*r22;
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j) R11[i][j] = T[i][j];
            r1[i] = t1[i];
            r2[i] = t2[i];
        }
    }

    xi = r22*xi0 + r23;
    for (direction i = 0; i < 6; ++i)
    {
        scalar sum = r1[i];
        for (direction j = 0; j < 6; ++j) sum += R11[i][j]*A0.component(j);
        A.component(i) = sum;
        xi += r2[i]*A0.component(i);
    }
}


// Where only xi's row is stiff (r dt = gammaDot dt/gammaXi large: strain
// steps of gammaXi and more, as in the contraction), A by the published
// update (A does not depend on xi) and xi from the resolvent: with
// G = [[M dt, x], [0, 0]] (x = (s + sA) dt), q = e^rho (rho = -r dt) and
// the state y = [A, 1],
//     xi1 = q xi0 + [wv, sx].w,  (G - rho I) w = y1 - q y0
// (the integral of e^(rho (1 - u)) e^(G u) over the step): one 6x6 solve in
// place of the substeps on the 7-vector (r dt above 0.5) or the squarings
// of the 8x8 blocks (above 4.5).  The caller takes it for -rho >= 2 |M dt|_1,
// where the inverse of M dt - rho I is at most 2/|rho| (no eigenvalue of
// M dt near rho): the round-off of y1 - q y0, eps |y| a component, then
// reaches xi through wv.w as at most 6 (2 |rho|) (2 eps |y|/|rho|) = 24 eps
// |y| (each |wv_j| <= 2 |rho|), whatever rho.
// The floor resolventMinRate is one of cost: below it the substeps' degree
// is hardly higher than the published update's, and the 6x6 solve would
// cost more than it saves.  Returns false (nothing set) on a zero or NaN
// pivot
static const scalar resolventMinRate = 0.5;

bool propagateXiResolvent
(
    const Mat6& X,
    const Vec6& x,
    const scalar nrmX,
    const Vec6& wv,
    const scalar rho,
    const scalar sx,
    const symmTensor& A0,
    const scalar xi0,
    symmTensor& A,
    scalar& xi
)
{
    constexpr label n = 6;
    Vec6 a0, a1;
    for (label i = 0; i < n; ++i)
    {
        a0[i] = A0.component(i);
    }
    expmAugmented6Apply(X, x, a0, a1, nrmX);

    const scalar q = Foam::exp(rho);
    const scalar w7 = (1 - q)/(-rho);
    // K's rows two entries to a vector register (GCC's vector extension,
    // each lane's operations IEEE's: the scalar code's bits)
    typedef scalar pair __attribute__((vector_size(2*sizeof(scalar))));
    pair K[n][n/2];
    scalar w[n];
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j) K[i][j/2][j%2] = X[i][j] - (i == j ? rho : 0);
        w[i] = a1[i] - q*a0[i] - x[i]*w7;
    }
    // Elimination without pivoting: K is strictly diagonally dominant by
    // columns here (|M dt|_1 <= -rho/2), for which it needs none and is
    // stable (Golub & Van Loan, Matrix Computations, 3.4.3).  Unrolled:
    // the loops' bookkeeping cost more than their 70 multiply-adds.  Row
    // i's update K_ij -= f K_cj, j > c, by pairs from the one holding
    // c + 1: its other lane, at or left of column c, is never read again
    #pragma GCC unroll 6
    for (label c = 0; c < n; ++c)
    {
        const scalar Kcc = K[c][c/2][c%2];
        if (!(mag(Kcc) > 0))
        {
            return false;
        }
        #pragma GCC unroll 6
        for (label i = c + 1; i < n; ++i)
        {
            const scalar f = K[i][c/2][c%2]/Kcc;
            const pair ff = {f, f};
            #pragma GCC unroll 3
            for (label h = (c + 1)/2; h < n/2; ++h) K[i][h] -= ff*K[c][h];
            w[i] -= f*w[c];
        }
    }
    #pragma GCC unroll 6
    for (label i = n - 1; i >= 0; --i)
    {
        scalar sum = w[i];
        #pragma GCC unroll 6
        for (label j = i + 1; j < n; ++j) sum -= K[i][j/2][j%2]*w[j];
        w[i] = sum/K[i][i/2][i%2];
    }
    scalar sum = q*xi0 + sx*w7;
    for (label j = 0; j < n; ++j) sum += wv[j]*w[j];
    xi = sum;
    for (direction i = 0; i < 6; ++i) A.component(i) = a1[i];
    return true;
}

} // End anonymous namespace


symmTensor advanceExactXi
(
    const symmTensor& A0,
    const scalar xi0,
    const tensor& L,
    const symmTensor& Ec,
    const symmTensor& Ee,
    const scalar dt,
    const parameters& p,
    scalar& xi,
    symmTensor* dAds,
    const symmTensor& sourceA,
    const scalar sourceXi,
    const scalar* rate
)
{
    // one split of E (the caller's) for M, s and xi's direction
    const symmTensor E(symm(L));
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, Ec, Ee, p, M, s);
    // the direction of Ec, from its exactly scaled copy (any finite Ec)
    const symmTensor Ecs(scaled(Ec));
    const scalar magEcs = Foam::sqrt(Ecs && Ecs);
    const scalar r = rate ? *rate : xiRelaxationRate(E, p);

    // G = [[M, 0, s + sA], [r c, -r, sXi], [0, 0, 0]] dt on [a, xi, 1], with
    // c.a = -A:Ec/|Ec| (off-diagonal components count twice; 0 for Ec = 0)
    // and the constant sources sA, sXi (zero sources change no bit).
    // Its exponential has the same block form [[E, 0, e], [z, q, y], [0, 0, 1]]
    // (xi does not act on A).  Applied to [A0, xi0, 1] by substeps on the
    // vector where they are cheaper (denseI.H), else by the algorithm of
    // expm() (norm, degree, Horner, squaring) on the blocks; either way the
    // xi row costs a 6-vector per product on top of the published update's
    static const scalar w6[6] = {1, 2, 2, 1, 2, 1};
    Vec6 wv = {0, 0, 0, 0, 0, 0};
    if (p.quadraticXi)
    {
        // c.a = A:W, W = Ec.Ec/(Ec:Ec)
        const symmTensor W(jammingWeights(Ec, p));
        for (label j = 0; j < 6; ++j)
        {
            wv[j] = r*dt*w6[j]*W.component(j);
        }
    }
    else if (magEcs > VSMALL)
    {
        for (label j = 0; j < 6; ++j)
        {
            wv[j] = -r*dt*w6[j]*Ecs.component(j)/magEcs;
        }
    }
    const scalar rho = -r*dt;
    const scalar sx = sourceXi*dt;

    constexpr label n = 6;
    // X = M dt and x = (s + sA) dt, formed once for the norms and
    // whichever propagation follows (the same products each would form)
    Mat6 X;
    Vec6 x;
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j) X[i][j] = M[i][j]*dt;
        x[i] = (s[i] + sourceA.component(i))*dt;
    }
    // the 1-norm of G, which sets the substeps' or the squaring's degree
    // (the resolvent needs only that of the A block)
    auto normG = [&]()
    {
        scalar nrm = mag(rho);
        for (label j = 0; j < n; ++j)
        {
            scalar c = mag(wv[j]);
            for (label i = 0; i < n; ++i) c += mag(X[i][j]);
            nrm = max(nrm, c);
        }
        scalar c = mag(sx);
        for (label i = 0; i < n; ++i) c += mag(x[i]);
        return max(nrm, c);
    };
    // 1-norm of M dt alone (the A block), and of [M dt, x] (augmentedNorm's)
    scalar nrmM = 0;
    for (label j = 0; j < n; ++j)
    {
        scalar c = 0;
        for (label i = 0; i < n; ++i) c += mag(X[i][j]);
        nrmM = max(nrmM, c);
    }
    scalar cx = 0;
    for (label i = 0; i < n; ++i) cx += mag(x[i]);
    const scalar nrmX = max(nrmM, cx);
    symmTensor A(Zero);
    label m, degree;
    if
    (
        -rho >= max(resolventMinRate, 2*nrmM)
     && propagateXiResolvent(X, x, nrmX, wv, rho, sx, A0, xi0, A, xi)
    )
    {
        // xi's row alone stiff: done
    }
    else if (substepsAndDegree(normG(), m, degree))
    {
        // [a, xi] without forming the exponential, as advanceExact (see
        // expmAugmented6Apply): m steps of the series of exp(G/m), G =
        // [[Y, 0, y], [yw, yq, ys]] on [a, xi, 1], summed forward to the
        // term where the remainder is below round-off
        const scalar h = 1.0/m;
        const scalar theta = normG()*h;
        scalar Y[n][n], y[n], yw[n], v[n], t[n], u[n], sum[n];
        const scalar yq = rho*h;
        const scalar ys = sx*h;
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j) Y[i][j] = X[i][j]*h;
            y[i] = x[i]*h;
            yw[i] = wv[i]*h;
            v[i] = A0.component(i);
        }
        scalar vx = xi0;
        // t <- G [u, ux, first]: the first term alone has the augmented 1
        auto apply = [&](const scalar ux, const bool first, scalar& tx)
        {
            scalar sumx = yq*ux + (first ? ys : 0);
            for (label j = 0; j < n; ++j) sumx += yw[j]*u[j];
            for (label i = 0; i < n; ++i)
            {
                scalar si = first ? y[i] : 0;
                for (label j = 0; j < n; ++j) si += Y[i][j]*u[j];
                t[i] = si;
            }
            tx = sumx;
        };
        for (label step = 0; step < m; ++step)
        {
            scalar size = 1 + mag(vx);
            for (label i = 0; i < n; ++i)
            {
                u[i] = v[i];
                size += mag(v[i]);
            }
            scalar tx, sumx;
            apply(vx, true, tx);
            for (label i = 0; i < n; ++i) sum[i] = t[i];
            sumx = tx;
            for (label k = 2; k <= degree; ++k)
            {
                scalar tk = mag(tx);
                for (label i = 0; i < n; ++i)
                {
                    u[i] = t[i];
                    tk += mag(t[i]);
                }
                if (seriesConverged(tk, theta, size, k))
                {
                    break;
                }
                const scalar rk = 1.0/k;
                const scalar ux = tx;
                apply(ux, false, tx);
                for (label i = 0; i < n; ++i)
                {
                    t[i] *= rk;
                    sum[i] += t[i];
                }
                tx *= rk;
                sumx += tx;
            }
            for (label i = 0; i < n; ++i) v[i] += sum[i];
            vx += sumx;
        }
        for (direction i = 0; i < 6; ++i) A.component(i) = v[i];
        xi = vx;
    }
    else
    {
        propagateXiSquaring(X, x, wv, rho, sx, normG(), A0, xi0, A, xi);
    }

    if (dAds)
    {
        // A does not depend on xi: as advanceExact, dt (M A + s + sA)
        for (direction i = 0; i < 6; ++i)
        {
            scalar sum = s[i] + sourceA.component(i);
            for (direction j = 0; j < 6; ++j) sum += M[i][j]*A.component(j);
            dAds->component(i) = dt*sum;
        }
    }
    return A;
}

} // End namespace shearThickeningLocal
} // End namespace Foam
