/*---------------------------------------------------------------------------*\
    shearThickeningLocal: the scaling and Taylor degree shared by expm()
    (dense.C) and the augmented exponential of the exact update
    (microstructure.C)
\*---------------------------------------------------------------------------*/

#ifndef shearThickeningLocalDenseI_H
#define shearThickeningLocalDenseI_H

#include "shearThickeningLocal.H"
#include "error.H"

namespace Foam
{
namespace shearThickeningLocal
{

// Scaling and squaring: sq halvings bring the 1-norm nrm to <= 0.5 (as
// many as needed: a strain of 1e18 in one step takes 66), scale = 2^-sq.  Taylor degree from the scaled norm: the
// smallest m whose first neglected term nrm^(m+1)/(m+1)! is below 1e-16
// (at most 12); small strain steps need far fewer products
inline void scalingAndDegree(scalar nrm, label& sq, scalar& scale, label& degree)
{
    if (!(nrm < VGREAT))
    {
        FatalErrorInFunction
            << "Matrix exponential of a matrix of norm " << nrm
            << " (not finite or beyond " << VGREAT << ")" << exit(FatalError);
    }
    sq = 0;
    while (nrm > 0.5)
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


// The exponential applied to one vector, exp(X) v, as m steps of the
// Taylor polynomial of exp(X/m) applied to the vector (a product costs
// n^2 multiply-adds on a vector against n^3 on a matrix; Horner, or
// summed forward to the term where the remainder falls below round-off,
// expmAugmented6Apply, never beyond this degree).  m =
// ceil(nrm/1.5) keeps each step's norm theta <= 1.5 (the sum's largest term
// is then below e^1.5 = 4.5 times the result's, a round-off of a few eps);
// the degree is the smallest d whose first neglected term
// theta^(d+1)/(d+1)! is below 1e-16 (20 at theta 1.5).  Returns false where
// m steps would cost more than scaling and squaring the matrix (nrm >
// maxVectorNorm): the caller then forms the exponential
static const scalar maxVectorNorm = 4.5;

inline bool substepsAndDegree(const scalar nrm, label& m, label& degree)
{
    if (!(nrm <= maxVectorNorm))
    {
        return false;
    }
    m = 1;
    while (1.5*m < nrm)
    {
        ++m;
    }
    const scalar theta = nrm/m;
    degree = 1;
    scalar term = theta*theta/2;
    while (term > 1e-16 && degree < 20)
    {
        ++degree;
        term *= theta/(degree + 1);
    }
    return true;
}

// Whether the series of exp(X) v summed forward can stop before term k:
// after term t_(k-1), |t_(k-1+i)| <= |t_(k-1)| theta^i/k^i (1-norms, theta =
// |X|_1 < k), so the rest is at most |t_(k-1)| theta/(k - theta); below a
// tenth of the unit round-off of |v|_1 (size) it changes nothing
inline bool seriesConverged
(
    const scalar tPrev,
    const scalar theta,
    const scalar size,
    const label k
)
{
    return tPrev*theta <= 1e-17*size*(k - theta);
}

} // End namespace shearThickeningLocal
} // End namespace Foam

#endif
