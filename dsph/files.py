"""File models of DualSPHysics: what each ``.bi4`` / ``.ibi4`` / ``.obi4`` file holds, as numpy.

Contents of every file kind follow spec ``bi4-and-tools.md`` §2; the container is
:mod:`dsph.bi4`. Each model is a dataclass whose fields, in declaration order, are the values
(and arrays) of the file in the order DualSPHysics writes them, so writing a model read from a
real file gives the same bytes back.

Readers and writers, per file (``data/`` = the solver's output folder):

* ``Case.bi4`` (GenCase): :func:`read_case_bi4`, :func:`write_case_bi4`
* ``data/Part_NNNN.bi4``: :func:`read_part`, :func:`write_part`
* ``data/PartInfo.ibi4``: :func:`read_part_info`, :func:`write_part_info`, :func:`append_part_info`
* ``data/Part_Head.ibi4``: :func:`read_part_head`, :func:`write_part_head`
* ``data/PartFloatInfo.ibi4`` and ``PartFloatInfo2.ibi4``: :func:`read_float_info`,
  :func:`write_float_info`, :func:`append_float_info`, :func:`append_float_info_records`
* ``data/PartOut_NNN.obi4``: :func:`read_part_out`, :func:`write_part_out`, :func:`append_part_out`
* ``data/PartMotionRef.ibi4`` (and ``PartMotionRef2``): :func:`read_motion_ref`,
  :func:`write_motion_ref`, :func:`append_motion_ref`, :func:`append_motion_ref_records`

Appenders create a missing list file with the given head item first, as the solver does at its
first output part.
"""
from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from dsph import bi4
from dsph.bi4 import (TYPE_BOOL, TYPE_DOUBLE, TYPE_DOUBLE3, TYPE_FLOAT, TYPE_FLOAT3, TYPE_INT,
                      TYPE_LLONG, TYPE_TEXT, TYPE_UCHAR, TYPE_UINT, TYPE_ULLONG, TYPE_USHORT, Item)
from dsph.constants import TYPE_CODE
from dsph.errors import DsphError

# File codes of the titles (spec §1.3).
CODE_PART = "JPartDataBi4"
CODE_PART_INFO = "JPartDataBi4_Info"
CODE_PART_HEAD = "JPartDataHead"
CODE_FLOAT_INFO = "JPartFloatInfoBi4"
CODE_PART_OUT = "JPartOutBi4"
CODE_MOTION_REF = "JPartMotRefBi4"

Vec3 = tuple[float, float, float]
_ZERO3: Vec3 = (0.0, 0.0, 0.0)


def _v(name: str, type_code: int, default: Any = MISSING) -> Any:
    """Dataclass field stored as bi4 value ``name``; ``default=None`` means "may be absent"."""
    return field(default=default, metadata={"bi4": ("v", name, type_code)})


def _a(name: str, type_code: int, optional: bool = False) -> Any:
    """Dataclass field stored as bi4 array ``name`` (None when ``optional`` and absent)."""
    return field(default=None if optional else MISSING, metadata={"bi4": ("a", name, type_code)})


def _from_item(cls: type, item: Item, **extra: Any) -> Any:
    """Build dataclass ``cls`` from the values/arrays of ``item`` its field metadata names."""
    kw = {}
    for f in fields(cls):
        meta = f.metadata.get("bi4")
        if meta is None:
            continue
        kind, name, code = meta
        present = name in (item.values if kind == "v" else item.arrays)
        if not present and f.default is not MISSING:
            continue                     # optional entry: keep the default
        kw[f.name] = item.get(name, code) if kind == "v" else item.array(name, code)
    return cls(**kw, **extra)


def _into_item(obj: Any, item: Item) -> Item:
    """Store the fields of dataclass ``obj`` in ``item`` in declaration order (None = absent)."""
    for f in fields(obj):
        meta = f.metadata.get("bi4")
        value = getattr(obj, f.name)
        if meta is None or value is None:
            continue
        kind, name, code = meta
        if kind == "v":
            item.set(name, code, value)
        else:
            item.set_array(name, code, value)
    return item


def _part_name(cpart: int) -> str:
    return f"PART_{cpart:04d}"


# ---------------------------------------------------------------------------------------------
# Particle type and Mk from Idp
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class MkBlock:
    """One particle block: ``kind`` (fixed/moving/floating/fluid), absolute ``mk``, ``mktype``
    (mkbound or mkfluid), first id ``begin`` and ``count`` (spec §2.4, §3.4)."""

    kind: str
    mk: int
    mktype: int
    begin: int
    count: int

    @property
    def ptype(self) -> int:
        """Type code of the block's particles (``dsph.constants.TYPE_*``)."""
        return TYPE_CODE[self.kind.lower()]


def particle_types(idp: np.ndarray, nfixed: int, nmoving: int, nfloat: int, nfluid: int) -> np.ndarray:
    """Type code (``dsph.constants.TYPE_*``) of every particle from its Idp (spec §2.8).

    ``[0, Nfixed)`` fixed, then ``Nmoving`` moving, ``Nfloat`` floating, the rest up to Np fluid.
    """
    limits = np.cumsum([nfixed, nmoving, nfloat, nfluid]).astype(np.uint64)
    idp = np.asarray(idp)
    if idp.size and int(idp.max()) >= int(limits[-1]):
        raise DsphError(f"Idp {int(idp.max())} is not below Np={int(limits[-1])}", element="Idp")
    return np.searchsorted(limits, idp, side="right").astype(np.uint8)


