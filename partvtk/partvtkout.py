"""``partvtkout``: the excluded particles of a run as VTK / CSV, DualSPHysics PartVTKOut's command line.

Examples::

    partvtkout -dirdata Case_out/data -savevtk out/PartFluidOut -savecsv out/PartFluidOut \\
               -saveresume out/PartFluidOut_Resume
    partvtkout -dirin Case_out/data -savevtk out/PartFluidOut -SaveResume out/_ResumeFluidOut

Input: ``<dirdata>/PartOut_000.obi4`` (and the further blocks ``PartOut_001.obi4`` ... when the
solver started new ones; spec §2.6), plus ``PartInfo.ibi4`` for the time of a PART at which no
particle was excluded. Options (PartVTKOut help text, spec §4.8; names are case-insensitive, so
the ``-SaveResume`` of the DualSPHysics scripts is ``-saveresume``):

* ``-dirdata <dir>`` or ``-dirin <dir>``; ``-first:<n>``, ``-last:<n>``; ``-filexml <file>`` is
  accepted and ignored (the real tool adds the Mk from it, a layout no fixture shows);
* ``-savevtk <base>``: ``<base>_NNNN.vtk`` per PART with every particle excluded up to that PART
  (``-onlynew``: only those excluded at that PART), legacy binary POLYDATA with ``Idp`` as
  SCALARS and ``Vel``, ``Rhop``, ``PartOut`` (PART of exclusion, unsigned_short), ``Motive``
  (1 position, 2 density, 3 velocity; unsigned_char) -- byte-identical to the real files;
* ``-savecsv <base>``: ``<base>.csv``, one row per excluded particle in file order,
  ``Pos.x [m];Pos.y [m];Pos.z [m];PartOut;Motive;Idp;Vel.x [m/s];Vel.y [m/s];Vel.z [m/s];Rhop [kg/m^3];``
  (no lines before the header, trailing separator, ``%15.7E`` / ``%u``);
* ``-saveresume <base>``: ``<base>.csv``, one row per PART
  ``Part;TimeStep [s];Nout;Nout_Pos;Nout_Rhop;Nout_Vel;Nout_Unknown`` (``%u;%f;%u...``, no
  trailing separator), Nout counting the particles excluded at that PART;
* ``-csvsep:0|1``, ``-createdirs:0|1``, ``-opt <file>`` as every tool.

Line ends are LF. (The real Windows build wrote the particle CSV with CRLF but the resume with
LF; a Linux build writes LF for both, like our other tools.)

What the fixtures do not show, and is assumed here:

* PARTs processed are 0 .. the last PART with excluded particles (the real log says
  ``Last PART with excluded particles: 4``), cut by ``-first``/``-last``; ``-first``/``-last``
  select the VTK files, the resume rows and the CSV rows (particles excluded at those PARTs),
  while a VTK still accumulates from PART 0.
* A PART without exclusions takes its time from ``PartInfo.ibi4`` (0 when that file is absent).
* A run with no excluded particles (the header-only ``PartOut_000.obi4`` the solver always
  writes) is not an error -- the official example scripts run PartVTKOut on every case and stop
  on a non-zero exit: it gives ``<base>_0000.vtk``, a resume with the PART 0 row and a CSV with
  the header only.
* A VTK of zero particles holds one dummy point (zeros), as the real ``PartFluidOut_0000.vtk``.
* A missing ``PartOut_000.obi4`` is an error (the solver always writes it, so the folder is not
  a solver data folder).

Not implemented (refused with a one-line error): ``-onlypos``, ``-limitpos``, ``-limitrhop``,
``-onlyzone`` -- no real output shows how they change the files.
"""
from __future__ import annotations

import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dsph import vtkio
from dsph.atomic import write_text
from dsph.errors import DsphError
from dsph.files import (MOTIVE_MOVEMENT, MOTIVE_POSITION, MOTIVE_RHOP, PartOutPart, read_part_info,
                        read_part_out)
from dsph.toolargs import CommonOptions
from dsph.toolentry import tool_entry
from dsph.tooloptions import ToolOption, common_rows, input_rows, set_flag, set_path, table
from dsph.tooldata import DataSource
from partvtk import csvout

PROG = "partvtkout"

_PART_OUT = re.compile(r"PartOut_(\d{3,})\.obi4$")


@dataclass
class Config:
    source: DataSource = field(default_factory=DataSource)
    savevtk: Path | None = None
    savecsv: Path | None = None
    saveresume: Path | None = None
    onlynew: bool = False
    common: CommonOptions = field(default_factory=CommonOptions)


def _vtk_base(path: str) -> Path:
    p = Path(path)
    return p.with_suffix("") if p.suffix.lower() == ".vtk" else p


