"""``-trackmk``: measuring points that move with a boundary body.

The body's rigid motion between the first processed part and the current one is the
least-squares rotation and translation of its particles (matched by Idp), found with the
Kabsch/SVD method (:func:`dsph.rigidfit.fit_rigid_motion`); the points get the same motion.
"""
from __future__ import annotations

import numpy as np

from dsph.rigidfit import fit_rigid_motion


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
        r, c0, c1 = fit_rigid_motion(ref_pos[ia], pos[ib])
        return (self.points - c0) @ r.T + c1
