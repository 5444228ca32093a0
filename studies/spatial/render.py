"""Offscreen pyvista renderings of a finished spatial case: microstructure nn
(ellipsoid glyphs of the tensor, coloured by nn_xy), particle stress Sigma_xy
and velocity (arrows, coloured by |U|), side by side in one PNG.

    .venv/bin/python studies/spatial/render.py <case> <png> [title]
    .venv/bin/python studies/spatial/render.py --planar <case> <png> [title] [time]

--planar: a 2D case with cells in both in-plane directions (cavity,
contraction, cylinder): nn as ellipses, f and the velocity with streamlines
(shearthickening.render.renderPlanar; f must be in writeFields).

Reads foamToVTK's internal.vtu of the latest time (export.foamToVTK runs it
once).  The plane cases are one cell wide and periodic in x, so the strip is
repeated along x (`tiles`) to show a slab; the annulus is drawn as is.
Offscreen rendering uses EGL: the Debian packages libegl1 and libegl-mesa0
(libgl1-mesa-dri for the software driver) must be installed.
"""
import os
import sys
from pathlib import Path

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
import numpy as np  # noqa: E402
import pyvista as pv  # noqa: E402

from studies.spatial import export  # noqa: E402

pv.OFF_SCREEN = True


def loadLatest(case):
    t, vtu = export.foamToVTK(case, latest=True)[-1]
    g = pv.read(vtu)
    for k in ("nn", "Sigma"):
        if k in g.cell_data and g.cell_data[k].shape[1] == 6:
            g.cell_data[k] = export.full9(g.cell_data[k])
    return t, g


def tile(g, n, w=None):
    """n copies of a one-cell-wide periodic strip (width w) side by side along x."""
    w = w or g.bounds[1] - g.bounds[0]
    return pv.merge([g.translate((k * w, 0, 0), inplace=False) for k in range(n)])


def tensorGlyphs(g, scale, every=1):
    """Ellipsoids of the symmetric tensor nn at cell centres (axes = eigenvectors)."""
    c = g.cell_centers()
    pts = c.points[::every]
    T = g.cell_data["nn"].reshape(-1, 3, 3)[::every]
    sph = pv.Sphere(radius=1.0, theta_resolution=16, phi_resolution=12)
    parts = []
    for x, A in zip(pts, T):
        w, V = np.linalg.eigh(A)
        M = V @ np.diag(np.sqrt(np.maximum(w, 1e-12))) @ V.T * scale
        s = sph.copy()
        s.points = s.points @ M.T + x
        s.point_data["nn_xy"] = np.full(s.n_points, A[0, 1])
        parts.append(s)
    return pv.merge(parts)


def clim(a, rel=1e-3):
    """Colour range of a, widened to rel of its magnitude (uniform fields show no round-off)."""
    lo, hi = float(np.min(a)), float(np.max(a))
    w = rel * max(abs(lo), abs(hi), 1e-300)
    if hi - lo < w:
        m = 0.5 * (lo + hi)
        lo, hi = m - w, m + w
    return [lo, hi]


def render(case, png, title="", tiles=None, window=(1500, 640)):
    t, g = loadLatest(case)
    b = g.bounds
    plane = (b[1] - b[0]) < 0.2 * (b[3] - b[2])
    maxEig = float(np.max(np.linalg.eigvalsh(g.cell_data["nn"].reshape(-1, 3, 3))))
    if plane:
        w = b[1] - b[0]
        nt = tiles or max(1, int(round(0.6 * (b[3] - b[2]) / w)))
        stride = int(np.ceil(g.n_cells / 16))          # at most 16 ellipsoids across the gap
        order = np.argsort(g.cell_centers().points[:, 1])
        sub = g.extract_cells(order[::stride])
        dy = stride * (b[3] - b[2]) / g.n_cells
        glyphs = tile(tensorGlyphs(sub, 0.45 * min(w, dy) / np.sqrt(maxEig)), nt, w)
        g = tile(g, nt)
    else:
        # ellipsoids in the cells holding a regular grid of 20 points along the longer side
        from shearthickening.render import gridCells
        onGrid, sp = gridCells(g, 20)
        glyphs = tensorGlyphs(g.extract_cells(onGrid), 0.45 * sp / np.sqrt(maxEig))
    S = g.cell_data["Sigma"].reshape(-1, 3, 3)
    if plane:
        g.cell_data["Sigma_xy"] = S[:, 0, 1]
        sname = "Sigma_xy (particle, kinematic)"
    else:   # polar shear component Sigma_r-theta, ~ 1/r^2 in the steady annulus
        c = g.cell_centers().points
        th = np.arctan2(c[:, 1], c[:, 0])
        er = np.c_[np.cos(th), np.sin(th), 0 * th]
        et = np.c_[-np.sin(th), np.cos(th), 0 * th]
        g.cell_data["Sigma_xy"] = np.einsum("ni,nij,nj->n", er, S, et)
        sname = "Sigma_r-theta (particle, kinematic)"
    g.cell_data["nn_xy"] = g.cell_data["nn"][:, 1]
    g.cell_data["|U|"] = np.linalg.norm(g.cell_data["U"], axis=1)
    L = max(g.bounds[1] - g.bounds[0], g.bounds[3] - g.bounds[2])
    p = pv.Plotter(shape=(1, 3), off_screen=True, window_size=window)
    sb = dict(vertical=False, position_x=0.15, position_y=0.02, width=0.7, title_font_size=14,
              label_font_size=12, fmt="%.3g")
    # 1: microstructure
    p.subplot(0, 0)
    p.add_mesh(g.outline(), color="black")
    p.add_mesh(glyphs, scalars="nn_xy", cmap="coolwarm", clim=clim(g.cell_data["nn_xy"]),
               scalar_bar_args=dict(title="nn_xy (ellipsoids: <nn>)", **sb))
    # 2: particle shear stress
    p.subplot(0, 1)
    p.add_mesh(g, scalars="Sigma_xy", cmap="viridis", clim=clim(g.cell_data["Sigma_xy"]),
               scalar_bar_args=dict(title=sname, **sb))
    # 3: velocity
    p.subplot(0, 2)
    p.add_mesh(g, scalars="|U|", cmap="plasma", opacity=0.6, scalar_bar_args=dict(title="|U|", **sb))
    c = g.cell_centers()
    c["U"] = g.cell_data["U"]
    umax = max(float(np.max(g.cell_data["|U|"])), 1e-300)
    pick = c.extract_points(np.arange(0, c.n_points, max(1, c.n_points // 250)) if plane else onGrid)
    p.add_mesh(pick.glyph(orient="U", scale="U", factor=0.08 * L / umax), color="black")
    for k in range(3):
        p.subplot(0, k)
        p.view_xy()
        p.reset_camera()
        p.camera.zoom(1.0)
        p.add_text(["nn (microstructure)", "particle shear stress", "velocity"][k], font_size=9,
                   position="upper_right")
    p.subplot(0, 0)
    p.add_text(f"{title}, t = {t:.4g}", font_size=9, position="upper_left")
    Path(png).parent.mkdir(parents=True, exist_ok=True)
    p.screenshot(str(png))
    p.close()
    return png


if __name__ == "__main__":
    if len(sys.argv) > 3 and sys.argv[1] == "--planar":
        from shearthickening.render import renderPlanar
        a = sys.argv[2:]
        print(renderPlanar(a[0], a[1], float(a[3]) if len(a) > 3 else None, a[2] if len(a) > 2 else ""))
        raise SystemExit(0)
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    print(render(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else ""))
