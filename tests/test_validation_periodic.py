"""Periodic flows (validation item 3): start-up Poiseuille and Taylor-Green decay.

Both cases use the solver's periodic boundaries (solver/periodic.py: periodic images in the
neighbour search, positions wrapped after each update).  The numbers quoted below were measured
with the solver at commit 46087b2, serial (-ompthreads:1); the runs are deterministic.

Poiseuille (``validation_cases/poiseuille_Def.xml``)
    Plates at z = 0 and L = 1e-3 m, periodic in x, laminar nu = 1e-6 m^2/s (ViscoTreatment 3,
    ViscoBoundFactor 1), body force F = 2e-4 m/s^2 given as gravity along x, cs0 = 0.05 m/s
    (Mach 5e-4).  Compared: the mean u_x of each fluid row against the Morris et al. (1997)
    series solution (refdata poiseuille_morris1997_startup_profiles.csv, y = z) interpolated to
    the row's mean z, at every reference time up to tmax.  Tolerance: 5 % of
    u_max = F L^2/(8 nu) at every row and time.

    The DBC plates are drawn the way a DualSPHysics tank is drawn: the innermost boundary layer
    lies on the wall (z = 0 and z = L) and the fluid fills the nodes between.  DBC boundary
    particles are fixed zero-velocity particles inside the fluid sums (Crespo et al. 2007, CMC 5),
    so no-slip holds where they are, not midway to the first fluid row.  A fit of
    the series solution with walls at -delta and L + delta gives delta = 0.15 dp at L/dp = 20 and
    0.2 dp at L/dp = 40: the effective wall lies a fraction of dp beyond the first boundary layer.
    The previous layout (first boundary layer dp/2 outside the walls, fluid rows at (i + 1/2) dp)
    therefore makes the channel about 1.3 dp wider (fit: delta = 0.65 dp): 0.14 u_max too fast at
    steady state, the first row 0.149 u_max instead of 0.071 at t = 0.1125 s.

    Error budget of the 5 %: the laminar (Lo & Shao) operator with eta^2 = 0.01 h^2 applied to a
    quadratic on the square lattice at h/dp = sqrt(2) gives 1.960 instead of 2 (eta^2: -1.5 %,
    lattice sum: -0.8 %), so the profile is 2 % of u too high at any dp (fixed h/dp); the wall
    offset above adds O(dp/L).  Measured max |u - u_ref| at L/dp = 20: 0.005, 0.007, 0.011,
    0.021 and 0.035 u_max at 0.0225, 0.045, 0.1125, 0.225 and 1 s; at L/dp = 40: 0.003, 0.004,
    0.008, 0.017 and 0.027 u_max.  Wrong physics fails at L/dp = 20 by 1 s: the old wall layout
    0.14, nu 10 % low 0.149, nu 10 % high 0.059 (the 2 % bias partly offsets it),
    ViscoBoundFactor 0 (free slip) 7.2 u_max.

Taylor-Green (``validation_cases/taylorgreen_Def.xml``, Re 100)
    u = -U cos(2 pi x) sin(2 pi z), w = U sin(2 pi x) cos(2 pi z),
    p = -rho U^2 (cos 4 pi x + cos 4 pi z)/4 written into Case.bi4 (density from the inverted Tait
    law), U = 1 m/s, nu = 0.01 m^2/s, cs0 = 10 m/s (Mach 0.1), Wendland with h = 2 sqrt(2) dp,
    density diffusion 0.1, shifting full with the default ShiftCoef -2.  Compared against
    taylor_green_decay_Re100.csv (exp(b t), exp(2 b t), b = -8 pi^2 nu) at every PART:

    * ``umax_over_U`` by the max |v| of the particles over its initial value, rel. 5 %;
    * the same by the amplitude of the least-squares fit of the analytic mode to the particle
      velocities (the max velocity of the fitted field), rel. 5 %;
    * ``KE_over_KE0`` by sum |v|^2 over its initial value (equal masses), rel. 10 %.

    Why this setup: the Lagrangian particle lattice is strained at rate 2 pi U/L at the hyperbolic
    stagnation points (min spacing 0.5 dp at t = 0.1 s, 0.3 dp at 0.2 s), then reorganises near
    t = 0.3 s.  With h = sqrt(2) dp (coefh 1) the reorganisation is a break-up (KE 35 % low at
    0.2 s, 60 % at 0.3 s, with or without shifting); with h = 2.12 dp (coefh 1.5) KE is still
    18-21 % low at 1 s.  The field is phase-shifted so that no lattice line lies on a separatrix
    (x or z = 1/4, 3/4): particles on a separatrix never leave it (u = 0 there), jam at the
    stagnation points, and shifting (proportional to grad C, zero by symmetry) cannot free them;
    that placement leaves KE 54 % (dp = 0.025) and 45 % (dp = 0.02) below the analytic value at
    1 s.

    Error budget: the laminar operator on the lattice damps the mode with nu_eff/nu = 0.957
    (dp = 0.025) and 0.977 (dp = 0.0125) at h = 2.83 dp (slower decay, at most +3.4 % in
    amplitude by 1 s); the reorganisation near t = 0.3 s removes 2-3 % of amplitude once, after
    which the decay rate matches exp(b t).  Measured max deviations to 1 s: amplitude 2.0 %
    (dp = 0.025) and 2.8 % (dp = 0.0125), max |v| 3.2 % and 4.1 % (particle-velocity noise enters
    max |v| directly), KE 3.7 % and 5.6 %.  The error does not shrink with dp: it is set by the
    lattice reorganisation, not by the resolution.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from conftest import REFDATA
from dsph.files import read_case_bi4, write_case_bi4
from validation_cases import runcase as rc

L, NU, F = 1e-3, 1e-6, 2e-4
UMAX = F * L**2 / (8 * NU)


def check_poiseuille(tmp_path, tmax: float, dp: float | None = None) -> None:
    """Row-mean u_x against the series profiles at every reference time <= tmax (5 % u_max)."""
    case = rc.build("poiseuille", tmp_path, dp=dp)
    out = tmp_path / "out"
    assert rc.solve(case, out, f"-tmax:{tmax}") == 0
    ref = pd.read_csv(REFDATA / "poiseuille_morris1997_startup_profiles.csv", comment="#")
    dp = rc.constants(case).dp
    parts = rc.parts(out)
    checked = 0
    for col in [c for c in ref.columns if c.startswith("u_t_")]:
        t_ref = float(col[4:-1])
        if t_ref > tmax:
            continue
        p = min(parts, key=lambda q: abs(q.time - t_ref))
        assert abs(p.time - t_ref) < 0.01 * t_ref
        f = rc.fluid_mask(p, case)
        row = np.rint(p.pos[f, 2] / dp).astype(np.int64)  # fluid rows lie on the nodes k*dp
        rows = np.unique(row)
        assert len(rows) == round(L / dp) - 1
        z = np.array([p.pos[f, 2][row == r].mean() for r in rows])
        u = np.array([p.vel[f, 0][row == r].mean() for r in rows])
        want = np.interp(z, ref["y_m"], ref[col])
        print(f"t={p.time:.4f}: max |u - u_ref| = {np.abs(u - want).max() / UMAX:.3f} u_max, "
              f"first row {u[0] / UMAX:.3f} (ref {want[0] / UMAX:.3f}), centre "
              f"{u[len(u) // 2] / UMAX:.3f} (ref {want[len(u) // 2] / UMAX:.3f}) u_max")
        np.testing.assert_allclose(u, want, rtol=0, atol=0.05 * UMAX)
        checked += 1
    assert checked >= 3


def taylor_green_phase(dp: float) -> float:
    """Offset x0 of the analytic field (evaluated at x + x0) that puts the separatrices x, z = 1/4,
    3/4 midway between lattice lines k*dp (needs an even number 1/dp of particles per side)."""
    n = round(1.0 / dp)
    assert n % 2 == 0 and math.isclose(n * dp, 1.0), f"1/dp = {1.0 / dp:g} must be an even integer"
    return 0.25 - (math.floor(0.25 / dp + 1e-9) + 0.5) * dp


def taylor_green_mode(x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit-amplitude Taylor-Green velocity (u, w) at (x, z), L = 1 m."""
    return (-np.cos(2 * np.pi * x) * np.sin(2 * np.pi * z),
            np.sin(2 * np.pi * x) * np.cos(2 * np.pi * z))


