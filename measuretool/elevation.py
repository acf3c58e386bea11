r"""Free-surface quantities on vertical lines of points: ``-elevation`` and ``-hvars``.

A point is wet when its kernel sum :math:`k_c=\sum_j W_j m_j/\rho_j` reaches the threshold
(``-elevation:thr``; 0.4 in 2-D, 0.5 in 3-D, from the fixture logs). Runs of consecutive wet
points are wet segments; each end is moved towards the next (dry) point by linear interpolation
of :math:`k_c` to where it equals the threshold. With that:

========== =================================== ==============================
var        value                               file
========== =================================== ==============================
eta        top of the highest wet segment      ``<base>_Elevation.csv``
eta1       top of the lowest wet segment       ``<base>_ZEta1.csv``
bottom     bottom of the lowest wet segment    ``<base>_Bottom.csv``
depthsum   total length of the wet segments    ``<base>_DepthSum.csv``
depthmax   length of the longest wet segment   ``<base>_DepthMax.csv``
depthfirst length of the lowest wet segment    ``<base>_DepthFirst.csv``
depthlast  length of the highest wet segment   ``<base>_DepthLast.csv``
========== =================================== ==============================

``eta`` reproduces the real ``Elevation_Elevation.csv`` of all fixtures. The real tool has
``eta2..eta4`` and ``depthrhop`` too, whose definitions are not known: not offered. A line
without wet point gives its bottom point for heights and 0 for depths.
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from measuretool.csvout import MeasureCsv

HVARS = {"eta": "Elevation", "eta1": "ZEta1", "bottom": "Bottom", "depthsum": "DepthSum",
         "depthmax": "DepthMax", "depthfirst": "DepthFirst", "depthlast": "DepthLast"}


def wet_segments(z: np.ndarray, kc: np.ndarray, threshold: float) -> list[tuple[float, float]]:
    """(bottom, top) of every wet segment of one line (``z`` ascending), bottom to top."""
    wet = kc >= threshold
    segs = []
    n = len(z)
    i = 0
    while i < n:
        if not wet[i]:
            i += 1
            continue
        a = i
        while i + 1 < n and wet[i + 1]:
            i += 1
        b = i
        lo = z[a] if a == 0 else z[a] - (z[a] - z[a - 1]) * (kc[a] - threshold) / (kc[a] - kc[a - 1])
        hi = z[b] if b == n - 1 else z[b] + (z[b + 1] - z[b]) * (kc[b] - threshold) / (kc[b] - kc[b + 1])
        segs.append((float(lo), float(hi)))
        i += 1
    return segs


def line_values(z: np.ndarray, kc: np.ndarray, threshold: float) -> dict[str, float]:
    """Every h-var of one line."""
    segs = wet_segments(z, kc, threshold)
    if not segs:
        return {"eta": float(z[0]), "eta1": float(z[0]), "bottom": float(z[0]), "depthsum": 0.0,
                "depthmax": 0.0, "depthfirst": 0.0, "depthlast": 0.0}
    lengths = [hi - lo for lo, hi in segs]
    return {"eta": segs[-1][1], "eta1": segs[0][1], "bottom": segs[0][0], "depthsum": float(sum(lengths)),
            "depthmax": float(max(lengths)), "depthfirst": lengths[0], "depthlast": lengths[-1]}


class HvarsCsv:
    """One CSV per h-var; the ``PosZ`` header row holds the first part's values (as the real
    ``Elevation_Elevation.csv`` does), so the files are built once every part is known."""

    def __init__(self, base: Path, keys: Sequence[str], line_pos: Sequence[np.ndarray],
                 threshold: float, sep: str = ";"):
        self.base, self.keys, self.sep, self.threshold = Path(base), list(keys), sep, threshold
        self.xy = np.array([p[:2] for p in line_pos], dtype=np.float64)
        self.rows: list[tuple[int, float, dict[str, np.ndarray]]] = []

    def add(self, cpart: int, time: float, zs: Sequence[np.ndarray], kcs: Sequence[np.ndarray]) -> None:
        """Values of one part from the z and kernel sums of every line."""
        per_line = [line_values(z, kc, self.threshold) for z, kc in zip(zs, kcs)]
        self.rows.append((cpart, time, {k: np.array([v[k] for v in per_line]) for k in self.keys}))

    def paths(self) -> list[Path]:
        return [self.base.with_name(f"{self.base.name}_{HVARS[k]}.csv") for k in self.keys]

    def write(self) -> None:
        for key, path in zip(self.keys, self.paths()):
            first = self.rows[0][2][key] if self.rows else np.zeros(len(self.xy))
            pts = np.column_stack([self.xy, first])
            csv = MeasureCsv(path, HVARS[key], "m", 1, pts, self.sep)
            for cpart, time, vals in self.rows:
                csv.add(cpart, time, vals[key])
            csv.write()
