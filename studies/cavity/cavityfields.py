"""The written fields of a lid-driven cavity run (cases/cavityRegularised, n x n cells of the
unit square, one cell deep), cell by cell: the velocity gradient the model sees, how many roots
the pressure equation has in every cell (the reference's root finder), how steep the pressure's
response is and where f jumps between neighbours.

    from studies.cavity import cavityfields as cf
    s = cf.state(case, "2500")
    roots, counts = cf.roots(s)

Cells of blockMesh's single block, uniform or graded (simpleGrading): c = i + n j (i along x,
j along y; checked against the written cell centres); internal faces are numbered by owner cell,
the x-neighbour before the y-neighbour (checked against phi's length). Other meshes (several
blocks, refineMesh) are refused.
"""
from pathlib import Path

import numpy as np
from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

from shearthickening.foamcase import cellCentres, readField
from shearthickening.local import splitE
from shearthickening.params import fromCoeffsDict
from shearthickening.pressure import solvePiReduced
from shearthickening.tensors import ddot

DEPTH = 0.1           # the cavity's blockMeshDict: one cell 0.1 deep
LID = 0.1             # lid speed scale: u = 16 LID x^2 (1 - x)^2


def params(case):
    """The model's coefficients of a case (constant/turbulenceProperties, shearThickeningCoeffs;
    nu and PiStar are 1 in the cavity, the reduced units the reference works in)."""
    tp = ParsedParameterFile(str(Path(case) / "constant" / "turbulenceProperties"))
    coeffs = tp.content["laminar"]["shearThickeningCoeffs"]
    return fromCoeffsDict(dict(coeffs))


def _grid(a, n):
    return a.reshape(n, n, *a.shape[1:])    # [j, i, ...]


def _faces(c):
    """Face positions (n + 1,) of a row of hexahedra from their centres c (n,), from the wall at 0:
    each centre lies halfway between its two faces."""
    f = np.zeros(c.size + 1)
    for k, ck in enumerate(c):
        f[k + 1] = 2 * ck - f[k]
    return f


def grid(case, time):
    """Cell centres x, y (n,) and face positions xf, yf (n + 1,) of blockMesh's single n x n block
    of the unit square, uniform or graded, from the written cell centres (foamcase.cellCentres:
    postProcess writes them at `time` the first time). ValueError for any other mesh."""
    C = cellCentres(case, str(time))
    N = C.shape[0]
    n = int(round(np.sqrt(N)))
    if n * n == N:
        x, y = C[:n, 0], C[::n, 1]
        xf, yf = _faces(x), _faces(y)
        X, Y = np.meshgrid(x, y)                                   # [j, i]: c = i + n j
        # the rows and columns line up, the faces close on the wall at 1 (1e-14 per cell: the
        # recursion's round-off is a few 1e-16 per cell)
        if (np.all(np.diff(xf) > 0) and np.all(np.diff(yf) > 0) and abs(xf[-1] - 1) < 1e-14 * n
                and abs(yf[-1] - 1) < 1e-14 * n and np.allclose(C[:, 0], X.ravel(), rtol=0, atol=1e-14)
                and np.allclose(C[:, 1], Y.ravel(), rtol=0, atol=1e-14)):
            return x, y, xf, yf
    raise ValueError(f"{case}: cavityfields reads blockMesh's single n x n block of the unit square (cells "
                     f"ordered i + n j, uniform or graded); this mesh's {N} cells are not one")