def _csv_file(path: str) -> Path:
    p = Path(path)
    return p if p.suffix.lower() == ".csv" else p.with_name(p.name + ".csv")


def _filexml_ignored(cfg: Config, opt, reader) -> None:
    print("WARNING: -filexml is ignored by partvtkout (no Mk is written)")


_OUT = "Output"
OPTIONS = table(PROG, "-dirdata <dir> -savevtk <base> | -savecsv <base> | -saveresume <base> [options]",
    "The particles a DualSPHysics run excluded (PartOut_NNN.obi4) to VTK / CSV, with PartVTKOut's "
    "command line.", [
        input_rows("dirdata", "first", "last", "filexml",
                   dirdata={"meaning": "the run's data folder (PartOut_NNN.obi4, PartInfo.ibi4)"},
                   filexml={"meaning": "accepted and ignored (no Mk is written)", "then": _filexml_ignored}),
        ToolOption("savevtk", " <base>", "<base>_NNNN.vtk: the particles excluded up to each PART",
                   set_path("savevtk", _vtk_base), group=_OUT),
        ToolOption("onlynew", "[:0|1]", "-savevtk writes only the particles excluded at each PART",
                   set_flag("onlynew"), default="0", group=_OUT),
        ToolOption("savecsv", " <base>", "<base>.csv: every excluded particle",
                   set_path("savecsv", _csv_file), group=_OUT),
        ToolOption("saveresume", " <base>", "<base>.csv: the particles excluded at each PART, per motive",
                   set_path("saveresume", _csv_file), group=_OUT),
        common_rows(),
    ], refused={name: "this PartVTKOut option is not implemented by pydsph"
                for name in ("onlypos", "limitpos", "limitrhop", "onlyzone")})


def parse_args(argv: list[str]) -> Config:
    """The configuration of one run from PartVTKOut options."""
    cfg = OPTIONS.parse(Config(), argv)
    if cfg.savevtk is None and cfg.savecsv is None and cfg.saveresume is None:
        raise DsphError("no output: give -savevtk <base>, -savecsv <base> or -saveresume <base>")
    return cfg


@dataclass
class Excluded:
    """Every excluded particle of a run, in file order, with the PART at which it left."""

    cpart: np.ndarray      # uint16 (PartOut in the outputs)
    idp: np.ndarray        # uint32
    pos: np.ndarray        # float32 (n, 3)
    vel: np.ndarray        # float32 (n, 3)
    rhop: np.ndarray       # float32
    motive: np.ndarray     # uint8
    times: dict[int, float]  # TimeStep of every PART with exclusions

    @classmethod
    def from_parts(cls, parts: list[PartOutPart]) -> Excluded:
        def cat(arrays, dtype, shape=()):
            return np.concatenate([np.asarray(a, dtype=dtype) for a in arrays]) if arrays \
                else np.zeros((0, *shape), dtype=dtype)

        return cls(cpart=cat([np.full(len(p.idp), p.cpart) for p in parts], np.uint16),
                   idp=cat([p.idp for p in parts], np.uint32),
                   pos=cat([p.pos for p in parts], np.float32, (3,)),
                   vel=cat([p.vel for p in parts], np.float32, (3,)),
                   rhop=cat([p.rhop for p in parts], np.float32),
                   motive=cat([p.motive for p in parts], np.uint8),
                   times={p.cpart: p.time for p in parts})

    @property
    def last_part(self) -> int:
        """The last PART with excluded particles (0 when none was excluded)."""
        return int(self.cpart.max()) if len(self.cpart) else 0

    def select(self, keep: np.ndarray) -> dict[str, np.ndarray]:
        """Arrays of the particles ``keep``, named as in the VTK files."""
        return {"Pos": self.pos[keep], "Idp": self.idp[keep], "Vel": self.vel[keep],
                "Rhop": self.rhop[keep], "PartOut": self.cpart[keep], "Motive": self.motive[keep]}


def read_excluded(folder: Path) -> Excluded:
    """Read ``PartOut_000.obi4`` and the blocks after it in ``folder``."""
    if not folder.is_dir():
        raise DsphError("data folder not found", file=folder, element="-dirdata")
    first = folder / "PartOut_000.obi4"
    if not first.is_file():
        raise DsphError("file of excluded particles not found (the solver writes it in every data "
                        "folder, also when no particle leaves)", file=first, element="-dirdata")
    blocks = sorted((int(m.group(1)), p) for p in folder.iterdir() if (m := _PART_OUT.fullmatch(p.name)))
    parts: list[PartOutPart] = []
    for _, path in blocks:
        print(f"Load {path}")
        out = read_part_out(path)
        for p in out.parts:
            n = len(p.idp)
            if p.nout != n or any(len(a) != n for a in (p.pos, p.vel, p.rhop, p.motive)):
                raise DsphError(f"Nout={p.nout} but the arrays hold {n}, {len(p.pos)}, {len(p.vel)}, "
                                f"{len(p.rhop)}, {len(p.motive)} particles", file=path,
                                element=f"PART_{p.cpart:04d}")
        parts += out.parts
    exc = Excluded.from_parts(parts)
    print(f"  Particles loaded: {len(exc.idp)}")
    print(f"  Last PART with excluded particles: {exc.last_part}")
    return exc


