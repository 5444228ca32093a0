/*---------------------------------------------------------------------------*\
    shearThickening: the names of the choices, and reading the coefficients
    with their defaults and range checks (coeffReader: a fatal error naming
    the entry, its value and the allowed range or words; a warning for
    every unknown entry)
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
const Enum<typename shearThickening<BasicTurbulenceModel>::wallGradientType>
shearThickening<BasicTurbulenceModel>::wallGradientTypeNames
({
    { wallGradientType::linear, "linear" },
    { wallGradientType::quadratic, "quadratic" },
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
const Enum<typename shearThickening<BasicTurbulenceModel>::initialNNType>
shearThickening<BasicTurbulenceModel>::initialNNNames
({
    { initialNNType::read, "read" },
    { initialNNType::steady, "steady" },
    { initialNNType::isotropic, "isotropic" },
    { initialNNType::zero, "zero" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::frictionModel>
shearThickening<BasicTurbulenceModel>::frictionModelNames
({
    { frictionModel::pressure, "pressure" },
    { frictionModel::fixed, "fixed" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::regularisationType>
shearThickening<BasicTurbulenceModel>::regularisationTypeNames
({
    { regularisationType::none, "none" },
    { regularisationType::xiRelaxation, "xiRelaxation" },
    { regularisationType::xiRelaxation3D, "xiRelaxation3D" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::illPosedPolicy>
shearThickening<BasicTurbulenceModel>::illPosedPolicyNames
({
    { illPosedPolicy::warn, "warn" },
    { illPosedPolicy::stop, "stop" },
    { illPosedPolicy::off, "off" },
});


template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::steadyMode>
shearThickening<BasicTurbulenceModel>::steadyModeNames
({
    { steadyMode::automatic, "auto" },
    { steadyMode::yes, "yes" },
    { steadyMode::no, "no" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::splitType>
shearThickening<BasicTurbulenceModel>::splitTypeNames
({
    { splitType::balanced, "balanced" },
    { splitType::plain, "plain" },
});

template<class BasicTurbulenceModel>
const Enum<typename shearThickening<BasicTurbulenceModel>::nnSolveType>
shearThickening<BasicTurbulenceModel>::nnSolveTypeNames
({
    { nnSolveType::fused, "fused" },
    { nnSolveType::segregated, "segregated" },
});


// * * * * * * * * * * * * * * * Reading helpers * * * * * * * * * * * * * //

namespace
{

const wordList diagnosticNames
({"Sigma", "xi", "f", "chi", "nuP", "nuStab", "jammed", "wellPosed", "modeStiffness"});

// The regularised model transports xi: zero flux through walls
inline word xiPatchType(const dictionary& d)
{
    const word r(d.getOrDefault<word>("regularisation", "none"));
    return
        r == "xiRelaxation" || r == "xiRelaxation3D"
      ? "zeroGradient" : "calculated";
}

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
const dictionary& shearThickening<BasicTurbulenceModel>::coeffsSubDict() const
{
    // laminarModel falls back to the laminar dictionary itself when the
    // subdictionary is missing; then every coefficient would be reported
    // missing from "laminar", the wrong place
    const dictionary& ld = this->laminarDict_;
    const word name(typeName + "Coeffs");
    if (!ld.isDict(name))
    {
        FatalIOErrorInFunction(ld)
            << "Subdictionary " << name << " missing in "
            << ld.dictName() << nl
            << "    (closest entry found: "
            << closestName(name, ld.toc()) << "); an empty " << name
            << " {} uses the paper's fit at phi = 0.56"
            << exit(FatalIOError);
    }
    return ld.subDict(name);
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::readCoeffs()
{
    using shearThickeningLocal::maxMagnitude;
    const scalar big = maxMagnitude;
    coeffReader d(coeffsSubDict(), typeName);
    shearThickeningLocal::parameters& p = params_;

    // Defaults: the fit of Gillissen et al. (2019) at phi = 0.56, those of
    // the Python reference.  Every magnitude is bounded by maxMagnitude so
    // that the products the model forms stay within double precision.
    p.alpha = d.get("alpha", 120, 0, true, big, true, "0 <= alpha <= 1e50");
    p.chi0 = d.get("chi0", 2.4, 0, false, big, true, "0 < chi0 <= 1e50");
    p.beta = d.get("beta", 50, 3, false, big, true, "3 < beta <= 1e50");
    p.phi = d.get("phi", 0.56, 0, false, 1, false, "0 < phi < 1");
    const dimensionSet dimPi(sqr(dimVelocity));
    p.PiStar = d.get
    (
        "PiStar", 1, 1/big, true, big, true,
        "1e-50 <= PiStar <= 1e50 [m2/s2, kinematic]", &dimPi
    );

    const bool byXi = d.found("xiJ1") || d.found("xiJ2");
    const bool byPhi = d.found("phiJ1") || d.found("phiJ2");
    if (byXi && byPhi)
    {
        FatalIOErrorInFunction(d.dict())
            << "Give the jamming points either as xiJ1, xiJ2 or as"
            << " phiJ1, phiJ2 (not both)" << exit(FatalIOError);
    }
    if (!byPhi)
    {
        p.xiJ1 = d.get("xiJ1", 0.88, 0, false, big, true, "0 < xiJ1 <= 1e50");
        p.xiJ2 = d.get("xiJ2", 0.78, 0, false, big, true, "0 < xiJ2 <= 1e50");
        if (!(p.xiJ2 < p.xiJ1))
        {
            FatalIOErrorInFunction(d.dict())
                << "xiJ2 = " << p.xiJ2 << " must be < xiJ1 = " << p.xiJ1
                << " (frictional jamming before frictionless)"
                << exit(FatalIOError);
        }
    }
    else
    {
        const scalar phiJ1 =
            d.get("phiJ1", 0.65, 0, false, 1, false, "0 < phiJ1 < 1");
        const scalar phiJ2 =
            d.get("phiJ2", 0.57, 0, false, 1, false, "0 < phiJ2 < 1");
        if (!(phiJ2 < phiJ1))
        {
            FatalIOErrorInFunction(d.dict())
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

    // An entry of an option (chiMax, gammaXi, ell, fFixed): required where
    // the option is on; where it is off, a given value is still checked
    // and said to be unused (a user who wrote it expects it to act)
    auto optionEntry = [&]
    (
        const word& key, const bool on, const scalar off,
        const scalar lo, const bool loIncl, const scalar hi, const bool hiIncl,
        const char* range, const char* why
    )
    {
        if (!on && !d.found(key))
        {
            return off;
        }
        const scalar v = d.getRequired(key, lo, loIncl, hi, hiIncl, range, why);
        if (on)
        {
            return v;
        }
        WarningInFunction
            << key << ' ' << v << " is not used: " << why << endl;
        return off;
    };

    jamming_ = d.choice("jamming", jammingPolicyNames, jammingPolicy::stop);
    p.limit = (jamming_ == jammingPolicy::limit);
    p.chiMax = optionEntry
    (
        "chiMax", p.limit, VGREAT, p.chi0, false, big, true,
        "chi0 < chiMax <= 1e50", "jamming limit caps chi at chiMax"
    );

    integration_ = d.choice
    (
        "integration", integrationMethodNames, integrationMethod::exact
    );
    regularisation_ = d.choice
    (
        "regularisation", regularisationTypeNames, regularisationType::none
    );
    p.gammaXi = optionEntry
    (
        "gammaXi", regularised(), 0, 0, false, big, true, "0 < gammaXi <= 1e50",
        "regularisation xiRelaxation relaxes xi over the strain gammaXi"
    );
    p.ell = optionEntry
    (
        "ell", regularised(), 0, 0, true, big, true, "0 <= ell <= 1e50 [m]",
        "regularisation xiRelaxation needs the length of its gradient"
        " term (0: none)"
    );
    // The 3D option (docs/threeD.md): the quadratic xi and the smooth split,
    // on top of the relaxation of xi
    const bool threeD =
        regularisation_ == regularisationType::xiRelaxation3D;
    p.quadraticXi = threeD;
    p.splitWidth =
        threeD
      ? d.get
        (
            "splitWidth", 0.1, 0, false, 0.2, true, "0 < splitWidth <= 0.2"
        )
      : optionEntry
        (
            "splitWidth", false, 0, 0, false, 0.2, true,
            "0 < splitWidth <= 0.2",
            "regularisation xiRelaxation3D ramps the eigen-split over"
            " splitWidth |E|"
        );
    if (regularised())
    {
        if (integration_ != integrationMethod::exact)
        {
            FatalIOErrorInFunction(d.dict())
                << "regularisation xiRelaxation: needs integration exact"
                << " (the (nn, xi) update is the exact one)"
                << exit(FatalIOError);
        }
        // xi's wall condition is set when the model is built
        forAll(xi_.boundaryField(), patchi)
        {
            if (xi_.boundaryField()[patchi].type() == "calculated")
            {
                FatalIOErrorInFunction(d.dict())
                    << "regularisation xiRelaxation: cannot be switched on"
                    << " while running (restart the case)" << exit(FatalIOError);
            }
        }
    }
    advection_ = d.getSwitch("advection", true);
    readNumerics(d);

    // Steady path: automatic with a steady-state ddt for U (simpleFoam)
    {
        ITstream& is =
            this->mesh_.ddtScheme("ddt(" + this->U_.name() + ')');
        const token t(is);
        is.rewind();
        const bool ddtSteady = t.isWord() && t.wordToken() == "steadyState";
        const steadyMode sm =
            d.choice("steadyState", steadyModeNames, steadyMode::automatic);
        steady_ =
            sm == steadyMode::yes || (sm == steadyMode::automatic && ddtSteady);
        if (steady_ && regularised())
        {
            // xi's steady state, (1 - ell^2 lap) xi + u.grad(xi)/r = xi_inst,
            // is a field equation, not a local one: the regularised model
            // marches (nn, xi) in the pseudo time of simpleFoam instead,
            // whose fixed point (balanced split) is the steady state
            // whatever deltaT
            if (sm == steadyMode::yes)
            {
                FatalIOErrorInFunction(d.dict())
                    << "steadyState yes (nn at its local steady state) is not"
                    << " available with regularisation xiRelaxation: xi's"
                    << " steady state is a field equation." << nl
                    << "    Use steadyState auto (or no): under simpleFoam the"
                    << " model then marches (nn, xi) in pseudo time with"
                    << " deltaT, and with 'split balanced' its fixed point is"
                    << " the steady state whatever deltaT"
                    << exit(FatalIOError);
            }
            steady_ = false;
            if (ddtSteady && split_ == splitType::plain)
            {
                FatalIOErrorInFunction(d.dict())
                    << "split plain with a steadyState ddt and regularisation"
                    << " xiRelaxation: the pseudo-time march would converge"
                    << " to a state that depends on deltaT; use split"
                    << " balanced" << exit(FatalIOError);
            }
            Info<< "    shearThickening: steadyState ddt with regularisation"
                << " xiRelaxation: (nn, xi) marched in pseudo time (balanced"
                << " split: the fixed point does not depend on deltaT)"
                << endl;
        }
    }
    stabilisation_ = d.get
    (
        "stabilisation", 1, 0, false, big, true, "0 < stabilisation <= 1e50"
    );
    maxTangentGain_ = d.get
    (
        "maxTangentGain", 100, 1, true, big, true, "1 <= maxTangentGain <= 1e50"
    );
    wallGradient_ = d.choice
    (
        "wallGradient", wallGradientTypeNames, wallGradientType::linear
    );
    implicitMaxStrainStep_ = d.get
    (
        "implicitMaxStrainStep", 0.02, 0, false, big, true,
        "0 < implicitMaxStrainStep <= 1e50"
    );

    // Planar split: only with exactly one empty direction (nSolutionD 2;
    // a wedge is 2D in geometry but solves the hoop component)
    planar_ = d.choice("planar", planarModeNames, planarMode::automatic);
    const fvMesh& mesh = this->mesh_;
    const bool mesh2D = (mesh.nSolutionD() == 2);
    if (planar_ == planarMode::yes && !mesh2D)
    {
        FatalIOErrorInFunction(d.dict())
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

    friction_ = d.choice("friction", frictionModelNames, frictionModel::pressure);
    p.fixedFriction = (friction_ == frictionModel::fixed);
    p.fFixed = optionEntry
    (
        "fFixed", p.fixedFriction, 0, 0, true, 1, true, "0 <= fFixed <= 1",
        "friction fixed sets f = fFixed"
    );

    readIllPosed(d);

    initialNN_ = d.choice("initialNN", initialNNNames, initialNNType::read);

    const wordList wf(d.getWords("writeFields", diagnosticNames));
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
    setWrite(wellPosed_, "wellPosed");
    setWrite(modeStiffness_, "modeStiffness");
    if (regularised())
    {
        // state, like nn and Pi: always written
        xi_.writeOpt() = IOobject::AUTO_WRITE;
    }
    if
    (
        illPosed_ == illPosedPolicy::off
     && (wf.found("wellPosed") || wf.found("modeStiffness"))
    )
    {
        FatalIOErrorInFunction(d.dict())
            << "writeFields wellPosed/modeStiffness: needs illPosed warn or"
            << " stop (illPosed off computes neither)" << exit(FatalIOError);
    }

    d.warnUnknown();
    d.warnMisplaced(this->laminarDict_);
    warnPhysicalScales();
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::readNumerics(coeffReader& d)
{
    // Switches that exist to measure what a numerical choice costs or
    // changes against the default (docs/numerics.md): in numerics {}, out
    // of the user's entries.  Their defaults are not printed; an unknown
    // entry is an error, since a mistyped comparison would silently run
    // the default.
    coeffReader n(d, "numerics");
    split_ = n.choice("split", splitTypeNames, splitType::balanced);
    nnSolve_ = n.choice("nnSolve", nnSolveTypeNames, nnSolveType::fused);
    tangent_ = n.choice("tangent", tangentTypeNames, tangentType::consistent);
    gradient_ = n.choice
    (
        "velocityGradient", velocityGradientTypeNames,
        velocityGradientType::fluxConsistent
    );
    stencil_ = n.choice
    (
        "stabilisationStencil", stabilisationStencilNames,
        stabilisationStencil::wide
    );
    n.failUnknown();
}


template<class BasicTurbulenceModel>
string shearThickening<BasicTurbulenceModel>::numericsSummary() const
{
    string s;
    auto add = [&s](const char* key, const word& value, const bool deflt)
    {
        if (!deflt)
        {
            s += (s.empty() ? "" : " ") + string(key) + ' ' + value + ';';
        }
    };
    add("split", splitTypeNames[split_], split_ == splitType::balanced);
    add
    (
        "nnSolve", nnSolveTypeNames[nnSolve_],
        nnSolve_ == nnSolveType::fused
    );
    add
    (
        "tangent", tangentTypeNames[tangent_],
        tangent_ == tangentType::consistent
    );
    add
    (
        "velocityGradient", velocityGradientTypeNames[gradient_],
        gradient_ == velocityGradientType::fluxConsistent
    );
    add
    (
        "stabilisationStencil", stabilisationStencilNames[stencil_],
        stencil_ == stabilisationStencil::wide
    );
    return s;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::warnPhysicalScales() const
{
    const shearThickeningLocal::parameters& p = params_;

    // Steady-shear nn is proportional to phi: phi xiJ/xi_inf(phi) is the
    // volume fraction at which steady shear jams
    const scalar xiPerPhi = shearThickeningLocal::steadyShearXi(p.beta, 1);
    const scalar phiJ1 = p.xiJ1/xiPerPhi, phiJ2 = p.xiJ2/xiPerPhi;
    if (p.phi >= phiJ1)
    {
        WarningInFunction
            << "phi = " << p.phi << " is at or above frictionless jamming"
            << " (phiJ1 = " << phiJ1 << " from xiJ1 = " << p.xiJ1
            << "): steady shear is jammed at any stress and the run will"
            << " stop 'Shear jammed'.  Check phi, xiJ1 (or phiJ1)" << endl;
    }
    else if (p.phi >= phiJ2 && !p.limit)
    {
        WarningInFunction
            << "phi = " << p.phi << " is at or above frictional jamming"
            << " (phiJ2 = " << phiJ2 << "): steady shear jams once the"
            << " stress exceeds a few PiStar ('jamming limit' caps chi)"
            << endl;
    }

    // ell against the mesh: longer than the domain, the length is the
    // domain's and no longer the material's; shorter than every cell
    // spacing, the gradient term resolves nothing
    if (regularised() && p.ell > 0)
    {
        const boundBox& bb = this->mesh_.bounds();
        const scalar extent = cmptMax(bb.span());
        scalar h = GREAT;
        const surfaceScalarField& dc = this->mesh_.deltaCoeffs();
        forAll(dc, facei)
        {
            h = min(h, 1/dc[facei]);
        }
        reduce(h, minOp<scalar>());
        if (p.ell > extent)
        {
            WarningInFunction
                << "ell = " << p.ell << " m is larger than the mesh ("
                << extent << " m across): is ell in the mesh's units?"
                << "  With ell of the domain's size the solution is the"
                << " domain's, not the material's" << endl;
        }
        else if (h < GREAT && p.ell < h)
        {
            WarningInFunction
                << "ell = " << p.ell << " m is below the smallest cell"
                << " spacing (" << h << " m): the gradient term resolves"
                << " nothing on this mesh (cells of ell/4 or finer do)"
                << endl;
        }
    }
}

} // End namespace laminarModels
} // End namespace Foam
