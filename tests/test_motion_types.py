"""Forced motion (solver/motion.py) against analytic displacements of each motion type.

Spec: solver-numerics.md §5, gencase-xml.md §7.  Each test steps a small ``<motion>`` tree with
uneven steps and compares the accumulated motion of a point with the closed-form solution.
"""
import math

import numpy as np
import pytest
from lxml import etree

from dsph.errors import DsphError
from solver.motion import MotionSystem, move_particles

TOL = 1e-12   # double-precision sums over a few hundred steps


def system(body: str, nblocks: int = 1, data2d: bool = False, dirdata=None) -> MotionSystem:
    el = etree.fromstring(f"<motion>{body}</motion>")
    return MotionSystem.from_xml(el, [(10 + i, i) for i in range(nblocks)], data2d, "Case.xml", dirdata)


def run(ms: MotionSystem, points: np.ndarray, tend: float, nsteps: int = 97, data2d: bool = False):
    """Move ``points`` (one block, ref 0) from 0 to ``tend`` in uneven steps; last velocity too."""
    rng = np.random.default_rng(1)
    w = rng.uniform(0.5, 1.5, nsteps)
    dts = tend * w / w.sum()
    pts = np.array(points, dtype=np.float64)
    t, vel = 0.0, np.zeros_like(pts, dtype=np.float32)
    for dt in dts:
        vel = np.zeros_like(pts, dtype=np.float32)
        for st in ms.step(t, dt):
            pts, vel = move_particles(st, pts, dt, data2d)
        t += dt
    return pts, vel


def rot_about(p, c, axis_dir, ang_rad):
    """Right-hand rotation of p about the line through c along axis_dir (Rodrigues)."""
    k = np.asarray(axis_dir, float) / np.linalg.norm(axis_dir)
    v = np.asarray(p, float) - c
    cs, sn = math.cos(ang_rad), math.sin(ang_rad)
    return c + v * cs + np.cross(k, v) * sn + k * (k @ v) * (1 - cs)


F32 = lambda x: float(np.float32(x))  # durations and start times are float32 in DualSPHysics


def test_mvrect_uniform_translation():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/>'
                '<mvrect id="1" duration="2"><vel x="1.5" y="-0.5" z="-5"/></mvrect></objreal>')
    p, v = run(ms, [[0.1, 0.2, 0.3]], 0.7)
    np.testing.assert_allclose(p[0], [0.1 + 1.5 * 0.7, 0.2 - 0.5 * 0.7, 0.3 - 5 * 0.7], atol=TOL)
    np.testing.assert_array_equal(v[0], np.float32([1.5, -0.5, -5]))


def test_mvrect_2d_zeroes_y_and_stops_at_duration():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/>'
                '<mvrect id="1" duration="0.04"><vel x="0" y="3" z="-5"/></mvrect></objreal>', data2d=True)
    p, v = run(ms, [[0.5, 0.0, 0.45]], 0.1, data2d=True)
    np.testing.assert_allclose(p[0], [0.5, 0.0, 0.45 - 5 * F32(0.04)], atol=TOL)
    np.testing.assert_array_equal(v[0], [0, 0, 0])     # no motion in the last step


def test_mvrectace_with_velini_then_continued_velocity():
    # 0..0.5 s: s = v0 t + a t^2/2 ; then 0.5..1 s without velini continues v = v0 + a*0.5
    body = ('<objreal ref="0"><begin mov="1" start="0"/>'
            '<mvrectace id="1" duration="0.5" next="2"><ace x="2" y="0" z="-9.81"/>'
            '<velini x="1" y="0" z="0"/></mvrectace>'
            '<mvrectace id="2" duration="0.5"><ace x="-4" y="0" z="0"/></mvrectace></objreal>')
    p, _ = run(system(body), [[0.0, 0.0, 0.0]], 0.3)
    np.testing.assert_allclose(p[0], [1 * 0.3 + 0.5 * 2 * 0.09, 0, -0.5 * 9.81 * 0.09], atol=TOL)
    p, _ = run(system(body), [[0.0, 0.0, 0.0]], 0.8)
    x1, v1 = 1 * 0.5 + 0.5 * 2 * 0.25, 1 + 2 * 0.5
    z1, w1 = -0.5 * 9.81 * 0.25, -9.81 * 0.5
    np.testing.assert_allclose(p[0], [x1 + v1 * 0.3 - 0.5 * 4 * 0.09, 0, z1 + w1 * 0.3], atol=1e-9)


