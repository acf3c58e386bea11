"""``computeforces``: fluid force on selected boundary particles, ComputeForces' command line (spec §4.5).

Examples::

    computeforces -dirdata Case_out/data -onlymk:20 -savecsv out/ForceCylinder
    computeforces -dirdata Case_out/data -onlymk:20 -cs:1000:5:0.1 -savecsv out/ForceCylinder
    computeforces -gaugecsv Case_out/GaugesForce_x.csv -cs:1000:5:0.1 -contact:0.01 -savecsv out/Cs
    computeforces -dirdata Case_out/data -onlymk:20 -momentaxisin:0.5:0:0.45:0.5:1:0.45:My -savecsv out/M

Moments (:mod:`measuretool.moments`): ``-momentaxis:x1:y1:z1:x2:y2:z2`` (old, intrinsic),
``-momentaxisin:x1:y1:z1:x2:y2:z2[:name]`` / ``-momentaxisex:...[:name]`` give
M = sum_i ((r_i - p1) x m_i a_i) . u about the axis through
p1 and p2 (``u`` the unit vector p1->p2); ``-momentin_xyz:x:y:z`` / ``-momentex_xyz:x:y:z`` the three
moments about the axes through the point parallel to x, y, z. Extrinsic (ex, e): the axis is fixed
in space; intrinsic (in, i): the axis moves with the selected body (given at the first part
processed, moved with the rigid motion fitted to the selected particles; = extrinsic for a fixed
boundary). Columns ``<name> [Nm]`` (``[Nm/m]`` in 2-D), one per moment in option order, after the
ComputeForces force/floating columns and before the pydsph ``-cs`` extras; default names
``Moment_iAxis<k>``/``Moment_eAxis<k>`` (k = 1-based moment count) and ``Moment_iMx``...``Moment_eMz``.

The CSV is written once, at the end (no partial file). ``-cs``/``-contact``/``-swl``/``-gaugecsv``
are pydsph extras for slamming studies (:mod:`measuretool.slamming`).
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

import numpy as np

from dsph import vtkio
from dsph.atomic import write_text
from dsph.cells import build_cell_list
from dsph.constants import TYPE_FLOATING, TYPE_FLUID
from dsph.eos import tait_pressure
from dsph.errors import DsphError, cli_entry
from dsph.files import PartData, read_float_info, read_part
from dsph.kernels import KernelConstants
from dsph.toolargs import CommonOptions, Option, tool_main
from dsph.tooloptions import (ToolOption, common_rows, filter_rows, input_rows, interaction_rows,
                              set_number, set_path, table)
from dsph.tooldata import DataSource
from dsph.toolinteraction import InteractionOptions, case_physics, interaction_kernel
from dsph.toolselect import ParticleFilter
from dsph.toolvars import particle_mass
from measuretool.csvout import force_header, force_row
from measuretool.forces import ForceModel, boundary_acceleration, total_force
from measuretool.moments import (MOMENT_OPTIONS, BodyFrame, MomentSpec, moment_columns, parse_moment,
                                 part_moments, particle_forces)
from measuretool.slamming import Scaling, contact_time

PROG = "computeforces"

@dataclass
class Config:
    source: DataSource = field(default_factory=DataSource)
    filter: ParticleFilter = field(default_factory=ParticleFilter)
    selected: bool = False
    interaction: InteractionOptions = field(default_factory=InteractionOptions)
    scaling: Scaling | None = None
    contact: float | None = None
    swl: float | None = None
    gaugecsv: Path | None = None
    savecsv: Path | None = None
    saveascii: Path | None = None
    savevtk: Path | None = None
    moments: list[MomentSpec] = field(default_factory=list)
    common: CommonOptions = field(default_factory=CommonOptions)


def _selects_boundary(cfg: Config, opt: Option, reader) -> None:
    cfg.selected |= opt.name in ("onlymk", "onlyid", "onlypos")


def _moment(cfg: Config, opt: Option, reader) -> None:
    for spec in parse_moment(opt, len(cfg.moments)):
        if any(m.name == spec.name for m in cfg.moments):
            raise opt.fail(f"a moment named {spec.name} is already defined")
        cfg.moments.append(spec)


_SEL = "Selection of the boundary particles (-onlymk, -onlyid or -onlypos needed)"
_MOM, _CS, _OUT = "Moments of the force", "Slamming (pydsph extras)", "Output"
_SELECT = {"then": _selects_boundary}
_MOMENTS = {
    "momentaxis": (":<x1:y1:z1:x2:y2:z2>", "moment about the axis p1->p2 moving with the body (old form)"),
    "momentaxisin": (":<x1:y1:z1:x2:y2:z2>[:<name>]", "moment about the axis p1->p2 moving with the body"),
    "momentaxisex": (":<x1:y1:z1:x2:y2:z2>[:<name>]", "moment about the axis p1->p2 fixed in space"),
    "momentin_xyz": (":<x:y:z>", "moments about the x, y, z axes through the point, moving with the body"),
    "momentex_xyz": (":<x:y:z>", "moments about the x, y, z axes through the point, fixed in space"),
}
OPTIONS = table(PROG, """-dirdata <dir> | -filedata <file.bi4> -onlymk:<list> [options] -savecsv <file>
    -gaugecsv <GaugesForce_x.csv> -cs:rho:v:r[:L] -contact:t0 -savecsv <file>""",
    "Fluid force on selected boundary particles (SPH momentum equation), with DualSPHysics "
    "ComputeForces' command line.", [
        input_rows(),
        filter_rows(group=_SEL, onlymk=_SELECT, onlyid=_SELECT, onlypos=_SELECT),
        interaction_rows(),
        [ToolOption(name, *_MOMENTS[name], _moment, group=_MOM) for name in MOMENT_OPTIONS],
        ToolOption("cs", ":<rho:v:r>[:<L>]", "adds C_S = Fz/(rho v^2 r L) and vt/r (L: the body length, 3-D)",
                   lambda cfg, opt, reader: setattr(cfg, "scaling", Scaling.parse(opt)), group=_CS),
        ToolOption("contact", ":<t0>", "contact time of vt/r", set_number("contact"),
                   default="when the body's lowest particle reaches the still water", group=_CS),
        ToolOption("swl", ":<z>", "still-water level", set_number("swl"),
                   default="the highest fluid particle of the first part", group=_CS),
        ToolOption("gaugecsv", " <GaugesForce_x.csv>", "add C_S and vt/r to a solver force-gauge CSV "
                   "(no Part files; needs -cs)", set_path("gaugecsv"), group=_CS),
        ToolOption("savecsv", " <file>", "the force of every part (.csv added when missing)",
                   set_path("savecsv"), group=_OUT),
        ToolOption("saveascii", " <file>", "the same as plain columns", set_path("saveascii"), group=_OUT),
        ToolOption("savevtk", " <base>", "<base>_NNNN.vtk per part: the selected particles with Ace",
                   set_path("savevtk"), group=_OUT),
        common_rows(),
    ], notes=("Moments: columns <name> [Nm] ([Nm/m] in 2-D) after the force columns, default names "
              "Moment_iAxis<k> / Moment_eAxis<k>, Moment_iMx ... Moment_eMz."),
    refused={name: "this ComputeForces option is not implemented by pydsph"
             for name in ("balance", "onlyposfile", "onlyidfile", "onlyzone")})


def parse_args(argv: list[str]) -> Config:
    """The configuration of one run from ComputeForces options."""
    cfg = OPTIONS.parse(Config(), argv)
    if cfg.savecsv is None and cfg.saveascii is None and cfg.savevtk is None:
        raise DsphError("no output: give -savecsv <file>, -saveascii <file> or -savevtk <base>")
    if cfg.gaugecsv is None and not cfg.selected:
        raise DsphError("no boundary selection: give -onlymk, -onlyid or -onlypos")
    if cfg.gaugecsv is not None and cfg.scaling is None:
        raise DsphError("-gaugecsv needs -cs:rho:v:r[:L]", element="-gaugecsv")
    if cfg.gaugecsv is not None and cfg.moments:
        raise DsphError("-gaugecsv takes no moment option", element="-gaugecsv")
    if cfg.gaugecsv is not None and cfg.savecsv is None:
        raise DsphError("-gaugecsv writes a CSV: give -savecsv <file>", element="-gaugecsv")
    return cfg


def _csv_path(p: Path) -> Path:
    return p if p.suffix.lower() == ".csv" else p.with_name(p.name + ".csv")


@dataclass
class _Setup:
    """Everything fixed over the parts."""

    kernel: KernelConstants
    model: ForceModel
    gravity: np.ndarray
    dim: int
    floating_mass: float | None      # body mass when the selection is one floating body
    massp: float                     # mass of a selected particle


def _setup(cfg: Config, first, ptype: np.ndarray, sel: np.ndarray, mk) -> _Setup:
    dim = 2 if first.head.data2d else 3
    cp = case_physics(cfg.source, first.head, cfg.interaction.visco, cfg.interaction.gravity)
    types = set(np.unique(ptype[sel]).tolist())
    floating_mass = None
    massp = float(np.float32(first.head.massbound))
    if TYPE_FLOATING in types:
        mks = np.unique(mk[sel]) if mk is not None else np.array([])
        if types != {TYPE_FLOATING} or len(mks) != 1:
            raise DsphError("the selection mixes floating particles with other boundaries or several "
                            "floating bodies; select one floating mk", element="-onlymk")
        floating_mass, massp = _floating_masses(cfg, int(mks[0]))
    kernel = interaction_kernel(first.head.h, dim, cfg.interaction.distinter_2h, cfg.interaction.distinter)
    return _Setup(kernel, cp.force_model(), cp.gravity, dim, floating_mass, massp)


def _floating_masses(cfg: Config, mk: int) -> tuple[float, float]:
    """(massbody, masspart) of floating mk from PartFloatInfo.ibi4, else from the case XML."""
    fi = cfg.source.folder / "PartFloatInfo.ibi4"
    if fi.is_file():
        h = read_float_info(fi).head
        k = np.nonzero(h.mkbound.astype(int) + int(h.mk_bound_first) == mk)[0]
        if len(k):
            return float(h.mass[k[0]]), float(h.massp[k[0]])
    xml = cfg.source.case_xml()
    if xml is not None:
        for blk in xml.blocks:
            if blk.mk == mk and blk.floating is not None:
                return float(np.float32(blk.floating.massbody)), float(np.float32(blk.floating.masspart))
    raise DsphError(f"mass of floating mk {mk} unknown: no PartFloatInfo.ibi4 and no -filexml",
                    element="-onlymk")


def _selected_parts(cfg: Config) -> Iterator[tuple[int, Path, PartData, np.ndarray, np.ndarray]]:
    """(part number, path, part, mk or None, selected boundary mask) of every selected Part file."""
    src = cfg.source
    parts = src.parts()
    mk_types = src.mk_types()
    if cfg.filter.mks is not None and not mk_types:
        raise DsphError("Mk of the particles unknown: no Part_Head.ibi4 and no -filexml", element="-onlymk")
    cfg.filter.check_mks(mk_types)
    blocks = src.blocks()
    for cpart, path in parts:
        part = read_part(path, blocks)
        mk = part.mk if blocks is not None else None
        sel = cfg.filter.mask(part.idp, part.ptype, mk, part.pos, part.vel) & (part.ptype != TYPE_FLUID)
        if not sel.any():
            raise DsphError("the filters select no boundary particle", file=path, element="-onlymk")
        yield cpart, path, part, mk, sel


def _fluid_top(part: PartData) -> float | None:
    """z of the highest fluid particle (the still-water level of a case at rest), None without fluid."""
    fl = part.ptype == TYPE_FLUID
    return float(part.pos[fl, 2].max()) if fl.any() else None


@dataclass
class PartForces:
    """Per-particle result of one part: ``force[i] = m_i a_i`` (float64) of the selected particles."""

    cpart: int
    path: Path
    part: PartData
    sel: np.ndarray
    ace: np.ndarray
    mass: np.ndarray
    force: np.ndarray
    setup: _Setup

    @property
    def idp(self) -> np.ndarray:
        return self.part.idp[self.sel]

    @property
    def pos(self) -> np.ndarray:
        return np.asarray(self.part.pos[self.sel], dtype=np.float64)


def iter_part_forces(cfg: Config) -> Iterator[PartForces]:
    """Accelerations and per-particle forces of the selection, part by part (Part files)."""
    setup = None
    for cpart, path, part, mk, sel in _selected_parts(cfg):
        ptype = part.ptype
        if setup is None:
            setup = _setup(cfg, part, ptype, sel, mk)
        fluid = ptype == TYPE_FLUID
        h = part.head
        press = tait_pressure(part.rhop, h.b, h.rhop0, h.gamma)
        cl = build_cell_list(part.pos[fluid], setup.dim, size=float(setup.kernel.kernel_size))
        ace = boundary_acceleration(part.pos[sel], part.vel[sel], part.rhop[sel], press[sel], cl,
                                    part.pos[fluid], part.vel[fluid], part.rhop[fluid], press[fluid],
                                    h.massfluid, setup.kernel, setup.model)
        mass = (np.full(int(sel.sum()), np.float32(setup.massp)) if setup.floating_mass is not None
                else particle_mass(ptype[sel], h.massbound, h.massfluid))
        yield PartForces(cpart, path, part, sel, ace, mass, particle_forces(ace, mass), setup)


def run_parts(cfg: Config) -> None:
    """Force per part from the Part files."""
    rows, times, zlow, fz, swl = [], [], [], [], cfg.swl
    setup = None
    frame = None
    for pf in iter_part_forces(cfg):
        cpart, path, part, sel, ace = pf.cpart, pf.path, pf.part, pf.sel, pf.ace
        if setup is None:
            setup = pf.setup
            swl = _fluid_top(part) if swl is None else swl
            if any(m.intrinsic for m in cfg.moments):
                frame = BodyFrame(pf.idp, pf.pos, setup.dim, tol=1e-3 * float(part.head.h))
        fluid = part.ptype == TYPE_FLUID
        force = total_force(ace, pf.mass)
        values = list(force) + [float(np.linalg.norm(force))]
        if setup.floating_mass is not None:
            weight = np.float64(np.float32(setup.floating_mass)) * setup.gravity.astype(np.float64)
            total = force + weight
            values += list(weight) + list(total) + [float(np.linalg.norm(total))]
        values += part_moments(cfg.moments, frame, pf.idp, pf.pos, pf.force)
        rows.append((cpart, part.time, int(sel.sum()), values))
        times.append(part.time)
        zlow.append(float(part.pos[sel, 2].min()))
        fz.append(force[2])
        if cfg.savevtk is not None:
            vtkio.write_legacy(cfg.savevtk.with_name(f"{cfg.savevtk.name}_{cpart:04d}.vtk"),
                                vtkio.points_polydata(part.pos[sel].astype(np.float32),
                                                       {"Idp": part.idp[sel], "Ace": ace}, scalars="Idp"))
        print(f"LoadData> {path}\nForces> n:{int(sel.sum())} x {int(fluid.sum())}")
    extra_names: list[str] = []
    if cfg.scaling is not None:
        t0 = _contact(cfg, times, zlow, swl)
        cs = cfg.scaling.cs(np.array(fz), setup.dim)
        pen = cfg.scaling.penetration(np.array(times), t0)
        rows = [(c, t, n, v + [cs[i], pen[i]]) for i, (c, t, n, v) in enumerate(rows)]
        extra_names = ["Cs [-]", "vt/r [-]"]
        print(f"Slamming> contact time t0={t0:g} s (still-water level {swl if swl is not None else '-'})")
    unit = "N/m" if setup.dim == 2 else "N"
    sep = cfg.common.sep
    moment_names = [moment_columns(cfg.moments, setup.dim, sep)] if cfg.moments else []
    head = sep.join([force_header(unit, setup.floating_mass is not None, sep)] + moment_names + extra_names)
    cfg.common.make_dirs(cfg.savecsv, cfg.saveascii)
    if cfg.savecsv is not None:
        text = head + "\n" + "".join(force_row(c, t, n, v, sep) + "\n" for c, t, n, v in rows)
        write_text(_csv_path(cfg.savecsv), text)
        print(f"SaveCSV> {_csv_path(cfg.savecsv)}")
    if cfg.saveascii is not None:
        ascii_rows = ["%10d %15.7E %10u" % (c, t, n) + "".join(" %20.12E" % x for x in v) + "\n"
                      for c, t, n, v in rows]
        write_text(cfg.saveascii, "".join(ascii_rows))


def _contact(cfg: Config, times: list[float], zlow: list[float], swl: float | None) -> float:
    """Contact time: ``-contact:t0``, else when the body's lowest particle reaches the still water."""
    if cfg.contact is not None:
        return cfg.contact
    if swl is None:
        raise DsphError("no fluid to find the still-water level: give -contact:t0 or -swl:z", element="-cs")
    return contact_time(np.array(times), np.array(zlow), swl, cfg.scaling.v)