def particle_type_mk(idp: np.ndarray, blocks: Sequence[Any]) -> tuple[np.ndarray, np.ndarray]:
    """Type code (uint8) and Mk (uint16) of every particle from its Idp and the block table.

    The block whose ``[begin, begin+count)`` holds the id gives both (spec §2.8, §3.4).
    ``blocks``: objects with ``kind`` (fixed/moving/floating/fluid, any case), ``mk``, ``begin``
    and ``count`` -- :class:`MkBlock` or ``dsph.casexml.ParticleBlock`` -- in any order. Ids
    outside every block raise :class:`DsphError`.
    """
    blocks = sorted(blocks, key=lambda b: b.begin)
    begins = np.array([b.begin for b in blocks], dtype=np.int64)
    ends = begins + np.array([b.count for b in blocks], dtype=np.int64)
    ptypes = np.array([TYPE_CODE[b.kind.lower()] for b in blocks], dtype=np.uint8)
    mks = np.array([b.mk for b in blocks], dtype=np.uint16)
    idp = np.asarray(idp, dtype=np.int64)
    k = np.searchsorted(begins, idp, side="right") - 1
    kc = np.clip(k, 0, max(len(begins) - 1, 0))
    bad = (k < 0) | (idp >= ends[kc]) if len(begins) else np.ones(idp.shape, bool)
    if bad.any():
        raise DsphError(f"Idp {int(idp[bad][0])} lies in no Mk block", element="Idp")
    return ptypes[kc], mks[kc]


# ---------------------------------------------------------------------------------------------
# Case.bi4 and Part_NNNN.bi4
# ---------------------------------------------------------------------------------------------
@dataclass(kw_only=True)
class CaseHeader:
    """Root values of Case.bi4, Part_NNNN.bi4 and PartInfo.ibi4, in file order (spec §2.1, §2.2).

    Defaults are GenCase's. The solver sets real MapPos, PeriMode/AxisDiv 0 and
    ``symmetry``/``splitting`` (None = not written, as GenCase does).
    """

    piece: int = _v("Piece", TYPE_UINT, 0)
    npiece: int = _v("Npiece", TYPE_UINT, 1)
    run_code: str = _v("RunCode", TYPE_TEXT, "00000000")
    date: str = _v("Date", TYPE_TEXT, "???")
    app_name: str = _v("AppName", TYPE_TEXT, "pydsph")
    case_name: str = _v("CaseName", TYPE_TEXT, "Case")
    data2d: bool = _v("Data2d", TYPE_BOOL)
    #: y of the 2-D plane; GenCase always writes it (0 in 3-D); the solver compares it exactly.
    data2d_posy: float | None = _v("Data2dPosY", TYPE_DOUBLE, None)
    map_pos_min: Vec3 = _v("MapPosMin", TYPE_DOUBLE3, _ZERO3)
    map_pos_max: Vec3 = _v("MapPosMax", TYPE_DOUBLE3, _ZERO3)
    peri_mode: int = _v("PeriMode", TYPE_INT, 96)
    peri_xinc: Vec3 = _v("PeriXinc", TYPE_DOUBLE3, _ZERO3)
    peri_yinc: Vec3 = _v("PeriYinc", TYPE_DOUBLE3, _ZERO3)
    peri_zinc: Vec3 = _v("PeriZinc", TYPE_DOUBLE3, _ZERO3)
    axis_div: int = _v("AxisDiv", TYPE_INT, 99)
    case_np: int = _v("CaseNp", TYPE_ULLONG)
    case_nfixed: int = _v("CaseNfixed", TYPE_ULLONG)
    case_nmoving: int = _v("CaseNmoving", TYPE_ULLONG)
    case_nfloat: int = _v("CaseNfloat", TYPE_ULLONG)
    case_nfluid: int = _v("CaseNfluid", TYPE_ULLONG)
    case_pos_min: Vec3 = _v("CasePosMin", TYPE_DOUBLE3)
    case_pos_max: Vec3 = _v("CasePosMax", TYPE_DOUBLE3)
    np_dynamic: bool = _v("NpDynamic", TYPE_BOOL, False)
    reuse_ids: bool = _v("ReuseIds", TYPE_BOOL, False)
    dp: float | None = _v("Dp", TYPE_DOUBLE, None)
    h: float = _v("H", TYPE_DOUBLE)
    b: float | None = _v("B", TYPE_DOUBLE, None)
    rhop0: float | None = _v("Rhop0", TYPE_DOUBLE, None)
    gamma: float | None = _v("Gamma", TYPE_DOUBLE, None)
    massbound: float | None = _v("MassBound", TYPE_DOUBLE, None)
    massfluid: float | None = _v("MassFluid", TYPE_DOUBLE, None)
    symmetry: bool | None = _v("Symmetry", TYPE_BOOL, None)
    splitting: bool | None = _v("Splitting", TYPE_BOOL, None)


# Types of the optional per-part values after DomainMax (spec §2.2: NpTotal, restart values
# and the -sv:info statistics), used when a statistic is given by name only.
STAT_TYPES: dict[str, int] = {
    "NpTotal": TYPE_ULLONG, "SymplecticDtPre": TYPE_DOUBLE, "DemDtForce": TYPE_DOUBLE,
    **{k: TYPE_DOUBLE for k in ("dtmean", "dtmin", "dtmax", "dterror", "timesim")},
    **{k: TYPE_UINT for k in ("nct", "nctsize", "npsim", "npsize", "npnormal", "npsave", "npnew",
                              "noutpos", "noutrho", "noutmov", "npbin", "npbout", "npf", "npbper",
                              "npfper", "subdomain_count")},
    **{k: TYPE_LLONG for k in ("cpualloc", "nctalloc", "nctused", "npalloc", "npused")},
}


