"""The particle variables of PartVTK: names, units, file types, and how each is derived.

Spec §4.3 and §6. Output columns follow a fixed order whatever the order in ``-vars``
(seen in the real files): Pos, Idp, Vel, Rhop, Mass, Press, Type, Mk. ``Vol`` is not in any
fixture; it is placed after Mass. ``Ace`` and ``Vor`` (no fixture either) follow ``Press``; they
come from the particle interaction (:mod:`dsph.toolinteraction`). ``Press`` and ``Mass`` are derived
from the Part file constants; ``Type`` and ``Mk`` from the Idp ranges of the Mk blocks (spec §2.8).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from dsph.constants import TYPE_FLUID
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
    Variable("ace", "Ace", "m/s^2", "f4", 3, "float"),
    Variable("vor", "Vor", "1/s", "f4", 3, "float"),
    Variable("type", "Type", "", "u1", 1, "unsigned_char"),
    Variable("mk", "Mk", "", "u2", 1, "unsigned_short"),
]}
DEFAULT_VARS = ["idp", "vel", "rhop", "press", "type"]
#: Variables computed from the particle interaction (dsph.toolinteraction), given to particle_columns.
INTERACTION_VARS = ("ace", "vor")
# -vars names DualSPHysics knows that pydsph's PartVTK does not compute.
_NOT_SUPPORTED = {"energy", "enkin", "enpot", "enint", "entot", "zone"}


def parse_vars(opt: Option, current: list[str], known: Sequence[str] | None = None,
               not_computed: Iterable[str] = _NOT_SUPPORTED, tool: str = "PartVTK",
               groups: dict[str, Sequence[str]] | None = None) -> list[str]:
    """Apply one ``-vars:`` list to the current selection (spec §4.3).

    ``known``: the tool's variables (default PartVTK's, :data:`VARIABLES`, with ``all`` the plain
    Part-file ones); a name of ``not_computed`` is refused as needing an interaction ``tool`` does
    not compute.
    """
    if known is None:
        known = list(VARIABLES)
        # "all" keeps its meaning of the plain Part-file variables: ace/vor (an SPH interaction) are
        # computed only when named [I: the real tool's "all" was not observed with them].
        groups = {"all": [k for k in VARIABLES if k not in INTERACTION_VARS]}
    for tok in opt.text.split(","):
        name = tok.strip().lower().lstrip("+-")
        if name in not_computed:
            raise opt.fail(f"variable {name!r} needs the particle interaction, which pydsph's "
                           f"{tool} does not compute; available: {', '.join(known)}")
    return parse_plus_minus(opt, list(known), current, groups=groups)


def particle_columns(part, ptype: np.ndarray, mk: np.ndarray | None, keep: np.ndarray,
                     keys: list[str], interaction: dict[str, np.ndarray] | None = None
                     ) -> dict[str, np.ndarray]:
    """The arrays of the variables ``keys`` for the particles ``keep`` of ``part``.

    Parameters
    ----------
    part : a :class:`dsph.files.PartData` (its header gives B, rhop0, gamma and the masses).
    ptype, mk : type code and mk of every particle of the part (mk may be None if not asked).
    keep : boolean selection.
    keys : variable keys of :data:`VARIABLES`, in output order.
    interaction : the (n_keep, 3) arrays of the :data:`INTERACTION_VARS` asked in ``keys``
        (computed by the caller, see :func:`dsph.toolinteraction.acceleration_vorticity`).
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
        elif k in INTERACTION_VARS:
            out[k] = np.asarray(interaction[k], dtype=np.float32)
    return out


def particle_mass(ptype: np.ndarray, massbound: float, massfluid: float) -> np.ndarray:
    """Particle mass: MassFluid for fluid (type 3), MassBound for the other types (float32).

    Floating particles carry the body's ``masspart``, which GenCase sets to MassBound unless
    the case asks otherwise (fixtures: 0.1 kg/m for the floating cylinder).
    """
    return np.where(ptype == TYPE_FLUID, np.float32(massfluid), np.float32(massbound)).astype(np.float32)
