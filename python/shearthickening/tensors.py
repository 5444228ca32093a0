"""Symmetric tensors as 6-vectors in OpenFOAM's symmTensor order (xx, xy, xz, yy, yz, zz)."""
import numpy as np

COMPONENTS = ("xx", "xy", "xz", "yy", "yz", "zz")
_I = (0, 0, 0, 1, 1, 2)
_J = (0, 1, 2, 1, 2, 2)
I3 = np.eye(3)


def vec(A):
    """(..., 3, 3) symmetric -> (..., 6)."""
    A = np.asarray(A, dtype=float)
    return A[..., _I, _J]


def mat(v):
    """(..., 6) -> (..., 3, 3) symmetric."""
    v = np.asarray(v, dtype=float)
    A = np.empty(v.shape[:-1] + (3, 3))
    A[..., _I, _J] = v
    A[..., _J, _I] = v
    return A


def trace(A):
    return np.trace(A, axis1=-2, axis2=-1)


def ddot(A, B):
    """Double contraction A:B = A_ij B_ij over the last two axes."""
    return np.einsum("...ij,...ij->...", A, B)


def sym(A):
    return 0.5 * (A + np.swapaxes(A, -1, -2))


def rotation(axis, angle):
    """Rotation matrix about a unit axis (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return I3 + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
