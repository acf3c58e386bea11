r"""Moments of the fluid force on the selected boundary particles (ComputeForces ``-moment*``, spec §4.5).

The per-particle forces are those whose sum ComputeForces writes as ``ForceFluid``:
:math:`\mathbf F_i = m_i\,\mathbf a_i` (:func:`particle_forces`, float64, the same products
:func:`measuretool.forces.total_force` sums), :math:`\mathbf r_i` the particle positions.

Moment about the axis through :math:`\mathbf p_1` and :math:`\mathbf p_2`
(:math:`\mathbf u=(\mathbf p_2-\mathbf p_1)/|\mathbf p_2-\mathbf p_1|`):

.. math::
    M = \sum_i \big((\mathbf r_i-\mathbf p_1)\times\mathbf F_i\big)\cdot\mathbf u

(float64, per-particle terms summed in selection order; right-hand rule about :math:`\mathbf u`).
``-moment*_xyz:x:y:z`` gives the three moments about the axes through :math:`\mathbf p` parallel
to x, y and z, i.e. the components of :math:`\sum_i(\mathbf r_i-\mathbf p)\times\mathbf F_i`
(columns ``Moment_iMx/iMy/iMz`` or ``Moment_eMx/eMy/eMz``). In 2-D (x-z plane) only the y moment
is physical (``[Nm/m]``); the others are written as computed.

Extrinsic (``ex``, ``e``): the axis is fixed in space.
Intrinsic (``in``, ``i``; also the old ``-momentaxis``): the axis is fixed **to the selected body**.
Its points are given in the body's position at the first part processed and move with the
body's rigid motion: at each part the rotation :math:`R` and the centroid :math:`\mathbf c` of
the selected particles are fitted (least squares, by Idp, Kabsch; in 2-D the rotation about y;
:func:`dsph.rigidfit.fit_rigid_motion`)
so that :math:`\mathbf r_i \approx R(\mathbf r_i^0-\mathbf c^0)+\mathbf c`, and the axis becomes
:math:`\mathbf p_1 = R(\mathbf p_1^0-\mathbf c^0)+\mathbf c`, :math:`\mathbf u=R\mathbf u^0`.
For a fixed boundary (positions unchanged) :math:`R=I` exactly and intrinsic = extrinsic.
This meaning is pydsph's reading of the option names (the spec gives only the names): the real
tool's help text was not available.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dsph.errors import DsphError
from dsph.rigidfit import fit_rigid_motion
from dsph.toolargs import Option

MOMENT_OPTIONS = ("momentaxis", "momentaxisin", "momentaxisex", "momentin_xyz", "momentex_xyz")


@dataclass(frozen=True)
class MomentSpec:
    """One moment column: about the axis through ``point`` along the unit vector ``axis``."""

    name: str
    intrinsic: bool
    point: np.ndarray
    axis: np.ndarray


def _finite(opt: Option, values: list[float]) -> np.ndarray:
    a = np.array(values, dtype=np.float64)
    if not np.isfinite(a).all():
        raise opt.fail("expected finite numbers")
    return a


def parse_moment(opt: Option, count: int) -> list[MomentSpec]:
    """Moment columns of one ``-moment*`` option (``count`` = moments already defined, for names)."""
    name = opt.name
    intrinsic = name in ("momentaxis", "momentaxisin", "momentin_xyz")
    tag = "i" if intrinsic else "e"
    if name.endswith("_xyz"):
        p = _finite(opt, opt.numbers(3))
        return [MomentSpec(f"Moment_{tag}M{c}", intrinsic, p, np.eye(3)[k]) for k, c in enumerate("xyz")]
    nval = len(opt.values)
    if name == "momentaxis" and nval != 6:
        raise opt.fail("expected x1:y1:z1:x2:y2:z2 (6 values separated by ':')")
    if nval not in (6, 7):
        raise opt.fail("expected x1:y1:z1:x2:y2:z2[:name] (6 numbers and an optional name)")
    v = _finite(opt, [float(opt.number(i)) for i in range(6)])
    label = opt.values[6] if nval == 7 else f"Moment_{tag}Axis{count + 1}"
    if not label or any(ch in label for ch in " \t;,\"[]"):
        raise opt.fail("expected a name without spaces, ';', ',', '\"' or brackets")
    d = v[3:] - v[:3]
    length = math.sqrt(float(d @ d))
    if not length > 0:
        raise opt.fail("the two points of the axis coincide (zero-length axis)")
    return [MomentSpec(label, intrinsic, v[:3], d / length)]


def moment_columns(specs: list[MomentSpec], dim: int, sep: str) -> str:
    """Header cells ``<name> [Nm]`` (``[Nm/m]`` in 2-D), joined by ``sep``."""
    unit = "Nm/m" if dim == 2 else "Nm"
    return sep.join(f"{s.name} [{unit}]" for s in specs)


def particle_forces(ace: np.ndarray, mass: np.ndarray) -> np.ndarray:
    r""":math:`\mathbf F_i = m_i\mathbf a_i` in float64, shape (n, 3): the terms of ``ForceFluid``."""
    return np.asarray(ace, dtype=np.float64) * np.asarray(mass, dtype=np.float64)[:, None]


def axis_moment(pos: np.ndarray, force: np.ndarray, point: np.ndarray, axis: np.ndarray) -> float:
    r""":math:`\sum_i((\mathbf r_i-\mathbf p)\times\mathbf F_i)\cdot\mathbf u` in float64."""
    r = np.asarray(pos, dtype=np.float64) - np.asarray(point, dtype=np.float64)
    return float((np.cross(r, np.asarray(force, dtype=np.float64)) @ np.asarray(axis, np.float64)).sum())


class BodyFrame:
    """Rigid motion of the selected particles since the reference (first) part, by Idp."""

    def __init__(self, idp: np.ndarray, pos: np.ndarray, dim: int, tol: float):
        order = np.argsort(idp, kind="stable")
        self.idp = np.asarray(idp)[order]
        self.pos = np.asarray(pos, dtype=np.float64)[order]
        self.dim, self.tol = dim, tol

    def motion(self, idp: np.ndarray, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(R, c0, c): current position of a body point x0 is R (x0 - c0) + c."""
        idp = np.asarray(idp)
        k = np.searchsorted(self.idp, idp)
        k = np.minimum(k, len(self.idp) - 1)
        ok = self.idp[k] == idp
        need = 2 if self.dim == 2 else 3
        if int(ok.sum()) < need:
            raise DsphError("intrinsic moment: fewer than %d of the selected particles are in the first "
                            "part, the body motion is unknown" % need, element="-momentaxisin")
        a = self.pos[k[ok]]
        b = np.asarray(pos, dtype=np.float64)[ok]
        if np.array_equal(a, b):
            return np.eye(3), np.zeros(3), np.zeros(3)
        rot, c0, c = fit_rigid_motion(a, b, data2d=self.dim == 2)
        a0, b0 = a - c0, b - c
        resid = float(np.abs(a0 @ rot.T - b0).max())
        if resid > self.tol:
            raise DsphError(f"intrinsic moment: the selected particles do not move as one rigid body "
                            f"(fit residual {resid:.3g} m); select one body or use -momentaxisex",
                            element="-momentaxisin")
        return rot, c0, c


def part_moments(specs: list[MomentSpec], frame: BodyFrame | None, idp: np.ndarray, pos: np.ndarray,
                 force: np.ndarray) -> list[float]:
    """Value of every moment column for one part (per-particle forces ``force``)."""
    if not specs:
        return []
    rot = c0 = c = None
    if frame is not None and any(s.intrinsic for s in specs):
        rot, c0, c = frame.motion(idp, pos)
    out = []
    for s in specs:
        if s.intrinsic and rot is not None:
            point, axis = rot @ (s.point - c0) + c, rot @ s.axis
        else:
            point, axis = s.point, s.axis
        out.append(axis_moment(pos, force, point, axis))
    return out
