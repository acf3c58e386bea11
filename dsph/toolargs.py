"""DualSPHysics command-line syntax shared by the post-processing tools (spec §4.1).

An argument starting with ``-`` is an option ``-WORD[:v1[:v2...]]`` (WORD case-insensitive,
the text after the first ``:`` split at ``:``); ``#`` inside an argument starts a comment;
``-opt <file>`` reads more arguments from a text file; an argument holding spaces is split where
a space is followed by ``-`` or ``#``. Options that take a path (``-dirdata <dir>``) read it
from the next argument. Lists use ``a-b`` ranges and commas (``-onlymk:10-15,20``); type and
variable lists are ``+name``/``-name``/``name`` tokens evaluated left to right.

Every bad option raises :class:`DsphError` with the DualSPHysics wording
``Parameter "<arg>" unrecognised or invalid`` plus what was expected.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Sequence

import numpy as np

from dsph.errors import DsphError
from dsph.threads import thread_count

# DualSPHysics limits for option files (spec §4.1).
_MAX_OPT_TOKENS = 50
_MAX_OPT_NESTING = 10
HELP_OPTIONS = ("-h", "-help", "--help", "-?")


@dataclass(frozen=True)
class Option:
    """One parsed option: ``-Name:a:b`` gives name ``"name"``, values ``("a", "b")``, text ``"a:b"``."""

    name: str
    values: tuple[str, ...]
    text: str
    raw: str

    def fail(self, expected: str) -> DsphError:
        """Error for this option: DualSPHysics' "unrecognised or invalid" plus what was expected."""
        return DsphError(expected, element=f'Parameter "{self.raw}" unrecognised or invalid')

    def flag(self) -> bool:
        """Boolean option ``-x[:0|1]``: no value means true."""
        if not self.values or self.values == ("",):
            return True
        if self.values[0] in ("0", "1"):
            return self.values[0] == "1"
        raise self.fail("expected 0 or 1")

    def number(self, index: int = 0, kind: type = float) -> float | int:
        """The ``index``-th value as ``kind`` (``int`` or ``float``)."""
        try:
            return kind(self.values[index])
        except (IndexError, ValueError):
            raise self.fail(f"expected {'an integer' if kind is int else 'a number'} "
                            f"as value {index + 1}") from None

    def numbers(self, count: int) -> list[float]:
        """Exactly ``count`` float values."""
        if len(self.values) != count:
            raise self.fail(f"expected {count} values separated by ':'")
        return [float(self.number(i)) for i in range(count)]


def _split_spaces(arg: str) -> list[str]:
    """Split an argument holding several options ("-a -b") where a space precedes - or #."""
    return [p for p in re.split(r" +(?=[-#])", arg) if p != ""]


def _expand(argv: Sequence[str], depth: int = 0) -> list[str]:
    """Arguments after comment removal, space splitting and ``-opt <file>`` expansion."""
    out: list[str] = []
    it = iter(argv)
    for arg in it:
        for piece in _split_spaces(arg):
            if piece.startswith("#"):
                break  # the rest of this argument is a comment
            piece = piece.split("#", 1)[0] if piece.startswith("-") else piece
            if piece.lower() == "-opt":
                path = next(it, None)
                if path is None:
                    raise DsphError("expected a file name after -opt", element='Parameter "-opt"')
                if depth >= _MAX_OPT_NESTING:
                    raise DsphError(f"more than {_MAX_OPT_NESTING} nested -opt files", file=path)
                text = Path(path).read_text(encoding="utf-8", errors="replace")
                # In a file '#' comments out the rest of its line.
                tokens = [t for line in text.splitlines() for t in line.split("#", 1)[0].split()]
                if len(tokens) > _MAX_OPT_TOKENS:
                    raise DsphError(f"more than {_MAX_OPT_TOKENS} arguments in an option file",
                                    file=path)
                out.extend(_expand(tokens, depth + 1))
            else:
                out.append(piece)
    return out


