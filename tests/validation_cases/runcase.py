"""Build and run the validation cases in-process: gencase -> dualsphysics -> Part files.

The Def files beside this module are tiny 2-D cases; the resolution comes from ``gencase -dp``
and run lengths from the solver's command line (``-tmax``, ``-tout``), so one Def serves the
default (coarse, short) test and the slow (finer, longer) run.
"""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from lxml import etree

from dsph import read_part, read_part_out
from dsph.casexml import read_casexml
from gencase.cli import main as gencase_main
from solver.cli import main as solver_main

HERE = Path(__file__).resolve().parent


def build(name: str, outdir: Path, dp: float | None = None,
          edit: Callable[[etree._ElementTree], None] | None = None) -> Path:
    """Run gencase on ``validation_cases/<name>_Def.xml``; returns the case path ``outdir/Case``.

    ``edit`` changes the parsed Def in place first (the edited Def is written to ``outdir``).
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    case = outdir / "Case"
    src = HERE / f"{name}_Def.xml"
    if edit is not None:
        tree = etree.parse(str(src), etree.XMLParser(resolve_entities=False, no_network=True))
        edit(tree)
        src = outdir / f"{name}_Def.xml"
        tree.write(str(src), xml_declaration=True, encoding="UTF-8")
    argv = [str(src), str(case), "-save:-vtkcells,-vtkfreept"]
    if dp is not None:
        argv.append(f"-dp:{dp}")
    rc = gencase_main(argv)
    assert rc == 0, f"gencase failed on {name} (rc={rc})"
    return case


def solve(case: Path, outdir: Path, *options: str) -> int:
    """Run the solver on ``case`` (path without extension) into ``outdir``; returns its exit code."""
    return solver_main([str(case), str(outdir), "-ompthreads:1", "-svres:0", *options])


def parts(outdir: Path) -> list:
    """All ``data/Part_NNNN.bi4`` of a run as ``dsph.files.PartData``, in PART order."""
    return [read_part(p) for p in sorted((Path(outdir) / "data").glob("Part_[0-9][0-9][0-9][0-9].bi4"))]


def excluded(outdir: Path) -> list:
    """The excluded particles of a run, one ``dsph.files.PartOutPart`` per PART with exclusions."""
    return read_part_out(Path(outdir) / "data" / "PartOut_000.obi4").parts


def constants(case: Path):
    """The Case.xml constants (``dsph.casexml.Constants``: dp, h, b, gamma, rhop0, gravity, ...)."""
    return read_casexml(Path(str(case) + ".xml")).constants


def fluid_mask(part, case: Path) -> np.ndarray:
    """Fluid particles of ``part`` (by Idp, from the Case.xml block table)."""
    cx = read_casexml(Path(str(case) + ".xml"))
    return cx.type_of_ids(part.idp) == 3


def tait(rho: np.ndarray, rho0: float, b: float, gamma: float) -> np.ndarray:
    """Tait equation of state :math:`p=B[(\\rho/\\rho_0)^\\gamma-1]` (solver-numerics §1.4), float64."""
    return b * ((np.asarray(rho, dtype=np.float64) / rho0) ** gamma - 1.0)


def by_idp(part, ids: np.ndarray) -> np.ndarray:
    """Row index in ``part`` of every id in ``ids`` (all must be present)."""
    order = np.argsort(part.idp)
    k = np.searchsorted(part.idp, ids, sorter=order)
    return order[k]


def surge_front(x: np.ndarray, z: np.ndarray, dp: float) -> float:
    """Dam-break surge front: largest x of the fluid within 3 dp of the lowest fluid particle that
    has at least two fluid neighbours closer than 2 dp (a lone splash droplet is not the front).
    GenCase fills the column 0 <= x <= L with its last particles at x = L, so at t = 0 this is L."""
    low = z < z.min() + 3.0 * dp
    xl, zl = x[low], z[low]
    d2 = (xl[:, None] - xl[None, :]) ** 2 + (zl[:, None] - zl[None, :]) ** 2
    neighbours = np.count_nonzero(d2 < (2.0 * dp) ** 2, axis=1) - 1
    return float(xl[neighbours >= 2].max())
