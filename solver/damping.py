"""Damping zones of ``<special><damping>``: the fluid velocity is reduced in zones near the tank
ends, so that the waves a body radiates are absorbed before they come back off the walls
(DualSPHysics 5.4 ``JDsDamping``, format ``doc/xml_format/_FmtXML_Damping.xml``).

Every zone reduces each velocity component of the fluid particles inside it, once per step after
the update (``JSphCpuSingle::ComputeStep_Ver`` / ``ComputeStep_Sym``: after the floating bodies,
with the step's dt), by

.. math::

    v_k \\leftarrow \\max\\bigl(0,\\ 1 - \\Delta t\\, f^2\\, R\\, c_k\\bigr)\\, v_k,
    \\qquad f = \\min(1, d / L)

with :math:`R` = ``redumax``, :math:`c_k` = ``factorxyz``, :math:`d` how far the particle is into
the zone and :math:`L` the zone's ramp length: the reduction grows quadratically from nothing at
``limitmin`` to the full one at ``limitmax`` and stays full ``overlimit`` beyond it. The zone
kinds (``JDsDampingOp_Plane``, ``_Box``, ``_Cylinder`` in JDsDamping.cpp):

- ``<dampingzone>``: :math:`d` is the distance from the plane through ``limitmin`` normal to
  ``limitmax - limitmin``, :math:`L = |limitmax - limitmin|` (float32); the particle is inside
  when :math:`0 < d \\le L + overlimit` and, with ``<domain>``, inside the vertical prism of the
  four points between ``zmin`` and ``zmax``;
- ``<dampingbox>``: no reduction inside the ``limitmin`` box, full reduction between the
  ``limitmax`` box and that box grown by ``overlimit``; between the two boxes :math:`f` is the
  largest of the per-side fractions of the active ``directions``;
- ``<dampingcylinder>``: :math:`d` is the distance from the axis ``point1``-``point2`` minus the
  ``limitmin`` radius, :math:`L` = ``limitmax`` - ``limitmin`` radius.

Only fluid particles are reduced; with floating bodies or periodic edges 5.4 also checks the
particle code (fluid and not marked out), and so do we.

An absorbing layer (a pydsph extension of ``<dampingzone>``, which 5.4 does not have): with
``<stillwater z="..."/>`` the zone also relaxes the density to the still water's, by the same factor,

.. math::

    \\rho \\leftarrow \\rho_s + \\max\\bigl(0,\\ 1 - \\Delta t\\, f^2\\, R\\bigr)(\\rho - \\rho_s),
    \\qquad \\rho_s = \\rho_0 \\Bigl(1 + \\frac{\\rho_0 g \\max(0, z_s - z)}{B}\\Bigr)^{1/\\gamma}

(Tait's equation inverted for the hydrostatic pressure below the still level :math:`z_s`, as GenCase
sets the initial density). Reducing the velocity alone stops the fluid's motion where a pressure
wave arrives and so reflects it as a wall does; relaxing the pressure with it absorbs the wave
(the impact's pressure wave off the tank bottom, benchmarks/time_vs_error/README.md). Gravity must
point along -z.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from lxml import etree
from numba import njit, prange

from dsph.constants import TYPE_FLUID
from dsph.errors import DsphError

#: The zone elements of ``<damping>`` and their kind as Run.out names it.
ZONE_KINDS = {"dampingzone": "Plane", "dampingbox": "Box", "dampingcylinder": "Cylinder"}
#: Box directions (``JDsDampingOp_Box::TpDirections``).
_BOX_DIRS = {"top": 1, "bottom": 2, "left": 4, "right": 8, "front": 16, "back": 32, "all": 63}


def _g3(v) -> str:
    return "(" + ",".join(f"{float(x):g}" for x in v) + ")"


@njit(cache=True, inline="always")
def _reduce(vel, p, dt, fdis, redumax, factor):
    """Scale vel[p] by max(0, 1 - dt fdis^2 redumax factor_k), in double as 5.4, stored float32."""
    redudt = dt * (fdis * fdis) * np.float64(redumax)
    for k in range(3):
        r = 1.0 - redudt * np.float64(factor[k])
        vel[p, k] = np.float32((r if r > 0.0 else 0.0) * np.float64(vel[p, k]))


@njit(cache=True, inline="always")
def _candidate(p, ptype, outcode, check_code):
    return not check_code or (ptype[p] == TYPE_FLUID and outcode[p] == 0)


@njit(cache=True, inline="always")
def _relax_density(rho, p, z, dt, fdis, redumax, still):
    """rho[p] <- rho_s + max(0, 1 - dt fdis^2 redumax) (rho[p] - rho_s), ``still`` = (z_s, rho0,
    rho0 g / B, 1/gamma) (module docstring)."""
    depth = still[0] - z
    rs = still[1] * (1.0 + still[2] * (depth if depth > 0.0 else 0.0)) ** still[3]
    r = 1.0 - dt * (fdis * fdis) * np.float64(redumax)
    rho[p] = np.float32(rs + (r if r > 0.0 else 0.0) * (np.float64(rho[p]) - rs))


@njit(cache=True, parallel=True)
def damp_plane(pini, pend, dt, pos, vel, ptype, outcode, check_code, plane, dist, over, factor, redumax,
               use_domain, zmin, zmax, side_planes, rho, relax, still):
    """Plane zone (JDsDampingOp_Plane::ComputeDampingCpu): ``plane`` (a, b, c, d) with unit
    normal; ``side_planes`` (4, 4) the prism sides of ``<domain>`` (inside where all are <= 0);
    with ``relax`` the density too (:func:`_relax_density`)."""
    reach = dist + over                     # float32 sum, as 5.4
    for p in prange(pini, pend):
        if not _candidate(p, ptype, outcode, check_code):
            continue
        x, y, z = pos[p, 0], pos[p, 1], pos[p, 2]
        vdis = plane[0] * x + plane[1] * y + plane[2] * z + plane[3]
        if not (0.0 < vdis and vdis <= reach):
            continue
        if use_domain:
            if z < zmin or z > zmax:
                continue
            inside = True
            for k in range(4):
                sp = side_planes[k]
                if sp[0] * x + sp[1] * y + sp[2] * z + sp[3] > 0.0:
                    inside = False
            if not inside:
                continue
        fdis = 1.0 if vdis >= dist else vdis / np.float64(dist)
        _reduce(vel, p, dt, fdis, redumax, factor)
        if relax:
            _relax_density(rho, p, z, dt, fdis, redumax, still)


@njit(cache=True, parallel=True)
def damp_box(pini, pend, dt, pos, vel, ptype, outcode, check_code, lmin1, lmin2, lmax1, lmax2, lover1, lover2,
             size1, size2, factor, redumax):
    """Box zone (JDsDampingOp_Box::ComputeDampingCpu): boxes as (3,) corners, ``size1`` /
    ``size2`` the ramp lengths below / above the ``limitmin`` box (0 on inactive sides)."""
    for p in prange(pini, pend):
        if not _candidate(p, ptype, outcode, check_code):
            continue
        inover = True
        infree = True
        inmax = True
        for k in range(3):
            v = pos[p, k]
            inover = inover and lover1[k] <= v and v <= lover2[k]
            infree = infree and lmin1[k] <= v and v <= lmin2[k]
            inmax = inmax and lmax1[k] <= v and v <= lmax2[k]
        if not inover or infree:
            continue
        fdis = 1.0
        if inmax:
            fdis = 0.0
            for k in (2, 1, 0):             # 5.4 order: z, y, x above, then below
                if size2[k] != 0.0:
                    f = (pos[p, k] - lmin2[k]) / size2[k]
                    fdis = fdis if fdis >= f else f
            for k in (2, 1, 0):
                if size1[k] != 0.0:
                    f = (lmin1[k] - pos[p, k]) / size1[k]
                    fdis = fdis if fdis >= f else f
        _reduce(vel, p, dt, fdis, redumax, factor)


@njit(cache=True, parallel=True)
def damp_cylinder(pini, pend, dt, pos, vel, ptype, outcode, check_code, p1, p2, rmin, dist, over, factor,
                  redumax):
    """Cylinder zone (JDsDampingOp_Cylinder::ComputeDampingCpu): distance from the axis p1-p2
    (:math:`2\\,\\mathrm{area}(x, p_1, p_2)/|p_2-p_1|`, or the horizontal distance for a
    vertical axis) minus ``rmin``; ``dist`` = rmax - rmin (float32)."""
    vertical = p1[0] == p2[0] and p1[1] == p2[1]
    lax = np.sqrt((p2[0] - p1[0]) ** 2 + (p2[1] - p1[1]) ** 2 + (p2[2] - p1[2]) ** 2)
    reach = dist + over                     # float32 sum, as 5.4
    for p in prange(pini, pend):
        if not _candidate(p, ptype, outcode, check_code):
            continue
        x, y, z = pos[p, 0], pos[p, 1], pos[p, 2]
        if vertical:
            r = np.sqrt((x - p1[0]) * (x - p1[0]) + (y - p1[1]) * (y - p1[1]))
        else:
            qx, qy, qz = p1[0] - x, p1[1] - y, p1[2] - z
            sx, sy, sz = p2[0] - x, p2[1] - y, p2[2] - z
            cx, cy, cz = qy * sz - sy * qz, sx * qz - qx * sz, qx * sy - sx * qy
            r = np.sqrt(cx * cx + cy * cy + cz * cz) / lax
        vdis = r - rmin
        if not (0.0 < vdis and vdis <= reach):
            continue
        fdis = 1.0 if vdis >= dist else vdis / np.float64(dist)
        _reduce(vel, p, dt, fdis, redumax, factor)


@dataclass
class DampingZone:
    """One zone: its kind (``Plane``, ``Box``, ``Cylinder``), number, the common settings
    (overlimit, redumax, factorxyz; float32 as 5.4 keeps them) and the kind's geometry
    (``geo``: the arguments of its kernel after the common ones); ``still``: the absorbing
    layer's (z_s, rho0, rho0 g/B, 1/gamma) of a plane zone with ``<stillwater>``, else None."""

    id: int
    kind: str
    overlimit: np.float32
    redumax: np.float32
    factor: np.ndarray
    geo: dict
    lines: list
    still: np.ndarray | None = None

    def apply(self, dt: float, pos, vel, ptype, outcode, pini: int, pend: int, check_code: bool,
              rho) -> None:
        """Reduce the velocities of particles ``pini..pend`` for a step of ``dt`` (and relax their
        densities ``rho`` in an absorbing layer)."""
        g = self.geo
        args = (pini, pend, float(dt), pos, vel, ptype, outcode, check_code)
        if self.kind == "Plane":
            relax = self.still is not None
            damp_plane(*args, g["plane"], g["dist"], self.overlimit, self.factor, self.redumax,
                       g["use_domain"], g["zmin"], g["zmax"], g["sides"],
                       rho, relax, self.still if relax else _NO_STILL)
        elif self.kind == "Box":
            damp_box(*args, g["lmin1"], g["lmin2"], g["lmax1"], g["lmax2"], g["lover1"], g["lover2"],
                     g["size1"], g["size2"], self.factor, self.redumax)
        else:
            damp_cylinder(*args, g["p1"], g["p2"], g["rmin"], g["dist"], self.overlimit, self.factor,
                          self.redumax)


