"""The particle variables of PartVTK: names, units, file types, and how each is derived.

Spec §4.3 and §6. Output columns follow a fixed order whatever the order in ``-vars``
(seen in the real files): Pos, Idp, Vel, Rhop, Mass, Press, Type, Mk. ``Vol`` is not in any
fixture; it is placed after Mass. ``Press`` and ``Mass`` are derived from the Part file
constants; ``Type`` and ``Mk`` from the Idp ranges of the Mk blocks (spec §2.8).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dsph.eos import tait_pressure
from dsph.toolargs import Option, parse_plus_minus


@dataclass(frozen=True)
class Variable:
    """One output variable.

    key : name in ``-vars`` (lower case), label : name in files, unit : CSV unit ("" if none),
    dtype : numpy type of the stored values, ncomp : 1 or 3, vtk : legacy VTK type name.
    """

    key: str
    label: str
    unit: str
    dtype: str
    ncomp: int
    vtk: str


# In output order. Vector components (vel.x ...) follow their vector.
VARIABLES: dict[str, Variable] = {v.key: v for v in [
    Variable("idp", "Idp", "", "u4", 1, "unsigned_int"),
    Variable("vel", "Vel", "m/s", "f4", 3, "float"),
    Variable("vel.x", "Vel.x", "m/s", "f4", 1, "float"),
    Variable("vel.y", "Vel.y", "m/s", "f4", 1, "float"),
    Variable("vel.z", "Vel.z", "m/s", "f4", 1, "float"),
    Variable("vel.m", "Vel.m", "m/s", "f4", 1, "float"),
    Variable("rhop", "Rhop", "kg/m^3", "f4", 1, "float"),
    Variable("mass", "Mass", "kg", "f4", 1, "float"),
    Variable("vol", "Vol", "m^3", "f4", 1, "float"),
    Variable("press", "Press", "Pa", "f4", 1, "float"),
    Variable("type", "Type", "", "u1", 1, "unsigned_char"),
    Variable("mk", "Mk", "", "u2", 1, "unsigned_short"),
]}
DEFAULT_VARS = ["idp", "vel", "rhop", "press", "type"]
# -vars names DualSPHysics knows that need the interaction (viscosity, gravity): not offered here.
_NOT_SUPPORTED = {"ace", "vor", "energy", "enkin", "enpot", "enint", "entot", "zone"}


def parse_vars(opt: Option, current: list[str]) -> list[str]:
    """Apply one ``-vars:`` list to the current selection (spec §4.3)."""
    for tok in opt.text.split(","):
        name = tok.strip().lower().lstrip("+-")
        if name in _NOT_SUPPORTED:
            raise opt.fail(f"variable {name!r} needs the particle interaction, which pydsph's "
                           f"PartVTK does not compute; available: {', '.join(VARIABLES)}")
    return parse_plus_minus(opt, list(VARIABLES), current)


def particle_columns(part, ptype: np.ndarray, mk: np.ndarray | None, keep: np.ndarray,
                     keys: list[str]) -> dict[str, np.ndarray]:
    """The arrays of the variables ``keys`` for the particles ``keep`` of ``part``.

    Parameters
    ----------
    part : a :class:`dsph.files.PartData` (its header gives B, rhop0, gamma and the masses).
    ptype, mk : type code and mk of every particle of the part (mk may be None if not asked).
    keep : boolean selection.
    keys : variable keys of :data:`VARIABLES`, in output order.
    """
    out: dict[str, np.ndarray] = {}
    vel = np.asarray(part.vel, dtype=np.float32)[keep]
    rhop = np.asarray(part.rhop, dtype=np.float32)[keep]
    head = part.head
    for k in keys:
        if k == "idp":
            out[k] = np.asarray(part.idp, dtype=np.uint32)[keep]
        elif k == "vel":
            out[k] = vel
        elif k.startswith("vel."):
            out[k] = (np.sqrt(np.einsum("ij,ij->i", vel, vel)) if k == "vel.m"
                      else vel[:, "xyz".index(k[-1])])
        elif k == "rhop":
            out[k] = rhop
        elif k == "mass":
            out[k] = particle_mass(ptype[keep], head.massbound, head.massfluid)
        elif k == "vol":
            out[k] = particle_mass(ptype[keep], head.massbound, head.massfluid) / rhop
        elif k == "press":
            out[k] = tait_pressure(rhop, head.b, head.rhop0, head.gamma)
        elif k == "type":
            out[k] = ptype[keep].astype(np.uint8)
        elif k == "mk":
            out[k] = mk[keep].astype(np.uint16)
    return out


def particle_mass(ptype: np.ndarray, massbound: float, massfluid: float) -> np.ndarray:
    """Particle mass: MassFluid for fluid (type 3), MassBound for the other types (float32).

    Floating particles carry the body's ``masspart``, which GenCase sets to MassBound unless
    the case asks otherwise (fixtures: 0.1 kg/m for the floating cylinder).
    """
    return np.where(ptype == 3, np.float32(massfluid), np.float32(massbound)).astype(np.float32)
