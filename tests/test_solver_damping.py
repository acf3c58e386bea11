"""<special><damping>: the velocity reduction of each zone kind against the 5.4 formula
(JDsDamping.cpp: v_k *= max(0, 1 - dt f^2 redumax factor_k), f = min(1, d/L)), its Run.out lines,
and a dam break whose fluid loses its kinetic energy in the zone."""
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from lxml import etree

from conftest import fixture_case
from dsph.errors import DsphError
from solver.cli import main
from solver.damping import read_damping

DT = 0.01


def zones(xml: str):
    return read_damping(etree.fromstring(f"<special><damping>{xml}</damping></special>"), "Case.xml")


def expected(vel, fdis, redumax, factor):
    """The formula, in double, stored float32; fdis = nan: outside the zone."""
    out = np.array(vel, np.float64)
    for i, f in enumerate(fdis):
        if not np.isnan(f):
            out[i] *= np.maximum(0.0, 1.0 - DT * f * f * redumax * np.asarray(factor, float))
    return out.astype(np.float32)


def apply(zone, pos, ptype=None, check=False):
    pos = np.asarray(pos, float)
    n = len(pos)
    vel = np.tile(np.array([1.0, -2.0, 3.0], np.float32), (n, 1))
    ptype = np.full(n, 3, np.uint8) if ptype is None else np.asarray(ptype, np.uint8)
    rho = np.full(n, 1000.0, np.float32)
    zone.apply(DT, pos, vel, ptype, np.zeros(n, np.uint8), 0, n, check, rho)
    if zone.still is None:
        assert (rho == 1000.0).all()   # a velocity-only zone leaves the density alone
    return vel


def test_plane_zone():
    (z,) = zones('<dampingzone><limitmin x="1" y="0" z="0" /><limitmax x="1.5" y="0" z="0" />'
                 '<overlimit value="0.5" /><redumax value="40" /><factorxyz x="1" y="0.5" z="0" />'
                 '</dampingzone>')
    xs = [0.9, 1.0, 1.25, 1.5, 1.9, 2.1]
    vel = apply(z, [[x, 0, 0.3] for x in xs])
    fdis = [np.nan, np.nan, 0.5, 1.0, 1.0, np.nan]       # d <= 0 and d > L + overlimit: untouched
    np.testing.assert_array_equal(vel, expected(np.tile([1.0, -2.0, 3.0], (6, 1)), fdis, 40, (1, 0.5, 0)))
    assert z.lines == ["Damping zone_0 (type: Plane): ",
                       "  LimitPoints: (1,0,0)-(1.5,0,0) overlimit:0.500000",
                       "  LimitDist..: 0.5", "  ReduMax....: 40", "  Factorxyz..: (1,0.5,0)"]


def test_plane_zone_domain_and_only_fluid():
    (z,) = zones('<dampingzone><limitmin x="0" y="0" z="0" /><limitmax x="1" y="0" z="0" />'
                 '<overlimit value="1" /><domain zmin="-1" zmax="0"><point1 x="0" y="-1" />'
                 '<point2 x="2" y="1" /><point3 x="0" y="1" /><point4 x="2" y="-1" /></domain></dampingzone>')
    pos = [[0.5, 0, -0.5], [0.5, 0, 0.5], [0.5, 1.5, -0.5], [0.5, 0, -0.5]]
    vel = apply(z, pos, ptype=[3, 3, 3, 2], check=True)
    # inside the prism (points given out of order: 5.4 sorts them by angle), above zmax, beside it,
    # a floating particle (not damped with the particle code checked)
    fdis = [0.5, np.nan, np.nan, np.nan]
    np.testing.assert_array_equal(vel, expected(np.tile([1.0, -2.0, 3.0], (4, 1)), fdis, 10, (1, 1, 1)))


