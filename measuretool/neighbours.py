"""Cell list of the selected particles for the point and force loops.

Stand-in until ``dsph/cells.py`` (the project's one counting-sort cell list) lands: same idea,
cells of size ``scell`` (>= 2h) from the particles' lower corner, linear index x fastest, a stable
sort so particles keep their file order inside a cell (fixed summation order).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class CellList:
    """Particles sorted by cell.

    pos : (n, 3) float64 positions in cell order; order : original index of each sorted particle;
    begin : first sorted index of every cell (length ncells + 1); ncell : cells per axis;
    cmin : corner of cell (0, 0, 0); scell : cell size.
    """

    pos: np.ndarray
    order: np.ndarray
    begin: np.ndarray
    ncell: np.ndarray
    cmin: np.ndarray
    scell: float

    @property
    def count(self) -> int:
        return len(self.order)


def build_cells(pos: np.ndarray, scell: float) -> CellList:
    """Cell list of ``pos`` ((n, 3)) with cells of size ``scell``."""
    pos = np.asarray(pos, dtype=np.float64)
    if len(pos) == 0:
        return CellList(np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros(2, np.int64),
                        np.ones(3, np.int64), np.zeros(3), float(scell))
    cmin = pos.min(axis=0)
    ijk = np.floor((pos - cmin) / scell).astype(np.int64)
    ncell = ijk.max(axis=0) + 1
    lin = ijk[:, 0] + ncell[0] * (ijk[:, 1] + ncell[1] * ijk[:, 2])
    order = np.argsort(lin, kind="stable")
    begin = np.searchsorted(lin[order], np.arange(int(np.prod(ncell)) + 1)).astype(np.int64)
    return CellList(np.ascontiguousarray(pos[order]), order, begin, ncell, cmin, float(scell))
