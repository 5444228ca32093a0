/*---------------------------------------------------------------------------*\
    shearThickening: checks of what the model is given at every stress
    evaluation (time step, solvent viscosity, velocity gradient), so that
    bad input or a diverging flow stops with a message naming the cell and
    the time instead of a floating-point trap further down.
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
label shearThickening<BasicTurbulenceModel>::globalCell(const label celli) const
{
    return cellAddressing_.size() == this->mesh_.nCells()
        ? cellAddressing_[celli] : celli;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::checkGrowth
(
    const scalar gdtLocal,
    const label celli
) const
{
    // The largest strain per step max|dU_i/dx_j| deltaT (about the Courant
    // number in a resolved flow) of the last three time steps; within a
    // step (outer correctors) the largest evaluation counts
    scalar gdt = gdtLocal;
    reduce(gdt, maxOp<scalar>());
    label at = (gdtLocal == gdt && celli >= 0) ? globalCell(celli) : -1;
    reduce(at, maxOp<label>());
    const label ti = this->runTime_.timeIndex();
    if (ti != growthTimeIndex_)
    {
        stepStrain_[0] = stepStrain_[1];
        stepStrain_[1] = stepStrain_[2];
        stepStrain_[2] = gdt;
        growthTimeIndex_ = ti;
    }
    else
    {
        stepStrain_[2] = max(stepStrain_[2], gdt);
    }
    // Unresolved in time and doubling twice in a row: a diverging coupling
    // grows like that (a factor of 3 to 15 per step) well before any
    // number overflows; a resolved start-up does not
    const scalar s0 = stepStrain_[0], s1 = stepStrain_[1], s2 = stepStrain_[2];
    if (s2 > 10 && s0 > 0 && s1 > 2*s0 && s2 > 2*s1)
    {
        FatalErrorInFunction
            << "Flow diverging at time " << this->runTime_.timeName()
            << ": the strain per step max |dU_i/dx_j| deltaT grew "
            << s0 << " -> " << s1 << " -> " << s2
            << " over the last three steps (largest at cell " << at << ")"
            << nl << "    The pressure-velocity coupling is not converging:"
            << " use a smaller deltaT (Courant number below 1), more"
            << " correctors, or the PIMPLE settings of docs/spatial.md"
            << " (Pressure-velocity coupling: outer correctors with"
            << " consistent yes and residualControl)"
            << (params_.limit ? ".  A capped chi (jamming limit) makes the"
                " flow stiff: it needs the smaller deltaT" : "")
            << exit(FatalError);
    }
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::checkInputs
(
    const volTensorField& gradU,
    const volScalarField& nu,
    const scalar dt
) const
{
    using shearThickeningLocal::maxMagnitude;
    const Time& runTime = this->runTime_;
    const string proc
    (
        Pstream::parRun() ? " of processor " + Foam::name(Pstream::myProcNo())
      : ""
    );

    if (!(dt > 0 && dt < VGREAT))
    {
        FatalErrorInFunction
            << "Time step deltaT = " << dt << " at time "
            << runTime.timeName() << "; allowed: deltaT > 0 (controlDict)"
            << exit(FatalError);
    }

    scalar gdtMax = -1;     // the largest strain per step, and where
    label gdtCell = -1;
    // where a cell (patchi < 0) or boundary face is: built for a message
    // only (a string per cell and step cost as much as the checks)
    auto where = [&](const label patchi, const label i) -> string
    {
        return patchi < 0
          ? "cell " + Foam::name(globalCell(i))
          : "face " + Foam::name(i) + " of patch "
          + this->mesh_.boundary()[patchi].name();
    };
    auto checkPoint = [&]
    (
        const tensor& G, const scalar nuS, const label patchi, const label i
    )
    {
        if (!(nuS >= 1/maxMagnitude && nuS <= maxMagnitude))
        {
            FatalErrorInFunction
                << "Solvent viscosity nu = " << nuS << " at "
                << where(patchi, i).c_str()
                << proc.c_str() << " at time " << runTime.timeName()
                << "; allowed: 1e-50 <= nu <= 1e50 (transportProperties)"
                << exit(FatalError);
        }
        // A diverging flow shows first in its velocity gradient: beyond
        // maxMagnitude, or (with advection, i.e. a spatial flow) a strain
        // per step beyond 1e6, which no mesh resolves (in a resolved flow
        // |L| deltaT is of the order of the Courant number)
        const scalar g = cmptMax(cmptMag(G));
        const bool spatial = advection_;
        if (!(g <= maxMagnitude) || (spatial && !(g*dt <= 1e6)))
        {
            FatalErrorInFunction
                << "Velocity gradient diverging at " << where(patchi, i).c_str()
                << proc.c_str() << " at time " << runTime.timeName()
                << ": max |dU_i/dx_j| = " << g << ", times deltaT " << g*dt
                << " (allowed: |dU_i/dx_j| <= 1e50"
                << (spatial ? ", times deltaT <= 1e6 with advection on" : "")
                << ")" << nl
                << "    Check deltaT against the Courant number, the boundary"
                << " conditions and the mesh" << exit(FatalError);
        }
        // beta |L| dt enters the matrix exponential: any strain per step is
        // exact there, but not one beyond double precision
        if (!(g*dt <= 1e100))
        {
            FatalErrorInFunction
                << "Strain per step max |dU_i/dx_j| deltaT = " << g*dt
                << " at " << where(patchi, i).c_str() << proc.c_str() << " at time "
                << runTime.timeName() << " is beyond 1e100 (the steady state"
                << " is reached after a strain of about 10/beta: use a"
                << " smaller deltaT)" << exit(FatalError);
        }
    };

    // every cell: one test of what checkPoint checks, which then runs
    // (and stops with its message) only where that test fails
    const scalarField& nuI = nu.primitiveField();
    const bool spatial = advection_;
    forAll(gradU, celli)
    {
        const scalar g = cmptMax(cmptMag(gradU[celli]));
        const scalar gdt = g*dt;
        const scalar nuS = nuI[celli];
        if
        (
            !(nuS >= 1/maxMagnitude && nuS <= maxMagnitude && g <= maxMagnitude
           && (!spatial || gdt <= 1e6) && gdt <= 1e100)
        )
        {
            checkPoint(gradU[celli], nuS, -1, celli);
        }
        if (gdt > gdtMax)
        {
            gdtMax = gdt;
            gdtCell = celli;
        }
    }
    if (advection_)
    {
        checkGrowth(gdtMax, gdtCell);
    }
    forAll(gradU.boundaryField(), patchi)
    {
        const fvPatchTensorField& gp = gradU.boundaryField()[patchi];
        if (gp.coupled())
        {
            continue;
        }
        const fvPatchScalarField& nup = nu.boundaryField()[patchi];
        forAll(gp, facei)
        {
            checkPoint(gp[facei], nup[facei], patchi, facei);
        }
    }
}

} // End namespace laminarModels
} // End namespace Foam