class _Reader:
    """Numbers of one zone element, each missing or bad one refused with file, line and element."""

    def __init__(self, file: str, el: etree._Element):
        self.file, self.el = file, el

    def fail(self, el, msg: str, element: str) -> DsphError:
        return DsphError(msg, file=self.file, line=el.sourceline, element=element)

    def child(self, name: str, parent=None, optional: bool = False):
        parent = self.el if parent is None else parent
        c = parent.find(name)
        if c is None and not optional:
            raise self.fail(parent, f"<{name}> is missing", f"{parent.tag}/{name}")
        return c

    def num(self, name: str, attr: str, default: float | None = None, parent=None) -> float:
        c = self.child(name, parent, optional=default is not None)
        text = None if c is None else c.get(attr)
        if text is None:
            if default is None:
                where = c if c is not None else self.el
                raise self.fail(where, f"attribute {attr} is missing; expected a number",
                                f"{self.el.tag}/{name}@{attr}")
            return default
        try:
            return float(text)
        except ValueError:
            raise self.fail(c, f"value {text!r} is not a number", f"{self.el.tag}/{name}@{attr}") from None

    def vec(self, name: str, parent=None) -> np.ndarray:
        return np.array([self.num(name, a, parent=parent) for a in "xyz"], dtype=np.float64)

    def names(self, allowed: str) -> None:
        """Refuse an unknown child (JXml::CheckElementNames)."""
        ok = allowed.split()
        for c in self.el:
            if isinstance(c.tag, str) and c.tag not in ok:
                raise self.fail(c, f"unknown element <{c.tag}> (expected: {', '.join(ok)})",
                                f"{self.el.tag}/{c.tag}")


