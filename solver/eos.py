"""Tait equation of state (solver-numerics.md §1.4).

.. math:: p = B\\left[(\\rho/\\rho_0)^{\\gamma} - 1\\right]

evaluated in float32 for every particle (boundary, floating, fluid) at the start of every
interaction; no background pressure and no clipping of negative pressures
[FunSphEos.h ComputePressMonaghan].
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always", error_model="numpy")
def tait_pressure(rho: np.float32, rho0: np.float32, b: np.float32, gamma: np.float32) -> np.float32:
    """Pressure of one particle, :math:`B[(\\rho/\\rho_0)^\\gamma-1]`, all in float32."""
    return b * ((rho / rho0) ** gamma - np.float32(1.0))


@njit(cache=True, parallel=True, error_model="numpy")
def compute_pressure(rho: np.ndarray, n: int, rho0: np.float32, b: np.float32, gamma: np.float32,
                     press: np.ndarray) -> None:
    """Fill ``press[:n]`` with the Tait pressure of ``rho[:n]`` (float32 in, float32 out)."""
    for p in prange(n):
        press[p] = tait_pressure(rho[p], rho0, b, gamma)