def _lowest_points(cfg: Config) -> tuple[list[float], list[float], float | None]:
    """Part times, lowest z of the selected body and still-water level (-swl, else the highest fluid
    particle of the first part), from the Part files."""
    times, zlow, swl = [], [], cfg.swl
    for _, _, part, _, sel in _selected_parts(cfg):
        swl = _fluid_top(part) if swl is None else swl
        times.append(part.time)
        zlow.append(float(part.pos[sel, 2].min()))
    return times, zlow, swl


def run_gauge(cfg: Config) -> None:
    """``-gaugecsv``: Cs and vt/r added to a solver force-gauge CSV (spec gauges.md)."""
    import pandas as pd   # here: a second of start-up that only -gaugecsv needs

    try:
        df = pd.read_csv(cfg.gaugecsv, sep=";")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
        raise DsphError(f"not a force-gauge CSV: {e}", file=cfg.gaugecsv) from None
    need = ["time [s]", "forcez [N]"]
    missing = [c for c in need if c not in df.columns]
    if missing:
        raise DsphError(f"expected the force-gauge columns {need}, missing {missing}", file=cfg.gaugecsv,
                        line=1)
    if cfg.contact is None and not cfg.selected:
        raise DsphError("-gaugecsv needs the contact time: -contact:t0, or -dirdata with the body "
                        "selection (-onlymk) to find it", element="-contact")
    t0 = cfg.contact if cfg.contact is not None else _contact(cfg, *_lowest_points(cfg))
    dim = 3 if cfg.scaling.length is not None else 2
    df["Cs [-]"] = cfg.scaling.cs(df["forcez [N]"].to_numpy(), dim)
    df["vt/r [-]"] = cfg.scaling.penetration(df["time [s]"].to_numpy(), t0)
    cols = list(df.columns)
    lines = [cfg.common.sep.join(cols)]
    for row in df.itertuples(index=False):
        lines.append(cfg.common.sep.join(["%f" % row[0]] + ["%g" % v for v in row[1:]]))
    out = _csv_path(cfg.savecsv)
    cfg.common.make_dirs(out)
    write_text(out, "\n".join(lines) + "\n")
    print(f"SaveCSV> {out}")


@cli_entry(PROG)
def main(argv: list[str]) -> int:
    """Entry point of ``computeforces`` (console script and ``python -m measuretool.computeforces``)."""
    return tool_main(argv, OPTIONS.help(), lambda a: run(parse_args(a)))


def run(cfg: Config) -> None:
    """Forces from the Part files, or Cs added to a force-gauge CSV (``-gaugecsv``)."""
    if cfg.gaugecsv is not None:
        run_gauge(cfg)
    else:
        run_parts(cfg)


if __name__ == "__main__":
    sys.exit(main())