def state(case, time):
    """Fields at a written time as [j, i] grids: U (n, n, 3), L = dU_i/dx_j (n, n, 3, 3) as the
    library forms it (Gauss gradient of the face velocity: linear interpolation, its normal part
    from phi; walls: the wall velocity), nn as A (n, n, 3, 3), xi, Pi, f, phi on x and y faces;
    cell centres x, y (n,), widths dx, dy (n,) and areas (n, n)."""
    d = Path(case) / str(time)
    x, y, xf, yf = grid(case, time)
    n = x.size
    dx, dy = np.diff(xf), np.diff(yf)
    U = _grid(readField(d / "U"), n)
    phi = readField(d / "phi")
    if phi.size != 2 * n * (n - 1):
        raise ValueError(f"{case}: {phi.size} internal faces, not a single-block {n} x {n} mesh")
    # internal faces by owner c = i + n j: (c, c+1) if i < n-1, then (c, c+n) if j < n-1
    ii, jj = np.meshgrid(np.arange(n), np.arange(n))           # [j, i]
    hasX, hasY = (ii < n - 1).ravel(), (jj < n - 1).ravel()
    slots = hasX.astype(int) + hasY.astype(int)
    start = np.concatenate([[0], np.cumsum(slots)[:-1]])
    phiX = phi[start[hasX]].reshape(n, n - 1)                  # face (i+1/2, j)
    phiY = phi[(start + hasX)[hasY]].reshape(n - 1, n)         # face (i, j+1/2)
    # face velocities: interior linear (the owner's weight: the face's distance to the neighbour's
    # centre over the centres' distance), normal part from phi
    wx = ((x[1:] - xf[1:-1]) / np.diff(x))[None, :, None]
    wy = ((y[1:] - yf[1:-1]) / np.diff(y))[:, None, None]
    Ux = wx * U[:, :-1] + (1 - wx) * U[:, 1:]
    Ux[..., 0] = phiX / (dy[:, None] * DEPTH)
    Uy = wy * U[:-1] + (1 - wy) * U[1:]
    Uy[..., 1] = phiY / (dx[None, :] * DEPTH)
    lid = np.zeros((n, 3))
    lid[:, 0] = 16 * LID * x ** 2 * (1 - x) ** 2               # at the lid's face centres, above the cells'
    zero = np.zeros((n, 1, 3))
    east = np.concatenate([Ux, zero], axis=1)
    west = np.concatenate([zero, Ux], axis=1)
    north = np.concatenate([Uy, lid[None]], axis=0)
    south = np.concatenate([zero.transpose(1, 0, 2), Uy], axis=0)
    L = np.zeros((n, n, 3, 3))
    L[..., :, 0] = (east - west) / dx[None, :, None]       # dU_i/dx
    L[..., :, 1] = (north - south) / dy[:, None, None]     # dU_i/dy
    nn = _grid(readField(d / "nn"), n)
    A = nn[..., [0, 1, 2, 1, 3, 4, 2, 4, 5]].reshape(n, n, 3, 3)
    return {"case": Path(case), "n": n, "x": x, "y": y, "dx": dx, "dy": dy, "area": dy[:, None] * dx[None, :],
            "U": U, "L": L, "A": A, "xi": _grid(readField(d / "xi"), n), "Pi": _grid(readField(d / "Pi"), n),
            "f": _grid(readField(d / "f"), n), "phiX": phiX, "phiY": phiY}


def reduced(s, p):
    """The pressure equation's coefficients per cell, u = Pi/PiStar = ul + bb chi(xi, xiJ(f(u)))
    (pressure.solvePi with the state's xi): ul, bb, xi as flat arrays."""
    E = 0.5 * (s["L"] + np.swapaxes(s["L"], -1, -2))
    Ec, _ = splitE(E)
    A = s["A"]
    ul = -(p.etaS / 3.0) * p.alpha * ddot(A, E) / p.PiStar
    bb = (p.etaS / 3.0) * (-ddot(A, Ec)) / p.PiStar
    return ul.ravel(), bb.ravel(), s["xi"].ravel()


def roots(s, p=None):
    """Every root Pi of every cell's pressure equation (the reference's scan of the whole range):
    (roots (N, K) ascending, NaN-padded; counts (N,)), cells c = i + n j."""
    p = p or params(s["case"])
    r, counts = solvePiReduced(*reduced(s, p), p)
    return r * p.PiStar, counts


def gain(s, p=None, rel=1e-4):
    """d ln Pi / d ln |Ec| per cell at fixed nn and xi (the contact term scaled by 1 -+ rel, the
    root nearest the written Pi followed): about 1 for a plain response, large near a fold of
    the pressure equation, where a small change of the rate moves Pi (and f) by much."""
    p = p or params(s["case"])
    ul, bb, xi = reduced(s, p)
    out = []
    for k in (1 - rel, 1 + rel):
        r, _ = solvePiReduced(ul, bb * k, xi, p)
        d = np.abs(np.arcsinh(r) - np.arcsinh(s["Pi"].ravel()[:, None] / p.PiStar))
        out.append(np.take_along_axis(r, np.argmin(np.where(np.isnan(d), np.inf, d), axis=1)[:, None], 1)[:, 0])
    with np.errstate(invalid="ignore", divide="ignore"):
        return (np.log(np.abs(out[1])) - np.log(np.abs(out[0]))) / (np.log1p(rel) - np.log1p(-rel))


def jumps(q):
    """Jumps of a cell field (n, n) across the internal faces: (dx (n, n-1), dy (n-1, n))."""
    return np.diff(q, axis=1), np.diff(q, axis=0)


def shearRate(s):
    """E_xy = (du/dy + dv/dx)/2 per cell: where it changes sign, the compressive axis of E turns
    by 90 degrees (the interior is shear dominated), so the fabric there reverses."""
    return 0.5 * (s["L"][..., 0, 1] + s["L"][..., 1, 0])


def nearReversal(s, width=2):
    """Cells within `width` cells of a face across which E_xy changes sign ((n, n) bool), and the
    same for the faces (dx, dy): a face is there if one of its cells is."""
    e = shearRate(s)
    dx, dy = jumps(np.sign(e))
    m = np.zeros(e.shape, bool)
    m[:, 1:] |= dx != 0
    m[:, :-1] |= dx != 0
    m[1:] |= dy != 0
    m[:-1] |= dy != 0
    for _ in range(width - 1):
        g = m.copy()
        g[:, 1:] |= m[:, :-1]
        g[:, :-1] |= m[:, 1:]
        g[1:] |= m[:-1]
        g[:-1] |= m[1:]
        m = g
    return m, (m[:, 1:] | m[:, :-1], m[1:] | m[:-1])