@dataclass(kw_only=True)
class PartValues:
    """Values of one ``PART_NNNN`` item (Part_NNNN.bi4, Case.bi4, PartInfo.ibi4; spec §2.2).

    ``stats`` holds, in order, every value after DomainMax (NpTotal, SymplecticDtPre, dtmean,
    nct, ...); their types come from :data:`STAT_TYPES` or, for values read from a file, from
    ``stat_types``.
    """

    cpart: int = _v("Cpart", TYPE_UINT)
    time: float = _v("TimeStep", TYPE_DOUBLE, 0.0)
    npok: int = _v("Npok", TYPE_UINT)
    nout: int = _v("Nout", TYPE_UINT, 0)
    step: int = _v("Step", TYPE_UINT, 0)
    runtime: float = _v("RunTime", TYPE_DOUBLE, 0.0)
    domain_min: Vec3 = _v("DomainMin", TYPE_DOUBLE3, _ZERO3)
    domain_max: Vec3 = _v("DomainMax", TYPE_DOUBLE3, _ZERO3)
    stats: dict[str, Any] = field(default_factory=dict)
    stat_types: dict[str, int] = field(default_factory=dict, repr=False)

    @classmethod
    def from_item(cls, item: Item) -> PartValues:
        """Read the values of a PART item (stats = every value the fixed fields do not name)."""
        known = {f.metadata["bi4"][1] for f in fields(cls) if "bi4" in f.metadata}
        extra = [v for v in item.values.values() if v.name not in known]
        return _from_item(cls, item, stats={v.name: v.value for v in extra},
                          stat_types={v.name: v.type for v in extra})

    def to_item(self, hide: bool = False) -> Item:
        """A PART_NNNN item holding these values (no arrays)."""
        item = _into_item(self, Item(_part_name(self.cpart), hide=hide))
        for name, value in self.stats.items():
            code = self.stat_types.get(name, STAT_TYPES.get(name))
            if code is None:
                raise ValueError(f"type of part statistic {name!r} unknown: give it in stat_types")
            item.set(name, code, value)
        return item


@dataclass
class PartData:
    """Particles of one Case.bi4 or Part_NNNN.bi4 file (spec §2.1, §2.2).

    Arrays are in file order (the solver's cell order, not sorted by Idp). ``pos`` is always
    float64 ``(N, 3)``; ``pos_double`` says whether the file stores ``Posd`` (double) or ``Pos``
    (float). ``arrays`` holds any further array (e.g. ``BoundNor``) as :class:`dsph.bi4.Array`.
    ``blocks`` is the Mk block table when known (Part_Head.ibi4 / Case.xml): a list of
    :class:`MkBlock` or ``dsph.casexml.ParticleBlock``.
    """

    head: CaseHeader
    values: PartValues
    idp: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    rhop: np.ndarray
    pos_double: bool = False
    arrays: dict[str, bi4.Array] = field(default_factory=dict)
    blocks: list[Any] | None = None
    source: str | None = field(default=None, repr=False, compare=False)

    @property
    def time(self) -> float:
        """Physical time [s] of this part."""
        return self.values.time

    @property
    def cpart(self) -> int:
        """Part number."""
        return self.values.cpart

    @property
    def step(self) -> int:
        """Number of steps done when this part was written."""
        return self.values.step

    @property
    def np(self) -> int:
        """Number of particles stored."""
        return len(self.idp)

    @property
    def counts(self) -> dict[str, int]:
        """Particles of the case per type: fixed, moving, floating, fluid (from the header)."""
        h = self.head
        return {"fixed": h.case_nfixed, "moving": h.case_nmoving, "floating": h.case_nfloat,
                "fluid": h.case_nfluid}

    @property
    def ptype(self) -> np.ndarray:
        """Type code (``dsph.constants.TYPE_*``: 0 fixed ... 3 fluid) per particle (spec §2.8)."""
        h = self.head
        return particle_types(self.idp, h.case_nfixed, h.case_nmoving, h.case_nfloat, h.case_nfluid)

    @property
    def mk(self) -> np.ndarray:
        """Mk per particle; needs the block table (``blocks``)."""
        if self.blocks is None:
            raise DsphError("Mk of the particles unknown: no block table (Part_Head.ibi4 or "
                            "Case.xml) was found", file=self.source)
        return particle_type_mk(self.idp, self.blocks)[1]

    def to_dataframe(self):
        """The particles as a pandas DataFrame, columns as PartVTK names them.

        Pos.x/y/z, Idp, Vel.x/y/z, Rhop, Type, then Mk when the block table is known, then
        any further per-particle array (``<name>`` or ``<name>.x/.y/.z``).
        """
        import pandas as pd

        cols: dict[str, np.ndarray] = {}
        for i, c in enumerate("xyz"):
            cols[f"Pos.{c}"] = self.pos[:, i]
        cols["Idp"] = self.idp
        for i, c in enumerate("xyz"):
            cols[f"Vel.{c}"] = self.vel[:, i]
        cols["Rhop"] = self.rhop
        cols["Type"] = self.ptype
        if self.blocks is not None:
            cols["Mk"] = self.mk
        for a in self.arrays.values():
            if a.type == TYPE_TEXT or a.count != self.np:
                continue                 # e.g. BoundNor covers the boundary particles only
            if a.data.ndim == 2:
                for i, c in enumerate("xyz"):
                    cols[f"{a.name}.{c}"] = a.data[:, i]
            else:
                cols[a.name] = a.data
        return pd.DataFrame(cols)


_PART_ARRAYS = ("Idp", "Pos", "Posd", "Vel", "Rhop")


