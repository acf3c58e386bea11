"""Rotation angles of floatinginfo (floatinginfo/angles.py) against known rotations."""
import math

import numpy as np
import pytest

from floatinginfo.angles import body_angles, pitch_2d


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@pytest.mark.parametrize("deg", [-30.0, -0.5, 0.001, 12.0, 170.0])
def test_pitch_2d_is_right_handed_about_y(deg):
    u = np.array([0.04, 0.0, 0.03])
    v = ry(math.radians(deg)) @ u
    assert pitch_2d(u, v) == pytest.approx(deg, rel=1e-6, abs=1e-6)


def test_no_rotation_writes_negative_zero_like_floatinginfo():
    u = np.array([0.04, 0.0, 0.03])
    assert math.copysign(1.0, pitch_2d(u, u.copy())) == -1.0


def test_3d_angles_recover_a_known_rotation_and_ignore_translation():
    roll, pitch, yaw = 10.0, -20.0, 35.0
    r = rz(math.radians(yaw)) @ ry(math.radians(pitch)) @ rx(math.radians(roll))
    c0 = np.array([0.2, 0.12, 0.16])
    ref0 = c0 + np.array([[-0.05, -0.05, -0.03], [0.05, 0.06, 0.03], [0.05, -0.05, 0.03]])
    shift = np.array([0.3, -0.1, 0.05])
    ref = (ref0 - c0) @ r.T + c0 + shift
    got = body_angles(c0, ref0, c0 + shift, ref, data2d=False)
    np.testing.assert_allclose(got, [roll, pitch, yaw], atol=1e-9)
