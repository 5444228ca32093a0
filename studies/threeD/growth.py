"""Issue 27: the growth of the strongly thickened box (gammaDot_r 1, regularisation xiRelaxation3D)
against the linear theory of the regularised equations (docs/threeD.md, section 3a, last part).

    .venv/bin/python -m studies.threeD.growth theory [--ells 0.02 0.05 0.1] [--N 40]
    .venv/bin/python -m studies.threeD.growth cfd [--ells 0.02] [--meshes 24 48] [--steps 0.02 2.5e-4]
                                                  [--amp 1e-7] [--stabilisation 1] [--stencil wide|compact]
                                                  [--strain S] [--correctors 4] [--extrapolate] [--out DIR]
    .venv/bin/python -m studies.threeD.growth figure docs/threeD_growthBox.png

Theory: the exact linearisation of plane Couette flow (walls y = 0, 1, top wall at gammaDot_r, nu =
rho = PiStar = 1, phi 0.56) about its homogeneous steady state, for the 2D modes of the box,
exp(i k_x x + s t) with k_x = 2 pi m (the box's cyclic length is 1): Chebyshev collocation in y,
stream function with no-slip walls, the nn and xi perturbations with the base flow's advection
(i k_x y), xi zeroGradient at the walls as in cases/box3d, the state's Jacobians of
studies.threeD.threed (the chosen model, section 2). The unbounded estimate is the same operator
with d/dy = i k_y and no walls (the frozen-coefficient analysis of section 2a).

CFD: the planar box (studies.box3d.box, --planar), from the steady 1D state plus noise of size amp
in nn; the largest |U_y| every step (fieldMinMax) and, from the written fields, the amplitude of
the x-Fourier modes m = 1, 2, 3 of U_y (largest over y); the growth rate (per unit strain) is the
slope of log amplitude over the second half of the linear phase, which ends where the largest
|U_y| first exceeds CAP of the wall speed (or at the end of the run).
"""
import argparse
import re
from pathlib import Path

import numpy as np
import scipy.linalg
from scipy.optimize import brentq

from shearthickening.foamcase import readDat, readField
from shearthickening.params import Parameters
from studies import ROOT
from studies.box3d import box
from . import threed as T

RATE = 1.0      # gammaDot_r of the box
CAP = 1e-4      # largest |U_y| (of the wall speed) that ends the linear phase (saturation near 4e-2)
MODES = (1, 2, 3)


# ---------------------------------------------------------------- theory

def jacobians(rate=RATE):
    """State Jacobians of the chosen model at the homogeneous steady shear (smooth split: branch 0)."""
    p = Parameters(phi=0.56)
    return T.jacobians(T.baseState(p, T.CHOSEN, rate), p, T.CHOSEN, 0)


def _cheb(N):
    """Chebyshev points on [0, 1] (y = 1 first) and the differentiation matrix (Trefethen's cheb)."""
    x = np.cos(np.pi * np.arange(N + 1) / N)
    c = np.r_[2.0, np.ones(N - 1), 2.0] * (-1.0) ** np.arange(N + 1)
    dX = x[:, None] - x[None, :]
    D = np.outer(c, 1 / c) / (dX + np.eye(N + 1))
    D -= np.diag(D.sum(1))
    return 2 * D, (x + 1) / 2


def _operator(J, kx, ell, D, y, rho):
    """(A, B) of s B q = A q for q = (psi, the state's n fields), with u = d psi/dy, v = -i kx psi:
    the curl of the momentum balance, rho (s + i kx gd y)(D^2 - kx^2) psi = i kx D(S_xx - S_yy)
    + (D^2 + kx^2) S_xy, and the state rows (s + i kx gd y) x = Rx x + RL dL + decay, the decay of
    xi's gradient term (gd/gammaXi) ell^2 (D^2 - kx^2) xi."""
    n, gd, M = J["n"], J["gd"], len(y)
    I, Y, ik, D2 = np.eye(M), np.diag(y), 1j * kx, D @ D
    Eop = {0: ik * D, 1: 0.5 * (D2 + kx * kx * I), 3: -ik * D}        # vec(dE): xx, xy, yy
    Lop = {0: ik * D, 1: D2, 3: kx * kx * I, 4: -ik * D}              # dL_ij at column 3i + j
    S = lambda c: np.hstack([sum(J["C"][c, j] * o for j, o in Eop.items())]  # noqa: E731
                            + [J["Cx"][c, m] * I for m in range(n)])
    A = np.zeros((M * (1 + n),) * 2, complex)
    B = np.zeros_like(A)
    A[:M] = ik * D @ (S(0) - S(3)) + (D2 + kx * kx * I) @ S(1)
    A[:M, :M] -= rho * ik * gd * Y @ (D2 - kx * kx * I)
    B[:M, :M] = rho * (D2 - kx * kx * I)
    for a in range(n):
        r = slice(M * (1 + a), M * (2 + a))
        A[r, :M] = sum(J["RL"][a, c] * o for c, o in Lop.items())
        for b in range(n):
            A[r, M * (1 + b):M * (2 + b)] = J["Rx"][a, b] * I
        A[r, r] -= ik * gd * Y
        B[r, r] = I
    xi = slice(M * 7, M * 8)     # the state: vec(A), then xi
    A[xi, xi] += gd / T.CHOSEN.gammaXi * ell ** 2 * (D2 - kx * kx * I)
    return A, B


