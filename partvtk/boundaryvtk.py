"""``boundaryvtk``: GenCase's boundary shapes moved as the solver moved the bodies, DualSPHysics
BoundaryVTK's command line.

Examples (the DualSPHysics example scripts)::

    boundaryvtk -loadvtk AutoActual -motiondata Case_out/data -savevtkdata out/Floating -onlytype:floating
    boundaryvtk -loadvtk AutoActual -motiondata Case_out/data -savevtkdata out/MotionPiston -onlymk:21
    boundaryvtk -loadvtk Case_out/Case__Actual.vtk -loadvtk extra.vtk -savevtk out/Shapes.vtk

Options (names are case-insensitive):

* ``-loadvtk <file.vtk|file.vtp>`` (repeatable): shape file(s) with an ``Mk`` cell (or point) array,
  as GenCase's ``<shapeout>`` writes them (legacy POLYDATA: polygons, cell data ``Mk`` as SCALARS
  and ``ObjId``; fixtures ``gencase/*/Case__Actual.vtk``). ``-loadvtk AutoActual`` /
  ``AutoDp`` load ``<Case>__Actual.vtk`` / ``<Case>__Dp.vtk``: beside the XML of ``-filexml``
  (``<dir>/<stem>__Actual.vtk``), else in the folder above ``-motiondata`` named after the
  ``CaseName`` of its ``Part_Head.ibi4`` (GenCase writes ``<dirout>/<Case>.xml`` and
  ``<Case>__Actual.vtk``, the solver ``<dirout>/data``), else the one ``*__Actual.vtk`` there.
* ``-motiondata <dir>``: the solver's data folder (``Part_Head.ibi4``, ``PartMotionRef.ibi4``,
  ``PartFloatInfo.ibi4``); ``-filexml <Case.xml>``: the Mk blocks when the folder has no
  ``Part_Head.ibi4``.
* ``-onlymk:<list>`` (``10-15,20``), ``-onlytype:<list>`` (``fixed``, ``moving``, ``floating``,
  ``fluid``, ``bound``, ``all``; a list starting with a bare or ``+`` name starts from nothing, as the
  scripts' ``-onlytype:floating`` means "the floating shapes only"; one starting with ``-`` starts
  from all, as PartVTK's ``-onlytype:-all,+fluid``): the shapes kept, by their ``Mk``.
* ``-savevtk <file.vtk>``: the kept shapes as loaded (t = 0).
* ``-savevtkdata <base>``: ``<base>_NNNN.vtk`` per PART (``-first:n``/``-last:n``) with the shapes
  of moving and floating bodies moved; fixed shapes are written where they are.
* ``-csvsep``, ``-createdirs:0|1``, ``-threads``, ``-opt <file>`` as every tool.

How the motion is applied (there is no real BoundaryVTK output among the fixtures: this is the
rigid-body motion the solver applied, as its files record it):

* ``PartFloatInfo.ibi4`` stores for every body and PART the centre ``center`` (and fvel, fomega,
  forces) but **no orientation**. The orientation comes from ``PartMotionRef.ibi4``: three
  reference particles per moving and floating body (head arrays ``Ps``, their positions at the
  start of the run; per PART ``PosRef``, moving bodies first, then the floating ones, ``Nid`` of the
  three slots distinct; spec §2.7), as FloatingInfo takes its roll/pitch/yaw from it.
* A floating body moves as ``x' = c(t) + R(t) (x - c0)``: ``c(t)`` the PartFloatInfo centre of the
  PART, ``c0`` that of its first record (the start of the run), ``R(t)`` the rotation that best
  maps the reference vectors ``Ps - c0`` onto ``PosRef(t) - c(t)`` (least squares).
* A moving body (forced motion) moves as ``x' = m(t) + R(t) (x - m0)`` with ``m`` the mean of its
  reference particles (``Ps`` and ``PosRef(t)``) and R fitted on the vectors from it.
* 2-D runs (``Data2d`` of Part_Head.ibi4, else ``<data2d>`` of -filexml): R is the rotation about
  +y, ``theta = atan2(sum(u_z v_x - u_x v_z), sum(u_x v_x + u_z v_z))``; y is kept. 3-D: the Kabsch
  rotation (SVD, det +1). With one reference particle R is the identity.
* The PARTs are the records of ``PartMotionRef.ibi4`` (the solver writes one per PART with moving
  or floating bodies), else the ``Part_NNNN.bi4`` files of the folder (only fixed shapes asked).
  PartFloatInfo records are matched by PART number.
* The log prints, per body, the largest distance between the fitted motion of the reference
  particles and their recorded positions (0 for an exact rigid motion).

Output files: legacy binary POLYDATA (version 3.0, as GenCase's), float points, the cells and the
cell/point arrays of the input kept (``Mk`` the active SCALARS); points no kept cell uses are
dropped. ``-savevtk`` of every shape of a GenCase file gives that file again byte for byte.

Refused with a one-line error: a moving/floating shape without motion data (``-savevtkdata``
without ``-motiondata``, no ``PartMotionRef.ibi4``, a floating shape without
``PartFloatInfo.ibi4``, a body missing from those files), a restarted run (``FirstPart`` > 0: the
reference positions of such a run are those of the restart, not of GenCase's shapes), an
``-onlymk`` of no loaded shape, a selection with no shape, shape files that are not polydata or
lack ``Mk``. Shapes whose Mk is no particle block stay still and are dropped by any ``-onlytype``.
Not implemented: BoundaryVTK's other options (``-motiondatatime``, ``-savevtkdatan`` ...), no
fixture shows them.
"""
from __future__ import annotations