_NO_STILL = np.zeros(4)


def _active(el) -> bool:
    v = el.get("active")
    return v is None or v.strip().lower() in ("true", "1")


def read_damping(special: etree._Element | None, file: str, constants=None) -> list[DampingZone]:
    """The active zones of ``<special><damping>`` (empty without one), read as
    ``JDsDamping::ReadXml`` of 5.4 reads them: ``overlimit`` required, ``redumax`` 10 and
    ``factorxyz`` 1 by default, the kind's geometry required; an unknown element or an
    inconsistent box is refused with its line. A plane zone's ``<stillwater z>`` (the absorbing
    layer, module docstring) takes rho0, B, gamma and gravity from ``constants``
    (:class:`dsph.casexml.Constants`)."""
    node = None if special is None else special.find("damping")
    if node is None or not _active(node):
        return []
    zones: list[DampingZone] = []
    for el in node:
        if not isinstance(el.tag, str) or el.tag.startswith("_") or not _active(el):
            continue
        if el.tag not in ZONE_KINDS:
            raise DsphError(f"not supported yet (supported: {', '.join(ZONE_KINDS)})", file=file,
                            line=el.sourceline, element=f"damping/{el.tag}")
        rd = _Reader(file, el)
        zid = len(zones)
        common = dict(overlimit=np.float32(rd.num("overlimit", "value")),
                      redumax=np.float32(rd.num("redumax", "value", 10.0)),
                      factor=np.array([rd.num("factorxyz", a, 1.0) for a in "xyz"], dtype=np.float32))
        kind = ZONE_KINDS[el.tag]
        geo, lines = _GEOMETRY[kind](rd, zid, common)
        still = None if kind != "Plane" or rd.child("stillwater", optional=True) is None else \
            _still_water(rd, constants)
        if still is not None:
            lines.append(f"  StillWater.: z={still[0]:g} (density relaxed to hydrostatic: absorbing layer, "
                         "pydsph)")
        zones.append(DampingZone(zid, kind, geo=geo, lines=[f"Damping zone_{zid} (type: {kind}): ", *lines],
                                 still=still, **common))
    return zones


