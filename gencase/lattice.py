"""The lattice of nodes on which GenCase draws (spec gencase-xml.md §4.1-4.2).

Per axis: origin = pointmin, or with ``pointref`` pointmin moved down onto the lattice through
pointref; N = floor((pointmax - origin)/dp) nodes (the node at pointmax is excluded); node i is at
``origin + i*dp``. A case is 2-D when pointmin.y == pointmax.y; its only y node is that plane.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Lattice:
    """Node grid of a case.

    Attributes
    ----------
    dp : node spacing [m].
    origin : position of node (0,0,0) [m].
    n : number of nodes per axis.
    twod : True for a 2-D case (n[1] == 1, plane y = origin[1]).
    pointmin, pointmax : the (shifted) case limits as given.
    """

    dp: float
    origin: np.ndarray
    n: tuple[int, int, int]
    twod: bool
    pointmin: np.ndarray
    pointmax: np.ndarray
    pointref: np.ndarray | None

    @classmethod
    def build(cls, dp: float, pmin: np.ndarray, pmax: np.ndarray,
              pref: np.ndarray | None) -> "Lattice":
        """Set up the grid from ``<definition>`` (spec §4.1)."""
        twod = bool(pmin[1] == pmax[1])
        origin = np.array(pmin, dtype=np.float64)
        if pref is not None:
            for a in (0, 2) if twod else range(3):  # the 2-D plane stays at pointmin.y
                k = (pmin[a] - pref[a]) / dp
                # a pointmin that is a whole number of dp from pointref stays where it is
                k = round(k) if abs(k - round(k)) < 1e-9 * max(1.0, abs(k)) else math.floor(k)
                origin[a] = pref[a] + k * dp
        n = [max(0, math.floor((pmax[a] - origin[a]) / dp)) for a in range(3)]
        if twod:
            n[1] = 1
        return cls(dp, origin, (n[0], n[1], n[2]), twod, origin.copy(), np.array(pmax, float),
                   None if pref is None else np.array(pref, float))

    @property
    def dim(self) -> int:
        return 2 if self.twod else 3

    def coords(self, idx: np.ndarray) -> np.ndarray:
        """Positions of nodes given as integer indices (..., 3)."""
        return idx * self.dp + self.origin

    def snap(self, pos: np.ndarray) -> np.ndarray:
        """Index of the nearest node (ties upwards: floor(x + 0.5), as GenCase's box corners)."""
        return np.floor((np.asarray(pos, float) - self.origin) / self.dp + 0.5).astype(np.int64)

    def index_box(self, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Index ranges [ilo, ihi] (inclusive) of the nodes inside the world box, clipped to the grid."""
        ilo = np.ceil((np.asarray(lo, float) - self.origin) / self.dp - 1e-9).astype(np.int64)
        ihi = np.floor((np.asarray(hi, float) - self.origin) / self.dp + 1e-9).astype(np.int64)
        return self.clip(ilo, ihi)

    def clip(self, ilo: np.ndarray, ihi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ilo = np.maximum(ilo, 0)
        ihi = np.minimum(ihi, np.array(self.n) - 1)
        return ilo, ihi

    def block(self, ilo: np.ndarray, ihi: np.ndarray) -> np.ndarray:
        """All node indices (M, 3) of an inclusive index box, x slowest, z fastest."""
        if np.any(ihi < ilo):
            return np.empty((0, 3), np.int64)
        axes = [np.arange(ilo[a], ihi[a] + 1) for a in range(3)]
        g = np.meshgrid(*axes, indexing="ij")
        return np.stack([x.ravel() for x in g], axis=1)
