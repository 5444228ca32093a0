/*---------------------------------------------------------------------------*\
    shearThickeningLocal: the self-consistent particle pressure
    Pi = Pi_model(f(Pi)) and its continuation from the previous Pi
    (python/shearthickening/pressure.py)
\*---------------------------------------------------------------------------*/

#include "shearThickeningLocal.H"

namespace Foam
{
namespace shearThickeningLocal
{

namespace
{

// G(Pi) = Pi - Pi_model(f(Pi)) = Pi - c0 - c1 chi(f(Pi)), c1 > 0
struct pressureFunction
{
    scalar c0, c1, xi;
    const parameters& p;

    // root()'s last evaluation: u, Pi = e^u and f(Pi), so that the caller
    // finishes at the point already evaluated instead of evaluating again
    mutable scalar uLast, PiLast, fLast;

    // value of G; jammed (chi infinite) returns a negative sentinel
    scalar G(const scalar Pi, bool& jammed) const
    {
        const scalar chi =
            cappedStiffness(xi, jammingPoint(frictionFraction(Pi, p.PiStar), p), p);
        jammed = (chi >= jammedChi);
        return jammed ? -1 : Pi - c0 - c1*chi;
    }

    // G and, where not jammed, dG/du with u = ln Pi (Pi > 0) from one
    // evaluation of f, xiJ and chi (the same values G and a separate
    // derivative would compute: the Newton step's bits do not change)
    scalar Gd(const scalar Pi, bool& jammed, scalar& dGdu) const
    {
        const scalar f = frictionFraction(Pi, p.PiStar);
        PiLast = Pi;
        fLast = f;
        const scalar xiJ = jammingPoint(f, p);
        const scalar chi = contactStiffness(xi, xiJ, p.chi0);
        const scalar capped = p.limit ? min(chi, p.chiMax) : chi;
        jammed = (capped >= jammedChi);
        if (jammed)
        {
            return -1;
        }
        scalar dPmdPi = 0;
        if (chi < jammedChi && !(p.limit && chi > p.chiMax))
        {
            const scalar w = 1 - xi/xiJ;
            const scalar dchidxiJ = -2*chi/w*xi/sqr(xiJ);
            const scalar dfdPi = f > 0 ? f*p.PiStar/sqr(Pi) : 0;     // 0/0 at a tiny Pi
            dPmdPi = c1*dchidxiJ*(p.xiJ2 - p.xiJ1)*dfdPi;
        }
        dGdu = Pi*(1 - dPmdPi);
        return Pi - c0 - c1*capped;
    }

    // signed test value at u (jammed counts as negative)
    scalar Gu(const scalar u) const
    {
        bool j;
        return G(Foam::exp(u), j);
    }

