/*---------------------------------------------------------------------------*\
    shearThickeningLocal: the regularised model's exact update of the
    microstructure and the relaxing jamming coordinate over a step with L
    frozen (python/shearthickening/microstructure.py: operatorXi,
    propagateXi)
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"

namespace Foam
{
namespace shearThickeningLocal
{

scalar xiRelaxationRate(const symmTensor& E, const parameters& p)
{
    return Foam::sqrt(2*(E && E))/p.gammaXi;
}


symmTensor advanceExactXi
(
    const symmTensor& A0,
    const scalar xi0,
    const tensor& L,
    const scalar dt,
    const parameters& p,
    scalar& xi,
    symmTensor* dAds
)
{
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, p, M, s);

    const symmTensor E(symm(L));
    symmTensor Ec, Ee;
    splitE(E, p.emptyAxis, Ec, Ee);
    const scalar magEc = Foam::sqrt(Ec && Ec);
    const scalar r = xiRelaxationRate(E, p);

    // G = [[M, 0, s], [r c, -r, 0], [0, 0, 0]] dt on [a, xi, 1], with
    // c.a = -A:Ec/|Ec| (off-diagonal components count twice); 0 for Ec = 0
    static const scalar w[6] = {1, 2, 2, 1, 2, 1};
    scalar G[64] = {0}, X[64];
    for (label i = 0; i < 6; ++i)
    {
        for (label j = 0; j < 6; ++j) G[i*8 + j] = M[i][j]*dt;
        G[i*8 + 7] = s[i]*dt;
    }
    if (magEc > VSMALL)
    {
        for (label j = 0; j < 6; ++j)
        {
            G[6*8 + j] = -r*dt*w[j]*Ec.component(j)/magEc;
        }
    }
    G[6*8 + 6] = -r*dt;
    expm(G, X, 8);

    scalar x0[8];
    for (label j = 0; j < 6; ++j) x0[j] = A0.component(j);
    x0[6] = xi0;
    x0[7] = 1;
    symmTensor A(Zero);
    for (direction i = 0; i < 6; ++i)
    {
        scalar sum = 0;
        for (label j = 0; j < 8; ++j) sum += X[i*8 + j]*x0[j];
        A.component(i) = sum;
    }
    xi = 0;
    for (label j = 0; j < 8; ++j) xi += X[6*8 + j]*x0[j];

    if (dAds)
    {
        // A does not depend on xi: as advanceExact, dt (M A + s)
        for (direction i = 0; i < 6; ++i)
        {
            scalar sum = s[i];
            for (direction j = 0; j < 6; ++j) sum += M[i][j]*A.component(j);
            dAds->component(i) = dt*sum;
        }
    }
    return A;
}

} // End namespace shearThickeningLocal
} // End namespace Foam
