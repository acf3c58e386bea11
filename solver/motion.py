"""Forced motion of moving boundaries: the ``<motion>`` section of Case.xml.

What DualSPHysics does (spec ``solver-numerics.md`` §5, ``gencase-xml.md`` §7,
``bi4-and-tools.md`` §3.5; classes JMotion / JMotionObj / JMotionMovActive / JMotionPos,
JDsMotion::ProcesTime, JSphCpu::MoveLinBound / MoveMatBound):

* The motion tree holds objects (``<objreal ref=k>`` moves the k-th moving block, ``<obj>`` is a
  virtual parent), each with movements (``id``, ``duration``, ``next``) and events
  (``<begin mov start [finish]>``).  ``duration``, ``start`` and ``finish`` are read as
  **float32** (JXml::GetAttributeFloat), every other number as double.
* :meth:`MotionSystem.step` ``(t, dt)`` is ``JMotion::ProcesTimeSimple``: events with
  ``start < t+dt`` become active movements; each active movement consumes its share of
  ``[t, t+dt]`` (its start and finish are honoured inside the step and a linked ``next``
  movement consumes the rest); a negative duration is a "flash" movement applied at once.
  The displacement of an object is a translation ("linear") while only translations were
  applied, otherwise a 4x4 matrix.  A child object applies its parent's motion after its own
  (``ModPos * ParentModPos``) and its axes are carried by the parent's motion first.
* Angles are kept in degrees internally (radians inputs are converted), sinusoidal phases in
  radians.  Rotation matrices follow JMatrix4d::MatrixRot (translate, align the axis with z,
  rotate, undo), so a positive angle turns clockwise when looking from ``axisp2`` to ``axisp1``.
* Linear velocity given to particles = displacement / dt (cast to float32, y zeroed in 2-D);
  matrix motion: each particle gets ``(M x - x) / dt`` (:func:`move_particles`).

The solver calls, once per step, ``steps = motion.step(t, dt)`` with the step's dt at the start
of the step (Symplectic: ``SymplecticDtPre``; Verlet: right after DtVariable), and after the
whole step, for each returned :class:`MotionStep`, ``move_particles(step, pos, dt, data2d)``
on the positions of that block (ids ``begin..begin+count`` of the moving block whose mkbound
is ``step.mk``), storing the returned positions and velocities.  Blocks not returned are not
moving during this step (their velocity stays 0, as the integrators left it).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree

from dsph.errors import DsphError

TORAD = math.pi / 180.0
TODEG = 180.0 / math.pi
TWOPI = math.pi + math.pi

#: Most linked movements one step may run through (a loop of zero durations would never end).
_MAX_LINKS = 100000

_MOTION_TAGS = ("wait", "mvrect", "mvrectace", "mvrot", "mvrotace", "mvcir", "mvcirace",
                "mvrectsinu", "mvrotsinu", "mvcirsinu", "mvpredef", "mvfile", "mvrectfile",
                "mvrotfile", "mvnull")


@dataclass(frozen=True)
class MotionStep:
    """Movement of one moving block over ``[t, t+dt]``.

    Attributes
    ----------
    mk : mkbound of the moving block.
    linear : True for a pure translation (apply ``displacement``), False for ``matrix``.
    displacement : (3,) float64 translation (linear motion; zeros otherwise).
    matrix : (4, 4) float64 transformation of points (the translation matrix for linear motion).
    velocity : (3,) float32 velocity of every particle for linear motion (zeros otherwise:
        matrix motion gives each particle its own velocity, see :func:`move_particles`).
    """

    mk: int
    linear: bool
    displacement: np.ndarray
    matrix: np.ndarray
    velocity: np.ndarray


def move_particles(step: MotionStep, pos: np.ndarray, dt: float, data2d: bool
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Apply one block's motion to its particles (JSphCpu::MoveLinBound / MoveMatBound, spec §5).

    Linear: :math:`x' = x + \\Delta x`, :math:`v = \\mathrm{float}(\\Delta x/\\Delta t)`.
    Matrix: :math:`x_2 = M x` (2-D keeps y), :math:`x' = x + (x_2 - x)`,
    :math:`v = \\mathrm{float}((x_2 - x)/\\Delta t)`.

    Parameters
    ----------
    step : the block's :class:`MotionStep`.
    pos : (n, 3) float64 positions of the block at the start of the step.
    dt : step length used in :meth:`MotionSystem.step`.
    data2d : 2-D case (y is kept).

    Returns
    -------
    (new positions (n, 3) float64, velocities (n, 3) float32)
    """
    pos = np.asarray(pos, dtype=np.float64)
    if step.linear:
        vel = np.broadcast_to(step.velocity.astype(np.float32), pos.shape).copy()
        return pos + step.displacement, vel
    m = step.matrix
    ps2 = pos @ m[:3, :3].T + m[:3, 3]
    if data2d:
        ps2[:, 1] = pos[:, 1]
    d = ps2 - pos
    return pos + d, (d / dt).astype(np.float32)