def _part_times(folder: Path, exc: Excluded, cparts: list[int]) -> dict[int, float]:
    """TimeStep of every PART in ``cparts``: from PartOut, else PartInfo.ibi4, else 0."""
    times = {c: exc.times[c] for c in cparts if c in exc.times}
    info = folder / "PartInfo.ibi4"
    if len(times) < len(cparts) and info.is_file():
        known = {p.cpart: p.time for p in read_part_info(info).parts}
        times.update({c: known[c] for c in cparts if c not in times and c in known})
    return {c: float(times.get(c, 0.0)) for c in cparts}


def _polydata(arrays: dict[str, np.ndarray]):
    """VTK of the excluded particles; none gives one dummy point of zeros, as the real tool."""
    if not len(arrays["Idp"]):
        arrays = {k: np.zeros((1, *v.shape[1:]), dtype=v.dtype) for k, v in arrays.items()}
    pos = arrays.pop("Pos")
    return vtkio.points_polydata(pos, arrays, scalars="Idp")


def resume_text(exc: Excluded, cparts: list[int], times: dict[int, float], sep: str = ";") -> str:
    """The resume CSV: per PART the particles excluded at it, in total and per motive."""
    head = ["Part", "TimeStep [s]", "Nout", "Nout_Pos", "Nout_Rhop", "Nout_Vel", "Nout_Unknown"]
    lines = [sep.join(head)]
    known = (MOTIVE_POSITION, MOTIVE_RHOP, MOTIVE_MOVEMENT)
    for c in cparts:
        mot = exc.motive[exc.cpart == c]
        counts = [int(np.count_nonzero(mot == m)) for m in known]
        lines.append(sep.join([str(c), "%f" % times[c], str(len(mot))]
                              + [str(n) for n in counts] + [str(len(mot) - sum(counts))]))
    return "\n".join(lines) + "\n"


def particles_text(sel: dict[str, np.ndarray], sep: str = ";") -> str:
    """The particle CSV: Pos, PartOut, Motive, Idp, Vel, Rhop of every particle of ``sel``."""
    columns = (csvout.pos_columns(sel["Pos"])
               + [("PartOut", sel["PartOut"], "%u"), ("Motive", sel["Motive"], "%u")]
               + csvout.var_columns({"idp": sel["Idp"], "vel": sel["Vel"], "rhop": sel["Rhop"]}))
    return csvout.table_text(columns, sep)


def run(cfg: Config) -> None:
    """Read the excluded particles, then write the outputs asked for."""
    folder = cfg.source.folder
    exc = read_excluded(folder)
    src = cfg.source
    cparts = [c for c in range(exc.last_part + 1) if src.selects(c)]
    if not cparts:
        raise DsphError(f"no PART matches -first/-last (PARTs 0..{exc.last_part}: 0 to the last "
                        "with excluded particles)", file=folder)
    outputs = [p for p in (cfg.savevtk, cfg.savecsv, cfg.saveresume) if p is not None]
    cfg.common.make_dirs(*outputs)
    for p in outputs:  # every folder is there before the first file is written
        if not p.parent.is_dir():
            raise DsphError("output folder not found (-createdirs:0)", file=p.parent)
    if cfg.savevtk is not None:
        for c in cparts:
            sel = exc.select(exc.cpart == c if cfg.onlynew else exc.cpart <= c)
            path = cfg.savevtk.with_name(f"{cfg.savevtk.name}_{c:04d}.vtk")
            n = len(sel["Idp"])
            vtkio.write_legacy(path, _polydata(sel))
            print(f"SaveVTK> {path}  np:{n}")
    if cfg.saveresume is not None:
        text = resume_text(exc, cparts, _part_times(folder, exc, cparts), cfg.common.sep)
        write_text(cfg.saveresume, text)
        print(f"SaveResume> {cfg.saveresume}")
    if cfg.savecsv is not None:
        sel = exc.select(np.isin(exc.cpart, cparts))
        write_text(cfg.savecsv, particles_text(sel, cfg.common.sep))
        print(f"SaveCSV> {cfg.savecsv}  np:{len(sel['Idp'])}")


#: Entry point of ``partvtkout`` (console script and ``python -m partvtk.partvtkout``).
main = tool_entry(OPTIONS, parse_args, run)


if __name__ == "__main__":
    sys.exit(main())