def _get_pos(item: Item) -> tuple[np.ndarray, bool]:
    """Positions as float64 (N, 3) from ``Posd`` (double3) or ``Pos`` (float3), and which one."""
    if item.has_array("Posd"):
        return item.array("Posd", TYPE_DOUBLE3), True
    return item.array("Pos", TYPE_FLOAT3).astype(np.float64), False


def _set_pos(item: Item, pos: np.ndarray, pos_double: bool) -> None:
    """Store positions as ``Posd`` (double3) or ``Pos`` (float3)."""
    if pos_double:
        item.set_array("Posd", TYPE_DOUBLE3, pos)
    else:
        item.set_array("Pos", TYPE_FLOAT3, pos)


def _part_from_root(root: Item, path: str, blocks: list[Any] | None) -> PartData:
    parts = [c for c in root.items if c.name.startswith("PART_")]
    if len(parts) != 1:
        raise DsphError(f"expected one PART_NNNN item, found {len(parts)}", file=path,
                        element=root.name)
    item = parts[0]
    pos, pos_double = _get_pos(item)
    npok = item.get("Npok", TYPE_UINT)
    data = PartData(head=_from_item(CaseHeader, root), values=PartValues.from_item(item),
                    idp=item.array("Idp", TYPE_UINT), pos=pos, vel=item.array("Vel", TYPE_FLOAT3),
                    rhop=item.array("Rhop", TYPE_FLOAT), pos_double=pos_double,
                    arrays={k: a for k, a in item.arrays.items() if k not in _PART_ARRAYS},
                    blocks=blocks, source=path)
    for name in ("Idp", "Vel", "Rhop"):
        if item.arrays[name].count != npok:
            raise DsphError(f"array {name} holds {item.arrays[name].count} elements, Npok={npok}",
                            file=path, element=item.name)
    return data


def read_part(path: str | Path, blocks: Sequence[Any] | None = None) -> PartData:
    """Read a ``Part_NNNN.bi4`` (or ``Case.bi4``) particle file.

    Parameters
    ----------
    path : the file.
    blocks : Mk block table; by default the one of ``Part_Head.ibi4`` beside the file, if any.
    """
    path = Path(path)
    if blocks is None:
        head_file = path.parent / "Part_Head.ibi4"
        blocks = read_part_head(head_file).blocks if head_file.is_file() else None
    return _part_from_root(bi4.read_bi4(path, CODE_PART), str(path),
                           None if blocks is None else list(blocks))


def read_case_bi4(path: str | Path, blocks: Sequence[Any] | None = None) -> PartData:
    """Read GenCase's ``Case.bi4`` (initial particles, ``Posd`` double positions; spec §2.1).

    ``blocks`` defaults to the particle blocks of the ``.xml`` of the same name beside it
    (``Case.xml``, read with :func:`dsph.casexml.read_casexml`), if there is one.
    """
    path = Path(path)
    xml = path.with_suffix(".xml")
    if blocks is None and xml.is_file():
        from dsph.casexml import read_casexml   # only when needed: the XML model is heavier

        blocks = read_casexml(xml).blocks
    return _part_from_root(bi4.read_bi4(path, CODE_PART), str(path),
                           None if blocks is None else list(blocks))


def part_root(data: PartData) -> Item:
    """The JPartDataBi4 item tree of ``data`` (root values, one PART item, its arrays)."""
    root = _into_item(data.head, Item(CODE_PART))
    item = data.values.to_item()
    root.items.append(item)
    item.set_array("Idp", TYPE_UINT, data.idp)
    _set_pos(item, data.pos, data.pos_double)
    item.set_array("Vel", TYPE_FLOAT3, data.vel)
    item.set_array("Rhop", TYPE_FLOAT, data.rhop)
    for a in data.arrays.values():
        item.arrays[a.name] = a
    return root


def write_part(path: str | Path, data: PartData) -> None:
    """Write ``data`` as a Part_NNNN.bi4 file, atomically (spec §2.2).

    ``values.npok`` must equal the number of particles; ``pos_double`` picks ``Posd``/``Pos``.
    """
    if data.values.npok != len(data.idp):
        raise ValueError(f"Npok={data.values.npok} but {len(data.idp)} particles given")
    for name, a in (("Pos", data.pos), ("Vel", data.vel), ("Rhop", data.rhop)):
        if len(a) != len(data.idp):
            raise ValueError(f"{name} holds {len(a)} particles, Idp {len(data.idp)}")
    bi4.write_bi4(path, part_root(data))


def write_case_bi4(path: str | Path, head: CaseHeader, idp: np.ndarray, pos: np.ndarray,
                   vel: np.ndarray, rhop: np.ndarray, bound_normals: np.ndarray | None = None) -> None:
    """Write GenCase's ``Case.bi4`` (spec §2.1), byte for byte as GenCase 5.4 does.

    ``PART_0000`` with zero time/step/domain (as GenCase writes them), arrays
    ``Idp, Posd (double3), Vel, Rhop`` and, with mDBC, ``BoundNor`` (one per boundary particle).
    Particles should be sorted by Idp (boundaries first, ids 0..Np-1), as the solver demands.
    """
    arrays = {}
    if bound_normals is not None:
        nbound = head.case_nfixed + head.case_nmoving + head.case_nfloat
        if len(bound_normals) != nbound:
            raise ValueError(f"BoundNor holds {len(bound_normals)} normals, the case has {nbound} "
                             "boundary particles")
        arrays["BoundNor"] = bi4.Array("BoundNor", TYPE_FLOAT3,
                                       np.ascontiguousarray(bound_normals, dtype="<f4").reshape(-1, 3))
    data = PartData(head=head, values=PartValues(cpart=0, npok=len(idp)), idp=idp, pos=pos,
                    vel=vel, rhop=rhop, pos_double=True, arrays=arrays)
    write_part(path, data)


