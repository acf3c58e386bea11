"""dsph.rigidfit: the least-squares rigid motion (Kabsch in 3-D, the rotation about +y in 2-D)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from dsph.rigidfit import fit_rigid_motion, fit_rotation


def _rot_axis(axis, angle):
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


def test_kabsch_recovers_a_rotation_and_stays_proper():
    rng = np.random.default_rng(3)
    u = rng.normal(size=(5, 3))
    rot = _rot_axis((0.2, -1.0, 0.7), 2.1)
    np.testing.assert_allclose(fit_rotation(u, u @ rot.T), rot, atol=1e-12)
    # the mirror image of the points: the best *rotation*, never the reflection
    r = fit_rotation(u, u * [1, 1, -1])
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    np.testing.assert_array_equal(fit_rotation(np.zeros((2, 3)), np.zeros((2, 3))), np.eye(3))


def test_2d_rotation_is_right_handed_about_y():
    u = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 0.5]])
    th = 0.3
    r = fit_rotation(u, u @ _rot_axis((0, 1, 0), th).T, data2d=True)
    np.testing.assert_allclose(r, _rot_axis((0, 1, 0), th), atol=1e-12)
    assert r[2, 0] == pytest.approx(-math.sin(th), abs=1e-12)   # +x turns towards -z
    np.testing.assert_array_equal(fit_rotation(np.zeros((1, 3)), np.zeros((1, 3)), data2d=True), np.eye(3))


def test_rigid_motion_about_centroid_or_given_centre():
    rng = np.random.default_rng(4)
    ref = rng.normal(size=(4, 3))
    rot = _rot_axis((1.0, 0.5, -0.3), -0.8)
    t = np.array([0.5, -2.0, 1.0])
    cur = ref @ rot.T + t
    r, c0, c1 = fit_rigid_motion(ref, cur)
    np.testing.assert_allclose((ref - c0) @ r.T + c1, cur, atol=1e-12)
    centre = np.array([0.1, 0.2, 0.3])
    r, c0, c1 = fit_rigid_motion(ref, cur, center_ref=centre, center_cur=rot @ centre + t)
    np.testing.assert_allclose(r, rot, atol=1e-12)
    np.testing.assert_array_equal(c0, centre)
