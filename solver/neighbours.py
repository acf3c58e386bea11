"""Cell division: sort particles by cell and build the cell begin tables (solver-numerics.md §7).

Cells have size Scell = 2h on the map grid starting at MapPosMin; cell of a particle
:math:`c_i=\\lfloor(x_i-\\text{MapPosMin}_i)/\\text{Scell}\\rfloor`, linear index
``cx + ncx*(cy + ncy*cz)`` (x fastest).  The sort is a sequential stable counting sort into the
boxes: boundary (fixed+moving) cells, fluid-block (floating+fluid) cells, then excluded
particles.  Within a cell particles keep their previous order, so neighbour order (and therefore
every float sum) is reproducible.  DualSPHysics sorts relative to a cell domain shrunk to the
fluid extent ±1 cell; cells are indexed on the whole map here, which gives the same
lexicographic (z, y, x) order, and boundary particles outside that cell domain go to an "ignore"
box after the boundary cells, as in DualSPHysics (they have no fluid neighbour within 2h).
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from dsph.cells import CellGrid


@njit(cache=True, parallel=True, error_model="numpy")
def compute_cells(pos: np.ndarray, n: int, mapmin: np.ndarray, scell: float, ncx: int, ncy: int,
                  ncz: int, cell: np.ndarray) -> None:
    """Cell (cx, cy, cz) of each of the first ``n`` particles, clipped to the map grid."""
    for p in prange(n):
        cx = int((pos[p, 0] - mapmin[0]) / scell)
        cy = int((pos[p, 1] - mapmin[1]) / scell)
        cz = int((pos[p, 2] - mapmin[2]) / scell)
        cell[p, 0] = min(max(cx, 0), ncx - 1)
        cell[p, 1] = min(max(cy, 0), ncy - 1)
        cell[p, 2] = min(max(cz, 0), ncz - 1)


@njit(cache=True, error_model="numpy")
def cell_domain(npb: int, npt: int, cell: np.ndarray) -> np.ndarray:
    """DualSPHysics' cell domain: (3, 2) array of the first and last cell per axis (§7).

    Per axis: lower = max(min(bmin, fmin), fmin-1), upper = min(max(bmax, fmax), fmax+1) where
    b/f are the boundary / fluid-block cell extents.  Gives the "Cells" column of Run.out and
    the DomainMin/DomainMax of the Part files.
    """
    lo = np.full((2, 3), 1 << 30, dtype=np.int64)   # rows: boundary, fluid block
    hi = np.full((2, 3), -1, dtype=np.int64)
    for p in range(npt):
        r = 0 if p < npb else 1
        for ax in range(3):
            c = cell[p, ax]
            if c < lo[r, ax]:
                lo[r, ax] = c
            if c > hi[r, ax]:
                hi[r, ax] = c
    out = np.zeros((3, 2), dtype=np.int64)
    for ax in range(3):
        if hi[1, ax] < 0:
            out[ax, 0], out[ax, 1] = lo[0, ax], hi[0, ax]
        else:
            out[ax, 0] = max(min(lo[0, ax], lo[1, ax]), lo[1, ax] - 1)
            out[ax, 1] = min(max(hi[0, ax], hi[1, ax]), hi[1, ax] + 1)
    return out


@njit(cache=True, error_model="numpy")
def counting_sort(npb: int, npt: int, cell: np.ndarray, outcode: np.ndarray, ncx: int, ncy: int,
                  ncz: int, perm: np.ndarray, beginb: np.ndarray, beginf: np.ndarray) -> int:
    """Stable counting sort of particles ``[0, npt)`` into boxes (solver-numerics §7).

    Boxes in order: boundary cells, boundary particles outside the cell domain (the "ignore"
    box, see :func:`cell_domain`), fluid-block cells, excluded particles.  Fills ``perm`` (new
    index -> old index) and the begin tables (length ncells+1, absolute indices;
    ``beginb[ncells]`` ends the boundary cells, before the ignore box).  Returns the number of
    excluded particles (they end up at ``[npt - nout, npt)``).
    """
    ncells = ncx * ncy * ncz
    nbox = 2 * ncells + 2
    dom = cell_domain(npb, npt, cell)
    count = np.zeros(nbox + 1, dtype=np.int64)
    key = np.empty(npt, dtype=np.int64)
    for p in range(npt):
        cx = cell[p, 0]
        cy = cell[p, 1]
        cz = cell[p, 2]
        if outcode[p] != 0:
            k = 2 * ncells + 1
        elif p < npb:
            if (cx < dom[0, 0] or cx > dom[0, 1] or cy < dom[1, 0] or cy > dom[1, 1]
                    or cz < dom[2, 0] or cz > dom[2, 1]):
                k = ncells
            else:
                k = cx + ncx * (cy + ncy * cz)
        else:
            k = ncells + 1 + cx + ncx * (cy + ncy * cz)
        key[p] = k
        count[k + 1] += 1
    for k in range(nbox):
        count[k + 1] += count[k]
    for k in range(ncells + 1):
        beginb[k] = count[k]
        beginf[k] = count[ncells + 1 + k]
    nout = npt - count[2 * ncells + 1]
    for p in range(npt):
        k = key[p]
        perm[count[k]] = p
        count[k] += 1
    return nout


@njit(cache=True, parallel=True, error_model="numpy")
def sort_cells_by_x(perm: np.ndarray, begin: np.ndarray, pos: np.ndarray) -> None:
    """Order the particles of every cell by x (stable insertion sort of ``perm`` within each cell
    of the begin table; the previous order is nearly sorted, so this is about one pass).

    With x-sorted cells the neighbours of a particle in a row of three cells are one contiguous
    range trimmed to [x - 2h, x + 2h] at both ends (:func:`solver.interaction.fluid_cells`):
    a third fewer candidates than the whole cells.
    """
    for c in prange(begin.shape[0] - 1):
        lo = begin[c]
        for i in range(lo + 1, begin[c + 1]):
            q = perm[i]
            x = pos[q, 0]
            j = i - 1
            while j >= lo and pos[perm[j], 0] > x:
                perm[j + 1] = perm[j]
                j -= 1
            perm[j + 1] = q


class CellDivision:
    """The particles of a run divided over the map grid (:class:`dsph.cells.CellGrid`, cells of
    Scell = 2h from MapRealPosMin; one cell in y in 2-D): the begin tables of the boundary and the
    fluid block after each :meth:`divide`.

    Parameters
    ----------
    grid : the map grid, e.g. ``CellGrid.from_domain(mapmin, mapmax, scell, dim)``.
    """

    def __init__(self, grid: CellGrid):
        self.grid = grid
        # Plain copies of the grid's numbers, in the form the kernels take them.
        self.mapmin = grid.origin
        self.scell = grid.size
        self.ncx, self.ncy, self.ncz = (int(v) for v in grid.ncells)
        self.ncell = grid.ncell
        self.beginb = np.zeros(self.ncell + 1, dtype=np.int64)
        self.beginf = np.zeros(self.ncell + 1, dtype=np.int64)

    @classmethod
    def of_domain(cls, mapmin: np.ndarray, mapmax: np.ndarray, scell: float, dim3: bool) -> "CellDivision":
        """The division over the grid of cells of size ``scell`` covering ``mapmin``..``mapmax``."""
        return cls(CellGrid.from_domain(mapmin, mapmax, scell, 3 if dim3 else 2))

    def divide(self, npb: int, npt: int, pos: np.ndarray, outcode: np.ndarray, cell: np.ndarray,
               perm: np.ndarray) -> int:
        """Compute cells and the sorting permutation of ``[0, npt)``; returns the excluded count.

        After the caller gathers every particle array with ``perm[:npt]`` the begin tables
        ``beginb`` / ``beginf`` are valid (``cell`` must be gathered too).
        """
        compute_cells(pos, npt, self.mapmin, self.scell, self.ncx, self.ncy, self.ncz, cell)
        nout = counting_sort(npb, npt, cell, outcode, self.ncx, self.ncy, self.ncz, perm,
                             self.beginb, self.beginf)
        sort_cells_by_x(perm, self.beginb, pos)
        sort_cells_by_x(perm, self.beginf, pos)
        return nout
