/*---------------------------------------------------------------------------*\
    shearThickeningLocal: the stress tangent at frozen state and the
    smallest mode stiffness of the perturbations a mesh can carry, the
    ill-posedness diagnostic (python/shearthickening/tangent.py, where the
    same quantities come from finite differences).

    At frozen A the total stress is
        Sigma = nuS [alpha E:Q(A) + chi Ec:Q(A)] + 2 nuS E,
    chi = chi(xi, xiJ(f(Pi))), Pi = (nuS/3)(-alpha A:E - chi A:Ec).
    Its derivative along dE, with the eigen-split differentiated in the
    eigenbasis of E (divided differences of min(lambda, 0)) and Pi by
    implicit differentiation (gain 1/(1 - P_chi C_Pi), not capped: the
    true tangent), gives Q = dE : dSigma for dE = sym(u k^T).
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"
#include "mathematicalConstants.H"
#include <cmath>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace Foam
{
namespace shearThickeningLocal
{

namespace
{

// An eigenvalue within this fraction of the largest |lambda| of zero is at
// the kink of the eigen-split (simple shear in 3D: exactly zero, up to
// round-off of the gradient)
const scalar kinkTol = 1e-6;

// Eigen-decomposition of E and the branch rule at its kink
struct strainEigen
{
    scalar lambda[3];
    vector e[3];
    label mid;      // index of the eigenvalue nearest zero
    bool kink;      // that eigenvalue is zero to kinkTol
    scalar width;   // smooth split (> 0): its ramp width over |E|
    scalar delta;   // width |E|
    scalar magE;
};

strainEigen decompose
(
    const symmTensor& E,
    const eigenPairs* eig,
    const parameters& p
)
{
    strainEigen es;
    tensor V;
    if (eig && eig->valid)
    {
        // the split's decomposition of the same E: the same values
        for (label k = 0; k < 3; ++k) es.lambda[k] = eig->lambda[k];
        V = eig->V;
    }
    else
    {
        eigenDecompose(E, es.lambda, V);
    }
    scalar big = 0;
    es.mid = 0;
    for (label k = 0; k < 3; ++k)
    {
        es.e[k] = vector(V(k, 0), V(k, 1), V(k, 2));
        big = max(big, mag(es.lambda[k]));
        if (mag(es.lambda[k]) < mag(es.lambda[es.mid]))
        {
            es.mid = k;
        }
    }
    // the smooth split has no kink
    es.width = p.splitWidth > 0 ? p.splitWidth : 0;
    es.kink = es.width == 0 && mag(es.lambda[es.mid]) <= kinkTol*big;
    es.magE = magnitude(E);
    es.delta = es.width*es.magE;
    return es;
}

// The compressive part of eigenvalue k, g = min(lambda, 0), and its slope;
// at the kink the branch decides (-1: counted compressive, +1: extensional)
inline scalar gc(const strainEigen& es, const label k, const label branch, scalar& slope)
{
    if (es.width > 0)
    {
        // g = lambda (1 - tanh(x))/2, x = lambda/delta, at fixed delta
        const scalar x = es.lambda[k]/es.delta;
        const scalar t = Foam::tanh(x);
        slope = 0.5*(1 - t) - 0.5*x*(1 - sqr(t));
        return 0.5*es.lambda[k]*(1 - t);
    }
    if (es.kink && k == es.mid)
    {
        slope = (branch < 0) ? 1 : 0;
        return (branch < 0) ? es.lambda[k] : 0;
    }
    slope = (es.lambda[k] < 0) ? 1 : 0;
    return min(es.lambda[k], 0);
}

// dEc along dE: in the eigenbasis, diagonal entries times the slope of g,
// off-diagonal ones times the divided difference of g (Daleckii-Krein).
// What does not depend on dE (the slopes, the divided differences, the
// products of the eigenvectors) is formed once for the tangent's columns
struct compressiveDerivative
{
    const strainEigen& es;
    scalar s[3];            // slope of g at each eigenvalue
    scalar c[3][3];         // divided differences of g, i < j
    symmTensor ee[3];       // e_i e_i
    symmTensor eij[3][3];   // e_i e_j + e_j e_i, i < j

    compressiveDerivative(const strainEigen& es0, const label branch)
    :
        es(es0)
    {
        scalar g[3];
        for (label k = 0; k < 3; ++k)
        {
            g[k] = gc(es, k, branch, s[k]);
            ee[k] = sqr(es.e[k]);
        }
        for (label i = 0; i < 3; ++i)
        {
            for (label j = i + 1; j < 3; ++j)
            {
                const scalar dl = es.lambda[i] - es.lambda[j];
                c[i][j] = (dl != 0) ? (g[i] - g[j])/dl : 0.5*(s[i] + s[j]);
                eij[i][j] = twoSymm(es.e[i]*es.e[j]);
            }
        }
    }

    // dEc of the six basis tensors of dE (the tangent's columns): with
    // the published kink, e_i.B_b.e_i = w_b (e_i e_i)_b and e_j.B_b.e_i =
    // (w_b/2) (e_i e_j + e_j e_i)_b (w_b the weight of component b), so each
    // column is a sum of the same six rank-one terms
    void basisColumns(const symmTensor B[6], const scalar w[6], symmTensor dEc[6]) const
    {
        if (es.width > 0)
        {
            for (label b = 0; b < 6; ++b) dEc[b] = (*this)(B[b]);
            return;
        }
        for (label b = 0; b < 6; ++b)
        {
            symmTensor col(Zero);
            for (label i = 0; i < 3; ++i)
            {
                col += (s[i]*w[b]*ee[i][b])*ee[i];
                for (label j = i + 1; j < 3; ++j)
                {
                    col += (c[i][j]*0.5*w[b]*eij[i][j][b])*eij[i][j];
                }
            }
            dEc[b] = col;
        }
    }

    symmTensor operator()(const symmTensor& dE) const
    {
        symmTensor dEc(Zero);
        // smooth split: delta = width |E| moves with E, d delta = width
        // E:dE/|E|, dg/d delta = x^2 (1 - tanh^2 x)/2 on each eigenvalue
        scalar dDelta = 0;
        if (es.width > 0)
        {
            for (label i = 0; i < 3; ++i)
            {
                dDelta += es.lambda[i]*(es.e[i] & dE & es.e[i]);
            }
            dDelta *= es.width/es.magE;
        }
        for (label i = 0; i < 3; ++i)
        {
            if (dDelta != 0)
            {
                const scalar x = es.lambda[i]/es.delta;
                dEc += (0.5*sqr(x)*(1 - sqr(Foam::tanh(x)))*dDelta)*ee[i];
            }
            const vector dEi(dE & es.e[i]);
            dEc += (s[i]*(es.e[i] & dEi))*ee[i];
            for (label j = i + 1; j < 3; ++j)
            {
                if (c[i][j] != 0)
                {
                    dEc += (c[i][j]*(es.e[j] & dEi))*eij[i][j];
                }
            }
        }
        return dEc;
    }
};

// Everything of the base state the derivative needs
struct tangentBase
{
    const frozenState& fs;
    const parameters& p;
    symmTensor EcQ;     // Ec:Q(A)
    scalar magEc;
    scalar CXi;         // dchi/dxi at fixed Pi
    scalar CPi;         // dchi/dPi at fixed xi
    scalar Pchi;        // dPi_model/dchi = -(nuS/3) A:Ec
    scalar den;         // 1 - Pchi CPi

    tangentBase(const frozenState& s, const parameters& pp)
    :
        fs(s),
        p(pp),
        EcQ(closureContract(s.Ec, s.A)),
        magEc(Foam::sqrt(s.Ec && s.Ec)),
        CXi(0),
        CPi(stiffnessSlope(s.st, s.xi, pp)),
        Pchi(-(s.nuS/3.0)*(s.A && s.Ec)),
        den(1)
    {
        const scalar w = 1 - s.xi/s.st.xiJ;
        if (!s.st.limited && w > 1e-100)
        {
            CXi = 2*s.st.chi/(w*s.st.xiJ);
        }
        den = 1 - Pchi*CPi;
    }

    // dSigma for a change dE of E with the change dEc of its compressive part
    symmTensor dSigma(const symmTensor& dE, const symmTensor& dEc) const
    {
        const symmTensor& A = fs.A;
        // xi_inst = -A:Ec/|Ec|; a state xi does not follow E
        scalar dxi = 0;
        if (!fs.xiState && magEc > VSMALL)
        {
            // ratios first: sqr(magEc) underflows for |Ec| below 1e-154
            dxi = (-(A && dEc) + ((A && fs.Ec)/magEc)*((fs.Ec && dEc)/magEc))/magEc;
        }
        const scalar chi = fs.st.chi;
        const scalar R =
            (fs.nuS/3.0)*(-p.alpha*(A && dE) - chi*(A && dEc)) + Pchi*CXi*dxi;
        const scalar dPi = R/den;
        const scalar dchi = CXi*dxi + CPi*dPi;
        // closureContract is linear in its first argument: one contraction
        return
            fs.nuS*(closureContract(p.alpha*dE + chi*dEc, A) + dchi*EcQ)
          + 2*fs.nuS*dE;
    }

    // dSigma along dE on a branch of the eigen-split (dEc = P(dE))
    symmTensor dSigma(const compressiveDerivative& P, const symmTensor& dE) const
    {
        return dSigma(dE, P(dE));
    }
};

// The six basis tensors of symmetric dE (vec coordinates: xy stands for
// xy and yx) and the weights of the double contraction in vec coordinates
const symmTensor basis[6] =
{
    symmTensor(1, 0, 0, 0, 0, 0),
    symmTensor(0, 1, 0, 0, 0, 0),
    symmTensor(0, 0, 1, 0, 0, 0),
    symmTensor(0, 0, 0, 1, 0, 0),
    symmTensor(0, 0, 0, 0, 1, 0),
    symmTensor(0, 0, 0, 0, 0, 1)
};
const scalar weight[6] = {1, 2, 2, 1, 2, 1};

// Two values to a vector register (GCC's vector extension), for the grid of
// directions two at a time; the square root and the minimum lane by lane
typedef scalar lanes __attribute__((vector_size(2*sizeof(scalar))));
inline scalar laneSqrt(const scalar x) { return Foam::sqrt(x); }
#ifdef __SSE2__
// both lanes in one instruction (IEEE square roots: the bits of the scalar's)
inline lanes laneSqrt(const lanes x) { return lanes(_mm_sqrt_pd(__m128d(x))); }
#else
inline lanes laneSqrt(const lanes x) { return lanes{Foam::sqrt(x[0]), Foam::sqrt(x[1])}; }
#endif
inline scalar laneMin(const scalar a, const scalar b) { return min(a, b); }
inline lanes laneMin(const lanes a, const lanes b) { return lanes{min(a[0], b[0]), min(a[1], b[1])}; }

// Smallest eigenvalue of the symmetric 2x2 [[a c] [c b]] (T = scalar or lanes)
template<class T>
inline T min2(const T& a, const T& b, const T& c)
{
    const T h = 0.5*(a - b);
    return 0.5*(a + b) - laneSqrt(h*h + c*c);
}

// The mode stiffness as a quartic form in (u, k): Q = u_i k_j H_ijlm u_l k_m
// with H from the tangent C (vec coordinates, column b: dSigma of
// basis[b]); for a given k the acoustic tensor K_il = H_ijlm k_j k_m gives
// Q = u.K.u.  At a kink the other branch adds dE:R (e.dE.e) (see
// minModeStiffness), i.e. (k.e)/2 (Rk e + e Rk) to K.
struct acousticForm
{
    // K_(il), il = xx xy xz yy yz zz, over the six distinct k_j k_m (jm =
    // xx xy xz yy yz zz: K is a quadratic form in k, so H's (j, m) and
    // (m, j) entries are summed)
    scalar H[6][6];
    bool kink;
    vector e;
    symmTensor R;

    acousticForm(const Mat6& C, const bool k, const vector& ev, const symmTensor& Rv)
    :
        kink(k),
        e(ev),
        R(Rv)
    {
        // vec index of (i, j); d vec_a/d(u_i k_j) is 1 on the diagonal and
        // 1/2 off it; Q = sum_a weight[a] vec_a (C vec)_a, symmetrised
        // (constant index tables, fully unrolled: the compiler folds them)
        static constexpr label ix[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
        static constexpr label il[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
        #pragma GCC unroll 6
        for (label p = 0; p < 6; ++p)
        {
            const label i = il[p][0], l = il[p][1];
            scalar Hp[9];
            #pragma GCC unroll 3
            for (label j = 0; j < 3; ++j)
            {
                #pragma GCC unroll 3
                for (label m = 0; m < 3; ++m)
                {
                    const label a = ix[i][j], b = ix[l][m];
                    const scalar pa = (i == j) ? 1 : 0.5, pb = (l == m) ? 1 : 0.5;
                    // the symmetric part in i <-> l as well (u.K.u only)
                    const label a2 = ix[l][j], b2 = ix[i][m];
                    const scalar pa2 = (l == j) ? 1 : 0.5, pb2 = (i == m) ? 1 : 0.5;
                    Hp[3*j + m] = 0.25*
                    (
                        pa*pb*(weight[a]*C[a][b] + weight[b]*C[b][a])
                      + pa2*pb2*(weight[a2]*C[a2][b2] + weight[b2]*C[b2][a2])
                    );
                }
            }
            H[p][0] = Hp[0];
            H[p][1] = Hp[1] + Hp[3];
            H[p][2] = Hp[2] + Hp[6];
            H[p][3] = Hp[4];
            H[p][4] = Hp[5] + Hp[7];
            H[p][5] = Hp[8];
        }
    }

    // k_j k_m over jm = xx xy xz yy yz zz
    static void kProducts(const vector& k, scalar kk[6])
    {
        kk[0] = k.x()*k.x();
        kk[1] = k.x()*k.y();
        kk[2] = k.x()*k.z();
        kk[3] = k.y()*k.y();
        kk[4] = k.y()*k.z();
        kk[5] = k.z()*k.z();
    }

    // Smallest u.K.u over the unit u of span(b[0..n-1]), both branches,
    // with kk = kProducts(k): minOverLanes for the one direction
    scalar minOver
    (
        const vector& k,
        const scalar kk[6],
        const vector b[2],
        const label n
    ) const
    {
        scalar k1[3], b1[2][3];
        for (label c = 0; c < 3; ++c)
        {
            k1[c] = k[c];
            b1[0][c] = b[0][c];
            b1[1][c] = (n == 2) ? b[1][c] : 0;
        }
        return minOverLanes<scalar>(k1, kk, b1, n);
    }

    // The smallest u.K.u over the unit u of span(b0[, b1]) (n = 1 or 2),
    // both branches, for one direction (T = scalar) or one per lane of a
    // vector register (T = lanes: GCC's vector extension, each lane's
    // operations those of the scalar code, so either gives the same bits)
    template<class T>
    T minOverLanes
    (
        const T k[3],
        const T kk[6],
        const T b[2][3],
        const label n
    ) const
    {
        T K[6];
        for (label p = 0; p < 6; ++p)
        {
            K[p] = kk[0]*H[p][0];
            for (label j = 1; j < 6; ++j) K[p] += kk[j]*H[p][j];
        }
        // u.K.u over span(b0[, b1]): the 2x2 form b_v.K.b_w (qa, qb, qc) and
        // its smaller eigenvalue
        const T b00 = b[0][0], b01 = b[0][1], b02 = b[0][2];
        const T b10 = b[1][0], b11 = b[1][1], b12 = b[1][2];
        const T v0 = K[0]*b00 + K[1]*b01 + K[2]*b02;
        const T v1 = K[1]*b00 + K[3]*b01 + K[4]*b02;
        const T v2 = K[2]*b00 + K[4]*b01 + K[5]*b02;
        const T qa = b00*v0 + b01*v1 + b02*v2;
        T qb = qa, qc = qa;
        if (n == 2)
        {
            const T w0 = K[0]*b10 + K[1]*b11 + K[2]*b12;
            const T w1 = K[1]*b10 + K[3]*b11 + K[4]*b12;
            const T w2 = K[2]*b10 + K[4]*b11 + K[5]*b12;
            qb = b10*w0 + b11*w1 + b12*w2;
            qc = b10*v0 + b11*v1 + b12*v2;
        }
        auto smaller = [n](const T& xa, const T& xb, const T& xc)
        {
            return n == 1 ? xa : min2(xa, xb, xc);
        };
        const T q = smaller(qa, qb, qc);
        if (!kink)
        {
            return q;
        }
        // the other branch: K + c (r e + e r), r = R.k, c = (k.e)/2, whose
        // form is the first's plus c times that of the rank-two term
        const T kx = k[0], ky = k[1], kz = k[2];
        const T r0 = R.xx()*kx + R.xy()*ky + R.xz()*kz;
        const T r1 = R.xy()*kx + R.yy()*ky + R.yz()*kz;
        const T r2 = R.xz()*kx + R.yz()*ky + R.zz()*kz;
        const T c = 0.5*(kx*e.x() + ky*e.y() + kz*e.z());
        const T br0 = b00*r0 + b01*r1 + b02*r2, be0 = b00*e.x() + b01*e.y() + b02*e.z();
        const T br1 = b10*r0 + b11*r1 + b12*r2, be1 = b10*e.x() + b11*e.y() + b12*e.z();
        return laneMin
        (
            q,
            smaller
            (
                qa + 2*c*(br0*be0), qb + 2*c*(br1*be1),
                qc + c*(br1*be0 + br0*be1)
            )
        );
    }
};

// Whether the symmetric part of the tangent is positive definite on
// traceless tensors (Cholesky in an orthonormal basis of them): then every
// mode, dE = sym(u k) being traceless, has Q > 0
bool deviatoricPositive(const Mat6& C)
{
    // The orthonormal basis of traceless tensors, written by its non-zero
    // entries (B0 = (xx - yy)/sqrt 2, B1 = (xx + yy - 2 zz)/sqrt 6, B2..B4
    // the shears xy, xz, yz over sqrt 2): the products with its zeros,
    // which the compiler may not drop, left out (the same sums)
    const scalar r2 = 1/Foam::sqrt(2.0), r6 = 1/Foam::sqrt(6.0);
    // C B_b
    symmTensor CB[5];
    for (label a = 0; a < 6; ++a)
    {
        CB[0][a] = C[a][0]*r2 + C[a][3]*(-r2);
        CB[1][a] = C[a][0]*r6 + C[a][3]*r6 + C[a][5]*(-2*r6);
        CB[2][a] = C[a][1]*r2;
        CB[3][a] = C[a][2]*r2;
        CB[4][a] = C[a][4]*r2;
    }
    // B_b && X (symmTensor &&: off-diagonal entries count twice)
    auto Bdot = [&](const label b, const symmTensor& X)
    {
        switch (b)
        {
            case 0: return r2*X.xx() + (-r2)*X.yy();
            case 1: return r6*X.xx() + r6*X.yy() + (-2*r6)*X.zz();
            case 2: return 2*r2*X.xy();
            case 3: return 2*r2*X.xz();
            default: return 2*r2*X.yz();
        }
    };
    scalar K[5][5];
    for (label a = 0; a < 5; ++a)
    {
        for (label b = 0; b <= a; ++b)
        {
            K[a][b] = 0.5*(Bdot(a, CB[b]) + Bdot(b, CB[a]));
        }
    }
    // Cholesky: every pivot positive
    for (label j = 0; j < 5; ++j)
    {
        scalar d = K[j][j];
        for (label k = 0; k < j; ++k) d -= sqr(K[j][k]);
        if (!(d > 0))
        {
            return false;
        }
        d = Foam::sqrt(d);
        K[j][j] = d;
        for (label i = j + 1; i < 5; ++i)
        {
            scalar sum = K[i][j];
            for (label k = 0; k < j; ++k) sum -= K[i][k]*K[j][k];
            K[i][j] = sum/d;
        }
    }
    return true;
}


// An orthonormal basis of the unit u perpendicular to k within the solved
// components (0, 1 or 2 vectors)
label uBasis(const vector& k, const modeSpace& modes, vector b[2])
{
    if (modes.uAxis[0] && modes.uAxis[1] && modes.uAxis[2])
    {
        vector a(k ^ (mag(k.x()) < 0.9 ? vector(1, 0, 0) : vector(0, 1, 0)));
        a /= mag(a);
        b[0] = a;
        b[1] = k ^ a;
        return 2;
    }
    label n = 0;
    for (label d = 0; d < 3 && n < 2; ++d)
    {
        if (!modes.uAxis[d])
        {
            continue;
        }
        vector u(Zero);
        u[d] = 1;
        u -= (u & k)*k;
        for (label m = 0; m < n; ++m)
        {
            u -= (u & b[m])*b[m];
        }
        const scalar mu = mag(u);
        if (mu > 1e-6)
        {
            b[n++] = u/mu;
        }
    }
    return n;
}

inline scalar minOverU(const acousticForm& C, const vector& k, const modeSpace& modes)
{
    vector b[2];
    const label n = uBasis(k, modes, b);
    scalar kk[6];
    acousticForm::kProducts(k, kk);
    return n ? C.minOver(k, kk, b, n) : GREAT;
}

// Smallest Q over k: a grid (every 30 degrees over a hemisphere, 15 over
// half a circle: k and -k are the same mode), then a pattern search down
// to a step of 0.1 degree: Q is quadratic near its minimum, so within
// about 1e-5 of it
template<class Positive>
scalar searchK
(
    const acousticForm& C,
    const modeSpace& modes,
    const bool exact,
    const Positive& positive
)
{
    label ax[3];
    label nk = 0;
    for (label d = 0; d < 3; ++d)
    {
        if (modes.kAxis[d])
        {
            ax[nk++] = d;
        }
    }
    if (nk == 0)
    {
        return GREAT;
    }
    if (nk == 1)
    {
        vector k(Zero);
        k[ax[0]] = 1;
        return minOverU(C, k, modes);
    }
    const scalar pi = constant::mathematical::pi;
    scalar best = GREAT;
    vector bk(Zero);
    auto keep = [&](const scalar q, const vector& k)
    {
        if (q < best)
        {
            best = q;
            bk = k;
        }
    };
    auto tryK = [&](const vector& k) { keep(minOverU(C, k, modes), k); };
    // the grid's directions, computed once (its sines and cosines were a
    // tenth of a check's cost)
    // (and, for 3D, each direction's k_j k_m and, with every velocity
    // component solved, its u basis: the same values minOverU computes)
    static const struct grid
    {
        scalar c12[12], s12[12];
        vector k3[19];
        // the same, two directions to a register (acousticForm::minOverLanes;
        // a 20th direction repeats the 19th)
        lanes kL[10][3], kkL[10][6], bL[10][2][3];
        grid()
        {
            const scalar pi = constant::mathematical::pi;
            for (label i = 0; i < 12; ++i)
            {
                c12[i] = Foam::cos(pi*i/12);
                s12[i] = Foam::sin(pi*i/12);
            }
            k3[0] = vector(0, 0, 1);
            for (label i = 1; i < 4; ++i)
            {
                const scalar st = Foam::sin(pi*i/6), ct = Foam::cos(pi*i/6);
                for (label j = 0; j < 6; ++j)
                {
                    k3[6*(i - 1) + j + 1] =
                        vector(st*Foam::cos(pi*j/6), st*Foam::sin(pi*j/6), ct);
                }
            }
            const modeSpace all{{true, true, true}, {true, true, true}};
            for (label d = 0; d < 19; ++d)
            {
                scalar kk[6];
                vector b[2];
                acousticForm::kProducts(k3[d], kk);
                uBasis(k3[d], all, b);
                for (label g = d/2, l = d%2, rep = 0; rep < 1 + (d == 18); ++rep, ++l)
                {
                    for (label c = 0; c < 3; ++c)
                    {
                        kL[g][c][l] = k3[d][c];
                        bL[g][0][c][l] = b[0][c];
                        bL[g][1][c][l] = b[1][c];
                    }
                    for (label j = 0; j < 6; ++j) kkL[g][j][l] = kk[j];
                }
            }
        }
    } dirs;
    if (nk == 2)
    {
        for (label i = 0; i < 12; ++i)
        {
            vector k(Zero);
            k[ax[0]] = dirs.c12[i];
            k[ax[1]] = dirs.s12[i];
            tryK(k);
        }
    }
    else if (modes.uAxis[0] && modes.uAxis[1] && modes.uAxis[2])
    {
        scalar q[20];
        for (label g = 0; g < 10; ++g)
        {
            const lanes qg = C.minOverLanes<lanes>(dirs.kL[g], dirs.kkL[g], dirs.bL[g], 2);
            q[2*g] = qg[0];
            q[2*g + 1] = qg[1];
        }
        for (label d = 0; d < 19; ++d)
        {
            keep(q[d], dirs.k3[d]);
        }
    }
    else
    {
        for (const vector& k : dirs.k3)
        {
            tryK(k);
        }
    }
    if (!exact && (best < 0 || positive()))
    {
        return best;    // the sign is certain: the grid's value will do
    }
    // refine: k + h t, t in the tangent plane of k (within the k axes)
    // (the step is kept while it improves, else halved, down to 0.1 degree)
    scalar h = Foam::tan(pi/(nk == 2 ? 24 : 12));
    for (label iter = 0; iter < 16 && h > 2e-3; ++iter)
    {
        const scalar best0 = best;
        vector t[2];
        label nt = 0;
        if (nk == 2)
        {
            vector tt(Zero);
            tt[ax[0]] = -bk[ax[1]];
            tt[ax[1]] = bk[ax[0]];
            t[nt++] = tt;
        }
        else
        {
            vector a(bk ^ (mag(bk.x()) < 0.9 ? vector(1, 0, 0) : vector(0, 1, 0)));
            a /= mag(a);
            t[nt++] = a;
            t[nt++] = bk ^ a;
        }
        const vector k0(bk);
        for (label m = 0; m < nt; ++m)
        {
            for (const scalar sg : {1.0, -1.0})
            {
                const vector k(k0 + (sg*h)*t[m]);
                tryK(k/mag(k));
            }
        }
        if (!(best < best0))
        {
            h *= 0.5;
        }
    }
    return best;
}

} // End anonymous namespace


scalar minModeStiffness
(
    const frozenState& fs,
    const parameters& p,
    const modeSpace& modes,
    const bool exact
)
{
    const scalar EE = fs.E && fs.E;
    if (!(EE > VSMALL) || fs.st.jammed)
    {
        return GREAT;
    }
    const strainEigen es(decompose(fs.E, fs.eig, p));
    const tangentBase tb(fs, p);

    // k and u in one coordinate plane (a 2D mesh): u follows from k, and
    // dE(theta) = (-sin 2theta D1 + cos 2theta D2)/2 makes Q a 2x2 form
    label in[3], nIn = 0, nk = 0, nu = 0;
    for (label d = 0; d < 3; ++d)
    {
        nk += modes.kAxis[d];
        nu += modes.uAxis[d];
        if (modes.kAxis[d] && modes.uAxis[d])
        {
            in[nIn++] = d;
        }
    }
    if (nk == 2 && nu == 2 && nIn == 2)
    {
        const label i = in[0], j = in[1];
        vector ei(Zero), ej(Zero);
        ei[i] = 1;
        ej[j] = 1;
        const symmTensor D1(sqr(ei) - sqr(ej));
        const symmTensor D2(twoSymm(ei*ej));
        // in-plane perturbations leave the out-of-plane eigenvalue alone:
        // no kink to resolve, either branch is the tangent
        const compressiveDerivative P(es, -1);
        const symmTensor S1(tb.dSigma(P, D1));
        const symmTensor S2(tb.dSigma(P, D2));
        const scalar q11 = D1 && S1, q22 = D2 && S2;
        const scalar q12 = 0.5*((D1 && S2) + (D2 && S1));
        return 0.25*min2(q11, q22, q12);
    }

    // General: the 6x6 tangent, then the search over modes.  At a kink the
    // two branches differ only in dEc's entry along the zero eigenvector e
    // (the divided differences of the other entries agree to kinkTol):
    // dEc(-) = dEc(+) + (e.dE.e) e e, so dSigma(-) = dSigma(+) + (e.dE.e) R
    // with R the response to dEc = e e alone
    Mat6 C;
    const compressiveDerivative P(es, 1);
    symmTensor dEc[6];
    P.basisColumns(basis, weight, dEc);
    for (label b = 0; b < 6; ++b)
    {
        const symmTensor S(tb.dSigma(basis[b], dEc[b]));
        for (label a = 0; a < 6; ++a)
        {
            C[a][b] = S[a];
        }
    }
    const vector& e = es.e[es.mid];
    const symmTensor R
    (
        es.kink ? tb.dSigma(symmTensor::zero, symmTensor(sqr(e))) : symmTensor::zero
    );
    // Positive definite on traceless tensors (both branches): every mode is
    // stiff, and without exact the grid's value is returned unrefined.
    // Asked only where the grid found no negative mode
    auto positive = [&]()
    {
        if (!deviatoricPositive(C))
        {
            return false;
        }
        if (!es.kink)
        {
            return true;
        }
        Mat6 Cm;
        for (label b = 0; b < 6; ++b)
        {
            const scalar dmm = e & (basis[b] & e);
            for (label a = 0; a < 6; ++a) Cm[a][b] = C[a][b] + R[a]*dmm;
        }
        return deviatoricPositive(Cm);
    };
    const scalar best =
        searchK(acousticForm(C, es.kink, e, R), modes, exact, positive);
    return best;
}

} // End namespace shearThickeningLocal
} // End namespace Foam
