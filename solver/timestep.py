"""Variable time step (solver-numerics.md §3.4) and the reductions it needs [JSphCpu::DtVariable].

.. math:: \\Delta t_f=\\sqrt{h/|\\mathbf a|_{max}},\\qquad
          \\Delta t_{cv}=\\frac{h}{\\max(c_{s0},10v_{max})+h\\max_{ab}
          \\frac{\\mathbf v_{ab}\\cdot\\mathbf r_{ab}}{r^2+\\eta^2}},\\qquad
          \\Delta t=\\text{CFL}\\min(\\Delta t_f,\\Delta t_{cv})

:math:`|\\mathbf a|_{max}` excludes gravity (fluid+floating), :math:`v_{max}` is measured before
the interaction, the viscous term is the signed maximum over all passes (initial 0).  DtFixed
replaces the value; below DtMin the step is clamped and counted (no particle is flagged).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


#: The maxima are taken over this many fixed slices in parallel, then over the slices (a maximum
#: does not depend on the order, so neither on the thread count).
NSLICE = 64


@njit(cache=True, parallel=True, error_model="numpy")
def max_norm(v: np.ndarray, i0: int, i1: int) -> float:
    """max over rows ``i0..i1`` of the Euclidean norm of ``v`` (float32 squares, as DualSPHysics)."""
    part = np.zeros(NSLICE, dtype=np.float32)
    n = i1 - i0
    for k in prange(NSLICE):
        m = np.float32(0.0)
        for p in range(i0 + n * k // NSLICE, i0 + n * (k + 1) // NSLICE):
            s = v[p, 0] * v[p, 0] + v[p, 1] * v[p, 1] + v[p, 2] * v[p, 2]
            if s > m:
                m = s
        part[k] = m
    return math.sqrt(part.max())


@njit(cache=True, parallel=True, error_model="numpy")
def max_value(v: np.ndarray, i0: int, i1: int) -> float:
    """max(0, max v[i0:i1]) (signed maximum starting from 0)."""
    part = np.zeros(NSLICE, dtype=v.dtype)
    n = i1 - i0
    for k in prange(NSLICE):
        m = part[k]
        for p in range(i0 + n * k // NSLICE, i0 + n * (k + 1) // NSLICE):
            if v[p] > m:
                m = v[p]
        part[k] = m
    return part.max()


class TimeStep:
    """DtVariable with its DtMin counter.

    Parameters
    ----------
    h, cs0, cfl : smoothing length (float32 value), speed of sound, CFL number.
    dtmin : minimum step; dtfixed : fixed step (0 = variable).
    """

    def __init__(self, h: float, cs0: float, cfl: float, dtmin: float, dtfixed: float = 0.0):
        self.h = float(h)
        self.cs0 = float(cs0)
        self.cfl = float(cfl)
        self.dtmin = float(dtmin)
        self.dtfixed = float(dtfixed)
        self.dtmodif = 0

    def compute(self, acemax: float, velmax: float, viscdtmax: float) -> float:
        """New dt from the maxima of the last interaction; raises FloatingPointError on NaN/inf."""
        if not (math.isfinite(acemax) and math.isfinite(velmax) and math.isfinite(viscdtmax)):
            raise FloatingPointError(f"acemax={acemax}, velmax={velmax}, viscdtmax={viscdtmax}")
        dt1 = math.sqrt(self.h / acemax) if acemax else math.inf
        dt2 = self.h / (max(self.cs0, velmax * 10.0) + self.h * viscdtmax)
        dt = self.cfl * min(dt1, dt2)
        if self.dtfixed:
            dt = self.dtfixed
        if not math.isfinite(dt) or dt != dt:
            raise FloatingPointError(f"time step is {dt} (acemax={acemax}, velmax={velmax}, "
                                     f"viscdtmax={viscdtmax})")
        if dt < self.dtmin:
            dt = self.dtmin
            self.dtmodif += 1
        return dt
