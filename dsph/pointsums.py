r"""Kernel sums of particle data at points: the post tools' interpolation pair loop and its Shepard step.

At a point :math:`\mathbf x` and for the particles :math:`j` within the kernel support :math:`2h`

.. math::
    k_c(\mathbf x) = \sum_j W(\mathbf x-\mathbf x_j)\,V_j,\qquad
    S_\phi(\mathbf x) = \sum_j \phi_j\,W(\mathbf x-\mathbf x_j)\,V_j,\qquad
    \hat\phi(\mathbf x) = \begin{cases} S_\phi/k_c & k_c \ge k_{c,\min} \\
                          \text{kcdummy (or } S_\phi\text{)} & \text{otherwise}\end{cases}

with :math:`V_j = m_j/\rho_j` (MeasureTool's kernel sum and Shepard correction, spec §4.4;
IsoSurface's mass field takes :math:`V_j = m_j^2/\rho_j`). :math:`W` is DualSPHysics' Wendland
kernel (``GetKernelWendland_Wab``, :func:`dsph.kernels.wendland_wab`) evaluated in float32 on the
float32 distance :math:`r^2 = dx^2+dy^2+dz^2` (``drx*drx+dry*dry+drz*drz``, DualSPHysics' order);
the sums are double. Checked against the real MeasureTool (fixtures ``Measure_*.csv``,
tests/test_measuretool_fixtures.py).

Users: MeasureTool (:mod:`measuretool.interpolate`: points, 3-D distance) and IsoSurface
(:mod:`partvtk.isosurface`: the mass field on its node grid, then the surface variables with the
nearest particle at every vertex, distances in the x-z plane in 2-D).

One pair loop serves them all: numba, parallel over the points (``prange``, no atomics: each point
writes its own row), every point visiting the particles of its 3x3(x3) cells of :mod:`dsph.cells`
in cell order, so the sums do not depend on the thread count. Its options (points given or the
nodes of a regular grid, nearest particle tracked or not, 2-D distance in the plane or in space)
are constants of the compiled variant (:func:`_pair_loop`), so a tool pays for none it does not ask.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from dsph.cells import CellList, block_bounds, cell_of_point, row_range
from dsph.kernels import KernelConstants, wendland_wab

_NO_POINTS = np.zeros((0, 3))
_NO_NEAREST = np.zeros(0, dtype=np.int64)
_NO_NODES = (np.zeros(3), 1.0, np.ones(3, dtype=np.int64))
_LOOPS: dict = {}


def _pair_loop(nodes: bool, nearest: bool, plane: bool):
    """The compiled pair loop of one option set (built once, cached on disk by numba).

    ``nodes``: the points are the nodes ``node_origin + (ix, iy, iz) * node_d`` of a grid of
    ``node_shape`` (x fastest, then y, then z) instead of the rows of ``points``; ``nearest``:
    ``near[i]`` gets the nearest particle within the support (cell-order index, -1 where none;
    ties: the first in cell order); ``plane``: in 2-D the distance is taken in the x-z plane (y
    ignored), else always in space.

    ``loop(points, node_origin, node_d, node_shape, pos, vol, begin, origin, size, ncells, dim,
    values, h, awen, ks2, kc, sums, near)`` adds :math:`k_c` into ``kc[i]`` and :math:`S_\\phi` into
    ``sums[i, :]`` (both zero on entry) for every point ``i < len(kc)``; ``pos``, ``vol``,
    ``values`` are in cell order (``begin`` the table of the cell list, grid ``origin``, ``size``,
    ``ncells``, ``dim``).
    """
    key = (bool(nodes), bool(nearest), bool(plane))
    if key not in _LOOPS:
        _LOOPS[key] = _build_pair_loop(*key)
    return _LOOPS[key]


def _build_pair_loop(nodes: bool, nearest: bool, plane: bool):
    @njit(cache=True, parallel=True)
    def loop(points, node_origin, node_d, node_shape, pos, vol, begin, origin, size, ncells, dim, values,
             h, awen, ks2, kc, sums, near):
        nv = values.shape[1]
        nx, ny = node_shape[0], node_shape[1]
        use_y = dim == 3 or not plane
        for i in prange(kc.shape[0]):
            if nodes:
                t = i // nx
                px = node_origin[0] + (i % nx) * node_d
                py = node_origin[1] + (t % ny) * node_d
                pz = node_origin[2] + (t // ny) * node_d
            else:
                px, py, pz = points[i, 0], points[i, 1], points[i, 2]
            cx, cy, cz = cell_of_point(px, py, pz, origin, size, ncells, dim)
            x0, x1, y0, y1, z0, z1 = block_bounds(cx, cy, cz, ncells, 1)
            k = 0.0
            best = np.float32(np.inf)
            jbest = -1
            for kz in range(z0, z1 + 1):
                for ky in range(y0, y1 + 1):
                    start, stop = row_range(x0, x1, ky, kz, ncells, begin)
                    for j in range(start, stop):
                        # float32 distance, as the tools compute pair quantities.
                        dx = np.float32(px - pos[j, 0])
                        dy = np.float32(py - pos[j, 1]) if use_y else np.float32(0.0)
                        dz = np.float32(pz - pos[j, 2])
                        rr2 = dx * dx + dy * dy + dz * dz
                        if rr2 <= ks2:
                            wv = wendland_wab(rr2, h, awen) * vol[j]
                            k += wv
                            for v in range(nv):
                                sums[i, v] += np.float64(values[j, v] * wv)
                            if nearest and rr2 < best:
                                best = rr2
                                jbest = j
            kc[i] = k
            if nearest:
                near[i] = jbest

    return loop


def _cell_args(cells: CellList, pos: np.ndarray, vol: np.ndarray) -> tuple:
    """The loop's particle arguments: ``pos`` (float64) and ``vol`` (float32) in cell order, then the
    cell list's table and grid."""
    o, g = cells.order, cells.grid
    return (np.ascontiguousarray(pos[o], dtype=np.float64), np.ascontiguousarray(vol[o], dtype=np.float32),
            cells.begin, g.origin, g.size, g.ncells, g.dim)