def faceMasks(s, faces, region=None, wall=2):
    """The faces marked (dx, dy masks) and the others away from the walls (both cells at least
    `wall` cells from every wall: the lid's corners, where the lid meets the side walls, are not
    the interior's resolution), both with their two cells in `region` (an (n, n) cell mask; None:
    all): ((there x, there y), (elsewhere x, elsewhere y))."""
    k = np.arange(s["n"])
    inner = (k >= wall) & (k < s["n"] - wall)
    c = (inner[:, None] & inner[None, :]) & (True if region is None else region)
    ix, iy = c[:, 1:] & c[:, :-1], c[1:] & c[:-1]
    return (faces[0] & ix, faces[1] & iy), (~faces[0] & ix, ~faces[1] & iy)


def faceJumps(s, q, faces, region=None):
    """Largest |jump| of the cell field q across the faces marked and across the others
    (faceMasks, in region): (there, elsewhere); NaN where there are no such faces (a coarse mesh:
    every face of the region within 2 cells of E_xy = 0, or none 2 cells off the walls)."""
    d = [np.abs(x) for x in jumps(q)]
    out = []
    for m in faceMasks(s, faces, region):
        v = np.concatenate([d[0][m[0]], d[1][m[1]]])
        out.append(v.max() if v.size else np.nan)
    return tuple(out)


def strainZeros(s):
    """Points where the strain rate vanishes (E_xx = E_xy = 0; in 2D incompressible flow E_yy =
    -E_xx): there the principal axes of E, which the fabric follows, turn by 180 degrees around
    the point, and f drops to 0 around it. Each square of four neighbouring cell centres where
    both components change sign gets the zero of the plane fitted to them (least squares):
    rows (x, y, distance to the nearest cell centre in cells): how the cells sample the
    cone-shaped rate there (0: a cell centre on the zero, 0.71 at a cell corner). On a graded
    mesh the plane is fitted in cell indices and mapped between the square's centres."""
    E = 0.5 * (s["L"] + np.swapaxes(s["L"], -1, -2))
    q = np.stack([E[..., 0, 0], E[..., 0, 1]], axis=-1)          # (n, n, 2)
    x, y = s["x"], s["y"]
    out = []
    for j in range(s["n"] - 1):
        for i in range(s["n"] - 1):
            b = q[j:j + 2, i:i + 2].reshape(4, 2)
            if np.all(b[:, 0] > 0) or np.all(b[:, 0] < 0) or np.all(b[:, 1] > 0) or np.all(b[:, 1] < 0):
                continue
            X = np.array([[1, 0, 0], [1, 1, 0], [1, 0, 1], [1, 1, 1]], float)   # (1, di, dj)
            c = np.linalg.lstsq(X, b, rcond=None)[0]                             # (3, 2)
            G = c[1:].T                                                           # d(Exx, Exy)/d(i, j)
            if abs(np.linalg.det(G)) < 1e-300:
                continue
            d = np.linalg.solve(G, -c[0])
            if not np.all((d >= -0.5) & (d <= 1.5)):   # the plane's zero within half a cell of the square
                continue
            jj, ii = j + int(round(d[1])), i + int(round(d[0]))
            if 0 <= jj < s["n"] and 0 <= ii < s["n"]:
                out.append((x[i] + d[0] * (x[i + 1] - x[i]), y[j] + d[1] * (y[j + 1] - y[j]),
                            np.hypot(*(d - np.round(d))), np.abs(d - 0.5).max(), i + d[0], j + d[1]))
    out = sorted(out, key=lambda r: r[3])   # the most central square first; one zero per cell
    keep = []
    for r in out:
        if all(np.hypot(r[4] - k[4], r[5] - k[5]) > 1.5 for k in keep):   # apart in cells
            keep.append(r)
    return np.array([k[:3] for k in keep]).reshape(-1, 3)


def primaryZero(s):
    """The primary vortex's strain-free point (the highest of strainZeros): (x, y, distance to the
    nearest cell centre in cells), or None where the mesh has none (8 x 8: no square of four cell
    centres brackets the zero of both E_xx and E_xy, the vortex's centre is not resolved)."""
    z = strainZeros(s)
    return z[np.argmax(z[:, 1])] if z.size else None


def noZero(s):
    """The line that says a mesh has no strain-free point (primaryZero None), and why."""
    return (f"{s['n']} x {s['n']} ({s['case'].name}): no strain-free point found (no square of four neighbouring "
            "cell centres where E_xx and E_xy both change sign around the zero of their plane): the mesh does "
            "not resolve the primary vortex's centre")
