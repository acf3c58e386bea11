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

The free-surface quantities built on :math:`k_c` are in :mod:`measuretool.hvars`.

Loops are numba, parallel over the points, each point visiting the particles of its 3x3x3
neighbour cells in cell order, so the sums do not depend on the thread count.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from dsph.kernels import KernelConstants, wendland_wab
from measuretool.neighbours import CellList


@njit(cache=True, parallel=True)
def _interpolate(points: np.ndarray, pos: np.ndarray, vol: np.ndarray, values: np.ndarray,
                 begin: np.ndarray, ncell: np.ndarray, cmin: np.ndarray, scell: float,
                 h: np.float32, awen: np.float32, ks2: np.float32,
                 kc: np.ndarray, sums: np.ndarray) -> None:
    """Kernel sum ``kc[i]`` and raw weighted sums ``sums[i, k]`` at every point ``i``."""
    nv = values.shape[1]
    for i in prange(points.shape[0]):
        cx = int(np.floor((points[i, 0] - cmin[0]) / scell))
        cy = int(np.floor((points[i, 1] - cmin[1]) / scell))
        cz = int(np.floor((points[i, 2] - cmin[2]) / scell))
        k = 0.0
        acc = np.zeros(nv)
        for z in range(max(cz - 1, 0), min(cz + 2, ncell[2])):
            for y in range(max(cy - 1, 0), min(cy + 2, ncell[1])):
                for x in range(max(cx - 1, 0), min(cx + 2, ncell[0])):
                    c = x + ncell[0] * (y + ncell[1] * z)
                    for j in range(begin[c], begin[c + 1]):
                        dx = np.float32(points[i, 0] - pos[j, 0])
                        dy = np.float32(points[i, 1] - pos[j, 1])
                        dz = np.float32(points[i, 2] - pos[j, 2])
                        rr2 = dx * dx + dy * dy + dz * dz
                        if rr2 <= ks2:
                            wv = wendland_wab(rr2, h, awen) * vol[j]
                            k += wv
                            for v in range(nv):
                                acc[v] += np.float64(values[j, v] * wv)
        kc[i] = k
        for v in range(nv):
            sums[i, v] = acc[v]


def kernel_sums(points: np.ndarray, cells: CellList, vol: np.ndarray, values: np.ndarray,
                kernel: KernelConstants) -> tuple[np.ndarray, np.ndarray]:
    """Kernel sum and raw sums :math:`\\sum_j\\phi_jW_j V_j` at ``points``.

    Parameters
    ----------
    points : (n, 3) float64 positions.
    cells : cell list of the selected particles (cell size >= 2h).
    vol : :math:`m_j/\\rho_j` per particle, float32, in the particles' original order.
    values : (np, nv) float32 particle values to interpolate (nv may be 0).
    kernel : kernel constants of the case.
    """
    n = len(points)
    kc = np.zeros(n)
    sums = np.zeros((n, values.shape[1]))
    if n and cells.count:
        _interpolate(np.ascontiguousarray(points, dtype=np.float64), cells.pos,
                     np.ascontiguousarray(vol[cells.order], dtype=np.float32),
                     np.ascontiguousarray(values[cells.order], dtype=np.float32),
                     cells.begin, cells.ncell, cells.cmin, cells.scell,
                     kernel.h, kernel.awen, kernel.kernel_size2, kc, sums)
    return kc, sums


def shepard(kc: np.ndarray, sums: np.ndarray, kclimit: float, kcdummy: float,
            kcusedummy: bool) -> np.ndarray:
    """Corrected values: ``sums / kc`` where ``kc >= kclimit``, else ``kcdummy`` or the raw sum."""
    ok = kc >= kclimit
    out = np.where(ok[:, None], sums / np.where(ok, kc, 1.0)[:, None], kcdummy if kcusedummy else sums)
    return out

