"""Penetration depth of a floating body below the still-water level (our own ``-penetration``).

``penetration = zsurf - z_low`` where ``z_low`` is the z of the body's lowest particle in the
PART file of each record (positive once the body is below the surface).  Default ``zsurf``:
the lowest fluid particle z plus ``hswl`` of Case.xml (``<constantsdef><hswl auto="false">``),
or, when hswl is automatic or Case.xml is absent, the highest fluid particle z of the first PART
(GenCase's automatic depth is the fluid's z extent, gencase-xml.md §2.2).

``-nondim:D``: ``t* = (t - t0) sqrt(g/D)`` with ``t0`` the first contact time (penetration
crossing 0, linear between records; NaN if the body never touches), and ``depth/D``.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from dsph.errors import DsphError
from dsph.files import read_part


def part_path(dirdata: Path, cpart: int) -> Path:
    """``Part_NNNN.bi4`` of one PART."""
    return dirdata / f"Part_{cpart:04d}.bi4"


def lowest_z(dirdata: Path, cparts: np.ndarray, begin: int, count: int) -> np.ndarray:
    """z of the lowest particle with id in ``[begin, begin+count)`` in each PART file."""
    out = np.empty(len(cparts))
    for i, cp in enumerate(cparts):
        path = part_path(dirdata, int(cp))
        if not path.is_file():
            raise DsphError("PART file needed by -penetration is missing", path)
        part = read_part(path)
        sel = (part.idp >= begin) & (part.idp < begin + count)
        if not sel.any():
            raise DsphError(f"no particle of the body (ids {begin}..{begin + count - 1})", path)
        out[i] = float(part.pos[sel, 2].min())
    return out


def still_water_level(dirdata: Path, cpart: int, nbound: int, hswl: float | None) -> float:
    """Default zsurf from the fluid particles of PART ``cpart`` (see module docstring)."""
    path = part_path(dirdata, cpart)
    if not path.is_file():
        raise DsphError("PART file needed for the still-water level is missing", path)
    part = read_part(path)
    z = part.pos[part.idp >= nbound, 2]
    if not len(z):
        raise DsphError("no fluid particles to find the still-water level (give -penetration:zsurf)", path)
    return float(z.min()) + hswl if hswl is not None else float(z.max())


def contact_time(time: np.ndarray, depth: np.ndarray) -> float:
    """First time the penetration reaches 0 (linear between records); NaN if never."""
    hit = np.nonzero(depth >= 0)[0]
    if not len(hit):
        return math.nan
    k = int(hit[0])
    if k == 0:
        return float(time[0])
    d0, d1 = depth[k - 1], depth[k]
    return float(time[k - 1] + (time[k] - time[k - 1]) * (-d0) / (d1 - d0))
