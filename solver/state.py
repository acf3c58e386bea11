"""Particle state of a run: per-particle arrays kept in cell order (solver-numerics.md §0).

Layout after every cell division: ``[0, npb)`` fixed + moving boundary particles, ``[npb, np)``
floating and fluid particles mixed, each block sorted by cell; excluded particles are dropped
(``np`` shrinks).  Arrays are allocated once for the initial particle count.
"""
from __future__ import annotations

import numpy as np

#: Arrays reordered at every division, with dtype and trailing shape.
BASE_ARRAYS = {"idp": (np.uint32, ()), "pos": (np.float64, (3,)), "vel": (np.float32, (3,)),
               "rho": (np.float32, ()), "ptype": (np.uint8, ()), "mk": (np.uint16, ()),
               "mass": (np.float32, ()), "cell": (np.int32, (3,))}
#: Extra state of each integrator (Verlet: state n-1; Symplectic: state n while predicting).
VERLET_ARRAYS = {"vel_m1": (np.float32, (3,)), "rho_m1": (np.float32, ())}
SYMPLECTIC_ARRAYS = {"pos_pre": (np.float64, (3,)), "vel_pre": (np.float32, (3,)),
                     "rho_pre": (np.float32, ())}
#: Work arrays (never reordered: recomputed by every interaction).
WORK_ARRAYS = {"press": (np.float32, ()), "ace": (np.float32, (3,)), "ar": (np.float32, ()),
               "viscdt": (np.float32, ()), "outcode": (np.uint8, ()), "perm": (np.int64, ()),
               "vel_new": (np.float32, (3,)), "rho_new": (np.float32, ()),
               "shiftacc": (np.float32, (4,)), "shift": (np.float32, (3,)), "gradvel": (np.float32, (6,))}
#: Laminar+SPS stress tau/rho of the last interaction (xx, xy, xz, yy, yz, zz), kept in cell order.
SPS_ARRAYS = {"tau": (np.float32, (6,))}


class ParticleState:
    """All particle arrays of a run.

    Parameters
    ----------
    n : number of particles at start.
    npb : fixed + moving boundary particles (constant during the run).
    symplectic : allocate the symplectic (True) or Verlet (False) extra state.
    sps : Laminar+SPS viscosity (its stress array is then sorted with the particles).
    """

    def __init__(self, n: int, npb: int, symplectic: bool, sps: bool = False):
        self.np = n
        self.npb = npb
        extra = {**(SYMPLECTIC_ARRAYS if symplectic else VERLET_ARRAYS), **(SPS_ARRAYS if sps else {})}
        self.sorted_names = list(BASE_ARRAYS) + list(extra)
        spec = {**BASE_ARRAYS, **extra, **WORK_ARRAYS}
        if not sps:
            spec.update(SPS_ARRAYS)
        for name, (dtype, shape) in spec.items():
            setattr(self, name, np.zeros((n, *shape), dtype=dtype))

    def reorder(self, perm: np.ndarray, n: int) -> None:
        """Gather the first ``n`` entries of every sorted array by ``perm[:n]``."""
        idx = perm[:n]
        for name in self.sorted_names:
            a = getattr(self, name)
            a[:n] = a[idx]

    def view(self, name: str) -> np.ndarray:
        """The live part ``[0, np)`` of array ``name``."""
        return getattr(self, name)[:self.np]
