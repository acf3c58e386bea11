r"""Kernel interpolation of particle data at measuring points, and the free-surface elevation.

Spec §4.4 (MeasureTool). At a point :math:`\mathbf x` and for the selected particles :math:`j`
within the kernel support :math:`2h`:

.. math::
    k_c(\mathbf x) = \sum_j W(\mathbf x-\mathbf x_j)\,\frac{m_j}{\rho_j},\qquad
    \hat\phi(\mathbf x) = \frac{1}{k_c}\sum_j \phi_j\,W(\mathbf x-\mathbf x_j)\,\frac{m_j}{\rho_j}

(Shepard correction), used when :math:`k_c \ge` ``kclimit``; below it the point gets ``kcdummy``
(``kcusedummy``) or the uncorrected sum. :math:`W` is DualSPHysics' Wendland kernel
(:mod:`dsph.kernels`), evaluated in float32 on the float32 distance as the tools do; the sums are
double. Checked against the real MeasureTool (fixtures ``Measure_*.csv``): the same digits.

The free-surface quantities built on :math:`k_c` are in :mod:`measuretool.elevation`.

Loops are numba, parallel over the points, each point visiting the particles of its 3x3(x3)
neighbour cells of :mod:`dsph.cells` in cell order, so the sums do not depend on the thread count.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from dsph.cells import CellList, block_bounds, cell_of_point, row_range
from dsph.kernels import KernelConstants, wendland_wab


@njit(cache=True, parallel=True)
def _interpolate(points: np.ndarray, pos: np.ndarray, vol: np.ndarray, values: np.ndarray,
                 begin: np.ndarray, origin: np.ndarray, size: float, ncells: np.ndarray, dim: int,
                 h: np.float32, awen: np.float32, ks2: np.float32,
                 kc: np.ndarray, sums: np.ndarray) -> None:
    """Kernel sum ``kc[i]`` and raw weighted sums ``sums[i, k]`` at every point ``i``.

    ``pos``, ``vol``, ``values`` are in cell order (sorted by the cell list), ``begin`` its table.
    """
    nv = values.shape[1]
    for i in prange(points.shape[0]):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        cx, cy, cz = cell_of_point(px, py, pz, origin, size, ncells, dim)
        x0, x1, y0, y1, z0, z1 = block_bounds(cx, cy, cz, ncells, 1)
        k = 0.0
        acc = np.zeros(nv)
        for kz in range(z0, z1 + 1):
            for ky in range(y0, y1 + 1):
                start, stop = row_range(x0, x1, ky, kz, ncells, begin)
                for j in range(start, stop):
                    # float32 distance, as the tools compute pair quantities.
                    dx = np.float32(px - pos[j, 0])
                    dy = np.float32(py - pos[j, 1])
                    dz = np.float32(pz - pos[j, 2])
                    rr2 = dx * dx + dy * dy + dz * dz
                    if rr2 <= ks2:
                        wv = wendland_wab(rr2, h, awen) * vol[j]
                        k += wv
                        for v in range(nv):
                            acc[v] += np.float64(values[j, v] * wv)
        kc[i] = k
        for v in range(nv):
            sums[i, v] = acc[v]


def kernel_sums(points: np.ndarray, cells: CellList, pos: np.ndarray, vol: np.ndarray,
                values: np.ndarray, kernel: KernelConstants) -> tuple[np.ndarray, np.ndarray]:
    """Kernel sum and raw sums :math:`\\sum_j\\phi_jW_j V_j` at ``points``.

    Parameters
    ----------
    points : (n, 3) float64 positions.
    cells : :func:`dsph.cells.build_cell_list` of the selected particles, cells of 2h.
    pos : (np, 3) positions of the selected particles (those ``cells`` was built from).
    vol : :math:`m_j/\\rho_j` per particle (float32).
    values : (np, nv) float32 particle values to interpolate (nv may be 0).
    kernel : kernel constants (its ``kernel_size`` must equal the cell size).
    """
    n = len(points)
    kc = np.zeros(n)
    sums = np.zeros((n, values.shape[1]))
    if n and len(cells.order):
        o = cells.order
        g = cells.grid
        _interpolate(np.ascontiguousarray(points, dtype=np.float64), np.ascontiguousarray(pos[o]),
                     np.ascontiguousarray(vol[o], dtype=np.float32),
                     np.ascontiguousarray(values[o], dtype=np.float32),
                     cells.begin, g.origin, g.size, g.ncells, g.dim,
                     kernel.h, kernel.awen, kernel.kernel_size2, kc, sums)
    return kc, sums


def shepard(kc: np.ndarray, sums: np.ndarray, kclimit: float, kcdummy: float,
            kcusedummy: bool) -> np.ndarray:
    """Corrected values: ``sums / kc`` where ``kc >= kclimit``, else ``kcdummy`` or the raw sum."""
    ok = kc >= kclimit
    out = np.where(ok[:, None], sums / np.where(ok, kc, 1.0)[:, None], kcdummy if kcusedummy else sums)
    return out

