/*---------------------------------------------------------------------------*\
    shearThickeningLocal: the differential (tangent) particle viscosity
    along the current strain rate (python/shearthickening/tangent.py)
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"
#include <cmath>

namespace Foam
{
namespace shearThickeningLocal
{

scalar stiffnessSlope(const pressureState& st, const scalar xi, const parameters& p)
{
    if
    (
        p.fixedFriction || st.jammed || st.limited
     || !(st.Pi > 0) || !(st.f > 0)
    )
    {
        return 0;
    }
    const scalar w = 1 - xi/st.xiJ;
    if (!(w > 1e-100))
    {
        return 0;
    }
    // chi = chi0 w^-2, w = 1 - xi/xiJ: dchi/dxiJ = -2 chi xi/(w xiJ^2)
    const scalar dchidxiJ = -2*st.chi/w*xi/sqr(st.xiJ);
    const scalar dfdPi = st.f > 0 ? st.f*p.PiStar/sqr(st.Pi) : 0;
    return dchidxiJ*(p.xiJ2 - p.xiJ1)*dfdPi;
}


namespace
{

// B:Q_A:E for symmetric B and E without forming Q_A(B) (closureContract):
// with S = symm(A.E), twoSymm(B.A):E = 2 B:S, so
// B:Q_A:E = (-tr A/35)(tr B tr E + 2 B:E) + (tr B A:E + 4 B:S + (A:B) tr E)/7
struct closureAlong
{
    const symmTensor& A;
    scalar trA, trE, AE;
    symmTensor E, S;

    closureAlong(const symmTensor& Av, const symmTensor& Ev)
    :
        A(Av),
        trA(tr(Av)),
        trE(tr(Ev)),
        AE(Av && Ev),
        E(Ev),
        S(symm(Av & Ev))
    {}

    scalar operator()(const symmTensor& B) const
    {
        const scalar trB = tr(B);
        return
            (-trA/35.0)*(trB*trE + 2.0*(B && E))
          + (1.0/7.0)*(trB*AE + 4.0*(B && S) + (A && B)*trE);
    }
};

} // End anonymous namespace


scalar tangentViscosity
(
    const symmTensor& A,
    const symmTensor& E,
    const symmTensor& Ec,
    const pressureState& st,
    const scalar nuS,
    const parameters& p,
    const scalar maxGain,
    const symmTensor& dA,
    const scalar* xiState
)
{
    const scalar EE = E && E;
    if (!(EE > VSMALL) || st.jammed)
    {
        return 0;
    }
    const closureAlong QA(A, E);
    const scalar EcQE = QA(Ec);
    const scalar tauSecant =
        nuS*((p.alpha == 0 ? 0 : p.alpha*QA(E)) + st.chi*EcQE);

    // d/ds of nuS s [alpha E:Q(A) + chi Ec:Q(A)]
    //   = Sigma + nuS [alpha E:Q(dA) + chi Ec:Q(dA)] + nuS dchi Ec:Q(A)
    scalar dTau = tauSecant;
    const bool frozen = (dA == symmTensor::zero);
    if (!frozen)
    {
        // E:Q(dA):E and Ec:Q(dA):E without forming Q(dA)
        const closureAlong QdA(dA, E);
        dTau += nuS*(p.alpha*QdA(E) + st.chi*QdA(Ec));
    }

    const scalar magEc = Foam::sqrt(Ec && Ec);
    if (magEc > VSMALL && !st.limited)
    {
        // the regularised model's xi is a state: it does not follow dA
        const scalar xi = xiState ? *xiState : jammingCoordinate(A, Ec);
        const scalar c1 =                       // P_chi = dPi_model/dchi
            xiState ? -(nuS/3.0)*(A && Ec) : (nuS/3.0)*xi*magEc;
        const scalar CPi = stiffnessSlope(st, xi, p);

        // chi = chi0 w^-2, w = 1 - xi/xiJ: C_xi = 2 chi/(w xiJ)
        scalar dxi = 0, CXi = 0, PAdA = 0;
        if (!frozen)
        {
            dxi = xiState ? 0 : -(dA && Ec)/magEc;
            const scalar w = 1 - xi/st.xiJ;
            CXi = (w > 1e-100) ? 2*st.chi/(w*st.xiJ) : 0;
            // Pi_model = (nuS s/3)(-alpha A:E - chi A:Ec), linear in A
            PAdA = (nuS/3.0)*(-p.alpha*(dA && E) - st.chi*(dA && Ec));
        }
        const scalar rhs = st.Pi + PAdA + c1*CXi*dxi;

        scalar dchi = CXi*dxi;
        if (CPi > 0 && c1 > 0)
        {
            // gain = 1/(1 - x), x = P_chi C_Pi >= 0; capped at the fold,
            // on the middle branch and on overflow (the test catches NaN)
            const scalar den = 1 - c1*CPi;
            const scalar gain = (den > 1/maxGain) ? 1/den : maxGain;
            // C_Pi gain = (gain - 1)/P_chi: finite whatever C_Pi is
            dchi += (gain - 1)/c1*rhs;
        }
        else if (CPi > 0)
        {
            // P_chi = 0: Pi does not depend on chi (gain 1)
            dchi += CPi*rhs;
        }
        dTau += nuS*dchi*EcQE;
    }

    // Overflow next to jamming: fall back to the secant viscosity
    if (!std::isfinite(dTau))
    {
        dTau = tauSecant;
    }
    return dTau/(2*EE);
}

} // End namespace shearThickeningLocal
} // End namespace Foam
