"""Viscosity terms of the momentum equation for one pair (solver-numerics.md §2.4, §2.5).

All arguments and results are float32; ``dot`` is :math:`\\mathbf v_{ab}\\cdot\\mathbf r_{ab}` and
``dot_rr2`` is ``dot / (r^2 + eta^2)``.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def artificial_coef(dot: np.float32, dot_rr2: np.float32, rhoa: np.float32, rhob: np.float32,
                    alpha: np.float32, cs0: np.float32, h: np.float32, massb: np.float32) -> np.float32:
    """Monaghan (1992) artificial viscosity, returned as :math:`m_b\\Pi_{ab}`.

    Only approaching pairs (:math:`\\mathbf v_{ab}\\cdot\\mathbf r_{ab}<0`) contribute:

    .. math:: \\mu_{ab}=\\frac{h\\,\\mathbf v_{ab}\\cdot\\mathbf r_{ab}}{r^2+\\eta^2},\\qquad
              \\Pi_{ab}=\\frac{-\\alpha\\,c_{s0}\\,\\mu_{ab}}{(\\rho_a+\\rho_b)/2}

    with the constant :math:`c_{s0}` as mean sound speed and :math:`h` (not 2h) in :math:`\\mu`.
    The acceleration of ``a`` is :math:`-m_b\\Pi_{ab}\\nabla_aW_{ab}` (solver-numerics §2.4).
    """
    if dot < np.float32(0.0):
        amubar = h * dot_rr2
        robar = (rhoa + rhob) * np.float32(0.5)
        return (-alpha * cs0 * amubar / robar) * massb
    return np.float32(0.0)


@njit(cache=True, inline="always", error_model="numpy")
def laminar_coef(rr2: np.float32, eta2: np.float32, rhoa: np.float32, rhob: np.float32, nu: np.float32,
                 dot3: np.float32, massb: np.float32) -> np.float32:
    """Lo & Shao (2002) laminar viscosity coefficient (solver-numerics §2.5).

    .. math:: \\mathbf a_a \\mathrel{+}= m_b\\,\\frac{4\\nu\\,(\\mathbf r_{ab}\\cdot\\nabla_aW_{ab})}
              {(\\rho_a+\\rho_b)(r^2+\\eta^2)}\\,\\mathbf v_{ab}

    ``dot3`` is :math:`\\mathbf r_{ab}\\cdot\\nabla_aW_{ab}`; the returned factor multiplies
    :math:`\\mathbf v_{ab}`.
    """
    temp = np.float32(4.0) * nu / ((rr2 + eta2) * (rhoa + rhob))
    return massb * temp * dot3
