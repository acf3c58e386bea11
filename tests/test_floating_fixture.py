"""Floating body against the real DualSPHysics run cylinder_fall_2d (free fall until ~0.14 s).

PARTs 1 and 2 (t = 0.05, 0.10 s) are before the water impact, so the body only feels gravity.
Our update is driven with the run's step count and its first step DtIni = h/cs0 (the later dts
vary by < 0.3 %, taken uniform); centre and velocity must match the real PartFloatInfo.ibi4,
and the body's particles the real Part files.
"""
import math

import numpy as np
import pytest

from dsph.casexml import read_casexml
from dsph.files import read_case_bi4, read_float_info, read_part
from solver.floating import FloatingSystem


@pytest.fixture(scope="module")
def case(fixtures_dir):
    return read_casexml(fixtures_dir / "gencase" / "cylinder_fall_2d" / "Case.xml")


@pytest.fixture(scope="module")
def real(fixtures_dir):
    return read_float_info(fixtures_dir / "solver" / "cylinder_fall_2d" / "data" / "PartFloatInfo.ibi4")


def test_head_matches_real_partfloatinfo(case, real):
    fs = FloatingSystem.from_case(case)
    head = fs.float_info_head(real.head.time_out, case.mkboundfirst)
    for name in ("mkbound", "beginp", "countp", "mass", "massp", "radius"):
        np.testing.assert_array_equal(getattr(head, name), getattr(real.head, name), err_msg=name)
    assert head.ft_count == real.head.ft_count == 1
    part0 = fs.float_info_part(0)
    for name in ("center", "fvel", "fomega", "facelin", "fluforcelin", "preacelin"):
        np.testing.assert_array_equal(getattr(part0, name), getattr(real.parts[0], name), err_msg=name)


@pytest.mark.parametrize("cpart", [1, 2])
def test_free_fall_matches_real_run(fixtures_dir, case, real, cpart):
    fs = FloatingSystem.from_case(case)
    c = case.constants
    dtini = c.h / math.sqrt(c.b * c.gamma / c.rhop0)        # first symplectic step: h / cs0
    rec = real.parts[cpart]
    n, tend = rec.step, rec.time
    dts = np.r_[dtini, np.full(n - 1, (tend - dtini) / (n - 1))]
    start = read_case_bi4(fixtures_dir / "gencase" / "cylinder_fall_2d" / "Case.bi4")
    fl = (start.idp >= 675) & (start.idp < 772)
    order = np.argsort(start.idp[fl])
    pos = start.pos[fl][order].astype(np.float64)
    vel = np.zeros((97, 3), dtype=np.float32)
    ace = np.zeros((97, 3), dtype=np.float32)               # no fluid contact before the impact
    ridp = np.arange(97)
    t = 0.0
    for k, dt in enumerate(dts):
        pos_n, vel_n = pos.copy(), vel.copy()
        fs.run(t, dt / 2, pos, vel, ace, ridp, predictor=True)
        pos[:], vel[:] = pos_n, vel_n
        fs.run(t, dt, pos, vel, ace, ridp, predictor=False, save_step=n if k == n - 1 else None)
        t += dt
    ours = fs.float_info_part(cpart)
    assert ours.step == rec.step and ours.time == pytest.approx(rec.time, abs=1e-12)
    np.testing.assert_allclose(ours.center, rec.center, atol=1e-8)           # observed < 2e-9 m
    np.testing.assert_allclose(ours.fvel, rec.fvel, atol=3e-7)               # a few float32 ulps
    np.testing.assert_array_equal(ours.preacelin, rec.preacelin)             # float32(g)
    np.testing.assert_array_equal(ours.fomega, rec.fomega)
    np.testing.assert_allclose(ours.facelin, rec.facelin, rtol=2e-4)         # float32 (V'-V)/dt
    # the body's particles in the real Part file (float32 positions, float32 velocities)
    part = read_part(fixtures_dir / "solver" / "cylinder_fall_2d" / "data" / f"Part_{cpart:04d}.bi4")
    sel = (part.idp >= 675) & (part.idp < 772)
    o = np.argsort(part.idp[sel])
    np.testing.assert_allclose(pos, part.pos[sel][o], atol=1e-7)
    np.testing.assert_allclose(vel, part.vel[sel][o], atol=3e-7)
