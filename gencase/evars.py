"""``-evars:Name=value:Name2=value``: user variables set on the command line (spec §1.4, §10.1).

GenCase applies the overrides right after loading the XML (spec §1.2, step 1) and they replace the
value of a variable of the same name defined by ``<newvarcte>``/``<newvar>`` [V]. This clone does that
by rewriting those attributes in the loaded document, wherever they are (``<predefinition>``,
``<mainlist>``, ``<list>``), so that

* the variable keeps its place (the order of ``<uservars>``) and everything computed from it
  follows, as if the Def file had said so;
* the ``<casedef>`` copied into ``Case.xml`` shows the value actually used: running the output's
  casedef again without ``-evars`` gives the same case.

A later ``<setvar>`` still changes the variable: it is a step of the program, not a definition.
A name that no ``newvarcte``/``newvar`` defines is defined before anything is read (so ``#Name`` can
be used anywhere, ``<constantsdef>`` included) and reported with a warning in ``Case.out``, since it
is most often a misspelt name. The predefined variables (``Dp``, ``H`` ...) are derived from the
case and cannot be set (``-dp:`` sets dp).
"""
from __future__ import annotations

import math
import re

from lxml import etree

from dsph.errors import DsphError
from gencase.expr import Variables

OPTION = "-evars:"
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")
# GenCase's predefined variables (spec §1.4), defined from the case itself
PREDEFINED = ("Gravity_x", "Gravity_y", "Gravity_z", "Rhop0", "VResId", "Dp", "PosMin_x", "PosMin_y",
              "PosMin_z", "PosMax_x", "PosMax_y", "PosMax_z", "CaseName", "Data2D", "Data2DPosy", "H",
              "MassBound", "MassFluid")


def parse_evars(text: str, into: dict[str, str] | None = None) -> dict[str, str]:
    """``Name=number:Name2=number`` -> {name: number text}; a later name wins. DsphError otherwise."""
    out = {} if into is None else into
    syntax = "expected -evars:Name=number[:Name2=number...]"
    if not text.strip():
        raise DsphError(f"{syntax}, not an empty list", element="-evars")
    for item in text.split(":"):
        name, eq, value = (s.strip() for s in item.partition("="))
        if not eq or not _NAME.match(name):
            raise DsphError(f"{syntax}, not '{item}'", element="-evars")
        try:
            number = float(value)
        except ValueError:
            raise DsphError(f"{syntax}: the value of '{name}' must be a number, not '{value}'",
                            element="-evars") from None
        if not math.isfinite(number):
            raise DsphError(f"the value of '{name}' must be finite, not '{value}'", element="-evars")
        if name in PREDEFINED:
            hint = " (use -dp: for dp)" if name == "Dp" else ""
            raise DsphError(f"'{name}' is a predefined variable of GenCase and cannot be set{hint}",
                            element="-evars")
        out[name] = value
    return out


def _enabled(el: etree._Element) -> bool:
    """Neither ``el`` nor any of its ancestors is commented out with a leading ``_``."""
    return not any(a.tag.startswith("_") for a in [el, *el.iterancestors()] if isinstance(a.tag, str))


def apply_evars(tree: etree._ElementTree, evars: dict[str, str], variables: Variables) -> list[str]:
    """Rewrite the ``newvarcte``/``newvar`` definitions of ``evars`` names; define the others first.

    Returns the warnings (names the file never defines).
    """
    defined = set()
    for el in tree.getroot().iter("newvarcte", "newvar"):
        if not _enabled(el):
            continue
        for name, value in evars.items():
            if name in el.attrib:
                el.set(name, value)
                defined.add(name)
    warnings = []
    for name, value in evars.items():
        if name not in defined:
            variables.define(name, float(value))
            warnings.append(f"-evars: variable '{name}' is not defined by <newvarcte>/<newvar> in the case; "
                            "it was defined before reading the file")
    return warnings
