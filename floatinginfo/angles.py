"""Body rotation angles (roll, pitch, yaw) from the reference particles of PartMotionRef.

Each body has three reference particles (spec §2.7).  2-D (x-z plane), verified on the real
FloatingInfo output of cylinder_fall_2d (every digit): pitch is the angle between the vector
from the body centre to the second reference particle at PART 0 and the same vector now,
``acos(u.v / (|u| |v|))`` in degrees, positive for a right-hand rotation about +y (the sign of
``(u x v)_y``; a zero angle is written ``-0``).  The ``acos`` form is what DualSPHysics uses: it
limits tiny angles to ~1e-8 rad, and the real files carry that quantisation.

3-D (not verified: no 3-D FloatingInfo output among the fixtures): the rotation R that best maps
the two centre-to-reference vectors of PART 0 onto the current ones (Kabsch,
:func:`dsph.rigidfit.fit_rotation`), decomposed as
``R = Rz(yaw) Ry(pitch) Rx(roll)``.
"""
from __future__ import annotations

import math

import numpy as np

from dsph.rigidfit import fit_rotation


def pitch_2d(u: np.ndarray, v: np.ndarray) -> float:
    """Rotation [deg] about +y taking the x-z vector u to v (acos of the normalised dot product)."""
    c = float(u @ v) / (math.sqrt(float(u @ u)) * math.sqrt(float(v @ v)))
    ang = math.degrees(math.acos(max(-1.0, min(1.0, c))))
    cross_y = u[2] * v[0] - u[0] * v[2]
    return ang if cross_y > 0 else -ang


def euler_zyx(r: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) [deg] with ``R = Rz(yaw) Ry(pitch) Rx(roll)``."""
    pitch = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    roll = math.atan2(r[2, 1], r[2, 2])
    yaw = math.atan2(r[1, 0], r[0, 0])
    return math.degrees(roll), math.degrees(pitch), math.degrees(yaw)


def body_angles(center0: np.ndarray, ref0: np.ndarray, center: np.ndarray, ref: np.ndarray,
                data2d: bool) -> tuple[float, float, float]:
    """(roll, pitch, yaw) [deg] of one body.

    Parameters
    ----------
    center0, ref0 : centre (3,) and reference particles (nref, 3) at the first PART.
    center, ref : the same now.
    data2d : 2-D case (roll and yaw are 0).
    """
    k = 1 if len(ref0) > 1 else 0
    if data2d:
        return 0.0, pitch_2d(ref0[k] - center0, ref[k] - center), 0.0
    u = ref0[1:] - center0 if len(ref0) > 2 else ref0 - center0
    v = ref[1:] - center if len(ref) > 2 else ref - center
    u = np.vstack([u, np.cross(u[0], u[-1])])
    v = np.vstack([v, np.cross(v[0], v[-1])])
    return euler_zyx(fit_rotation(u, v))