def boxRates(J, m, ell, N=40, rho=1.0):
    """Eigenvalues s/gammaDot of the box's modes with k_x = 2 pi m, largest real part first."""
    D, y = _cheb(N)
    A, B = _operator(J, 2 * np.pi * m, ell, D, y, rho)
    M = N + 1
    xi = 7 * M
    bcs = [(0, np.eye(M)[0]), (N, np.eye(M)[N]), (1, D[0]), (N - 1, D[N])]    # psi = dpsi/dy = 0
    for row, op in bcs:
        A[row], B[row] = 0, 0
        A[row, :M] = op
    if ell > 0:
        for b in (0, N):                                                       # d xi/dy = 0
            A[xi + b], B[xi + b] = 0, 0
            A[xi + b, xi:xi + M] = D[b]
    lam = scipy.linalg.eig(A, B, right=False)
    lam = lam[np.isfinite(lam) & (np.abs(lam) < 1e8)] / J["gd"]
    return lam[np.argsort(-lam.real)]


def unboundedRate(J, kx, ky, ell):
    """Largest Re(s)/gammaDot of the Fourier mode (kx, ky) in unbounded shear, frozen coefficients."""
    A, B = _operator(J, kx, ell, np.array([[1j * ky]]), np.zeros(1), 0.0)
    lam = scipy.linalg.eig(A, B, right=False)
    return float(lam[np.isfinite(lam)].real.max() / J["gd"])


def marginalEll(J, modes=MODES, N=40):
    """The ell beyond which every box mode (k_x = 2 pi m, m in modes) decays (bisection)."""
    g = lambda e: max(boxRates(J, m, e, N)[0].real for m in modes)  # noqa: E731
    return float(brentq(g, 0.01, 0.3, xtol=1e-4))


def theory(ells, N=40):
    J = jacobians()
    ky = np.pi * np.arange(1, 41)
    print(f"\n## Theory, gammaDot_r {RATE:g}: largest s/gammaDot of the box's modes (walls, N {N} and {N + 16}) "
          "| unbounded estimate, k_y = pi j, largest over j >= 1 (j of it); m 1 with its imaginary part")
    print("| ell | " + " | ".join(f"m {m}: box | unbounded" for m in MODES) + " |")
    print("|---|" + "---|---|" * len(MODES))
    for ell in ells:
        cells = []
        for m in MODES:
            s = [boxRates(J, m, ell, n)[0] for n in (N, N + 16)]
            su = [unboundedRate(J, 2 * np.pi * m, k, ell) for k in ky]
            j = int(np.argmax(su))
            im = f" {s[0].imag:+.1f}i" if m == 1 else ""
            cells.append(f"{s[0].real:.1f}{im} ({s[1].real:.1f}) | {su[j]:.1f} (j {j + 1})")
        print(f"| {ell:g} | " + " | ".join(cells) + " |")
    print(f"every box mode decays for ell > {marginalEll(J, N=N):.4f} (m 1 alone: {marginalEll(J, (1,), N):.4f}); "
          f"Stokes (rho 0), ell 0.02, m 1: {boxRates(J, 1, 0.02, N, rho=0.0)[0].real:.1f}")
    print("unbounded, ell 0.02, k (2 pi, pi) and its mirror (2 pi, -pi): "
          f"{unboundedRate(J, 2 * np.pi, np.pi, 0.02):.1f}, {unboundedRate(J, 2 * np.pi, -np.pi, 0.02):.1f}")
    kyU = np.linspace(1, 40, 391) * np.pi
    f = lambda e: max(unboundedRate(J, 2 * np.pi * m, k, e) for m in MODES for k in kyU)  # noqa: E731
    print(f"unbounded estimate, k_y >= pi: every mode decays for ell > {brentq(f, 0.05, 0.5, xtol=1e-3):.3f}")


# ---------------------------------------------------------------- CFD

