"""One cell-linked list, built by counting sort, shared by the solver and the post tools.

Cells are cubes of side ``size`` (2h by default, DualSPHysics ``-cellmode:full``); a 2-D case uses
x and z only (one cell in y). The linear cell index is ``cx + nx*(cy + ny*cz)`` (x fastest, z
slowest) and the sort is stable, so particles of one cell keep their input order
(solver-numerics.md §7). Because x is fastest, the cells ``cx-r .. cx+r`` of one (cy, cz) row are one
contiguous slice of the sorted order: a neighbour search visits 2r+1 slices in 2-D and (2r+1)^2 in
3-D, r = ceil(radius / size) (r = 1 for radius 2h = size: the 3x3 / 3x3x3 block).

Visiting candidates of a point inside numba code::

    cx, cy, cz = cell_of_point(x, y, z, origin, size, ncells, dim)
    x0, x1, y0, y1, z0, z1 = block_bounds(cx, cy, cz, ncells, reach)
    for kz in range(z0, z1 + 1):
        for ky in range(y0, y1 + 1):
            start, stop = row_range(x0, x1, ky, kz, ncells, begin)
            for k in range(start, stop):
                j = order[k]        # or k itself when the arrays were reordered by ``order``

:func:`neighbour_lists` does this for many points in parallel and returns the pairs within a radius.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from dsph.constants import KERNEL_SUPPORT_FACTOR

# Cell coordinates of far-away query points are clamped to this before the integer conversion.
_FAR = 1.0e9


@dataclass(frozen=True)
class CellGrid:
    """A regular grid of cells.

    Attributes
    ----------
    origin : (3,) lower corner [m] (map minimum).
    size : cell side [m].
    ncells : (3,) int64 cells per axis; ``ncells[1] == 1`` in 2-D.
    dim : 2 (x-z plane) or 3.
    """

    origin: np.ndarray
    size: float
    ncells: np.ndarray
    dim: int

    @classmethod
    def from_domain(cls, lo, hi, size: float, dim: int) -> "CellGrid":
        """Grid covering the domain ``lo``..``hi``: ``ceil((hi - lo) / size)`` cells per axis (at least 1).

        With the map domain and 2h this gives the solver's ``MapCells`` (Run.out).
        """
        lo = np.asarray(lo, dtype=np.float64)
        n = np.maximum(1, np.ceil((np.asarray(hi, dtype=np.float64) - lo) / size)).astype(np.int64)
        if dim == 2:
            n[1] = 1
        return cls(lo.copy(), float(size), n, dim)

    @classmethod
    def around(cls, pos: np.ndarray, size: float, dim: int) -> "CellGrid":
        """Smallest grid with origin at the points' minimum that holds every point of ``pos`` (n, 3)."""
        lo = pos.min(axis=0)
        n = (np.floor((pos.max(axis=0) - lo) / size) + 1).astype(np.int64)
        if dim == 2:
            n[1] = 1
        return cls(lo.astype(np.float64), float(size), n, dim)

    @property
    def ncell(self) -> int:
        """Total number of cells."""
        return int(np.prod(self.ncells))

    def contains(self, pos: np.ndarray) -> np.ndarray:
        """Boolean mask of the points of ``pos`` (n, 3) inside the closed grid box (y ignored in 2-D)."""
        hi = self.origin + self.ncells * self.size
        axes = [0, 2] if self.dim == 2 else [0, 1, 2]
        return np.all((pos[:, axes] >= self.origin[axes]) & (pos[:, axes] <= hi[axes]), axis=1)


@dataclass(frozen=True)
class CellList:
    """Particles sorted by cell.

    Attributes
    ----------
    grid : the cell grid.
    order : (n,) int64 particle indices sorted by cell (stable).
    begin : (ncell + 1,) int64; the particles of cell c are ``order[begin[c]:begin[c + 1]]``.
    cell : (n,) int64 linear cell index of each particle, in input order.
    """

    grid: CellGrid
    order: np.ndarray
    begin: np.ndarray
    cell: np.ndarray

    @property
    def end(self) -> np.ndarray:
        """(ncell,) end (exclusive) of each cell's slice of ``order``."""
        return self.begin[1:]

    def reach(self, radius: float) -> int:
        """Cells to visit on each side for neighbours within ``radius``: ceil(radius / size)."""
        return max(1, math.ceil(radius / self.grid.size * (1 - 1e-12)))


