"""Particle filters of the post-processing tools: -onlytype, -onlymk, -onlyid, -onlypos, -onlyvel.

Spec §4.3 (PartVTK filters, also used by MeasureTool §4.4 and ComputeForces §4.5). A particle is
kept when it passes every filter given. Types are the codes of spec §2.8: 0 fixed, 1 moving,
2 floating, 3 fluid; ``bound`` stands for fixed+moving+floating. The options that fill a
:class:`ParticleFilter` are rows of :mod:`dsph.tooloptions` (:func:`dsph.tooloptions.filter_rows`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dsph.constants import BLOCK_KINDS, TYPE_CODE
from dsph.errors import DsphError

TYPE_NAMES = list(BLOCK_KINDS)
#: Names that stand for several types in ``-onlytype`` lists (``all`` is every type).
TYPE_GROUPS = {"bound": ["fixed", "moving", "floating"]}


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
