"""One interaction on hand-made 2- and 3-particle sets, term by term (solver-numerics.md §1-2),
through the passes' per-particle functions (tests/particle_sets.py).

Expected values are the spec formulas evaluated independently in float64 numpy here; the solver
computes in float32, hence rtol 1e-5, and 5e-5 where the Tait pressure enters (B((rho/rho0)^7-1)
near rho0 loses about two float32 digits to cancellation).
"""
import numpy as np
import pytest

from particle_sets import constants, in_input_order, interact, particle_state, tait_pressure
from dsph.eos import compute_pressure

H = 0.02 * np.sqrt(2.0)
RHO0, GAMMA, B, CS0 = 1000.0, 7.0, 1.0e5, np.sqrt(7.0 * 1.0e5 / 1000.0)
MF = 0.4
AWEN, BWEN = 0.557 / H**2, -2.7852 / H**4     # coded Wendland 2-D constants (spec §1.3)


def fac_wendland(r):
    q = r / H
    return BWEN * (1 - q / 2) ** 3


def setup(pos, vel, rho, ptype, *, visco_kind=1, visco=0.1, ddt=0, ddt_value=0.1, vbf=1.0, kernel=2,
          dim3=False, shift=0, shiftacc=None, tau=None, gradvel=None):
    """Particles sorted by the solver's own division, pressures from the EOS, one interaction."""
    pos = np.asarray(pos, float)
    st, npb, grid = particle_state(pos, vel, rho, ptype, MF, pos.min(0) - 0.1, pos.max(0) + 0.1, 2 * H,
                                   dim3=dim3, tau=tau)
    cte = constants(h=H, kernel=kernel, dim3=dim3, cs0=CS0, visco=visco, vbf=vbf, ddt_value=ddt_value, b=B,
                    rho0=RHO0, gamma=GAMMA, massfluid=MF, massbound=MF)
    tait_pressure(st, RHO0, B, GAMMA)
    interact(st, npb, grid, cte, dim3=dim3, kernel=kernel, visco_kind=visco_kind, ddt=ddt, shift=shift)
    if shiftacc is not None:
        shiftacc[:] = in_input_order(st, "shiftacc")
    if gradvel is not None:
        gradvel[:] = in_input_order(st, "gradvel")
    return in_input_order(st, "ace"), in_input_order(st, "ar"), in_input_order(st, "viscdt")


def press(rho):
    return B * ((np.asarray(rho, float) / RHO0) ** GAMMA - 1)


def test_eos_tait():
    rho = np.array([990.0, 1000.0, 1010.0], np.float32)
    out = np.zeros(3, np.float32)
    compute_pressure(rho, 3, np.float32(RHO0), np.float32(B), np.float32(GAMMA), out)
    np.testing.assert_allclose(out, press(rho), rtol=1e-5, atol=1e-3)


def test_pressure_continuity_viscosity_pair():
    """Two fluid particles approaching: momentum (p_a+p_b)/(rho_a rho_b), artificial viscosity,
    continuity rho_a sum V_b v_ab.gradW, viscous dt term (§2.3, 2.4, 2.6, 2.9)."""
    ra, rb = np.array([0.0, 0, 0]), np.array([0.021, 0, 0.009])
    va, vb = np.array([0.3, 0, -0.1]), np.array([-0.2, 0, 0.05])
    rho = [1003.0, 998.0]
    ace, ar, visc = setup([ra, rb], [va, vb], rho, [3, 3], visco=0.1)
    rab, vab = ra - rb, va - vb
    r = np.linalg.norm(rab)
    grad = fac_wendland(r) * rab
    pa, pb = press(rho)
    dot = vab @ rab
    eta2 = (0.1 * H) ** 2
    mu = H * dot / (r * r + eta2)
    pi = -0.1 * CS0 * mu / (0.5 * (rho[0] + rho[1]))
    assert dot < 0
    expect_a = -MF * ((pa + pb) / (rho[0] * rho[1]) + pi) * grad
    np.testing.assert_allclose(ace[0], expect_a, rtol=5e-5)
    np.testing.assert_allclose(ace[1], -MF * ((pa + pb) / (rho[0] * rho[1]) + pi) * (-grad), rtol=5e-5)
    np.testing.assert_allclose(ar[0], rho[0] * MF / rho[1] * (vab @ grad), rtol=1e-5)
    np.testing.assert_allclose(ar[1], rho[1] * MF / rho[0] * (vab @ grad), rtol=1e-5)
    assert visc.max() == 0.0        # approaching pair: signed max stays at its initial 0


