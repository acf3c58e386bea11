"""Floating rigid bodies (solver/floating.py): free fall, spin, torque, DOF, imposed velocity, FtPause.

Spec solver-numerics.md §4.  Each test drives the documented calls with a tiny loop of its own
(no fluid: the interaction accelerations are zero or prescribed).
"""
import math

import numpy as np
import pytest
from lxml import etree

from dsph.errors import DsphError
from solver.floating import FloatingBody, FloatingSystem, TimeTable

G = np.array([0.0, 0.0, -9.81])


def disc(radius=0.05, dp=0.01, center=(0.5, 0.0, 0.45)):
    """2-D disc of particles on the dp lattice (as GenCase draws the cylinder_fall_2d body)."""
    g = np.arange(-radius, radius + dp / 2, dp)
    x, z = np.meshgrid(g, g, indexing="ij")
    keep = x ** 2 + z ** 2 <= radius ** 2 + 1e-12
    return np.column_stack([x[keep], np.zeros(keep.sum()), z[keep]]) + np.asarray(center)


def make_body(pos, mass, **kw) -> FloatingBody:
    c = pos.mean(axis=0)
    d = pos - c
    m = mass / len(pos)
    inertia = m * (np.sum(d * d) * np.eye(3) - d.T @ d)       # point masses about the centre
    return FloatingBody(mkbound=50, mk=60, begin=100, count=len(pos), mass=mass, massp=m,
                        center=c, inertia=inertia, **kw)


def symplectic(fs, pos, vel, ace_fn, dt, nsteps, t0=0.0):
    """Predictor (dt/2 from state n) then corrector (dt from state n), as the solver calls them."""
    ridp = np.arange(len(pos))
    t = t0
    for _ in range(nsteps):
        pos_n, vel_n = pos.copy(), vel.copy()
        fs.run(t, dt / 2, pos, vel, ace_fn(pos), ridp, predictor=True)
        ace = ace_fn(pos)                        # corrector interaction at the predicted state
        pos[:], vel[:] = pos_n, vel_n            # ComputeSymplecticCorr resets floatings to state n
        fs.run(t, dt, pos, vel, ace, ridp, predictor=False)
        t += dt
    return t


def verlet(fs, pos, vel, ace_fn, dt, nsteps):
    ridp = np.arange(len(pos))
    t = 0.0
    for _ in range(nsteps):
        fs.run(t, dt, pos, vel, ace_fn(pos), ridp, predictor=False)
        t += dt
    return t


no_fluid = lambda pos: np.zeros((len(pos), 3), dtype=np.float32)


@pytest.mark.parametrize("scheme", [symplectic, verlet])
def test_free_fall_discrete_and_analytic(scheme):
    p0 = disc()
    fs = FloatingSystem([make_body(p0, 4.85)], G, data2d=True)
    pos, vel = p0.copy(), np.zeros((len(p0), 3), dtype=np.float32)
    dt, n = 4e-5, 7500                                           # 0.3 s
    t = scheme(fs, pos, vel, no_fluid, dt, n)
    # the spec's discrete update: c += dt V (old V), V += dt g
    c, v = p0.mean(axis=0), np.zeros(3)
    for _ in range(n):
        c = c + dt * v
        v = v + dt * G
    np.testing.assert_array_equal(fs.center[0], c)
    np.testing.assert_array_equal(fs.fvel[0], np.float32(v))
    # analytic free fall within 1e-4 m (the old-velocity lag is g t dt / 2 = 5.9e-5 m)
    exact = p0.mean(axis=0) + 0.5 * G * t * t
    assert abs(fs.center[0, 2] - exact[2]) < 1e-4
    assert abs(fs.center[0, 2] - exact[2]) == pytest.approx(9.81 * t * dt / 2, rel=0.01)
    assert fs.fvel[0, 2] == pytest.approx(-9.81 * t, rel=1e-5)
    # the particles move with the body, all with the body's velocity
    np.testing.assert_allclose(pos - p0, np.broadcast_to(fs.center[0] - p0.mean(axis=0), pos.shape),
                               atol=1e-9)
    np.testing.assert_array_equal(vel, np.broadcast_to(fs.fvel[0], vel.shape))
    # the output record: acceleration before constraints is g, no fluid force
    fs.run(t, dt, pos, vel, no_fluid(pos), np.arange(len(pos)), predictor=False, save_step=n + 1)
    rec = fs.float_info_part(3)
    np.testing.assert_array_equal(rec.preacelin[0], np.float32(G))
    np.testing.assert_array_equal(rec.fluforcelin[0], [0, 0, 0])
    assert rec.step == n + 1 and rec.time == pytest.approx(t + dt)
    assert rec.facelin[0, 2] == pytest.approx(-9.81, rel=1e-3)


