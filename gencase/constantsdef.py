"""``<constantsdef>`` and the constants GenCase derives from it (spec gencase-xml.md §2).

Formulas (spec §2.1, checked to the last bit against the fixtures' Case.bi4)::

    h          = h.value                if h auto=false
               = hdp*dp                 if hdp given
               = coefh*sqrt(dim*dp^2)   otherwise
    speedsystem= sqrt(g*depth)          unless fixed
    cs0        = max(coefsound*speedsystem, 10*sqrt(g*depth))  unless speedsound fixed
    B          = cs0^2*rhop0/gamma      unless b fixed
    mass       = rhop0*dp^dim (/2 with lattice 2)  unless fixed
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from lxml import etree

from gencase.xmlread import Reader, children

_KNOWN = {"lattice", "gravity", "rhop0", "rhopgradient", "hswl", "gamma", "speedsystem", "coefsound",
          "speedsound", "coefh", "coefficient", "hdp", "cflnumber", "eps", "h", "b", "massbound",
          "massfluid"}
_REQUIRED = ("gravity", "rhop0", "hswl", "gamma", "coefsound", "cflnumber")


@dataclass
class AutoValue:
    """A constant that GenCase computes unless ``auto="false"``."""

    value: float = 0.0
    auto: bool = True


@dataclass
class ConstantsDef:
    """The user's ``<constantsdef>``, as read."""

    gravity: np.ndarray
    rhop0: float
    gamma: float
    coefsound: float
    cflnumber: float
    hswl: AutoValue
    lattice_bound: int = 1
    lattice_fluid: int = 1
    rhopgradient: int = 2
    coefh: float | None = None
    hdp: float | None = None
    eps: float | None = None
    speedsystem: AutoValue = field(default_factory=AutoValue)
    speedsound: AutoValue = field(default_factory=AutoValue)
    h: AutoValue = field(default_factory=AutoValue)
    b: AutoValue = field(default_factory=AutoValue)
    massbound: AutoValue = field(default_factory=AutoValue)
    massfluid: AutoValue = field(default_factory=AutoValue)

    @property
    def g(self) -> float:
        """|gravity| [m/s^2]."""
        return float(np.linalg.norm(self.gravity))


def read_constantsdef(rd: Reader, el: etree._Element) -> ConstantsDef:
    """Read ``<constantsdef>``; missing required constants and unknown elements are errors."""
    found = {}
    for c in children(el):
        if c.tag not in _KNOWN:
            raise rd.error(c, f"element '{c.tag}' is invalid inside <constantsdef>")
        found[c.tag] = c
    for name in _REQUIRED:
        if name not in found:
            raise rd.error(el, f"some element is missing '{name}'")
    coef_el = found.get("coefh", found.get("coefficient"))
    if coef_el is not None and "hdp" in found:
        raise rd.error(found["hdp"], "coefh and hdp cannot both be defined")
    if coef_el is None and "hdp" not in found:
        raise rd.error(el, "some element is missing 'coefh' (or 'hdp')")

    def value(name: str) -> float:
        return rd.num(found[name], "value")

    def auto(name: str, required: bool = False) -> AutoValue:
        c = found.get(name)
        if c is None:
            return AutoValue()
        a = rd.boolean(c, "auto", False if not required else None)
        return AutoValue(0.0 if a else rd.num(c, "value"), a)

    cd = ConstantsDef(
        gravity=rd.vec(found["gravity"]), rhop0=value("rhop0"), gamma=value("gamma"),
        coefsound=value("coefsound"), cflnumber=value("cflnumber"), hswl=auto("hswl", True),
        coefh=None if coef_el is None else rd.num(coef_el, "value"),
        hdp=None if "hdp" not in found else value("hdp"),
        eps=None if "eps" not in found else value("eps"),
        speedsystem=auto("speedsystem"), speedsound=auto("speedsound"), h=auto("h"), b=auto("b"),
        massbound=auto("massbound"), massfluid=auto("massfluid"))
    if "lattice" in found:
        # any value other than 1 means the body-centred lattice 2 (spec §2)
        cd.lattice_bound = 1 if rd.integer(found["lattice"], "bound", 1) == 1 else 2
        cd.lattice_fluid = 1 if rd.integer(found["lattice"], "fluid", 1) == 1 else 2
    if "rhopgradient" in found:
        cd.rhopgradient = rd.integer(found["rhopgradient"], "value")
        if cd.rhopgradient not in (1, 2, 3):
            raise rd.error(found["rhopgradient"], f"value must be 1, 2 or 3, not {cd.rhopgradient}")
    if not 0 < cd.cflnumber <= 1:
        raise rd.error(found["cflnumber"], f"value must be in (0,1], not {cd.cflnumber:g}")
    if cd.rhop0 <= 0:
        raise rd.error(found["rhop0"], f"value must be positive, not {cd.rhop0:g}")
    if cd.gamma <= 0:
        raise rd.error(found["gamma"], f"value must be positive, not {cd.gamma:g}")
    return cd


def smoothing_length(cd: ConstantsDef, dp: float, dim: int) -> float:
    """h = coefh*sqrt(dim*dp^2), or hdp*dp, or the fixed value (spec §2.1)."""
    if not cd.h.auto:
        return cd.h.value
    if cd.hdp is not None:
        return cd.hdp * dp
    return cd.coefh * math.sqrt(dim * dp * dp)


def particle_mass(cd: ConstantsDef, dp: float, dim: int, bound: bool) -> float:
    """rhop0*dp^dim, halved for lattice 2, unless fixed (spec §2.1)."""
    av = cd.massbound if bound else cd.massfluid
    if not av.auto:
        return av.value
    lat = cd.lattice_bound if bound else cd.lattice_fluid
    return cd.rhop0 * dp ** dim / (2 if lat == 2 else 1)


@dataclass
class Derived:
    """Everything GenCase computes from constantsdef and the particles (with how, for Case.out)."""

    dim: int
    dp: float
    h: float
    depth: float
    depth_how: str
    speedsystem: float
    speedsystem_fixed: bool
    cs0: float
    cs0_floor: float
    speedsound_fixed: bool
    b: float
    massbound: float
    massfluid: float


def derive(cd: ConstantsDef, dp: float, dim: int, depth_measured: float, depth_how: str) -> Derived:
    """Derived constants from the definition and the measured fluid depth (spec §2.1-2.2)."""
    g = cd.g
    depth = depth_measured if cd.hswl.auto else cd.hswl.value
    how = depth_how if cd.hswl.auto else "fixed"
    spsys = math.sqrt(g * depth) if cd.speedsystem.auto else cd.speedsystem.value
    floor = 10.0 * math.sqrt(g * depth)
    cs0 = max(cd.coefsound * spsys, floor) if cd.speedsound.auto else cd.speedsound.value
    b = cs0 * cs0 * cd.rhop0 / cd.gamma if cd.b.auto else cd.b.value
    return Derived(dim=dim, dp=dp, h=smoothing_length(cd, dp, dim), depth=depth, depth_how=how,
                   speedsystem=spsys, speedsystem_fixed=not cd.speedsystem.auto, cs0=cs0,
                   cs0_floor=floor, speedsound_fixed=not cd.speedsound.auto, b=b,
                   massbound=particle_mass(cd, dp, dim, True),
                   massfluid=particle_mass(cd, dp, dim, False))