def test_receding_pair_has_no_artificial_viscosity_and_sets_viscdt():
    ra, rb = np.array([0.0, 0, 0]), np.array([0.02, 0, 0.0])
    va, vb = np.array([-0.3, 0, 0]), np.array([0.3, 0, 0])
    rho = [1000.0, 1000.0]
    ace, ar, visc = setup([ra, rb], [va, vb], rho, [3, 3], visco=0.5)
    r = 0.02
    grad = fac_wendland(r) * (ra - rb)
    np.testing.assert_allclose(ace[0], 0.0, atol=1e-6)          # p = 0 at rho0 and no viscosity
    np.testing.assert_allclose(ar[0], MF * ((va - vb) @ grad), rtol=1e-5)
    np.testing.assert_allclose(visc[0], 0.6 * 0.02 / (r * r + (0.1 * H) ** 2), rtol=1e-5)


def test_laminar_viscosity():
    ra, rb = np.array([0.0, 0, 0]), np.array([0.015, 0, 0.01])
    va, vb = np.array([0.2, 0, 0.1]), np.array([0.0, 0, 0.0])
    rho = [1000.0, 1000.0]
    nu = 1e-3
    ace, _, _ = setup([ra, rb], [va, vb], rho, [3, 3], visco_kind=3, visco=nu)
    rab = ra - rb
    r2 = rab @ rab
    grad = fac_wendland(np.sqrt(r2)) * rab
    expect = MF * 4 * nu * (rab @ grad) / ((rho[0] + rho[1]) * (r2 + (0.1 * H) ** 2)) * (va - vb)
    np.testing.assert_allclose(ace[0], expect, rtol=1e-5)


@pytest.mark.parametrize("ddt", [1, 2])
def test_density_diffusion_fluid_pair(ddt):
    """Molteni (1) and Fourtakas (2) density diffusion of a pair at rest: rtol 1e-5, the float32 band of
    this file.  The pair has no velocity, so ``ar0`` is 0 and the difference cancels nothing; the
    float32 hydrostatic part rho^H of DDT 2 (-0.28 kg/m^3, about 5 % of the density difference) is
    the least exact term.  Measured (2026-12-22): 5e-7 (DDT 1) and 1.0e-6 (DDT 2) relative."""
    ra, rb = np.array([0.0, 0, 0]), np.array([0.01, 0, 0.02])
    rho = [1004.0, 999.0]
    _, ar0, _ = setup([ra, rb], [[0, 0, 0]] * 2, rho, [3, 3], ddt=0)
    _, ar1, _ = setup([ra, rb], [[0, 0, 0]] * 2, rho, [3, 3], ddt=ddt, ddt_value=0.1)
    rab = ra - rb
    r2 = rab @ rab
    grad = fac_wendland(np.sqrt(r2)) * rab
    k = 0.1 * 2 * H * CS0
    if ddt == 1:
        expect = k * (rho[0] / rho[1] - 1) * MF * (rab @ grad) / (r2 + (0.1 * H) ** 2)
    else:
        rhoh = RHO0 * ((1 + RHO0 * 9.81 / B * (ra[2] - rb[2])) ** (1 / GAMMA) - 1)
        expect = -k * ((rho[1] - rho[0]) - rhoh) * MF / rho[1] * (rab @ grad) / (r2 + (0.1 * H) ** 2)
    assert ar0[0] == 0.0
    np.testing.assert_allclose(ar1[0] - ar0[0], expect, rtol=1e-5)


@pytest.mark.parametrize("ddt, cancelled", [(1, True), (2, True), (3, False)])
def test_density_diffusion_cancelled_near_dbc_boundary(ddt, cancelled):
    """DDT 1 and 2 switch off for a fluid particle with a DBC boundary neighbour; DDT 3 keeps the
    fluid contributions and ignores the boundary (§2.7 table)."""
    pos = [[0.0, 0, 0.02], [0.01, 0, 0.04], [0.0, 0, 0.0]]
    rho = [1004.0, 999.0, 1000.0]
    _, ar0, _ = setup(pos, [[0, 0, 0]] * 3, rho, [3, 3, 0], ddt=0)
    _, ar1, _ = setup(pos, [[0, 0, 0]] * 3, rho, [3, 3, 0], ddt=ddt)
    _, arf, _ = setup(pos[:2], [[0, 0, 0]] * 2, rho[:2], [3, 3], ddt=ddt)
    _, arf0, _ = setup(pos[:2], [[0, 0, 0]] * 2, rho[:2], [3, 3], ddt=0)
    d_fluid_only = arf[0] - arf0[0]
    assert abs(d_fluid_only) > 1e-3
    if cancelled:
        assert ar1[0] == ar0[0]
    else:
        np.testing.assert_allclose(ar1[0] - ar0[0], d_fluid_only, rtol=1e-4)