def strainFor(ell, step):
    """Run length: the linear phase from noise 1e-7 (about 11 e-foldings of the largest |U_y|) and
    some of the saturation; slowly growing or decaying cases (ell > 0.03) over strain 1 or more."""
    return 0.12 + 40 * step if ell <= 0.03 else 1.0 + 100 * step


def caseDir(out, ell, n, step, stabilisation=1.0, stencil="wide"):
    return Path(out) / f"ell{ell:g}-n{n}-s{step:g}-stab{stabilisation:g}-{stencil}"


def ensureCase(case, n, ell, step, amp=1e-7, stabilisation=1.0, stencil="wide", writes=60, strain=None,
               correctors=4):
    """Run the planar box n^2 at RATE into case unless a finished run is there, to the strain
    (None: strainFor), with `correctors` pressure correctors (the case's 4 by default); fields
    written about `writes` times (a multiple of the step). Returns pimpleFoam's exit status (0 if
    reused)."""
    log = Path(case, "log.pimpleFoam")
    if log.exists() and "\nEnd" in log.read_text():
        return 0
    strain = strain or strainFor(ell, step)
    every = max(1, round(strain / writes / step)) * step
    status, _ = box.runBox(case, 1, 7200, gammaDot_r=RATE, ampNN=amp, n=n, endTime=strain / RATE,
                           deltaT=step / RATE, ell=ell, threeD=True, planar=True, gammaXi=T.CHOSEN.gammaXi,
                           monitorEvery=1, writeInterval=every / RATE, stencil=stencil, nCorrectors=correctors,
                           coeffs=None if stabilisation == 1 else {"stabilisation": float(stabilisation)})
    return status


def series(case, n):
    """(strain, largest |U_y|) every step; (strain of each write, amplitudes of modes MODES of U_y)."""
    mm = readDat(Path(case, "postProcessing", "fieldMinMax", "0", "fieldMinMax.dat"))
    times = sorted((d for d in Path(case).iterdir() if re.fullmatch(r"[0-9.e+-]+", d.name) and float(d.name) > 0
                    and Path(d, "U").exists()), key=lambda d: float(d.name))
    amps = []
    for d in times:
        Uy = readField(Path(d, "U"))[:, 1].reshape(n, n)        # blockMesh order: x fastest, then y
        F = 2 * np.abs(np.fft.rfft(Uy, axis=1)) / n
        amps.append([F[:, m].max() for m in MODES])
    return (mm[:, 0] * RATE, np.maximum(-mm[:, 3], mm[:, 4]),
            np.array([float(d.name) * RATE for d in times]), np.array(amps))


def fitRate(t, a, tEnd):
    """Slope of log a against strain over [tEnd/2, tEnd] (least squares)."""
    sel = (t >= 0.5 * tEnd) & (t <= tEnd)
    if sel.sum() < 3:
        return float("nan")
    return float(np.polyfit(t[sel], np.log(a[sel]), 1)[0])


def measure(case, n):
    """Growth rates of the largest |U_y| and of the modes MODES in the linear phase, its end (strain)
    and whether the run left it."""
    t, uy, tw, amps = series(case, n)
    over = np.nonzero(uy > CAP)[0]
    tEnd = t[over[0]] if len(over) else t[-1]
    return dict(Uy=fitRate(t, uy, tEnd), modes=[fitRate(tw, amps[:, i], tEnd) for i in range(len(MODES))],
                tEnd=tEnd, nonlinear=bool(len(over)))


def extrapolate(s):
    """Limit of s1, s2, s3 (steps in a constant ratio) whose changes shrink by a constant factor q:
    s3 + (s3 - s2) q/(1 - q), q = (s3 - s2)/(s2 - s1)."""
    q = (s[2] - s[1]) / (s[1] - s[0])
    return s[2] + (s[2] - s[1]) * q / (1 - q)


def cfd(ells, meshes, steps, amp, stabilisation, stencil, out, extrapolated=False, strain=None, correctors=4):
    print(f"\n## CFD, planar box, gammaDot_r {RATE:g}, noise {amp:g} in nn, stabilisation {stabilisation:g}, "
          f"stencil {stencil}: growth rate per unit strain in the linear phase (largest |U_y| < {CAP:g})")
    print("| ell | mesh | strain step | largest U_y | " + " | ".join(f"mode m {m}" for m in MODES)
          + " | phase ends at strain | CPU s |")
    print("|---|---|---|---|" + "---|" * len(MODES) + "---|---|")
    for ell in ells:
        for n in meshes:
            m1 = []
            for step in steps:
                case = caseDir(out, ell, n, step, stabilisation, stencil)
                if strain:
                    case = case.with_name(case.name + f"-strain{strain:g}")
                if correctors != 4:
                    case = case.with_name(case.name + f"-corr{correctors}")
                status = ensureCase(case, n, ell, step, amp, stabilisation, stencil, strain=strain,
                                    correctors=correctors)
                r = measure(case, n)
                end = f"{r['tEnd']:.3g}" + ("" if r["nonlinear"] else " (run end, still linear)")
                if status:
                    end += f" (pimpleFoam exit {status})"
                cpu = re.findall(r"ExecutionTime = ([0-9.e+-]+) s", Path(case, "log.pimpleFoam").read_text())
                print(f"| {ell:g} | {n}^2 | {step:g} | {r['Uy']:.1f} | " + " | ".join(f"{x:.1f}" for x in r["modes"])
                      + f" | {end} | {float(cpu[-1]) if cpu else float('nan'):.0f} |", flush=True)
                m1.append(r["modes"][0])
            if extrapolated and len(m1) >= 3:
                print(f"  ell {ell:g}, {n}^2, mode m 1, step to 0: {extrapolate(m1[-3:]):.1f} (from the last three)")


