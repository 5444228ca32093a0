/*---------------------------------------------------------------------------*\
    shearThickening: the wall-normal velocity gradient (wallGradient
    linear | quadratic).

    linear (default): OpenFOAM's one-sided snGrad (u_w - u_P)/d1 on every
    patch, first order at the face: with the wall force fixed by the
    momentum balance the wall cell's velocity is off by u'' d1^2/2, and the
    whole profile inside is built on it (docs/spatial.md, Pipe).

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
List<wallGradientStencil>
shearThickening<BasicTurbulenceModel>::wallStencils(const label patchi) const
{
    const fvMesh& mesh = this->mesh_;
    const volVectorField& U = this->U_;
    const fvPatch& pp = mesh.boundary()[patchi];

    List<wallGradientStencil> st(pp.size());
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
        wallGradientStencil& w = st[i];
        const label celli = fc[i];
        const label facei = pp.start() + i;
        const label oppi = cells[celli].opposingFaceLabel(facei, faces);
        w.face = oppi;
        w.patch = -1;

        vector x2(Zero);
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
            w.u2 = U[other];
            x2 = C[other];
        }
        else
        {
            const label patchj = pbm.whichPatch(oppi);
            const label j = oppi - pbm[patchj].start();
            const fvPatchVectorField& Uj = U.boundaryField()[patchj];
            w.patch = patchj;
            w.patchFace = j;
            if (Uj.coupled())
            {
                if (!nbrU.set(patchj))
                {
                    nbrU.set(patchj, Uj.patchNeighbourField().ptr());
                    nbrDelta.set(patchj, mesh.boundary()[patchj].delta().ptr());
                }
                w.u2 = nbrU[patchj][j];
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
                w.u2 = Uj[j];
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
        w.cw = 1/d1 + 1/d2;
        w.cP = d2/(d1*(d2 - d1));
        w.c2 = d1/(d2*(d2 - d1));
    }
    return st;
}


template<class BasicTurbulenceModel>
tmp<vectorField>
shearThickening<BasicTurbulenceModel>::wallSnGradCorrection
(
    const label patchi
) const
{
    const volVectorField& U = this->U_;
    const fvPatch& pp = this->mesh_.boundary()[patchi];
    const fvPatchVectorField& Up = U.boundaryField()[patchi];

    tmp<vectorField> tdq(new vectorField(pp.size(), Zero));
    if (!quadraticWall(patchi))
    {
        return tdq;
    }
    vectorField& dq = tdq.ref();
    const List<wallGradientStencil> st(wallStencils(patchi));
    const vectorField snGradLinear(Up.snGrad());
    const labelUList& fc = pp.faceCells();
    forAll(st, i)
    {
        dq[i] =
            st[i].cw*Up[i] - st[i].cP*U[fc[i]] + st[i].c2*st[i].u2
          - snGradLinear[i];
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
    // minus linear, implicit: the wall cell's coefficient raised to the
    // parabola's, the second cell's coupling added to the wall cell's row
    // (an internal face, or the coupled patch's boundaryCoeffs), the wall
    // value in the source.  Still an M-matrix (the added coupling has the
    // sign of the laplacian's), no longer symmetric, so both halves are
    // allocated everywhere (the same solver on every rank).  Lagging the
    // second cell instead keeps steady states but, with the model's stiff
    // wall stress, overshoots the stress after a wall-speed jump
    // (docs/numerics.md).  (The steady path lags it: below.)
    const fvMesh& mesh = this->mesh_;
    tmp<fvVectorMatrix> tcorr
    (
        new fvVectorMatrix(U, gamma.dimensions()*dimLength*U.dimensions())
    );
    fvVectorMatrix& m = tcorr.ref();
    scalarField& diag = m.diag();
    scalarField& upper = m.upper();
    scalarField& lower = m.lower();
    vectorField& source = m.source();
    const labelUList& own = mesh.owner();

    forAll(mesh.boundary(), patchi)
    {
        if (!quadraticWall(patchi))
        {
            continue;
        }
        const fvPatch& pp = mesh.boundary()[patchi];
        const fvPatchVectorField& Up = U.boundaryField()[patchi];
        const List<wallGradientStencil> st(wallStencils(patchi));
        const scalarField& dc = pp.deltaCoeffs();
        const labelUList& fc = pp.faceCells();
        const scalarField gMagSf
        (
            (gamma.boundaryField()[patchi] + gammaStab.boundaryField()[patchi])
           *pp.magSf()
        );
        forAll(st, i)
        {
            const wallGradientStencil& w = st[i];
            const label celli = fc[i];
            diag[celli] += gMagSf[i]*(w.cP - dc[i]);
            source[celli] += gMagSf[i]*(w.cw - dc[i])*Up[i];
            const scalar a2 = gMagSf[i]*w.c2;
            if (steady_)
            {
                // steady path: the second cell from the previous iterate.
                // SIMPLEC's 1/rAU - H1 takes H1 from the transposed
                // coefficients, and with the coupling implicit the second
                // cell's row loses its margin, which stalls the iteration
                // (docs/numerics.md).  The fixed point is the same
                source[celli] += a2*w.u2;
            }
            else if (w.patch < 0)
            {
                (own[w.face] == celli ? upper : lower)[w.face] -= a2;
            }
            else if (U.boundaryField()[w.patch].coupled())
            {
                m.boundaryCoeffs()[w.patch][w.patchFace] +=
                    a2*pTraits<vector>::one;
            }
            else
            {
                source[celli] += a2*w.u2;
            }
        }
    }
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
