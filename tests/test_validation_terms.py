"""Validation item 5: one force computation on hand-computable 3-particle sets, one term at a time.

Three 2-D particles, every pair inside the kernel support 2h: fluid ``a`` at the origin, fluid
``b`` and either a fixed boundary particle or a third fluid particle ``c``.  The solver's own
passes (``solver.interaction.make_passes``) run on them; the expected values are the formulas
of solver-numerics.md §1.3 (coded Wendland constants), §2.3 (pressure), §2.4 (artificial
viscosity), §2.6/§2.8 (continuity), §2.7 (DDT 1-3 with its cancellation table) and §2.9
(viscous dt term), written out here in float64 numpy pair by pair.  The solver works in float32:
tolerance rtol 2e-5 of the largest single contribution (atol), which float32 meets by ~10x.
"""
from __future__ import annotations

import numpy as np
import pytest

from solver.interaction import make_passes, pack_constants
from solver.neighbours import CellGrid

H = 0.02
RHO0, GAMMA, B = 1000.0, 7.0, 1.0e5
CS0 = np.sqrt(GAMMA * B / RHO0)
MF, MB = 0.36, 0.36
GZ = -9.81
ETA2 = 0.01 * H * H
FIXED, FLUID = 0, 3

# a, b, c: every distance below 2h = 0.04 (|ab| = 0.015, |ac| = 0.0206, |bc| = 0.0336).
POS = np.array([[0.0, 0.0, 0.0], [0.012, 0.0, 0.009], [-0.005, 0.0, -0.02]])


def wendland_grad(ra: np.ndarray, rb: np.ndarray) -> np.ndarray:
    """grad_a W_ab = F r_ab, F = bwenh (1 - q/2)^3, bwenh = -2.7852/h^4 (2-D coded decimal, §1.3)."""
    rab = ra - rb
    q = np.linalg.norm(rab) / H
    return (-2.7852 / H**4) * (1.0 - 0.5 * q) ** 3 * rab


def tait32(rho) -> np.ndarray:
    """Tait EOS B((rho/rho0)^gamma - 1) (§1.4) in float32 as the solver evaluates it; these are the
    pressures the passes are given, so the momentum check does not inherit the EOS rounding."""
    rho = np.asarray(rho, dtype=np.float32)
    return np.float32(B) * ((rho / np.float32(RHO0)) ** np.float32(GAMMA) - np.float32(1))


def run_passes(ptype, rho, vel, *, visco=0.1, vbf=1.0, ddt=0, ddt_value=0.1):
    """The solver's fluid and bound passes on POS; returns (ace, ar, viscdt) in POS order."""
    ptype = np.asarray(ptype, dtype=np.uint8)
    order = np.argsort(ptype != FIXED, kind="stable")      # boundary block first, as the solver keeps it
    n = len(POS)
    npb = int(np.count_nonzero(ptype == FIXED))
    pos = POS[order].copy()
    velf = np.asarray(vel, dtype=np.float32)[order].copy()
    rhof = np.asarray(rho, dtype=np.float32)[order].copy()
    press = tait32(rhof)
    grid = CellGrid(np.array([-0.1, -0.01, -0.1]), np.array([0.1, 0.01, 0.1]), 2 * H, False)
    cell = np.zeros((n, 3), dtype=np.int32)
    perm = np.zeros(n, dtype=np.int64)
    outcode = np.zeros(n, dtype=np.uint8)
    grid.divide(npb, n, pos, outcode, cell, perm)
    order = order[perm]
    pos, velf, rhof, press, cell = pos[perm], velf[perm], rhof[perm], press[perm], cell[perm]
    pt = ptype[order]
    cte = pack_constants(h=H, kernel=2, dim3=False, cs0=CS0, visco=visco, visco_bound_factor=vbf,
                         ddt_value=ddt_value, gz=GZ, b=B, rho0=RHO0, gamma=GAMMA, massfluid=MF, massbound=MB)
    fluid_pass, bound_pass = make_passes(False, 2, 1, ddt, False)
    ace = np.zeros((n, 3), dtype=np.float32)
    ar = np.zeros(n, dtype=np.float32)
    viscdt = np.zeros(n, dtype=np.float32)
    mass = np.where(pt == FLUID, MF, MB).astype(np.float32)
    fluid_pass(npb, n, pos, velf, rhof, press, pt, mass, cell, grid.beginb, grid.beginf, grid.ncx, grid.ncy,
               grid.ncz, cte, ace, ar, viscdt)
    bound_pass(npb, pos, velf, rhof, pt, mass, cell, grid.beginf, grid.ncx, grid.ncy, grid.ncz, cte, ar,
               viscdt)
    back = np.empty(n, dtype=np.int64)
    back[order] = np.arange(n)
    return ace[back].astype(float), ar[back].astype(float), viscdt[back].astype(float)