import contextlib
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import vtk
from vtk.util import numpy_support

from dsph import vtkio
from dsph.casexml import read_casexml
from dsph.constants import BLOCK_KINDS
from dsph.errors import DsphError
from dsph.files import (FloatInfo, MotionRef, PartHead, read_float_info, read_motion_ref,
                        read_part_head)
from dsph.rigidfit import fit_rigid_motion
from dsph.toolargs import CommonOptions, Option
from dsph.toolentry import tool_entry
from dsph.toolselect import TYPE_GROUPS
from dsph.tooloptions import ToolOption, common_rows, filter_rows, input_rows, set_path, table, the_config

PROG = "boundaryvtk"

_AUTO = {"autoactual": "Actual", "autodp": "Dp"}
_CELL_KINDS = ("verts", "lines", "polys", "strips")
_PART_NAME = re.compile(r"Part_(\d{4,})\.bi4$")
_TYPE_GROUPS = {**TYPE_GROUPS, "all": list(BLOCK_KINDS)}


@dataclass
class Config:
    loadvtk: list[str] = field(default_factory=list)
    filexml: Path | None = None
    motiondata: Path | None = None
    mks: np.ndarray | None = None
    types: list[str] | None = None    # None: no type filter
    first: int | None = None
    last: int | None = None
    savevtk: Path | None = None
    savevtkdata: Path | None = None   # base, without .vtk
    common: CommonOptions = field(default_factory=CommonOptions)


def _parse_types(opt: Option) -> list[str]:
    """``-onlytype`` list, left to right; a first token with ``-`` starts from all, else from none."""
    tokens = [t.strip().lower() for t in opt.text.split(",")]
    selected: set[str] = set(BLOCK_KINDS) if tokens and tokens[0].startswith("-") else set()
    for tok in tokens:
        sign, name = ("-", tok[1:]) if tok.startswith("-") else ("+", tok.lstrip("+"))
        members = _TYPE_GROUPS.get(name, [name] if name in BLOCK_KINDS else None)
        if not name or members is None:
            raise opt.fail(f"unknown type {name!r}; expected fixed, moving, floating, fluid, bound or all")
        (selected.update if sign == "+" else selected.difference_update)(members)
    if not selected:
        raise opt.fail("the type list selects no shape type")
    return [k for k in BLOCK_KINDS if k in selected]


def _onlytype(cfg: Config, opt: Option, reader) -> None:
    cfg.types = _parse_types(opt)


def _savevtkdata(path: str) -> Path:
    p = Path(path)
    return p.with_suffix("") if p.suffix.lower() == ".vtk" else p


