/*---------------------------------------------------------------------------*\
    shearThickening: momentum coupling.  R() and devRhoReff() (OpenFOAM's
    sign: minus the physical stress), and divDevRhoReff(): the particle
    stress explicit plus the stabilisation pair, nuStab implicit on one side
    and explicit on the other (updateStabFlux, stabilisationExplicit);
    with wallGradient quadratic the wall faces of all of them take the
    quadratic gradient (shearThickeningWallGradient.C)
    Included by shearThickening.C (template class).
\*---------------------------------------------------------------------------*/

namespace Foam
{
namespace laminarModels
{

template<class BasicTurbulenceModel>
tmp<volSymmTensorField> shearThickening<BasicTurbulenceModel>::R() const
{
    return tmp<volSymmTensorField>
    (
        new volSymmTensorField
        (
            IOobject
            (
                IOobject::groupName("R", this->alphaRhoPhi_.group()),
                this->runTime_.timeName(),
                this->mesh_
            ),
            -Sigma_
        )
    );
}


template<class BasicTurbulenceModel>
tmp<volSymmTensorField>
shearThickening<BasicTurbulenceModel>::devRhoReff() const
{
    // the solvent's wall stress with the wall gradient of the momentum flux
    tmp<volTensorField> tgradU(fvc::grad(this->U_));
    if (wallGradient_ == wallGradientType::quadratic)
    {
        correctWallGradient(tgradU.ref(), false);
    }
    return tmp<volSymmTensorField>
    (
        new volSymmTensorField
        (
            IOobject
            (
                IOobject::groupName("devRhoReff", this->alphaRhoPhi_.group()),
                this->runTime_.timeName(),
                this->mesh_
            ),
            this->alpha_*this->rho_
           *(
              - dev(Sigma_)
              - this->nu()*dev(twoSymm(tgradU))
            )
        )
    );
}


template<class BasicTurbulenceModel>
void shearThickening<BasicTurbulenceModel>::updateStabFlux
(
    const volTensorField& gradU
)
{
    const fvMesh& mesh = this->mesh_;
    const volVectorField& U = this->U_;
    if (stencil_ == stabilisationStencil::compact)
    {
        stabFlux_ = mesh.magSf()*fvc::snGrad(U);
        surfaceVectorField::Boundary& bf = stabFlux_.boundaryFieldRef();
        forAll(bf, patchi)
        {
            if (quadraticWall(patchi))
            {
                bf[patchi] +=
                    mesh.magSf().boundaryField()[patchi]
                   *wallSnGradCorrection(patchi);
            }
        }
    }
    else
    {
        // wide: face-normal gradient interpolated from the model's cell
        // gradient, the stencil the particle stress sees.  An odd-even
        // mode of U has no cell gradient, so the implicit side damps it
        // instead of cancelling it.  Non-coupled boundary faces: compact
        // snGrad, so the pair cancels exactly there at convergence.
        // (a linear interpolation: Sf & its face value in one pass, the
        // same operations without the face tensor field)
        const ITstream& scheme =
            mesh.interpolationScheme("interpolate(" + gradU.name() + ')');
        const bool linearScheme =
            scheme.size() == 1 && scheme[0].isWord()
         && scheme[0].wordToken() == "linear";
        stabFlux_ =
            linearScheme
          ? linear<tensor>(mesh).dotInterpolate(mesh.Sf(), gradU)
          : mesh.Sf() & fvc::interpolate(gradU);
        surfaceVectorField::Boundary& bf = stabFlux_.boundaryFieldRef();
        forAll(bf, patchi)
        {
            const fvPatchVectorField& Up = U.boundaryField()[patchi];
            if (!Up.coupled() && !Up.empty())
            {
                bf[patchi] = mesh.magSf().boundaryField()[patchi]*Up.snGrad();
                if (quadraticWall(patchi))
                {
                    bf[patchi] +=
                        mesh.magSf().boundaryField()[patchi]
                       *wallSnGradCorrection(patchi);
                }
            }
        }
    }
    stabFluxValid_ = true;
}


template<class BasicTurbulenceModel>
tmp<volVectorField> shearThickening<BasicTurbulenceModel>::stabilisationExplicit
(
    const surfaceScalarField& nuPf,
    const volVectorField& U
) const
{
    // From the state of the last stress update (U, its boundary values and
    // gradient), like Sigma: the momentum equation then sees
    // Sigma(U_old) + nuStab (grad U - grad U_old), a linearisation about
    // the state the stress was evaluated at.  A wall velocity changed since
    // (a reversal through a table) acts through the implicit side at once
    // instead of being cancelled by a gradient that already contains it.
    return fvc::surfaceIntegrate(nuPf*stabFlux());
}


template<class BasicTurbulenceModel>
const surfaceVectorField&
shearThickening<BasicTurbulenceModel>::stabFlux() const
{
    if (!stabFluxValid_)
    {
        const_cast<shearThickening<BasicTurbulenceModel>&>(*this)
            .updateStabFlux(velocityGradient());
    }
    return stabFlux_;
}


template<class BasicTurbulenceModel>
tmp<fvVectorMatrix> shearThickening<BasicTurbulenceModel>::viscousLaplacian
(
    const tmp<volScalarField>& tgamma,
    const surfaceScalarField& nuPf,
    volVectorField& U
) const
{
    // laplacian(gamma, U) + laplacian(nuPf, U), under the solvent's scheme.
    // Where that scheme interpolates gamma linearly (Gauss linear ...), as
    // one matrix with the face viscosity interpolate(gamma) + nuPf: one
    // assembly and one non-orthogonal correction (a gradient of U) instead
    // of two, equal to round-off
    const volScalarField& gamma = tgamma();
    const word name("laplacian(" + gamma.name() + ',' + U.name() + ')');
    const ITstream& scheme = this->mesh_.laplacianScheme(name);
    if
    (
        scheme.size() > 1 && scheme[1].isWord()
     && scheme[1].wordToken() == "linear"
    )
    {
        return fvm::laplacian
        (
            surfaceScalarField("nuStabEff", linearInterpolate(gamma) + nuPf),
            U,
            name
        );
    }
    return fvm::laplacian(gamma, U) + fvm::laplacian(nuPf, U);
}


template<class BasicTurbulenceModel>
tmp<fvVectorMatrix> shearThickening<BasicTurbulenceModel>::momentumTerms
(
    const tmp<volSymmTensorField>& tparticle,
    const tmp<volTensorField>& tsolvent,
    const tmp<volScalarField>& tgamma,
    const surfaceScalarField& nuPf,
    volVectorField& U
) const
{
    // -div(particle) - div(solvent) - laplacian(gamma + nuPf, U) plus the
    // stabilisation's explicit side.  Where both divergences are Gauss
    // linear (the tutorials' and OpenFOAM's usual choice), one face flux of
    // the two stresses' sum and one surface integral of it less the
    // stabilisation's flux, instead of two fluxes and three integrals,
    // equal to round-off
    const word solventDiv("div(" + tsolvent().name() + ')');
    auto gaussLinear = [this](const word& name)
    {
        const ITstream& s = this->mesh_.divScheme(name);
        return
            s.size() == 2 && s[0].isWord() && s[0].wordToken() == "Gauss"
         && s[1].isWord() && s[1].wordToken() == "linear";
    };
    tmp<fvVectorMatrix> tEqn;
    if (gaussLinear("div(Sigma)") && gaussLinear(solventDiv))
    {
        const volTensorField stress(tparticle() + tsolvent());
        tparticle.clear();
        tsolvent.clear();
        tEqn =
          - fusedDivergence::stressFlux(stress, nuPf, stabFlux())
          - viscousLaplacian(tgamma, nuPf, U);
    }
    else
    {
        tEqn =
          - fvc::div(tparticle, "div(Sigma)")
          - fvc::div(tsolvent)
          - viscousLaplacian(tgamma, nuPf, U)
          + stabilisationExplicit(nuPf, U);
    }
    if (wallGradient_ == wallGradientType::quadratic)
    {
        // both laplacians' wall flux the quadratic one at convergence
        tEqn.ref() += wallGradientCorrection(tgamma(), nuPf, U);
    }
    return tEqn;
}


template<class BasicTurbulenceModel>
tmp<fvVectorMatrix>
shearThickening<BasicTurbulenceModel>::divDevRhoReff(volVectorField& U) const
{
    // nuStab (times the stabilisation factor) implicit on one side
    // (compact) and explicit on the other (stabilisationStencil)
    const surfaceScalarField nuPf
    (
        stabilisation_*fvc::interpolate(this->alpha_*this->rho_*nuStab_)
    );
    const tmp<volScalarField> gamma(this->alpha_*this->rho_*this->nuEff());
    return momentumTerms
    (
        this->alpha_*this->rho_*dev(Sigma_),
        gamma()*dev2(T(fvc::grad(U))),
        gamma,
        nuPf,
        U
    );
}


template<class BasicTurbulenceModel>
tmp<fvVectorMatrix>
shearThickening<BasicTurbulenceModel>::divDevRhoReff
(
    const volScalarField& rho,
    volVectorField& U
) const
{
    const surfaceScalarField nuPf
    (
        stabilisation_*fvc::interpolate(this->alpha_*rho*nuStab_)
    );
    const tmp<volScalarField> gamma(this->alpha_*rho*this->nuEff());
    return momentumTerms
    (
        this->alpha_*rho*dev(Sigma_),
        gamma()*dev2(T(fvc::grad(U))),
        gamma,
        nuPf,
        U
    );
}

} // End namespace laminarModels
} // End namespace Foam
