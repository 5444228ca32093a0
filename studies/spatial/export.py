"""Export a finished case to VTU (one file per time) and an XDMF time series
with meshio, from foamToVTK's output (internal mesh, cell data).

    .venv/bin/python studies/spatial/export.py <case> [outdir] [--latest]

Symmetric tensors (nn, Sigma) are written as full 9-component tensors
(row-major xx xy xz yx ...), which ParaView reads unambiguously; foamToVTK
itself writes 6 components in VTK's order xx yy zz xy yz xz.  The export is
checked against the ASCII OpenFOAM fields read directly (shearthickening.foamcase.readField):
`check` is the largest difference in nn, U and Sigma over all exported times,
relative to each field's largest magnitude (foamToVTK writes 32-bit floats,
so expect ~1e-7).
XDMF needs h5py (in the project venv).
"""
import contextlib
import json
import sys
from pathlib import Path

import meshio
import numpy as np

from shearthickening.foamcase import readField, run

VTK6 = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2))   # foamToVTK's order
FOAM6 = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))  # OpenFOAM's order


def full9(a6, order=VTK6):
    """(N, 6) symmetric tensor components -> (N, 9) full row-major tensor."""
    a6 = np.asarray(a6, float)
    T = np.zeros((a6.shape[0], 3, 3))
    for k, (i, j) in enumerate(order):
        T[:, i, j] = T[:, j, i] = a6[:, k]
    return T.reshape(-1, 9)


def foamToVTK(case, latest=False):
    """Run foamToVTK once (cached in <case>/VTK) and return [(time, internal.vtu path)]."""
    case = Path(case)
    series = next(iter(case.glob("VTK/*.vtm.series")), None)
    if series is None:
        run("foamToVTK -noZero " + ("-latestTime " if latest else "")
                    + "-no-boundary -no-point-data > log.foamToVTK 2>&1", case)
        series = next(case.glob("VTK/*.vtm.series"))
    out = []
    for f in json.loads(series.read_text())["files"]:
        d = case / "VTK" / f["name"].replace(".vtm", "")
        out.append((float(f["time"]), d / "internal.vtu"))
    return out


def readInternal(vtu):
    """meshio mesh of one time with symmetric tensors expanded to 9 components."""
    m = meshio.read(vtu)
    cd = {}
    for k, v in m.cell_data.items():
        a = v[0]
        if k in ("Cx", "Cy", "Cz"):
            continue
        cd[k] = [full9(a) if a.ndim == 2 and a.shape[1] == 6 else a]
    return meshio.Mesh(m.points, m.cells, cell_data=cd)


def timeDir(case, t):
    """The time directory of the case whose value is t (to round-off)."""
    dirs = [p for p in Path(case).iterdir() if p.is_dir() and p.name.replace(".", "", 1).isdigit()]
    return min(dirs, key=lambda p: abs(float(p.name) - t))


def export(case, outdir=None, latest=False):
    """Write <outdir>/<name>_<k>.vtu and <outdir>/<name>.xdmf; returns a dict of paths and check."""
    case = Path(case)
    outdir = Path(outdir or case / "export")
    outdir.mkdir(parents=True, exist_ok=True)
    name = case.name
    steps = foamToVTK(case, latest)
    vtus, check = [], 0.0
    xdmf = outdir / f"{name}.xdmf"
    # meshio 5.3 writes the .h5 beside the working directory: write from outdir
    with contextlib.chdir(outdir), meshio.xdmf.TimeSeriesWriter(xdmf.name) as w:
        for k, (t, vtu) in enumerate(steps):
            m = readInternal(vtu)
            p = outdir / f"{name}_{k:03d}.vtu"
            meshio.write(p, m)
            vtus.append(p)
            if k == 0:
                w.write_points_cells(m.points, m.cells)
            w.write_data(t, cell_data=m.cell_data)
            # independent read of the same fields from the OpenFOAM files
            d = timeDir(case, t)
            for f, six in (("nn", True), ("Sigma", True), ("U", False)):
                if not (d / f).exists() or f not in m.cell_data:
                    continue
                direct = readField(d / f)
                direct = full9(np.atleast_2d(direct), FOAM6) if six else np.atleast_2d(direct)
                scale = max(float(np.max(np.abs(direct))), 1e-300)
                check = max(check, float(np.max(np.abs(m.cell_data[f][0] - direct))) / scale)
    return {"vtu": vtus, "xdmf": xdmf, "h5": xdmf.with_suffix(".h5"), "times": [t for t, _ in steps],
            "check": check}


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if not args:
        raise SystemExit(__doc__)
    r = export(args[0], args[1] if len(args) > 1 else None, "--latest" in sys.argv)
    print(f"{len(r['vtu'])} VTU files, XDMF {r['xdmf']} ({len(r['times'])} times); "
          f"largest relative difference to the OpenFOAM fields {r['check']:.1e}")
