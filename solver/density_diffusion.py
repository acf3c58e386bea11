"""Density diffusion terms for one pair (solver-numerics.md §2.7).

Both share the prefactor :math:`\\delta_\\Phi\\,2h\\,c_{s0}` (``ddtkh_cs0``). The cancellation rules
per particle (which neighbours switch the term off) live in :mod:`solver.interaction`.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def molteni(rhoa: np.float32, rhob: np.float32, massb: np.float32, dot3: np.float32, rr2: np.float32,
            eta2: np.float32, ddtkh_cs0: np.float32) -> np.float32:
    """Molteni & Colagrossi (2009) term (DDT=1), added to :math:`\\dot\\rho_a`.

    .. math:: D_{ab}=\\delta_\\Phi 2h c_{s0}\\Big(\\frac{\\rho_a}{\\rho_b}-1\\Big)m_b
              \\frac{\\mathbf r_{ab}\\cdot\\nabla_aW_{ab}}{r^2+\\eta^2}
    """
    visc_densi = ddtkh_cs0 * (rhoa / rhob - np.float32(1.0)) / (rr2 + eta2)
    return visc_densi * dot3 * massb


@njit(cache=True, error_model="numpy")
def fourtakas(rhoa: np.float32, rhob: np.float32, massb: np.float32, dot3: np.float32, rr2: np.float32,
              eta2: np.float32, ddtkh_cs0: np.float32, drz: np.float32, ddtgz: np.float32,
              rho0: np.float32, inv_gamma: np.float32, root: tuple, series: bool) -> np.float32:
    """Fourtakas et al. (2019) term (DDT=2/3), added to :math:`\\dot\\rho_a`.

    .. math:: \\rho^H_{ba}=\\rho_0\\Big[\\big(1+\\tfrac{\\rho_0|g_z|}{B}(z_a-z_b)\\big)^{1/\\gamma}-1\\Big],
              \\quad D_{ab}=-\\delta_\\Phi 2h c_{s0}\\big[(\\rho_b-\\rho_a)-\\rho^H_{ba}\\big]
              \\frac{m_b}{\\rho_b}\\frac{\\mathbf r_{ab}\\cdot\\nabla_aW_{ab}}{r^2+\\eta^2}

    ``ddtgz`` is :math:`\\rho_0|g_z|/B` and ``drz`` is :math:`z_a-z_b`.  The root
    :math:`(1+u)^{1/\\gamma}` is ``powf`` (DualSPHysics) or, with ``series``, its binomial series to
    :math:`u^4` with the coefficients ``root`` (:func:`root_series`), which vectorises; the solver
    takes the series only where it is exact to float32 (:func:`series_is_exact`).
    """
    u = ddtgz * drz
    if series:
        rh_root = np.float32(1.0) + u * (root[0] + u * (root[1] + u * (root[2] + u * root[3])))
    else:
        rh_root = (np.float32(1.0) + u) ** inv_gamma
    drho = rho0 * rh_root - rho0
    visc_densi = ddtkh_cs0 * ((rhob - rhoa) - drho) / (rr2 + eta2)
    return -(visc_densi * dot3 * massb / rhob)


def root_series(gamma: float) -> tuple[np.float32, ...]:
    """Binomial coefficients :math:`\\binom{a}{k}`, k = 1..4, of :math:`(1+u)^a`,
    :math:`a = 1/\\gamma` (float32)."""
    a = 1.0 / gamma
    c, out = 1.0, []
    for k in range(1, 5):
        c *= (a - k + 1) / k
        out.append(np.float32(c))
    return tuple(out)


def series_is_exact(gamma: float, ddtgz: float, h: float) -> bool:
    """Whether the series of :func:`fourtakas` is exact to float32 for every pair: its first
    neglected term :math:`|\\binom{a}{5}|\\,u^5` stays below 1e-8 for :math:`|u|\\le\\rho_0|g_z|/B\\cdot2h`
    (:math:`|z_a-z_b|\\le2h`).  Typical cases have :math:`u \\le 5\\cdot10^{-3}` (error < 1e-13)."""
    a = 1.0 / gamma
    c5 = abs(a * (a - 1) * (a - 2) * (a - 3) * (a - 4) / 120.0)
    return c5 * (abs(ddtgz) * 2.0 * h) ** 5 <= 1e-8