# ---------------------------------------------------------------------------------------------
# List files: a head item, then one item per part (spec §1.9)
# ---------------------------------------------------------------------------------------------
def _read_list(path: str | Path, code: str) -> tuple[Item, list[Item]]:
    items = bi4.read_list(path, code)
    return items[0], items[1:]


def _write_list(path: str | Path, code: str, head: Item, parts: Sequence[Item]) -> None:
    bi4.write_list(path, [head, *parts], code)


def _append(path: str | Path, code: str, head: Item, part: Item) -> None:
    """Append ``part``; ``head`` is written only when the file does not exist yet."""
    bi4.append_list(path, part, code=code, root=head)


@dataclass
class PartInfo:
    """``PartInfo.ibi4``: run header (real RunCode/Date) and the values of every part (§2.3)."""

    head: CaseHeader
    parts: list[PartValues]

    @property
    def time(self) -> np.ndarray:
        """Time [s] of every part."""
        return np.array([p.time for p in self.parts], dtype=np.float64)

    def to_dataframe(self):
        """One row per part: Cpart, TimeStep, Npok, Nout, Step, RunTime and every statistic."""
        import pandas as pd

        return pd.DataFrame([{"Cpart": p.cpart, "TimeStep": p.time, "Npok": p.npok, "Nout": p.nout,
                              "Step": p.step, "RunTime": p.runtime, **p.stats} for p in self.parts])


def read_part_info(path: str | Path) -> PartInfo:
    """Read ``data/PartInfo.ibi4``."""
    head, parts = _read_list(path, CODE_PART_INFO)
    return PartInfo(_from_item(CaseHeader, head), [PartValues.from_item(p) for p in parts])


def write_part_info(path: str | Path, info: PartInfo) -> None:
    """Write a whole ``PartInfo.ibi4`` (atomic)."""
    _write_list(path, CODE_PART_INFO, _into_item(info.head, Item(CODE_PART)),
                [p.to_item(hide=True) for p in info.parts])


def append_part_info(path: str | Path, head: CaseHeader, part: PartValues) -> None:
    """Append one part (stored hide=1, as the solver does) to PartInfo.ibi4; create it if missing."""
    _append(path, CODE_PART_INFO, _into_item(head, Item(CODE_PART)), part.to_item(hide=True))


@dataclass(kw_only=True)
class PartHead:
    """``Part_Head.ibi4``: run header, constants and the Mk blocks (spec §2.4)."""

    fmt_version: int = _v("FmtVersion", TYPE_UINT, 180324)
    app_name: str = _v("AppName", TYPE_TEXT, "pydsph")
    date: str = _v("Date", TYPE_TEXT, "???")
    run_code: str = _v("RunCode", TYPE_TEXT, "00000000")
    case_name: str = _v("CaseName", TYPE_TEXT, "Case")
    data2d: bool = _v("Data2d", TYPE_BOOL)
    data2d_posy: float = _v("Data2dPosY", TYPE_DOUBLE, 0.0)
    npiece: int = _v("Npiece", TYPE_UINT, 1)
    first_part: int = _v("FirstPart", TYPE_UINT, 0)
    case_pos_min: Vec3 = _v("CasePosMin", TYPE_DOUBLE3)
    case_pos_max: Vec3 = _v("CasePosMax", TYPE_DOUBLE3)
    np_dynamic: bool = _v("NpDynamic", TYPE_BOOL, False)
    reuse_ids: bool = _v("ReuseIds", TYPE_BOOL, False)
    map_pos_min: Vec3 = _v("MapPosMin", TYPE_DOUBLE3)
    map_pos_max: Vec3 = _v("MapPosMax", TYPE_DOUBLE3)
    peri_mode: int = _v("PeriMode", TYPE_INT, 0)
    peri_xinc: Vec3 = _v("PeriXinc", TYPE_DOUBLE3, _ZERO3)
    peri_yinc: Vec3 = _v("PeriYinc", TYPE_DOUBLE3, _ZERO3)
    peri_zinc: Vec3 = _v("PeriZinc", TYPE_DOUBLE3, _ZERO3)
    #: 1 artificial, 2 laminar+SPS, 3 laminar.
    visco_type: int = _v("ViscoType", TYPE_UINT)
    visco_value: float = _v("ViscoValue", TYPE_FLOAT)
    visco_bound_factor: float = _v("ViscoBoundFactor", TYPE_FLOAT)
    symmetry: bool = _v("Symmetry", TYPE_BOOL, False)
    splitting: bool = _v("Splitting", TYPE_BOOL, False)
    dp: float = _v("Dp", TYPE_DOUBLE)
    h: float = _v("H", TYPE_DOUBLE)
    b: float = _v("B", TYPE_DOUBLE)
    gamma: float = _v("Gamma", TYPE_DOUBLE)
    rhop_zero: float = _v("RhopZero", TYPE_DOUBLE)
    massbound: float = _v("MassBound", TYPE_DOUBLE)
    massfluid: float = _v("MassFluid", TYPE_DOUBLE)
    gravity: Vec3 = _v("Gravity", TYPE_FLOAT3)
    case_np: int = _v("CaseNp", TYPE_ULLONG)
    case_nfixed: int = _v("CaseNfixed", TYPE_ULLONG)
    case_nmoving: int = _v("CaseNmoving", TYPE_ULLONG)
    case_nfloat: int = _v("CaseNfloat", TYPE_ULLONG)
    case_nfluid: int = _v("CaseNfluid", TYPE_ULLONG)
    blocks: list[MkBlock] = field(default_factory=list)