def _still_water(rd: _Reader, constants) -> np.ndarray:
    """(z_s, rho0, rho0 g / B, 1/gamma) of ``<stillwater z>``; gravity must point along -z."""
    zs = rd.num("stillwater", "z")
    g = np.asarray(constants.gravity, float)
    if g[0] != 0.0 or g[1] != 0.0 or g[2] >= 0.0:
        raise rd.fail(rd.child("stillwater"), f"the still-water level needs gravity along -z, not {_g3(g)}",
                      f"{rd.el.tag}/stillwater")
    rho0, b, gamma = float(constants.rhop0), float(constants.b), float(constants.gamma)
    return np.array([zs, rho0, rho0 * -g[2] / b, 1.0 / gamma])


def _plane(rd: _Reader, zid: int, c: dict) -> tuple[dict, list[str]]:
    rd.names("overlimit redumax factorxyz limitmin limitmax domain stillwater")
    lmin, lmax = rd.vec("limitmin"), rd.vec("limitmax")
    vec = lmax - lmin
    norm = np.sqrt(vec @ vec)
    if norm == 0:
        raise rd.fail(rd.el, "limitmin and limitmax are the same point", f"{rd.el.tag}/limitmax")
    n = vec / norm
    geo = dict(plane=np.array([*n, -(n @ lmin)]), dist=np.float32(norm), use_domain=False, zmin=0.0, zmax=0.0,
               sides=np.zeros((4, 4)), lmin=lmin, lmax=lmax, corners=[])
    dom = rd.child("domain", optional=True)
    if dom is not None:
        corners = [(rd.num(f"point{k}", "x", parent=dom), rd.num(f"point{k}", "y", parent=dom))
                   for k in range(1, 5)]
        geo.update(use_domain=True, zmin=rd.num("domain", "zmin"), zmax=rd.num("domain", "zmax"),
                   sides=_prism_sides(corners), corners=corners)
    lines = [f"  LimitPoints: {_g3(lmin)}-{_g3(lmax)} overlimit:{c['overlimit']:f}",
             f"  LimitDist..: {geo['dist']:g}", f"  ReduMax....: {c['redumax']:g}",
             f"  Factorxyz..: {_g3(c['factor'])}"]
    return geo, lines