class OptionReader:
    """Walk the command line option by option; :meth:`path` takes the next argument as a value.

    Example
    -------
    >>> r = OptionReader(["-dirdata", "out/data", "-onlymk:20"])
    >>> for opt in r:
    ...     if opt.name == "dirdata":
    ...         d = r.path(opt)
    """

    def __init__(self, argv: Sequence[str]):
        self._args = _expand(argv)
        self._pos = 0

    def __iter__(self) -> Iterable[Option]:
        while self._pos < len(self._args):
            raw = self._args[self._pos]
            self._pos += 1
            if not raw.startswith("-") or len(raw) < 2:
                raise DsphError("expected an option starting with '-'",
                                element=f'Parameter "{raw}" unrecognised or invalid')
            word, sep, text = raw[1:].partition(":")
            yield Option(word.lower(), tuple(text.split(":")) if sep else (), text, raw)

    def path(self, opt: Option) -> str:
        """The argument after ``opt`` (a file or folder name)."""
        if self._pos >= len(self._args) or (self._args[self._pos].startswith("-")
                                             and len(self._args[self._pos]) > 1):
            raise opt.fail("expected a file or folder name after it")
        self._pos += 1
        return self._args[self._pos - 1]


def parse_int_list(opt: Option) -> np.ndarray:
    """Sorted unique integers of ``a-b,c`` (``-onlymk:10-15,20``, ``-onlyid:0-99``)."""
    values: list[np.ndarray] = []
    for tok in opt.text.split(","):
        m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", tok)
        if not m:
            raise opt.fail("expected a list of integers and ranges like 10-15,20")
        a = int(m.group(1))
        b = int(m.group(2)) if m.group(2) is not None else a
        if b < a:
            raise opt.fail(f"range {tok.strip()} runs backwards")
        values.append(np.arange(a, b + 1, dtype=np.int64))
    return np.unique(np.concatenate(values))


def parse_plus_minus(opt: Option, known: Sequence[str], start: Iterable[str],
                     groups: dict[str, Sequence[str]] | None = None) -> list[str]:
    """Evaluate a ``+a,-b,c`` list left to right from the preselection ``start``.

    Parameters
    ----------
    opt : the option whose text is the list.
    known : accepted names (lower case), in output order.
    start : names selected before the list is read (a bare ``name`` adds it, like ``+name``).
    groups : names that stand for several (``all`` -> every known name, ``bound`` -> ...).

    Returns
    -------
    The selected names, in the order of ``known``.
    """
    groups = dict(groups or {})
    groups.setdefault("all", list(known))
    selected = set(start)
    for tok in opt.text.split(","):
        tok = tok.strip().lower()
        sign, name = ("-", tok[1:]) if tok.startswith("-") else ("+", tok.lstrip("+"))
        members = groups.get(name, [name] if name in known else None)
        if not name or members is None:
            raise opt.fail(f"unknown name {name!r}; expected one of "
                           f"{', '.join(sorted(set(known) | set(groups)))}")
        if sign == "+":
            selected.update(members)
        else:
            selected.difference_update(members)
    return [k for k in known if k in selected]


@dataclass
class CommonOptions:
    """Options every tool takes: ``-csvsep:0|1``, ``-createdirs:0|1`` and ``-threads:n`` (spec §4.1).

    ``sep`` is the CSV separator (``;`` by default, ``,`` with ``-csvsep:1``); ``createdirs``
    creates the folders of the output files (default, as DsphConfig ``createdirs=1``). The rows that
    fill it are :func:`dsph.tooloptions.common_rows`.
    """

    sep: str = ";"
    createdirs: bool = True

    def make_dirs(self, *paths: Path | None) -> None:
        """Create the parent folder of every output path given (None entries are skipped)."""
        if self.createdirs:
            for p in paths:
                if p is not None:
                    Path(p).parent.mkdir(parents=True, exist_ok=True)


def tool_main(argv: Sequence[str], usage: str, run: Callable[[list[str]], None]) -> int:
    """Body of every tool's ``main``: usage text for no argument (exit 1) or ``-h`` (exit 0),
    else ``run(argv)`` and exit 0 (errors are turned into one line by :func:`dsph.errors.cli_entry`)."""
    if not argv or argv[0].lower() in HELP_OPTIONS:
        print(usage, end="")
        return 0 if argv else 1
    with thread_count():   # -threads:n sets the count while the run parses its options
        run(list(argv))
    return 0
