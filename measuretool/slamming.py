r"""Slamming coefficient and penetration for bodies entering water (pydsph extras of computeforces).

``-cs:rho:v:r[:L]`` adds

.. math::
    C_s = \frac{F_z}{\rho v^2 r}\ \text{(2-D, force per unit width)},\qquad
    C_s = \frac{F_z}{\rho v^2 r L}\ \text{(3-D, body length } L\text{)},

and the non-dimensional penetration :math:`vt/r` with :math:`t` counted from the contact time
:math:`t_0` (``-contact:t0``, or the time at which the body's lowest particle reaches the still
water level: the highest fluid particle of the first part, or ``-swl:z``). Both are the usual
water-entry scalings (von Karman / Wagner: :math:`C_s=\pi` at first contact of a 2-D cylinder),
computed by :mod:`dsph.slamming`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dsph.errors import DsphError
from dsph.slamming import slamming_coefficient, submergence
from dsph.toolargs import Option


@dataclass(frozen=True)
class Scaling:
    """Reference density [kg/m^3], entry speed [m/s], radius [m] and length [m] (3-D only)."""

    rho: float
    v: float
    r: float
    length: float | None = None

    @classmethod
    def parse(cls, opt: Option) -> "Scaling":
        """From ``-cs:rho:v:r[:L]``."""
        if len(opt.values) not in (3, 4):
            raise opt.fail("expected -cs:rho:v:r or -cs:rho:v:r:L")
        vals = [float(opt.number(i)) for i in range(len(opt.values))]
        if vals[0] <= 0 or vals[1] == 0 or vals[2] <= 0 or (len(vals) == 4 and vals[3] <= 0):
            raise opt.fail("expected rho > 0, v != 0, r > 0 (and L > 0)")
        return cls(vals[0], abs(vals[1]), vals[2], vals[3] if len(vals) == 4 else None)

    def cs(self, fz: np.ndarray, dim: int) -> np.ndarray:
        """Slamming coefficient of the vertical force ``fz`` (N/m in 2-D, N in 3-D)."""
        if dim == 3 and self.length is None:
            raise DsphError("a 3-D case needs the body length: -cs:rho:v:r:L", element="-cs")
        return slamming_coefficient(fz, self.rho, self.v, self.r, self.length if dim == 3 else 1.0)

    def penetration(self, t: np.ndarray, t0: float) -> np.ndarray:
        """:math:`v(t-t_0)/r`."""
        return submergence(t, t0, self.v, self.r)


def contact_time(times: np.ndarray, zlow: np.ndarray, swl: float, v: float) -> float:
    """Time at which the lowest body point reaches the still-water level ``swl``.

    Linear interpolation between the parts around the first crossing; when the body is already
    below ``swl`` at the first part, or never reaches it, extrapolate from the first or last
    part with the entry speed ``v``.
    """
    times, zlow = np.asarray(times, dtype=np.float64), np.asarray(zlow, dtype=np.float64)
    below = np.nonzero(zlow <= swl)[0]
    if len(below) == 0:
        return float(times[-1] + (zlow[-1] - swl) / v)
    k = int(below[0])
    if k == 0:
        return float(times[0] + (zlow[0] - swl) / v)
    t1, t2, z1, z2 = times[k - 1], times[k], zlow[k - 1], zlow[k]
    return float(t1 + (t2 - t1) * (z1 - swl) / (z1 - z2))