# ---------------------------------------------------------------- figure

FIG = (  # (mesh, stencil, steps) of the right panel; the left one: the first row's cases
    (48, "wide", (0.02, 5e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5)),
    (24, "wide", (0.02, 5e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5)),
    (48, "compact", (1e-3, 2.5e-4, 6.25e-5)),
    (24, "compact", (1e-3, 2.5e-4, 6.25e-5)),
)


def figure(png, out, amp=1e-7):
    """Left: the largest |U_y| against strain, ell 0.02, 48^2, several strain steps. Right: the
    growth rate of mode m 1 against the step (FIG), and the theory's."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for n, stencil, steps in FIG:
        rates = []
        for step in steps:
            case = caseDir(out, 0.02, n, step, 1.0, stencil)
            ensureCase(case, n, 0.02, step, amp, 1.0, stencil)
            rates.append(measure(case, n)["modes"][0])
            if (n, stencil) == FIG[0][:2] and step in (0.02, 2e-3, 2.5e-4, 6.25e-5):
                t, uy, _, _ = series(case, n)
                a.semilogy(t, uy, label=f"strain step {step:g}")
        b.semilogx(steps, rates, "o-", label=f"CFD {n}$^2$, {stencil} stencil")
    a.set(xlabel="strain", ylabel=r"largest $|U_y|$ / wall speed", xlim=(0, 0.8),
          title=rf"planar box {FIG[0][0]}$^2$, $\dot\gamma_r$ 1, $\ell$ 0.02, noise 1e-7 in $nn$")
    a.legend(fontsize=8)
    s = boxRates(jacobians(), 1, 0.02)[0].real
    b.axhline(s, color="k", ls="--", label=f"theory, box mode m 1: {s:.0f}")
    b.set(xlabel="strain step", ylabel=r"growth rate of mode m 1, $s/\dot\gamma$", ylim=(0, None),
          title=r"$\ell$ 0.02: the growth rate against the step")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=("theory", "cfd", "figure"))
    ap.add_argument("png", nargs="?", help="figure: the file to write")
    ap.add_argument("--ells", type=float, nargs="+", default=[0.02, 0.05, 0.1])
    ap.add_argument("--N", type=int, default=40, help="theory: Chebyshev points in y")
    ap.add_argument("--meshes", type=int, nargs="+", default=[24, 48])
    ap.add_argument("--steps", type=float, nargs="+", default=[0.02, 2.5e-4],
                    help="cfd: strain per step")
    ap.add_argument("--amp", type=float, default=1e-7, help="cfd: the noise in nn (relative)")
    ap.add_argument("--stabilisation", type=float, default=1.0, help="cfd: the factor on nuStab")
    ap.add_argument("--stencil", default="wide", choices=("wide", "compact"),
                    help="cfd: numerics { stabilisationStencil } (default wide, the library's)")
    ap.add_argument("--correctors", type=int, default=4, help="cfd: PISO pressure correctors (the case's 4)")
    ap.add_argument("--strain", type=float, help="cfd: the run's strain (default: strainFor)")
    ap.add_argument("--extrapolate", action="store_true",
                    help="cfd: the step -> 0 limit of mode m 1 from the last three steps (a constant ratio)")
    ap.add_argument("--out", default=str(ROOT / "output" / "threeD-growth"), help="where the cases run")
    a = ap.parse_args(argv)
    if a.what == "theory":
        theory(a.ells, a.N)
    elif a.what == "cfd":
        cfd(a.ells, a.meshes, a.steps, a.amp, a.stabilisation, a.stencil, a.out, a.extrapolate, a.strain, a.correctors)
    else:
        if not a.png:
            ap.error("figure: give the PNG to write")
        figure(a.png, a.out, a.amp)


if __name__ == "__main__":
    main()