def pairs(i: int, ptype):
    """Neighbours of particle i that its passes visit: fluid sees all, boundary sees fluid only."""
    return [j for j in range(len(POS)) if j != i and (ptype[i] == FLUID or ptype[j] == FLUID)]


def close(got, want, terms) -> None:
    """got == want to rtol 2e-5 of the largest single pair contribution in ``terms``."""
    scale = max(np.max(np.abs(t)) for t in terms) if terms else 1.0
    np.testing.assert_allclose(got, want, rtol=0, atol=2e-5 * scale)


MIXED = [FLUID, FLUID, FIXED]
ALLFLUID = [FLUID, FLUID, FLUID]


@pytest.mark.parametrize("ptype", [MIXED, ALLFLUID])
def test_pressure_gradient(ptype):
    """a_a = -sum_b m_b (p_a + p_b)/(rho_a rho_b) grad_a W_ab (§2.3), fluids at rest: no other term."""
    rho = [1003.0, 998.0, 1005.0]
    vel = np.zeros((3, 3))
    ace, ar, _ = run_passes(ptype, rho, vel, visco=0.3)
    p = tait32(rho).astype(float)
    for i in range(3):
        if ptype[i] != FLUID:
            np.testing.assert_array_equal(ace[i], 0.0)       # DBC: no momentum equation
            continue
        terms = [-(MF if ptype[j] == FLUID else MB) * (p[i] + p[j]) / (rho[i] * rho[j])
                 * wendland_grad(POS[i], POS[j]) for j in pairs(i, ptype)]
        close(ace[i], np.sum(terms, axis=0), terms)
    np.testing.assert_array_equal(ar, 0.0)                  # no relative velocity, no DDT


@pytest.mark.parametrize("vbf", [1.0, 2.5])
def test_artificial_viscosity_and_viscous_dt(vbf):
    """Pi_ab = -alpha cs0 mu_ab / rho_bar, mu_ab = h v_ab.r_ab/(r^2 + eta^2), approaching pairs only
    (§2.4); alpha x ViscoBoundFactor for boundary neighbours; viscdt = max(0, v_ab.r_ab/(r^2+eta^2))
    over all pairs (§2.9).  rho = rho0 everywhere, so pressure is zero."""
    alpha = 0.2
    vel = np.array([[0.3, 0.0, 0.1], [-0.2, 0.0, 0.05], [0.0, 0.0, 0.0]])   # a-b approach, a-c recede
    ace, _, viscdt = run_passes(MIXED, [RHO0] * 3, vel, visco=alpha, vbf=vbf)
    for i in range(2):
        terms, vmax = [], 0.0
        for j in pairs(i, MIXED):
            rab, vab = POS[i] - POS[j], vel[i] - vel[j]
            dot = vab @ rab
            vmax = max(vmax, dot / (rab @ rab + ETA2))
            if dot < 0:
                a = alpha * (vbf if MIXED[j] == FIXED else 1.0)
                pi = -a * CS0 * (H * dot / (rab @ rab + ETA2)) / RHO0
                terms.append(-(MF if MIXED[j] == FLUID else MB) * pi * wendland_grad(POS[i], POS[j]))
        close(ace[i], np.sum(terms, axis=0) if terms else np.zeros(3), terms or [np.ones(1)])
        assert viscdt[i] == pytest.approx(vmax, rel=1e-5, abs=1e-9)
    # the boundary particle's viscdt from its fluid neighbours (bound pass)
    want = max(0.0, *[((vel[2] - vel[j]) @ (POS[2] - POS[j])) / ((POS[2] - POS[j]) @ (POS[2] - POS[j]) + ETA2)
                      for j in (0, 1)])
    assert viscdt[2] == pytest.approx(want, rel=1e-5, abs=1e-9)