def _prism_sides(pts: list[tuple[float, float]]) -> np.ndarray:
    """The four vertical side planes of the ``<domain>`` quadrilateral
    (JDsDampingOp_Plane::ComputeDomPlanes: points 2-4 ordered by their angle seen from point 1,
    each plane through two consecutive points and the vertical)."""
    vp = list(pts)
    ang = [0.0] + [np.degrees(np.arctan2(vp[0][1] - q[1], vp[0][0] - q[0])) % 360.0 for q in vp[1:]]
    for i in range(1, 3):
        for j in range(i + 1, 4):
            if ang[i] > ang[j]:
                ang[i], ang[j] = ang[j], ang[i]
                vp[i], vp[j] = vp[j], vp[i]
    out = np.zeros((4, 4))
    for k in range(4):
        a = np.array([vp[k][0], vp[k][1], 0.0])
        b = np.array([vp[(k + 1) % 4][0], vp[(k + 1) % 4][1], 0.0])
        nrm = np.cross(b - a, np.array([0.0, 0.0, 1.0]))      # Plane3Pt(a, b, b + z)
        out[k] = [*nrm, -(nrm @ a)]
    return out


def _box(rd: _Reader, zid: int, c: dict) -> tuple[dict, list[str]]:
    rd.names("overlimit redumax factorxyz directions limitmin limitmax")
    dirs = _directions(rd)
    emin, emax = rd.child("limitmin"), rd.child("limitmax")
    lmin1, lmin2 = rd.vec("pointini", emin), rd.vec("pointend", emin)
    lmax1, lmax2 = rd.vec("pointini", emax), rd.vec("pointend", emax)
    err = f"Error in configuration of damping {zid}."
    for bad, msg in (((lmin1 > lmin2).any(), "Begin of LimitMin is higher than end of LimitMin."),
                     ((lmax1 > lmax2).any(), "Begin of LimitMax is higher than end of LimitMax."),
                     ((lmax1 > lmin1).any() or (lmin2 > lmax2).any(),
                      "LimitMin box is not inside of LimitMax box."),
                     (c["overlimit"] < 0, "OverLimit must be >= 0.")):
        if bad:
            raise rd.fail(rd.el, f"{err} {msg}", rd.el.tag)
    over = float(c["overlimit"])
    lover1, lover2 = lmax1 - over, lmax2 + over
    # inactive sides: the zone ends at the limitmin box there (JDsDampingOp_Box::ReadXml)
    for bit, k, hi in _SIDES:
        if not dirs & bit:
            if hi:
                lmax2[k] = lover2[k] = lmin2[k]
            else:
                lmax1[k] = lover1[k] = lmin1[k]
    size1, size2 = lmin1 - lmax1, lmax2 - lmin2
    for bit, k, hi in _SIDES:
        arr = size2 if hi else size1
        if not dirs & bit or arr[k] < 0:
            arr[k] = 0.0
    geo = dict(lmin1=lmin1, lmin2=lmin2, lmax1=lmax1, lmax2=lmax2, lover1=lover1, lover2=lover2, size1=size1,
               size2=size2)
    names = "all" if dirs == 63 else ", ".join(n for n, b in _BOX_DIRS.items() if b != 63 and dirs & b)
    lines = [f"  BoxDirections.: [{names}]", f"  MinimalDamping: {_g3(lmin1)}-{_g3(lmin2)}",
             f"  MaximumDamping: {_g3(lmax1)}-{_g3(lmax2)}", f"  Overlimit.....: {c['overlimit']:f}",
             f"  ReduMax.......: {c['redumax']:g}", f"  Factorxyz.....: {_g3(c['factor'])}"]
    return geo, lines


#: Box sides: direction bit, axis, upper side (top z+, back y+, right x+, bottom, front, left).
_SIDES = ((1, 2, True), (32, 1, True), (8, 0, True), (2, 2, False), (16, 1, False), (4, 0, False))