def taylor_green_case(tmp_path, dp: float | None = None):
    """The Taylor-Green Case.xml/Case.bi4: gencase lattice, then the analytic initial state."""
    case = rc.build("taylorgreen", tmp_path, dp=dp)
    bi4 = str(case) + ".bi4"
    p = read_case_bi4(bi4)
    k = rc.constants(case)
    x0 = taylor_green_phase(k.dp)
    x, z = p.pos[:, 0] + x0, p.pos[:, 2] + x0
    vel = np.zeros_like(p.vel)
    vel[:, 0], vel[:, 2] = taylor_green_mode(x, z)
    press = -k.rhop0 * (np.cos(4 * np.pi * x) + np.cos(4 * np.pi * z)) / 4.0
    rho = k.rhop0 * (press / k.b + 1.0) ** (1.0 / k.gamma)
    write_case_bi4(bi4, p.head, p.idp, p.pos, vel.astype(np.float32), rho.astype(np.float32))
    return case, x0


def check_taylor_green(tmp_path, tmax: float, dp: float | None = None) -> None:
    """max |v|, fitted mode amplitude and KE ratios against the analytic decay at every PART."""
    case, x0 = taylor_green_case(tmp_path, dp)
    out = tmp_path / "out"
    assert rc.solve(case, out, f"-tmax:{tmax}") == 0
    ref = pd.read_csv(REFDATA / "taylor_green_decay_Re100.csv", comment="#")
    parts = rc.parts(out)

    def amplitude(p) -> float:
        u, w = taylor_green_mode(p.pos[:, 0] + x0, p.pos[:, 2] + x0)
        return float(np.sum(p.vel[:, 0] * u + p.vel[:, 2] * w) / np.sum(u**2 + w**2))

    v0 = np.linalg.norm(parts[0].vel, axis=1)
    a0 = amplitude(parts[0])
    assert len(parts) >= 4
    for p in parts[1:]:
        assert len(p.idp) == len(v0), "particles were excluded"
        v = np.linalg.norm(p.vel, axis=1)
        umax = np.interp(p.time, ref["t_s"], ref["umax_over_U"])
        ke = np.interp(p.time, ref["t_s"], ref["KE_over_KE0"])
        vmax, amp, kin = v.max() / v0.max(), amplitude(p) / a0, np.sum(v**2) / np.sum(v0**2)
        print(f"t={p.time:.3f}: max|v| ratio {vmax:.4f}, amplitude ratio {amp:.4f} "
              f"(ref {umax:.4f}: {vmax / umax - 1:+.3f}, {amp / umax - 1:+.3f}), "
              f"KE ratio {kin:.4f} (ref {ke:.4f}: {kin / ke - 1:+.3f})")
        assert vmax == pytest.approx(umax, rel=0.05)
        assert amp == pytest.approx(umax, rel=0.05)
        assert kin == pytest.approx(ke, rel=0.10)