_IN, _SEL, _OUT = "Input", "Selection of the shapes", "Output"
OPTIONS = table(PROG, """-loadvtk <file.vtk>|AutoActual|AutoDp [-loadvtk ...] [-motiondata <dir>] [options]
    -savevtk <file.vtk> | -savevtkdata <base>""",
    "GenCase's boundary shapes moved as the solver moved the bodies, with DualSPHysics BoundaryVTK's "
    "command line.", [
        ToolOption("loadvtk", " <file>|AutoActual|AutoDp", "shapes with an Mk array (GenCase <shapeout>); "
                   "AutoActual / AutoDp: <Case>__Actual.vtk / <Case>__Dp.vtk beside the case (repeatable)",
                   lambda cfg, opt, reader: cfg.loadvtk.append(reader.path(opt)), group=_IN),
        ToolOption("motiondata", " <dir>", "the solver's data folder (Part_Head, PartMotionRef, "
                   "PartFloatInfo .ibi4)", set_path("motiondata"), group=_IN),
        ToolOption("filexml", " <Case.xml>", "the case XML: the Mk blocks when the data folder has no "
                   "Part_Head.ibi4, and where AutoActual looks", set_path("filexml"), group=_IN),
        input_rows("first", "last", get=the_config, group=_IN),
        filter_rows("onlymk", get=the_config, group=_SEL,
                    onlymk={"meaning": "the shapes of these mk (10-15,20)"}),
        ToolOption("onlytype", ":<list>", "the shapes of these types (fixed, moving, floating, fluid, bound, "
                   "all); a list starting with '-' starts from all, else from none", _onlytype,
                   default="all", group=_SEL),
        ToolOption("savevtk", " <file.vtk>", "the selected shapes as loaded", set_path("savevtk"),
                   group=_OUT),
        ToolOption("savevtkdata", " <base>", "<base>_NNNN.vtk per PART, moving and floating shapes moved",
                   set_path("savevtkdata", _savevtkdata), group=_OUT),
        common_rows(),
    ])


def parse_args(argv: list[str]) -> Config:
    """The configuration of one run from BoundaryVTK options."""
    cfg = OPTIONS.parse(Config(), argv)
    if not cfg.loadvtk:
        raise DsphError("no shapes: give -loadvtk <file.vtk> or -loadvtk AutoActual")
    if cfg.savevtk is None and cfg.savevtkdata is None:
        raise DsphError("no output: give -savevtk <file.vtk> or -savevtkdata <base>")
    if cfg.savevtkdata is not None and cfg.motiondata is None:
        raise DsphError("-savevtkdata needs the solver's motion data: give -motiondata <data folder>",
                        element=f"-savevtkdata {cfg.savevtkdata}")
    return cfg