def test_mvrot_angle_is_omega_t_and_velocity_per_particle():
    # axis along +y through (0.5, 0, 0.4); 30 deg/s for 0.9 s
    ms = system('<objreal ref="0"><begin mov="1" start="0"/>'
                '<mvrot id="1" duration="5"><vel ang="30"/><axisp1 x="0.5" y="-1" z="0.4"/>'
                '<axisp2 x="0.5" y="1" z="0.4"/></mvrot></objreal>')
    p0 = np.array([[0.7, 0.0, 0.4], [0.5, 0.0, 0.2]])
    p, v = run(ms, p0, 0.9, nsteps=300)
    c = np.array([0.5, 0.0, 0.4])
    # positive angle = right-hand rotation about p2 -> p1 (JMatrix4d::MatrixRot convention)
    for a, b in zip(p0, p):
        np.testing.assert_allclose(b, rot_about(a, c, [0, -2, 0], math.radians(30 * 0.9)), atol=TOL)
    # radius preserved, speed = omega r
    np.testing.assert_allclose(np.linalg.norm(v, axis=1), math.radians(30) * 0.2, rtol=1e-4)


def test_mvrot_radians_units():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/>'
                '<mvrot id="1" duration="5" anglesunits="radians"><vel ang="0.5"/>'
                '<axisp1 x="0" y="0" z="0"/><axisp2 x="0" y="0" z="1"/></mvrot></objreal>')
    p, _ = run(ms, [[1.0, 0.0, 0.0]], 1.2)
    np.testing.assert_allclose(p[0], rot_about([1, 0, 0], np.zeros(3), [0, 0, -1], 0.6), atol=TOL)


def test_mvrotace_angle_quadratic():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/>'
                '<mvrotace id="1" duration="5"><ace ang="40"/><velini ang="10"/>'
                '<axisp1 x="0" y="0" z="0"/><axisp2 x="1" y="0" z="0"/></mvrotace></objreal>')
    p, _ = run(ms, [[0.0, 0.3, 0.0]], 0.6)
    ang = math.radians(10 * 0.6 + 0.5 * 40 * 0.36)
    np.testing.assert_allclose(p[0], rot_about([0, 0.3, 0], np.zeros(3), [-1, 0, 0], ang), atol=1e-10)


def test_mvrectsinu_amplitude_and_phase():
    for tend in (0.1, 0.37):
        ms = system('<objreal ref="0"><begin mov="1" start="0"/>'
                    '<mvrectsinu id="1" duration="10"><freq x="0" y="0" z="2"/><ampl x="0" y="0" z="0.05"/>'
                    '<phase x="0" y="0" z="90"/></mvrectsinu></objreal>')
        p, _ = run(ms, [[0.0, 0.0, 1.0]], tend)
        dz = 0.05 * (math.sin(math.pi / 2 + 2 * math.pi * 2 * tend) - 1.0)
        np.testing.assert_allclose(p[0], [0, 0, 1.0 + dz], atol=TOL)


def test_mvrotsinu_angle():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/>'
                '<mvrotsinu id="1" duration="10"><freq v="0.5"/><ampl v="20"/><phase v="0"/>'
                '<axisp1 x="0" y="0" z="0"/><axisp2 x="0" y="0" z="1"/></mvrotsinu></objreal>')
    p, _ = run(ms, [[1.0, 0.0, 0.0]], 0.4)
    ang = math.radians(20 * math.sin(2 * math.pi * 0.5 * 0.4))
    np.testing.assert_allclose(p[0], rot_about([1, 0, 0], np.zeros(3), [0, 0, -1], ang), atol=TOL)


def test_mvcir_translates_with_the_reference_point():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/>'
                '<mvcir id="1" duration="10"><vel ang="90"/><ref x="1" y="0" z="0"/>'
                '<axisp1 x="0" y="0" z="0"/><axisp2 x="0" y="0" z="1"/></mvcir></objreal>')
    p0 = np.array([[1.0, 0.0, 0.0], [1.5, 0.0, 0.0]])
    p, _ = run(ms, p0, 1.0)
    d = rot_about([1, 0, 0], np.zeros(3), [0, 0, -1], math.pi / 2) - [1, 0, 0]
    np.testing.assert_allclose(p, p0 + d, atol=1e-10)          # no rotation of the body


def test_wait_start_next_and_loop():
    # start at 0.1 s (inside a step), wait 0.2 s, then a loop of +x / -x at 1 m/s for 0.25 s each
    body = ('<objreal ref="0"><begin mov="1" start="0.1"/><wait id="1" duration="0.2" next="2"/>'
            '<mvrect id="2" duration="0.25" next="3"><vel x="1" y="0" z="0"/></mvrect>'
            '<mvrect id="3" duration="0.25" next="2"><vel x="-1" y="0" z="0"/></mvrect></objreal>')
    for tend, x in ((0.25, 0.0), (0.4, 0.1), (0.6, 0.25 - 0.05), (1.1, 0.25 - 0.05)):
        s1, s2, s3 = (F32(v) for v in (0.1, 0.2, 0.25))
        tm = tend - s1 - s2                       # time moving, durations as float32
        per = 2 * s3
        ph = tm % per if tm > 0 else 0.0
        x = ph if ph < s3 else s3 - (ph - s3)
        p, _ = run(system(body), [[0.0, 0.0, 0.0]], tend, nsteps=131)
        np.testing.assert_allclose(p[0], [x, 0, 0], atol=1e-9, err_msg=f"t={tend}")


