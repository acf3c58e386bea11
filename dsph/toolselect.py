"""Particle filters of the post-processing tools: -onlytype, -onlymk, -onlyid, -onlypos, -onlyvel.

Spec §4.3 (PartVTK filters, also used by MeasureTool §4.4 and ComputeForces §4.5). A particle is
kept when it passes every filter given. Types are the codes of spec §2.8: 0 fixed, 1 moving,
2 floating, 3 fluid; ``bound`` stands for fixed+moving+floating.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dsph.constants import BLOCK_KINDS, TYPE_CODE
from dsph.errors import DsphError
from dsph.toolargs import Option, parse_int_list, parse_plus_minus

TYPE_NAMES = list(BLOCK_KINDS)
_TYPE_GROUPS = {"bound": ["fixed", "moving", "floating"]}


@dataclass
class ParticleFilter:
    """What to keep; ``None`` means no restriction of that kind."""

    types: list[str] = field(default_factory=lambda: list(TYPE_NAMES))
    mks: np.ndarray | None = None
    ids: np.ndarray | None = None
    posmin: np.ndarray | None = None
    posmax: np.ndarray | None = None
    velmin: float | None = None
    velmax: float | None = None

    def parse(self, opt: Option) -> bool:
        """Take one ``-only*`` option; False when ``opt`` is not a filter option."""
        if opt.name == "onlytype":
            self.types = parse_plus_minus(opt, TYPE_NAMES, self.types, _TYPE_GROUPS)
            if not self.types:
                raise opt.fail("the type list selects no particle type")
        elif opt.name == "onlymk":
            self.mks = parse_int_list(opt)
        elif opt.name == "onlyid":
            self.ids = parse_int_list(opt)
        elif opt.name == "onlypos":
            v = np.array(opt.numbers(6))
            self.posmin, self.posmax = v[:3], v[3:]
            if np.any(self.posmin > self.posmax):
                raise opt.fail("expected xmin:ymin:zmin:xmax:ymax:zmax with each min <= max")
        elif opt.name == "onlyvel":
            self.velmin, self.velmax = opt.numbers(2)
            if self.velmin > self.velmax:
                raise opt.fail("expected vmin:vmax with vmin <= vmax")
        else:
            return False
        return True

    def check_mks(self, mk_types: dict[int, int]) -> None:
        """Fail when an asked mk does not exist or none of them has a selected type.

        ``mk_types`` maps every mk of the case to its type code (Part_Head MkBlocks).
        """
        if self.mks is None:
            return
        missing = [int(m) for m in self.mks if int(m) not in mk_types]
        if missing:
            raise DsphError(f"mk {', '.join(map(str, missing))} does not exist; the case has mk "
                            f"{', '.join(map(str, sorted(mk_types)))}", element="-onlymk")
        codes = {TYPE_CODE[t] for t in self.types}
        if not any(mk_types[int(m)] in codes for m in self.mks):
            raise DsphError(f"no mk of {', '.join(map(str, self.mks))} has a type of "
                            f"-onlytype ({', '.join(self.types)}): nothing could be selected",
                            element="-onlymk")

    def mask(self, idp: np.ndarray, ptype: np.ndarray, mk: np.ndarray, pos: np.ndarray,
             vel: np.ndarray) -> np.ndarray:
        """Boolean array: True for the particles kept (one entry per particle)."""
        keep = np.isin(ptype, [TYPE_CODE[t] for t in self.types])
        if self.mks is not None:
            keep &= np.isin(mk, self.mks)
        if self.ids is not None:
            keep &= np.isin(idp, self.ids)
        if self.posmin is not None:
            # DualSPHysics compares the stored float positions with the limits (inclusive).
            keep &= np.all((pos >= self.posmin) & (pos <= self.posmax), axis=1)
        if self.velmin is not None:
            speed = np.sqrt(np.einsum("ij,ij->i", vel, vel, dtype=np.float64))
            keep &= (speed >= self.velmin) & (speed <= self.velmax)
        return keep