def point_sums(points: np.ndarray, cells: CellList | None, pos: np.ndarray, vol: np.ndarray,
               values: np.ndarray, kernel: KernelConstants, nearest: bool = False, plane: bool = False
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Kernel sum :math:`k_c` and raw sums :math:`S_\\phi=\\sum_j\\phi_jW_jV_j` at ``points``.

    Parameters
    ----------
    points : (n, 3) positions.
    cells : :func:`dsph.cells.build_cell_list` of ``pos``, cells of 2h (may be None without particles).
    pos : (np, 3) particle positions.
    vol : :math:`V_j` per particle (taken as float32).
    values : (np, nv) particle values :math:`\\phi_j` (taken as float32; nv may be 0).
    kernel : kernel constants (its ``kernel_size`` must equal the cell size).
    nearest : also give the nearest particle within the support of every point.
    plane : in 2-D, distances in the x-z plane (y ignored) rather than in space.

    Returns
    -------
    kc : (n,) float64; sums : (n, nv) float64; nearest : (n,) int64 index into ``pos`` (-1 where no
    particle is within the support; ties: the first in cell order), or None when not asked.
    """
    n = len(points)
    kc = np.zeros(n)
    sums = np.zeros((n, values.shape[1]))
    near = np.full(n, -1, dtype=np.int64) if nearest else _NO_NEAREST
    if n and len(pos):
        loop = _pair_loop(False, nearest, plane)
        loop(np.ascontiguousarray(points, dtype=np.float64), *_NO_NODES, *_cell_args(cells, pos, vol),
             np.ascontiguousarray(values[cells.order], dtype=np.float32), kernel.h, kernel.awen,
             kernel.kernel_size2, kc, sums, near)
        if nearest:
            near = np.where(near >= 0, cells.order[np.maximum(near, 0)], -1)
    return kc, sums, (near if nearest else None)


def node_sums(origin: np.ndarray, d: float, shape: np.ndarray, cells: CellList, pos: np.ndarray,
              vol: np.ndarray, kernel: KernelConstants, plane: bool = True) -> np.ndarray:
    """Kernel sum :math:`\\sum_j W_jV_j` at the nodes ``origin + (ix, iy, iz) * d`` of a grid of
    ``shape`` = (nx, ny, nz) nodes: (nx*ny*nz,) float64, x fastest (in 2-D ny = 1, the case's x-z
    plane). Arguments as :func:`point_sums`; no point array is made (IsoSurface's grids are large)."""
    kc = np.zeros(int(np.prod(shape)))
    if len(kc) and len(pos):
        loop = _pair_loop(True, False, plane)
        loop(_NO_POINTS, np.asarray(origin, dtype=np.float64), float(d), np.asarray(shape, dtype=np.int64),
             *_cell_args(cells, pos, vol), np.zeros((len(pos), 0), dtype=np.float32), kernel.h, kernel.awen,
             kernel.kernel_size2, kc, np.zeros((len(kc), 0)), _NO_NEAREST)
    return kc


def shepard(kc: np.ndarray, sums: np.ndarray, kclimit: float, kcdummy: float, kcusedummy: bool) -> np.ndarray:
    """Shepard-corrected values :math:`S_\\phi/k_c` where :math:`k_c \\ge` ``kclimit``, elsewhere
    ``kcdummy`` (``kcusedummy``) or the raw sum :math:`S_\\phi` (MeasureTool / IsoSurface
    ``-kclimit``, ``-kcdummy``, ``-kcusedummy``)."""
    ok = kc >= kclimit
    return np.where(ok[:, None], sums / np.where(ok, kc, 1.0)[:, None], kcdummy if kcusedummy else sums)
