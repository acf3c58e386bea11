"""``-trackmk``: measuring points that move with a boundary body.

The body's rigid motion between the first processed part and the current one is the
least-squares rotation and translation of its particles (matched by Idp), found with the
Kabsch/SVD method; the points get the same motion.
"""
from __future__ import annotations

import numpy as np


def rigid_motion(ref: np.ndarray, cur: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Rotation ``r``, reference centroid ``c0`` and current centroid ``c1`` with
    :math:`x_{cur} \approx R\,(x_{ref}-c_0)+c_1` (Kabsch: SVD of the cross-covariance).

    ``ref`` and ``cur`` are (n, 3) positions of the same particles in the same order.
    """
    c0, c1 = ref.mean(axis=0), cur.mean(axis=0)
    a, b = ref - c0, cur - c1
    u, _, vt = np.linalg.svd(a.T @ b)
    d = np.sign(np.linalg.det(vt.T @ u.T)) or 1.0
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return r, c0, c1


class Tracker:
    """Moves points with the particles of one mk; the first part seen is the reference."""

    def __init__(self, points: np.ndarray):
        self.points = np.asarray(points, dtype=np.float64)
        self._ref: tuple[np.ndarray, np.ndarray] | None = None

    def points_at(self, idp: np.ndarray, pos: np.ndarray) -> np.ndarray:
        """Point positions for the body particles ``idp``/``pos`` of the current part."""
        order = np.argsort(idp)
        idp, pos = idp[order], pos[order]
        if self._ref is None:
            self._ref = (idp, pos)
            return self.points
        ref_idp, ref_pos = self._ref
        common, ia, ib = np.intersect1d(ref_idp, idp, return_indices=True)
        r, c0, c1 = rigid_motion(ref_pos[ia], pos[ib])
        return (self.points - c0) @ r.T + c1