def test_begin_finish_cuts_the_motion():
    body = ('<objreal ref="0"><begin mov="1" start="0" finish="0.3"/>'
            '<mvrect id="1" duration="5"><vel x="2" y="0" z="0"/></mvrect></objreal>')
    p, _ = run(system(body), [[0.0, 0.0, 0.0]], 1.0)
    np.testing.assert_allclose(p[0], [2 * F32(0.3), 0, 0], atol=TOL)


def test_flash_motion_is_instantaneous():
    body = ('<objreal ref="0"><begin mov="1" start="0.2"/>'
            '<mvrect id="1" duration="-0.5"><vel x="1" y="0" z="0"/></mvrect></objreal>')
    p, _ = run(system(body), [[0.0, 0.0, 0.0]], 0.1)
    np.testing.assert_allclose(p[0], [0, 0, 0], atol=TOL)
    p, _ = run(system(body), [[0.0, 0.0, 0.0]], 1.0)
    np.testing.assert_allclose(p[0], [0.5, 0, 0], atol=TOL)


def test_nested_object_rotates_about_an_axis_carried_by_the_parent():
    # parent translates +x at 1 m/s; child rotates 90 deg/s about a z axis through the origin,
    # carried along by the parent: after t the point is rotated about (t, 0, 0) and shifted.
    body = ('<obj><begin mov="1" start="0"/><mvrect id="1" duration="5"><vel x="1" y="0" z="0"/></mvrect>'
            '<objreal ref="0"><begin mov="1" start="0"/>'
            '<mvrot id="1" duration="5"><vel ang="90"/><axisp1 x="0" y="0" z="0"/>'
            '<axisp2 x="0" y="0" z="1"/></mvrot></objreal></obj>')
    # x(t) = c(t) + R(omega t) (x0 - c0), c(t) = (t, 0, 0).  The discrete update has no splitting error:
    # each step carries the axis by the parent's displacement d first and then rotates about it,
    # x' = R(w dt; c + d)(x + d), so x' - (c + d) = R(w dt)(x - c) exactly and the steps compose to
    # R(w t) for any dt sequence.  Hence the double-sum tolerance, not an ODE limit (measured
    # 2e-16 after 2000 uneven steps, 4e-15 after 8000).
    tend = 0.5
    p, _ = run(system(body), [[0.2, 0.0, 0.0]], tend, nsteps=2000)
    exp = np.array([tend, 0, 0]) + rot_about([0.2, 0, 0], np.zeros(3), [0, 0, -1], math.radians(90 * tend))
    np.testing.assert_allclose(p[0], exp, atol=TOL)


def test_motion_from_files(tmp_path):
    (tmp_path / "mov.csv").write_text("# t;x;z\n0;0;0\n1;2;-1\n2;2;-3\n")
    (tmp_path / "ang.txt").write_text("0 0\n1 90\n3 90\n")
    body = ('<objreal ref="0"><begin mov="1" start="0"/><mvrectfile id="1" duration="5">'
            '<file name="mov.csv" fields="3" fieldtime="0" fieldx="1" fieldz="2"/></mvrectfile></objreal>'
            '<objreal ref="1"><begin mov="1" start="0"/><mvrotfile id="1" duration="5">'
            '<file name="ang.txt"/><axisp1 x="0" y="0" z="0"/><axisp2 x="0" y="0" z="1"/>'
            '</mvrotfile></objreal>')
    ms = system(body, nblocks=2, dirdata=tmp_path)
    pts = {10: np.array([[0.0, 0.0, 0.0]]), 11: np.array([[1.0, 0.0, 0.0]])}
    t = 0.0
    for dt in np.full(15, 0.1):
        for st in ms.step(t, dt):
            pts[st.mk], _ = move_particles(st, pts[st.mk], dt, False)
        t += dt
    np.testing.assert_allclose(pts[10][0], [2, 0, -2], atol=1e-9)       # t=1.5: x=2, z=-1-1
    np.testing.assert_allclose(pts[11][0], rot_about([1, 0, 0], np.zeros(3), [0, 0, -1], math.pi / 2),
                               atol=1e-9)


