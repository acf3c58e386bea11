"""Command line of ``floatinginfo`` (spec §4.6), in the option syntax of every tool (spec §4.1).

The syntax (``-name[:v1[:v2]]``, ``-opt <file>``, ``#`` comments), the PART selection
(``-dirdata``, ``-filexml``, ``-first``, ``-last``, ``-files``) and ``-csvsep``/``-createdirs``
are those of :mod:`dsph.toolargs` and :mod:`dsph.tooldata`, shared with the other tools;
this module adds FloatingInfo's own options.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dsph.errors import DsphError
from dsph.toolargs import CommonOptions, OptionReader, parse_int_list
from dsph.tooldata import DataSource

USAGE = """\
floatinginfo: motion and forces of floating bodies (PartFloatInfo.ibi4) to CSV.

Usage: floatinginfo -dirdata <dir> -savedata <base> [options]

  -dirdata <dir>      folder with PartFloatInfo.ibi4 (and Part_Head, PartMotionRef, Part_NNNN.bi4)
  -dirdatax <dir>     same, reading PartFloatInfo2.ibi4 (extra output frequency)
  -savedata <base>    writes <base>_mk<mk>.csv for every selected body
  -onlymk:<list>      only these floating mk values (e.g. 60,62-64)
  -savemotion[:0|1]   surge/sway/heave and roll/pitch/yaw columns (default 1)
  -first:<n> -last:<n> -files:<list>  PART numbers to write
  -csvsep:<0|1>       separator ';' (0, default) or ',' (1)
  -createdirs:<0|1>   create the folder of -savedata (default 1)
  -filexml <file>     Case.xml of the run (default <dirdata>/../<CaseName>.xml when it exists;
                      AUTO: the *.xml beside the data folder): checked against PartFloatInfo;
                      gives the still-water level
  -penetration[:zsurf]  adds 'penetration [m]' = zsurf - z of the body's lowest particle
                      (default zsurf: lowest fluid particle z + hswl of Case.xml, or the highest
                      fluid particle z of the first PART when hswl is automatic)
  -nondim:<D>         adds 't*sqrt(g/D) [-]' (time from the first contact) and 'depth/D [-]'
                      (implies -penetration)
"""


@dataclass
class Options:
    """Parsed command line; ``source`` holds the data folder, case XML and PART selection."""

    source: DataSource = field(default_factory=DataSource)
    common: CommonOptions = field(default_factory=CommonOptions)
    extra: bool = False
    savedata: Path | None = None
    onlymk: np.ndarray | None = None
    savemotion: bool = True
    penetration: bool = False
    zsurf: float | None = None
    nondim: float | None = None

    @property
    def dirdata(self) -> Path:
        """The data folder."""
        return self.source.folder


def parse(argv: list[str]) -> Options:
    """Parse ``argv`` (without the program name) into :class:`Options`."""
    o = Options()
    reader = OptionReader(argv)
    for opt in reader:
        if opt.name == "filedata":
            raise opt.fail("floatinginfo reads a data folder: give -dirdata <dir>")
        if o.source.parse(opt, reader) or o.common.parse(opt):
            continue
        if opt.name == "dirdatax":
            o.source.dirdata, o.extra = Path(reader.path(opt)), True
        elif opt.name == "savedata":
            o.savedata = Path(reader.path(opt))
        elif opt.name == "onlymk":
            o.onlymk = parse_int_list(opt)
        elif opt.name == "savemotion":
            o.savemotion = opt.flag()
        elif opt.name == "penetration":
            o.penetration = True
            o.zsurf = float(opt.number()) if opt.values else None
        elif opt.name == "nondim":
            o.nondim = float(opt.number())
            if not o.nondim > 0:
                raise opt.fail("the length D must be > 0")
            o.penetration = True
        else:
            raise opt.fail("see floatinginfo -h")
    if o.source.dirdata is None:
        raise DsphError("the data folder is missing (-dirdata <dir>)", element="command line")
    if o.savedata is None:
        raise DsphError("nothing to save (-savedata <base>)", element="command line")
    return o
