"""Periodic boundaries (solver-numerics.md §6; keys of bi4-and-tools.md §3.3, gencase-xml.md §8.2).

Design: **periodic images in the neighbour search**, not DualSPHysics' periodic copies.  A
periodic axis ``k`` has the offset vector :math:`\\mathbf s_k` (x: ``(Lx, XPeriodicIncY,
XPeriodicIncZ)``, y: ``(YPeriodicIncX, Ly, YPeriodicIncZ)``, z: ``(ZPeriodicIncX,
ZPeriodicIncY, Lz)``), where :math:`L_k` is the domain size on that axis: the particle box at
start ±dp/2 (§6).  A neighbour b is seen at every image :math:`\\mathbf r_b+\\mathbf s`,
:math:`\\mathbf s=\\sum_k n_k\\mathbf s_k`, :math:`n_k\\in\\{-1,0,1\\}`; the interaction passes
look them up as the neighbours of the shifted target :math:`\\mathbf r_a-\\mathbf s` in the cells
around it (:func:`solver.interaction.make_passes` with ``periodic=True``).  With
:math:`L_k>4h` a pair meets at most one image, so this gives the same sums as the copies (up to
the order of the terms).  Positions leaving through a periodic side are wrapped back by
:math:`\\mp\\mathbf s_k` after each position update (:func:`wrap_positions`); OUTPOS applies to the
other axes only.

``XYPeriodic``/``XZPeriodic``/``YZPeriodic`` switch two axes on with zero increments; periodicity
in y is refused in 2-D, as by DualSPHysics.
"""
from __future__ import annotations

import itertools

import numpy as np
from numba import njit, prange

from dsph.errors import DsphError

AXES = "XYZ"
OUT_POS = 1


class Periodicity:
    """The periodic axes of a run and their offset vectors.

    Parameters
    ----------
    axes : (3,) bool, periodic axis flags.
    inc : (3, 3) float64, ``inc[k, j]`` = increment of coordinate j for axis k (diagonal unused).
    """

    def __init__(self, axes, inc):
        self.axes = np.asarray(axes, dtype=bool)
        self.inc = np.asarray(inc, dtype=np.float64)
        self.shift_axes = np.zeros((3, 3))
        self.shifts = np.zeros((1, 3))

    @classmethod
    def from_params(cls, params: dict, dim3: bool, file: str | None = None) -> "Periodicity | None":
        """The periodicity given by the resolved parameters (presence of the keys), or None."""
        axes = [False, False, False]
        inc = np.zeros((3, 3))
        for k, a in enumerate(AXES):
            for j, b in enumerate(AXES):
                key = f"{a}PeriodicInc{b}"
                if j != k and key in params:
                    axes[k] = True
                    inc[k, j] = float(params[key])
        for pair in ("XY", "XZ", "YZ"):
            if f"{pair}Periodic" in params:
                for a in pair:
                    axes[AXES.index(a)] = True
        if not any(axes):
            return None
        if not dim3:
            inc[:, 1] = 0.0   # a 2-D case has no y to shift
        if axes[1] and not dim3:
            raise DsphError("periodicity in Y is not allowed in a 2-D case", file=file,
                            element='parameter key="YPeriodicInc*"')
        return cls(axes, inc)

    @property
    def label(self) -> str:
        """``PeriodicActive`` value of Run.out ("X", "XZ", ...)."""
        return "".join(a for a, on in zip(AXES, self.axes) if on)

    @property
    def peri_mode(self) -> int:
        """Bit mask of the periodic axes (x=1, y=2, z=4) for Part_Head's PeriMode."""
        return int(sum(1 << k for k in range(3) if self.axes[k]))

    def domain(self, mapmin, mapmax, pmin, pmax, dp: float):
        """The map domain with periodic axes set to the particle box ±dp/2 (§6); fills the shifts."""
        lo = np.array(mapmin, dtype=np.float64)
        hi = np.array(mapmax, dtype=np.float64)
        for k in range(3):
            if self.axes[k]:
                lo[k] = float(pmin[k]) - 0.5 * dp
                hi[k] = float(pmax[k]) + 0.5 * dp
        size = hi - lo
        self.shift_axes = np.zeros((3, 3))
        for k in range(3):
            if self.axes[k]:
                self.shift_axes[k] = self.inc[k]
                self.shift_axes[k, k] = size[k]
        per = [k for k in range(3) if self.axes[k]]
        combos = [c for c in itertools.product((0, -1, 1), repeat=len(per))]   # zero shift first
        self.shifts = np.array([sum((n * self.shift_axes[k] for n, k in zip(c, per)), np.zeros(3))
                                for c in combos], dtype=np.float64)
        return lo, hi

    def check_size(self, h: float, file: str | None = None) -> None:
        """Each periodic length must exceed 4h (a pair then meets one image at most)."""
        for k in range(3):
            if self.axes[k] and self.shift_axes[k, k] <= 4.0 * h:
                raise DsphError(f"the periodic domain in {AXES[k]} ({self.shift_axes[k, k]:g} m) must be "
                                f"longer than 4h = {4.0 * h:g} m", file=file, element="periodic")


@njit(cache=True, parallel=True, error_model="numpy")
def wrap_positions(n0: int, n1: int, pos: np.ndarray, outcode: np.ndarray, mapmin: np.ndarray,
                   mapsize: np.ndarray, axes: np.ndarray, shift_axes: np.ndarray) -> None:
    """Wrap particles ``[n0, n1)`` that left through a periodic side by :math:`\\mp\\mathbf s_k`.

    A wrap whose increments carry the particle out of the domain on a non-periodic axis flags it
    OUTPOS, as UpdatePos would.
    """
    for p in prange(n0, n1):
        for k in range(3):
            if axes[k]:
                r = pos[p, k] - mapmin[k]
                sgn = 0.0
                if r < 0.0:
                    sgn = 1.0
                elif r >= mapsize[k]:
                    sgn = -1.0
                if sgn != 0.0:
                    for j in range(3):
                        pos[p, j] += sgn * shift_axes[k, j]
                    for j in range(3):
                        if not axes[j]:
                            rj = pos[p, j] - mapmin[j]
                            if rj < 0.0 or rj >= mapsize[j]:
                                outcode[p] = OUT_POS
