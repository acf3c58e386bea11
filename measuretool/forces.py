r"""Fluid force on boundary particles from the SPH momentum equation (ComputeForces, spec §4.5).

For every selected boundary particle :math:`a` and the fluid particles :math:`b` within
:math:`2h` (solver-numerics §2.3-2.5, with the case's kernel):

.. math::
    \mathbf a_a = -\sum_b m_b\Big[\frac{p_a+p_b}{\rho_a\rho_b} + T_{ab} + \Pi_{ab}\Big]
                   \nabla_a W_{ab} \;+\; \text{laminar term},

:math:`p` from the Tait equation of each particle's density, :math:`T_{ab}` the cubic-kernel
tensile correction (0 with Wendland). Artificial viscosity, for approaching pairs only:
:math:`\Pi_{ab}=-\alpha c_{s0}\mu_{ab}/\bar\rho_{ab}`, :math:`\mu_{ab}=2h\,\mathbf v_{ab}\cdot
\mathbf r_{ab}/(r^2+\eta^2)`, :math:`\eta^2=0.01h^2`, :math:`\alpha` = Visco x ViscoBoundFactor.
**2h, not h** (the solver's §2.4 uses h): only 2h reproduces the real ComputeForces 5.4 results of
the three fixtures (to 1e-6 relative; with h the viscous part is half of what it wrote).
Laminar: :math:`+\sum_b m_b\,4\nu(\mathbf r_{ab}\cdot\nabla_aW_{ab})\mathbf v_{ab}/
((\rho_a+\rho_b)(r^2+\eta^2))`.

The force is :math:`\mathbf F=\sum_a m_a\mathbf a_a` (per unit width in 2-D). Pair quantities are
float32 as in DualSPHysics; the loop runs in parallel over the targets, each summing its
neighbours in cell order, and the final sum over targets is sequential: results do not depend on
the thread count.

The pair loop is :func:`dsph.toolinteraction.interact` (shared with PartVTK's ``-vars:+ace,+vor``).
"""
from __future__ import annotations

import numpy as np

from dsph.cells import CellList
from dsph.toolinteraction import VISCO_ARTIFICIAL, VISCO_LAMINAR, ForceModel, interact
from dsph.kernels import KernelConstants

__all__ = ["VISCO_ARTIFICIAL", "VISCO_LAMINAR", "ForceModel", "boundary_acceleration", "total_force"]


def boundary_acceleration(tpos: np.ndarray, tvel: np.ndarray, trho: np.ndarray, tpress: np.ndarray,
                          fluid: CellList, fpos: np.ndarray, fvel: np.ndarray, frho: np.ndarray,
                          fpress: np.ndarray, massfluid: float, kc: KernelConstants,
                          model: ForceModel) -> np.ndarray:
    """(n, 3) float32 acceleration that the fluid imposes on each target particle.

    ``fluid`` is the :func:`dsph.cells.build_cell_list` of the fluid positions ``fpos`` (2h cells);
    velocities float32, densities and pressures float32.
    """
    n, nf = len(tpos), len(fpos)
    ace, _ = interact(tpos, tvel, trho, tpress, np.ones(n, np.uint8), fluid, fpos, fvel, frho, fpress,
                      np.full(nf, np.float32(massfluid)), np.zeros(nf, np.uint8), kc, model)
    return ace


def total_force(ace: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """:math:`\\sum_a m_a\\mathbf a_a` in double, summed in a fixed order."""
    return (np.asarray(ace, dtype=np.float64) * np.asarray(mass, dtype=np.float64)[:, None]).sum(axis=0)
