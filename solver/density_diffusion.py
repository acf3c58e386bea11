"""Density diffusion terms for one pair (solver-numerics.md §2.7).

Both share the prefactor :math:`\\delta_\\Phi\\,2h\\,c_{s0}` (``ddtkh_cs0``). The cancellation rules
per particle (which neighbours switch the term off) live in :mod:`solver.interaction`.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def molteni(rhoa: np.float32, rhob: np.float32, massb: np.float32, dot3: np.float32, rr2: np.float32,
            eta2: np.float32, ddtkh_cs0: np.float32) -> np.float32:
    """Molteni & Colagrossi (2009) term (DDT=1), added to :math:`\\dot\\rho_a`.

    .. math:: D_{ab}=\\delta_\\Phi 2h c_{s0}\\Big(\\frac{\\rho_a}{\\rho_b}-1\\Big)m_b
              \\frac{\\mathbf r_{ab}\\cdot\\nabla_aW_{ab}}{r^2+\\eta^2}
    """
    visc_densi = ddtkh_cs0 * (rhoa / rhob - np.float32(1.0)) / (rr2 + eta2)
    return visc_densi * dot3 * massb


@njit(cache=True, inline="always", error_model="numpy")
def fourtakas(rhoa: np.float32, rhob: np.float32, massb: np.float32, dot3: np.float32, rr2: np.float32,
              eta2: np.float32, ddtkh_cs0: np.float32, drz: np.float32, ddtgz: np.float32,
              rho0: np.float32, inv_gamma: np.float32) -> np.float32:
    """Fourtakas et al. (2019) term (DDT=2/3), added to :math:`\\dot\\rho_a`.

    .. math:: \\rho^H_{ba}=\\rho_0\\Big[\\big(1+\\tfrac{\\rho_0|g_z|}{B}(z_a-z_b)\\big)^{1/\\gamma}-1\\Big],
              \\quad D_{ab}=-\\delta_\\Phi 2h c_{s0}\\big[(\\rho_b-\\rho_a)-\\rho^H_{ba}\\big]
              \\frac{m_b}{\\rho_b}\\frac{\\mathbf r_{ab}\\cdot\\nabla_aW_{ab}}{r^2+\\eta^2}

    ``ddtgz`` is :math:`\\rho_0|g_z|/B` and ``drz`` is :math:`z_a-z_b`.
    """
    rh = np.float32(1.0) + ddtgz * drz
    drho = rho0 * rh ** inv_gamma - rho0
    visc_densi = ddtkh_cs0 * ((rhob - rhoa) - drho) / (rr2 + eta2)
    return -(visc_densi * dot3 * massb / rhob)
