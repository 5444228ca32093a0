"""Reading a velocity-gradient history: one segment per line.

    # duration  Lxx Lxy Lxz  Lyx Lyy Lyz  Lzx Lzy Lzz     (L_ij = dv_i/dx_j)
    10.0        0   1   0    0   0   0    0   0   0

Blank lines and text after '#' are ignored. L must be traceless (incompressible).
"""
import math
import numpy as np


class SegmentError(ValueError):
    pass


def parseSegments(text, name="segments"):
    segs = []
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        words = line.replace(",", " ").split()
        if len(words) != 10:
            raise SegmentError(f"{name}:{n}: expected 10 numbers (duration and 9 components of L), got {len(words)}")
        try:
            v = [float(w) for w in words]
        except ValueError:
            raise SegmentError(f"{name}:{n}: not a number in {line!r}") from None
        if not all(math.isfinite(x) for x in v):
            raise SegmentError(f"{name}:{n}: values must be finite")
        if v[0] <= 0:
            raise SegmentError(f"{name}:{n}: duration {v[0]} must be > 0")
        L = np.array(v[1:]).reshape(3, 3)
        if abs(np.trace(L)) > 1e-10 * max(1.0, np.abs(L).max()):
            raise SegmentError(f"{name}:{n}: trace of L is {np.trace(L):g}; the flow must be incompressible (tr L = 0)")
        segs.append((v[0], L))
    if not segs:
        raise SegmentError(f"{name}: no segments found")
    return segs


def readSegments(path):
    with open(path) as fh:
        return parseSegments(fh.read(), str(path))
