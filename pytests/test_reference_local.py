"""Local model: closure, eigen-split, jamming coordinate, stiffness, pressure identity."""
import numpy as np
import pytest
import shearthickening as st
from shearthickening.tensors import ddot, trace, mat

rng = np.random.default_rng(1)


def randSym(n):
    return mat(rng.normal(size=(n, 6)))


def closureFull(A):
    """<nnnn>_ijkl of eq. (3), written out index by index (independent of closureContract)."""
    d = np.eye(3)
    trA = np.trace(A)
    Q = -(trA / 35) * (np.einsum("ij,kl->ijkl", d, d) + np.einsum("ik,jl->ijkl", d, d)
                       + np.einsum("il,jk->ijkl", d, d))
    Q += (np.einsum("ij,kl->ijkl", d, A) + np.einsum("ik,jl->ijkl", d, A) + np.einsum("il,jk->ijkl", d, A)
          + np.einsum("ij,kl->ijkl", A, d) + np.einsum("ik,jl->ijkl", A, d) + np.einsum("il,jk->ijkl", A, d)) / 7
    return Q


def test_closure_matches_eq3_written_out():
    for A, B in zip(randSym(20), randSym(20)):
        want = np.einsum("ijkl,kl->ij", closureFull(A), B)
        assert np.allclose(st.closureContract(B, A), want, rtol=0, atol=1e-13)


def test_closure_trace_identity_and_symmetry():
    A, B = randSym(100), randSym(100)
    C = st.closureContract(B, A)
    assert np.allclose(trace(C), ddot(A, B), atol=1e-13)
    assert np.array_equal(C, np.swapaxes(C, -1, -2))


@pytest.mark.parametrize("E", [np.diag([1.0, -1.0, 0.0]), np.diag([2.0, -1.0, -1.0]),
                               np.zeros((3, 3)), np.diag([1.0, 1.0, -2.0])])
def test_split_special_cases(E):
    Ec, Ee = st.splitE(E)
    assert np.allclose(Ec + Ee, E, atol=1e-15)
    assert np.all(np.linalg.eigvalsh(Ec) <= 1e-15) and np.all(np.linalg.eigvalsh(Ee) >= -1e-15)


def test_split_random():
    E = randSym(200)
    Ec, Ee = st.splitE(E)
    assert np.allclose(Ec + Ee, E, atol=1e-13)
    assert np.allclose(Ec @ Ee, 0, atol=1e-12)  # the two parts live on orthogonal eigenspaces
    assert np.all(np.linalg.eigvalsh(Ec) <= 1e-13)


def test_no_flow_gives_no_nan():
    p = st.Parameters()
    A = np.eye(3) * 0.3
    E = np.zeros((3, 3))
    Ec, _ = st.splitE(E)
    xi = st.jammingCoordinate(A, Ec)
    assert xi == 0
    roots, counts = st.solvePi(A[None], E[None], Ec[None], p)
    assert counts[0] == 1 and roots[0, 0] == 0  # Pi = 0, so f = 0
    S = st.particleStress(A, E, Ec, st.contactStiffness(xi, p.xiJ1, p), p)
    assert np.all(S == 0)


def test_stiffness_diverges_and_limit_policy():
    p = st.Parameters()
    assert st.contactStiffness(0.0, 0.8, p) == pytest.approx(p.chi0)
    assert st.contactStiffness(0.4, 0.8, p) == pytest.approx(4 * p.chi0)
    assert np.isinf(st.contactStiffness(0.8, 0.8, p))
    assert st.contactStiffness(0.9, 0.8, p.with_(chiMax=1e4)) == 1e4


def test_friction_fraction():
    assert st.frictionFraction(-1.0, 1.0) == 0 and st.frictionFraction(0.0, 1.0) == 0
    assert st.frictionFraction(2.0, 1.0) == pytest.approx(np.exp(-0.5))


def test_pressure_is_minus_trace_of_stress_over_3():
    """Every root satisfies Pi = -tr(Sigma(chi(f(Pi))))/3, checked through the full stress tensor."""
    p = st.Parameters(phi=0.57)  # S-shaped: up to three roots
    L = np.zeros((3, 3))
    L[0, 1] = 1.0
    A = st.steadyState(L, p.phi, p.beta)
    for rate in np.logspace(-3, 0, 25):
        E = 0.5 * rate * (L + L.T)
        Ec, _ = st.splitE(E)
        roots, counts = st.solvePi(A[None], E[None], Ec[None], p)
        for Pi in roots[0, :counts[0]]:
            xi = st.jammingCoordinate(A, Ec)
            chi = st.contactStiffness(xi, st.jammingPoint(st.frictionFraction(Pi, p.PiStar), p), p)
            S = st.particleStress(A, E, Ec, chi, p)
            assert -np.trace(S) / 3 == pytest.approx(Pi, rel=1e-12)
