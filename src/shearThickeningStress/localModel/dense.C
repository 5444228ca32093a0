/*---------------------------------------------------------------------------*\
    shearThickeningLocal: small dense linear algebra (n <= 7): the matrix
    exponential, its augmented 6x6 form for the exact update, LU solve
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"
#include "Swap.H"

namespace Foam
{
namespace shearThickeningLocal
{

namespace
{

// Scaling and squaring: sq halvings bring the 1-norm nrm to <= 0.5 (at
// most 60), scale = 2^-sq.  Taylor degree from the scaled norm: the
// smallest m whose first neglected term nrm^(m+1)/(m+1)! is below 1e-16
// (at most 12); small strain steps need far fewer products
void scalingAndDegree(scalar nrm, label& sq, scalar& scale, label& degree)
{
    sq = 0;
    while (nrm > 0.5 && sq < 60)
    {
        nrm *= 0.5;
        ++sq;
    }
    scale = Foam::pow(2.0, -sq);

    degree = 1;
    scalar term = nrm*nrm/2;
    while (term > 1e-16 && degree < 12)
    {
        ++degree;
        term *= nrm/(degree + 1);
    }
}

} // End anonymous namespace


void expm(const scalar* X, scalar* expX, const label n)
{
    // 1-norm for the scaling
    scalar nrm = 0;
    for (label j = 0; j < n; ++j)
    {
        scalar c = 0;
        for (label i = 0; i < n; ++i)
        {
            c += mag(X[i*n + j]);
        }
        nrm = max(nrm, c);
    }
    label sq, degree;
    scalar scale;
    scalingAndDegree(nrm, sq, scale, degree);

    scalar Y[49], R[49], T[49];
    for (label k = 0; k < n*n; ++k)
    {
        Y[k] = X[k]*scale;
    }

    // Horner: R = I + Y/1 (I + Y/2 (... (I + Y/m))) from the inside
    for (label k = 0; k < n*n; ++k)
    {
        R[k] = (k % (n + 1) == 0) ? 1 : 0;
    }
    for (label deg = degree; deg >= 1; --deg)
    {
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j)
            {
                scalar sum = 0;
                for (label k = 0; k < n; ++k)
                {
                    sum += Y[i*n + k]*R[k*n + j];
                }
                T[i*n + j] = sum/deg + (i == j ? 1 : 0);
            }
        }
        for (label k = 0; k < n*n; ++k)
        {
            R[k] = T[k];
        }
    }

    for (label q = 0; q < sq; ++q)
    {
        for (label i = 0; i < n; ++i)
        {
            for (label j = 0; j < n; ++j)
            {
                scalar sum = 0;
                for (label k = 0; k < n; ++k)
                {
                    sum += R[i*n + k]*R[k*n + j];
                }
                T[i*n + j] = sum;
            }
        }
        for (label k = 0; k < n*n; ++k)
        {
            R[k] = T[k];
        }
    }

    for (label k = 0; k < n*n; ++k)
    {
        expX[k] = R[k];
    }
}


bool solveDense(const scalar* a, const scalar* b, scalar* x, const label n)
{
    scalar m[49], r[7];
    for (label k = 0; k < n*n; ++k) m[k] = a[k];
    for (label k = 0; k < n; ++k) r[k] = b[k];

    scalar amax = 0;
    for (label k = 0; k < n*n; ++k) amax = max(amax, mag(m[k]));

    for (label c = 0; c < n; ++c)
    {
        label piv = c;
        for (label i = c + 1; i < n; ++i)
        {
            if (mag(m[i*n + c]) > mag(m[piv*n + c])) piv = i;
        }
        if (!(mag(m[piv*n + c]) > 1e-14*amax))
        {
            return false;
        }
        if (piv != c)
        {
            for (label j = 0; j < n; ++j)
            {
                Swap(m[c*n + j], m[piv*n + j]);
            }
            Swap(r[c], r[piv]);
        }
        for (label i = c + 1; i < n; ++i)
        {
            const scalar fct = m[i*n + c]/m[c*n + c];
            if (fct == 0) continue;
            for (label j = c; j < n; ++j)
            {
                m[i*n + j] -= fct*m[c*n + j];
            }
            r[i] -= fct*r[c];
        }
    }
    for (label i = n - 1; i >= 0; --i)
    {
        scalar sum = r[i];
        for (label j = i + 1; j < n; ++j) sum -= m[i*n + j]*x[j];
        x[i] = sum/m[i*n + i];
    }
    return true;
}


// exp([[X, x], [0, 0]]) = [[R, r], [0, 1]] for a 6x6 X: the 7x7 algorithm
// of expm() (same norm, degree, Horner and squaring, same summation order)
// on the blocks, skipping the zero last row; results are identical to
// expm(.., 7) bit for bit at about 60% of its products
void expmAugmented6(const Mat6& X, const Vec6& x, Mat6& R, Vec6& r)
{
    constexpr label n = 6;
    scalar nrm = 0;
    for (label j = 0; j < n; ++j)
    {
        scalar c = 0;
        for (label i = 0; i < n; ++i) c += mag(X[i][j]);
        nrm = max(nrm, c);
    }
    {
        scalar c = 0;
        for (label i = 0; i < n; ++i) c += mag(x[i]);
        nrm = max(nrm, c);
    }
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

} // End namespace shearThickeningLocal
} // End namespace Foam