# -- shapes -------------------------------------------------------------------------------------
@dataclass
class Shapes:
    """Polydata in numpy form: points, cells per kind (offsets, connectivity) in vtk cell order
    (verts, lines, polys, strips), cell and point arrays, and the Mk of every cell and point."""

    points: np.ndarray                              # (n, 3) float64
    cells: dict[str, tuple[np.ndarray, np.ndarray]]
    cell_arrays: dict[str, np.ndarray]
    point_arrays: dict[str, np.ndarray]
    cell_scalars: str | None
    point_scalars: str | None
    cell_mk: np.ndarray                             # (ncells,) int64
    point_mk: np.ndarray                            # (n,) int64, -1 for points no cell uses

    @property
    def ncells(self) -> int:
        return len(self.cell_mk)

    def subset(self, keep: np.ndarray) -> Shapes:
        """The cells ``keep`` (bool per cell) and the points they use, in their original order."""
        cells, start = {}, 0
        used = np.zeros(len(self.points), dtype=bool)
        for kind in _CELL_KINDS:
            off, conn = self.cells[kind]
            n = len(off) - 1
            k = keep[start:start + n]
            start += n
            sizes = np.diff(off)[k]
            idx = np.repeat(k, np.diff(off))
            cells[kind] = (np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64), conn[idx])
            used[conn[idx]] = True
        remap = np.cumsum(used) - 1
        cells = {kind: (off, remap[conn]) for kind, (off, conn) in cells.items()}
        return Shapes(self.points[used], cells, {k: v[keep] for k, v in self.cell_arrays.items()},
                      {k: v[used] for k, v in self.point_arrays.items()}, self.cell_scalars,
                      self.point_scalars, self.cell_mk[keep], self.point_mk[used])

    def polydata(self, points: np.ndarray | None = None) -> vtk.vtkPolyData:
        """vtk polydata of these shapes (float points), ``points`` replacing the positions."""
        pos = np.ascontiguousarray(self.points if points is None else points, dtype=np.float32)
        poly = vtk.vtkPolyData()
        pts = vtk.vtkPoints()
        pts.SetData(vtkio.vtk_array("Points", pos))
        poly.SetPoints(pts)
        setters = {"verts": poly.SetVerts, "lines": poly.SetLines, "polys": poly.SetPolys,
                   "strips": poly.SetStrips}
        for kind in _CELL_KINDS:
            off, conn = self.cells[kind]
            if len(off) > 1:
                ca = vtk.vtkCellArray()
                ca.SetData(numpy_support.numpy_to_vtkIdTypeArray(off.astype(np.int64), deep=True),
                           numpy_support.numpy_to_vtkIdTypeArray(conn.astype(np.int64), deep=True))
                setters[kind](ca)
        for data, arrays, scalars in ((poly.GetCellData(), self.cell_arrays, self.cell_scalars),
                                      (poly.GetPointData(), self.point_arrays, self.point_scalars)):
            for name, values in arrays.items():
                data.AddArray(_vtk_array(name, values))
                if name == scalars:
                    data.SetActiveScalars(name)
        return poly


def _vtk_array(name: str, data: np.ndarray) -> vtk.vtkDataArray:
    """vtk array of the same type (dsph.vtkio for the usual types, numpy_support otherwise)."""
    try:
        return vtkio.vtk_array(name, data)
    except KeyError:
        arr = numpy_support.numpy_to_vtk(np.ascontiguousarray(data), deep=True)
        arr.SetName(name)
        return arr


@contextlib.contextmanager
def _quiet_vtk():
    """VTK's own error messages off (a bad file becomes one DsphError line instead)."""
    prev = vtk.vtkObject.GetGlobalWarningDisplay()
    vtk.vtkObject.GlobalWarningDisplayOff()
    try:
        yield
    finally:
        vtk.vtkObject.SetGlobalWarningDisplay(prev)


def _read_poly(path: Path) -> vtk.vtkPolyData:
    if not path.is_file():
        raise DsphError("shape file not found (expected a VTK polydata file with an Mk array)", file=path,
                        element="-loadvtk")
    with _quiet_vtk():
        if path.suffix.lower() == ".vtp":
            r = vtk.vtkXMLPolyDataReader()
            if not r.CanReadFile(str(path)):
                raise DsphError("not an XML VTK PolyData file", file=path, element="-loadvtk")
        else:
            g = vtk.vtkGenericDataObjectReader()
            g.SetFileName(str(path))
            if not g.IsFilePolyData():
                raise DsphError("not a legacy VTK POLYDATA file (expected a shape file as GenCase writes "
                                "with <shapeout>)", file=path, element="-loadvtk")
            r = vtk.vtkPolyDataReader()
            r.ReadAllScalarsOn()
            r.ReadAllFieldsOn()
        r.SetFileName(str(path))
        r.Update()
    poly = r.GetOutput()
    if poly is None or poly.GetNumberOfPoints() == 0 or poly.GetNumberOfCells() == 0:
        raise DsphError("no points or no cells read (expected the shapes of a GenCase shape file)",
                        file=path, element="-loadvtk")
    return poly


def _arrays(data: vtk.vtkDataSetAttributes) -> tuple[dict[str, np.ndarray], str | None]:
    out = {}
    for i in range(data.GetNumberOfArrays()):
        arr = data.GetArray(i)
        if arr is not None and arr.GetName():
            out[arr.GetName()] = numpy_support.vtk_to_numpy(arr).copy()
    sc = data.GetScalars()
    return out, (sc.GetName() if sc is not None else None)


