"""One error type for bad input, and the command-line wrapper that turns it into one line.

Every tool reports bad input as ``<prog>: <file>:<line>: <element>: <what was expected>`` on
stderr with exit code 1 -- never a traceback. Raise :class:`DsphError` anywhere below a tool's
``main`` and wrap ``main`` with :func:`cli_entry`.
"""
from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import Callable


class DsphError(Exception):
    """Bad input or an impossible request, with where it was found.

    Parameters
    ----------
    message : what was expected / what is wrong.
    file : the file concerned (optional).
    line : 1-based line number in ``file`` (optional); ``offset`` is used for binary files.
    element : XML element, option or array name concerned (optional).
    offset : byte offset in a binary file (optional).
    """

    def __init__(self, message: str, file: str | Path | None = None, line: int | None = None,
                 element: str | None = None, offset: int | None = None):
        self.message = message
        self.file = None if file is None else str(file)
        self.line = line
        self.element = element
        self.offset = offset
        super().__init__(self.oneline())

    def oneline(self) -> str:
        parts = []
        if self.file is not None:
            loc = self.file
            if self.line is not None:
                loc += f":{self.line}"
            elif self.offset is not None:
                loc += f": byte {self.offset}"
            parts.append(loc)
        if self.element:
            parts.append(self.element)
        parts.append(self.message)
        return ": ".join(parts)


def cli_entry(prog: str) -> Callable:
    """Decorate a ``main(argv) -> int`` so DsphError / OSError / Ctrl-C become one line and exit 1."""

    def wrap(main: Callable) -> Callable:
        @functools.wraps(main)
        def run(argv: list[str] | None = None) -> int:
            try:
                rc = main(sys.argv[1:] if argv is None else list(argv))
            except DsphError as e:
                print(f"{prog}: {e.oneline()}", file=sys.stderr)
                return 1
            except OSError as e:
                where = f"{e.filename}: " if getattr(e, "filename", None) else ""
                print(f"{prog}: {where}{e.strerror or e}", file=sys.stderr)
                return 1
            except KeyboardInterrupt:
                print(f"{prog}: interrupted", file=sys.stderr)
                return 130
            return 0 if rc is None else int(rc)

        return run

    return wrap