@pytest.mark.parametrize("dirs, fdis", [
    ("", [np.nan, 0.5, 0.5, 1.0, np.nan, 1.0]),
    ('<directions value="all,-right" />', [np.nan, 0.5, np.nan, np.nan, np.nan, 1.0]),
])
def test_box_zone(dirs, fdis):
    (z,) = zones(f'<dampingbox>{dirs}<limitmin><pointini x="0" y="-1" z="0" /><pointend x="1" y="1" z="1" />'
                 '</limitmin><limitmax><pointini x="-0.5" y="-1" z="0" /><pointend x="2" y="1" z="1" />'
                 '</limitmax><overlimit value="0.2" /><redumax value="20" /></dampingbox>')
    xs = [0.5, -0.25, 1.5, 2.1, 2.3, -0.6]
    vel = apply(z, [[x, 0, 0.5] for x in xs])
    np.testing.assert_array_equal(vel, expected(np.tile([1.0, -2.0, 3.0], (6, 1)), fdis, 20, (1, 1, 1)))


def test_cylinder_zone():
    (vert,) = zones('<dampingcylinder><point1 x="0" y="0" z="0" /><point2 x="0" y="0" z="1" />'
                    '<limitmin radius="1" /><limitmax radius="2" /><overlimit value="0.5" />'
                    '</dampingcylinder>')
    vel = apply(vert, [[1.5, 0, 0.5], [0, 2.2, 7], [2.6, 0, 0], [0.5, 0, 0]])
    np.testing.assert_array_equal(vel, expected(np.tile([1.0, -2.0, 3.0], (4, 1)), [0.5, 1.0, np.nan, np.nan],
                                                10, (1, 1, 1)))
    (horiz,) = zones('<dampingcylinder><point1 x="0" y="0" z="0" /><point2 x="1" y="0" z="0" />'
                     '<limitmin radius="1" /><limitmax radius="2" /><overlimit value="0" />'
                     '</dampingcylinder>')
    vel = apply(horiz, [[5.0, 0, 1.25]])
    np.testing.assert_allclose(vel, expected([[1.0, -2.0, 3.0]], [0.25], 10, (1, 1, 1)), rtol=1e-6)


@pytest.mark.parametrize("xml, msg", [
    ("<dampingring />", "damping/dampingring: not supported yet (supported: dampingzone, dampingbox"),
    ('<dampingzone><limitmin x="1" y="0" z="0" /><limitmax x="2" y="0" z="0" /></dampingzone>',
     "dampingzone/overlimit"),
    ('<dampingzone><limitmin x="1" y="0" z="0" /><limitmax x="2" y="0" z="0" /><overlimit value="1" />'
     '<colour value="1" /></dampingzone>', "unknown element <colour>"),
    ('<dampingcylinder><point1 x="0" y="0" z="0" /><point2 x="0" y="0" z="1" /><limitmin radius="3" />'
     '<limitmax radius="2" /><overlimit value="0" /></dampingcylinder>', "LimitMin radius is higher"),
])
def test_bad_zone_is_refused_with_its_line(xml, msg):
    with pytest.raises(DsphError) as e:
        zones(xml)
    assert msg in e.value.oneline() and e.value.line is not None


WATER = SimpleNamespace(gravity=(0.0, 0.0, -9.81), rhop0=1000.0, b=2.0e5, gamma=7.0)
STILL = ('<dampingzone><limitmin x="0" y="0" z="0.4" /><limitmax x="0" y="0" z="0" /><overlimit value="1" />'
         '<redumax value="30" /><stillwater z="1" /></dampingzone>')


def test_still_water_zone_relaxes_density_to_hydrostatic():
    """The absorbing layer (pydsph's <stillwater z>): velocity as any plane zone, and the density
    relaxed by the same factor to Tait's hydrostatic rho0 (1 + rho0 g (z_s - z)/B)^(1/gamma)."""
    (z,) = read_damping(etree.fromstring(f"<special><damping>{STILL}</damping></special>"), "Case.xml", WATER)
    zs = np.array([0.5, 0.3, 0.2, 0.0])
    n = len(zs)
    pos = np.stack([np.zeros(n), np.zeros(n), zs], axis=1)
    vel = np.tile(np.array([1.0, -2.0, 3.0], np.float32), (n, 1))
    rho = np.array([1010.0, 990.0, 1020.0, 1000.0], np.float32)
    z.apply(DT, pos, vel, np.full(n, 3, np.uint8), np.zeros(n, np.uint8), 0, n, False, rho)
    fdis = np.array([np.nan, 0.25, 0.5, 1.0])                  # d = 0.4 - z over L = 0.4
    # within float32 round-off: the ramp length is 5.4's float32 0.4
    np.testing.assert_allclose(vel, expected(np.tile([1.0, -2.0, 3.0], (n, 1)), fdis, 30, (1, 1, 1)),
                               rtol=1e-6)
    still = 1000.0 * (1 + 1000.0 * 9.81 * (1 - zs) / 2.0e5) ** (1 / 7)
    keep = np.maximum(0.0, 1 - DT * np.nan_to_num(fdis) ** 2 * 30)
    want = np.where(np.isnan(fdis), [1010.0, 990.0, 1020.0, 1000.0],
                    still + keep * (np.array([1010.0, 990.0, 1020.0, 1000.0]) - still))
    np.testing.assert_allclose(rho, want, rtol=1e-6)
    assert z.lines[-1] == "  StillWater.: z=1 (density relaxed to hydrostatic: absorbing layer, pydsph)"