@pytest.mark.slow   # the laminar periodic pass compiles for about 40 s cold; the default suite checks
#                    periodic sums against the tiled set (test_solver_periodic) and the laminar terms
def test_poiseuille_startup_to_1s(tmp_path):
    """L/dp = 20 (about 3 s of solver time), all five reference profiles to 1 s: the late ones
    decide nu (measured max 0.035 u_max, at 1 s)."""
    check_poiseuille(tmp_path, 1.0)


@pytest.mark.slow   # shares the Poiseuille run's compiled pass
def test_taylor_green_decay_to_0p5s(tmp_path):
    """dp = 0.025 (40 x 40), to 0.5 s: through the lattice reorganisation near 0.3 s
    (measured max deviations: amplitude 2.0 %, max |v| 3.1 %, KE 3.6 %)."""
    check_taylor_green(tmp_path, 0.5)


@pytest.mark.slow
def test_poiseuille_startup_to_1s_dp2p5e_5(tmp_path):
    """L/dp = 40, all reference profiles to 1 s (measured max 0.027 u_max)."""
    check_poiseuille(tmp_path, 1.0, dp=2.5e-5)


@pytest.mark.slow
def test_taylor_green_decay_to_1s(tmp_path):
    """dp = 0.0125 (80 x 80), to 1 s (measured max deviations: amplitude 2.8 %, max |v| 4.1 %,
    KE 5.6 %)."""
    check_taylor_green(tmp_path, 1.0, dp=0.0125)