@pytest.mark.parametrize("body, element, what", [
    ('<objreal ref="0"><begin mov="1" start="0"/><mvspin id="1" duration="1"/></objreal>',
     "<mvspin>", "unknown motion element"),
    ('<objreal ref="0"><begin mov="1" start="0"/><mvrect id="1"><vel x="0" y="0" z="1"/></mvrect></objreal>',
     "<mvrect>", "'duration' is missing"),
    ('<objreal ref="0"><begin mov="1" start="0"/><mvrect id="1" duration="1"><vel x="0" z="1"/>'
     '</mvrect></objreal>', "<vel>", "'y' is missing"),
    ('<objreal ref="0"><begin mov="2" start="0"/><mvrect id="1" duration="1"><vel x="0" y="0" z="1"/>'
     '</mvrect></objreal>', "<begin>", "mov=2 does not exist"),
    ('<objreal ref="0"><begin mov="1" start="0"/><mvrot id="1" duration="1"><vel ang="1"/>'
     '<axisp1 x="0" y="0" z="0"/></mvrot></objreal>', "<mvrot>", "<axisp2> is missing"),
    ('<objreal ref="0"><begin mov="1" start="x"/><wait id="1" duration="1"/></objreal>',
     "<begin>", "must be a number"),
])
def test_bad_motion_input(body, element, what):
    with pytest.raises(DsphError) as e:
        system(body)
    msg = e.value.oneline()
    assert msg.startswith("Case.xml:1: ") and element in msg and what in msg, msg


def test_refs_must_match_moving_blocks():
    with pytest.raises(DsphError, match="2 moving blocks but 1 objreal"):
        system('<objreal ref="0"><begin mov="1" start="0"/><wait id="1" duration="1"/></objreal>', nblocks=2)


def test_mvcirace_and_mvcirsinu_move_the_reference_point_on_the_circle():
    axis = '<axisp1 x="0" y="0" z="0"/><axisp2 x="0" y="0" z="1"/>'
    ace = system('<objreal ref="0"><begin mov="1" start="0"/><mvcirace id="1" duration="9">'
                 f'<ace ang="20"/><velini ang="5"/><ref x="1" y="0" z="0"/>{axis}</mvcirace></objreal>')
    p, _ = run(ace, [[1.0, 0.0, 0.0]], 0.8)
    ang = math.radians(5 * 0.8 + 0.5 * 20 * 0.64)
    np.testing.assert_allclose(p[0], rot_about([1, 0, 0], np.zeros(3), [0, 0, -1], ang), atol=1e-10)
    sinu = system('<objreal ref="0"><begin mov="1" start="0"/><mvcirsinu id="1" duration="9">'
                  '<freq v="1"/><ampl v="30"/><phase v="0"/><ref x="1" y="0" z="0"/>'
                  f'{axis}</mvcirsinu></objreal>')
    p, _ = run(sinu, [[2.0, 0.0, 0.0]], 0.2)
    ang = math.radians(30 * math.sin(2 * math.pi * 0.2))
    d = rot_about([1, 0, 0], np.zeros(3), [0, 0, -1], ang) - [1, 0, 0]
    np.testing.assert_allclose(p[0], [2.0, 0, 0] + d, atol=1e-10)


def test_matrix_motion_velocity_and_2d_y_kept():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/><mvrot id="1" duration="9"><vel ang="45"/>'
                '<axisp1 x="0" y="-1" z="0"/><axisp2 x="0" y="1" z="0"/></mvrot></objreal>', data2d=True)
    st = ms.step(0.0, 0.01)[0]
    assert not st.linear
    pos, vel = move_particles(st, np.array([[1.0, 0.0, 0.0]]), 0.01, True)
    assert pos[0, 1] == 0.0
    np.testing.assert_allclose(vel[0], (pos[0] - [1, 0, 0]) / 0.01, rtol=1e-6)
    assert np.linalg.norm(vel[0]) == pytest.approx(math.radians(45), rel=1e-4)


def test_mvnull_never_moves_and_time_must_not_go_back():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/><mvnull id="1"/></objreal>')
    assert ms.step(0.0, 0.1) == [] and ms.step(0.1, 0.1) == []
    with pytest.raises(DsphError, match="after it reached"):
        ms.step(0.05, 0.1)


def test_bad_anglesunits():
    with pytest.raises(DsphError, match="anglesunits must be"):
        system('<objreal ref="0"><begin mov="1" start="0"/><mvrot id="1" duration="1" anglesunits="grad">'
               '<vel ang="1"/><axisp1 x="0" y="0" z="0"/><axisp2 x="0" y="0" z="1"/></mvrot></objreal>')


def test_zero_duration_loop_is_reported():
    ms = system('<objreal ref="0"><begin mov="1" start="0"/><wait id="1" duration="0" next="2"/>'
                '<wait id="2" duration="0" next="1"/></objreal>')
    with pytest.raises(DsphError, match="never ends"):
        ms.step(0.0, 0.1)
