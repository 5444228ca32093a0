/*---------------------------------------------------------------------------*\
    shearThickening: the wall-normal velocity gradient (wallGradient
    linear | quadratic).

    linear (default): OpenFOAM's one-sided snGrad (u_w - u_P)/d1 on every
    patch, first order at the face: with the wall force fixed by the
    momentum balance the wall cell's velocity is off by u'' d1^2/2, and the
    whole profile inside is built on it (README, Pipe).

    quadratic: on wall patches whose U fixes the value, the derivative at
    the wall of the parabola through the wall value u_w (s = 0), the wall
    cell u_P (s = d1) and the cell beyond the face of the wall cell opposite
    the wall face u_2 (s = d2), s the distance from the wall along its normal:
        du/ds = -u_w (1/d1 + 1/d2) + u_P d2/(d1 (d2 - d1))
              - u_2 d1/(d2 (d2 - d1)),
    uniform cells: snGrad = (8 u_w - 9 u_P + u_2)/(3 h), second order.
    It replaces snGrad in the model's wall velocity gradient (the wall
    faces' stress), in the solvent's laplacian and in both sides of the
    nuStab pair; the laplacians stay implicit in the one-sided form and the
    difference (quadratic - linear) is added explicitly with the current U,
    so the flux is the quadratic one whenever U has converged (outer
    iterations, steady state), with the matrix unchanged.

    The second cell is found through the opposite face of the wall cell
    (hexahedra, prisms): an internal face, a coupled face (processor or
    cyclic: the neighbour's value and centre from the patch, so a
    decomposition cutting next to the wall is handled), or another boundary
    face (its value at its centre).  A wall cell without an opposite face
    stops with a fatal error.
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

#include "wallFvPatch.H"

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
bool shearThickening<BasicTurbulenceModel>::quadraticWall
(
    const label patchi
) const
{
    return
        wallGradient_ == wallGradientType::quadratic
     && isA<wallFvPatch>(this->mesh_.boundary()[patchi])
     && this->U_.boundaryField()[patchi].fixesValue();
}


template<class BasicTurbulenceModel>
tmp<vectorField>
shearThickening<BasicTurbulenceModel>::wallSnGradCorrection
(
    const label patchi,
    scalarField* extraCoeff
) const
{
    const fvMesh& mesh = this->mesh_;
    const volVectorField& U = this->U_;
    const fvPatch& pp = mesh.boundary()[patchi];
    const fvPatchVectorField& Up = U.boundaryField()[patchi];

    tmp<vectorField> tdq(new vectorField(pp.size(), Zero));
    if (!quadraticWall(patchi))
    {
        return tdq;
    }
    vectorField& dq = tdq.ref();
    if (extraCoeff)
    {
        extraCoeff->setSize(pp.size());
    }

    const vectorField snGradLinear(Up.snGrad());
    const vectorField nf(pp.nf());
    const vectorField& Cf = pp.Cf();
    const vectorField& C = mesh.C().primitiveField();
    const labelUList& fc = pp.faceCells();
    const cellList& cells = mesh.cells();
    const faceList& faces = mesh.faces();
    const labelUList& own = mesh.owner();
    const labelUList& nei = mesh.neighbour();
    const polyBoundaryMesh& pbm = mesh.boundaryMesh();

    // Values and centres beyond coupled faces, per patch on demand
    PtrList<vectorField> nbrU(pbm.size());
    PtrList<vectorField> nbrDelta(pbm.size());

    forAll(pp, i)
    {
        const label celli = fc[i];
        const label facei = pp.start() + i;
        const label oppi = cells[celli].opposingFaceLabel(facei, faces);

        vector u2(Zero), x2(Zero);
        if (oppi < 0)
        {
            FatalErrorInFunction
                << "wallGradient quadratic: cell " << celli
                << " at face " << i << " of wall patch " << pp.name()
                << " has no face opposite the wall face, so no second cell"
                << " for the wall gradient (a layer of hexahedra or prisms"
                << " at the wall is needed); use 'wallGradient linear;'"
                << exit(FatalError);
        }
        if (mesh.isInternalFace(oppi))
        {
            const label other = own[oppi] == celli ? nei[oppi] : own[oppi];
            u2 = U[other];
            x2 = C[other];
        }
        else
        {
            const label patchj = pbm.whichPatch(oppi);
            const label j = oppi - pbm[patchj].start();
            const fvPatchVectorField& Uj = U.boundaryField()[patchj];
            if (Uj.coupled())
            {
                if (!nbrU.set(patchj))
                {
                    nbrU.set(patchj, Uj.patchNeighbourField().ptr());
                    nbrDelta.set(patchj, mesh.boundary()[patchj].delta().ptr());
                }
                u2 = nbrU[patchj][j];
                x2 = C[celli] + nbrDelta[patchj][j];
            }
            else if (Uj.empty())
            {
                FatalErrorInFunction
                    << "wallGradient quadratic: the face of cell " << celli
                    << " opposite face " << i << " of wall patch "
                    << pp.name() << " is on the empty patch "
                    << pbm[patchj].name() << exit(FatalError);
            }
            else
            {
                u2 = Uj[j];
                x2 = mesh.Cf().boundaryField()[patchj][j];
            }
        }

        const scalar d1 = nf[i] & (Cf[i] - C[celli]);
        const scalar d2 = nf[i] & (Cf[i] - x2);
        if (!(d1 > 0 && d2 > (1 + 1e-6)*d1))
        {
            FatalErrorInFunction
                << "wallGradient quadratic: at face " << i
                << " of wall patch " << pp.name() << " (cell " << celli
                << ") the second point is not beyond the wall cell along"
                << " the wall normal (distances " << d1 << ", " << d2
                << "); use 'wallGradient linear;'" << exit(FatalError);
        }

        // outward normal gradient = -du/ds at s = 0
        const vector snGradQuadratic
        (
            Up[i]*(1/d1 + 1/d2)
          - U[celli]*d2/(d1*(d2 - d1))
          + u2*d1/(d2*(d2 - d1))
        );
        dq[i] = snGradQuadratic - snGradLinear[i];
        if (extraCoeff)
        {
            (*extraCoeff)[i] = d2/(d1*(d2 - d1)) - 1/d1;
        }
    }
    return tdq;
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::correctWallGradient
(
    volTensorField& gradU,
    const bool tangentialOnly
) const
{
    const fvMesh& mesh = this->mesh_;
    volTensorField::Boundary& gbf = gradU.boundaryFieldRef();
    forAll(gbf, patchi)
    {
        if (!quadraticWall(patchi))
        {
            continue;
        }
        const vectorField n(mesh.boundary()[patchi].nf());
        vectorField dq(wallSnGradCorrection(patchi));
        if (tangentialOnly)
        {
            dq -= n*(n & dq);
        }
        gbf[patchi] += n*dq;
    }
}


template<class BasicTurbulenceModel>
tmp<fvVectorMatrix>
shearThickening<BasicTurbulenceModel>::wallGradientCorrection
(
    const volScalarField& gamma,
    const surfaceScalarField& gammaStab,
    const volVectorField& U
) const
{
    // Minus the wall-face flux of laplacian(gamma + gammaStab, U), quadratic
    // minus linear.  Its u_P part, (c - 1/d1) u_P with c the u_P coefficient
    // of the parabola, is implicit (Sp) and lagged (its explicit twin with
    // the current U), the rest explicit: then the lagged remainder is only
    // u_2's small share (1/9 of the diagonal on uniform cells).  All of it
    // explicit puts a lagged -(1/h) u_P against the implicit 2/h, and where
    // the model's tangent viscosity exceeds nuStab the iteration (pair and
    // wall stress together) went into a period-2 oscillation (pipe, G 30,
    // 20 cells).
    const fvMesh& mesh = this->mesh_;
    surfaceVectorField flux
    (
        IOobject
        (
            "wallGradientFlux",
            this->runTime_.timeName(),
            mesh,
            IOobject::NO_READ,
            IOobject::NO_WRITE,
            false
        ),
        mesh,
        dimensioned<vector>
        (
            gamma.dimensions()*dimArea*U.dimensions()/dimLength, Zero
        )
    );
    volScalarField::Internal sp
    (
        IOobject
        (
            "wallGradientSp",
            this->runTime_.timeName(),
            mesh,
            IOobject::NO_READ,
            IOobject::NO_WRITE,
            false
        ),
        mesh,
        dimensioned<scalar>(gamma.dimensions()/dimArea, Zero)
    );
    surfaceVectorField::Boundary& fb = flux.boundaryFieldRef();
    forAll(fb, patchi)
    {
        if (quadraticWall(patchi))
        {
            scalarField extra;
            const vectorField dq(wallSnGradCorrection(patchi, &extra));
            const scalarField gMagSf
            (
                (gamma.boundaryField()[patchi] + gammaStab.boundaryField()[patchi])
               *mesh.magSf().boundaryField()[patchi]
            );
            fb[patchi] = gMagSf*dq;
            const labelUList& fc = mesh.boundary()[patchi].faceCells();
            forAll(fc, i)
            {
                sp[fc[i]] += gMagSf[i]*extra[i]/mesh.V()[fc[i]];
            }
        }
    }
    tmp<fvVectorMatrix> tcorr(fvm::Sp(sp, U));
    tcorr.ref() -= sp*U.internalField();
    tcorr.ref() -= fvc::surfaceIntegrate(flux)().internalField();
    return tcorr;
}


template<class BasicTurbulenceModel>
wordList shearThickening<BasicTurbulenceModel>::quadraticWallPatches() const
{
    DynamicList<word> names;
    forAll(this->mesh_.boundary(), patchi)
    {
        if (quadraticWall(patchi))
        {
            names.append(this->mesh_.boundary()[patchi].name());
        }
    }
    return wordList(names);
}

} // End namespace laminarModels
} // End namespace Foam
