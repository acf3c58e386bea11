"""Piston pushing water (validation item 4): acoustic pressure jump, wave speed, kinematics, mass.

Case ``validation_cases/piston_Def.xml``: water 1 m x 0.5 m, a vertical plate starts impulsively
at t = 0 with v = 0.1 m/s, cs0 = 40 m/s.  A second run of the same case with the plate at rest
(same initial DBC settling transient) is subtracted, so what is left is the piston's wave.

Linear acoustics: behind the plane front that leaves the plate at cs0 the pressure rises by
rho0 cs0 v = 4000 Pa, until the relief from the free surface (p = 0) reaches the point, about
sqrt(x^2 + d^2)/cs0 after the start at distance x from the plate and depth d.  Checked on bands of
fluid particles at x = 0.06, 0.10, 0.14 m from the plate and depth 0.3-0.45 m, time-averaged over
t = 6-10 ms (after the front and its ringing, before the relief): within 15 % of rho0 cs0 v
(measured at dp 0.02: 0.90-0.93; DBC lets the fluid lag the plate slightly).  The half-height
arrival times at x = 0.06 and 0.20 m give the wave speed: within 10 % of cs0.

Kinematics: the fluid next to the plate (initially within 2.5 dp, depth 0.1-0.4 m) is displaced
by v t over 0.1 s, within 0.1 dp (DBC holds fluid at a pressure-dependent gap of ~dp from the
wall; measured 0.04 dp short at dp 0.02).  Mass: no particle leaves, fluid count constant.
"""
from __future__ import annotations

import numpy as np
import pytest

from validation_cases import runcase as rc

V = 0.1
CS0 = 40.0


def still(tree) -> None:
    tree.find(".//mvrect/vel").set("x", "0")


def piston_runs(tmp_path, dp: float):
    case = rc.build("piston", tmp_path / "moving", dp=dp)
    assert rc.solve(case, tmp_path / "moving" / "out", "-tmax:0.1", "-tout:0.0005") == 0
    case0 = rc.build("piston", tmp_path / "still", dp=dp, edit=still)
    assert rc.solve(case0, tmp_path / "still" / "out", "-tmax:0.011", "-tout:0.0005") == 0
    return case, rc.parts(tmp_path / "moving" / "out"), rc.parts(tmp_path / "still" / "out")


def check_piston(tmp_path, dp: float) -> None:
    case, moving, still_parts = piston_runs(tmp_path, dp)
    k = rc.constants(case)
    assert k.b * k.gamma / k.rhop0 == pytest.approx(CS0**2, rel=1e-6)
    p0 = moving[0]
    ids = np.sort(p0.idp[rc.fluid_mask(p0, case)])
    i0 = rc.by_idp(p0, ids)
    x0, z0 = p0.pos[i0, 0] - p0.pos[i0, 0].min() + dp, p0.pos[i0, 2]     # x from the plate face
    depth = z0.max() + 0.5 * dp - z0
    # Mass: every fluid particle stays.
    assert [p.np for p in moving] == [p0.np] * len(moving)
    assert not rc.excluded(tmp_path / "moving" / "out")

    def wave(a, b):
        ia, ib = rc.by_idp(a, ids), rc.by_idp(b, ids)
        return rc.tait(a.rhop[ia], k.rhop0, k.b, k.gamma) - rc.tait(b.rhop[ib], k.rhop0, k.b, k.gamma)

    n = min(len(moving), len(still_parts))
    t = np.array([p.time for p in moving[:n]])
    # PARTs are written at the first step past each 0.5 ms: the two runs pair up within one dt.
    assert np.allclose(t, [p.time for p in still_parts[:n]], rtol=0, atol=2.5e-4)
    dps = np.array([wave(a, b) for a, b in zip(moving[:n], still_parts[:n])])
    jump = k.rhop0 * CS0 * V
    deep = (depth >= 0.3) & (depth <= 0.45)
    window = (t >= 0.006) & (t <= 0.010)
    for x in (0.06, 0.10, 0.14):
        band = deep & (np.abs(x0 - x) < 1.5 * dp)
        level = dps[window][:, band].mean()
        print(f"x={x}: mean pressure rise {level:.0f} Pa = {level / jump:.3f} rho0 cs0 v")
        assert level == pytest.approx(jump, rel=0.15)
    arrival = []
    for x in (0.06, 0.20):
        series = dps[:, deep & (np.abs(x0 - x) < 1.5 * dp)].mean(axis=1)
        i = int(np.argmax(series >= 0.5 * jump))
        arrival.append(np.interp(0.5 * jump, series[i - 1:i + 1], t[i - 1:i + 1]))
    speed = 0.14 / (arrival[1] - arrival[0])
    print(f"wave speed {speed:.2f} m/s")
    assert speed == pytest.approx(CS0, rel=0.10)
    # Kinematics: the fluid at the plate moves with it.
    face = (x0 < 2.5 * dp) & (depth > 0.1) & (depth < 0.4)
    last = moving[-1]
    shift = (last.pos[rc.by_idp(last, ids), 0] - p0.pos[i0, 0])[face].mean()
    print(f"fluid at the plate moved {shift:.5f} m, plate {V * last.time:.5f} m")
    assert shift == pytest.approx(V * last.time, abs=0.1 * dp)


def test_piston_dp002(tmp_path):
    check_piston(tmp_path, 0.02)


@pytest.mark.slow
def test_piston_dp001(tmp_path):
    check_piston(tmp_path, 0.01)