def test_spinning_body_keeps_its_angular_momentum():
    p0 = disc(radius=0.1)
    omega = 3.0
    fs = FloatingSystem([make_body(p0, 10.0, angularvelini=np.array([0.0, omega, 0.0]))],
                        np.zeros(3), data2d=True)
    pos = p0.copy()
    c0 = p0.mean(axis=0)
    w = np.array([0.0, omega, 0.0])
    vel = np.cross(w, pos - c0).astype(np.float32)
    m = 10.0 / len(p0)
    L0 = m * np.sum(np.cross(pos - c0, vel.astype(np.float64)), axis=0)
    symplectic(fs, pos, vel, no_fluid, 3e-4, 1000)             # 0.3 s, ~0.9 rad
    L = m * np.sum(np.cross(pos - fs.center[0], vel.astype(np.float64)), axis=0)
    np.testing.assert_array_equal(fs.fomega[0], np.float32(w))  # no torque: omega unchanged
    # L of the particles (about the moving centre) conserved to the linearised-rotation drift
    np.testing.assert_allclose(L, L0, rtol=1e-3, atol=1e-12)
    assert fs.angles[0, 1] == pytest.approx(omega * 0.3, rel=1e-9)
    # the body turned: a rim particle is now at angle -omega t about y (x towards -z)
    i = np.argmax(p0[:, 0])
    d = pos[i] - fs.center[0]
    assert math.atan2(-d[2], d[0]) == pytest.approx(omega * 0.3, abs=2e-3)


def test_torque_gives_angular_impulse():
    # tangential accelerations a_p = beta x (r_p - c) give tau = m_p beta sum r^2 = I beta
    p0 = disc(radius=0.1)
    body = make_body(p0, 5.0)
    fs = FloatingSystem([body], np.zeros(3), data2d=True)
    beta = np.array([0.0, 2.0, 0.0])
    pos, vel = p0.copy(), np.zeros((len(p0), 3), dtype=np.float32)
    ace_fn = lambda p: np.cross(beta, p - fs.center[0]).astype(np.float32)
    t = symplectic(fs, pos, vel, ace_fn, 1e-4, 1000)
    # d(I omega)/dt = tau : omega = beta t (I = sum m r^2 is also the body inertia here)
    assert fs.fomega[0, 1] == pytest.approx(2.0 * t, rel=1e-4)
    np.testing.assert_allclose(fs.fvel[0], 0, atol=1e-6)      # pure torque: no net force


def test_dof_constraints_hold():
    p0 = disc()
    body = make_body(p0, 4.85, translation_dof=np.array([0, 1, 1]), rotation_dof=np.array([1, 0, 1]))
    fs = FloatingSystem([body], G, data2d=True)
    pos, vel = p0.copy(), np.zeros((len(p0), 3), dtype=np.float32)
    # a push in +x applied off-centre (a torque about y too)
    ace_fn = lambda p: np.where((p[:, 2] > fs.center[0, 2])[:, None], [5.0, 0, 0], 0).astype(np.float32)
    symplectic(fs, pos, vel, ace_fn, 1e-4, 500)
    assert fs.fvel[0, 0] == 0 and fs.fomega[0, 1] == 0
    assert fs.center[0, 0] == p0.mean(axis=0)[0]
    np.testing.assert_allclose(pos[:, 0], p0[:, 0], atol=0)
    assert fs.fvel[0, 2] == pytest.approx(-9.81 * 0.05, rel=1e-4)   # z still free
    fs.run(0.05, 1e-4, pos, vel, ace_fn(pos), np.arange(len(pos)), predictor=False, save_step=501)
    rec = fs.float_info_part(1)
    assert rec.preacelin[0, 0] > 0 and rec.preaceang[0, 1] != 0       # recorded before constraints


