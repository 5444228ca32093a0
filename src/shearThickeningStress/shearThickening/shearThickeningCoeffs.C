/*---------------------------------------------------------------------------*\
    shearThickening: the names of the choices, and reading the coefficients
    with their range checks (a fatal error naming the entry, its value and
    the allowed range or words)
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace laminarModels
{

// * * * * * * * * * * * * * * * Choice names  * * * * * * * * * * * * * * * //

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::jammingPolicy>
shearThickening<BasicTurbulenceModel>::jammingPolicyNames
({
    { jammingPolicy::stop, "stop" },
    { jammingPolicy::limit, "limit" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::integrationMethod>
shearThickening<BasicTurbulenceModel>::integrationMethodNames
({
    { integrationMethod::exact, "exact" },
    { integrationMethod::implicit, "implicit" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::tangentType>
shearThickening<BasicTurbulenceModel>::tangentTypeNames
({
    { tangentType::frozen, "frozen" },
    { tangentType::consistent, "consistent" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::velocityGradientType>
shearThickening<BasicTurbulenceModel>::velocityGradientTypeNames
({
    { velocityGradientType::fluxConsistent, "fluxConsistent" },
    { velocityGradientType::cellCentred, "cellCentred" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::stabilisationStencil>
shearThickening<BasicTurbulenceModel>::stabilisationStencilNames
({
    { stabilisationStencil::wide, "wide" },
    { stabilisationStencil::compact, "compact" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::planarMode>
shearThickening<BasicTurbulenceModel>::planarModeNames
({
    { planarMode::automatic, "auto" },
    { planarMode::yes, "yes" },
    { planarMode::no, "no" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::frictionModel>
shearThickening<BasicTurbulenceModel>::frictionModelNames
({
    { frictionModel::pressure, "pressure" },
    { frictionModel::fixed, "fixed" },
});


template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::steadyMode>
shearThickening<BasicTurbulenceModel>::steadyModeNames
({
    { steadyMode::automatic, "auto" },
    { steadyMode::yes, "yes" },
    { steadyMode::no, "no" },
});


// * * * * * * * * * * * * * * * Reading helpers * * * * * * * * * * * * * * //

namespace
{

// Read a scalar coefficient and check lo <(=) value <(=) hi
inline scalar readChecked
(
    const dictionary& d,
    const word& key,
    const scalar lo,
    const bool loIncl,
    const scalar hi,
    const bool hiIncl,
    const char* range
)
{
    const scalar v = d.get<scalar>(key);
    const bool ok =
        (loIncl ? v >= lo : v > lo) && (hiIncl ? v <= hi : v < hi);
    if (!ok)
    {
        FatalIOErrorInFunction(d)
            << "Coefficient " << key << " = " << v
            << " is out of range; allowed: " << range
            << exit(FatalIOError);
    }
    return v;
}

// "a b c" for error messages (Enum's own output is "3(a b c)")
inline string joinWords(const UList<word>& words)
{
    string out;
    for (const word& w : words)
    {
        out += (out.empty() ? "" : " ") + w;
    }
    return out;
}

// Read a word choice; OpenFOAM's Enum error does not name the entry, so
// the word is read here and checked: "key word: unknown; allowed: ..."
template<class EnumType>
inline EnumType readChoice
(
    const dictionary& d,
    const word& key,
    const Enum<EnumType>& names,
    const EnumType deflt,
    const bool required
)
{
    if (!d.found(key))
    {
        if (required)
        {
            FatalIOErrorInFunction(d)
                << "Entry " << key << " missing; allowed: "
                << joinWords(names.toc()) << exit(FatalIOError);
        }
        return deflt;
    }
    const word w(d.get<word>(key));
    if (!names.found(w))
    {
        FatalIOErrorInFunction(d)
            << key << ' ' << w << ": unknown; allowed: "
            << joinWords(names.toc()) << exit(FatalIOError);
    }
    return names[w];
}

// Switch with the same kind of message
inline Switch readSwitch(const dictionary& d, const word& key, const bool deflt)
{
    if (!d.found(key))
    {
        return Switch(deflt);
    }
    const word w(d.get<word>(key));
    const Switch sw(w, true);
    if (!sw.valid())
    {
        FatalIOErrorInFunction(d)
            << key << ' ' << w << ": unknown; allowed: on off yes no"
            << " true false" << exit(FatalIOError);
    }
    return sw;
}

const wordList diagnosticNames
({"Sigma", "xi", "f", "chi", "nuP", "nuStab", "jammed"});

inline IOobject diagnosticIO(const word& name, const fvMesh& mesh)
{
    return IOobject
    (
        name,
        mesh.time().timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::NO_WRITE
    );
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * Coefficients  * * * * * * * * * * * * * * * //

template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::readCoeffs()
{
    const dictionary& d = this->coeffDict();
    shearThickeningLocal::parameters& p = params_;

    p.alpha = readChecked(d, "alpha", 0, true, VGREAT, true, "alpha >= 0");
    p.chi0 = readChecked(d, "chi0", 0, false, VGREAT, true, "chi0 > 0");
    p.beta = readChecked(d, "beta", 3, false, VGREAT, true, "beta > 3");
    p.phi = readChecked(d, "phi", 0, false, 1, false, "0 < phi < 1");

    const dimensionedScalar PiStar("PiStar", sqr(dimVelocity), d);
    if (!(PiStar.value() > 0))
    {
        FatalIOErrorInFunction(d)
            << "Coefficient PiStar = " << PiStar.value()
            << " is out of range; allowed: PiStar > 0 [m2/s2, kinematic]"
            << exit(FatalIOError);
    }
    p.PiStar = PiStar.value();

    const bool byXi = d.found("xiJ1") || d.found("xiJ2");
    const bool byPhi = d.found("phiJ1") || d.found("phiJ2");
    if (byXi == byPhi)
    {
        FatalIOErrorInFunction(d)
            << "Give the jamming points either as xiJ1, xiJ2 or as"
            << " phiJ1, phiJ2 (exactly one pair)" << exit(FatalIOError);
    }
    if (byXi)
    {
        p.xiJ1 = readChecked(d, "xiJ1", 0, false, VGREAT, true, "xiJ1 > 0");
        p.xiJ2 = readChecked(d, "xiJ2", 0, false, VGREAT, true, "xiJ2 > 0");
        if (!(p.xiJ2 < p.xiJ1))
        {
            FatalIOErrorInFunction(d)
                << "xiJ2 = " << p.xiJ2 << " must be < xiJ1 = " << p.xiJ1
                << " (frictional jamming before frictionless)"
                << exit(FatalIOError);
        }
    }
    else
    {
        const scalar phiJ1 =
            readChecked(d, "phiJ1", 0, false, 1, false, "0 < phiJ1 < 1");
        const scalar phiJ2 =
            readChecked(d, "phiJ2", 0, false, 1, false, "0 < phiJ2 < 1");
        if (!(phiJ2 < phiJ1))
        {
            FatalIOErrorInFunction(d)
                << "phiJ2 = " << phiJ2 << " must be < phiJ1 = " << phiJ1
                << exit(FatalIOError);
        }
        // Steady simple-shear A is proportional to phi, so xi_inf(phiJ)
        // is one steady 6x6 solve per jamming point
        p.xiJ1 = shearThickeningLocal::steadyShearXi(p.beta, phiJ1);
        p.xiJ2 = shearThickeningLocal::steadyShearXi(p.beta, phiJ2);
        Info<< "    shearThickening: phiJ1 " << phiJ1 << " -> xiJ1 " << p.xiJ1
            << ", phiJ2 " << phiJ2 << " -> xiJ2 " << p.xiJ2 << endl;
    }

    jamming_ = readChoice
    (
        d, "jamming", jammingPolicyNames, jammingPolicy::stop, true
    );
    p.limit = (jamming_ == jammingPolicy::limit);
    p.chiMax = VGREAT;
    if (p.limit)
    {
        p.chiMax = readChecked
        (
            d, "chiMax", p.chi0, false, VGREAT, true, "chiMax > chi0"
        );
    }

    integration_ = readChoice
    (
        d, "integration", integrationMethodNames, integrationMethod::exact,
        false
    );
    advection_ = readSwitch(d, "advection", true);

    // Steady path: automatic with a steady-state ddt for U (simpleFoam)
    {
        ITstream& is =
            this->mesh_.ddtScheme("ddt(" + this->U_.name() + ')');
        const token t(is);
        is.rewind();
        const bool ddtSteady = t.isWord() && t.wordToken() == "steadyState";
        const steadyMode sm = readChoice
        (
            d, "steadyState", steadyModeNames, steadyMode::automatic, false
        );
        steady_ =
            sm == steadyMode::yes || (sm == steadyMode::automatic && ddtSteady);
    }
    stabilisation_ = d.getOrDefault<scalar>("stabilisation", 1);
    if (!(stabilisation_ >= 0))
    {
        FatalIOErrorInFunction(d)
            << "Coefficient stabilisation = " << stabilisation_
            << " is out of range; allowed: stabilisation >= 0"
            << exit(FatalIOError);
    }
    maxTangentGain_ = d.getOrDefault<scalar>("maxTangentGain", 100);
    if (!(maxTangentGain_ >= 1) || !std::isfinite(maxTangentGain_))
    {
        FatalIOErrorInFunction(d)
            << "Coefficient maxTangentGain = " << maxTangentGain_
            << " is out of range; allowed: finite, >= 1"
            << exit(FatalIOError);
    }
    tangent_ = readChoice
    (
        d, "tangent", tangentTypeNames, tangentType::consistent, false
    );
    gradient_ = readChoice
    (
        d, "velocityGradient", velocityGradientTypeNames,
        velocityGradientType::fluxConsistent, false
    );
    stencil_ = readChoice
    (
        d, "stabilisationStencil", stabilisationStencilNames,
        stabilisationStencil::wide, false
    );

    implicitMaxStrainStep_ =
        d.getOrDefault<scalar>("implicitMaxStrainStep", 0.02);
    if (!(implicitMaxStrainStep_ > 0) || !std::isfinite(implicitMaxStrainStep_))
    {
        FatalIOErrorInFunction(d)
            << "Coefficient implicitMaxStrainStep = " << implicitMaxStrainStep_
            << " is out of range; allowed: finite, > 0"
            << exit(FatalIOError);
    }

    // Planar split: only with exactly one empty direction (nSolutionD 2;
    // a wedge is 2D in geometry but solves the hoop component)
    planar_ = readChoice
    (
        d, "planar", planarModeNames, planarMode::automatic, false
    );
    const fvMesh& mesh = this->mesh_;
    const bool mesh2D = (mesh.nSolutionD() == 2);
    if (planar_ == planarMode::yes && !mesh2D)
    {
        FatalIOErrorInFunction(d)
            << "planar yes: needs a 2D mesh (one empty direction), but this"
            << " mesh has " << mesh.nGeometricD() << " geometric and "
            << mesh.nSolutionD() << " solution directions; use planar auto"
            << " or no" << exit(FatalIOError);
    }
    p.emptyAxis = -1;
    if (planar_ != planarMode::no && mesh2D)
    {
        const Vector<label>& sd = mesh.solutionD();
        for (direction k = 0; k < 3; ++k)
        {
            if (sd[k] == -1) p.emptyAxis = k;
        }
    }

    friction_ = readChoice
    (
        d, "friction", frictionModelNames, frictionModel::pressure, false
    );
    p.fixedFriction = (friction_ == frictionModel::fixed);
    p.fFixed = 0;
    if (p.fixedFriction)
    {
        p.fFixed = readChecked(d, "fFixed", 0, true, 1, true, "0 <= fFixed <= 1");
    }

    const wordList wf(d.getOrDefault<wordList>("writeFields", wordList()));
    for (const word& w : wf)
    {
        if (!diagnosticNames.found(w))
        {
            FatalIOErrorInFunction(d)
                << "Unknown writeFields entry " << w << "; allowed: "
                << diagnosticNames << exit(FatalIOError);
        }
    }
    auto setWrite = [&wf](regIOobject& fld, const word& name)
    {
        fld.writeOpt() =
            wf.found(name) ? IOobject::AUTO_WRITE : IOobject::NO_WRITE;
    };
    setWrite(Sigma_, "Sigma");
    setWrite(xi_, "xi");
    setWrite(f_, "f");
    setWrite(chi_, "chi");
    setWrite(nuP_, "nuP");
    setWrite(nuStab_, "nuStab");
    setWrite(jammed_, "jammed");
}

} // End namespace laminarModels
} // End namespace Foam
