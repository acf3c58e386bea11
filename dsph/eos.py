r"""Tait equation of state for the post-processing tools (solver-numerics.md §1.2 and §1.4).

.. math::
    p = B\left[\left(\rho/\rho_0\right)^{\gamma} - 1\right], \qquad
    c_{s0} = \sqrt{\gamma B/\rho_0}

[FunSphEos.h ComputePressMonaghan]. The solver evaluates the pressure in float32 every step
(``solver/eos.py``, numba); the real PartVTK and MeasureTool evaluate the same formula in double
and store float32 (bi4-and-tools.md §4.3: a float32 evaluation differs from their files by up to
2e-5 relative, from the cancellation in the ``- 1``). ``precision`` picks the arithmetic.
"""
from __future__ import annotations

import math

import numpy as np


def tait_pressure(rhop: np.ndarray, b: float, rhop0: float, gamma: float,
                  precision: type = np.float64) -> np.ndarray:
    """Tait pressure [Pa] of every density ``rhop`` [kg/m^3], stored as float32.

    Parameters
    ----------
    rhop : densities.
    b, rhop0, gamma : Tait constant B [Pa], reference density [kg/m^3], polytropic exponent.
    precision : ``np.float64`` (the tools, default) or ``np.float32`` (the solver's arithmetic).
    """
    r = np.asarray(rhop, dtype=precision) / precision(rhop0)
    return (precision(b) * (r ** precision(gamma) - precision(1.0))).astype(np.float32)


def sound_speed(b: float, rhop0: float, gamma: float) -> float:
    """Reference speed of sound :math:`c_{s0}=\\sqrt{\\gamma B/\\rho_0}` [m/s], in double."""
    return math.sqrt(float(gamma) * float(b) / float(rhop0))
