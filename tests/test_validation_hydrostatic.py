"""Hydrostatic tank (validation item 1): water at rest in a DBC tank must keep p = rho0 g (zs - z).

Case ``validation_cases/hydrostatic_Def.xml``: 0.4 m x 0.3 m of water, Symplectic, Wendland,
artificial viscosity 0.01, DDT 2. The DBC walls start at rho0 while the water starts hydrostatic,
so the column rings acoustically (period ~4H/c0 ~ 0.04 s, slowly damped); the check therefore
averages over many PARTs (TimeOut 0.01 s) of the second half of the run.

Bottom pressure: per PART a least-squares line p(z) through the Tait pressure
p = B((rho/rho0)^gamma - 1) of all fluid particles deeper than 2h below the surface (the free
surface's truncated kernel is left out), evaluated at the bottom row's mean z; expected
rho0 g (zs - z) with zs = mean top particle of each column + dp/2 (the water volume gencase drew).
Tolerance 2 % on the time-averaged bottom pressure and on the slope (against rho0 g), the brief's
(benchmarks/stress/run.py).  Measured (2026-12-22): bottom pressure ratio 1.0092 and slope 1.0096
rho0 g at dp 0.02 (1 s), 1.0098 and 1.0102 at dp 0.01 (2 s): about 1 % high, at half the band.
The bottom row itself (not the fit) is the known gap of test_solver_validation.
"""
from __future__ import annotations

import numpy as np
import pytest

from validation_cases import runcase as rc


def hydrostatic_run(tmp_path, dp: float, tmax: float):
    case = rc.build("hydrostatic", tmp_path, dp=dp)
    out = tmp_path / "out"
    assert rc.solve(case, out, f"-tmax:{tmax}", "-tout:0.01") == 0
    return case, out


def bottom_pressure(case, parts) -> tuple[float, float, float]:
    """(mean fitted bottom pressure, mean rho0 g (zs - zb), mean fitted slope) over ``parts``."""
    k = rc.constants(case)
    g = -k.gravity[2]
    fit, expected, slope = [], [], []
    for p in parts:
        f = rc.fluid_mask(p, case)
        x, z = p.pos[f, 0], p.pos[f, 2]
        pr = rc.tait(p.rhop[f], k.rhop0, k.b, k.gamma)
        col = np.round(x / k.dp).astype(np.int64)
        ucol, inv = np.unique(col, return_inverse=True)
        top = np.full(len(ucol), -np.inf)
        np.maximum.at(top, inv, z)
        zs = top.mean() + 0.5 * k.dp
        zb = z[z < z.min() + 0.5 * k.dp].mean()
        deep = z < zs - 2.0 * k.h
        c = np.polyfit(z[deep], pr[deep], 1)
        fit.append(np.polyval(c, zb))
        expected.append(k.rhop0 * g * (zs - zb))
        slope.append(-c[0])
    return float(np.mean(fit)), float(np.mean(expected)), float(np.mean(slope))


def check_tank(case, out, tmax: float) -> None:
    parts = rc.parts(out)
    n0 = parts[0].np
    # No particle lost over the whole run.
    assert [p.np for p in parts] == [n0] * len(parts)
    assert sum(len(p.idp) for p in rc.excluded(out)) == 0
    k = rc.constants(case)
    late = [p for p in parts if p.time >= 0.5 * tmax]
    assert len(late) >= 40
    p_fit, p_exp, slope = bottom_pressure(case, late)
    print(f"bottom pressure {p_fit:.1f} Pa vs rho0 g (zs - z) = {p_exp:.1f} Pa (ratio {p_fit / p_exp:.4f}); "
          f"slope {slope / (-k.rhop0 * k.gravity[2]):.4f} rho0 g")
    assert p_fit == pytest.approx(p_exp, rel=0.02)
    assert slope == pytest.approx(-k.rhop0 * k.gravity[2], rel=0.02)


def test_hydrostatic_bottom_pressure_dp002_1s(tmp_path):
    case, out = hydrostatic_run(tmp_path, 0.02, 1.0)
    check_tank(case, out, 1.0)


@pytest.mark.slow
def test_hydrostatic_bottom_pressure_dp001_2s(tmp_path):
    case, out = hydrostatic_run(tmp_path, 0.01, 2.0)
    check_tank(case, out, 2.0)
