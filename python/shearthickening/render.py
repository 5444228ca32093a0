"""Offscreen pyvista pictures of a 2D (planar, one cell deep) case: the
microstructure nn as ellipses, the friction fraction f and the velocity.

    from shearthickening.render import renderPlanar
    renderPlanar("cases/cavityRegularised", "cavity.png", title="cavity")

Reads the case directly with VTK's OpenFOAM reader (no foamToVTK; symmetric
tensors come in VTK's order xx yy zz xy yz xz), at the latest written time or
the one given.  Works on any planar mesh (empty direction z): the ellipses sit
in the cells holding a regular grid of `glyphs` points along the longer side (one
per cell on a coarser mesh), so a contraction or a cylinder mesh is drawn as well
as the square cavity.
f must have been written (`writeFields (f ...)` in shearThickeningCoeffs).
Offscreen rendering uses EGL (Debian: libegl1, libegl-mesa0, libgl1-mesa-dri).
"""
import os
from pathlib import Path

import numpy as np

VTK6 = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2))   # VTK's symmetric-tensor order


def _pv():
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import pyvista as pv
    pv.OFF_SCREEN = True
    return pv


def tensors(a6, order=VTK6):
    """(N, 6) symmetric tensor components -> (N, 3, 3)."""
    a6 = np.asarray(a6, float)
    T = np.zeros((a6.shape[0], 3, 3))
    for k, (i, j) in enumerate(order):
        T[:, i, j] = T[:, j, i] = a6[:, k]
    return T


def readPlanar(case, time=None):
    """(time, internal mesh as a pyvista UnstructuredGrid with cell data) of an OpenFOAM case."""
    pv = _pv()
    case = Path(case)
    foam = next(iter(sorted(case.glob("*.foam"))), None)
    if foam is None:
        foam = case / f"{case.name}.foam"
        foam.touch()
    r = pv.OpenFOAMReader(str(foam))
    r.cell_to_point_creation = False
    r.disable_all_patch_arrays()
    r.enable_patch_array("internalMesh")
    times = [t for t in r.time_values if t > 0] or r.time_values
    t = times[-1] if time is None else min(times, key=lambda x: abs(x - time))
    r.set_active_time_value(t)
    return t, r.read()["internalMesh"]


def ellipses(centres, T, scale, resolution=24):
    """Polydata of the in-plane ellipses of the tensors T (axes: eigenvectors of the
    xy block, half-axes sqrt(eigenvalue) * scale), coloured by in-plane anisotropy."""
    pv = _pv()
    a = np.linspace(0, 2 * np.pi, resolution, endpoint=False)
    circle = np.c_[np.cos(a), np.sin(a)]
    parts = []
    for x, A in zip(centres, T):
        w, V = np.linalg.eigh(A[:2, :2])
        w = np.maximum(w, 0.0)
        M = V @ np.diag(np.sqrt(w)) * scale
        p2 = circle @ M.T
        pts = np.c_[p2 + x[:2], np.full(resolution, x[2])]
        poly = pv.PolyData(pts, faces=np.r_[resolution, np.arange(resolution)])
        poly.cell_data["anisotropy"] = [(w[1] - w[0]) / max(w[1] + w[0], 1e-300)]
        parts.append(poly)
    return pv.merge(parts)


def gridCells(g, n):
    """Indices of the cells holding a regular grid of n points along the longer side (each cell
    once: one per cell where the cells are coarser than the grid), and the glyph spacing: the grid's,
    or the median cell's in-plane size where that is larger. The points stay on the fine grid there:
    a grid at the median cell's spacing misses cells of a curved or graded mesh (the annulus of
    4 x 16 cells: 53 of its 64 at that spacing, all 64 on the grid of 20)."""
    b = g.bounds
    depth = b[5] - b[4]
    cell = float(np.median(np.sqrt(g.compute_cell_sizes().cell_data["Volume"] / depth)))
    sp = max(b[1] - b[0], b[3] - b[2]) / n
    X, Y = np.meshgrid(np.arange(b[0] + 0.501 * sp, b[1], sp), np.arange(b[2] + 0.501 * sp, b[3], sp))
    k = g.find_containing_cell(np.c_[X.ravel(), Y.ravel(), np.full(X.size, 0.5 * (b[4] + b[5]))])
    return np.unique(k[k >= 0]), max(sp, cell)   # -1: a point outside the mesh (a contraction's corner)