def reference_particles(idp: np.ndarray, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Three reference particles of one moving or floating body, for PartMotionRef.ibi4 (spec §2.7).

    As JComputeMotionRef::ComputeRefPoints: the particles closest to the 8 corners of the body's
    bounding box (corner order x-y-z min..max as in the C++ loop, first particle in id order on
    ties, repeats dropped); then the one furthest from the first goes second, and the one
    furthest from the line through those two goes third.

    Parameters
    ----------
    idp : (n,) ids of the body's particles, ascending.
    pos : (n, 3) float64 positions at the start of the run.

    Returns
    -------
    (ids (k,), positions (k, 3), distances from the first x 1.1 (k,)), k = min(3, distinct).
    """
    pmin, pmax = pos.min(axis=0), pos.max(axis=0)
    corners = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    sel: list[int] = []
    for c in corners:
        pm = np.where(np.array(c, dtype=bool), pmax, pmin)
        i = int(np.argmin(np.sqrt(np.sum((pos - pm) ** 2, axis=1))))   # first minimum
        if i not in sel:
            sel.append(i)
    if len(sel) > 1:
        d = [np.linalg.norm(pos[j] - pos[sel[0]]) for j in sel[1:]]
        k = 1 + int(np.argmax(d))
        sel[1], sel[k] = sel[k], sel[1]
    if len(sel) > 2:
        a, b = pos[sel[0]], pos[sel[1]]
        ab = (b - a) / np.linalg.norm(b - a)
        d = [np.linalg.norm(np.cross(pos[j] - a, ab)) for j in sel[2:]]
        k = 2 + int(np.argmax(d))
        sel[2], sel[k] = sel[k], sel[2]
    sel = sel[:3]
    ps = pos[sel]
    return idp[sel], ps, np.sqrt(np.sum((ps - ps[0]) ** 2, axis=1)) * 1.1


# ----------------------------------------------------------------------------------------------
# 4x4 transformations (JMatrix4d): points are columns, ``a @ b`` applies b first.

def _translation(d: np.ndarray) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = d
    return m


def rotation_matrix(ang_deg: float, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """Rotation by ``ang_deg`` degrees about the axis ``p1 -> p2`` (JMatrix4d::MatrixRot).

    Built as ``T(p1) Rx Ry Rz Ry^-1 Rx^-1 T(-p1)``, with Rx/Ry aligning the axis with z and
    ``Rz = [[c, s], [-s, c]]``.  A positive angle is a right-hand rotation about the direction
    ``p2 -> p1`` (clockwise seen from ``p2`` towards ``p1``; axis +y in 2-D: +x turns to +z).
    The product order is that of the C++ code so results agree to the last bit.
    """
    rad = ang_deg * TORAD
    v = np.asarray(p2, dtype=np.float64) - np.asarray(p1, dtype=np.float64)
    ln = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    l1 = math.sqrt(v[1] * v[1] + v[2] * v[2])
    rx = np.eye(4)
    rxm1 = np.eye(4)
    if l1 == 0:
        rx[1, 1], rx[1, 2], rx[2, 1], rx[2, 2] = 0.0, 1.0, -1.0, 0.0
        rxm1[1, 1], rxm1[1, 2], rxm1[2, 1], rxm1[2, 2] = 0.0, -1.0, 1.0, 0.0
    else:
        rx[1, 1], rx[1, 2], rx[2, 1], rx[2, 2] = v[2] / l1, v[1] / l1, -v[1] / l1, v[2] / l1
        rxm1[1, 1], rxm1[1, 2], rxm1[2, 1], rxm1[2, 2] = v[2] / l1, -v[1] / l1, v[1] / l1, v[2] / l1
    ry = np.eye(4)
    ry[0, 0], ry[0, 2], ry[2, 0], ry[2, 2] = l1 / ln, v[0] / ln, -v[0] / ln, l1 / ln
    rym1 = np.eye(4)
    rym1[0, 0], rym1[0, 2], rym1[2, 0], rym1[2, 2] = l1 / ln, -v[0] / ln, v[0] / ln, l1 / ln
    cs, sn = math.cos(rad), math.sin(rad)
    rz = np.eye(4)
    rz[0, 0], rz[0, 1], rz[1, 0], rz[1, 1] = cs, sn, -sn, cs
    t = _translation(p1)
    for m in (rx, ry, rz, rym1, rxm1, _translation(-np.asarray(p1, dtype=np.float64))):
        t = t @ m
    return t


class _ModPos:
    """Accumulated displacement of an object in one step (JMotionPos): translation or matrix."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.simple = True
        self.disp = np.zeros(3)
        self.mat = np.eye(4)

    def copy_from(self, other: "_ModPos") -> None:
        self.simple, self.disp, self.mat = other.simple, other.disp.copy(), other.mat.copy()

    def to_matrix(self) -> None:
        if self.simple:
            self.mat = _translation(self.disp)
            self.simple = False

    def move(self, d: np.ndarray) -> None:
        if self.simple:
            self.disp = self.disp + d
        else:
            self.mat = self.mat @ _translation(d)

    def rotate(self, ang_deg: float, p1: np.ndarray, p2: np.ndarray) -> None:
        self.to_matrix()
        self.mat = self.mat @ rotation_matrix(ang_deg, p1, p2)

    def move_mix(self, parent: "_ModPos") -> None:
        if self.simple and not parent.simple:
            self.to_matrix()
        if parent.simple:
            self.move(parent.disp)
        else:
            self.mat = self.mat @ parent.mat

    def point(self, p: np.ndarray) -> np.ndarray:
        return p + self.disp if self.simple else self.mat[:3, :3] @ p + self.mat[:3, 3]


# ----------------------------------------------------------------------------------------------
# Definitions read from XML

class _Axis:
    """Axis (or, with p1 == p2, a reference point) carried along by a parent's motion."""

    def __init__(self, p1: np.ndarray, p2: np.ndarray):
        self.p1 = np.array(p1, dtype=np.float64)
        self.p2 = np.array(p2, dtype=np.float64)


@dataclass
class _Mov:
    """One movement definition (JMotionMov*)."""

    kind: str
    id: int
    next_id: int
    time: float
    vel: np.ndarray = field(default_factory=lambda: np.zeros(3))   # m/s (rect) or deg/s in [0]
    ace: np.ndarray = field(default_factory=lambda: np.zeros(3))   # m/s^2 or deg/s^2 in [0]
    prev: bool = False          # velini / phase absent: continue from the previous movement
    freq: np.ndarray = field(default_factory=lambda: np.zeros(3))
    ampl: np.ndarray = field(default_factory=lambda: np.zeros(3))
    phase: np.ndarray = field(default_factory=lambda: np.zeros(3))  # radians
    axis: _Axis | None = None
    ref: _Axis | None = None
    times: np.ndarray | None = None   # file movements
    values: np.ndarray | None = None  # (n, 3) positions or (n,) angles in degrees
    fields: tuple[bool, bool, bool] = (True, True, True)
    next: "_Mov | None" = None


class _Active:
    """A running movement chain (JMotionMovActive)."""

    def __init__(self, start: float, event_finish: float, mov: _Mov):
        self.event_finish = event_finish
        self.start = start
        self.dead = False
        self._enter(mov)
        self.configure()

    def _enter(self, mov: _Mov) -> None:
        self.mov = mov
        self.flash = mov.time < 0
        self.finish = self.start if self.flash else self.start + mov.time
        if 0 <= self.event_finish < self.finish:
            self.finish = self.event_finish

    def configure(self) -> None:
        m = self.mov
        self.vel = m.vel.copy() if m.kind in ("mvrect", "mvrectace") else np.zeros(3)
        self.velang = m.vel[0] if m.kind in ("mvrot", "mvrotace", "mvcir", "mvcirace") else 0.0
        self.phase = m.phase.copy() if m.kind == "mvrectsinu" else np.zeros(3)
        self.phaseuni = m.phase[0] if m.kind in ("mvrotsinu", "mvcirsinu") else 0.0
        self.df_index = 0
        if m.times is not None:
            self.df_last = m.values[0].copy() if m.values.ndim == 2 else float(m.values[0])

    def next_mov(self) -> None:
        """Go on with the linked movement, keeping velocity/phase when it continues them."""
        if not self.flash:
            self.start += self.mov.time
        vel, velang, phase, phaseuni = self.vel, self.velang, self.phase, self.phaseuni
        self._enter(self.mov.next)
        self.configure()
        if self.mov.prev:
            if self.mov.kind == "mvrectace":
                self.vel = vel
            elif self.mov.kind in ("mvrotace", "mvcirace"):
                self.velang = velang
            elif self.mov.kind == "mvrectsinu":
                self.phase = phase
            elif self.mov.kind in ("mvrotsinu", "mvcirsinu"):
                self.phaseuni = phaseuni

    def file_value(self, t: float):
        """Value of the file table at time t: linear interpolation, last value past the end."""
        times, values = self.mov.times, self.mov.values
        idx = max(self.df_index, int(np.searchsorted(times, t, side="left")))
        self.df_index = idx
        if idx >= len(times):
            return values[-1].copy() if values.ndim == 2 else float(values[-1])
        if idx == 0:
            return values[0].copy() if values.ndim == 2 else float(values[0])
        f = (t - times[idx - 1]) / (times[idx] - times[idx - 1])
        v = values[idx - 1] + f * (values[idx] - values[idx - 1])
        if values.ndim == 2:
            return np.where(self.mov.fields, v, 0.0)
        return float(v)


class _Obj:
    """A motion object (JMotionObj): real (ref >= 0) or virtual parent (ref = -1)."""

    def __init__(self, ref: int, parent: "_Obj | None"):
        self.ref = ref
        self.parent = parent
        self.children: list[_Obj] = []
        self.movs: dict[int, _Mov] = {}
        self.axes: list[_Axis] = []
        self.active_movs: list[_Active] = []
        self.active = False
        self.moving = False
        self.modpos = _ModPos()

    def begin(self, start: float, finish: float, mov: _Mov) -> None:
        self.active_movs.append(_Active(start, finish, mov))
        obj = self
        while obj is not None and not obj.active:
            obj.active = True
            obj = obj.parent

    def proces(self, t: float, dt: float, moved: list["_Obj"]) -> bool:
        """Displacement over [t, t+dt] (JMotionObj::ProcesTime); True while anything is active."""
        self.active = True
        modif = False
        if self.parent is not None and self.parent.moving:
            for ax in self.axes:
                ax.p1 = self.parent.modpos.point(ax.p1)
                ax.p2 = self.parent.modpos.point(ax.p2)
        if self.active_movs:
            tfin = t + dt
            self.modpos.reset()
            kept = []
            for am in self.active_movs:
                if am.dead:
                    continue
                kept.append(am)
                modif |= self._run_active(am, t, dt, tfin)
            self.active_movs = kept
        if self.parent is not None and self.parent.moving:
            if modif:
                self.modpos.move_mix(self.parent.modpos)
            else:
                self.modpos.copy_from(self.parent.modpos)
            modif = True
        if modif:
            if self.ref >= 0:
                moved.append(self)
            self.moving = True
        elif self.moving:
            self.moving = False
        elif not self.active_movs:
            self.active = False
        for child in self.children:
            self.active |= child.proces(t, dt, moved)
        return self.active

    def _run_active(self, am: _Active, t: float, dt: float, tfin: float) -> bool:
        modif = False
        dt2, t2 = dt, t
        for _ in range(_MAX_LINKS):
            mov = am.mov
            dtmov = am.finish - t2 if tfin > am.finish else dt2
            dtover = dt2 - dtmov
            if t2 < am.start:
                dtmov -= am.start - t2
            if dtmov > 0 or am.flash:
                modif |= self._apply(am, mov, -mov.time if am.flash else dtmov, t)
            if (dtover > 0 or dtmov == 0) and mov.next is not None:
                am.next_mov()
                dt2 = dtover
                t2 = am.start
                if t2 <= am.finish or am.flash:
                    continue
            break
        else:
            raise DsphError(f"the chain of movements from id={am.mov.id} never ends within one step "
                            "(a loop of zero or negative durations?)", element="<motion>")
        if tfin > am.finish:
            am.dead = True
        return modif

    def _apply(self, am: _Active, mov: _Mov, tm: float, t: float) -> bool:
        """Add the displacement of movement ``mov`` over a time ``tm`` to this step's motion."""
        mp = self.modpos
        k = mov.kind
        if k == "mvrect":
            mp.move(mov.vel * tm)
        elif k == "mvrectace":
            at = mov.ace * tm
            mp.move(am.vel * tm + 0.5 * at * tm)
            am.vel = am.vel + at
        elif k == "mvrot":
            mp.rotate(mov.vel[0] * tm, mov.axis.p1, mov.axis.p2)
        elif k == "mvrotace":
            at = mov.ace[0] * tm
            mp.rotate(am.velang * tm + 0.5 * at * tm, mov.axis.p1, mov.axis.p2)
            am.velang += at
        elif k in ("mvcir", "mvcirace", "mvcirsinu"):
            if k == "mvcir":
                ang = mov.vel[0] * tm
            elif k == "mvcirace":
                at = mov.ace[0] * tm
                ang = am.velang * tm + 0.5 * at * tm
                am.velang += at
            else:
                ang, am.phaseuni = _sinu_step(mov.ampl[0], am.phaseuni, mov.freq[0], tm)
            m = rotation_matrix(ang, mov.axis.p1, mov.axis.p2)
            p2 = m[:3, :3] @ mov.ref.p1 + m[:3, 3]
            mp.move(p2 - mov.ref.p1)
            mov.ref.p1 = p2
            mov.ref.p2 = p2.copy()
        elif k == "mvrectsinu":
            d = np.zeros(3)
            for i in range(3):
                if mov.ampl[i]:
                    d[i], am.phase[i] = _sinu_step(mov.ampl[i], am.phase[i], mov.freq[i], tm)
            mp.move(d)
        elif k == "mvrotsinu":
            ang, am.phaseuni = _sinu_step(mov.ampl[0], am.phaseuni, mov.freq[0], tm)
            mp.rotate(ang, mov.axis.p1, mov.axis.p2)
        elif k in ("mvrectfile", "mvrotfile"):
            tt = max(t - am.start, 0.0) + mov.times[0] + tm
            new = am.file_value(tt)
            if k == "mvrectfile":
                mp.move(new - am.df_last)
            else:
                mp.rotate(new - am.df_last, mov.axis.p1, mov.axis.p2)
            am.df_last = new
        else:          # wait, mvnull: time passes, nothing moves
            return False
        return True


def _sinu_step(ampl: float, phase: float, freq: float, tm: float) -> tuple[float, float]:
    """Change of ``ampl sin(phase)`` when the phase advances by ``2 pi freq tm``."""
    a0 = ampl * math.sin(phase)
    phase = phase + freq * TWOPI * tm
    return ampl * math.sin(phase) - a0, phase


# ----------------------------------------------------------------------------------------------
# XML reading

class _Reader:
    """Reads the ``<motion>`` tree with file/line in every error."""

    def __init__(self, file: str, dirdata: Path):
        self.file = file
        self.dirdata = dirdata
        self.events: list[tuple[float, float, _Obj, _Mov]] = []

    def fail(self, el: etree._Element, what: str) -> DsphError:
        return DsphError(what, self.file, el.sourceline, f"<{el.tag}>")

    def attr(self, el: etree._Element, name: str, default: str | None = None) -> str:
        v = el.get(name)
        if v is None:
            if default is None:
                raise self.fail(el, f"attribute '{name}' is missing")
            return default
        return v

    def num(self, el: etree._Element, name: str, default: float | None = None) -> float:
        v = self.attr(el, name, None if default is None else repr(default))
        try:
            return float(v)
        except ValueError:
            raise self.fail(el, f"attribute '{name}' must be a number, not '{v}'") from None

    def f32(self, el: etree._Element, name: str, default: float | None = None) -> float:
        # JXml::GetAttributeFloat: these times are float32 in DualSPHysics.
        return float(np.float32(self.num(el, name, default)))

    def integer(self, el: etree._Element, name: str, default: int | None = None) -> int:
        v = self.attr(el, name, None if default is None else str(default))
        try:
            return int(v)
        except ValueError:
            raise self.fail(el, f"attribute '{name}' must be an integer, not '{v}'") from None

    def child(self, el: etree._Element, tag: str) -> etree._Element:
        c = el.find(tag)
        if c is None:
            raise self.fail(el, f"child element <{tag}> is missing")
        return c

    def vec(self, el: etree._Element, tag: str) -> np.ndarray:
        c = self.child(el, tag)
        return np.array([self.num(c, "x"), self.num(c, "y"), self.num(c, "z")])

    def scalar(self, el: etree._Element, tag: str, attr: str) -> float:
        return self.num(self.child(el, tag), attr)

    def objects(self, node: etree._Element, parent: _Obj | None, out: list[_Obj]) -> None:
        """Objects, movements and events under ``node`` (JMotion::ReadXml)."""
        for el in node:
            if not isinstance(el.tag, str) or el.tag.startswith("_"):
                continue
            if el.tag in ("obj", "objreal"):
                ref = self.integer(el, "ref") if el.tag == "objreal" else -1
                obj = _Obj(ref, parent)
                (parent.children if parent is not None else out).append(obj)
                self.objects(el, obj, out)
            elif el.tag in _MOTION_TAGS and parent is not None:
                mov = self.movement(el, parent)
                if mov.id in parent.movs:
                    raise self.fail(el, f"movement id={mov.id} already exists in this object")
                if mov.id <= 0:
                    raise self.fail(el, "movement id must be greater than zero")
                parent.movs[mov.id] = mov
            elif el.tag != "begin" or parent is None:
                raise self.fail(el, "unknown motion element (expected obj, objreal, begin, wait, mvrect, "
                                    "mvrectace, mvrot, mvrotace, mvcir, mvcirace, mvrectsinu, mvrotsinu, "
                                    "mvcirsinu, mvrectfile, mvrotfile or mvnull)")
        if parent is None:
            return
        for mov in parent.movs.values():
            if mov.next_id:
                if mov.next_id not in parent.movs:
                    raise DsphError(f"movement id={mov.id} refers to a missing movement next={mov.next_id}",
                                    self.file, node.sourceline, f"<{node.tag}>")
                mov.next = parent.movs[mov.next_id]
        for el in node.findall("begin"):
            mid = self.integer(el, "mov")
            if mid not in parent.movs:
                raise self.fail(el, f"movement mov={mid} does not exist in this object")
            self.events.append((self.f32(el, "start"), self.f32(el, "finish", -1.0), parent,
                                parent.movs[mid]))

    def axis(self, el: etree._Element, obj: _Obj) -> _Axis:
        p1, p2 = self.vec(el, "axisp1"), self.vec(el, "axisp2")
        if np.array_equal(p1, p2):
            raise self.fail(el, "axisp1 and axisp2 must be different points")
        ax = _Axis(p1, p2)
        obj.axes.append(ax)
        return ax

    def movement(self, el: etree._Element, obj: _Obj) -> _Mov:
        kind = {"mvpredef": "mvrectfile", "mvfile": "mvrectfile"}.get(el.tag, el.tag)
        mid = self.integer(el, "id")
        if kind == "mvnull":
            return _Mov(kind, mid, 0, 0.0)
        mov = _Mov(kind, mid, self.integer(el, "next", 0), self.f32(el, "duration"))
        units = self.attr(el, "anglesunits", "degrees")
        if units not in ("degrees", "radians"):
            raise self.fail(el, f"anglesunits must be 'degrees' or 'radians', not '{units}'")
        deg = 1.0 if units == "degrees" else TODEG      # angles kept in degrees
        rad = TORAD if units == "degrees" else 1.0      # phases kept in radians
        if kind == "wait" and mov.time < 0:
            raise self.fail(el, "a wait cannot have a negative duration")
        if kind == "mvrect":
            mov.vel = self.vec(el, "vel")
        elif kind == "mvrectace":
            mov.ace = self.vec(el, "ace")
            mov.prev = el.find("velini") is None
            if not mov.prev:
                mov.vel = self.vec(el, "velini")
        elif kind in ("mvrot", "mvcir"):
            mov.axis = self.axis(el, obj)
            mov.vel[0] = self.scalar(el, "vel", "ang") * deg
        elif kind in ("mvrotace", "mvcirace"):
            mov.axis = self.axis(el, obj)
            mov.ace[0] = self.scalar(el, "ace", "ang") * deg
            mov.prev = el.find("velini") is None
            if not mov.prev:
                mov.vel[0] = self.scalar(el, "velini", "ang") * deg
        elif kind == "mvrectsinu":
            mov.freq, mov.ampl = self.vec(el, "freq"), self.vec(el, "ampl")
            mov.prev = el.find("phase") is None
            if not mov.prev:
                mov.phase = self.vec(el, "phase") * rad
        elif kind in ("mvrotsinu", "mvcirsinu"):
            mov.axis = self.axis(el, obj)
            mov.freq[0] = self.scalar(el, "freq", "v")
            mov.ampl[0] = self.scalar(el, "ampl", "v") * deg
            mov.prev = el.find("phase") is None
            if not mov.prev:
                mov.phase[0] = self.scalar(el, "phase", "v") * rad
        elif kind == "mvrectfile":
            self.rect_file(el, mov)
        elif kind == "mvrotfile":
            mov.axis = self.axis(el, obj)
            f = self.child(el, "file")
            mov.times, ang = self.table(f, self.attr(f, "name"), 2, (0, 1))
            mov.values = ang[:, 0] * deg
        if kind in ("mvcir", "mvcirace", "mvcirsinu"):
            p = self.vec(el, "ref")
            mov.ref = _Axis(p, p)       # a reference point, carried by parent motions
            obj.axes.append(mov.ref)
        return mov

    def rect_file(self, el: etree._Element, mov: _Mov) -> None:
        f = self.child(el, "file")
        nf = self.integer(f, "fields")
        ft = self.integer(f, "fieldtime")
        fx, fy, fz = (self.integer(f, n, -1) for n in ("fieldx", "fieldy", "fieldz"))
        if not 0 <= ft < nf:
            raise self.fail(f, f"fieldtime={ft} must be a column 0..fields-1")
        if max(fx, fy, fz) < 0:
            raise self.fail(f, "at least one of fieldx, fieldy, fieldz is needed")
        if max(fx, fy, fz) >= nf:
            raise self.fail(f, "fieldx/fieldy/fieldz must be columns 0..fields-1")
        cols = (ft,) + tuple(c for c in (fx, fy, fz))
        mov.times, xyz = self.table(f, self.attr(f, "name"), nf, cols)
        mov.fields = (fx >= 0, fy >= 0, fz >= 0)
        mov.values = np.where(mov.fields, xyz, 0.0)

    def table(self, el: etree._Element, name: str, nfields: int, cols: tuple[int, ...]
              ) -> tuple[np.ndarray, np.ndarray]:
        """Read a motion data file: ``nfields`` numbers per line (separators space, tab, ``,``,
        ``;``; ``#`` comment lines skipped); returns the time column and the other ``cols``
        (columns < 0 give zeros).  A name without folder is relative to the case folder."""
        path = Path(name)
        if "/" not in name and "\\" not in name:
            path = self.dirdata / name
        try:
            lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
        except OSError as e:
            raise self.fail(el, f"cannot read motion file '{path}': {e.strerror}") from None
        rows = []
        for n, line in enumerate(lines, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            parts = s.replace(";", " ").replace(",", " ").split()
            try:
                vals = [float(v) for v in parts[:nfields]]
            except ValueError:
                raise DsphError(f"expected {nfields} numbers per line", path, n, f"<{el.tag}>") from None
            if len(vals) < nfields:
                raise DsphError(f"expected {nfields} numbers per line", path, n, f"<{el.tag}>")
            rows.append(vals)
        if len(rows) < 2:
            raise self.fail(el, f"motion file '{path}' needs at least two rows")
        data = np.array(rows)
        out = np.column_stack([data[:, c] if c >= 0 else np.zeros(len(data)) for c in cols[1:]])
        return data[:, cols[0]], out


# ----------------------------------------------------------------------------------------------

class MotionSystem:
    """Every moving block's forced motion, stepped in time like JMotion::ProcesTimeSimple.

    Parameters
    ----------
    objects : top-level motion objects.
    events : (start, finish, object, movement) of every ``<begin>``.
    refs : mkbound of the moving block of each ``ref`` (index = ref).
    data2d : 2-D case (y of linear motion zeroed).
    """

    def __init__(self, objects: list[_Obj], events: list, refs: list[int], data2d: bool):
        self._objs = objects
        # Latest start first, popped from the end (JMotion::Prepare sorts by start).
        self._events = sorted(events, key=lambda e: e[0], reverse=True)
        self._refs = refs
        self._data2d = data2d
        self._active = False
        self._time = 0.0

    # -- construction ------------------------------------------------------------------------
    @classmethod
    def from_xml(cls, motion: etree._Element | None, moving: list[tuple[int, int]], data2d: bool,
                 file: str | Path = "Case.xml", dirdata: str | Path | None = None) -> "MotionSystem":
        """Build from the ``<motion>`` element and the moving blocks.

        Parameters
        ----------
        motion : the ``<execution><motion>`` element (None when absent).
        moving : ``(mkbound, refmotion)`` of every ``<moving>`` block, in block order.
        data2d : 2-D case.
        file : file name used in error messages.
        dirdata : folder for motion data files (default: the folder of ``file``).
        """
        file = str(file)
        rd = _Reader(file, Path(dirdata) if dirdata is not None else Path(file).parent)
        objs: list[_Obj] = []
        if motion is not None:
            rd.objects(motion, None, objs)
        refs: list[int] = []

        def collect(o: _Obj) -> None:
            if o.ref >= 0:
                if o.ref in refs:
                    raise DsphError(f"two objects use ref={o.ref}", file, None, "<objreal>")
                refs.append(o.ref)
            for c in o.children:
                collect(c)

        for o in objs:
            collect(o)
        where = motion.sourceline if motion is not None else None
        if sorted(refs) != list(range(len(refs))):
            raise DsphError(f"objreal refs {sorted(refs)} are not consecutive from 0", file, where,
                            "<motion>")
        if len(refs) != len(moving):
            raise DsphError(f"{len(moving)} moving blocks but {len(refs)} objreal objects in <motion>",
                            file, where, "<motion>")
        by_ref = {ref: mk for mk, ref in moving}
        if sorted(by_ref) != list(range(len(moving))):
            raise DsphError("refmotion of the moving blocks must be 0..n-1", file, where, "<moving>")
        return cls(objs, rd.events, [by_ref[r] for r in range(len(moving))], data2d)

    @classmethod
    def from_case_file(cls, path: str | Path) -> "MotionSystem":
        """Build from a Case.xml file (reads only ``<motion>``, ``<moving>`` and ``<data2d>``)."""
        path = Path(path)
        parser = etree.XMLParser(resolve_entities=False, no_network=True)
        try:
            root = etree.parse(str(path), parser).getroot()
        except etree.XMLSyntaxError as e:
            raise DsphError(f"not well-formed XML: {e.msg}", path, e.lineno) from None
        return cls.from_case_root(root, path)

    @classmethod
    def from_case_root(cls, root: etree._Element, path: str | Path) -> "MotionSystem":
        """Build from the parsed root ``<case>`` element of Case.xml."""
        rd = _Reader(str(path), Path(path).parent)
        moving = [(rd.integer(b, "mkbound"), rd.integer(b, "refmotion"))
                  for b in root.findall("execution/particles/moving")]
        d2 = root.find("execution/constants/data2d")
        data2d = d2 is not None and d2.get("value", "false").strip().lower() in ("true", "1")
        return cls.from_xml(root.find("execution/motion"), moving, data2d, path)

    @classmethod
    def from_case(cls, case) -> "MotionSystem":
        """Build from a :class:`dsph.casexml.CaseXml` (its ``motion`` element and moving blocks)."""
        file = case.file or "Case.xml"
        moving = [(b.mktype, b.refmotion) for b in case.blocks_of("moving")]
        return cls.from_xml(case.motion, moving, case.constants.data2d, file)

    # -- stepping ----------------------------------------------------------------------------
    @property
    def mkbounds(self) -> list[int]:
        """mkbound of every moving block, by ref."""
        return list(self._refs)

    def step(self, t: float, dt: float) -> list[MotionStep]:
        """Motion of every moving block over ``[t, t+dt]`` (JDsMotion::ProcesTime, simple mode).

        Calls must come in time order without gaps or overlaps (``t`` = previous ``t+dt``).
        Returns one :class:`MotionStep` per block that moves during the interval, by ref.
        """
        if t < self._time:
            raise DsphError(f"motion asked for t={t!r} after it reached t={self._time!r}")
        self._time = t + dt
        while self._events and self._events[-1][0] < t + dt:
            start, finish, obj, mov = self._events.pop()
            obj.begin(start, finish, mov)
            self._active = True
        moved: list[_Obj] = []
        if self._active:
            self._active = False
            for o in self._objs:
                if o.active:
                    self._active |= o.proces(t, dt, moved)
        out = []
        for o in sorted(moved, key=lambda o: o.ref):
            mk = self._refs[o.ref]
            if o.modpos.simple:
                d = o.modpos.disp.copy()
                v = d / dt
                if self._data2d:
                    d[1] = v[1] = 0.0
                out.append(MotionStep(mk, True, d, _translation(d), v.astype(np.float32)))
            else:
                out.append(MotionStep(mk, False, np.zeros(3), o.modpos.mat.copy(),
                                      np.zeros(3, dtype=np.float32)))
        return out
