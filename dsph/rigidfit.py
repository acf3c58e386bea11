r"""The rigid motion that best maps one set of points onto another (least squares, Kabsch).

Used wherever a tool follows a body through its particles: BoundaryVTK moves GenCase's shapes
with the reference particles of PartMotionRef, FloatingInfo takes roll/pitch/yaw from them,
MeasureTool's ``-trackmk`` moves points with a body and ComputeForces' intrinsic moments move
their axis with it.

3-D (Kabsch). For vectors :math:`\mathbf u_i` (from the reference centre) and
:math:`\mathbf v_i` (from the current centre) the proper rotation minimising
:math:`\sum_i |R\mathbf u_i-\mathbf v_i|^2` is

.. math::
    H = \sum_i \mathbf u_i \mathbf v_i^T = A\,\Sigma\,B^T,\qquad
    R = B\,\mathrm{diag}(1, 1, d)\,A^T,\qquad d = \mathrm{sign}\det(B A^T)

(:math:`d=-1` turns a reflection into the nearest rotation). Source: W. Kabsch, "A solution for
the best rotation to relate two sets of vectors", Acta Cryst. A32 (1976) 922-923, and "A
discussion of the solution for the best rotation to relate two sets of vectors", Acta Cryst. A34
(1978) 827-828 (the determinant correction).

2-D (x-z plane, ``Data2d``): the rotation about +y by

.. math::
    \theta = \operatorname{atan2}\Big(\sum_i (u_{z}v_{x}-u_{x}v_{z}),\ \sum_i (u_{x}v_{x}+u_{z}v_{z})\Big),
    \qquad R = \begin{pmatrix}\cos\theta&0&\sin\theta\\0&1&0\\-\sin\theta&0&\cos\theta\end{pmatrix}

(the least-squares angle of the same problem restricted to rotations about y; right hand about
+y, as the pitch of DualSPHysics' FloatingInfo). With no information (all vectors zero) R is I.
"""
from __future__ import annotations

import math

import numpy as np


def fit_rotation(u: np.ndarray, v: np.ndarray, data2d: bool = False) -> np.ndarray:
    """Proper rotation R (3, 3) minimising ``sum |R u_i - v_i|^2``; ``u``, ``v`` of shape (k, 3).

    ``data2d``: the rotation about +y (x-z plane), else the Kabsch rotation (see the module text).
    """
    u = np.asarray(u, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    if data2d:
        s = float(np.sum(u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2]))
        c = float(np.sum(u[:, 0] * v[:, 0] + u[:, 2] * v[:, 2]))
        th = math.atan2(s, c)
        cs, sn = math.cos(th), math.sin(th)
        return np.array([[cs, 0.0, sn], [0.0, 1.0, 0.0], [-sn, 0.0, cs]])
    h = u.T @ v
    if not np.any(h):
        return np.eye(3)
    a, _, bt = np.linalg.svd(h)
    d = 1.0 if np.linalg.det(bt.T @ a.T) >= 0 else -1.0
    return bt.T @ np.diag([1.0, 1.0, d]) @ a.T


def fit_rigid_motion(ref: np.ndarray, cur: np.ndarray, data2d: bool = False,
                     center_ref: np.ndarray | None = None, center_cur: np.ndarray | None = None
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""``(R, c0, c1)`` with :math:`\mathbf x_{cur} \approx R(\mathbf x_{ref}-\mathbf c_0)+\mathbf c_1`.

    Parameters
    ----------
    ref, cur : (k, 3) positions of the same points (same order) before and now.
    data2d : rotation about +y only (x-z plane).
    center_ref, center_cur : the body centre before and now (a floating body's ``center``);
        by default the centroids of ``ref`` and ``cur``.
    """
    ref = np.asarray(ref, dtype=np.float64)
    cur = np.asarray(cur, dtype=np.float64)
    c0 = ref.mean(axis=0) if center_ref is None else np.asarray(center_ref, dtype=np.float64)
    c1 = cur.mean(axis=0) if center_cur is None else np.asarray(center_cur, dtype=np.float64)
    return fit_rotation(ref - c0, cur - c1, data2d), c0, c1
