"""Command line of ``floatinginfo`` (spec §4.6), in the option syntax of every tool (spec §4.1).

The syntax (``-name[:v1[:v2]]``, ``-opt <file>``, ``#`` comments), the PART selection
(``-dirdata``, ``-filexml``, ``-first``, ``-last``, ``-files``), ``-onlymk`` and
``-csvsep``/``-createdirs`` are the rows of :mod:`dsph.tooloptions`, shared with the other tools;
this module adds FloatingInfo's own rows to its table.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dsph.errors import DsphError
from dsph.toolargs import CommonOptions, Option, OptionReader
from dsph.tooloptions import (ToolOption, common_rows, filter_rows, input_rows, set_flag, set_path, table,
                              the_config)
from dsph.tooldata import DataSource


@dataclass
class Options:
    """Parsed command line; ``source`` holds the data folder, case XML and PART selection."""

    source: DataSource = field(default_factory=DataSource)
    common: CommonOptions = field(default_factory=CommonOptions)
    extra: bool = False
    savedata: Path | None = None
    mks: np.ndarray | None = None   # -onlymk
    savemotion: bool = True
    penetration: bool = False
    zsurf: float | None = None
    nondim: float | None = None

    @property
    def dirdata(self) -> Path:
        """The data folder."""
        return self.source.folder


def _dirdatax(o: Options, opt: Option, reader: OptionReader) -> None:
    o.source.dirdata, o.extra = Path(reader.path(opt)), True


def _penetration(o: Options, opt: Option, reader: OptionReader) -> None:
    o.penetration = True
    o.zsurf = float(opt.number()) if opt.values else None


def _nondim(o: Options, opt: Option, reader: OptionReader) -> None:
    o.nondim = float(opt.number())
    if not o.nondim > 0:
        raise opt.fail("the length D must be > 0")
    o.penetration = True


_OUT = "Output"
OPTIONS = table("floatinginfo", "-dirdata <dir> -savedata <base> [options]",
    "Motion and forces of the floating bodies of a run (PartFloatInfo.ibi4) to CSV, with DualSPHysics "
    "FloatingInfo's command line.", [
        input_rows("dirdata", "filexml", "first", "last", "files", dirdata={
            "meaning": "folder with PartFloatInfo.ibi4 (and Part_Head, PartMotionRef, Part_NNNN.bi4)"},
            filexml={"meaning": "Case.xml of the run (AUTO: the *.xml beside the data folder), checked "
                                "against PartFloatInfo; gives the still-water level",
                     "default": "<dirdata>/../<CaseName>.xml when it exists"},
            first={"meaning": "first PART to write"}, last={"meaning": "last PART to write"},
            files={"meaning": "the PARTs to write (10-15,20)"}),
        ToolOption("dirdatax", " <dir>", "as -dirdata, reading PartFloatInfo2.ibi4 (extra output frequency)",
                   _dirdatax, group="Input"),
        filter_rows("onlymk", get=the_config, group="Input",
                    onlymk={"meaning": "only these floating mk (60,62-64)"}),
        ToolOption("savedata", " <base>", "<base>_mk<mk>.csv for every selected body", set_path("savedata"),
                   group=_OUT),
        ToolOption("savemotion", "[:0|1]", "surge/sway/heave and roll/pitch/yaw columns",
                   set_flag("savemotion"), default="1", group=_OUT),
        ToolOption("penetration", "[:<zsurf>]", "adds 'penetration [m]' = zsurf - z of the body's lowest "
                   "particle", _penetration, default="zsurf: lowest fluid particle z + hswl of Case.xml, or "
                   "the highest fluid particle z of the first PART when hswl is automatic", group=_OUT),
        ToolOption("nondim", ":<D>", "adds 't*sqrt(g/D) [-]' (time from the first contact) and 'depth/D [-]' "
                   "(implies -penetration)", _nondim, group=_OUT),
        common_rows(),
    ], refused={"filedata": "floatinginfo reads a data folder: give -dirdata <dir>"})
USAGE = OPTIONS.help()


def parse(argv: list[str]) -> Options:
    """Parse ``argv`` (without the program name) into :class:`Options`."""
    o = OPTIONS.parse(Options(), argv)
    if o.source.dirdata is None:
        raise DsphError("the data folder is missing (-dirdata <dir>)", element="command line")
    if o.savedata is None:
        raise DsphError("nothing to save (-savedata <base>)", element="command line")
    return o