def test_continuity_fluid_and_boundary():
    """drho_a/dt = rho_a sum_b (m_b/rho_b) v_ab . grad_a W_ab (§2.6 fluid, §2.8 boundary, fluid b only)."""
    rho = [1003.0, 998.0, 1005.0]
    vel = np.array([[0.3, 0.0, 0.1], [-0.2, 0.0, 0.05], [0.0, 0.0, 0.0]])
    _, ar, _ = run_passes(MIXED, rho, vel)
    for i in range(3):
        terms = [rho[i] * (MF if MIXED[j] == FLUID else MB) / rho[j] * ((vel[i] - vel[j])
                 @ wendland_grad(POS[i], POS[j])) for j in pairs(i, MIXED)]
        close(ar[i], sum(terms), [np.array(terms)])


def ddt_term(mode: int, i: int, j: int, rho, delta: float = 0.1) -> float:
    """One pair's density diffusion (§2.7): Molteni (1) or Fourtakas with hydrostatic rho^H (2, 3)."""
    rab = POS[i] - POS[j]
    dot = rab @ wendland_grad(POS[i], POS[j])
    pref = delta * 2 * H * CS0 * MF / rho[j] * dot / (rab @ rab + ETA2)
    if mode == 1:
        return pref * (rho[i] - rho[j])
    rho_h = RHO0 * ((1 + RHO0 * abs(GZ) / B * (POS[i, 2] - POS[j, 2])) ** (1 / GAMMA) - 1)
    return -pref * ((rho[j] - rho[i]) - rho_h)


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_density_diffusion_fluid_only(mode):
    """Three fluid particles at rest: drho/dt is the DDT sum alone, for every mode."""
    rho = [1003.0, 998.0, 1005.0]
    _, ar, _ = run_passes(ALLFLUID, rho, np.zeros((3, 3)), ddt=mode)
    for i in range(3):
        terms = [ddt_term(mode, i, j, rho) for j in pairs(i, ALLFLUID)]
        close(ar[i], sum(terms), [np.array(terms)])


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_density_diffusion_next_to_dbc_boundary(mode):
    """Fluid a and b both have the boundary c within 2h: DDT 1 and 2 cancel the whole term for
    them (§2.7 table, DBC), DDT 3 keeps the fluid pairs and ignores the boundary; the boundary
    particle itself never gets DDT (§2.8)."""
    rho = [1003.0, 998.0, 1005.0]
    vel = np.array([[0.3, 0.0, 0.1], [-0.2, 0.0, 0.05], [0.0, 0.0, 0.0]])
    _, ar, _ = run_passes(MIXED, rho, vel, ddt=mode)
    for i in range(3):
        cont = [rho[i] * (MF if MIXED[j] == FLUID else MB) / rho[j] * ((vel[i] - vel[j])
                @ wendland_grad(POS[i], POS[j])) for j in pairs(i, MIXED)]
        diff = [ddt_term(mode, i, j, rho) for j in pairs(i, MIXED) if MIXED[j] == FLUID] \
            if (MIXED[i] == FLUID and mode == 3) else []
        close(ar[i], sum(cont) + sum(diff), [np.array(cont + diff)])