@pytest.mark.parametrize("xml, constants, msg", [
    (STILL.replace('<stillwater z="1" />', "<stillwater />"), WATER, "attribute z is missing"),
    (STILL, SimpleNamespace(**{**vars(WATER), "gravity": (1.0, 0.0, -9.81)}),
     "the still-water level needs gravity along -z, not (1,0,-9.81)"),
    ('<dampingbox><limitmin><pointini x="0" y="0" z="0" /><pointend x="1" y="1" z="1" /></limitmin>'
     '<limitmax><pointini x="-1" y="-1" z="-1" /><pointend x="2" y="2" z="2" /></limitmax>'
     '<overlimit value="0" /><stillwater z="1" /></dampingbox>', WATER, "unknown element <stillwater>"),
])
def test_bad_still_water_is_refused_with_its_line(xml, constants, msg):
    with pytest.raises(DsphError) as e:
        read_damping(etree.fromstring(f"<special><damping>{xml}</damping></special>"), "Case.xml", constants)
    assert msg in e.value.oneline() and e.value.line is not None


def test_inactive_zone_is_skipped():
    assert zones('<dampingzone active="false" />') == []


ZONE = ('<damping><dampingzone><limitmin x="0.3" y="0" z="0" /><limitmax x="0.4" y="0" z="0" />'
        '<overlimit value="10" /><redumax value="2000" /></dampingzone></damping>')


def _kinetic(out, x0):
    """Kinetic energy per unit mass of the fluid beyond x0 in the last PART (and the PART)."""
    from dsph.files import read_part
    parts = sorted((out / "data").glob("Part_*.bi4"))
    p = read_part(parts[-1])
    sel = (p.idp >= 301) & (p.pos[:, 0] > x0)
    return 0.5 * float((p.vel[sel].astype(float) ** 2).sum()), int(sel.sum())


def test_damping_zone_absorbs_in_a_dam_break(tmp_path):
    """The collapsing column beyond the zone's ramp (x > 0.45) keeps little kinetic energy with a
    strong zone: each step multiplies its velocity by about 1 - dt*2000 = 0.4. Measured after 60
    steps: 0.67 against 13.2 J/kg without the zone (ratio 0.051); without damping the ratio is 1."""
    runs = {}
    for name, special in (("free", None), ("damped", ZONE)):
        case = fixture_case("dambreak_2d", tmp_path / name, special=special)
        out = tmp_path / name / "out"
        assert main([str(case), str(out), "-nsteps:60", "-tout:1", "-ompthreads:1"]) == 0
        runs[name] = out
    ke_free, n_free = _kinetic(runs["free"], 0.45)
    ke_damped, n_damped = _kinetic(runs["damped"], 0.45)
    assert n_free > 100 and n_damped > 100
    assert ke_damped < 0.1 * ke_free, (ke_damped, ke_free)
    text = (runs["damped"] / "Run.out").read_text()
    assert ("Damping configuration:\nDamping zone_0 (type: Plane): \n"
            "  LimitPoints: (0.3,0,0)-(0.4,0,0) overlimit:10.000000\n  LimitDist..: 0.1\n"
            "  ReduMax....: 2000\n  Factorxyz..: (1,1,1)\n \n") in text
    assert pd.read_csv(runs["damped"] / "Run.csv", sep=";")["Steps"].iloc[0] == 60
