"""Periodic flows (validation item 3): start-up Poiseuille and Taylor-Green decay.

* Poiseuille (``validation_cases/poiseuille_Def.xml``): plates at z = 0 and L = 1e-3 m, periodic in
  x, laminar nu = 1e-6, body force F = 2e-4 m/s^2 as gravity.  Row-mean u_x of the fluid against
  Morris et al. (1997) series profiles (refdata poiseuille_morris1997_startup_profiles.csv, y = z)
  interpolated to each row's mean z; tolerance 5 % of u_max = F L^2/(8 nu) at every row.
* Taylor-Green (``validation_cases/taylorgreen_Def.xml``, Re 100): u = -U cos(2 pi x) sin(2 pi z),
  w = U sin(2 pi x) cos(2 pi z), p = -rho U^2 (cos 4 pi x + cos 4 pi z)/4 written into Case.bi4
  (density from the inverted Tait law); max |v| and kinetic energy ratios against
  taylor_green_decay_Re100.csv, tolerance 5 % and 10 %.

The solver refuses periodic cases for now (solver/runner.py ``_check_supported``: "periodic
boundaries are not supported by pydsph yet"), so both are strict xfails until it does.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from conftest import REFDATA
from dsph.files import read_case_bi4, write_case_bi4
from validation_cases import runcase as rc

NOT_YET = "solver/runner.py _check_supported refuses periodic boundaries (XPeriodicInc*/ZPeriodicInc*)"
L, NU, F = 1e-3, 1e-6, 2e-4
UMAX = F * L**2 / (8 * NU)


def check_poiseuille(tmp_path, tmax: float) -> None:
    case = rc.build("poiseuille", tmp_path)
    out = tmp_path / "out"
    assert rc.solve(case, out, f"-tmax:{tmax}") == 0, NOT_YET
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
        row = np.floor(p.pos[f, 2] / dp).astype(np.int64)
        rows = np.unique(row)
        z = np.array([p.pos[f, 2][row == r].mean() for r in rows])
        u = np.array([p.vel[f, 0][row == r].mean() for r in rows])
        want = np.interp(z, ref["y_m"], ref[col])
        print(f"t={p.time:.4f}: max |u - u_ref| = {np.abs(u - want).max() / UMAX:.3f} u_max")
        np.testing.assert_allclose(u, want, rtol=0, atol=0.05 * UMAX)
        checked += 1
    assert checked >= 3


def taylor_green_case(tmp_path):
    """The Taylor-Green Case.xml/Case.bi4: gencase lattice, then the analytic initial state."""
    case = rc.build("taylorgreen", tmp_path)
    bi4 = str(case) + ".bi4"
    p = read_case_bi4(bi4)
    k = rc.constants(case)
    x, z = p.pos[:, 0], p.pos[:, 2]
    vel = np.zeros_like(p.vel)
    vel[:, 0] = -np.cos(2 * np.pi * x) * np.sin(2 * np.pi * z)
    vel[:, 2] = np.sin(2 * np.pi * x) * np.cos(2 * np.pi * z)
    press = -k.rhop0 * (np.cos(4 * np.pi * x) + np.cos(4 * np.pi * z)) / 4.0
    rho = k.rhop0 * (press / k.b + 1.0) ** (1.0 / k.gamma)
    write_case_bi4(bi4, p.head, p.idp, p.pos, vel.astype(np.float32), rho.astype(np.float32))
    return case


def check_taylor_green(tmp_path, tmax: float) -> None:
    case = taylor_green_case(tmp_path)
    out = tmp_path / "out"
    assert rc.solve(case, out, f"-tmax:{tmax}") == 0, NOT_YET
    ref = pd.read_csv(REFDATA / "taylor_green_decay_Re100.csv", comment="#")
    parts = rc.parts(out)
    v0 = np.linalg.norm(parts[0].vel, axis=1)
    for p in parts[1:]:
        v = np.linalg.norm(p.vel, axis=1)
        umax = np.interp(p.time, ref["t_s"], ref["umax_over_U"])
        ke = np.interp(p.time, ref["t_s"], ref["KE_over_KE0"])
        print(f"t={p.time:.3f}: umax ratio {v.max() / v0.max():.4f} (ref {umax:.4f}), "
              f"KE ratio {np.sum(v**2) / np.sum(v0**2):.4f} (ref {ke:.4f})")
        assert v.max() / v0.max() == pytest.approx(umax, rel=0.05)
        assert np.sum(v**2) / np.sum(v0**2) == pytest.approx(ke, rel=0.10)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=NOT_YET)
def test_poiseuille_startup_to_0p1125s(tmp_path):
    check_poiseuille(tmp_path, 0.1125)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=NOT_YET)
def test_taylor_green_decay_to_0p3s(tmp_path):
    check_taylor_green(tmp_path, 0.3)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, raises=AssertionError, reason=NOT_YET)
def test_poiseuille_startup_to_1s(tmp_path):
    check_poiseuille(tmp_path, 1.0)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, raises=AssertionError, reason=NOT_YET)
def test_taylor_green_decay_to_1s(tmp_path):
    check_taylor_green(tmp_path, 1.0)
