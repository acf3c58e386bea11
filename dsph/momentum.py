r"""The momentum equation of one particle pair, once for every user.

Used by the solver's interaction passes (:mod:`solver.interaction`), its in-run force gauge
(:mod:`solver.gauges`) and the post tools' force and acceleration (:mod:`dsph.toolinteraction`:
ComputeForces, PartVTK's ``ace``). solver-numerics.md §2.3-2.5:

.. math::
    \mathbf a_a = \sum_b \big(c_p - c_v\big)\nabla_a W_{ab} + \text{laminar},\qquad
    c_p = -m_b\Big[\frac{p_a+p_b}{\rho_a\rho_b} + T_{ab}\Big],\qquad c_v = m_b\Pi_{ab},

:math:`T_{ab}` the cubic spline's tensile correction (:func:`dsph.kernels.cubic_tensil`; 0 with
Wendland), :math:`\Pi_{ab}` Monaghan's artificial viscosity (:func:`artificial_coef`) and the laminar
term of Lo & Shao (:func:`laminar_coef`). Where the users differ, the difference is a parameter:
``hmu``, the length in :math:`\mu_{ab}`, is h in the solver and 2h in the post tools (only 2h
reproduces the real ComputeForces 5.4 results of the fixtures, :mod:`dsph.toolinteraction`).

All arguments and results are float32 as in DualSPHysics. The functions are small and compiled
once each; LLVM inlines them into the pair loops, where the options are constants.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from dsph.kernels import KERNEL_CUBIC, cubic_tensil


@njit(cache=True, error_model="numpy")
def pressure_coef(pra, prb, rhoa, rhob, rr2, kernel, h, a2, a24, od_wdeltap):
    r""":math:`\frac{p_a+p_b}{\rho_a\rho_b} + T_{ab}` (solver-numerics §2.3); :math:`T_{ab}` (cubic spline
    only, Monaghan 2000) from the kernel constants ``a2``, ``a24`` and :math:`1/W(\Delta p)`."""
    prs = (pra + prb) / (rhoa * rhob)
    if kernel == KERNEL_CUBIC:
        prs += cubic_tensil(rr2, h, a2, a24, od_wdeltap, pra, rhoa, prb, rhob)
    return prs


@njit(cache=True, error_model="numpy")
def artificial_coef(dot, dot_rr2, rhoa, rhob, alpha, cs0, hmu, massb):
    r"""Monaghan (1992) artificial viscosity, returned as :math:`c_v = m_b\Pi_{ab}`.

    Only approaching pairs (:math:`\mathbf v_{ab}\cdot\mathbf r_{ab}<0`, ``dot``) contribute:

    .. math:: \mu_{ab}=\frac{h_\mu\,\mathbf v_{ab}\cdot\mathbf r_{ab}}{r^2+\eta^2},\qquad
              \Pi_{ab}=\frac{-\alpha\,c_{s0}\,\mu_{ab}}{(\rho_a+\rho_b)/2}

    with ``dot_rr2`` = :math:`\mathbf v_{ab}\cdot\mathbf r_{ab}/(r^2+\eta^2)`, the constant :math:`c_{s0}`
    as mean sound speed and :math:`h_\mu` = ``hmu`` (h in the solver, 2h in the post tools).
    The acceleration of ``a`` is :math:`-m_b\Pi_{ab}\nabla_aW_{ab}` (solver-numerics §2.4).
    """
    if dot < np.float32(0.0):
        amubar = hmu * dot_rr2
        robar = (rhoa + rhob) * np.float32(0.5)
        return (-alpha * cs0 * amubar / robar) * massb
    return np.float32(0.0)


@njit(cache=True, error_model="numpy")
def laminar_coef(rr2, eta2, rhoa, rhob, nu, dot3, massb):
    r"""Lo & Shao (2002) laminar viscosity coefficient (solver-numerics §2.5).

    .. math:: \mathbf a_a \mathrel{+}= m_b\,\frac{4\nu\,(\mathbf r_{ab}\cdot\nabla_aW_{ab})}
              {(\rho_a+\rho_b)(r^2+\eta^2)}\,\mathbf v_{ab}

    ``dot3`` is :math:`\mathbf r_{ab}\cdot\nabla_aW_{ab}`; the returned factor multiplies
    :math:`\mathbf v_{ab}`.
    """
    temp = np.float32(4.0) * nu / ((rr2 + eta2) * (rhoa + rhob))
    return massb * temp * dot3


@njit(cache=True, error_model="numpy")
def momentum_coefs(pra, prb, rhoa, rhob, massb, rr2, dot, dot_rr2, alpha, cs0, hmu, artificial, kernel, h,
                   a2, a24, od_wdeltap):
    r"""``(c_p, c_v)`` of the pair: :math:`\mathbf a_a \mathrel{+}= c_p\nabla_aW_{ab} - c_v\nabla_aW_{ab}`
    (module docstring); :math:`c_v = 0` unless ``artificial`` (ViscoTreatment 1)."""
    c_p = -pressure_coef(pra, prb, rhoa, rhob, rr2, kernel, h, a2, a24, od_wdeltap) * massb
    c_v = artificial_coef(dot, dot_rr2, rhoa, rhob, alpha, cs0, hmu, massb) if artificial else np.float32(0.0)
    return c_p, c_v