def renderPlanar(case, png, time=None, title="", glyphs=20, window=(1650, 560), logU=False, seeds=None, extra=None):
    """Three panels (nn ellipses, f, velocity with streamlines) in one PNG; returns png.

    seeds: points (x, y) to start streamlines from (e.g. across an inlet); by
    default evenly spaced streamlines from the middle (closed ones too).
    extra: a written cell field (e.g. "wellPosed") for a fourth panel."""
    pv = _pv()
    t, g = readPlanar(case, time)
    for k in ("nn", "U", "f") + ((extra,) if extra else ()):
        if k not in g.cell_data:
            raise KeyError(f"{case}: field {k} not written at t = {t:g}"
                           + (" (add writeFields (f) to shearThickeningCoeffs)" if k == "f" else ""))
    T = tensors(g.cell_data["nn"])
    pick, sp = gridCells(g, glyphs)
    c = g.cell_centers().points
    rmax = float(np.sqrt(max(np.max(np.linalg.eigvalsh(T[pick][:, :2, :2])), 1e-300)))
    ell = ellipses(c[pick], T[pick], 0.42 * sp / rmax)
    U = g.cell_data["U"]
    g.cell_data["speed"] = np.linalg.norm(U, axis=1)
    g.cell_data["log10 speed"] = np.log10(np.maximum(g.cell_data["speed"], 1e-12 * g.cell_data["speed"].max()))
    sb = dict(vertical=False, position_x=0.15, position_y=0.03, width=0.7, title_font_size=14,
              label_font_size=12, fmt="%.3g")
    panels = ["microstructure nn", "friction fraction f", "velocity"] + ([extra] if extra else [])
    window = (window[0] * len(panels) // 3, window[1])
    p = pv.Plotter(shape=(1, len(panels)), off_screen=True, window_size=window, border=False)
    p.subplot(0, 0)
    p.add_mesh(g.outline(), color="black")
    p.add_mesh(ell, scalars="anisotropy", cmap="viridis", scalar_bar_args=dict(title="nn: in-plane anisotropy", **sb))
    p.subplot(0, 1)
    p.add_mesh(g, scalars="f", cmap="magma", scalar_bar_args=dict(title="f (frictional contacts)", **sb))
    p.subplot(0, 2)
    un = "log10 speed" if logU else "speed"
    p.add_mesh(g, scalars=un, cmap="plasma", scalar_bar_args=dict(title=un + " (lines: streamlines)", **sb))
    try:
        b = g.bounds
        mid = g.slice(normal="z", origin=(0, 0, 0.5 * (b[4] + b[5]))).cell_data_to_point_data()
        if seeds is not None:
            z = np.full(len(seeds), mid.center[2])
            src = pv.PolyData(np.c_[np.asarray(seeds, float)[:, :2], z])
            lines = mid.streamlines_from_source(src, vectors="U", integration_direction="both")
        else:
            # seeded at a cell centre: VTK crashes (SIGSEGV) on a seed on a cell face
            # (the middle of the contraction on 12 cells across; other seeds there too:
            # the contraction passes seeds)
            seed = tuple(mid.cell_centers().points[mid.find_closest_cell(mid.center)])
            lines = mid.streamlines_evenly_spaced_2D(vectors="U", start_position=seed,
                                                     separating_distance=1.5, separating_distance_ratio=0.5,
                                                     step_length=0.3, compute_vorticity=False)
        if lines.n_points:   # drawn just in front of the cells' front face
            lines.points[:, 2] = b[5] + 1e-3 * (b[5] - b[4])
            p.add_mesh(lines, color="white", line_width=1.5)
    except Exception:   # no streamlines (e.g. U = 0): the colour alone
        pass
    if extra:
        p.subplot(0, 3)
        p.add_mesh(g, scalars=extra, cmap="coolwarm_r", scalar_bar_args=dict(title=extra, **sb))
    for k, name in enumerate(panels):
        p.subplot(0, k)
        p.view_xy()
        p.reset_camera()
        p.add_text(name, font_size=9, position="upper_right")
    p.subplot(0, 0)
    p.add_text(f"{title}, t = {t:.4g}".lstrip(", "), font_size=9, position="upper_left")
    Path(png).parent.mkdir(parents=True, exist_ok=True)
    p.screenshot(str(png))
    p.close()
    return png
