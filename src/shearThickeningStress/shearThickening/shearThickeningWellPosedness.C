/*---------------------------------------------------------------------------*\
    shearThickening: the ill-posedness diagnostic.  Every illPosedCheck
    steps the smallest frozen-state mode stiffness of each cell
    (shearThickeningLocal::minModeStiffness) over the modes this mesh can
    carry; a negative one means the equations have lost ellipticity there
    (docs/wellposedness.md).  warn | stop | off.
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
bool shearThickening<BasicTurbulenceModel>::wellPosednessDue
(
    const label n
) const
{
    // Steps 1, 2, 4, 8, ... below illPosedCheck (a start-up is where
    // thickening first appears), then every illPosedCheck steps, counted
    // by the time index (read back from uniform/time on a restart), so
    // that a restarted run checks, warns and stops where the uninterrupted
    // one does
    return
        illPosed_ != illPosedPolicy::off
     && (((n & (n - 1)) == 0 && n < illPosedCheck_) || n % illPosedCheck_ == 0);
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::readIllPosed(coeffReader& d)
{
    illPosed_ = d.choice("illPosed", illPosedPolicyNames, illPosedPolicy::warn);
    const scalar every = d.get
    (
        "illPosedCheck", 10, 1, true, labelMax, true,
        "an integer >= 1 (steps between checks)"
    );
    if (every != std::floor(every))
    {
        FatalIOErrorInFunction(d.dict())
            << "Coefficient illPosedCheck = " << every
            << " is out of range; allowed: an integer >= 1 (steps between"
            << " checks)" << exit(FatalIOError);
    }
    illPosedCheck_ = label(every);

    // Wavevectors along the directions with more than one layer of cells
    // (a 1D Couette mesh, one cell along the flow and periodic, carries
    // only k along the gradient); a one-cell mesh (homogeneous driver):
    // every direction the geometry has.  Velocities: the solved components.
    const fvMesh& mesh = this->mesh_;
    const vectorField& C = mesh.C().primitiveField();
    const boundBox bb(mesh.points(), true);
    const Vector<label>& gd = mesh.geometricD();
    const Vector<label>& sd = mesh.solutionD();
    bool any = false;
    for (direction k = 0; k < 3; ++k)
    {
        scalar lo = GREAT, hi = -GREAT;
        forAll(C, i)
        {
            lo = min(lo, C[i][k]);
            hi = max(hi, C[i][k]);
        }
        reduce(lo, minOp<scalar>());
        reduce(hi, maxOp<scalar>());
        modes_.kAxis[k] = (gd[k] == 1) && (hi - lo > 1e-9*mag(bb.span()));
        modes_.uAxis[k] = (sd[k] == 1);
        any = any || modes_.kAxis[k];
    }
    if (!any)
    {
        for (direction k = 0; k < 3; ++k)
        {
            modes_.kAxis[k] = (gd[k] == 1);
        }
    }
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::checkWellPosedness
(
    const volTensorField& gradU,
    const cellSplit& split
)
{
    using namespace shearThickeningLocal;

    tmp<volScalarField> tnu(this->nu());
    const volScalarField& nu = tnu();

    // The exact (refined) minimum where it is written; elsewhere the sign
    // suffices and the search may stop once it is certain
    const bool exactAll =
        modeStiffness_.writeOpt() == IOobject::AUTO_WRITE
     && this->runTime_.writeTime();
    auto frozen = [&](const label celli)
    {
        const symmTensor E(symm(gradU[celli]));
        const symmTensor& Ec = split.Ec[celli];
        const scalar f = f_[celli];
        // the state the stress was just evaluated at (a jammed cell has
        // stopped the run already; limited ones are capped)
        const pressureState st
        {
            Pi_[celli], f, jammingPoint(f, params_), chi_[celli],
            jammed_[celli] > 0.5, false
        };
        return frozenState
        {
            nn_[celli], E, Ec, st, xi_[celli], regularised(), nu[celli],
            split.eigen.size() ? &split.eigen[celli] : nullptr
        };
    };

    label nBad = 0, worstCell = -1;
    scalar worst = GREAT;
    forAll(nn_, celli)
    {
        const scalar q =
            minModeStiffness(frozen(celli), params_, modes_, exactAll);
        modeStiffness_[celli] = q;
        wellPosed_[celli] = (q > 0) ? 1 : 0;
        if (!(q > 0))
        {
            ++nBad;
        }
        if (q < worst)
        {
            worst = q;
            worstCell = celli;
        }
    }
    if (!exactAll && worstCell >= 0 && worst < 0)
    {
        // the cell reported: its refined minimum
        worst = minModeStiffness(frozen(worstCell), params_, modes_, true);
        modeStiffness_[worstCell] = worst;
    }
    wellPosed_.correctBoundaryConditions();
    modeStiffness_.correctBoundaryConditions();

    const scalar worstLocal = worst;
    reduce(nBad, sumOp<label>());
    reduce(worst, minOp<scalar>());
    if (nBad == 0)
    {
        return;
    }
    const label nCells = returnReduce(nn_.size(), sumOp<label>());
    // the worst cell's label in the undecomposed mesh, known on every rank
    label worstGlobal = (worstLocal == worst && worstCell >= 0) ? globalCell(worstCell) : -1;
    reduce(worstGlobal, maxOp<label>());
    const Time& runTime = this->runTime_;
    if (illPosed_ == illPosedPolicy::stop)
    {
        FatalErrorInFunction
            << "Ill-posed: the frozen-state mode stiffness is negative in "
            << nBad << " of " << nCells << " cells at time "
            << runTime.timeName() << "; smallest " << worst << " [m2/s]"
            << " at cell " << worstGlobal
            << nl << "    The published model loses ellipticity in thickened"
            << " 2D and 3D flows (docs/wellposedness.md): grid-scale modes"
            << " grow.  Use the regularised model, or 'illPosed warn;' to"
            << " go on" << exit(FatalError);
    }
    if (!illPosedWarned_)
    {
        WarningInFunction
            << "Ill-posed: the frozen-state mode stiffness is negative in "
            << nBad << " cells at time " << runTime.timeName()
            << ": the model has lost ellipticity there and grid-scale"
            << " modes grow (docs/wellposedness.md).  Checked every "
            << illPosedCheck_ << " steps ('illPosed stop;' stops)" << endl;
        illPosedWarned_ = true;
    }
    Info<< "shearThickening: ill-posed in " << nBad << " of " << nCells
        << " cells; smallest mode stiffness " << worst << " at cell "
        << worstGlobal << endl;
}

} // End namespace laminarModels
} // End namespace Foam
