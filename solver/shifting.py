"""Particle shifting (solver-numerics.md §8, modes 1-3) [JSphShifting::RunCpu].

From the sums of the interaction (:math:`\\nabla C_a`, :math:`\\nabla\\cdot\\mathbf r_a`, see
:mod:`solver.interaction`), for every fluid particle whose shifting was not switched off:

.. math:: \\delta\\mathbf r_a=\\text{ShiftCoef}\\cdot h\\,|\\mathbf v_a|\\,\\Delta t\\,\\nabla C_a\\cdot f,
          \\quad f=\\frac{\\nabla\\cdot\\mathbf r_a-T_{FS}}{d-T_{FS}}\\ (0 \\text{ below } T_{FS})

where the factor f applies only when ShiftTFS :math:`T_{FS}>0`; each component clipped to
:math:`\\pm0.1\\,dp`.  :math:`|\\mathbf v_a|` is the velocity when
shifting runs (:math:`\\mathbf v^n` in Verlet, :math:`\\mathbf v^{n+1/2}` in the symplectic
corrector); the shift is added to the position only (Verlet and corrector updates).
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True, error_model="numpy")
def compute_shift(npb, npt, shiftacc, vel, dt, coef_h, tfs, dim, maxdist, shift):
    """Fill ``shift[npb:npt]`` (float32 displacements) from ``shiftacc`` (see module docstring)."""
    for p in prange(npb, npt):
        if not np.isfinite(shiftacc[p, 0]):
            shift[p, 0] = 0.0
            shift[p, 1] = 0.0
            shift[p, 2] = 0.0
            continue
        vx, vy, vz = vel[p, 0], vel[p, 1], vel[p, 2]
        umagn = coef_h * np.sqrt(np.float64(vx * vx + vy * vy + vz * vz)) * dt
        if tfs > 0.0:
            divr = np.float64(shiftacc[p, 3])
            umagn = 0.0 if divr < tfs else umagn * (divr - tfs) / (dim - tfs)
        for k in range(3):
            d = np.float64(shiftacc[p, k]) * umagn
            shift[p, k] = min(max(d, -maxdist), maxdist)
