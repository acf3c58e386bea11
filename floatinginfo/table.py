"""The FloatingInfo CSV of one body: columns, units and the real number formats (spec §4.6).

Verified against FloatingInfo v5.4 (``FloatingMotion_mk60.csv``): ``part`` as ``%u``, time and
centre ``%20.12E``, every other value ``%15.7E`` (fields start with spaces; ``-0`` is kept),
separator ``;``, no trailing separator.  We end lines with LF (the Windows tool wrote CRLF).
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from dsph.atomic import atomic_path

F_LONG = "%20.12E"
F_SHORT = "%15.7E"

#: (header prefix, unit, FloatInfoPart array) of the vector groups after the motion columns.
VECTOR_GROUPS = (
    ("face", "m/s^2", "facelin"), ("faceomega", "rad/s^2", "faceang"),
    ("extforcelin", "N", "extforcelin"), ("extforceang", "Nm", "extforceang"),
    ("fluidforcelin", "N", "fluforcelin"), ("fluidforceang", "Nm", "fluforceang"),
    ("pre-acelin", "m/s^2", "preacelin"), ("pre-aceang", "rad/s^2", "preaceang"),
)


class Table:
    """Columns of one CSV: header, format and values (one per record)."""

    def __init__(self) -> None:
        self.heads: list[str] = []
        self.fmts: list[str] = []
        self.cols: list[np.ndarray] = []

    def add(self, head: str, fmt: str, values) -> None:
        self.heads.append(head)
        self.fmts.append(fmt)
        self.cols.append(np.asarray(values))

    def add_vector(self, name: str, unit: str, fmt: str, values: np.ndarray) -> None:
        """Three columns ``name.x [unit]`` .. ``name.z [unit]`` from (nrec, 3) values."""
        for i, a in enumerate("xyz"):
            self.add(f"{name}.{a} [{unit}]", fmt, values[:, i])

    def write(self, path: Path, sep: str = ";") -> None:
        """Write the CSV atomically (csv module, preformatted fields)."""
        with atomic_path(path) as tmp, open(tmp, "w", newline="", encoding="ascii") as f:
            w = csv.writer(f, delimiter=sep, lineterminator="\n", quoting=csv.QUOTE_NONE)
            w.writerow(self.heads)
            for r in range(len(self.cols[0]) if self.cols else 0):
                w.writerow([fmt % (col[r].item() if hasattr(col[r], "item") else col[r])
                            for fmt, col in zip(self.fmts, self.cols)])
