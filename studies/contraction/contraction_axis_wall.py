#!/usr/bin/env python3
"""The contraction's mesh error split into a wall part and an axis part.

    contraction_axis_wall.py N:S:Q ... [--reference 12:8 18:4 36:1]

Each N:S:Q is a mesh of N cells across with grading stretch S (contraction_study.py
--grading, 1: uniform; or tsA-W, its --two-sided A W, as in the run names) and its
steady Q (the study's extrapolated line).  The three
reference meshes have about the same axis cell and different wall cells: their
observed order in the wall cell gives the wall part c h_wall^p
(contraction.wallPart); the script prints it, checks it on every other pair of
meshes with about the same axis cell, and prints Q less the wall part against
the axis cell for all meshes (README, Planar contraction).
"""
import argparse

from studies.contraction.contraction import twoSided, wallPart


def stretch(s):
    """A grading stretch (a number) or tsA-W: the regions of contraction.twoSided(A, W)."""
    if s.startswith("ts"):
        a, w = s[2:].split("-")
        return twoSided(float(a), float(w))
    return float(s)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("meshes", nargs="+", help="N:S:Q (cells across, grading stretch, steady Q)")
    ap.add_argument("--reference", nargs=3, default=["12:8", "18:4", "36:1"], help="three N:S with one axis cell")
    a = ap.parse_args()
    try:
        rows = [(int(n), stretch(s), float(q)) for n, s, q in (m.split(":") for m in a.meshes)]
        ref = [(int(n), stretch(s)) for n, s in (r.split(":") for r in a.reference)]
        labels = [m.split(":")[1] for m in a.meshes]
    except ValueError:
        ap.error("meshes are N:S:Q and references N:S (cells across, grading stretch or tsA-W, Q), "
                 "e.g. 36:1:4.2385600e-3 or 24:ts0.12-1:4.23e-3")
    meshes, q = [(n, s) for n, s, _ in rows], [x for *_, x in rows]
    p, rich, c, split = wallPart(q, meshes, ref)
    print(f"wall part: order {p:.2f} in the wall cell, c {c:.4e}; the reference's Q with the wall resolved {rich:.7e}")
    for i in range(len(rows)):   # pairs of meshes with the same axis cell (within 2 %) outside the reference
        for j in range(i + 1, len(rows)):
            (ai, wi, _), (aj, wj, _) = split[i], split[j]
            if abs(ai / aj - 1) < 0.02 and not {meshes[i], meshes[j]} <= set(ref):
                print(f"check {rows[i][0]}:{labels[i]} -> {rows[j][0]}:{labels[j]}: "
                      f"predicted {c * (wj ** p - wi ** p) / q[i]:+.3e}, measured {(q[j] - q[i]) / q[i]:+.3e}")
    print("\n| n | grading | axis cell | wall cell | Q | wall part / Q | Q - wall part |\n|---|---|---|---|---|---|---|")
    for (n, _, qi), g, (ax, w, rest) in sorted(zip(rows, labels, split), key=lambda r: -r[2][0]):
        print(f"| {n} | {g} | {ax:.4f} | {w:.4f} | {qi:.7e} | {c * w ** p / qi:.1e} | {rest:.5e} |")


if __name__ == "__main__":
    main()