    // Root in [ua, ub] (sign change) by Newton safeguarded with bisection,
    // from uStart where it lies inside (a Newton estimate), else the middle
    scalar root(scalar ua, scalar ub, scalar ga, const scalar uStart = -GREAT) const
    {
        scalar u = ((uStart - ua)*(uStart - ub) < 0) ? uStart : 0.5*(ua + ub);
        for (label iter = 0; iter < 200; ++iter)
        {
            bool jam;
            scalar d = 0;
            const scalar Pi = Foam::exp(u);
            const scalar g = Gd(Pi, jam, d);
            uLast = u;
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
                if (d != 0)
                {
                    const scalar uN = u - g/d;
                    if ((uN - ua)*(uN - ub) < 0)
                    {
                        uNew = uN;
                        if (mag(uN - u) < 1e-15*max(1, mag(u)))
                        {
                            // converged to round-off: the evaluated point
                            return u;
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
    const parameters& p,
    const scalar* xiState
)
{
    pressureState st{0, 0, p.xiJ1, p.chi0, false, false};

    const scalar magEc = magnitude(Ec);
    // The regularised model's state xi enters chi; Pi = -tr(Sigma)/3 keeps
    // -A:Ec (= xi_inst |Ec|) in front of chi either way
    const scalar xi = xiState ? *xiState : jammingCoordinate(A, Ec);
    const scalar c0 = (p.alpha == 0) ? 0 : -(nuS/3.0)*p.alpha*(A && E);
    const scalar c1 =
        xiState ? -(nuS/3.0)*(A && Ec) : (nuS/3.0)*xi*magEc;

    // Friction fraction f and what follows from it: xiJ, chi, the flags
    auto setFriction = [&](const scalar f)
    {
        st.f = f;
        st.xiJ = jammingPoint(st.f, p);
        const scalar raw = contactStiffness(xi, st.xiJ, p.chi0);
        st.chi = p.limit ? min(raw, p.chiMax) : raw;
        st.limited = p.limit && raw > p.chiMax;
        st.jammed = st.chi >= jammedChi;
    };

    // Fixed friction: chi does not depend on Pi, Pi_model is explicit
    if (p.fixedFriction)
    {
        setFriction(p.fFixed);
        st.Pi = st.jammed ? c0 : c0 + c1*st.chi;
        return st;
    }

    auto finish = [&](const scalar Pi)
    {
        st.Pi = Pi;
        setFriction(frictionFraction(Pi, p.PiStar));
        return st;
    };

    // No contact contribution (no compression or xi = 0): Pi = c0 exactly
    if (c1 == 0)
    {
        return finish(c0);
    }

    const scalar chiAt0 = cappedStiffness(xi, p.xiJ1, p);
    const scalar chiAt1 = cappedStiffness(xi, p.xiJ2, p);

    // xi < 0 (A not positive, or a lagged xi undershooting): chi then
    // falls with f, so G is monotone increasing, one root between the
    // f = 0 and f = 1 values, never jammed; the same for c1 < 0
    if (c1 < 0 || xi < 0)
    {
        scalar a = min(c0 + c1*chiAt0, c0 + c1*chiAt1);
        scalar b = max(c0 + c1*chiAt0, c0 + c1*chiAt1);
        bool j;
        pressureFunction pf{c0, c1, xi, p, -GREAT, 0, 0};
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

    // chi the same at f = 0 and f = 1 (capped at chiMax throughout, or
    // xi = 0): Pi_model does not depend on Pi, the root is Pm0 (the
    // bracket's margins below would vanish for a denormal Pm0)
    if (chiAt1 == chiAt0)
    {
        return finish(Pm0);
    }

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

    pressureFunction pf{c0, c1, xi, p, -GREAT, 0, 0};
    // at a root u: its Pi and f as root() evaluated them when it ended
    // there (the same values finish would compute)
    auto finishRoot = [&](const scalar u)
    {
        if (u != pf.uLast)
        {
            return finish(Foam::exp(u));
        }
        st.Pi = pf.PiLast;
        setFriction(pf.fLast);
        return st;
    };
    const bool haveBracket = (PiHi > PiLo);

    // The bracket's ends in u, each taken where first needed: the search
    // from the previous Pi compares with them only near an end, which a
    // test of Pi with a wide margin (1e-9, against round-off of 1e-13 in u
    // at most) rules out on most steps, so the comparisons and the root
    // are those with both logarithms taken
    scalar uLoV = 0, uHiV = 0;
    bool uLoSet = false, uHiSet = false;
    auto uLo = [&]()
    {
        if (!uLoSet) { uLoV = Foam::log(PiLo); uLoSet = true; }
        return uLoV;
    };
    auto uHi = [&]()
    {
        if (!uHiSet) { uHiV = Foam::log(PiHi); uHiSet = true; }
        return uHiV;
    };
    constexpr scalar margin = 1e-9;
    // x below PiHi (above PiLo) by the margin: ln x below uHi (above uLo)
    auto belowHi = [&](const scalar x) { return x*(1 + margin) < PiHi; };
    auto aboveLo = [&](const scalar x) { return x > PiLo*(1 + margin); };

    if (haveBracket && havePrev && PiPrev > 0)
    {
        // Nearest root: expand symmetric steps around ln PiPrev
        // (at PiPrev itself where it lies in the bracket: e^(ln PiPrev) is
        // PiPrev to round-off; likewise the probes below step Pi by the
        // factor e^(+-h), one exponential for both sides)
        const scalar lnPrev = Foam::log(PiPrev);
        const scalar u0 =
            (belowHi(PiPrev) && aboveLo(PiPrev))
          ? lnPrev : min(max(lnPrev, uLo()), uHi());
        const scalar Pi0 = (u0 == lnPrev) ? PiPrev : Foam::exp(u0);
        bool jam0;
        scalar d0 = 0;
        const scalar g0 = pf.Gd(Pi0, jam0, d0);
        if (g0 == 0)
        {
            return finish(Pi0);
        }
        // The first window is twice Newton's distance from u0 (the root has
        // moved that far in one step), so that one pair of evaluations
        // usually brackets it and Newton starts next to it; without a slope,
        // 1e-4.  Nearest root as before: both sides, the same 1 % cap
        const bool slope = !jam0 && d0 != 0;
        const scalar uNewton = slope ? u0 - g0/d0 : u0;
        scalar h = slope ? min(max(2*mag(uNewton - u0), 1e-10), 0.01) : 1e-4;
        scalar uUp = u0, gUp = g0, uDn = u0, gDn = g0;
        scalar PiUp = Pi0, PiDn = Pi0;
        // uUp < uHi and uDn > uLo
        bool openUp = belowHi(Pi0) || uUp < uHi();
        bool openDn = aboveLo(Pi0) || uDn > uLo();
        bool jam;
        while (openUp || openDn)
        {
            scalar rootUp = -1, rootDn = -1;
            bool foundUp = false, foundDn = false;
            const scalar eh = Foam::exp(h);
            if (openUp)
            {
                // min(uUp + h, uHi), and whether it is still below uHi
                const bool inside = belowHi(PiUp*eh*(1 + margin));
                const scalar u1 = inside ? uUp + h : min(uUp + h, uHi());
                PiUp = (u1 == uUp + h) ? PiUp*eh : Foam::exp(u1);
                openUp = inside || u1 < uHi();
                const scalar g1 = pf.G(PiUp, jam);
                if ((g1 < 0) != (gUp < 0) || g1 == 0)
                {
                    rootUp = pf.root(uUp, u1, gUp, uNewton);
                    foundUp = true;
                }
                uUp = u1;
                gUp = g1;
            }
            if (openDn)
            {
                const bool inside = aboveLo(PiDn/eh/(1 + margin));
                const scalar u1 = inside ? uDn - h : max(uDn - h, uLo());
                PiDn = (u1 == uDn - h) ? PiDn/eh : Foam::exp(u1);
                openDn = inside || u1 > uLo();
                const scalar g1 = pf.G(PiDn, jam);
                if ((g1 < 0) != (gDn < 0) || g1 == 0)
                {
                    rootDn = pf.root(u1, uDn, g1, uNewton);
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
                return finishRoot(u);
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
        const scalar ua0 = uLo(), ub0 = uHi();
        scalar ua = ua0, ga = pf.Gu(ua0);
        if (ga == 0)
        {
            return finish(PiLo);
        }
        for (label i = 1; i <= n; ++i)
        {
            const scalar ub = ua0 + (ub0 - ua0)*i/n;
            const scalar gb = pf.Gu(ub);
            if ((gb < 0) != (ga < 0) || gb == 0)
            {
                return finishRoot(pf.root(ua, ub, ga));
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

} // End namespace shearThickeningLocal
} // End namespace Foam
