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

    auto checkPoint = [&](const tensor& G, const scalar nuS, const string& at)
    {
        if (!(nuS >= 1/maxMagnitude && nuS <= maxMagnitude))
        {
            FatalErrorInFunction
                << "Solvent viscosity nu = " << nuS << " at " << at.c_str()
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
                << "Velocity gradient diverging at " << at.c_str()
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
                << " at " << at.c_str() << proc.c_str() << " at time "
                << runTime.timeName() << " is beyond 1e100 (the steady state"
                << " is reached after a strain of about 10/beta: use a"
                << " smaller deltaT)" << exit(FatalError);
        }
    };

    forAll(gradU, celli)
    {
        checkPoint(gradU[celli], nu[celli], "cell " + Foam::name(globalCell(celli)));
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
            checkPoint
            (
                gp[facei], nup[facei],
                "face " + Foam::name(facei) + " of patch " + gp.patch().name()
            );
        }
    }
}

} // End namespace laminarModels
} // End namespace Foam