def read_part_head(path: str | Path) -> PartHead:
    """Read ``data/Part_Head.ibi4``; block begins are the running sum of the counts (§2.4)."""
    root = bi4.read_bi4(path, CODE_PART_HEAD)
    mkb = root.child("MkBlocks")
    blocks, begin = [], 0
    for i in range(mkb.get("Count", TYPE_UINT)):
        b = mkb.child(f"MkBlock_{i:03d}")
        count = b.get("Count", TYPE_UINT)
        blocks.append(MkBlock(b.get("Type", TYPE_TEXT).lower(), b.get("Mk", TYPE_UINT),
                              b.get("MkType", TYPE_UINT), begin, count))
        begin += count
    return _from_item(PartHead, root, blocks=blocks)


def write_part_head(path: str | Path, head: PartHead) -> None:
    """Write ``Part_Head.ibi4`` (atomic); blocks must be in id order (fixed..fluid)."""
    root = _into_item(head, Item(CODE_PART_HEAD))
    mkb = root.add_item("MkBlocks")
    mkb.set("Count", TYPE_UINT, len(head.blocks))
    for i, blk in enumerate(sorted(head.blocks, key=lambda b: b.begin)):
        b = mkb.add_item(f"MkBlock_{i:03d}")
        b.set("Type", TYPE_TEXT, blk.kind.capitalize())
        b.set("Mk", TYPE_UINT, blk.mk)
        b.set("MkType", TYPE_UINT, blk.mktype)
        b.set("Count", TYPE_UINT, blk.count)
    bi4.write_bi4(path, root)


# -- PartFloatInfo.ibi4 -------------------------------------------------------------------------
@dataclass(kw_only=True)
class FloatInfoHead:
    """Head item of ``PartFloatInfo.ibi4``: the floating bodies (spec §2.5); arrays per body."""

    app_name: str = _v("AppName", TYPE_TEXT, "pydsph")
    format_ver: int = _v("FormatVer", TYPE_UINT, 230729)
    main_file: bool = _v("MainFile", TYPE_BOOL, True)
    time_out: float = _v("TimeOut", TYPE_DOUBLE)
    mk_bound_first: int = _v("MkBoundFirst", TYPE_USHORT)
    ft_count: int = _v("FtCount", TYPE_UINT)
    fpt_count: int = _v("FptCount", TYPE_UINT, 0)
    mkbound: np.ndarray = _a("MkBound", TYPE_USHORT)
    beginp: np.ndarray = _a("Beginp", TYPE_UINT)
    countp: np.ndarray = _a("Countp", TYPE_UINT)
    mass: np.ndarray = _a("Mass", TYPE_FLOAT)
    massp: np.ndarray = _a("Massp", TYPE_FLOAT)
    radius: np.ndarray = _a("Radius", TYPE_FLOAT)


@dataclass(kw_only=True)
class FloatInfoPart:
    """State of every floating body at one output time (spec §2.5); arrays ``(FtCount, 3)``."""

    cpart: int = _v("Cpart", TYPE_UINT)
    time: float = _v("TimeStep", TYPE_DOUBLE)
    step: int = _v("Step", TYPE_UINT)
    center: np.ndarray = _a("center", TYPE_DOUBLE3)
    fvel: np.ndarray = _a("fvel", TYPE_FLOAT3)
    fomega: np.ndarray = _a("fomega", TYPE_FLOAT3)
    facelin: np.ndarray = _a("facelin", TYPE_FLOAT3)
    faceang: np.ndarray = _a("faceang", TYPE_FLOAT3)
    extforcelin: np.ndarray = _a("extforcelin", TYPE_FLOAT3)
    extforceang: np.ndarray = _a("extforceang", TYPE_FLOAT3)
    fluforcelin: np.ndarray = _a("fluforcelin", TYPE_FLOAT3)
    fluforceang: np.ndarray = _a("fluforceang", TYPE_FLOAT3)
    preacelin: np.ndarray = _a("preacelin", TYPE_FLOAT3)
    preaceang: np.ndarray = _a("preaceang", TYPE_FLOAT3)
    fpt_mkbound: np.ndarray | None = _a("FptMkbound", TYPE_USHORT, optional=True)
    fpt_pos: np.ndarray | None = _a("FptPos", TYPE_DOUBLE3, optional=True)
    fpt_force: np.ndarray | None = _a("FptForce", TYPE_FLOAT3, optional=True)


def _buffered_parts(cls: type, item: Item) -> list:
    """Records of one appended item of a floating / motion-reference list file.

    A buffered item (value ``Count``, spec §2.5; DualSPHysics writes its extra-output files
    ``PartFloatInfo2.ibi4`` / ``PartMotionRef2.ibi4`` so) holds Count time-major records: arrays
    ``TimeStep``/``Step`` and every other array Count times longer; without ``Count`` it is one
    record (``cls`` with values Cpart, TimeStep, Step).
    """
    count = item.get("Count", TYPE_UINT, default=None)
    if count is None:
        return [_from_item(cls, item)]
    cpart = item.get("Cpart", TYPE_UINT)
    times = item.array("TimeStep", TYPE_DOUBLE)
    steps = item.array("Step", TYPE_UINT)
    out = []
    for k in range(count):
        kw = {}
        for f in fields(cls):
            kind, name, code = f.metadata["bi4"]
            if kind == "a" and item.has_array(name):
                data = item.array(name, code)
                kw[f.name] = np.split(data, count)[k]
        out.append(cls(cpart=cpart, time=float(times[k]), step=int(steps[k]), **kw))
    return out


