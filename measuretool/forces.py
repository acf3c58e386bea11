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
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from dsph.cells import CellList, block_bounds, cell_of_point, row_range
from dsph.kernels import (KERNEL_CUBIC, KERNEL_R2_MIN, KernelConstants, cubic_fac, cubic_tensil,
                          wendland_fac)

# ViscoTreatment codes (solver-numerics §1.5).
VISCO_ARTIFICIAL = 1
VISCO_LAMINAR = 3


@dataclass(frozen=True)
class ForceModel:
    """Physics of the force computation.

    kernel : 1 cubic spline, 2 Wendland; visco_type : 1 artificial, 3 laminar (2 laminar+SPS is
    computed as laminar); visco : alpha or nu times ViscoBoundFactor; cs0 : speed of sound [m/s].
    """

    kernel: int
    visco_type: int
    visco: float
    cs0: float


@njit(cache=True, parallel=True)
def _ace(tpos, tvel, trho, tpress, fpos, fvel, frho, fpress, begin, origin, size, ncells, dim,
         kind, h, ks2, bwenh, a2, a24, c1, d1, c2, odwdp, massf, vtype, visco, cs0, ace):
    """Acceleration of each target from the fluid particles (fluid arrays in cell order)."""
    f32 = np.float32
    eta2 = f32(0.01) * h * h
    hvisc = f32(2.0) * h
    r2min = f32(KERNEL_R2_MIN)
    for a in prange(tpos.shape[0]):
        cx, cy, cz = cell_of_point(tpos[a, 0], tpos[a, 1], tpos[a, 2], origin, size, ncells, dim)
        x0, x1, y0, y1, z0, z1 = block_bounds(cx, cy, cz, ncells, 1)
        ax, ay, az = f32(0.0), f32(0.0), f32(0.0)
        ra, pa = trho[a], tpress[a]
        for kz in range(z0, z1 + 1):
            for ky in range(y0, y1 + 1):
                start, stop = row_range(x0, x1, ky, kz, ncells, begin)
                for b in range(start, stop):
                    dx = f32(tpos[a, 0] - fpos[b, 0])
                    dy = f32(tpos[a, 1] - fpos[b, 1])
                    dz = f32(tpos[a, 2] - fpos[b, 2])
                    rr2 = dx * dx + dy * dy + dz * dz
                    if rr2 > ks2 or rr2 < r2min:
                        continue
                    rb, pb = frho[b], fpress[b]
                    if kind == KERNEL_CUBIC:
                        fac = cubic_fac(rr2, h, c1, d1, c2)
                        prs = (pa + pb) / (ra * rb) + cubic_tensil(rr2, h, a2, a24, odwdp, pa, ra, pb, rb)
                    else:
                        fac = wendland_fac(rr2, h, bwenh)
                        prs = (pa + pb) / (ra * rb)
                    frx, fry, frz = fac * dx, fac * dy, fac * dz
                    dvx = tvel[a, 0] - fvel[b, 0]
                    dvy = tvel[a, 1] - fvel[b, 1]
                    dvz = tvel[a, 2] - fvel[b, 2]
                    pi = f32(0.0)
                    if vtype == VISCO_ARTIFICIAL:
                        dot = dvx * dx + dvy * dy + dvz * dz
                        if dot < 0:
                            amubar = hvisc * dot / (rr2 + eta2)
                            pi = -visco * cs0 * amubar / ((ra + rb) * f32(0.5))
                    p1 = -massf * (prs + pi)
                    ax += p1 * frx
                    ay += p1 * fry
                    az += p1 * frz
                    if vtype != VISCO_ARTIFICIAL:
                        lam = massf * (f32(4.0) * visco / ((rr2 + eta2) * (ra + rb))) \
                            * (dx * frx + dy * fry + dz * frz)
                        ax += lam * dvx
                        ay += lam * dvy
                        az += lam * dvz
        ace[a, 0], ace[a, 1], ace[a, 2] = ax, ay, az


def boundary_acceleration(tpos: np.ndarray, tvel: np.ndarray, trho: np.ndarray, tpress: np.ndarray,
                          fluid: CellList, fpos: np.ndarray, fvel: np.ndarray, frho: np.ndarray,
                          fpress: np.ndarray, massfluid: float, kc: KernelConstants,
                          model: ForceModel) -> np.ndarray:
    """(n, 3) float32 acceleration that the fluid imposes on each target particle.

    ``fluid`` is the :func:`dsph.cells.build_cell_list` of the fluid positions ``fpos`` (2h cells);
    velocities float32, densities and pressures float32.
    """
    f32 = np.float32
    ace = np.zeros((len(tpos), 3), dtype=np.float32)
    if len(tpos) == 0 or len(fluid.order) == 0:
        return ace
    o = fluid.order
    g = fluid.grid
    _ace(np.ascontiguousarray(tpos, dtype=np.float64), np.ascontiguousarray(tvel, dtype=f32),
         np.ascontiguousarray(trho, dtype=f32), np.ascontiguousarray(tpress, dtype=f32),
         np.ascontiguousarray(fpos[o], dtype=np.float64), np.ascontiguousarray(fvel[o], dtype=f32),
         np.ascontiguousarray(frho[o], dtype=f32), np.ascontiguousarray(fpress[o], dtype=f32),
         fluid.begin, g.origin, g.size, g.ncells, g.dim, model.kernel, kc.h, kc.kernel_size2,
         kc.bwenh, kc.cubic_a2, kc.cubic_a24, kc.cubic_c1, kc.cubic_d1, kc.cubic_c2, kc.cubic_od_wdeltap,
         f32(massfluid), model.visco_type, f32(model.visco), f32(model.cs0), ace)
    return ace


def total_force(ace: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """:math:`\\sum_a m_a\\mathbf a_a` in double, summed in a fixed order."""
    return (np.asarray(ace, dtype=np.float64) * np.asarray(mass, dtype=np.float64)[:, None]).sum(axis=0)
