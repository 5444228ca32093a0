/*---------------------------------------------------------------------------*\
    shearThickeningLocal: eigen-split of E and the particle stress
    (python/shearthickening/local.py).  The closure and the jamming
    functions are inline, in localI.H.
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"

namespace Foam
{
namespace shearThickeningLocal
{

// * * * * * * * * * * * * * * * Eigen-split of E  * * * * * * * * * * * * //

void eigenDecompose(const symmTensor& E, scalar lambda[3], tensor& V)
{
    // A tiny or huge E: decompose the exactly scaled copy (the squares
    // below would under- or overflow), then scale the eigenvalues back
    const int e = scaleExponent(E);
    if (e != 0)
    {
        eigenDecompose(ldexp(E, -e), lambda, V);
        for (label k = 0; k < 3; ++k)
        {
            lambda[k] = std::ldexp(lambda[k], e);
        }
        return;
    }

    // Cyclic Jacobi: each rotation zeroes one off-diagonal entry; converges
    // quadratically and handles repeated eigenvalues without special cases
    scalar a[3][3] =
    {
        {E.xx(), E.xy(), E.xz()},
        {E.xy(), E.yy(), E.yz()},
        {E.xz(), E.yz(), E.zz()}
    };
    scalar v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

    for (label sweep = 0; sweep < 50; ++sweep)
    {
        const scalar off = sqr(a[0][1]) + sqr(a[0][2]) + sqr(a[1][2]);
        const scalar diag = sqr(a[0][0]) + sqr(a[1][1]) + sqr(a[2][2]);
        if (off == 0 || off < 1e-34*diag)
        {
            break;
        }
        for (label p = 0; p < 2; ++p)
        {
            for (label q = p + 1; q < 3; ++q)
            {
                const scalar apq = a[p][q];
                if (apq == 0)
                {
                    continue;
                }
                // t = tan of the rotation, the smaller root of
                // t^2 + 2 theta t - 1 = 0, theta = d/(2 apq), in a form
                // with one division (E is scaled: d^2 cannot overflow).
                // A rotation of round-off size (the later ones in simple
                // shear) skips the square roots that would return |d| and
                // 1 (sqrt of a rounded square is exact in binary floating
                // point): the same t and c
                const scalar d = a[q][q] - a[p][p];
                const scalar d2 = sqr(d);
                const scalar r2 = d2 + 4*sqr(apq);
                const scalar t =
                    d == 0 ? 1
                  : r2 == d2 ? apq/d
                  : (d > 0 ? 2 : -2)*apq/(mag(d) + Foam::sqrt(r2));
                const scalar tt = sqr(t) + 1;
                const scalar c = (tt == 1) ? 1 : 1.0/Foam::sqrt(tt);
                const scalar s = t*c;

                // a <- J^T a J on rows/columns p, q: the columns, then the
                // rows.  a stays exactly symmetric, so the third row's new
                // entries are its column's (the same products) and of the
                // (p, q) block only the diagonal is needed (the off-diagonal
                // is set to zero)
                const label r = 3 - p - q;
                const scalar app = a[p][p], aqq = a[q][q];
                const scalar cpp = c*app - s*apq, cpq = s*app + c*apq;
                const scalar cqp = c*apq - s*aqq, cqq = s*apq + c*aqq;
                const scalar arp = a[r][p], arq = a[r][q];
                a[r][p] = a[p][r] = c*arp - s*arq;
                a[r][q] = a[q][r] = s*arp + c*arq;
                a[p][p] = c*cpp - s*cqp;
                a[q][q] = s*cpq + c*cqq;
                a[p][q] = a[q][p] = 0;
                for (label k = 0; k < 3; ++k)
                {
                    const scalar vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c*vkp - s*vkq;
                    v[k][q] = s*vkp + c*vkq;
                }
            }
        }
    }

    for (label k = 0; k < 3; ++k)
    {
        lambda[k] = a[k][k];
        for (label i = 0; i < 3; ++i)
        {
            V(k, i) = v[i][k];
        }
    }
}


namespace
{

// E's decomposition into ev (the caller's to keep, or its own scratch)
inline const eigenPairs& decomposeInto(const symmTensor& E, eigenPairs& ev)
{
    eigenDecompose(E, ev.lambda, ev.V);
    ev.valid = true;
    return ev;
}

} // End anonymous namespace


void splitE(const symmTensor& E, symmTensor& Ec, symmTensor& Ee, eigenPairs* eig)
{
    eigenPairs local;
    const eigenPairs& ev = decomposeInto(E, eig ? *eig : local);
    const scalar* lambda = ev.lambda;
    const tensor& V = ev.V;
    Ec = Zero;
    Ee = Zero;
    for (label k = 0; k < 3; ++k)
    {
        const symmTensor ee(sqr(vector(V(k, 0), V(k, 1), V(k, 2))));
        if (lambda[k] < 0)
        {
            Ec += lambda[k]*ee;
        }
        else if (lambda[k] > 0)
        {
            Ee += lambda[k]*ee;
        }
    }
}


void splitE
(
    const symmTensor& E,
    const label emptyAxis,
    symmTensor& Ec,
    symmTensor& Ee,
    eigenPairs* eig
)
{
    if (emptyAxis < 0)
    {
        splitE(E, Ec, Ee, eig);
        return;
    }
    // A tiny or huge E: split the exactly scaled copy (the projector below
    // divides by squares that would under- or overflow), then scale back
    // (a decomposition of the copy is not E's: none is kept)
    const int e = scaleExponent(E);
    if (e != 0)
    {
        splitE(ldexp(E, -e), emptyAxis, Ec, Ee);
        Ec = ldexp(Ec, e);
        Ee = ldexp(Ee, e);
        return;
    }
    // In-plane axes i < j; the coupling to the empty axis k must vanish
    // (it does on a 2D mesh: no gradient along k, no velocity along k)
    static const direction s[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    const label k = emptyAxis;
    const label i = (k == 0) ? 1 : 0;
    const label j = (k == 2) ? 1 : 2;
    if (E[s[i][k]] != 0 || E[s[j][k]] != 0)
    {
        splitE(E, Ec, Ee, eig);
        return;
    }
    // Eigenvalues m +- r of the block [[a b] [b c]]; projector P on the
    // eigenvector of m + r from v = (m + r - c, b) (a >= c) or (b, m + r - a),
    // whose norm is >= r: no trigonometry, one square root
    const scalar a = E[s[i][i]], b = E[s[i][j]], c = E[s[j][j]];
    const scalar m = 0.5*(a + c);
    const scalar r = Foam::sqrt(sqr(0.5*(a - c)) + sqr(b));
    scalar Pii = 1, Pij = 0, Pjj = 0;
    if (r > 0)
    {
        const scalar v0 = (a >= c) ? m + r - c : b;
        const scalar v1 = (a >= c) ? b : m + r - a;
        const scalar inv = 1/(sqr(v0) + sqr(v1));
        Pii = v0*v0*inv;
        Pij = v0*v1*inv;
        Pjj = v1*v1*inv;
    }
    Ec = Zero;
    Ee = Zero;
    auto add = [&](const scalar lam, const scalar pii, const scalar pij, const scalar pjj)
    {
        symmTensor& T = (lam < 0) ? Ec : Ee;
        T[s[i][i]] += lam*pii;
        T[s[i][j]] += lam*pij;
        T[s[j][j]] += lam*pjj;
    };
    add(m + r, Pii, Pij, Pjj);
    add(m - r, 1 - Pii, -Pij, 1 - Pjj);
    const scalar lamK = E[s[k][k]];
    (lamK < 0 ? Ec : Ee)[s[k][k]] += lamK;
}


void splitE
(
    const symmTensor& E,
    const parameters& p,
    symmTensor& Ec,
    symmTensor& Ee,
    eigenPairs* eig
)
{
    if (!(p.splitWidth > 0))
    {
        splitE(E, p.emptyAxis, Ec, Ee, eig);
        return;
    }
    // g is homogeneous of degree one in (lambda, delta): the eigenvalues of
    // any finite E (eigenDecompose scales) and |E| (magnitude) suffice
    eigenPairs local;
    const eigenPairs& ev = decomposeInto(E, eig ? *eig : local);
    const scalar* lambda = ev.lambda;
    const tensor& V = ev.V;
    const scalar delta = p.splitWidth*magnitude(E);
    Ec = Zero;
    Ee = Zero;
    if (!(delta > 0))
    {
        return;
    }
    for (label k = 0; k < 3; ++k)
    {
        const symmTensor ee(sqr(vector(V(k, 0), V(k, 1), V(k, 2))));
        const scalar g = 0.5*lambda[k]*(1 - Foam::tanh(lambda[k]/delta));
        Ec += g*ee;
        Ee += (lambda[k] - g)*ee;
    }
}


// * * * * * * * * * * * * * * * * * Stress  * * * * * * * * * * * * * * * //

symmTensor particleStress
(
    const symmTensor& A,
    const symmTensor& E,
    const symmTensor& Ec,
    const scalar chi,
    const scalar nuS,
    const parameters& p
)
{
    // closureContract is linear in B: one contraction of alpha E + chi Ec
    return nuS*closureContract(p.alpha*E + chi*Ec, A);
}


scalar particlePressure
(
    const symmTensor& A,
    const symmTensor& E,
    const scalar xi,
    const scalar magEc,
    const scalar chi,
    const scalar nuS,
    const parameters& p
)
{
    return (nuS/3.0)*(-p.alpha*(A && E) + chi*xi*magEc);
}

} // End namespace shearThickeningLocal
} // End namespace Foam
