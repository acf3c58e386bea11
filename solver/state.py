"""Particle state of a run: per-particle arrays kept in cell order (solver-numerics.md §0).

Layout after every cell division: ``[0, npb)`` fixed + moving boundary particles, ``[npb, np)``
floating and fluid particles mixed, each block sorted by cell; excluded particles are dropped
(``np`` shrinks).  Arrays are allocated once for the initial particle count.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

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
#: mDBC: each particle's normal to its ghost node (0 for fluid and particles without one), kept in
#: cell order.
MDBC_ARRAYS = {"boundnor": (np.float32, (3,))}
#: mDBC slip modes: the wall velocity and acceleration of every boundary particle (moving and
#: floating ones from their motion, 0 for fixed), kept in cell order; the boundary mode and
#: tangential velocity of the last correction and the no-penetration correction of the last
#: interaction (work arrays).
MDBC_SLIP_ARRAYS = {"motionvel": (np.float32, (3,)), "motionace": (np.float32, (3,))}
MDBC_SLIP_WORK = {"bmode": (np.uint8, ()), "tangvel": (np.float32, (3,)), "nopen": (np.float32, (4,))}


class ParticleState:
    """All particle arrays of a run.

    Parameters
    ----------
    n : number of particles at start.
    npb : fixed + moving boundary particles (constant during the run).
    symplectic : allocate the symplectic (True) or Verlet (False) extra state.
    sps : Laminar+SPS viscosity (its stress array is then sorted with the particles).
    mdbc : mDBC (the normals are sorted with the particles; without it there is no ``boundnor``).
    slip : mDBC SlipMode 2 or 3 (the wall motion is sorted with the particles, plus the work arrays
        of the correction).
    """

    def __init__(self, n: int, npb: int, symplectic: bool, sps: bool = False, mdbc: bool = False,
                 slip: bool = False):
        self.np = n
        self.npb = npb
        extra = {**(SYMPLECTIC_ARRAYS if symplectic else VERLET_ARRAYS), **(SPS_ARRAYS if sps else {}),
                 **(MDBC_ARRAYS if mdbc else {}), **(MDBC_SLIP_ARRAYS if slip else {})}
        self.sorted_names = list(BASE_ARRAYS) + list(extra)
        spec = {**BASE_ARRAYS, **extra, **WORK_ARRAYS, **(MDBC_SLIP_WORK if slip else {})}
        if not sps:
            spec.update(SPS_ARRAYS)
        for name, (dtype, shape) in spec.items():
            setattr(self, name, np.zeros((n, *shape), dtype=dtype))
        self._scratch: dict = {}

    def reorder(self, perm: np.ndarray, n: int, skip: tuple = ()) -> None:
        """Gather the first ``n`` entries of every sorted array (but those named in ``skip``: state
        that is dead until it is next written) by ``perm[:n]``.

        Each array is gathered into a spare array of its kind, which then takes its place (one
        pass over the particles, no copy back); the old array is the next spare.  Nothing is
        gathered when no particle moves."""
        i0, i1 = moved_span(perm, n)
        if i0 >= i1:
            return
        for name in self.sorted_names:
            if name in skip:
                continue
            a = getattr(self, name)
            key = (a.dtype.str, a.shape[1:])
            spare = self._scratch.pop(key, None)
            if spare is None:
                spare = np.empty_like(a)
            gather_rows(_rows(a), perm, n, _rows(spare))
            setattr(self, name, spare)
            self._scratch[key] = a

    def arrays(self) -> list:
        """Every particle array of the run, the spare arrays of :meth:`reorder` included."""
        return [a for a in vars(self).values() if isinstance(a, np.ndarray)] + list(self._scratch.values())

    def view(self, name: str) -> np.ndarray:
        """The live part ``[0, np)`` of array ``name``."""
        return getattr(self, name)[:self.np]


@njit(cache=True)
def moved_span(perm: np.ndarray, n: int) -> tuple:
    """``(i0, i1)``: ``perm[i] == i`` outside ``[i0, i1)`` (``i0 == i1`` when nothing moves)."""
    i0 = 0
    while i0 < n and perm[i0] == i0:
        i0 += 1
    i1 = n
    while i1 > i0 and perm[i1 - 1] == i1 - 1:
        i1 -= 1
    return i0, i1


def _rows(a: np.ndarray) -> np.ndarray:
    """``a`` as a 2-D array of rows, each row as 4-byte words where it is a whole number of them: the
    gather then compiles for three item types (uint32, uint16, uint8) instead of one per dtype."""
    rows = a.reshape(a.shape[0], -1)
    return rows.view(np.uint32) if rows.dtype.itemsize * rows.shape[1] % 4 == 0 else rows


@njit(cache=True, parallel=True)
def gather_rows(a: np.ndarray, perm: np.ndarray, n: int, out: np.ndarray) -> None:
    """``out[i] = a[perm[i]]`` for ``i < n`` (rows of 2-D views; one or three columns unrolled)."""
    k = a.shape[1]
    if k == 1:
        for i in prange(n):
            out[i, 0] = a[perm[i], 0]
    elif k == 3:
        for i in prange(n):
            j = perm[i]
            out[i, 0] = a[j, 0]
            out[i, 1] = a[j, 1]
            out[i, 2] = a[j, 2]
    else:
        for i in prange(n):
            j = perm[i]
            for c in range(k):
                out[i, c] = a[j, c]
