/*---------------------------------------------------------------------------*\
    shearThickeningLocal: small dense linear algebra (expm for n <= 8, LU
    for n <= 7): the matrix exponential and the LU solve (the augmented 6x6
    exponential of the exact update is in microstructure.C)
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"
#include "denseI.H"
#include "Swap.H"

namespace Foam
{
namespace shearThickeningLocal
{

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

    scalar Y[64], R[64], T[64];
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

} // End namespace shearThickeningLocal
} // End namespace Foam
