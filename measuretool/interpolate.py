r"""Kernel interpolation of particle data at measuring points (MeasureTool).

Spec §4.4 (MeasureTool). At a point :math:`\mathbf x` and for the selected particles :math:`j`
within the kernel support :math:`2h`:

.. math::
    k_c(\mathbf x) = \sum_j W(\mathbf x-\mathbf x_j)\,\frac{m_j}{\rho_j},\qquad
    \hat\phi(\mathbf x) = \frac{1}{k_c}\sum_j \phi_j\,W(\mathbf x-\mathbf x_j)\,\frac{m_j}{\rho_j}

(Shepard correction), used when :math:`k_c \ge` ``kclimit``; below it the point gets ``kcdummy``
(``kcusedummy``) or the uncorrected sum. :math:`W` is DualSPHysics' Wendland kernel
(:mod:`dsph.kernels`), evaluated in float32 on the float32 distance as the tools do; the sums are
double. Checked against the real MeasureTool (fixtures ``Measure_*.csv``): the same digits.

The sums are those of :mod:`dsph.pointsums` (the pair loop IsoSurface shares), with the distance
in space also in 2-D (a point off the case's plane is that far from its particles). The
free-surface quantities built on :math:`k_c` are in :mod:`measuretool.elevation`.
"""
from __future__ import annotations

import numpy as np

from dsph.cells import CellList
from dsph.kernels import KernelConstants
from dsph.pointsums import point_sums, shepard

__all__ = ["kernel_sums", "shepard"]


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
    kc, sums, _ = point_sums(points, cells, pos, vol, values, kernel)
    return kc, sums