def read_shapes(path: Path) -> Shapes:
    """One shape file; the ``Mk`` of every cell from its cell data, else from its first point."""
    poly = _read_poly(path)
    points = numpy_support.vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float64)
    cells = {}
    for kind, ca in zip(_CELL_KINDS, (poly.GetVerts(), poly.GetLines(), poly.GetPolys(), poly.GetStrips())):
        if ca is None or ca.GetNumberOfCells() == 0:
            cells[kind] = (np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64))
        else:
            cells[kind] = (numpy_support.vtk_to_numpy(ca.GetOffsetsArray()).astype(np.int64),
                           numpy_support.vtk_to_numpy(ca.GetConnectivityArray()).astype(np.int64))
    cell_arrays, cell_scalars = _arrays(poly.GetCellData())
    point_arrays, point_scalars = _arrays(poly.GetPointData())
    if "Mk" in cell_arrays and cell_arrays["Mk"].ndim == 1:
        cell_mk = cell_arrays["Mk"].astype(np.int64)
    elif "Mk" in point_arrays and point_arrays["Mk"].ndim == 1:
        firsts = np.concatenate([conn[off[:-1]] for off, conn in cells.values() if len(off) > 1])
        cell_mk = point_arrays["Mk"].astype(np.int64)[firsts]
    else:
        raise DsphError("no Mk array (expected cell data Mk, as in GenCase's shape files)", file=path,
                        element="-loadvtk")
    point_mk = np.full(len(points), -1, dtype=np.int64)
    ci = 0
    for (off, conn) in cells.values():
        n = len(off) - 1
        pm = np.repeat(cell_mk[ci:ci + n], np.diff(off))
        ci += n
        clash = (point_mk[conn] >= 0) & (point_mk[conn] != pm)
        if clash.any():
            j = int(np.nonzero(clash)[0][0])
            raise DsphError(f"point {int(conn[j])} is shared by shapes of Mk {int(point_mk[conn[j]])} and "
                            f"{int(pm[j])} (each Mk must have its own points)", file=path,
                            element="-loadvtk")
        point_mk[conn] = pm
    return Shapes(points, cells, cell_arrays, point_arrays, cell_scalars, point_scalars, cell_mk, point_mk)


def merge_shapes(parts: list[tuple[Path, Shapes]]) -> Shapes:
    """Several shape files as one; arrays present in every file are kept (types of the first)."""
    if len(parts) == 1:
        return parts[0][1]
    shapes = [s for _, s in parts]
    first = shapes[0]
    cnames = [k for k in first.cell_arrays if all(k in s.cell_arrays and s.cell_arrays[k].shape[1:]
                                                  == first.cell_arrays[k].shape[1:] for s in shapes)]
    pnames = [k for k in first.point_arrays if all(k in s.point_arrays and s.point_arrays[k].shape[1:]
                                                   == first.point_arrays[k].shape[1:] for s in shapes)]
    shift = np.cumsum([0] + [len(s.points) for s in shapes])
    cells = {}
    for kind in _CELL_KINDS:
        offs, conns, base = [np.zeros(1, dtype=np.int64)], [], 0
        for s, sh in zip(shapes, shift):
            off, conn = s.cells[kind]
            offs.append(off[1:] + base)
            conns.append(conn + sh)
            base += off[-1]
        cells[kind] = (np.concatenate(offs), np.concatenate(conns))

    def cell_cat(get):  # cell values in merged vtk order: all verts, all lines, ...
        out = []
        for kind in _CELL_KINDS:
            for s in shapes:
                k0 = sum(len(s.cells[k][0]) - 1 for k in _CELL_KINDS[:_CELL_KINDS.index(kind)])
                out.append(get(s)[k0:k0 + len(s.cells[kind][0]) - 1])
        return np.concatenate(out)

    cell_arrays = {k: cell_cat(lambda s, k=k: s.cell_arrays[k]).astype(first.cell_arrays[k].dtype)
                   for k in cnames}
    point_arrays = {k: np.concatenate([s.point_arrays[k] for s in shapes]).astype(first.point_arrays[k].dtype)
                    for k in pnames}
    return Shapes(np.concatenate([s.points for s in shapes]), cells, cell_arrays, point_arrays,
                  first.cell_scalars if first.cell_scalars in cnames else None,
                  first.point_scalars if first.point_scalars in pnames else None,
                  cell_cat(lambda s: s.cell_mk), np.concatenate([s.point_mk for s in shapes]))


