/*---------------------------------------------------------------------------*\
    shearThickeningLocal: the closure and the jamming functions
    (python/shearthickening/local.py), inline: the pressure solve
    evaluates them at every step of its root search
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace shearThickeningLocal
{

// * * * * * * * * * * * * * * * * * Closure  * * * * * * * * * * * * * * * //

inline symmTensor closureContract(const symmTensor& B, const symmTensor& A)
{
    const scalar trA = tr(A);
    const scalar trB = tr(B);
    return
        (-trA/35.0)*(trB*symmTensor::I + 2.0*B)
      + (1.0/7.0)*(trB*A + 2.0*twoSymm(B & A) + (A && B)*symmTensor::I);
}


// * * * * * * * * * * * * * * * Jamming functions  * * * * * * * * * * * * //

inline scalar jammingCoordinate(const symmTensor& A, const symmTensor& Ec)
{
    const scalar magEc = Foam::sqrt(Ec && Ec);
    if (magEc <= VSMALL)
    {
        return 0;
    }
    return -(A && Ec)/magEc;
}


inline scalar frictionFraction(const scalar Pi, const scalar PiStar)
{
    return Pi > 0 ? Foam::exp(-PiStar/Pi) : 0;
}


inline scalar jammingPoint(const scalar f, const parameters& p)
{
    return (1 - f)*p.xiJ1 + f*p.xiJ2;
}


inline scalar contactStiffness(const scalar xi, const scalar xiJ, const scalar chi0)
{
    const scalar w = 1 - xi/xiJ;
    // w below 1e-100 would overflow chi: treat as jammed
    if (!(w > 1e-100))
    {
        return jammedChi;
    }
    return chi0/sqr(w);
}


inline scalar cappedStiffness(const scalar xi, const scalar xiJ, const parameters& p)
{
    const scalar chi = contactStiffness(xi, xiJ, p.chi0);
    return p.limit ? min(chi, p.chiMax) : chi;
}

} // End namespace shearThickeningLocal
} // End namespace Foam