def test_imposed_velocity_table_and_ftpause():
    el = etree.fromstring('<linearvel><vel time="0" x="none" y="0" z="-1"/>'
                          '<vel time="1" x="none" y="0" z="-3"/></linearvel>')
    table = TimeTable.from_xml(el, "Case.xml", None)
    p0 = disc()
    fs = FloatingSystem([make_body(p0, 4.85, tables={"linearvel": table})], np.array([0.0, 0, 0]),
                        data2d=True, ftpause=0.01)
    pos, vel = p0.copy(), np.zeros((len(p0), 3), dtype=np.float32)
    push = lambda p: np.tile(np.float32([2.0, 0, 0]), (len(p), 1))
    symplectic(fs, pos, vel, push, 1e-3, 5)                        # t < FtPause: frozen
    np.testing.assert_array_equal(pos, p0)
    np.testing.assert_array_equal(fs.fvel[0], [0, 0, 0])
    t = symplectic(fs, pos, vel, push, 1e-3, 495, t0=0.005)         # to 0.5 s
    assert fs.fvel[0, 2] == pytest.approx(-1 - 2 * (t - 1e-3), rel=1e-6)   # table at the step start
    assert fs.fvel[0, 0] == pytest.approx(2.0 * (t - 0.01), rel=1e-5)  # x free after FtPause


def test_from_case_reads_dof_tables_and_ftpause(fixtures_dir, tmp_path):
    from dsph.casexml import read_casexml

    src = fixtures_dir / "gencase" / "cylinder_fall_2d" / "Case.xml"
    tree = etree.parse(str(src), etree.XMLParser(resolve_entities=False, no_network=True))
    fl = tree.find("execution/particles/floating")
    etree.SubElement(fl, "translationDOF", x="0", y="1", z="1")
    lv = etree.SubElement(fl, "linearvel")
    etree.SubElement(lv, "vel", time="0", x="none", y="0", z="-2")
    (tmp_path / "force.csv").write_text("# t fx fy fz\n0 0 0 0\n1 10 0 0\n")
    etree.SubElement(fl, "linearforce", file="force.csv")
    tree.find("execution/parameters/parameter[@key='FtPause']").set("value", "0.25")
    tree.write(str(tmp_path / "Case.xml"))
    fs = FloatingSystem.from_case(read_casexml(tmp_path / "Case.xml"))
    assert fs.ftpause == pytest.approx(0.25) and fs.mass[0] == 4.85 and fs.massp[0] == 0.1
    np.testing.assert_array_equal(fs.lin_dof[0], [False, False, True])     # x locked, y by 2-D
    np.testing.assert_array_equal(fs.center[0], [0.5, 0, 0.45])
    b = fs.bodies[0]
    assert np.isnan(b.tables["linearvel"].at(0.5)[0]) and b.tables["linearvel"].at(0.5)[2] == -2
    np.testing.assert_allclose(b.tables["linearforce"].at(0.5), [5, 0, 0])
    np.testing.assert_allclose(b.inertia[1, 1], 0.00746)