def _buffered_item(parts: Sequence[Any]) -> Item:
    """The item DualSPHysics appends for records of one PART number (``JPartFloatInfoBi4Save`` /
    ``JPartMotRefBi4Save::SaveStoredData``): one record is a plain ``PART_%04u`` item; several are
    the buffered variant (values ``Cpart``, ``Count``; arrays ``TimeStep``, ``Step``, then the
    record arrays concatenated time-major)."""
    if not parts:
        raise ValueError("no records to append")
    cpart = parts[0].cpart
    if any(p.cpart != cpart for p in parts):
        raise ValueError("the records of one buffered item must share their Cpart")
    item = Item(_part_name(cpart), hide=True)
    if len(parts) == 1:
        return _into_item(parts[0], item)
    item.set("Cpart", TYPE_UINT, cpart)
    item.set("Count", TYPE_UINT, len(parts))
    item.set_array("TimeStep", TYPE_DOUBLE, np.array([p.time for p in parts], dtype=np.float64))
    item.set_array("Step", TYPE_UINT, np.array([p.step for p in parts], dtype=np.uint32))
    for f in fields(parts[0]):
        kind, name, code = f.metadata["bi4"]
        values = [getattr(p, f.name) for p in parts]
        if kind != "a" or values[0] is None:
            continue
        item.set_array(name, code, np.concatenate([np.asarray(v) for v in values]))
    return item


def _float_parts(item: Item) -> list[FloatInfoPart]:
    """Records of one appended PartFloatInfo item (plain or buffered, :func:`_buffered_parts`)."""
    return _buffered_parts(FloatInfoPart, item)


@dataclass
class FloatInfo:
    """``PartFloatInfo.ibi4`` / ``PartFloatInfo2.ibi4``: bodies and their state per part."""

    head: FloatInfoHead
    parts: list[FloatInfoPart]

    @property
    def time(self) -> np.ndarray:
        """Time [s] of every record."""
        return np.array([p.time for p in self.parts], dtype=np.float64)

    def series(self, name: str) -> np.ndarray:
        """Array ``name`` (e.g. ``"center"``, ``"fvel"``) of all records: shape (nrec, FtCount, 3)."""
        return np.stack([getattr(p, name) for p in self.parts])


def read_float_info(path: str | Path) -> FloatInfo:
    """Read ``data/PartFloatInfo.ibi4`` (or PartFloatInfo2.ibi4)."""
    head, parts = _read_list(path, CODE_FLOAT_INFO)
    return FloatInfo(_from_item(FloatInfoHead, head), [r for p in parts for r in _float_parts(p)])


def write_float_info(path: str | Path, info: FloatInfo) -> None:
    """Write a whole PartFloatInfo file, one appended item per record (atomic)."""
    _write_list(path, CODE_FLOAT_INFO, _into_item(info.head, Item(CODE_FLOAT_INFO)),
                [_into_item(p, Item(_part_name(p.cpart), hide=True)) for p in info.parts])


def append_float_info(path: str | Path, head: FloatInfoHead, part: FloatInfoPart) -> None:
    """Append one record to a PartFloatInfo file; create it with ``head`` when missing."""
    _append(path, CODE_FLOAT_INFO, _into_item(head, Item(CODE_FLOAT_INFO)),
            _into_item(part, Item(_part_name(part.cpart), hide=True)))


def append_float_info_records(path: str | Path, head: FloatInfoHead, parts: Sequence[FloatInfoPart]) -> None:
    """Append the buffered records of one PART number as one item (plain when there is one);
    create the file with ``head`` when missing.  DualSPHysics writes ``PartFloatInfo2.ibi4`` so,
    and its loader wants the items' Cpart to grow by one."""
    _append(path, CODE_FLOAT_INFO, _into_item(head, Item(CODE_FLOAT_INFO)), _buffered_item(parts))


# -- PartOut_NNN.obi4 ---------------------------------------------------------------------------
@dataclass(kw_only=True)
class PartOutHead:
    """Head item of ``PartOut_NNN.obi4`` (spec §2.6)."""

    piece: int = _v("Piece", TYPE_UINT, 0)
    npiece: int = _v("Npiece", TYPE_UINT, 1)
    run_code: str = _v("RunCode", TYPE_TEXT, "00000000")
    date: str = _v("Date", TYPE_TEXT, "???")
    app_name: str = _v("AppName", TYPE_TEXT, "pydsph")
    data2d: bool = _v("Data2d", TYPE_BOOL)
    fmt_version: int = _v("FmtVersion", TYPE_UINT, 180320)
    block: int = _v("Block", TYPE_UINT, 0)
    map_pos_min: Vec3 = _v("MapPosMin", TYPE_DOUBLE3)
    map_pos_max: Vec3 = _v("MapPosMax", TYPE_DOUBLE3)
    rhop_min: float = _v("RhopMin", TYPE_FLOAT, 0.0)
    rhop_max: float = _v("RhopMax", TYPE_FLOAT, 0.0)
    case_np: int = _v("CaseNp", TYPE_ULLONG)
    case_nfixed: int = _v("CaseNfixed", TYPE_ULLONG)
    case_nmoving: int = _v("CaseNmoving", TYPE_ULLONG)
    case_nfloat: int = _v("CaseNfloat", TYPE_ULLONG)
    case_nfluid: int = _v("CaseNfluid", TYPE_ULLONG)


# Why a particle was excluded (PartOut ``Motive``, spec §2.6).
MOTIVE_POSITION = 1
MOTIVE_RHOP = 2
MOTIVE_MOVEMENT = 3


