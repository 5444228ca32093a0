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


// * * * * * * * * * * * * * * * Exact scaling  * * * * * * * * * * * * * //

// Squares of components below 1e-154 underflow and above 1e+154 overflow:
// the split and the directions of such a tensor are computed from a copy
// scaled by a power of two, which is exact.  Within [1e-100, 1e+100] the
// tensor is used as it is, so ordinary gradients keep every bit.
inline int scaleExponent(const symmTensor& T)
{
    const scalar m = cmptMax(cmptMag(T));
    if (!(m > 0) || (m > 1e-100 && m < 1e100) || !std::isfinite(m))
    {
        return 0;
    }
    int e;
    std::frexp(m, &e);
    return e;
}


inline symmTensor ldexp(const symmTensor& T, const int e)
{
    symmTensor R;
    for (direction i = 0; i < symmTensor::nComponents; ++i)
    {
        R[i] = std::ldexp(T[i], e);
    }
    return R;
}


//- T, or T/2^e with components of order one where its squares would
//  under- or overflow: ratios and directions are those of T
inline symmTensor scaled(const symmTensor& T)
{
    const int e = scaleExponent(T);
    return e == 0 ? T : ldexp(T, -e);
}


//- sqrt(T:T) for any finite T
inline scalar magnitude(const symmTensor& T)
{
    const int e = scaleExponent(T);
    if (e == 0)
    {
        return Foam::sqrt(T && T);
    }
    const symmTensor S(ldexp(T, -e));
    return std::ldexp(Foam::sqrt(S && S), e);
}


// * * * * * * * * * * * * * * * Jamming functions  * * * * * * * * * * * * //

inline scalar jammingCoordinate(const symmTensor& A, const symmTensor& Ec)
{
    // xi depends on the direction of Ec only
    const symmTensor S(scaled(Ec));
    const scalar magS = Foam::sqrt(S && S);
    if (magS <= VSMALL)
    {
        return 0;
    }
    return -(A && S)/magS;
}


inline symmTensor jammingWeights(const symmTensor& Ec, const parameters& p)
{
    const symmTensor S(scaled(Ec));
    if (p.quadraticXi)
    {
        const scalar sqrS = S && S;
        return sqrS > VSMALL ? innerSqr(S)/sqrS : symmTensor::zero;
    }
    const scalar magS = Foam::sqrt(S && S);
    return magS > VSMALL ? -S/magS : symmTensor::zero;
}


inline scalar jammingCoordinate
(
    const symmTensor& A,
    const symmTensor& Ec,
    const parameters& p
)
{
    // the published xi by its own lines, bit for bit
    return p.quadraticXi ? (A && jammingWeights(Ec, p)) : jammingCoordinate(A, Ec);
}


inline scalar frictionFraction(const scalar Pi, const scalar PiStar)
{
    // exp(-746) is zero in double precision; the bound also keeps
    // PiStar/Pi from overflowing for a tiny (denormal) Pi
    return Pi > PiStar/746 && Pi > 0 ? Foam::exp(-PiStar/Pi) : 0;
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
