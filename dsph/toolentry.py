"""The ``main`` of a post tool, made from its option table, its parser and its run.

Every tool with an option table (:mod:`dsph.tooloptions`) ends the same way::

    main = tool_entry(OPTIONS, parse_args, run)

    if __name__ == "__main__":
        sys.exit(main())

``main(argv=None) -> int`` is the console script (``[project.scripts]``) and ``python -m`` entry:
no argument prints the usage (exit 1), ``-h`` the help (exit 0), else ``run(parse_args(argv))``
under the run's thread count (exit 0) (:func:`dsph.toolargs.tool_main`); a DsphError, OSError or
Ctrl-C becomes one line on stderr (:func:`dsph.errors.cli_entry`).
"""
from __future__ import annotations

from typing import Any, Callable

from dsph.errors import cli_entry
from dsph.toolargs import tool_main
from dsph.tooloptions import OptionTable


def tool_entry(options: OptionTable, parse: Callable[[list[str]], Any],
               run: Callable[[Any], None]) -> Callable[..., int]:
    """``main(argv=None) -> int`` of the tool of ``options``: ``run(parse(argv))`` (module docstring)."""
    def main(argv: list[str]) -> int:
        return tool_main(argv, options.help(), lambda a: run(parse(a)))

    main.__doc__ = f"Entry point of ``{options.prog}`` (console script and ``python -m``)."
    return cli_entry(options.prog)(main)