@njit(cache=True)
def cell_of_point(x: float, y: float, z: float, origin: np.ndarray, size: float, ncells: np.ndarray,
                  dim: int) -> tuple[int, int, int]:
    """Cell coordinates ``floor((p - origin) / size)`` of a point, clipped only at the grid's upper
    face (a point exactly on it belongs to the last cell); outside points give outside cells."""
    fx = min(max((x - origin[0]) / size, -_FAR), _FAR)
    fz = min(max((z - origin[2]) / size, -_FAR), _FAR)
    cx = int(math.floor(fx))
    cz = int(math.floor(fz))
    cy = 0
    if dim == 3:
        cy = int(math.floor(min(max((y - origin[1]) / size, -_FAR), _FAR)))
        if cy == ncells[1] and _on_upper_face(y, origin[1], size, ncells[1]):
            cy -= 1
    if cx == ncells[0] and _on_upper_face(x, origin[0], size, ncells[0]):
        cx -= 1
    if cz == ncells[2] and _on_upper_face(z, origin[2], size, ncells[2]):
        cz -= 1
    return cx, cy, cz


@njit(cache=True)
def _on_upper_face(v: float, o: float, size: float, n: int) -> bool:
    """True when coordinate ``v`` lies on the upper face ``o + n*size`` of the grid."""
    return v <= o + n * size


@njit(cache=True)
def block_bounds(cx: int, cy: int, cz: int, ncells: np.ndarray, reach: int
                 ) -> tuple[int, int, int, int, int, int]:
    """Inclusive cell ranges ``cx-reach..cx+reach`` etc. clipped to the grid (empty when lo > hi)."""
    return (max(cx - reach, 0), min(cx + reach, ncells[0] - 1),
            max(cy - reach, 0), min(cy + reach, ncells[1] - 1),
            max(cz - reach, 0), min(cz + reach, ncells[2] - 1))


@njit(cache=True)
def row_range(x0: int, x1: int, cy: int, cz: int, ncells: np.ndarray, begin: np.ndarray
              ) -> tuple[int, int]:
    """Slice ``start, stop`` of the sorted order holding cells ``x0..x1`` of row (cy, cz)."""
    if x0 > x1:
        return 0, 0
    base = ncells[0] * (cy + ncells[1] * cz)
    return begin[base + x0], begin[base + x1 + 1]


@njit(cache=True, parallel=True)
def _cells_of(pos: np.ndarray, origin: np.ndarray, size: float, ncells: np.ndarray, dim: int) -> np.ndarray:
    n = pos.shape[0]
    out = np.empty(n, dtype=np.int64)
    for i in prange(n):
        cx, cy, cz = cell_of_point(pos[i, 0], pos[i, 1], pos[i, 2], origin, size, ncells, dim)
        out[i] = cx + ncells[0] * (cy + ncells[1] * cz)
    return out


@njit(cache=True)
def _counting_sort(cell: np.ndarray, ncell: int) -> tuple[np.ndarray, np.ndarray]:
    """Stable counting sort: (order, begin) with ``begin`` the exclusive prefix sum of cell counts."""
    begin = np.zeros(ncell + 1, dtype=np.int64)
    for c in cell:
        begin[c + 1] += 1
    for c in range(ncell):
        begin[c + 1] += begin[c]
    fill = begin[:-1].copy()
    order = np.empty(cell.shape[0], dtype=np.int64)
    for i in range(cell.shape[0]):
        c = cell[i]
        order[fill[c]] = i
        fill[c] += 1
    return order, begin


