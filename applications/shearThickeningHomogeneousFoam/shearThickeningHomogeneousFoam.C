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
        csvFile  "postProcessing/homogeneous.csv";

    steadyOnly: the Pi branch of segment 1 is the smallest root (as a
    march from rest), of each later one the root nearest the previous
    segment's Pi (as a march continues it); a march reaches the same
    numbers when every segment is long enough to relax (strain >> 1/3).
    Each CSV row is flushed, so a run stopped by an error leaves whole rows.

    Every duration must be a whole number of deltaT (controlDict; with
    steadyOnly any positive duration); endTime is set to the total.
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

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Drive the shearThickening model with a uniform velocity gradient"
        " history (system/flowHistory) and write a CSV time series"
    );
    #include "setRootCase.H"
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

    phi = fvc::flux(U);   // oriented, and consistent with U from the start
    singlePhaseTransportModel laminarTransport(U, phi);
    autoPtr<incompressible::turbulenceModel> turbulence
    (
        incompressible::turbulenceModel::New(U, phi, laminarTransport)
    );
    modelType& model = refCast<modelType>(turbulence());

    IOdictionary history
    (
        IOobject
        (
            "flowHistory", runTime.system(), mesh,
            IOobject::MUST_READ, IOobject::NO_WRITE
        )
    );
    const List<Tuple2<scalar, tensor>> segments
    (
        history.get<List<Tuple2<scalar, tensor>>>("segments")
    );
    if (segments.empty())
    {
        FatalIOErrorInFunction(history)
            << "segments is empty" << exit(FatalIOError);
    }

    // steadyOnly does not march: durations need not be multiples of deltaT
    const bool steadyOnly = history.getOrDefault<Switch>("steadyOnly", false);

    // Segment boundaries as step counts so that they are hit exactly
    const scalar dt = runTime.deltaTValue();
    labelList lastStep(segments.size());
    label nTotal = 0;
    forAll(segments, segi)
    {
        const scalar n = segments[segi].first()/dt;
        const label ni = label(std::round(n));
        if (steadyOnly && segments[segi].first() > 0)
        {
            lastStep[segi] = 0;
            continue;
        }
        if (ni < 1 || mag(n - ni) > 1e-9*max(1, n))
        {
            FatalIOErrorInFunction(history)
                << "Duration " << segments[segi].first() << " of segment "
                << segi << " is not a positive multiple of deltaT = " << dt
                << exit(FatalIOError);
        }
        nTotal += ni;
        lastStep[segi] = nTotal;
    }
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

    // Step index of the start time (restart support)
    const label step0 = label(std::round(runTime.value()/dt));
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

    const fileName csvName
    (
        runTime.path()
       /history.getOrDefault<fileName>
        (
            "csvFile", "postProcessing/homogeneous.csv"
        )
    );
    mkDir(csvName.path());
    OFstream csv(csvName);
    csv.precision(15);
    csv << "time,strain,Sigma_xx,Sigma_xy,Sigma_xz,Sigma_yy,Sigma_yz,Sigma_zz,"
        << "nn_xx,nn_xy,nn_xz,nn_yy,nn_yz,nn_zz,xi,f,chi,Pi,eta_r" << nl;
    // (flushed with the first row: a run stopped at its start state
    // leaves an empty file, not a header without data)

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
    auto writeRow = [&](const tensor& L)
    {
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
