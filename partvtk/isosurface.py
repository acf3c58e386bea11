r"""``isosurface``: the free surface of the fluid as VTK, with DualSPHysics IsoSurface's command line.

Examples (DualSPHysics example scripts)::

    isosurface -dirin Case_out/data -saveiso Case_out/surface/Surface          # 3-D cases
    isosurface -dirin Case_out/data -saveslice Case_out/surface/Slices         # 2-D cases
    isosurface -dirin Case_out/data -saveiso out/Surface -vars:-all,vel,rhop,idp,type \
               -saveslice out/Slices -slicevec:0:0.1:0:0:1:0 -slice3pt:0:0:0:1:0.7:0:1:0.7:1

What is computed
----------------
On a regular grid of nodes :math:`\mathbf x_n` (spacing ``distnode_dp`` x dp, default 1 dp; or
``-distnode:<d>``) the mass field

.. math::
    M(\mathbf x_n) = \sum_b m_b\, W(\mathbf x_n-\mathbf x_b)\, \frac{m_b}{\rho_b}

is summed over the selected particles (default: fluid) within the kernel support 2h, with
DualSPHysics' Wendland kernel and the run's h (Part file header, :mod:`dsph.kernels`): the
uncorrected SPH interpolation of the particle mass, i.e. :math:`m\,k_c` for particles of one mass
:math:`m`, where :math:`k_c=\sum_b W_b m_b/\rho_b` is the kernel sum of MeasureTool. The surface is
the contour :math:`M = 0.5\,m_{fluid}` (``MassFluid`` of the header), extracted from the grid by
vtk (``vtkFlyingEdges3D``: triangles; in 2-D ``vtkFlyingEdges2D`` in the x-z plane: line
segments). ``-isovar:mass:v1,v2...`` gives the contours at the given masses instead.

Source: the IsoSurface help text (DualSPHysics/DualSPHysics ``doc/help/IsoSurface_Help.out``,
v5.0.037): "-saveiso ... isosurface calculated starting from a variable mass and using the limit
value. When limit value is not given, the threshold mass value of the fluid is considered
(0.5*fluid particle mass)"; node distance "-distnode_dp ... (option by default)"; interaction
distance ``-distinter_2h`` (1.0) / ``-distinter``; kernel correction ``-kclimit`` (0.05),
``-kcdummy`` (0), ``-kcusedummy`` (1); preselected types: fluid; preselected variables: vel.
The threshold is 0.5 m in 2-D too (the help makes no 2-D exception; MeasureTool's -elevation
default is 0.4 in 2-D). On a particle lattice :math:`k_c = 0.5` falls on the mid-plane between the
last particle layer and the next (void) one, i.e. on the face of the particle box (each particle
standing for a dp cube): the surface of a still column lies at its particle box.

Variables on the surface (``-vars``, default ``vel``): at every vertex, the Shepard-corrected
interpolation :math:`\sum_b\phi_bW_bV_b/k_c` when :math:`k_c \ge` kclimit, else kcdummy (or the
raw sum with ``-kcusedummy:0``) for ``vel``, ``rhop``, ``press`` (Tait pressure of each particle,
interpolated), ``mass``, ``vol``; ``idp``, ``type``, ``mk`` are those of the nearest selected
particle within the support (0 where there is none). Arrays are named as PartVTK's (``Vel``,
``Rhop``, ``Press``, ``Mass``, ``Vol``, ``Idp``, ``Type``, ``Mk``).

Options
-------
The rows of :data:`OPTIONS` (``isosurface -h`` prints them): input (``-dirin``, ``-casein``,
``-filexml``, ``-first``/``-last``/``-files``, ``-move``), filters (``-onlytype``, default fluid;
``-onlymk``, ``-onlypos``), ``-vars``, the kernel (``-distinter_2h``, ``-distinter``, ``-kc*``;
``-viscoart``/``-viscolam``/``-gravity`` accepted, unused), the grid (``-iso_limits``,
``-distnode_dp``, ``-distnode``) and the outputs (``-saveiso``, ``-isovar``, ``-saveslice`` with
its planes ``-slicevec``/``-slice3pt`` and ``-slicedata``).

Assumptions (no real IsoSurface output is among the fixtures; nothing below was compared with one)
----------------------------------------------------------------------------------------------------
* Files: ``<base>_NNNN.vtk`` per PART (a trailing ``.vtk`` of ``<base>`` is dropped), legacy
  binary POLYDATA like the other tools' (:func:`dsph.vtkio.write_legacy`), float points, the
  variables as point arrays (no active SCALARS). A PART without any surface (no particle
  selected, or none reaching the threshold) gives a valid file with no point.
* Grid: per PART, the box of the selected particles grown on every side by the first multiple of
  the node distance reaching the support 2h (so every surface closes inside the grid), nodes on
  multiples of the node distance from the lowest particle; with ``-iso_limits`` the nodes run from
  the given minimum by the node distance up to the maximum.
* 2-D (``Data2d``): the grid is the x-z plane at the case's y; ``-saveiso`` and ``-saveslice`` both
  write the iso-lines (the help: "The slice configuration is automatically defined for 2-D
  simulations"; given planes are ignored with a warning).
* 3-D ``-saveslice``: the isosurface cut by every ``-slicevec``/``-slice3pt`` plane
  (``vtkCutter``), all planes in one file per PART; point data interpolated along the cut edges
  (``interpolate``), copied from the nearest surface vertex (``nearest``) or dropped (``none``).
  ``-saveslice`` in 3-D without any plane is refused.
* ``-distinter_2h:f`` / ``-distinter:d`` scale h with the support (h' = support / 2), as
  pydsph's MeasureTool does.
* ``-move`` is added to the positions after the filters (``-onlypos`` sees the file positions).
* ``-isovar`` with several values writes every contour in the same file.
* The kernel is Wendland whatever the run's ``Kernel`` (as pydsph's MeasureTool; the help's
  "sum_wab_vol" is the kernel sum :math:`k_c`).

Checked (tests/test_isosurface.py): on the real DualSPHysics 5.4 dam break (fixtures, 2-D, dp 0.02)
the PART 0 iso-line lies 0.006 dp from the faces of the water column's particle box, and the area
it encloses is the fluid volume sum(m/rho) within 0.3 % at every PART; on a 3-D block of our
gencase the surface is closed, its top face within 0.015 dp of the box face (the edges are rounded
over ~h by the kernel: volume 0.90 of the box for 16 x 11 x 8 dp). Results do not depend on the
thread count.

Not supported (refused with a one-line error): ``-onlyposfile``, ``-isovar`` of a variable other
than ``mass``, ``-vars`` ``ace``/``vor``/user arrays, the PartVTK-only ``-filedata``, ``-onlyid``,
``-onlyvel``. The node and vertex sums are :mod:`dsph.pointsums` (MeasureTool's kernel sums: numba,
parallel over the points, each visiting the particles of its 3x3(x3) cells of :mod:`dsph.cells` in
cell order, so results do not depend on the thread count; in 2-D, distances in the x-z plane).
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import vtk
from vtk.util import numpy_support

from dsph import vtkio
from dsph.casexml import read_casexml
from dsph.cells import CellList, build_cell_list
from dsph.constants import TYPE_CODE
from dsph.eos import tait_pressure
from dsph.errors import DsphError
from dsph.files import PartData, read_case_bi4, read_part
from dsph.toolinteraction import InteractionOptions, interaction_kernel
from dsph.kernels import KernelConstants
from dsph.pointsums import node_sums, point_sums, shepard
from dsph.toolargs import CommonOptions, Option
from dsph.toolentry import tool_entry
from dsph.tooloptions import (ToolOption, common_rows, filter_rows, input_rows, interaction_rows,
                              kernel_sum_rows, positive, set_number, set_path, table, vars_row)
from dsph.tooldata import DataSource
from dsph.toolselect import ParticleFilter
from dsph.toolvars import VARIABLES, parse_vars, particle_mass

PROG = "isosurface"

#: ``-vars`` names, in output order (PartVTK's order, dsph.toolvars).
ISO_VARS = [k for k in VARIABLES if k in ("idp", "vel", "rhop", "press", "mass", "vol", "type", "mk")]
_INTERPOLATED = ("vel", "rhop", "press", "mass", "vol")   # Shepard-interpolated; others: nearest
_NOT_SUPPORTED_VARS = ("ace", "vor")
_SLICEDATA = ("none", "nearest", "interpolate")
#: The real tool's help (IsoSurface_Help.out): threshold 0.5 * fluid particle mass; kclimit 0.05.
MASS_THRESHOLD = 0.5
KCLIMIT = 0.05
#: Refuse grids larger than this (memory: 8 bytes a node, and the contouring).
MAX_NODES = 400_000_000


@dataclass
class Config:
    source: DataSource = field(default_factory=DataSource)
    casein: Path | None = None
    filter: ParticleFilter = field(default_factory=lambda: ParticleFilter(types=["fluid"]))
    vars: list[str] = field(default_factory=lambda: ["vel"])
    move: np.ndarray | None = None
    interaction: InteractionOptions = field(default_factory=InteractionOptions)
    kclimit: float = KCLIMIT
    kcdummy: float = 0.0
    kcusedummy: bool = True
    iso_limits: np.ndarray | None = None
    distnode_dp: float | None = None
    distnode: float | None = None
    isovalues: list[float] | None = None       # absolute masses (-isovar:mass:...)
    saveiso: Path | None = None
    saveslice: Path | None = None
    planes: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)  # (point, normal)
    slicedata: str = "interpolate"
    common: CommonOptions = field(default_factory=CommonOptions)


def _base(path: str) -> Path:
    p = Path(path)
    return p.with_suffix("") if p.suffix.lower() == ".vtk" else p


def _limits(opt: Option) -> np.ndarray:
    v = np.array(opt.numbers(6))
    if np.any(v[:3] > v[3:]):
        raise opt.fail("expected xmin:ymin:zmin:xmax:ymax:zmax with each min <= max")
    return v


def _plane_vec(opt: Option) -> tuple[np.ndarray, np.ndarray]:
    v = np.array(opt.numbers(6))
    if not np.linalg.norm(v[3:]) > 0:
        raise opt.fail("the normal vector of the plane is zero")
    return v[:3], v[3:] / np.linalg.norm(v[3:])


def _plane_3pt(opt: Option) -> tuple[np.ndarray, np.ndarray]:
    v = np.array(opt.numbers(9))
    p1, p2, p3 = v[:3], v[3:6], v[6:]
    n = np.cross(p2 - p1, p3 - p1)
    if not np.linalg.norm(n) > 0:
        raise opt.fail("the three points lie on one line: they define no plane")
    return p1, n / np.linalg.norm(n)


def _parse_isovar(opt: Option) -> list[float]:
    if len(opt.values) != 2 or opt.values[0].lower() != "mass":
        raise opt.fail("expected -isovar:mass:<v1,v2,...> (pydsph contours the mass field only)")
    try:
        values = [float(t) for t in opt.values[1].split(",")]
    except ValueError:
        raise opt.fail("expected a comma-separated list of masses after -isovar:mass:") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise opt.fail("expected a comma-separated list of masses after -isovar:mass:")
    return values


def _slicedata(cfg: Config, opt: Option, reader) -> None:
    mode = opt.text.lower()
    if mode not in _SLICEDATA:
        raise opt.fail(f"expected one of {', '.join(_SLICEDATA)}")
    cfg.slicedata = mode


def _setter(attr: str, parse) -> object:
    """Handler ``cfg.attr = parse(opt)``; ``attr`` a list: appended to."""
    def handler(cfg: Config, opt: Option, reader) -> None:
        value = parse(opt)
        if isinstance(getattr(cfg, attr), list):
            getattr(cfg, attr).append(value)
        else:
            setattr(cfg, attr, value)
    return handler


_UNUSED = "accepted, unused (only the variables ace and vor, which IsoSurface has not, need it)"
_GRID, _OUT = "Grid of the mass field", "Output"
OPTIONS = table(PROG, """-dirin <dir> | -casein <case> [options]
    -saveiso <base> [-isovar:mass:v1,v2...] | -saveslice <base> [-slicevec:...] [-slice3pt:...]""",
    "The free surface of the fluid (contour of the kernel-interpolated particle mass) as VTK, with "
    "DualSPHysics IsoSurface's command line.", [
        input_rows("dirdata", "filexml", "first", "last", "files",
                   dirdata={"name": "dirin", "aliases": ("dirdata",)}),
        ToolOption("casein", " <case>", "<case>.bi4 (GenCase output) as PART 0 instead of a data folder; "
                   "its Mk from -filexml or <case>.xml", set_path("casein"), group="Input"),
        ToolOption("move", ":<dx:dy:dz>", "shift the particle positions (after the filters)",
                   _setter("move", lambda opt: np.array(opt.numbers(3))), group="Input"),
        filter_rows("onlytype", "onlymk", "onlypos", onlytype={"default": "fluid"}),
        vars_row(ISO_VARS, ["vel"], lambda opt, cur: parse_vars(opt, cur, ISO_VARS, _NOT_SUPPORTED_VARS,
                                                                  "IsoSurface"), group="Filters"),
        interaction_rows("viscoart", "viscolam", "gravity", "distinter_2h", "distinter",
                         group="Kernel", viscoart={"meaning": _UNUSED}, viscolam={"meaning": _UNUSED},
                         gravity={"meaning": _UNUSED, "default": ""}),
        kernel_sum_rows(group="Kernel", kclimit={"default": f"{KCLIMIT:g}"}),
        ToolOption("iso_limits", ":<xmin:ymin:zmin:xmax:ymax:zmax>", "the grid spans this box",
                   _setter("iso_limits", _limits), default="the particles' box grown by 2h", group=_GRID),
        ToolOption("distnode_dp", ":<f>", "node distance f x dp",
                   set_number("distnode_dp", check=positive, expected="expected a positive value"),
                   default="1", group=_GRID),
        ToolOption("distnode", ":<d>", "node distance d [m]",
                   set_number("distnode", check=positive, expected="expected a positive value"), group=_GRID),
        ToolOption("saveiso", " <base>", "<base>_NNNN.vtk: the surface (mass = 0.5 x fluid particle mass)",
                   set_path("saveiso", _base), group=_OUT),
        ToolOption("isovar", ":mass:<v1,v2...>", "contour the mass field at these masses instead",
                   _setter("isovalues", _parse_isovar), group=_OUT),
        ToolOption("saveslice", " <base>", "<base>_NNNN.vtk: the surface cut by the planes (2-D: the "
                   "iso-lines)", set_path("saveslice", _base), group=_OUT),
        ToolOption("slicevec", ":<px:py:pz:vx:vy:vz>", "a slice plane by a point and its normal (repeatable)",
                   _setter("planes", _plane_vec), group=_OUT),
        ToolOption("slice3pt", ":<x1:y1:z1:x2:y2:z2:x3:y3:z3>", "a slice plane by three points (repeatable)",
                   _setter("planes", _plane_3pt), group=_OUT),
        ToolOption("slicedata", ":none|nearest|interpolate", "the surface variables on the slices",
                   _slicedata, default="interpolate", group=_OUT),
        common_rows(),
    ], refused={"onlyposfile": "this IsoSurface option is not implemented by pydsph"})


def parse_args(argv: list[str]) -> Config:
    """The configuration of one run from IsoSurface options."""
    cfg = OPTIONS.parse(Config(), argv)
    if cfg.saveiso is None and cfg.saveslice is None:
        raise DsphError("no output: give -saveiso <base> and/or -saveslice <base>")
    if cfg.casein is not None and (cfg.source.dirdata is not None or cfg.source.files is not None):
        raise DsphError("give either -dirin <dir> or -casein <case>, not both (nor -files with -casein)",
                        element="-casein")
    return cfg


# ---------------------------------------------------------------------------------------------
# One PART


@dataclass
class Selection:
    """The selected particles of one PART, with what the sums need."""

    dim: int
    pos: np.ndarray          # (n, 3) float64
    mass: np.ndarray         # float32
    rhop: np.ndarray         # float32
    vel: np.ndarray          # (n, 3) float32
    press: np.ndarray        # float32
    idp: np.ndarray
    ptype: np.ndarray
    mk: np.ndarray | None
    posy: float              # y of the 2-D plane


@dataclass
class Grid:
    """Nodes ``origin + (i, j, k) * d``, ``shape`` = (nx, ny, nz) (ny = 1 in 2-D)."""

    origin: np.ndarray
    d: float
    shape: np.ndarray

    @property
    def nnodes(self) -> int:
        return int(np.prod(self.shape))


def make_grid(sel: Selection, d: float, support: float, limits: np.ndarray | None) -> Grid:
    """The node grid of one PART (see the module docstring, "Grid")."""
    if limits is not None:
        lo, hi = limits[:3].astype(np.float64), limits[3:].astype(np.float64)
        n = np.floor((hi - lo) / d * (1 + 1e-12)).astype(np.int64) + 1
    else:
        k = math.ceil(support / d * (1 - 1e-12))
        pmin, pmax = sel.pos.min(axis=0), sel.pos.max(axis=0)
        lo = pmin - k * d
        n = np.floor((pmax - pmin) / d * (1 + 1e-12)).astype(np.int64) + 1 + 2 * k
    if sel.dim == 2:
        lo = lo.copy()
        lo[1] = sel.posy
        n[1] = 1
    grid = Grid(np.asarray(lo, dtype=np.float64), float(d), np.maximum(n, 1))
    if grid.nnodes > MAX_NODES:
        raise DsphError(f"the isosurface grid would have {grid.nnodes} nodes (node distance {d:g} m); "
                        "give a larger -distnode_dp / -distnode or -iso_limits", element="-distnode_dp")
    return grid


def mass_field(sel: Selection, cells: CellList, grid: Grid, kernel: KernelConstants) -> np.ndarray:
    """:math:`M = \\sum_b m_b W_b m_b/\\rho_b` at every node (float64, x fastest): the kernel sum of
    :mod:`dsph.pointsums` with the volume :math:`m_b^2/\\rho_b` (in 2-D, in the x-z plane)."""
    mvol = sel.mass * (sel.mass / sel.rhop)
    return node_sums(grid.origin, grid.d, grid.shape, cells, sel.pos, mvol, kernel)


def _points_polydata(poly: vtk.vtkPolyData, dim: int, posy: float) -> np.ndarray:
    """Contour points as float64 (n, 3) in case coordinates (2-D contours are in the x-(z as y) plane)."""
    if poly.GetNumberOfPoints() == 0:
        return np.zeros((0, 3))
    pts = numpy_support.vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float64)
    if dim == 2:
        pts = np.column_stack([pts[:, 0], np.full(len(pts), posy), pts[:, 1]])
    return pts


def contour(field: np.ndarray, grid: Grid, dim: int, values: list[float]) -> vtk.vtkPolyData:
    """Iso-contours of the node field: triangles (3-D) or line segments (2-D), float32 points."""
    image = vtk.vtkImageData()
    if dim == 2:   # the x-z grid as an x-y image
        image.SetDimensions(int(grid.shape[0]), int(grid.shape[2]), 1)
        image.SetOrigin(grid.origin[0], grid.origin[2], 0.0)
        image.SetSpacing(grid.d, grid.d, 1.0)
        algo = vtk.vtkFlyingEdges2D()
    else:
        image.SetDimensions(*(int(v) for v in grid.shape))
        image.SetOrigin(*grid.origin)
        image.SetSpacing(grid.d, grid.d, grid.d)
        algo = vtk.vtkFlyingEdges3D()
        algo.ComputeNormalsOff()
        algo.ComputeGradientsOff()
    image.GetPointData().SetScalars(vtkio.vtk_array("MassField", np.ascontiguousarray(field)))
    algo.SetInputData(image)
    algo.ComputeScalarsOff()
    algo.SetNumberOfContours(len(values))
    for i, v in enumerate(values):
        algo.SetValue(i, float(v))
    algo.Update()
    out = vtk.vtkPolyData()
    out.ShallowCopy(algo.GetOutput())
    out.GetPointData().Initialize()
    pts = _points_polydata(out, dim, grid.origin[1]).astype(np.float32)
    vpts = vtk.vtkPoints()
    vpts.SetData(vtkio.vtk_array("Points", pts.reshape(-1, 3)))
    out.SetPoints(vpts)
    return out


def vertex_arrays(sel: Selection, cells: CellList, kernel: KernelConstants, points: np.ndarray,
                  keys: list[str], kclimit: float, kcdummy: float, kcusedummy: bool
                  ) -> dict[str, np.ndarray]:
    """The ``-vars`` values at ``points`` (PartVTK labels, in ``ISO_VARS`` order)."""
    n = len(points)
    interp = [k for k in keys if k in _INTERPOLATED]
    cols: list[np.ndarray] = []
    for k in interp:
        src = {"vel": sel.vel, "rhop": sel.rhop, "press": sel.press, "mass": sel.mass,
               "vol": sel.mass / sel.rhop}[k]
        cols.append(np.asarray(src, dtype=np.float32).reshape(len(sel.pos), VARIABLES[k].ncomp))
    values = (np.concatenate(cols, axis=1) if cols else np.zeros((len(sel.pos), 0), dtype=np.float32))
    kc, sums, nearest = point_sums(points, cells, sel.pos, sel.mass / sel.rhop, values, kernel, nearest=True,
                                   plane=True)
    res = shepard(kc, sums, kclimit, kcdummy, kcusedummy)
    out: dict[str, np.ndarray] = {}
    col = 0
    has = nearest >= 0
    for k in keys:
        var = VARIABLES[k]
        if k in _INTERPOLATED:
            w = var.ncomp
            data = res[:, col:col + w]
            col += w
            out[var.label] = (data if w == 3 else data[:, 0]).astype(np.float32)
        else:
            src = {"idp": sel.idp, "type": sel.ptype, "mk": sel.mk}[k]
            data = np.zeros(n, dtype=var.dtype)
            data[has] = np.asarray(src)[nearest[has]]
            out[var.label] = data
    return out


def _attach(poly: vtk.vtkPolyData, arrays: dict[str, np.ndarray]) -> None:
    pd = poly.GetPointData()
    for name, data in arrays.items():
        pd.AddArray(vtkio.vtk_array(name, data))


def _float_points(poly: vtk.vtkPolyData) -> vtk.vtkPolyData:
    """``poly`` with float32 points (vtkCutter may give double ones)."""
    if poly.GetNumberOfPoints():
        pts = numpy_support.vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float32)
        vpts = vtk.vtkPoints()
        vpts.SetData(vtkio.vtk_array("Points", pts))
        poly.SetPoints(vpts)
    return poly


def slice_surface(surface: vtk.vtkPolyData, planes: list[tuple[np.ndarray, np.ndarray]],
                  mode: str) -> vtk.vtkPolyData:
    """The 3-D surface cut by every plane, appended in plane order (``-slicedata`` mode)."""
    append = vtk.vtkAppendPolyData()
    pieces = 0
    for point, normal in planes:
        if surface.GetNumberOfCells() == 0:
            break
        plane = vtk.vtkPlane()
        plane.SetOrigin(*point)
        plane.SetNormal(*normal)
        cutter = vtk.vtkCutter()
        cutter.SetCutFunction(plane)
        cutter.SetInputData(surface)
        cutter.GenerateTrianglesOff()
        cutter.Update()
        piece = vtk.vtkPolyData()
        piece.ShallowCopy(cutter.GetOutput())
        if piece.GetNumberOfPoints():
            append.AddInputData(piece)
            pieces += 1
    out = vtk.vtkPolyData()
    if pieces:
        append.Update()
        out.ShallowCopy(append.GetOutput())
    out = _float_points(out)
    if mode == "none":
        out.GetPointData().Initialize()
    elif mode == "nearest" and out.GetNumberOfPoints():
        locator = vtk.vtkStaticPointLocator()
        locator.SetDataSet(surface)
        locator.BuildLocator()
        pts = numpy_support.vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
        idx = np.array([locator.FindClosestPoint(p) for p in pts], dtype=np.int64)
        pd_in = surface.GetPointData()
        pd = out.GetPointData()
        pd.Initialize()
        for i in range(pd_in.GetNumberOfArrays()):
            src = numpy_support.vtk_to_numpy(pd_in.GetArray(i))
            pd.AddArray(vtkio.vtk_array(pd_in.GetArrayName(i), np.ascontiguousarray(src[idx])))
    return out


def _mk_types(blocks) -> dict[int, int]:
    return {b.mk: TYPE_CODE[b.kind.lower()] for b in (blocks or [])}


def select(cfg: Config, part: PartData, need_mk: bool) -> Selection:
    """The particles of ``part`` passing the filters, with -move applied."""
    ptype = part.ptype
    mk = part.mk if need_mk else None
    keep = cfg.filter.mask(part.idp, ptype, mk, part.pos, part.vel)
    head = part.head
    if head.massfluid is None or head.massbound is None:
        raise DsphError("the particle masses (MassFluid, MassBound) are not in the file header",
                        file=part.source)
    pos = part.pos[keep].astype(np.float64)
    if cfg.move is not None:
        pos = pos + cfg.move
    rhop = np.asarray(part.rhop, dtype=np.float32)[keep]
    mass = particle_mass(ptype[keep], head.massbound, head.massfluid)
    dim = 2 if head.data2d else 3
    if "press" in cfg.vars and None in (head.b, head.rhop0, head.gamma):
        raise DsphError("-vars:press needs B, Rhop0 and Gamma, which the file header lacks",
                        file=part.source)
    press = (tait_pressure(rhop, head.b, head.rhop0, head.gamma).astype(np.float32)
             if "press" in cfg.vars else np.zeros(len(rhop), dtype=np.float32))
    if dim == 2:
        posy = head.data2d_posy if head.data2d_posy is not None else (
            float(part.pos[0, 1]) if part.np else 0.0)
        posy += float(cfg.move[1]) if cfg.move is not None else 0.0
    else:
        posy = 0.0
    return Selection(dim, pos, mass, rhop, np.asarray(part.vel, dtype=np.float32)[keep], press,
                     np.asarray(part.idp)[keep], ptype[keep], None if mk is None else mk[keep], posy)


def process_part(cfg: Config, part: PartData, need_mk: bool, dp_head: float | None) -> None:
    """Compute and write the outputs of one PART."""
    head = part.head
    dim = 2 if head.data2d else 3
    sel = select(cfg, part, need_mk)
    kernel = interaction_kernel(head.h, dim, cfg.interaction.distinter_2h, cfg.interaction.distinter)
    dp = head.dp if head.dp is not None else dp_head
    if cfg.distnode is not None:
        d = cfg.distnode
    else:
        if dp is None:
            raise DsphError("dp is not in the file header nor in Part_Head.ibi4: give -distnode:<d>",
                            file=part.source)
        d = dp * (cfg.distnode_dp if cfg.distnode_dp is not None else 1.0)
    values = cfg.isovalues if cfg.isovalues is not None else [MASS_THRESHOLD * float(head.massfluid)]
    surface = vtk.vtkPolyData()
    if len(sel.pos):
        cells = build_cell_list(sel.pos, dim, size=float(kernel.kernel_size))
        grid = make_grid(sel, d, float(kernel.kernel_size), cfg.iso_limits)
        surface = contour(mass_field(sel, cells, grid, kernel), grid, dim, values)
        points = _points_polydata(surface, 3, 0.0)
        _attach(surface, vertex_arrays(sel, cells, kernel, points, cfg.vars, cfg.kclimit,
                                       cfg.kcdummy, cfg.kcusedummy))
    else:
        _attach(surface, vertex_arrays(sel, None, kernel, np.zeros((0, 3)), cfg.vars, cfg.kclimit,
                                       cfg.kcdummy, cfg.kcusedummy))
    ntri = surface.GetNumberOfCells()
    if cfg.saveiso is not None:
        path = cfg.saveiso.with_name(f"{cfg.saveiso.name}_{part.cpart:04d}.vtk")
        vtkio.write_legacy(path, surface)
        print(f"SaveIso> {path}  np:{len(sel.pos)}  {'lines' if dim == 2 else 'triangles'}:{ntri}")
    if cfg.saveslice is not None:
        path = cfg.saveslice.with_name(f"{cfg.saveslice.name}_{part.cpart:04d}.vtk")
        sliced = surface if dim == 2 else slice_surface(surface, cfg.planes, cfg.slicedata)
        vtkio.write_legacy(path, sliced)
        print(f"SaveSlice> {path}  lines:{sliced.GetNumberOfCells()}")


def _inputs(cfg: Config) -> tuple[list[tuple[int, Path]], object, float | None, dict[int, int]]:
    """(PART, file) list, Mk blocks, dp of Part_Head.ibi4 and the mk -> type table."""
    if cfg.casein is not None:
        path = cfg.casein if cfg.casein.suffix.lower() == ".bi4" else cfg.casein.with_name(
            cfg.casein.name + ".bi4")
        if not path.is_file():
            raise DsphError("case file not found (-casein takes the case name without .bi4)", file=path,
                            element="-casein")
        # The Mk blocks: -filexml <file>, else (also for AUTO) the <case>.xml beside the case.
        xml = (Path(cfg.source.filexml) if cfg.source.filexml
               and Path(cfg.source.filexml).name.upper() != "AUTO" else path.with_suffix(".xml"))
        if cfg.source.filexml and not xml.is_file():
            raise DsphError("case XML not found", file=xml, element="-filexml")
        blocks = list(read_casexml(xml).blocks) if xml.is_file() else None
        if not cfg.source.selects(0):
            raise DsphError("-casein gives PART 0 only, which -first/-last exclude", element="-casein")
        return [(0, path)], blocks, None, _mk_types(blocks)
    parts = cfg.source.parts()
    head = cfg.source.head()
    return parts, cfg.source.blocks(), (head.dp if head is not None else None), cfg.source.mk_types()


def run(cfg: Config) -> None:
    """Process every selected PART (files are written as each PART is done)."""
    parts, blocks, dp_head, mk_types = _inputs(cfg)
    need_mk = "mk" in cfg.vars or cfg.filter.mks is not None
    if need_mk and not mk_types:
        raise DsphError("Mk of the particles unknown: no Part_Head.ibi4 in the data folder and no "
                        "-filexml", element="-onlymk / -vars:mk")
    cfg.filter.check_mks(mk_types)
    outputs = [p for p in (cfg.saveiso, cfg.saveslice) if p is not None]
    cfg.common.make_dirs(*outputs)
    for p in outputs:
        if not p.parent.is_dir():
            raise DsphError("output folder not found (-createdirs:0)", file=p.parent)
    warned = False
    for cpart, path in parts:
        print(f"LoadData> {path}")
        part = read_case_bi4(path, blocks) if cfg.casein is not None else read_part(path, blocks)
        dim = 2 if part.head.data2d else 3
        if cfg.saveslice is not None and dim == 3 and not cfg.planes:
            raise DsphError("a 3-D case needs the slice planes: give -slicevec:... or -slice3pt:...",
                            element="-saveslice")
        if dim == 2 and cfg.planes and not warned:
            print("WARNING: -slicevec/-slice3pt are ignored in 2-D (the slice is the x-z plane)")
            warned = True
        process_part(cfg, part, need_mk, dp_head)


#: Entry point of ``isosurface`` (console script and ``python -m partvtk.isosurface``).
main = tool_entry(OPTIONS, parse_args, run)


if __name__ == "__main__":
    sys.exit(main())