def test_boundary_particle_gets_density_only():
    """DBC: a boundary particle gets rho_dot from fluid neighbours, never an acceleration (§2.8)."""
    pos = [[0.0, 0, 0.0], [0.012, 0, 0.015]]
    vel = [[0, 0, 0], [0.1, 0, -0.4]]
    rho = [1000.0, 1002.0]
    ace, ar, _ = setup(pos, vel, rho, [0, 3])
    rab = np.subtract(pos[0], pos[1])
    grad = fac_wendland(np.linalg.norm(rab)) * rab
    np.testing.assert_allclose(ar[0], rho[0] * MF / rho[1] * ((np.zeros(3) - vel[1]) @ grad), rtol=1e-5)
    assert np.all(ace[0] == 0)


def test_cubic_kernel_tensile_term():
    """Cubic spline: F and the tensile correction T_ab = (W/W(2/3))^4 (R_a+R_b) (§1.3)."""
    ra, rb = np.array([0.0, 0, 0]), np.array([0.012, 0, 0.0])      # r < h branch
    rho = [1002.0, 999.0]
    ace, _, _ = setup([ra, rb], [[0, 0, 0]] * 2, rho, [3, 3], kernel=1)
    a2 = 10 / (7 * np.pi * H**2)
    aa = a2 / H
    r = 0.012
    q = r / H
    f = aa * (-3 * q + 2.25 * q * q) / r
    w = a2 * (1 - 1.5 * q * q + 0.75 * q**3)
    wdp = a2 * (1 - 1.5 * (2 / 3) ** 2 + 0.75 * (2 / 3) ** 3)
    pa, pb = press(rho)
    ten = (w / wdp) ** 4 * (0.01 * pa / rho[0] ** 2 - 0.2 * pb / rho[1] ** 2)
    expect = -MF * ((pa + pb) / (rho[0] * rho[1]) + ten) * f * (ra - rb)
    np.testing.assert_allclose(ace[0], expect, rtol=5e-5)


def test_3d_pair_pressure_viscosity_continuity():
    """3-D: Wendland 0.41778/h^3, -2.08891/h^5 (§1.3) and every y term present."""
    ra, rb = np.array([0.0, 0.0, 0.0]), np.array([0.012, -0.009, 0.015])
    va, vb = np.array([0.1, 0.2, -0.1]), np.array([-0.1, 0.0, 0.05])
    rho = [1002.0, 999.5]
    ace, ar, _ = setup([ra, rb], [va, vb], rho, [3, 3], visco=0.1, dim3=True)
    rab, vab = ra - rb, va - vb
    r = np.linalg.norm(rab)
    grad = -2.08891 / H**5 * (1 - r / H / 2) ** 3 * rab
    pa, pb = press(rho)
    dot = vab @ rab
    pi = -0.1 * CS0 * (H * dot / (r * r + (0.1 * H) ** 2)) / (0.5 * (rho[0] + rho[1])) if dot < 0 else 0.0
    np.testing.assert_allclose(ace[0], -MF * ((pa + pb) / (rho[0] * rho[1]) + pi) * grad, rtol=5e-5)
    np.testing.assert_allclose(ar[0], rho[0] * MF / rho[1] * (vab @ grad), rtol=1e-5)


