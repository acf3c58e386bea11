"""CSV files of MeasureTool and ComputeForces, laid out as the real 5.4 tools write them.

MeasureTool (fixtures ``Measure_Vel.csv``, ``Measure_Press.csv``, ``Elevation_Elevation.csv``):
position rows first, starting with a blank cell ``" "`` (scalars: ``PosX [m]:``, ``PosY [m]:``,
``PosZ [m]:`` rows; vectors: one ``Pos X/Y/Z [m]:`` row), then ``Part;Time [s];<Var>_<i> [unit]``
(vectors ``<Var>_<i>.x``...), one row per part; every number ``%g``, no trailing separator.

ComputeForces (fixtures ``Force*.csv``): ``Part;Time [s];Np;ForceFluid.x [N]...`` (``[N/m]`` in
2-D); rows ``%d;%f;%u`` then ``%20.12E`` per value.

Files are written once, atomically, when every part is done. Lines end with LF (the fixtures
are CRLF because the real tools were Windows builds).
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from dsph.atomic import write_text


def _g(values) -> list[str]:
    return ["%g" % v for v in np.asarray(values, dtype=np.float64).ravel()]


class MeasureCsv:
    """One MeasureTool variable file: rows are added part by part, the file is written at the end.

    Parameters
    ----------
    path : output file.
    label : variable name in the header (``Vel``, ``Press``, ``Elevation``).
    unit : unit without brackets.
    ncomp : 1 (scalar) or 3 (vector, columns ``.x/.y/.z``).
    points : (n, 3) positions written in the header rows.
    sep : CSV separator.
    """

    def __init__(self, path: Path, label: str, unit: str, ncomp: int, points: np.ndarray,
                 sep: str = ";"):
        self.path = Path(path)
        self.label, self.unit, self.ncomp, self.sep = label, unit, ncomp, sep
        self.points = np.asarray(points, dtype=np.float64)
        self.rows: list[str] = []

    def header(self) -> str:
        s, n = self.sep, len(self.points)
        if self.ncomp == 3:
            lines = [s.join([" ", "Pos X/Y/Z [m]:"] + _g(self.points))]
            cols = [f"{self.label}_{i}.{c} [{self.unit}]" for i in range(n) for c in "xyz"]
        else:
            lines = [s.join([" ", f"Pos{c.upper()} [m]:"] + _g(self.points[:, k]))
                     for k, c in enumerate("xyz")]
            cols = [f"{self.label}_{i} [{self.unit}]" for i in range(n)]
        lines.append(s.join(["Part", "Time [s]"] + cols))
        return "\n".join(lines) + "\n"

    def add(self, cpart: int, time: float, values: np.ndarray) -> None:
        """Values of one part: shape (n,) or (n, 3)."""
        self.rows.append(self.sep.join([str(cpart), "%g" % time] + _g(values)) + "\n")

    def write(self) -> None:
        write_text(self.path, self.header() + "".join(self.rows))


def force_header(unit_n: str, floating: bool, sep: str = ";") -> str:
    """Header of a ComputeForces CSV (``unit_n`` is ``N`` in 3-D, ``N/m`` in 2-D)."""
    cols = ["Part", "Time [s]", "Np"] + [f"ForceFluid.{c} [{unit_n}]" for c in "xyz"] \
        + [f"ForceFluid [{unit_n}]"]
    if floating:
        cols += [f"Weight.{c} [{unit_n}]" for c in "xyz"] \
            + [f"ForceTotal.{c} [{unit_n}]" for c in "xyz"] + [f"ForceTotal [{unit_n}]"]
    return sep.join(cols)


def force_row(cpart: int, time: float, npsel: int, values: Sequence[float], sep: str = ";") -> str:
    """One part of a ComputeForces CSV: ``%d;%f;%u`` then ``%20.12E`` per value."""
    return sep.join([str(cpart), "%f" % time, str(npsel)] + ["%20.12E" % v for v in values])