def _directions(rd: _Reader) -> int:
    """``<directions value="all,-top">`` as a bit set (JDsDampingOp_Box::ReadXmlDirections)."""
    d = rd.child("directions", optional=True)
    text = "" if d is None else (d.get("value") or "")
    words = text.replace(",", " ").lower().split()
    if not words:
        return 63
    out = 0
    for w in words:
        add = not w.startswith("-")
        name = w.lstrip("+-")
        if name not in _BOX_DIRS:
            raise rd.fail(d, f"direction {w!r} is invalid (expected {', '.join(_BOX_DIRS)}, with + or -)",
                          f"{rd.el.tag}/directions")
        out = out | _BOX_DIRS[name] if add else out & (63 ^ _BOX_DIRS[name])
    if out == 0:
        raise rd.fail(d, "at least one direction must be configured", f"{rd.el.tag}/directions")
    return out


def _cylinder(rd: _Reader, zid: int, c: dict) -> tuple[dict, list[str]]:
    rd.names("overlimit redumax factorxyz point1 point2 limitmin limitmax")
    p1, p2 = rd.vec("point1"), rd.vec("point2")
    rmin, rmax = rd.num("limitmin", "radius"), rd.num("limitmax", "radius")
    if rmin > rmax:
        raise rd.fail(rd.el, f"Error in configuration of damping {zid}. LimitMin radius is higher than "
                             "LimitMax radius.", rd.el.tag)
    if (p1 == p2).all():
        raise rd.fail(rd.el, "point1 and point2 are the same point: no axis", f"{rd.el.tag}/point2")
    geo = dict(p1=p1, p2=p2, rmin=rmin, rmax=rmax, dist=np.float32(rmax - rmin))
    lines = [f"  Axis points.: {_g3(p1)}-{_g3(p2)}", f"  LimitMin....: {rmin:f}", f"  LimitMax....: {rmax:f}",
             f"  Overlimit...: {c['overlimit']:f}", f"  ReduMax.....: {c['redumax']:g}",
             f"  Factorxyz...: {_g3(c['factor'])}"]
    return geo, lines


_GEOMETRY = {"Plane": _plane, "Box": _box, "Cylinder": _cylinder}


def config_lines(zones: list[DampingZone]) -> list[str]:
    """Run.out's block (JDsDamping::VisuConfig): a head line, each zone's lines, a blank."""
    if not zones:
        return []
    return ["Damping configuration:", *[ln for z in zones for ln in z.lines], " "]


# -- CfgDamping_Scheme.vtk -------------------------------------------------------------------------
def _unit32(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float32)
    m = np.float32(np.sqrt(v @ v))
    return v / m if m else v


def _quad_ortho(shape, p, vec, side: float, v: int) -> None:
    """A square of side ``side`` centred at ``p`` normal to ``vec`` (JSpVtkShape::AddQuadOrtho,
    float32): edges along an orthogonal vector of ``vec`` and ``vec`` x that vector."""
    d = _unit32(vec)
    side = np.float32(side)
    if d[0]:
        r = np.array([-d[2], 0, d[0]], np.float32)
    elif d[1]:
        r = np.array([0, -d[2], d[1]], np.float32)
    else:
        r = np.array([d[2], 0, -d[0]], np.float32)
    o1 = _unit32(r) * side
    o2 = _unit32(np.cross(d, o1).astype(np.float32)) * side
    p0 = np.asarray(p, np.float64).astype(np.float32) - o1 / np.float32(2) - o2 / np.float32(2)
    shape.add_polygon([p0, p0 + o1, p0 + o1 + o2, p0 + o2], v)


def _circle(c1, c2, radius: float, n: int = 28) -> np.ndarray:
    """``n`` points at ``radius`` around the axis ``c1``-``c2`` through ``c1``, starting at 5.4's
    orthogonal vector (1, 1, -(x+y)/z style, FunGeo3d VecOrthogonal) and turning 360/n degrees
    each (Rodrigues' rotation)."""
    a = np.asarray(c2, np.float64) - np.asarray(c1, np.float64)
    k = int(np.flatnonzero(a)[0])
    r = np.ones(3)
    r[k] = -(a.sum() - a[k]) / a[k]
    r *= radius / np.sqrt(r @ r)
    u = a / np.sqrt(a @ a)
    out = []
    for i in range(n):
        t = np.radians(360.0 / n * i)
        out.append(np.asarray(c1) + r * np.cos(t) + np.cross(u, r) * np.sin(t))   # r is normal to u
    return np.array(out)