def build_cell_list(pos: np.ndarray, dim: int, h: float | None = None, size: float | None = None,
                    grid: CellGrid | None = None) -> CellList:
    """Sort particles into cells.

    Parameters
    ----------
    pos : (n, 3) positions (float64 or float32).
    dim : 2 (x, z used; y ignored) or 3.
    h : smoothing length; the cell size is then 2h.
    size : cell size (instead of ``h``).
    grid : a given grid (e.g. the solver's map); otherwise :meth:`CellGrid.around` the points.

    Raises
    ------
    ValueError
        Neither ``h``, ``size`` nor ``grid`` given, or points outside the given grid.
    """
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise ValueError(f"pos must be (n, 3), not {pos.shape}")
    if grid is None:
        if size is None:
            if h is None:
                raise ValueError("give h, size or grid")
            size = KERNEL_SUPPORT_FACTOR * h
        if len(pos) == 0:
            grid = CellGrid(np.zeros(3), float(size), np.ones(3, dtype=np.int64), dim)
        else:
            grid = CellGrid.around(pos, size, dim)
    elif not grid.contains(pos).all():
        raise ValueError(f"{int((~grid.contains(pos)).sum())} points lie outside the cell grid")
    cell = _cells_of(pos, grid.origin, grid.size, grid.ncells, grid.dim)
    order, begin = _counting_sort(cell, grid.ncell)
    return CellList(grid, order, begin, cell)


@njit(cache=True)
def _visit(px: float, py: float, pz: float, pos: np.ndarray, order: np.ndarray, begin: np.ndarray,
           origin: np.ndarray, size: float, ncells: np.ndarray, dim: int, reach: int, r2max: float,
           out: np.ndarray, nout: int) -> int:
    """Count (out empty) or store the particles within sqrt(r2max) of a point, in cell order."""
    cx, cy, cz = cell_of_point(px, py, pz, origin, size, ncells, dim)
    x0, x1, y0, y1, z0, z1 = block_bounds(cx, cy, cz, ncells, reach)
    k = 0
    for kz in range(z0, z1 + 1):
        for ky in range(y0, y1 + 1):
            start, stop = row_range(x0, x1, ky, kz, ncells, begin)
            for s in range(start, stop):
                j = order[s]
                dx = px - pos[j, 0]
                dz = pz - pos[j, 2]
                rr2 = dx * dx + dz * dz
                if dim == 3:
                    dy = py - pos[j, 1]
                    rr2 += dy * dy
                if rr2 <= r2max:
                    if nout > 0:
                        out[k] = j
                    k += 1
    return k


@njit(cache=True, parallel=True)
def _count_all(points, pos, order, begin, origin, size, ncells, dim, reach, r2max):
    n = points.shape[0]
    counts = np.empty(n, dtype=np.int64)
    dummy = np.empty(0, dtype=np.int64)
    for i in prange(n):
        counts[i] = _visit(points[i, 0], points[i, 1], points[i, 2], pos, order, begin, origin, size,
                           ncells, dim, reach, r2max, dummy, 0)
    return counts


@njit(cache=True, parallel=True)
def _fill_all(points, pos, order, begin, origin, size, ncells, dim, reach, r2max, offsets, index):
    for i in prange(points.shape[0]):
        seg = index[offsets[i]:offsets[i + 1]]
        _visit(points[i, 0], points[i, 1], points[i, 2], pos, order, begin, origin, size, ncells, dim,
               reach, r2max, seg, seg.shape[0])


def neighbour_lists(points: np.ndarray, pos: np.ndarray, cl: CellList, radius: float
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Particles of ``pos`` within ``radius`` (r <= radius) of each point, in CSR form.

    Parameters
    ----------
    points : (m, 3) query points (may lie outside the grid).
    pos : (n, 3) the positions ``cl`` was built from.
    cl : the cell list.
    radius : search radius; any value (the number of cells visited follows from it).

    Returns
    -------
    offsets : (m + 1,) int64; the neighbours of point i are ``index[offsets[i]:offsets[i + 1]]``.
    index : int64 particle indices, per point in cell order (deterministic, independent of threads).
    """
    points = np.ascontiguousarray(points, dtype=np.float64)
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    g = cl.grid
    args = (pos, cl.order, cl.begin, g.origin, g.size, g.ncells, g.dim, cl.reach(radius), float(radius) ** 2)
    counts = _count_all(points, *args)
    offsets = np.zeros(len(points) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    index = np.empty(offsets[-1], dtype=np.int64)
    _fill_all(points, *args, offsets, index)
    return offsets, index