@pytest.mark.parametrize("mode", [1, 3])
def test_shifting_sums_and_displacement(mode):
    """gradC = sum V_b gradW, div r = -sum V_b r.gradW; a boundary neighbour switches mode 1 off
    (nobound) but not mode 3 (full); delta r = ShiftCoef h |v| dt gradC clipped to 0.1 dp (§8)."""
    from solver.shifting import compute_shift
    pos = [[0.0, 0, 0.02], [0.013, 0, 0.031], [0.0, 0, 0.0]]
    vel = [[1.0, 0, 0.5], [0, 0, 0], [0, 0, 0]]
    rho = [1001.0, 999.0, 1000.0]
    acc = np.zeros((3, 4), np.float32)
    setup(pos, vel, rho, [3, 3, 0], shift=mode, shiftacc=acc)
    if mode == 1:
        assert not np.isfinite(acc[0, 0])
        return
    ra = np.array(pos[0])
    grad = np.zeros(3)
    div = 0.0
    for k in (1, 2):
        rab = ra - np.array(pos[k])
        gw = fac_wendland(np.linalg.norm(rab)) * rab
        grad += MF / rho[k] * gw
        div -= MF / rho[k] * (rab @ gw)
    np.testing.assert_allclose(acc[0, :3], grad, rtol=1e-5)
    np.testing.assert_allclose(acc[0, 3], div, rtol=1e-5)
    out = np.zeros((3, 3), np.float32)
    dt, dp = 1e-3, 0.02
    compute_shift(0, 1, acc, np.array(vel, np.float32), dt, -2.0 * H, 0.0, 2.0, 0.1 * dp, out)
    expect = np.clip(-2.0 * H * np.linalg.norm(vel[0]) * dt * grad, -0.1 * dp, 0.1 * dp)
    np.testing.assert_allclose(out[0], expect, rtol=1e-5)


def test_laminar_sps_stress_and_velocity_gradient():
    """Laminar+SPS: a_a += m_b (tau_a + tau_b).gradW (tau_b = 0 for a boundary neighbour), velocity
    gradient G = -sum V_b v_ab (x) gradW, then tau from the Smagorinsky/Blin formulas (§2.5)."""
    from solver.interaction import compute_sps_tau
    ra, rb = np.array([0.0, 0, 0]), np.array([0.015, 0, 0.01])
    va, vb = np.array([0.2, 0, 0.1]), np.array([-0.1, 0, 0.3])
    rho = [1000.0, 1001.0]
    nu = 1e-6
    tau = np.array([[1e-3, 2e-4, -3e-4, 0.0, 0.0, -5e-4], [4e-4, -1e-4, 2e-4, 0.0, 0.0, 3e-4]])
    gv = np.zeros((2, 6), np.float32)
    ace, _, _ = setup([ra, rb], [va, vb], rho, [3, 3], visco_kind=2, visco=nu, tau=tau, gradvel=gv)
    lam, _, _ = setup([ra, rb], [va, vb], rho, [3, 3], visco_kind=3, visco=nu)
    rab = ra - rb
    grad = fac_wendland(np.linalg.norm(rab)) * rab
    t = tau[0] + tau[1]
    tm = np.array([[t[0], t[1], t[2]], [t[1], t[3], t[4]], [t[2], t[4], t[5]]])
    expect = MF * tm @ grad
    np.testing.assert_allclose(ace[0, [0, 2]] - lam[0, [0, 2]], expect[[0, 2]], rtol=1e-4)
    g = -MF / rho[1] * np.outer(va - vb, grad)
    np.testing.assert_allclose(gv[0], [g[0, 0], g[0, 1] + g[1, 0], g[0, 2] + g[2, 0], g[1, 1],
                                       g[1, 2] + g[2, 1], g[2, 2]], rtol=1e-5, atol=1e-12)
    out = np.zeros((2, 6), np.float32)
    smag, blin = 2 / 3 * (0.12 * 0.01) ** 2, 2 / 3 * 0.0066 * 0.01 ** 2
    compute_sps_tau(0, 2, gv, np.array(rho, np.float32), np.array([3, 3], np.uint8), np.float32(smag),
                    np.float32(blin), out)
    s = gv[0].astype(float)
    pis = 2 * (s[0] ** 2 + s[3] ** 2 + s[5] ** 2) + s[1] ** 2 + s[2] ** 2 + s[4] ** 2
    nut = smag * np.sqrt(pis)
    k = nut * (s[0] + s[3] + s[5])
    bl = blin * pis
    np.testing.assert_allclose(out[0], np.array([2 * nut * s[0] - k - bl, nut * s[1], nut * s[2],
                                                 2 * nut * s[3] - k - bl, nut * s[4],
                                                 2 * nut * s[5] - k - bl]) / rho[0], rtol=1e-4, atol=1e-12)
