"""Piston pushing water (validation item 4): acoustic pressure jump, wave speed, kinematics, mass.

Case ``validation_cases/piston_Def.xml``: water 1 m x 0.5 m, a vertical plate starts impulsively
at t = 0 with v = 0.1 m/s, cs0 = 40 m/s.  A second run of the same case with the plate at rest
(same initial DBC settling transient) is subtracted, so what is left is the piston's wave.

Pressure jump: behind the plane front that leaves the plate at cs0 the pressure rises by
rho0 cs0 v = 4000 Pa (linear acoustics), until the relief from the free surface (p = 0) reaches the
point, about sqrt(x^2 + d^2)/cs0 after the start at distance x from the plate and depth d.  For
the Tait fluid the simple wave's jump is rho0 cs0 v (1 + (gamma + 1)/4 v/cs0 + ...), 0.5 % above
the linear value, so the reference supports a band of 1 %.  Checked on bands of fluid particles
at x = 0.06, 0.10, 0.14 m from the plate and depth 0.3-0.45 m, time-averaged over t = 6-10 ms
(after the front and its ringing, before the relief).  KNOWN GAP (strict xfail): measured
0.900, 0.911, 0.913 rho0 cs0 v at dp 0.02 and 0.922, 0.926, 0.898 at dp 0.01 (2026-12-22), 7-10 %
low; DBC lets the fluid lag the plate (see the kinematics).  The band round those values is a
regression (test_regression_solver.py).

Wave speed: the half-height arrival times at x = 0.06 and 0.20 m, within 10 % of cs0: the PARTs are
0.5 ms apart and the arrival is interpolated between two of them, about 0.25 ms at each end over a
3.5 ms transit, 7 %.  Measured 38.2 m/s (dp 0.02) and 38.6 m/s (dp 0.01), 4 % low.

Kinematics: the fluid next to the plate (initially within 2.5 dp, depth 0.1-0.4 m) is displaced
by v t over 0.1 s, within 0.1 dp (DBC holds fluid at a pressure-dependent gap of ~dp from the
wall).  Measured 0.03 dp short at dp 0.02 and 0.014 dp at dp 0.01, a small gap of the same origin.
Mass: no particle leaves, fluid count constant.
"""
from __future__ import annotations

import numpy as np
import pytest

from validation_cases import runcase as rc

V = 0.1
CS0 = 40.0
#: Where the pressure jump is averaged: distance from the plate [m].
BANDS_X = (0.06, 0.10, 0.14)

def still(tree) -> None:
    tree.find(".//mvrect/vel").set("x", "0")


def piston_runs(tmp_path, dp: float):
    case = rc.build("piston", tmp_path / "moving", dp=dp)
    assert rc.solve(case, tmp_path / "moving" / "out", "-tmax:0.1", "-tout:0.0005") == 0
    case0 = rc.build("piston", tmp_path / "still", dp=dp, edit=still)
    assert rc.solve(case0, tmp_path / "still" / "out", "-tmax:0.011", "-tout:0.0005") == 0
    return case, rc.parts(tmp_path / "moving" / "out"), rc.parts(tmp_path / "still" / "out")


_RESULTS: dict = {}


def piston_result(tmp_path_factory, dp: float) -> dict:
    """The two piston runs at ``dp`` and what the tests check, measured once per session
    (test_regression_solver.py reads the same result)."""
    if dp in _RESULTS:
        return _RESULTS[dp]
    tmp_path = tmp_path_factory.mktemp(f"piston_dp{dp}")
    case, moving, still_parts = piston_runs(tmp_path, dp)
    k = rc.constants(case)
    p0 = moving[0]
    ids = np.sort(p0.idp[rc.fluid_mask(p0, case)])
    i0 = rc.by_idp(p0, ids)
    x0, z0 = p0.pos[i0, 0] - p0.pos[i0, 0].min() + dp, p0.pos[i0, 2]     # x from the plate face
    depth = z0.max() + 0.5 * dp - z0

    def wave(a, b):
        ia, ib = rc.by_idp(a, ids), rc.by_idp(b, ids)
        return rc.tait(a.rhop[ia], k.rhop0, k.b, k.gamma) - rc.tait(b.rhop[ib], k.rhop0, k.b, k.gamma)

    n = min(len(moving), len(still_parts))
    t = np.array([p.time for p in moving[:n]])
    dps = np.array([wave(a, b) for a, b in zip(moving[:n], still_parts[:n])])
    jump = k.rhop0 * CS0 * V
    deep = (depth >= 0.3) & (depth <= 0.45)
    window = (t >= 0.006) & (t <= 0.010)
    levels = {}
    for x in BANDS_X:
        levels[x] = float(dps[window][:, deep & (np.abs(x0 - x) < 1.5 * dp)].mean()) / jump
        print(f"dp {dp}, x={x}: mean pressure rise {levels[x] * jump:.0f} Pa = {levels[x]:.3f} rho0 cs0 v")
    arrival = []
    for x in (0.06, 0.20):
        series = dps[:, deep & (np.abs(x0 - x) < 1.5 * dp)].mean(axis=1)
        i = int(np.argmax(series >= 0.5 * jump))
        arrival.append(np.interp(0.5 * jump, series[i - 1:i + 1], t[i - 1:i + 1]))
    speed = 0.14 / (arrival[1] - arrival[0])
    face = (x0 < 2.5 * dp) & (depth > 0.1) & (depth < 0.4)
    last = moving[-1]
    shift = float((last.pos[rc.by_idp(last, ids), 0] - p0.pos[i0, 0])[face].mean())
    print(f"dp {dp}: wave speed {speed:.2f} m/s; fluid at the plate moved {shift:.5f} m, plate "
          f"{V * last.time:.5f} m")
    _RESULTS[dp] = {
        "cs0_squared": k.b * k.gamma / k.rhop0, "counts": [p.np for p in moving], "np0": p0.np,
        "excluded": rc.excluded(tmp_path / "moving" / "out"),
        "pairing": float(np.abs(t - [p.time for p in still_parts[:n]]).max()),
        "levels": levels, "speed": float(speed), "shift": shift, "plate": V * last.time}
    return _RESULTS[dp]


@pytest.fixture(scope="module", params=[0.02, pytest.param(0.01, marks=pytest.mark.slow)],
                ids=["dp002", "dp001"])
def piston(request, tmp_path_factory):
    return request.param, piston_result(tmp_path_factory, request.param)


def test_piston_case_mass_and_pairing(piston):
    _, r = piston
    assert r["cs0_squared"] == pytest.approx(CS0**2, rel=1e-6)
    # Mass: every fluid particle stays.
    assert r["counts"] == [r["np0"]] * len(r["counts"])
    assert not r["excluded"]
    # PARTs are written at the first step past each 0.5 ms: the two runs pair up within one dt.
    assert r["pairing"] <= 2.5e-4


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="known gap: measured 0.900-0.913 rho0 cs0 v at dp 0.02, "
                          "0.898-0.926 at dp 0.01 (2026-12-22); the Tait simple wave "
                          "supports 1.005 rho0 cs0 v, band 1 %")
def test_piston_pressure_jump_is_rho0_cs0_v(piston):
    _, r = piston
    for x, level in r["levels"].items():
        assert level == pytest.approx(1.0, rel=0.01), f"x={x}"


def test_piston_wave_speed_is_cs0(piston):
    _, r = piston
    assert r["speed"] == pytest.approx(CS0, rel=0.10)


def test_piston_fluid_moves_with_the_plate(piston):
    dp, r = piston
    assert r["shift"] == pytest.approx(r["plate"], abs=0.1 * dp)
