r"""Tait equation of state, once for the solver and the post tools (solver-numerics.md §1.2, §1.4).

.. math::
    p = B\left[\left(\rho/\rho_0\right)^{\gamma} - 1\right], \qquad
    c_{s0} = \sqrt{\gamma B/\rho_0}

[FunSphEos.h ComputePressMonaghan]: no background pressure, no clipping of negative pressures.
The solver evaluates it in float32 for every particle at the start of every interaction
(:func:`compute_pressure` on float32 arrays); the real PartVTK and MeasureTool evaluate the same
formula in double and store float32 (bi4-and-tools.md §4.3: a float32 evaluation differs from
their files by up to 2e-5 relative, from the cancellation in the ``- 1``), which
:func:`tait_pressure` does by default.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always", error_model="numpy")
def tait(rho, rho0, b, gamma):
    """Pressure of one particle, :math:`B[(\\rho/\\rho_0)^\\gamma-1]`, in the arguments' precision."""
    return b * ((rho / rho0) ** gamma - np.float32(1.0))


@njit(cache=True, parallel=True, error_model="numpy")
def compute_pressure(rho: np.ndarray, n: int, rho0, b, gamma, press: np.ndarray) -> None:
    """Fill ``press[:n]`` with the Tait pressure of ``rho[:n]`` (:func:`tait`; float32 arrays and
    constants give the solver's float32 arithmetic)."""
    for p in prange(n):
        press[p] = tait(rho[p], rho0, b, gamma)


def tait_pressure(rhop: np.ndarray, b: float, rhop0: float, gamma: float,
                  precision: type = np.float64) -> np.ndarray:
    """Tait pressure [Pa] of every density ``rhop`` [kg/m^3], stored as float32.

    Parameters
    ----------
    rhop : densities.
    b, rhop0, gamma : Tait constant B [Pa], reference density [kg/m^3], polytropic exponent.
    precision : ``np.float64`` (the tools, default) or ``np.float32`` (the solver's arithmetic).
    """
    rho = np.ascontiguousarray(rhop, dtype=precision)
    flat = rho.reshape(-1)
    press = np.empty_like(flat)
    compute_pressure(flat, len(flat), precision(rhop0), precision(b), precision(gamma), press)
    return press.astype(np.float32).reshape(rho.shape)


def sound_speed(b: float, rhop0: float, gamma: float) -> float:
    """Reference speed of sound :math:`c_{s0}=\\sqrt{\\gamma B/\\rho_0}` [m/s], in double."""
    return math.sqrt(float(gamma) * float(b) / float(rhop0))
