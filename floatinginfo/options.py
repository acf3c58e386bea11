"""Command line of ``floatinginfo`` (DualSPHysics option syntax, spec §4.1 and §4.6).

Options are ``-name[:v1[:v2]]``; ``-dirdata``, ``-savedata`` and ``-filexml`` take the next
argument. Lists accept ranges: ``-onlymk:60,62-64``.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from dsph.errors import DsphError

USAGE = """\
floatinginfo: motion and forces of floating bodies (PartFloatInfo.ibi4) to CSV.

Usage: floatinginfo -dirdata <dir> -savedata <base> [options]

  -dirdata <dir>      folder with PartFloatInfo.ibi4 (and Part_Head, PartMotionRef, Part_NNNN.bi4)
  -dirdatax <dir>     same, reading PartFloatInfo2.ibi4 (extra output frequency)
  -savedata <base>    writes <base>_mk<mk>.csv for every selected body
  -onlymk:<list>      only these floating mk values (e.g. 60,62-64)
  -savemotion[:0|1]   surge/sway/heave and roll/pitch/yaw columns (default 1)
  -first:<n> -last:<n>  range of PART numbers
  -csvsep:<0|1>       separator ';' (0, default) or ',' (1)
  -filexml <file>     Case.xml of the run (default <dirdata>/../<CaseName>.xml when it exists):
                      checked against PartFloatInfo; gives the still-water level
  -penetration[:zsurf]  adds 'penetration [m]' = zsurf - z of the body's lowest particle
                      (default zsurf: lowest fluid particle z + hswl of Case.xml, or the highest
                      fluid particle z of the first PART when hswl is automatic)
  -nondim:<D>         adds 't*sqrt(g/D) [-]' (time from the first contact) and 'depth/D [-]'
                      (implies -penetration)
"""


@dataclass
class Options:
    """Parsed command line."""

    dirdata: Path | None = None
    extra: bool = False
    savedata: Path | None = None
    onlymk: list[int] | None = None
    savemotion: bool = True
    first: int | None = None
    last: int | None = None
    sep: str = ";"
    filexml: Path | None = None
    penetration: bool = False
    zsurf: float | None = None
    nondim: float | None = None


def _bad(arg: str, expected: str) -> DsphError:
    return DsphError(expected, element=f'Parameter "{arg}" unrecognised or invalid')


def parse_list(arg: str, text: str) -> list[int]:
    """``60,62-64`` -> [60, 62, 63, 64]."""
    out: list[int] = []
    try:
        for tok in text.split(","):
            if "-" in tok:
                a, b = (int(v) for v in tok.split("-", 1))
                if b < a:
                    raise ValueError
                out.extend(range(a, b + 1))
            else:
                out.append(int(tok))
    except ValueError:
        raise _bad(arg, "expected a list of mk values such as 60,62-64") from None
    return out


def parse(argv: list[str]) -> Options:
    """Parse ``argv`` (without the program name) into :class:`Options`."""
    o = Options()
    i = 0

    def path_after(k: int) -> Path:
        if k + 1 >= len(argv):
            raise _bad(argv[k], "a path must follow")
        return Path(argv[k + 1])

    while i < len(argv):
        arg = argv[i]
        if not arg.startswith("-"):
            raise _bad(arg, "options start with '-'")
        name, _, value = arg[1:].partition(":")
        name = name.lower()

        def num(kind=float):
            try:
                return kind(value)
            except ValueError:
                raise _bad(arg, f"expected {'an integer' if kind is int else 'a number'} after ':'") from None

        if name in ("dirdata", "dirdatax", "savedata", "filexml"):
            p = path_after(i)
            i += 1
            if name == "savedata":
                o.savedata = p
            elif name == "filexml":
                o.filexml = p
            else:
                o.dirdata, o.extra = p, name == "dirdatax"
        elif name == "onlymk":
            o.onlymk = parse_list(arg, value)
        elif name == "savemotion":
            if value not in ("", "0", "1"):
                raise _bad(arg, "expected -savemotion:0 or -savemotion:1")
            o.savemotion = value != "0"
        elif name == "first":
            o.first = num(int)
        elif name == "last":
            o.last = num(int)
        elif name == "csvsep":
            if value not in ("0", "1"):
                raise _bad(arg, "expected -csvsep:0 (;) or -csvsep:1 (,)")
            o.sep = ";" if value == "0" else ","
        elif name == "penetration":
            o.penetration = True
            o.zsurf = num() if value else None
        elif name == "nondim":
            o.nondim = num()
            if not o.nondim > 0:
                raise _bad(arg, "the length D must be > 0")
            o.penetration = True
        else:
            raise _bad(arg, "see floatinginfo -h")
        i += 1
    if o.dirdata is None:
        raise DsphError("the data folder is missing (-dirdata <dir>)", element="command line")
    if o.savedata is None:
        raise DsphError("nothing to save (-savedata <base>)", element="command line")
    return o