@dataclass(kw_only=True)
class PartOutPart:
    """Particles excluded since the previous part (spec §2.6); ``pos`` float64 (Nout, 3)."""

    cpart: int = _v("Cpart", TYPE_UINT)
    time: float = _v("TimeStep", TYPE_DOUBLE)
    nout: int = _v("Nout", TYPE_UINT)
    idp: np.ndarray = _a("Idp", TYPE_UINT)
    pos: np.ndarray
    vel: np.ndarray
    rhop: np.ndarray
    motive: np.ndarray
    pos_double: bool = False

    @classmethod
    def from_item(cls, item: Item) -> PartOutPart:
        """Read one appended PART item (``Pos`` float3 or ``Posd`` double3)."""
        pos, pos_double = _get_pos(item)
        return _from_item(cls, item, pos=pos, vel=item.array("Vel", TYPE_FLOAT3),
                          rhop=item.array("Rhop", TYPE_FLOAT),
                          motive=item.array("Motive", TYPE_UCHAR), pos_double=pos_double)

    def to_item(self) -> Item:
        """The appended item (hide=1): values, then Idp, Pos|Posd, Vel, Rhop, Motive."""
        item = _into_item(self, Item(_part_name(self.cpart), hide=True))
        _set_pos(item, self.pos, self.pos_double)
        item.set_array("Vel", TYPE_FLOAT3, self.vel)
        item.set_array("Rhop", TYPE_FLOAT, self.rhop)
        item.set_array("Motive", TYPE_UCHAR, self.motive)
        return item


@dataclass
class PartOut:
    """``PartOut_NNN.obi4``: head and the excluded particles of every part with exclusions."""

    head: PartOutHead
    parts: list[PartOutPart]


def read_part_out(path: str | Path) -> PartOut:
    """Read ``data/PartOut_NNN.obi4``."""
    head, parts = _read_list(path, CODE_PART_OUT)
    return PartOut(_from_item(PartOutHead, head), [PartOutPart.from_item(p) for p in parts])


def write_part_out(path: str | Path, out: PartOut) -> None:
    """Write a whole PartOut file (atomic); with no parts it is the head only, as at run start."""
    _write_list(path, CODE_PART_OUT, _into_item(out.head, Item(CODE_PART_OUT)),
                [p.to_item() for p in out.parts])


def append_part_out(path: str | Path, head: PartOutHead, part: PartOutPart) -> None:
    """Append the particles excluded at one part; create the file with ``head`` when missing."""
    _append(path, CODE_PART_OUT, _into_item(head, Item(CODE_PART_OUT)), part.to_item())


# -- PartMotionRef.ibi4 -------------------------------------------------------------------------
@dataclass(kw_only=True)
class MotionRefHead:
    """Head item of ``PartMotionRef.ibi4``: three reference particles per body (spec §2.7)."""

    app_name: str = _v("AppName", TYPE_TEXT, "pydsph")
    format_ver: int = _v("FormatVer", TYPE_UINT, 230729)
    main_file: bool = _v("MainFile", TYPE_BOOL, True)
    time_out: float = _v("TimeOut", TYPE_DOUBLE)
    mk_bound_first: int = _v("MkBoundFirst", TYPE_USHORT)
    mk_moving_count: int = _v("MkMovingCount", TYPE_UINT)
    mk_float_count: int = _v("MkFloatCount", TYPE_UINT)
    mk_count: int = _v("MkCount", TYPE_UINT)
    mkbound: np.ndarray = _a("MkBound", TYPE_USHORT)
    nid: np.ndarray = _a("Nid", TYPE_UINT)
    id: np.ndarray = _a("Id", TYPE_UINT)
    ps: np.ndarray = _a("Ps", TYPE_DOUBLE3)
    dis: np.ndarray = _a("Dis", TYPE_DOUBLE)


@dataclass(kw_only=True)
class MotionRefPart:
    """Positions of the reference particles at one part: ``posref`` (3*MkCount, 3)."""

    cpart: int = _v("Cpart", TYPE_UINT)
    time: float = _v("TimeStep", TYPE_DOUBLE)
    step: int = _v("Step", TYPE_UINT)
    posref: np.ndarray = _a("PosRef", TYPE_DOUBLE3)


@dataclass
class MotionRef:
    """``PartMotionRef.ibi4``: reference particles and their positions per part."""

    head: MotionRefHead
    parts: list[MotionRefPart]


def read_motion_ref(path: str | Path) -> MotionRef:
    """Read ``data/PartMotionRef.ibi4`` (or PartMotionRef2.ibi4, whose items may be buffered)."""
    head, parts = _read_list(path, CODE_MOTION_REF)
    return MotionRef(_from_item(MotionRefHead, head),
                     [r for p in parts for r in _buffered_parts(MotionRefPart, p)])


def write_motion_ref(path: str | Path, ref: MotionRef) -> None:
    """Write a whole PartMotionRef file (atomic)."""
    _write_list(path, CODE_MOTION_REF, _into_item(ref.head, Item(CODE_MOTION_REF)),
                [_into_item(p, Item(_part_name(p.cpart), hide=True)) for p in ref.parts])


def append_motion_ref(path: str | Path, head: MotionRefHead, part: MotionRefPart) -> None:
    """Append one part to PartMotionRef.ibi4; create it with ``head`` when missing."""
    _append(path, CODE_MOTION_REF, _into_item(head, Item(CODE_MOTION_REF)),
            _into_item(part, Item(_part_name(part.cpart), hide=True)))


def append_motion_ref_records(path: str | Path, head: MotionRefHead, parts: Sequence[MotionRefPart]) -> None:
    """Append the buffered records of one PART number as one item (``PartMotionRef2.ibi4``, as
    :func:`append_float_info_records`); create the file with ``head`` when missing."""
    _append(path, CODE_MOTION_REF, _into_item(head, Item(CODE_MOTION_REF)), _buffered_item(parts))
