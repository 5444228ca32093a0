"""Unit velocity gradients for the standard flows, scaled so that sqrt(2 E:E) = 1.

Then gammaDot = sqrt(2 E:E) is the shear rate in simple shear and the strain
is gammaDot t in every flow. Each flow carries the frame (flow, gradient,
vorticity axes) its shear observables refer to, or None for extensions.
"""
from dataclasses import dataclass
import numpy as np
from .tensors import rotation

_AXIS = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class Flow:
    name: str
    Lhat: np.ndarray
    frame: tuple | None = None   # (i, j, k): flow, gradient, vorticity, for shear flows
    R: np.ndarray | None = None  # rotation applied to the canonical flow


def shear(plane="xy"):
    """Simple shear v_i = gammaDot x_j for plane 'ij' (default v_x = gammaDot y)."""
    if len(plane) != 2 or plane[0] not in _AXIS or plane[1] not in _AXIS or plane[0] == plane[1]:
        raise ValueError(f"shear plane {plane!r}: use two different axes out of x, y, z, e.g. 'xy'")
    i, j = _AXIS[plane[0]], _AXIS[plane[1]]
    k = 3 - i - j
    L = np.zeros((3, 3))
    L[i, j] = 1.0
    return Flow(f"shear-{plane}", L, (i, j, k))


def shearL(rate, flow=0, grad=1):
    """The velocity gradient of simple shear at `rate`: L[flow, grad] = rate."""
    L = np.zeros((3, 3))
    L[flow, grad] = rate
    return L


def planar():
    """Planar extension: stretch along x, compress along y."""
    return Flow("planar", np.diag([0.5, -0.5, 0.0]))


def uniaxial():
    """Uniaxial extension along x."""
    return Flow("uniaxial", np.diag([1.0, -0.5, -0.5]) / np.sqrt(3.0))


def rotated(flow, axis, angle):
    """The same flow seen in a frame rotated by `angle` (radians) about `axis`: L' = R L R^T."""
    R = rotation(axis, angle)
    return Flow(f"{flow.name}-rotated", R @ flow.Lhat @ R.T, flow.frame, R)


def byName(name, plane="xy"):
    if name == "shear":
        return shear(plane)
    if name == "planar":
        return planar()
    if name == "uniaxial":
        return uniaxial()
    raise ValueError(f"flow {name!r}: choose shear, planar or uniaxial")