# -- rigid motion -------------------------------------------------------------------------------
def rigid_motion(ref0: np.ndarray, ref: np.ndarray, data2d: bool, center0: np.ndarray | None = None,
                 center: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) with ``x' = R x + t``: the motion taking the reference particles ``ref0`` (k, 3) to
    ``ref`` (k, 3); about the body centre ``center0 -> center`` when given (floating bodies), else
    about the mean of the reference particles (moving bodies). The fit is :mod:`dsph.rigidfit`."""
    rot, c0, c1 = fit_rigid_motion(ref0, ref, data2d, center0, center)
    return rot, c1 - rot @ c0


@dataclass
class Body:
    """A moving or floating body of the motion files: its reference particles and centres."""

    mk: int
    kind: str
    ref0: np.ndarray                       # (k, 3) at the start of the run
    refs: dict[int, np.ndarray]            # cpart -> (k, 3)
    centers: dict[int, np.ndarray] | None = None   # floating: cpart -> centre
    center0: np.ndarray | None = None

    def motion(self, cpart: int, data2d: bool) -> tuple[np.ndarray, np.ndarray]:
        if self.centers is None:
            return rigid_motion(self.ref0, self.refs[cpart], data2d)
        return rigid_motion(self.ref0, self.refs[cpart], data2d, self.center0, self.centers[cpart])


@dataclass
class MotionData:
    """What ``-motiondata`` gives: header, Mk kinds, bodies, PART numbers and times."""

    folder: Path
    head: PartHead | None
    motion_ref: MotionRef | None
    float_info: FloatInfo | None
    times: dict[int, float]


def read_motion(folder: Path) -> MotionData:
    if not folder.is_dir():
        raise DsphError("motion data folder not found (expected the solver's data folder)", file=folder,
                        element="-motiondata")
    hp, mp, fp = (folder / n for n in ("Part_Head.ibi4", "PartMotionRef.ibi4", "PartFloatInfo.ibi4"))
    head = read_part_head(hp) if hp.is_file() else None
    if head is not None and head.first_part:
        raise DsphError(f"restarted run (FirstPart={head.first_part}): its reference positions are those "
                        "of the restart, not of GenCase's shapes; not supported", file=hp)
    mref = read_motion_ref(mp) if mp.is_file() else None
    finfo = read_float_info(fp) if fp.is_file() else None
    if mref is not None:
        times = {int(p.cpart): float(p.time) for p in mref.parts}
    else:
        times = {int(m.group(1)): 0.0 for p in folder.iterdir() if (m := _PART_NAME.fullmatch(p.name))}
    return MotionData(folder, head, mref, finfo, times)


#: The solver's body files -motiondata reads: what each gives, what a body missing from it lacks,
#: the bodies it is written for, whether the body needs a PART record in it (its first centre).
_BODY_FILES = {
    "PartMotionRef.ibi4": ("reference positions", "reference particles", "moving and floating bodies", False),
    "PartFloatInfo.ibi4": ("centre", "record", "floating bodies", True),
}


def _body_index(md: MotionData, name: str, data: MotionRef | FloatInfo | None, mk: int, kind: str) -> int:
    """Index of body ``mk`` among the bodies of file ``name`` (``mk_bound_first + mkbound``), or one
    line naming what is missing: the file, the body or (PartFloatInfo) any PART record."""
    gives, lacks, written_for, needs_part = _BODY_FILES[name]
    if data is None:
        raise DsphError(f"{gives} of the {kind} body mk {mk} not found (the solver writes this file for "
                        f"{written_for})", file=md.folder / name)
    mks = [int(m) + int(data.head.mk_bound_first) for m in data.head.mkbound]
    if mk not in mks or (needs_part and not data.parts):
        raise DsphError(f"no {lacks} of the {kind} body mk {mk} (the file has mk "
                        f"{', '.join(map(str, mks)) or 'none'})", file=md.folder / name)
    return mks.index(mk)


def _body(md: MotionData, mk: int, kind: str) -> Body:
    """The reference particles (and centres) of body ``mk``, or one line naming what is missing."""
    b = _body_index(md, "PartMotionRef.ibi4", md.motion_ref, mk, kind)
    h = md.motion_ref.head
    file_kind = "moving" if b < int(h.mk_moving_count) else "floating"
    if file_kind != kind:
        raise DsphError(f"mk {mk} is {kind} in the Mk blocks but {file_kind} in this file",
                        file=md.folder / "PartMotionRef.ibi4")
    nid = max(1, min(3, int(h.nid[b])))
    sl = slice(3 * b, 3 * b + nid)
    body = Body(mk, kind, np.asarray(h.ps, dtype=np.float64)[sl],
                {int(p.cpart): np.asarray(p.posref, dtype=np.float64)[sl] for p in md.motion_ref.parts})
    if kind == "floating":
        k = _body_index(md, "PartFloatInfo.ibi4", md.float_info, mk, kind)
        body.centers = {int(p.cpart): np.asarray(p.center, dtype=np.float64)[k] for p in md.float_info.parts}
        body.center0 = np.asarray(md.float_info.parts[0].center, dtype=np.float64)[k]
    return body


# -- run ----------------------------------------------------------------------------------------
def _auto_file(cfg: Config, kind: str, head: PartHead | None) -> Path:
    """``<Case>__Actual.vtk`` / ``__Dp.vtk`` for ``-loadvtk AutoActual`` / ``AutoDp``."""
    suffix = f"__{kind}.vtk"
    if cfg.filexml is not None:
        return cfg.filexml.with_name(cfg.filexml.stem + suffix)
    if cfg.motiondata is None:
        raise DsphError("-loadvtk Auto" + kind + " needs -motiondata <data folder> or -filexml <Case.xml> "
                        "to find the case", element="-loadvtk")
    base = cfg.motiondata.resolve().parent
    if head is not None and (base / (head.case_name + suffix)).is_file():
        return base / (head.case_name + suffix)
    found = sorted(base.glob("*" + suffix))
    if len(found) == 1:
        return found[0]
    name = (head.case_name if head is not None else "<Case>") + suffix
    what = f"several *{suffix} files there" if found else "not found"
    raise DsphError(f"{what} (-loadvtk Auto{kind}: the shape file GenCase writes with <shapeout file=\"\"> "
                    "beside the case, above the data folder)", file=base / name, element="-loadvtk")


def _mk_kinds(cfg: Config, md: MotionData | None) -> dict[int, str] | None:
    """Kind (fixed/moving/floating/fluid) of every mk: Part_Head.ibi4, else -filexml, else None."""
    if md is not None and md.head is not None:
        return {int(b.mk): b.kind.lower() for b in md.head.blocks}
    if cfg.filexml is not None:
        return {int(b.mk): b.kind.lower() for b in read_casexml(cfg.filexml).blocks}
    if md is not None and md.motion_ref is not None:
        h = md.motion_ref.head
        return {int(m) + int(h.mk_bound_first): ("moving" if i < int(h.mk_moving_count) else "floating")
                for i, m in enumerate(h.mkbound)}
    return None


def _data2d(cfg: Config, md: MotionData | None) -> bool:
    if md is not None and md.head is not None:
        return bool(md.head.data2d)
    if cfg.filexml is not None:
        return bool(read_casexml(cfg.filexml).constants.data2d)
    return False


def select(shapes: Shapes, cfg: Config, kinds: dict[int, str] | None) -> np.ndarray:
    """Bool per cell: the shapes kept by -onlymk and -onlytype."""
    keep = np.ones(shapes.ncells, dtype=bool)
    present = sorted({int(m) for m in shapes.cell_mk})
    if cfg.mks is not None:
        missing = [int(m) for m in cfg.mks if int(m) not in present]
        if len(missing) == len(cfg.mks):
            raise DsphError(f"no loaded shape has mk {', '.join(map(str, missing))} (the shapes have mk "
                            f"{', '.join(map(str, present))})", element="-onlymk")
        keep &= np.isin(shapes.cell_mk, cfg.mks)
    if cfg.types is not None:
        if kinds is None:
            raise DsphError("the type of the shapes is unknown: give -motiondata <data folder> "
                            "(Part_Head.ibi4) or -filexml <Case.xml>", element="-onlytype")
        keep &= np.isin(shapes.cell_mk, [m for m in present if kinds.get(m) in cfg.types])
    if not keep.any():
        types = ", ".join(f"{m} {(kinds or {}).get(m, 'unknown')}" for m in present)
        raise DsphError(f"no shape selected (the shapes have mk {types})", element="-onlymk/-onlytype")
    return keep


def run(cfg: Config) -> None:
    md = read_motion(cfg.motiondata) if cfg.motiondata is not None else None
    loaded = []
    for name in cfg.loadvtk:
        path = _auto_file(cfg, _AUTO[name.lower()], md.head if md else None) if name.lower() in _AUTO \
            else Path(name)
        sh = read_shapes(path)
        mks = ",".join(map(str, sorted(set(sh.cell_mk.tolist()))))
        print(f"LoadVTK> {path}  shapes:{sh.ncells}  mk:{mks}")
        loaded.append((path, sh))
    shapes = merge_shapes(loaded)
    kinds = _mk_kinds(cfg, md)
    shapes = shapes.subset(select(shapes, cfg, kinds))
    outputs = [p for p in (cfg.savevtk, cfg.savevtkdata) if p is not None]
    cfg.common.make_dirs(*outputs)
    for p in outputs:
        if not p.parent.is_dir():
            raise DsphError("output folder not found (-createdirs:0)", file=p.parent)
    if cfg.savevtk is not None:
        vtkio.write_legacy(cfg.savevtk, shapes.polydata())
        print(f"SaveVTK> {cfg.savevtk}  shapes:{shapes.ncells}")
    if cfg.savevtkdata is None:
        return
    data2d = _data2d(cfg, md)
    mks = sorted({int(m) for m in shapes.cell_mk})
    bodies = [_body(md, m, kinds[m]) for m in mks if kinds and kinds.get(m) in ("moving", "floating")]
    cparts = sorted(c for c in md.times if (cfg.first is None or c >= cfg.first)
                    and (cfg.last is None or c <= cfg.last))
    if not cparts:
        raise DsphError(f"no PART to write (PARTs in the motion data: "
                        f"{', '.join(map(str, sorted(md.times))) or 'none'}; -first/-last)", file=md.folder)
    for b in bodies:
        lack = [c for c in cparts if c not in b.refs or (b.centers is not None and c not in b.centers)]
        if lack:
            f = "PartFloatInfo.ibi4" if b.centers is not None and lack[0] in b.refs else "PartMotionRef.ibi4"
            raise DsphError(f"no record of PART {lack[0]} for the {b.kind} body mk {b.mk}",
                            file=md.folder / f)
        resid = max(float(np.abs(b.ref0 @ rot.T + t - b.refs[c]).max())
                    for c in cparts for rot, t in [b.motion(c, data2d)])
        print(f"Body mk {b.mk} ({b.kind}): {len(b.ref0)} reference particles, largest fit residual "
              f"{resid:.3e} m")
    for c in cparts:
        pos = shapes.points.copy()
        for b in bodies:
            sel = shapes.point_mk == b.mk
            rot, t = b.motion(c, data2d)
            moved = shapes.points[sel] @ rot.T + t
            if data2d:
                moved[:, 1] = shapes.points[sel, 1]
            pos[sel] = moved
        path = cfg.savevtkdata.with_name(f"{cfg.savevtkdata.name}_{c:04d}.vtk")
        vtkio.write_legacy(path, shapes.polydata(pos))
        print(f"SaveVTK> {path}  time:{md.times[c]:.6f}  shapes:{shapes.ncells}")


#: Entry point of ``boundaryvtk`` (console script and ``python -m partvtk.boundaryvtk``).
main = tool_entry(OPTIONS, parse_args, run)


if __name__ == "__main__":
    sys.exit(main())
