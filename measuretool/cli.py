"""``measuretool``: particle data interpolated at points, with MeasureTool's command line (spec §4.4).

Example::

    measuretool -dirdata Case_out/data -points pts.txt -onlytype:-all,+fluid \\
        -vars:-all,+vel,+press -savecsv out/Measure

writes ``out/Measure_Vel.csv``, ``out/Measure_Press.csv`` and ``out/Measure_PointsDef.vtk``;
``-elevation[:threshold]`` gives ``<base>_Elevation.csv`` and ``<base>_EtaLinesDef.vtk``.
Every CSV is written once, at the end: a failure leaves no partial file.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dsph import vtkio
from dsph.cells import build_cell_list
from dsph.eos import tait_pressure
from dsph.errors import DsphError
from dsph.files import read_part
from dsph.kernels import KernelConstants
from dsph.toolargs import CommonOptions, Option, parse_plus_minus
from dsph.toolentry import tool_entry
from dsph.tooloptions import (ToolOption, common_rows, filter_rows, input_rows, interaction_rows,
                              kernel_sum_rows, set_number, set_path, table, vars_row)
from dsph.tooldata import DataSource
from dsph.toolselect import ParticleFilter
from dsph.toolvars import VARIABLES, particle_mass
from measuretool.elevation import HVARS, HvarsCsv
from measuretool.csvout import MeasureCsv
from measuretool.interpolate import kernel_sums, shepard
from measuretool.points import PointSet, parse_points_def, read_points_file, read_points_pos
from dsph.toolinteraction import InteractionOptions, interaction_kernel
from measuretool.track import Tracker

PROG = "measuretool"

# -vars key -> (label, unit, components); output files <base>_<label>.csv, in this order.
# The particle variables are PartVTK's (dsph.toolvars); Kcorr is the kernel sum at the point.
MVARS = {k: (VARIABLES[k].label, VARIABLES[k].unit, VARIABLES[k].ncomp)
         for k in ("vel", "vel.x", "vel.y", "vel.z", "vel.m", "rhop", "press", "mass", "vol")}
MVARS["kcorr"] = ("Kcorr", "-", 1)
DEFAULT_VARS = ["vel", "rhop", "press"]
# Columns of the particle value matrix that is interpolated.
_SOURCES = ["vel.x", "vel.y", "vel.z", "rhop", "press", "mass", "vol"]

@dataclass
class Config:
    source: DataSource = field(default_factory=DataSource)
    filter: ParticleFilter = field(default_factory=ParticleFilter)
    vars: list[str] | None = None
    points: PointSet | None = None
    pointspos: np.ndarray | None = None
    trackmk: int | None = None
    kclimit: float | None = None
    kcdummy: float = 0.0
    kcusedummy: bool = True
    interaction: InteractionOptions = field(default_factory=InteractionOptions)
    elevation: bool = False
    elev_threshold: float | None = None
    hvars: list[str] = field(default_factory=list)
    savecsv: Path | None = None
    savevtk: Path | None = None
    common: CommonOptions = field(default_factory=CommonOptions)


def _elevation(cfg: Config, opt: Option, reader) -> None:
    cfg.elevation = True
    cfg.elev_threshold = float(opt.number()) if opt.values else None


def _hvars(cfg: Config, opt: Option, reader) -> None:
    cfg.hvars = parse_plus_minus(opt, list(HVARS), cfg.hvars, {})


def _save_base(path: str) -> Path:
    p = Path(path)
    return p.with_suffix("") if p.suffix.lower() in (".csv", ".vtk") else p


_PTS, _OUT = "Measuring points", "Output"
OPTIONS = table(PROG, """-dirdata <dir> | -filedata <file.bi4> [input options]
    -points <file> | -pointsdef:<def> | -pointspos <file.csv> [options] -savecsv <base>""",
    "Particle data interpolated at points (Shepard-corrected kernel sums), with DualSPHysics "
    "MeasureTool's command line.", [
        input_rows(),
        ToolOption("points", " <file>", "points file (POINTS, POINTSLIST, POINTSENDLIST, MOVE, SCALE, "
                   "ROTATEAXIS, RESET)", set_path("points", read_points_file), group=_PTS),
        ToolOption("pointsdef", ":<def>", "the points inline: pt=x:y:z,ptls[x=x0:dx:nx,...],"
                   "ptels[x=x0:dx:xend,...]",
                   lambda cfg, opt, reader: setattr(cfg, "points", parse_points_def(opt.text)), group=_PTS),
        ToolOption("pointspos", " <file.csv>", "the point positions of every part (one line per part)",
                   set_path("pointspos", read_points_pos), group=_PTS),
        ToolOption("trackmk", ":<mk>", "the points move with the body of this mk",
                   set_number("trackmk", int), group=_PTS),
        filter_rows(),
        vars_row(list(MVARS), DEFAULT_VARS, group=_OUT,
                 default=f"{','.join(DEFAULT_VARS)}; none with -elevation"),
        ToolOption("elevation", "[:<threshold>]", "the free-surface elevation on every vertical line of "
                   "points: <base>_Elevation.csv", _elevation, default="threshold 0.4 in 2-D, 0.5 in 3-D",
                   group=_OUT),
        ToolOption("hvars", ":<list>", f"more free-surface values ({', '.join(HVARS)}); implies "
                   "-elevation", _hvars, group=_OUT),
        ToolOption("savecsv", " <base>", "<base>_<Var>.csv per variable and <base>_PointsDef.vtk",
                   set_path("savecsv", _save_base), group=_OUT),
        ToolOption("savevtk", " <base>", "<base>_NNNN.vtk per part: the points with the variables",
                   set_path("savevtk", _save_base), group=_OUT),
        kernel_sum_rows(kclimit={"default": "0.5"}),
        interaction_rows("distinter_2h", "distinter", group="Interpolation"),
        common_rows(),
    ], notes="-vars kcorr is the kernel sum at the point; the others are interpolated particle values.")


def parse_args(argv: list[str]) -> Config:
    """The configuration of one run from MeasureTool options."""
    cfg = OPTIONS.parse(Config(), argv)
    if cfg.points is None and cfg.pointspos is None:
        raise DsphError("no measuring points: give -points <file>, -pointsdef:<def> or -pointspos <file>")
    if cfg.savecsv is None and cfg.savevtk is None:
        raise DsphError("no output: give -savecsv <base> and/or -savevtk <base>")
    if cfg.hvars and not cfg.elevation:
        cfg.elevation = True
    if cfg.vars is None:
        # With -elevation and no -vars the real tool writes the elevation only (fixture logs).
        cfg.vars = [] if cfg.elevation else list(DEFAULT_VARS)
    if not cfg.vars and not cfg.elevation:
        raise DsphError("-vars selects no variable and -elevation is not given: nothing to measure",
                        element="-vars")
    return cfg


@dataclass
class _Run:
    """What one run needs besides the options."""

    cfg: Config
    kernel: KernelConstants
    base: Path
    lines: list[np.ndarray]
    csvs: dict[str, MeasureCsv] = field(default_factory=dict)
    elev: HvarsCsv | None = None


def _points_of_part(cfg: Config, k: int, tracker: Tracker | None, part, ptype, mk) -> np.ndarray:
    """Measuring points for the k-th processed part."""
    if cfg.pointspos is not None:
        if k >= len(cfg.pointspos):
            raise DsphError(f"-pointspos gives {len(cfg.pointspos)} lines of positions, "
                            f"part {part.cpart} is the {k + 1}-th processed", element="-pointspos")
        return cfg.pointspos[k]
    if tracker is not None:
        sel = mk == cfg.trackmk
        return tracker.points_at(part.idp[sel], part.pos[sel])
    return cfg.points.pos


def _measure_part(run: _Run, k: int, path: Path, blocks, tracker: Tracker | None) -> None:
    cfg = run.cfg
    part = read_part(path, blocks)
    ptype = part.ptype
    mk = part.mk if blocks is not None else None
    keep = cfg.filter.mask(part.idp, ptype, mk, part.pos, part.vel)
    head = part.head
    rhop = part.rhop[keep]
    mass = particle_mass(ptype[keep], head.massbound, head.massfluid)
    vol = (mass / rhop).astype(np.float32)
    vel = part.vel[keep]
    # Only the particle values the asked variables need are interpolated.
    needed = [s for s in _SOURCES if any(s == key or (s.startswith("vel.") and key.startswith("vel"))
                                         for key in cfg.vars)]
    src = {"vel.x": vel[:, 0], "vel.y": vel[:, 1], "vel.z": vel[:, 2], "rhop": rhop, "mass": mass,
           "vol": vol}
    if "press" in needed:
        src["press"] = tait_pressure(rhop, head.b, head.rhop0, head.gamma)
    points = _points_of_part(cfg, k, tracker, part, ptype, mk)
    pos = part.pos[keep]
    cells = build_cell_list(pos, run.kernel.dim, size=float(run.kernel.kernel_size))
    values = (np.stack([src[s] for s in needed], axis=1).astype(np.float32) if needed
              else np.zeros((len(pos), 0), dtype=np.float32))
    kc, sums = kernel_sums(points, cells, pos, vol, values, run.kernel)
    kclimit = 0.5 if cfg.kclimit is None else cfg.kclimit
    res = shepard(kc, sums, kclimit, cfg.kcdummy, cfg.kcusedummy)
    out = {s: res[:, i] for i, s in enumerate(needed)}
    out["kcorr"] = kc
    if "vel.x" in out:
        out["vel"] = np.stack([out["vel.x"], out["vel.y"], out["vel.z"]], axis=1)
        out["vel.m"] = np.sqrt((out["vel"] ** 2).sum(axis=1))
    for key, csv in run.csvs.items():
        csv.add(part.cpart, part.time, out[key])
    if run.elev is not None:
        run.elev.add(part.cpart, part.time, [points[line, 2] for line in run.lines],
                     [kc[line] for line in run.lines])
    if cfg.savevtk is not None:
        arrays = {MVARS[key][0]: np.asarray(out[key], dtype=np.float32) for key in cfg.vars}
        vtkio.write_legacy(run.base.with_name(f"{cfg.savevtk.name}_{part.cpart:04d}.vtk"),
                            vtkio.points_polydata(points.astype(np.float32), arrays))
    print(f"LoadData> {path}")


def _lines(points: PointSet) -> list[np.ndarray]:
    """Vertical lines of points: indices grouped by (x, y) in order of appearance, z ascending."""
    xy = points.pos[:, :2]
    _, first, inv = np.unique(xy, axis=0, return_index=True, return_inverse=True)
    groups = [np.nonzero(inv.ravel() == g)[0] for g in np.argsort(first)]
    return [g[np.argsort(points.pos[g, 2], kind="stable")] for g in groups]


def run(cfg: Config) -> None:
    """Measure every selected part, then write the files."""
    parts = cfg.source.parts()
    mk_types = cfg.source.mk_types()
    if (cfg.filter.mks is not None or cfg.trackmk is not None) and not mk_types:
        raise DsphError("Mk of the particles unknown: no Part_Head.ibi4 in the data folder and no "
                        "-filexml", element="-onlymk/-trackmk")
    cfg.filter.check_mks(mk_types)
    if cfg.trackmk is not None and cfg.trackmk not in mk_types:
        raise DsphError(f"mk {cfg.trackmk} does not exist; the case has mk "
                        f"{', '.join(map(str, sorted(mk_types)))}", element="-trackmk")
    blocks = cfg.source.blocks()
    first = read_part(parts[0][1], blocks)
    dim = 2 if first.head.data2d else 3
    kernel = interaction_kernel(first.head.h, dim, cfg.interaction.distinter_2h, cfg.interaction.distinter)
    pointset = (cfg.points if cfg.points is not None
                else PointSet(cfg.pointspos[0], [(0, cfg.pointspos.shape[1])]))
    base = cfg.savecsv if cfg.savecsv is not None else cfg.savevtk
    r = _Run(cfg, kernel, base, _lines(pointset) if cfg.elevation else [])
    cfg.common.make_dirs(base)
    if cfg.savecsv is not None:
        for key in cfg.vars:
            label, unit, ncomp = MVARS[key]
            r.csvs[key] = MeasureCsv(cfg.savecsv.with_name(f"{cfg.savecsv.name}_{label}.csv"),
                                     label, unit, ncomp, pointset.pos, cfg.common.sep)
    if cfg.elevation:
        thr = cfg.elev_threshold if cfg.elev_threshold is not None else (0.4 if dim == 2 else 0.5)
        r.elev = HvarsCsv(base, ["eta"] + [v for v in cfg.hvars if v != "eta"],
                             [pointset.pos[line[0]] for line in r.lines], thr, cfg.common.sep)
    print(f"Config> Data:{dim}D  KcLimit:{cfg.kclimit if cfg.kclimit is not None else 0.5}  "
          f"KcUseDummy:{cfg.kcusedummy}  KcDummy:{cfg.kcdummy:f}")
    print(f"Config> Interpolation points:{len(pointset.pos)}")
    tracker = Tracker(pointset.pos) if cfg.trackmk is not None else None
    for k, (_, path) in enumerate(parts):
        _measure_part(r, k, path, blocks, tracker)
    # Definition files first, then the CSVs: all after every part was measured.
    idx = {"Idx": np.arange(len(pointset.pos), dtype=np.uint32)}
    vtkio.write_legacy(base.with_name(f"{base.name}_PointsDef.vtk"),
                        vtkio.points_polydata(pointset.pos, idx, scalars="Idx"))
    if r.elev is not None:
        group_of = np.zeros(len(pointset.pos), dtype=np.int32)
        for g, (a, n) in enumerate(pointset.groups):
            group_of[a:a + n] = g
        vtkio.write_legacy(base.with_name(f"{base.name}_EtaLinesDef.vtk"),
                            vtkio.lines_polydata(np.array([pointset.pos[ln[0]] for ln in r.lines]),
                                                  np.array([pointset.pos[ln[-1]] for ln in r.lines]),
                                                  group_of[[ln[0] for ln in r.lines]]))
        if cfg.savecsv is not None:
            r.elev.write()
            for path in r.elev.paths():
                print(f"SaveCSV> {path}")
    for c in r.csvs.values():
        c.write()
        print(f"SaveCSV> {c.path}")


#: Entry point of ``measuretool`` (console script and ``python -m measuretool``).
main = tool_entry(OPTIONS, parse_args, run)


if __name__ == "__main__":
    sys.exit(main())
