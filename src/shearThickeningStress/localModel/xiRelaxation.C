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


symmTensor advanceExactXi
(
    const symmTensor& A0,
    const scalar xi0,
    const tensor& L,
    const scalar dt,
    const parameters& p,
    scalar& xi,
    symmTensor* dAds,
    const symmTensor& sourceA,
    const scalar sourceXi
)
{
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, p, M, s);

    const symmTensor E(symm(L));
    symmTensor Ec, Ee;
    splitE(E, p.emptyAxis, Ec, Ee);
    // the direction of Ec, from its exactly scaled copy (any finite Ec)
    const symmTensor Ecs(scaled(Ec));
    const scalar magEcs = Foam::sqrt(Ecs && Ecs);
    const scalar r = xiRelaxationRate(E, p);

    // G = [[M, 0, s + sA], [r c, -r, sXi], [0, 0, 0]] dt on [a, xi, 1], with
    // c.a = -A:Ec/|Ec| (off-diagonal components count twice; 0 for Ec = 0)
    // and the constant sources sA, sXi (zero sources change no bit).
    // Its exponential has the same block form [[E, 0, e], [z, q, y], [0, 0, 1]]
    // (xi does not act on A): the algorithm of expm() (norm, degree,
    // Horner, squaring) on the blocks, so the xi row costs a 6-vector per
    // product on top of the 6x6 of the published update
    static const scalar w6[6] = {1, 2, 2, 1, 2, 1};
    Vec6 wv = {0, 0, 0, 0, 0, 0};
    if (magEcs > VSMALL)
    {
        for (label j = 0; j < 6; ++j)
        {
            wv[j] = -r*dt*w6[j]*Ecs.component(j)/magEcs;
        }
    }
    const scalar rho = -r*dt;
    const scalar sx = sourceXi*dt;

    constexpr label n = 6;
    scalar nrm = mag(rho);
    for (label j = 0; j < n; ++j)
    {
        scalar c = mag(wv[j]);
        for (label i = 0; i < n; ++i) c += mag(M[i][j]*dt);
        nrm = max(nrm, c);
    }
    {
        scalar c = mag(sx);
        for (label i = 0; i < n; ++i) c += mag((s[i] + sourceA.component(i))*dt);
        nrm = max(nrm, c);
    }
    label sq, degree;
    scalar scale;
    scalingAndDegree(nrm, sq, scale, degree);

    scalar Y[n][n], y[n], yw[n];
    const scalar yq = rho*scale;
    const scalar ys = sx*scale;
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j) Y[i][j] = M[i][j]*dt*scale;
        y[i] = (s[i] + sourceA.component(i))*dt*scale;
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

    symmTensor A(Zero);
    xi = r22*xi0 + r23;
    for (direction i = 0; i < 6; ++i)
    {
        scalar sum = r1[i];
        for (direction j = 0; j < 6; ++j) sum += R11[i][j]*A0.component(j);
        A.component(i) = sum;
        xi += r2[i]*A0.component(i);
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
