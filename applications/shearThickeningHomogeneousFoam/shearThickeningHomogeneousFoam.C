/*---------------------------------------------------------------------------*\
Application
    shearThickeningHomogeneousFoam

Description
    Homogeneous-flow driver for the shearThickening laminar model.  Imposes
    a piecewise-constant velocity gradient L(t) (L_ij = dv_i/dx_j) by
    setting U = L.x in every cell and boundary face, so that the library's
    own correct() (grad U, integration, Pi solve) is what is exercised.
    Momentum is not solved.  Writes one CSV row for the start state and one per time step (cell 0).

    system/flowHistory:
        segments                 // (duration (Lxx Lxy Lxz Lyx ... Lzz))
        (
            (5   (0 -1 0  0 0 0  0 0 0))
            (2   (0  1 0  0 0 0  0 0 0))
        );
        initialSteadyState  no;  // yes: nn(0) = steady state of segment 1
        steadyOnly  no;          // yes: no time marching; one row per
                                 // segment (at its end time) with the
                                 // steady nn of its L and its stress
        csvFile  "postProcessing/homogeneous.csv";   // or an absolute path
        gradientScale  1;        // multiplies every L: rates a dictionary
                                 // cannot hold (denormal 1e-320, say)

    steadyOnly: the Pi branch of segment 1 is the smallest root (as a
    march from rest), of each later one the root nearest the previous
    segment's Pi (as a march continues it); a march reaches the same
    numbers when every segment is long enough to relax (strain >> 1/3).
    Each CSV row is flushed, so a run stopped by an error leaves whole rows.

    Every duration must be a whole number of deltaT (controlDict; with
    steadyOnly any positive duration); endTime is set to the total.  Every
    L must be traceless and bounded (checked before the first step).  The
    model is built with U = L.x of the first step, so that its initialNN
    steady sees it.  Every fatal error ends as its message and exit 1.
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "singlePhaseTransportModel.H"
#include "turbulentTransportModel.H"
#include "shearThickening.H"
#include "Tuple2.H"
#include "OFstream.H"

using namespace Foam;

typedef laminarModels::shearThickening<incompressible::turbulenceModel>
    modelType;

// Check the history before anything runs: every duration a positive whole
// number of steps that a label can count, every L finite, bounded and
// traceless (the model is for incompressible flow)
labelList segmentSteps
(
    const IOdictionary& history,
    const List<Tuple2<scalar, tensor>>& segments,
    const scalar dt,
    const bool steadyOnly
)
{
    using shearThickeningLocal::maxMagnitude;
    labelList lastStep(segments.size());
    label nTotal = 0;
    forAll(segments, segi)
    {
        const scalar d = segments[segi].first();
        const tensor& L = segments[segi].second();
        const scalar magL = cmptMax(cmptMag(L));
        if (!(magL <= maxMagnitude))
        {
            FatalIOErrorInFunction(history)
                << "Segment " << segi << ": L = " << L << " has a component"
                << " beyond 1e50 (or not finite)"
                << exit(FatalIOError);
        }
        if (mag(tr(L)) > 1e-9*magL)
        {
            FatalIOErrorInFunction(history)
                << "Segment " << segi << ": tr(L) = " << tr(L)
                << " is not zero (allowed: |tr L| <= 1e-9 max|L_ij|): the"
                << " model is for incompressible flow" << exit(FatalIOError);
        }
        if (!(d > 0 && d < VGREAT))
        {
            FatalIOErrorInFunction(history)
                << "Duration " << d << " of segment " << segi
                << " is out of range; allowed: > 0" << exit(FatalIOError);
        }
        if (steadyOnly)
        {
            lastStep[segi] = 0;
            continue;
        }
        const scalar n = d/dt;
        if (!(n < labelMax - nTotal))
        {
            FatalIOErrorInFunction(history)
                << "Segment " << segi << " takes " << n << " steps of deltaT "
                << dt << ": the driver counts at most " << labelMax
                << " steps in all" << exit(FatalIOError);
        }
        const label ni = label(std::round(n));
        if (ni < 1 || mag(n - ni) > 1e-9*max(1, n))
        {
            FatalIOErrorInFunction(history)
                << "Duration " << d << " of segment " << segi
                << " is not a positive multiple of deltaT = " << dt
                << exit(FatalIOError);
        }
        nTotal += ni;
        lastStep[segi] = nTotal;
    }
    return lastStep;
}


// The CSV file: relative paths are under the case; the folder is made and
// the file opened, or a fatal error says why not
autoPtr<OFstream> openCsv(const IOdictionary& history, const Time& runTime)
{
    fileName name
    (
        history.getOrDefault<fileName>
        (
            "csvFile", "postProcessing/homogeneous.csv"
        )
    );
    name.expand();
    if (!name.isAbsolute())
    {
        name = runTime.path()/name;
    }
    if (!isDir(name.path()) && !mkDir(name.path()))
    {
        FatalIOErrorInFunction(history)
            << "csvFile " << name << ": cannot make the folder "
            << name.path() << " (a part of it is a file, or not writable)"
            << exit(FatalIOError);
    }
    autoPtr<OFstream> csv(new OFstream(name));
    if (isDir(name) || !csv().good())
    {
        FatalIOErrorInFunction(history)
            << "csvFile " << name << ": cannot open for writing"
            << (isDir(name) ? " (it is a folder)" : "") << exit(FatalIOError);
    }
    return csv;
}


int runDriver(const argList& args);

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Drive the shearThickening model with a uniform velocity gradient"
        " history (system/flowHistory) and write a CSV time series"
    );
    #include "setRootCase.H"

    // Every fatal error, OpenFOAM's own included (some abort with a
    // signal, e.g. wrong dimensions of nu), ends as its message and exit 1.
    // Exit here: argList's destructor would end the process with status 0
    FatalError.throwExceptions();
    FatalIOError.throwExceptions();
    try
    {
        return runDriver(args);
    }
    catch (const Foam::IOerror& err)
    {
        Serr<< nl << err << nl << "\nFOAM exiting\n" << endl;
    }
    catch (const Foam::error& err)
    {
        Serr<< nl << err << nl << "\nFOAM exiting\n" << endl;
    }
    std::exit(1);
}


int runDriver(const argList& args)
{
    #include "createTime.H"
    #include "createMesh.H"

    volVectorField U
    (
        IOobject
        (
            "U", runTime.timeName(), mesh,
            IOobject::MUST_READ, IOobject::AUTO_WRITE
        ),
        mesh
    );
    surfaceScalarField phi
    (
        IOobject("phi", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar(dimVelocity*dimArea, Zero)
    );

    IOdictionary history
    (
        IOobject
        (
            "flowHistory", runTime.system(), mesh,
            IOobject::MUST_READ, IOobject::NO_WRITE
        )
    );
    List<Tuple2<scalar, tensor>> segments
    (
        history.get<List<Tuple2<scalar, tensor>>>("segments")
    );
    // OpenFOAM reads no denormal number (strtod's range error): a scale
    // reaches those gradients by multiplication
    const scalar gradientScale = history.getCheckOrDefault<scalar>
    (
        "gradientScale", 1, [](const scalar s) { return s > 0 && s < VGREAT; }
    );
    for (auto& seg : segments)
    {
        seg.second() *= gradientScale;
    }
    if (segments.empty())
    {
        FatalIOErrorInFunction(history)
            << "segments is empty" << exit(FatalIOError);
    }

    // steadyOnly does not march: durations need not be multiples of deltaT
    const bool steadyOnly = history.getOrDefault<Switch>("steadyOnly", false);

    const scalar dt = runTime.deltaTValue();
    if (!(dt > 0 && dt < VGREAT))
    {
        FatalIOErrorInFunction(runTime.controlDict())
            << "deltaT = " << dt << " (controlDict: deltaT "
            << runTime.controlDict().lookup("deltaT")
            << ") is out of range; allowed: > 0" << exit(FatalIOError);
    }

    // Segment boundaries as step counts so that they are hit exactly
    const labelList lastStep(segmentSteps(history, segments, dt, steadyOnly));
    const label nTotal = lastStep.last();
    if (steadyOnly)
    {
        scalar total = 0;
        forAll(segments, segi) total += segments[segi].first();
        runTime.setEndTime(total);
    }
    else
    {
        runTime.setEndTime(nTotal*dt);
    }

    auto segmentOf = [&](const label step)
    {
        forAll(lastStep, segi)
        {
            if (step <= lastStep[segi]) return segi;
        }
        return lastStep.size() - 1;
    };
    auto strainRate = [](const tensor& L)
    {
        const symmTensor E(symm(L));
        return Foam::sqrt(2*(E && E));
    };

    // U = L.x: the Gauss gradient of a linear field is exact, and so is
    // its linear-interpolated flux (the model's fluxConsistent gradient
    // takes the face-normal velocity from phi)
    auto setVelocity = [&](const tensor& L)
    {
        U.primitiveFieldRef() = (L & mesh.C().primitiveField());
        forAll(U.boundaryField(), patchi)
        {
            U.boundaryFieldRef()[patchi] ==
                (L & mesh.C().boundaryField()[patchi]);
        }
        phi = fvc::flux(U);
    };

    // Step index of the start time (restart support)
    const scalar s0 = runTime.value()/dt;
    if (!(s0 > -0.5 && s0 < (steadyOnly ? labelMax : nTotal + 0.5)))
    {
        FatalErrorInFunction
            << "Start time " << runTime.timeName() << " is outside the"
            << " history (0 to " << nTotal*dt << ")" << exit(FatalError);
    }
    const label step0 = label(std::round(s0));

    // The model is built with the L that acts next in U, so that its
    // initialNN steady sees the velocity gradient of the first step
    setVelocity(segments[segmentOf(step0 + 1)].second());
    singlePhaseTransportModel laminarTransport(U, phi);
    autoPtr<incompressible::turbulenceModel> turbulence
    (
        incompressible::turbulenceModel::New(U, phi, laminarTransport)
    );
    modelType& model = refCast<modelType>(turbulence());

    scalar strain = 0;
    for (label k = 1; k <= step0; ++k)
    {
        strain += strainRate(segments[segmentOf(k)].second())*dt;
    }

    if (step0 == 0 && history.getOrDefault<Switch>("initialSteadyState", false))
    {
        const symmTensor Ass
        (
            shearThickeningLocal::steadyMicrostructure
            (
                segments[0].second(), model.parameters()
            )
        );
        model.nn().primitiveFieldRef() = Ass;
        model.nn().correctBoundaryConditions();
        model.nn().oldTime().primitiveFieldRef() = Ass;
        model.nn().oldTime().correctBoundaryConditions();
        Info<< "Initial nn = steady state of segment 0: " << Ass << endl;
    }

    autoPtr<OFstream> csvPtr(openCsv(history, runTime));
    OFstream& csv = csvPtr();
    const fileName csvName(csv.name());
    csv.precision(15);
    // The header goes with the first row: a run stopped at its start state
    // leaves an empty file, not a header without data
    bool header = false;

    if (steadyOnly && step0 != 0)
    {
        FatalIOErrorInFunction(history)
            << "steadyOnly yes needs start time 0 (found time "
            << runTime.timeName() << ")" << exit(FatalIOError);
    }

    if (!steadyOnly)
    {
        turbulence->validate();
    }

    auto writeRow = [&](const tensor& L)
    {
        if (!header)
        {
            csv << "time,strain,Sigma_xx,Sigma_xy,Sigma_xz,Sigma_yy,Sigma_yz,"
                << "Sigma_zz,nn_xx,nn_xy,nn_xz,nn_yy,nn_yz,nn_zz,xi,f,chi,Pi,"
                << "eta_r" << nl;
            header = true;
        }
        const scalar nuS = laminarTransport.nu()()[0];
        const symmTensor& S = model.Sigma()[0];
        const symmTensor& A = model.nn()[0];
        const symmTensor E(symm(L));
        const scalar EE = E && E;
        const scalar etaR = EE > VSMALL ? (S && E)/(2*nuS*EE) : 0;

        csv << runTime.value() << ',' << strain;
        for (direction c = 0; c < 6; ++c) csv << ',' << S.component(c);
        for (direction c = 0; c < 6; ++c) csv << ',' << A.component(c);
        csv << ',' << model.xi()[0] << ',' << model.f()[0]
            << ',' << model.chi()[0] << ',' << model.Pi()[0]
            << ',' << etaR << endl;   // whole rows even if a later step stops
    };

    if (steadyOnly)
    {
        // One 6x6 solve per segment instead of a march: nn = steady state
        // of L, then the stress as after any step.  Time advances by the
        // segment's duration, so the old-time Pi is the previous segment's
        const label nCells = mesh.nCells();
        const scalar cpuS = runTime.elapsedCpuTime();
        forAll(segments, segi)
        {
            const tensor& L = segments[segi].second();
            runTime.setDeltaT(segments[segi].first(), false);
            ++runTime;
            const symmTensor Ass
            (
                shearThickeningLocal::steadyMicrostructure
                (
                    L, model.parameters()
                )
            );
            model.nn().primitiveFieldRef() = Ass;
            model.nn().correctBoundaryConditions();
            setVelocity(L);
            model.initialiseXi(true);   // regularised: the steady xi
            model.updateStress(segi > 0);
            strain += strainRate(L)*segments[segi].first();
            writeRow(L);
        }
        const scalar cpu = runTime.elapsedCpuTime() - cpuS;
        Info<< "Steady states " << segments.size() << ", cells " << nCells
            << ", model CPU " << cpu << " s" << nl
            << "CSV: " << csvName << nl << "End" << endl;
        return 0;
    }

    // Row of the start state (t = 0 or the restart time): its nn with the
    // L that acts next, as the reference tabulates its first point
    {
        const tensor& L = segments[segmentOf(step0 + 1)].second();
        setVelocity(L);
        if (step0 == 0 && !model.xiRead())
        {
            model.initialiseXi(true);   // regularised: xi_inst under this L
        }
        model.updateStress();
        writeRow(L);
    }

    Info<< "\nStarting time loop: " << nTotal - step0 << " steps\n" << endl;
    const scalar cpu0 = runTime.elapsedCpuTime();
    label nDone = 0;

    while (runTime.run())
    {
        ++runTime;
        const label step = label(std::round(runTime.value()/dt));
        const tensor& L = segments[segmentOf(step)].second();

        setVelocity(L);
        turbulence->correct();
        ++nDone;

        strain += strainRate(L)*dt;
        writeRow(L);

        runTime.write();
    }

    const scalar cpu = runTime.elapsedCpuTime() - cpu0;
    Info<< "Steps " << nDone << ", cells " << mesh.nCells()
        << ", model CPU " << cpu << " s = "
        << (nDone ? 1e6*cpu/(nDone*mesh.nCells()) : 0)
        << " us per cell per step" << nl
        << "CSV: " << csvName << nl << "End" << endl;

    return 0;
}