def test_parallel_and_serial_particle_updates_agree():
    from solver.floating import PARALLEL_MIN, _update_parallel, _update_serial

    rng = np.random.default_rng(3)
    n = PARALLEL_MIN + 17
    pos = rng.uniform(-1, 1, (n, 3))
    vel = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
    ridp = rng.permutation(n)
    body_of = (np.arange(n) >= n // 2).astype(np.int64)
    args = (ridp, body_of, 1e-3, np.float32([[1, 0, 2], [0, 0, -1]]), np.float32([[0, 3, 0], [1, 2, 3]]),
            np.array([[0.1, 0, 0.2], [-0.3, 0.1, 0.0]]))
    p1, v1, p2, v2 = pos.copy(), vel.copy(), pos.copy(), vel.copy()
    _update_serial(p1, v1, *args)
    _update_parallel(p2, v2, *args)
    np.testing.assert_array_equal(p1, p2)
    np.testing.assert_array_equal(v1, v2)
    # and the rigid velocity V + Omega x (r' - c) holds for a particle of body 1
    j = n - 1
    p = ridp[j]
    np.testing.assert_allclose(v1[p], args[3][1] + np.cross(args[4][1], p1[p] - args[5][1]), rtol=1e-5)


def test_floating_ridp_maps_ids_to_array_slots():
    from dsph.errors import DsphError
    from solver.floating import floating_ridp

    idp = np.array([5, 103, 0, 101, 7, 100, 102, 9])        # floating ids 100..103, shuffled
    ridp = floating_ridp(idp, 100, 4)
    np.testing.assert_array_equal(idp[ridp], [100, 101, 102, 103])
    with pytest.raises(DsphError, match="1 floating particles are missing"):
        floating_ridp(idp[idp != 102], 100, 4)


def test_record_follows_every_update_for_forced_parts():
    p0 = disc()
    fs = FloatingSystem([make_body(p0, 4.85)], G, data2d=True)
    pos, vel = p0.copy(), np.zeros((len(p0), 3), dtype=np.float32)
    t = symplectic(fs, pos, vel, no_fluid, 1e-3, 30)              # no save_step given
    rec = fs.float_info_part(1)
    assert rec.step == 30 and rec.time == pytest.approx(t)
    np.testing.assert_array_equal(rec.center, fs.center)
    assert rec.fvel[0, 2] == pytest.approx(-9.81 * t, rel=1e-5)
    assert fs.float_info_part(1, step=77).step == 77


def test_inertia_singular_only_about_locked_axes():
    """A 2-D one-row plate (I_xx = 0: every particle on z = c_z = 0) turns about y with
    alpha = tau_y / I_yy; a 3-D body with I_zz = 0 and rotation about z locked turns about x, y.
    Singular about a free axis (2-D, I_yy = 0) is refused, naming the axis."""
    x = np.arange(-0.05, 0.0501, 0.01)
    plate = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    iyy = 0.1 * np.sum(x ** 2)                    # point masses 0.1 about the centre (0, 0, 0)
    body = FloatingBody(mkbound=50, mk=60, begin=100, count=len(plate), mass=1.1, massp=0.1,
                        center=np.zeros(3), inertia=np.diag([0.0, iyy, iyy]))
    fs = FloatingSystem([body], np.zeros(3), data2d=True)
    beta = np.array([0.0, 2.0, 0.0])
    pos, vel = plate.copy(), np.zeros((len(plate), 3), dtype=np.float32)
    ace_fn = lambda p: np.cross(beta, p - fs.center[0]).astype(np.float32)
    t = symplectic(fs, pos, vel, ace_fn, 1e-4, 100)
    assert fs.fomega[0, 1] == pytest.approx(2.0 * t, rel=1e-3)
    assert np.isfinite(pos).all()
    # 3-D, rotation about z locked, I_zz = 0 (a rod along z): torque about x still turns it
    z = np.arange(-2, 3) * 0.01
    rod = np.column_stack([np.zeros(5), np.zeros(5), z])
    ixx = 0.2 * np.sum(z ** 2)
    b3 = FloatingBody(mkbound=50, mk=60, begin=100, count=5, mass=1.0, massp=0.2, center=np.zeros(3),
                      inertia=np.diag([ixx, ixx, 0.0]), rotation_dof=np.array([1, 1, 0]))
    fs3 = FloatingSystem([b3], np.zeros(3), data2d=False)
    beta3 = np.array([3.0, 0.0, 0.0])
    pos3, vel3 = rod.copy(), np.zeros((5, 3), dtype=np.float32)
    t3 = symplectic(fs3, pos3, vel3, lambda p: np.cross(beta3, p - fs3.center[0]).astype(np.float32),
                    1e-4, 100)
    assert fs3.fomega[0, 0] == pytest.approx(3.0 * t3, rel=1e-3) and fs3.fomega[0, 2] == 0
    with pytest.raises(DsphError, match=r"singular about the free rotation axes \(y\)"):
        FloatingSystem([FloatingBody(mkbound=50, mk=60, begin=100, count=len(plate), mass=1.1, massp=0.1,
                                     center=plate.mean(axis=0), inertia=np.diag([1.0, 0.0, 1.0]))],
                       np.zeros(3), data2d=True)
