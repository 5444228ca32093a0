#include "shearThickeningLocal.H"
#include "error.H"
#include <cmath>

namespace Foam
{
namespace shearThickeningLocal
{

// * * * * * * * * * * * * * * * Closure, kinematics  * * * * * * * * * * * //

symmTensor closureContract(const symmTensor& B, const symmTensor& A)
{
    const scalar trA = tr(A);
    const scalar trB = tr(B);
    return
        (-trA/35.0)*(trB*symmTensor::I + 2.0*B)
      + (1.0/7.0)*(trB*A + 2.0*twoSymm(B & A) + (A && B)*symmTensor::I);
}


void splitE(const symmTensor& E, symmTensor& Ec, symmTensor& Ee)
{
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
                const scalar theta = (a[q][q] - a[p][p])/(2.0*apq);
                scalar t;
                if (mag(theta) > 1e150)
                {
                    t = 0.5/theta;
                }
                else
                {
                    t = sign(theta)/(mag(theta) + Foam::sqrt(sqr(theta) + 1));
                }
                const scalar c = 1.0/Foam::sqrt(sqr(t) + 1);
                const scalar s = t*c;

                // a <- J^T a J on rows/columns p, q
                for (label k = 0; k < 3; ++k)
                {
                    const scalar akp = a[k][p], akq = a[k][q];
                    a[k][p] = c*akp - s*akq;
                    a[k][q] = s*akp + c*akq;
                }
                for (label k = 0; k < 3; ++k)
                {
                    const scalar apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c*apk - s*aqk;
                    a[q][k] = s*apk + c*aqk;
                }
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

    Ec = Zero;
    Ee = Zero;
    for (label k = 0; k < 3; ++k)
    {
        const vector e(v[0][k], v[1][k], v[2][k]);
        const symmTensor ee(sqr(e));
        if (a[k][k] < 0)
        {
            Ec += a[k][k]*ee;
        }
        else if (a[k][k] > 0)
        {
            Ee += a[k][k]*ee;
        }
    }
}


void splitE
(
    const symmTensor& E,
    const label emptyAxis,
    symmTensor& Ec,
    symmTensor& Ee
)
{
    if (emptyAxis < 0)
    {
        splitE(E, Ec, Ee);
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
        splitE(E, Ec, Ee);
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


scalar jammingCoordinate(const symmTensor& A, const symmTensor& Ec)
{
    const scalar magEc = Foam::sqrt(Ec && Ec);
    if (magEc <= VSMALL)
    {
        return 0;
    }
    return -(A && Ec)/magEc;
}


scalar frictionFraction(const scalar Pi, const scalar PiStar)
{
    return Pi > 0 ? Foam::exp(-PiStar/Pi) : 0;
}


scalar jammingPoint(const scalar f, const parameters& p)
{
    return (1 - f)*p.xiJ1 + f*p.xiJ2;
}


scalar contactStiffness(const scalar xi, const scalar xiJ, const scalar chi0)
{
    const scalar w = 1 - xi/xiJ;
    // w below 1e-100 would overflow chi: treat as jammed
    if (!(w > 1e-100))
    {
        return jammedChi;
    }
    return chi0/sqr(w);
}


scalar cappedStiffness(const scalar xi, const scalar xiJ, const parameters& p)
{
    const scalar chi = contactStiffness(xi, xiJ, p.chi0);
    return p.limit ? min(chi, p.chiMax) : chi;
}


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
    // alpha = 0: no lubrication term, one closure contraction fewer
    if (p.alpha == 0)
    {
        return nuS*chi*closureContract(Ec, A);
    }
    return nuS*(p.alpha*closureContract(E, A) + chi*closureContract(Ec, A));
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


// * * * * * * * * * * * * * * Particle pressure solve * * * * * * * * * * * //

namespace
{

// G(Pi) = Pi - Pi_model(f(Pi)) = Pi - c0 - c1 chi(f(Pi)), c1 > 0
struct pressureFunction
{
    scalar c0, c1, xi;
    const parameters& p;

    // value of G; jammed (chi infinite) returns a negative sentinel
    scalar G(const scalar Pi, bool& jammed) const
    {
        const scalar chi =
            cappedStiffness(xi, jammingPoint(frictionFraction(Pi, p.PiStar), p), p);
        jammed = (chi >= jammedChi);
        return jammed ? -1 : Pi - c0 - c1*chi;
    }

    // dG/du with u = ln Pi (Pi > 0)
    scalar dGdu(const scalar Pi) const
    {
        const scalar f = frictionFraction(Pi, p.PiStar);
        const scalar xiJ = jammingPoint(f, p);
        const scalar chi = contactStiffness(xi, xiJ, p.chi0);
        scalar dPmdPi = 0;
        if (chi < jammedChi && !(p.limit && chi > p.chiMax))
        {
            const scalar w = 1 - xi/xiJ;
            const scalar dchidxiJ = -2*chi/w*xi/sqr(xiJ);
            const scalar dfdPi = f*p.PiStar/sqr(Pi);
            dPmdPi = c1*dchidxiJ*(p.xiJ2 - p.xiJ1)*dfdPi;
        }
        return Pi*(1 - dPmdPi);
    }

    // signed test value at u (jammed counts as negative)
    scalar Gu(const scalar u) const
    {
        bool j;
        return G(Foam::exp(u), j);
    }

    // Root in [ua, ub] (sign change) by Newton safeguarded with bisection
    scalar root(scalar ua, scalar ub, scalar ga) const
    {
        scalar u = 0.5*(ua + ub);
        for (label iter = 0; iter < 200; ++iter)
        {
            bool jam;
            const scalar Pi = Foam::exp(u);
            const scalar g = G(Pi, jam);
            if (g == 0)
            {
                return u;
            }
            if ((g < 0) == (ga < 0))
            {
                ua = u;
                ga = g;
            }
            else
            {
                ub = u;
            }
            if (mag(ub - ua) < 1e-14*max(1, mag(u)))
            {
                break;
            }
            scalar uNew = 0.5*(ua + ub);
            if (!jam)
            {
                const scalar d = dGdu(Pi);
                if (d != 0)
                {
                    const scalar uN = u - g/d;
                    if ((uN - ua)*(uN - ub) < 0)
                    {
                        uNew = uN;
                        if (mag(uN - u) < 1e-15*max(1, mag(u)))
                        {
                            return uN;
                        }
                    }
                }
            }
            u = uNew;
        }
        return u;
    }
};

} // End anonymous namespace


pressureState solvePressure
(
    const symmTensor& A,
    const symmTensor& E,
    const symmTensor& Ec,
    const scalar nuS,
    const scalar PiPrev,
    const bool havePrev,
    const parameters& p
)
{
    pressureState st{0, 0, p.xiJ1, p.chi0, false, false};

    const scalar magEc = Foam::sqrt(Ec && Ec);
    const scalar xi = jammingCoordinate(A, Ec);
    const scalar c0 = (p.alpha == 0) ? 0 : -(nuS/3.0)*p.alpha*(A && E);
    const scalar c1 = (nuS/3.0)*xi*magEc;

    // Fixed friction: chi does not depend on Pi, Pi_model is explicit
    if (p.fixedFriction)
    {
        st.f = p.fFixed;
        st.xiJ = jammingPoint(st.f, p);
        const scalar raw = contactStiffness(xi, st.xiJ, p.chi0);
        st.chi = p.limit ? min(raw, p.chiMax) : raw;
        st.limited = p.limit && raw > p.chiMax;
        st.jammed = st.chi >= jammedChi;
        st.Pi = st.jammed ? c0 : c0 + c1*st.chi;
        return st;
    }

    auto finish = [&](const scalar Pi)
    {
        st.Pi = Pi;
        st.f = frictionFraction(Pi, p.PiStar);
        st.xiJ = jammingPoint(st.f, p);
        const scalar raw = contactStiffness(xi, st.xiJ, p.chi0);
        st.chi = p.limit ? min(raw, p.chiMax) : raw;
        st.limited = p.limit && raw > p.chiMax;
        st.jammed = st.chi >= jammedChi;
        return st;
    };

    // No contact contribution (no compression or xi = 0): Pi = c0 exactly
    if (c1 == 0)
    {
        return finish(c0);
    }

    const scalar chiAt0 = cappedStiffness(xi, p.xiJ1, p);
    const scalar chiAt1 = cappedStiffness(xi, p.xiJ2, p);

    // xi < 0 is unphysical (A not positive) but handled: G is then
    // monotone increasing, one root between the f = 0 and f = 1 values
    if (c1 < 0)
    {
        scalar a = min(c0 + c1*chiAt0, c0 + c1*chiAt1);
        scalar b = max(c0 + c1*chiAt0, c0 + c1*chiAt1);
        bool j;
        pressureFunction pf{c0, c1, xi, p};
        for (label i = 0; i < 200 && b - a > 1e-15*max(mag(a), mag(b)); ++i)
        {
            const scalar m = 0.5*(a + b);
            (pf.G(m, j) < 0 ? a : b) = m;
        }
        return finish(0.5*(a + b));
    }

    if (chiAt0 >= jammedChi)
    {
        // Jammed even without friction (xi >= xiJ1)
        finish(0);
        st.jammed = true;
        return st;
    }

    const scalar Pm0 = c0 + c1*chiAt0;
    const bool nonPositiveRoot = (Pm0 <= 0);

    // Bracket for positive roots in u = ln Pi
    scalar PiHi;
    if (chiAt1 < jammedChi)
    {
        // G(Pm1) >= 0 exactly; the margin keeps it so after rounding
        PiHi = (c0 + c1*chiAt1)*(1 + 1e-10);
    }
    else
    {
        // chi diverges at f = fmax < 1: Pi_jam = -PiStar/ln(fmax)
        const scalar fmax =
            min((p.xiJ1 - xi)/(p.xiJ1 - p.xiJ2), 1 - 1e-15);
        PiHi = -p.PiStar/Foam::log(fmax);
    }
    // G < 0 strictly below Pm0 > 0 (the margin survives rounding); for
    // Pm0 <= 0, G > 0 wherever f(Pi) is negligible
    const scalar PiLo = (Pm0 > 0) ? Pm0*(1 - 1e-10) : 1e-3*p.PiStar;

    pressureFunction pf{c0, c1, xi, p};
    bool haveBracket = (PiHi > PiLo);
    const scalar uLo = haveBracket ? Foam::log(PiLo) : 0;
    const scalar uHi = haveBracket ? Foam::log(PiHi) : 0;

    if (haveBracket && havePrev && PiPrev > 0)
    {
        // Nearest root: expand symmetric steps around ln PiPrev
        const scalar u0 = min(max(Foam::log(PiPrev), uLo), uHi);
        const scalar g0 = pf.Gu(u0);
        if (g0 == 0)
        {
            return finish(Foam::exp(u0));
        }
        scalar uUp = u0, gUp = g0, uDn = u0, gDn = g0;
        scalar h = 1e-4;
        while (uUp < uHi || uDn > uLo)
        {
            scalar rootUp = -1, rootDn = -1;
            bool foundUp = false, foundDn = false;
            if (uUp < uHi)
            {
                const scalar u1 = min(uUp + h, uHi);
                const scalar g1 = pf.Gu(u1);
                if ((g1 < 0) != (gUp < 0) || g1 == 0)
                {
                    rootUp = pf.root(uUp, u1, gUp);
                    foundUp = true;
                }
                uUp = u1;
                gUp = g1;
            }
            if (uDn > uLo)
            {
                const scalar u1 = max(uDn - h, uLo);
                const scalar g1 = pf.Gu(u1);
                if ((g1 < 0) != (gDn < 0) || g1 == 0)
                {
                    rootDn = pf.root(u1, uDn, g1);
                    foundDn = true;
                }
                uDn = u1;
                gDn = g1;
            }
            if (foundUp || foundDn)
            {
                scalar u;
                if (foundUp && foundDn)
                {
                    u = (rootUp - u0 <= u0 - rootDn) ? rootUp : rootDn;
                }
                else
                {
                    u = foundUp ? rootUp : rootDn;
                }
                return finish(Foam::exp(u));
            }
            // growing steps find a far root fast; the cap (1 % in Pi) keeps
            // two roots near the fold of an S-curve from sharing one step
            h = min(2*h, 0.01);
        }
        // No positive root: fall through to the non-positive one
    }
    else if (!nonPositiveRoot && haveBracket)
    {
        // Smallest positive root: scan upwards from PiLo
        const label n = 200;
        scalar ua = uLo, ga = pf.Gu(uLo);
        if (ga == 0)
        {
            return finish(PiLo);
        }
        for (label i = 1; i <= n; ++i)
        {
            const scalar ub = uLo + (uHi - uLo)*i/n;
            const scalar gb = pf.Gu(ub);
            if ((gb < 0) != (ga < 0) || gb == 0)
            {
                return finish(Foam::exp(pf.root(ua, ub, ga)));
            }
            ua = ub;
            ga = gb;
        }
    }

    if (nonPositiveRoot)
    {
        return finish(Pm0);
    }

    // No root with finite chi: shear jammed
    finish(PiHi);
    st.jammed = true;
    return st;
}


// * * * * * * * * * * * * * * Tangent viscosity * * * * * * * * * * * * * //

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
    const scalar dfdPi = st.f*p.PiStar/sqr(st.Pi);
    return dchidxiJ*(p.xiJ2 - p.xiJ1)*dfdPi;
}


scalar tangentViscosity
(
    const symmTensor& A,
    const symmTensor& E,
    const symmTensor& Ec,
    const pressureState& st,
    const scalar nuS,
    const parameters& p,
    const scalar maxGain,
    const symmTensor& dA
)
{
    const scalar EE = E && E;
    if (!(EE > VSMALL) || st.jammed)
    {
        return 0;
    }
    const symmTensor EcQ(closureContract(Ec, A));
    const scalar EcQE = EcQ && E;
    const scalar tauSecant =
        nuS*((p.alpha == 0 ? 0 : p.alpha*(closureContract(E, A) && E)) + st.chi*EcQE);

    // d/ds of nuS s [alpha E:Q(A) + chi Ec:Q(A)]
    //   = Sigma + nuS [alpha E:Q(dA) + chi Ec:Q(dA)] + nuS dchi Ec:Q(A)
    scalar dTau = tauSecant;
    const bool frozen = (dA == symmTensor::zero);
    if (!frozen)
    {
        // E:Q(dA):E and Ec:Q(dA):E without forming Q(dA)
        dTau += nuS*
        (
            p.alpha*(closureContract(E, dA) && E)
          + st.chi*(closureContract(Ec, dA) && E)
        );
    }

    const scalar magEc = Foam::sqrt(Ec && Ec);
    if (magEc > VSMALL && !st.limited)
    {
        const scalar xi = jammingCoordinate(A, Ec);
        const scalar c1 = (nuS/3.0)*xi*magEc;   // P_chi = dPi_model/dchi
        const scalar CPi = stiffnessSlope(st, xi, p);

        // chi = chi0 w^-2, w = 1 - xi/xiJ: C_xi = 2 chi/(w xiJ)
        scalar dxi = 0, CXi = 0, PAdA = 0;
        if (!frozen)
        {
            dxi = -(dA && Ec)/magEc;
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


// * * * * * * * * * * * * * * * Microstructure  * * * * * * * * * * * * * //

namespace
{

// Linear part of the right-hand side, applied to A
inline symmTensor linearRate
(
    const symmTensor& A,
    const tensor& L,
    const symmTensor& E,
    const symmTensor& Ee,
    const scalar beta
)
{
    return twoSymm(L & A) - 2.0*closureContract(E, A)
      - beta*closureContract(Ee, A);
}

inline symmTensor sourceRate(const symmTensor& Ec, const parameters& p)
{
    return (-p.beta*p.phi/15.0)*(2.0*Ec + tr(Ec)*symmTensor::I);
}

} // End anonymous namespace


void microstructureSystem
(
    const tensor& L,
    const parameters& p,
    Mat6& M,
    Vec6& s
)
{
    const symmTensor E(symm(L));
    symmTensor Ec, Ee;
    splitE(E, p.emptyAxis, Ec, Ee);

    for (direction j = 0; j < 6; ++j)
    {
        symmTensor ej(Zero);
        ej.component(j) = 1;
        const symmTensor col(linearRate(ej, L, E, Ee, p.beta));
        for (direction i = 0; i < 6; ++i)
        {
            M[i][j] = col.component(i);
        }
    }
    const symmTensor src(sourceRate(Ec, p));
    for (direction i = 0; i < 6; ++i)
    {
        s[i] = src.component(i);
    }
}


symmTensor microstructureRate
(
    const symmTensor& A,
    const tensor& L,
    const parameters& p
)
{
    const symmTensor E(symm(L));
    symmTensor Ec, Ee;
    splitE(E, p.emptyAxis, Ec, Ee);
    return linearRate(A, L, E, Ee, p.beta) + sourceRate(Ec, p);
}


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
    label sq = 0;
    while (nrm > 0.5 && sq < 60)
    {
        nrm *= 0.5;
        ++sq;
    }
    const scalar scale = Foam::pow(2.0, -sq);

    scalar Y[49], R[49], T[49];
    for (label k = 0; k < n*n; ++k)
    {
        Y[k] = X[k]*scale;
    }

    // Taylor degree from the scaled norm: the smallest m whose first
    // neglected term nrm^(m+1)/(m+1)! is below 1e-16 (at most 12, the old
    // fixed degree); small strain steps need far fewer products
    label degree = 1;
    {
        scalar term = nrm*nrm/2;
        while (term > 1e-16 && degree < 12)
        {
            ++degree;
            term *= nrm/(degree + 1);
        }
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


namespace
{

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
    label sq = 0;
    while (nrm > 0.5 && sq < 60)
    {
        nrm *= 0.5;
        ++sq;
    }
    const scalar scale = Foam::pow(2.0, -sq);

    scalar Y[n][n], y[n];
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j) Y[i][j] = X[i][j]*scale;
        y[i] = x[i]*scale;
    }

    label degree = 1;
    {
        scalar term = nrm*nrm/2;
        while (term > 1e-16 && degree < 12)
        {
            ++degree;
            term *= nrm/(degree + 1);
        }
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

} // End anonymous namespace


symmTensor advanceExact
(
    const symmTensor& A0,
    const tensor& L,
    const scalar dt,
    const parameters& p,
    symmTensor* dAds
)
{
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, p, M, s);

    // [[M s],[0 0]] dt: its exponential carries the forced response too
    Mat6 X, R;
    Vec6 x, r;
    for (label i = 0; i < 6; ++i)
    {
        for (label j = 0; j < 6; ++j) X[i][j] = M[i][j]*dt;
        x[i] = s[i]*dt;
    }
    expmAugmented6(X, x, R, r);

    symmTensor A(Zero);
    for (direction i = 0; i < 6; ++i)
    {
        scalar sum = r[i];
        for (direction j = 0; j < 6; ++j) sum += R[i][j]*A0.component(j);
        A.component(i) = sum;
    }
    if (dAds)
    {
        // d/ds exp(s X) = X exp(s X): dt (M A + s) at the new state
        for (direction i = 0; i < 6; ++i)
        {
            scalar sum = s[i];
            for (direction j = 0; j < 6; ++j) sum += M[i][j]*A.component(j);
            dAds->component(i) = dt*sum;
        }
    }
    return A;
}


symmTensor advanceImplicit
(
    const symmTensor& A0,
    const tensor& L,
    const scalar dt,
    const parameters& p,
    symmTensor* dAds
)
{
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, p, M, s);

    scalar a[36], b[6], x[6];
    for (label i = 0; i < 6; ++i)
    {
        for (label j = 0; j < 6; ++j) a[i*6 + j] = (i == j ? 1 : 0) - dt*M[i][j];
        b[i] = A0.component(i) + dt*s[i];
    }
    if (!solveDense(a, b, x, 6))
    {
        FatalErrorInFunction
            << "Singular backward-Euler matrix for L = " << L
            << " dt = " << dt << abort(FatalError);
    }
    symmTensor A;
    for (direction i = 0; i < 6; ++i) A.component(i) = x[i];
    if (dAds)
    {
        // (I - dt M) dA/ds = dt (M A + s), same matrix as the update
        scalar r[6], y[6];
        for (label i = 0; i < 6; ++i)
        {
            scalar sum = s[i];
            for (label j = 0; j < 6; ++j) sum += M[i][j]*x[j];
            r[i] = dt*sum;
        }
        solveDense(a, r, y, 6);
        for (direction i = 0; i < 6; ++i) dAds->component(i) = y[i];
    }
    return A;
}


symmTensor steadyMicrostructure(const tensor& L, const parameters& p)
{
    Mat6 M;
    Vec6 s;
    microstructureSystem(L, p, M, s);
    scalar a[36], b[6], x[6];
    for (label i = 0; i < 6; ++i)
    {
        for (label j = 0; j < 6; ++j) a[i*6 + j] = M[i][j];
        b[i] = -s[i];
    }
    if (!solveDense(a, b, x, 6))
    {
        FatalErrorInFunction
            << "No unique steady microstructure for L = " << L
            << abort(FatalError);
    }
    symmTensor A;
    for (direction i = 0; i < 6; ++i) A.component(i) = x[i];
    return A;
}


scalar steadyShearXi(const scalar beta, const scalar phiV)
{
    parameters p{0, 0, beta, phiV, 1, 1, 0.5, false, 0, -1, false, 0};
    tensor L(Zero);
    L.xy() = 1;
    const symmTensor A(steadyMicrostructure(L, p));
    symmTensor Ec, Ee;
    splitE(symm(L), Ec, Ee);
    return jammingCoordinate(A, Ec);
}

} // End namespace shearThickeningLocal
} // End namespace Foam