def _cylinder_shape(shape, c1, c2, radius: float, v: int, wire: bool) -> None:
    """Cylinder of 28 sides (JSpVtkShape::AddCylinder / AddCylinderWire): per side the two cap
    triangles and the side quad, filled or as lines."""
    b1 = _circle(c1, c2, radius)
    b2 = b1 + (np.asarray(c2, np.float64) - np.asarray(c1, np.float64))
    n = len(b1)
    for c in range(n):
        e = (c + 1) % n
        for poly in ([b1[c], b1[e], c1], [b2[c], c2, b2[e]], [b1[e], b1[c], b2[c], b2[e]]):
            if wire:
                for i in range(len(poly)):
                    shape.add_line(poly[i], poly[(i + 1) % len(poly)], v)
            else:
                shape.add_polygon(poly, v)


def _zone_scheme(z: DampingZone, dp: float, shape) -> None:
    """One zone's drawing (JDsDampingOp_*::SaveVtkConfig)."""
    g, v = z.geo, z.id
    if z.kind == "Plane":
        lmin, lmax = g["lmin"], g["lmax"]
        ve = (lmax - lmin) / np.sqrt((lmax - lmin) @ (lmax - lmin))
        pt = lmax + ve * float(z.overlimit)
        # Limit quads of 16 dp (limitmin) and 16/3 dp (limitmax, overlimit).  Each one twice:
        # 5.4's double-precision AddQuadOrthoWire draws the filled quad again, not its outline.
        for p, side in ((lmin, dp * 16), (lmax, dp * 16 / 3), (pt, dp * 16 / 3)):
            _quad_ortho(shape, p, ve, side, v)
            _quad_ortho(shape, p, ve, side, v)
        shape.add_line(lmin, pt, v)
        if g["use_domain"]:
            (x0, y0), (x1, y1), (x2, y2), (x3, y3) = g["corners"]
            p = [np.array([x, y, g["zmin"]]) for x, y in ((x0, y0), (x1, y1), (x2, y2), (x3, y3))]
            q = [np.array([x, y, g["zmax"]]) for x, y in ((x0, y0), (x1, y1), (x2, y2), (x3, y3))]
            for quad in ((p[0], p[1], p[2], p[3]), (q[3], q[2], q[1], q[0]), (p[0], p[1], q[1], q[0]),
                         (p[1], p[2], q[2], q[1]), (p[2], p[3], q[3], q[2]), (p[3], p[0], q[0], q[3])):
                shape.add_polygon(quad, v)
    elif z.kind == "Box":
        smin, smax, sove = g["lmin2"] - g["lmin1"], g["lmax2"] - g["lmax1"], g["lover2"] - g["lover1"]
        # 5.4's AddBoxSizeWire drops the value: the three boxes carry 0, the lines the zone's number
        for p0, size in ((g["lmin1"], smin), (g["lmax1"], smax), (g["lover1"], sove)):
            shape.add_box_size(p0, size, 0, wire=True)
        for corner in np.ndindex(2, 2, 2):      # (0,0,0), (0,0,1), (0,1,0) ... as 5.4's pt1..pt8
            c = np.array(corner, dtype=np.float64)
            shape.add_line(g["lmin1"] + c * smin, g["lmax1"] + c * smax, v)
    else:
        _cylinder_shape(shape, g["p1"], g["p2"], g["rmin"], v, wire=True)
        _cylinder_shape(shape, g["p1"], g["p2"], g["rmax"], v, wire=False)
        _cylinder_shape(shape, g["p1"], g["p2"], g["rmax"] + float(z.overlimit), v, wire=True)


def write_scheme(path, zones: list[DampingZone], dp: float) -> None:
    """``CfgDamping_Scheme.vtk`` (JDsDamping::SaveVtkConfig): each zone drawn in 5.4's
    ``JSpVtkShape`` layout, with the zone number as cell value ``num`` when there are several.

    Plane: squares normal to limitmax - limitmin at limitmin (side 16 dp), limitmax and
    limitmax + overlimit (16/3 dp), the line between, and the ``<domain>`` prism; box: the
    limitmin, limitmax and overlimit boxes as wires and the 8 corner lines from limitmin to
    limitmax; cylinder: wire cylinders of the limitmin and limitmax + overlimit radii, a solid
    one of the limitmax radius (28 sides; the rotation is ours, so its points may differ from
    5.4's in the last float32 bit).
    """
    from dsph.vtkio import VtkShape

    shape = VtkShape()
    for z in zones:
        _zone_scheme(z, dp, shape)
    shape.write(path, "num" if len(zones) > 1 else "")
