"""Measuring points of MeasureTool: the points-file grammar, ``-pointsdef`` and ``-pointspos``.

Spec §4.4. A points file is a stream of blank/newline-separated tokens; ``#`` starts a comment
up to the end of the line. Sections::

    POINTS         x y z  [x y z ...]                 explicit points
    POINTSLIST     x0 y0 z0   dx dy dz   nx ny nz      grid of nx*ny*nz points
    POINTSENDLIST  x0 y0 z0   dx dy dz   xe ye ze      grid from x0 to xe (inclusive) by dx
    MOVE dx dy dz | SCALE sx sy sz | ROTATEAXIS ang x1 y1 z1 x2 y2 z2 | RESET

Transformations apply to the definitions after them and accumulate as in GenCase's drawing
commands (the last one given acts first on the points); RESET drops them. Grid points are
ordered with z fastest, then y, then x (fixture ``Elevation_PointsDef.vtk``).

``-pointsdef:pt=x:y:z,ptls[x=x0:dx:nx,y=...,z=...],ptels[x=x0:dx:xend,...]`` defines the same
inline; ``-pointspos <file.csv>`` gives the point positions per part (one line per part,
``x0;y0;z0;x1;...``).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dsph.errors import DsphError

_KEYWORDS = {"POINTS": 0, "POINTSLIST": 9, "POINTSENDLIST": 9, "MOVE": 3, "SCALE": 3,
             "ROTATEAXIS": 7, "RESET": 0}


@dataclass
class PointSet:
    """Measuring points, with the grid shape of each definition (used to build elevation lines)."""

    pos: np.ndarray               # (n, 3) float64
    groups: list[tuple[int, int]]  # (first index, count) of each definition


def _grid(x0: np.ndarray, dx: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Points x0 + i*dx for i in 0..n-1 on each axis, z fastest then y then x."""
    ix, iy, iz = np.meshgrid(np.arange(n[0]), np.arange(n[1]), np.arange(n[2]), indexing="ij")
    idx = np.stack([ix.ravel(), iy.ravel(), iz.ravel()], axis=1)
    return x0 + idx * dx


def _end_count(x0: float, dx: float, xe: float) -> int:
    """Points from x0 to xe inclusive by dx (1 when dx is 0); a small slack absorbs round-off."""
    if dx == 0:
        return 1
    n = int(np.floor((xe - x0) / dx + 1e-6)) + 1
    return max(n, 0)


def _rotation(angle_deg: float, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """4x4 matrix of a rotation by ``angle_deg`` about the axis through p1 and p2 (Rodrigues)."""
    axis = p2 - p1
    norm = np.linalg.norm(axis)
    if norm == 0:
        raise ValueError("the rotation axis needs two different points")
    k = axis / norm
    a = np.radians(angle_deg)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    r = np.eye(3) + np.sin(a) * kx + (1 - np.cos(a)) * kx @ kx
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = p1 - r @ p1
    return m


class _Builder:
    """Accumulates definitions and the current transformation."""

    def __init__(self):
        self.matrix = np.eye(4)
        self.chunks: list[np.ndarray] = []

    def transform(self, m: np.ndarray) -> None:
        self.matrix = self.matrix @ m

    def add(self, pts: np.ndarray) -> None:
        pts = np.asarray(pts, dtype=np.float64).reshape(-1, 3)
        if not np.array_equal(self.matrix, np.eye(4)):
            pts = pts @ self.matrix[:3, :3].T + self.matrix[:3, 3]
        self.chunks.append(pts)

    def result(self) -> PointSet:
        groups, first = [], 0
        for c in self.chunks:
            groups.append((first, len(c)))
            first += len(c)
        pos = np.concatenate(self.chunks) if self.chunks else np.zeros((0, 3))
        return PointSet(pos, groups)


def _apply(b: _Builder, key: str, v: np.ndarray) -> None:
    """One section with its numbers (count already checked)."""
    if key == "POINTS":
        b.add(v)
    elif key == "POINTSLIST":
        if np.any(v[6:] < 1) or np.any(v[6:] != np.round(v[6:])):
            raise ValueError("the counts nx ny nz must be whole numbers >= 1")
        b.add(_grid(v[0:3], v[3:6], v[6:9].astype(int)))
    elif key == "POINTSENDLIST":
        n = np.array([_end_count(v[i], v[3 + i], v[6 + i]) for i in range(3)])
        if np.any(n < 1):
            raise ValueError("each end value must be reachable from the start by the step")
        b.add(_grid(v[0:3], v[3:6], n))
    elif key == "MOVE":
        m = np.eye(4)
        m[:3, 3] = v
        b.transform(m)
    elif key == "SCALE":
        b.transform(np.diag([v[0], v[1], v[2], 1.0]))
    elif key == "ROTATEAXIS":
        b.transform(_rotation(v[0], v[1:4], v[4:7]))
    elif key == "RESET":
        b.matrix = np.eye(4)


def read_points_file(path: str | Path) -> PointSet:
    """Parse a MeasureTool points file; errors name the file, the line and the section."""
    text = Path(path).read_text(encoding="utf-8", errors="replace")
    tokens: list[tuple[str, int]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        tokens += [(t, lineno) for t in line.split("#", 1)[0].split()]
    b = _Builder()
    i = 0
    while i < len(tokens):
        word, line = tokens[i]
        key = word.upper()
        if key not in _KEYWORDS:
            raise DsphError(f"expected one of {', '.join(_KEYWORDS)}, found {word!r}", file=path,
                            line=line, element="points")
        j = i + 1
        nums: list[float] = []
        while j < len(tokens) and tokens[j][0].upper() not in _KEYWORDS:
            try:
                nums.append(float(tokens[j][0]))
            except ValueError:
                raise DsphError(f"expected a number, found {tokens[j][0]!r}", file=path,
                                line=tokens[j][1], element=key) from None
            j += 1
        need = _KEYWORDS[key]
        last_line = tokens[j - 1][1]
        if key == "POINTS":
            if not nums or len(nums) % 3:
                raise DsphError(f"expected x y z triples, found {len(nums)} numbers", file=path,
                                line=last_line, element=key)
        elif len(nums) != need:
            raise DsphError(f"expected {need} numbers, found {len(nums)}", file=path,
                            line=last_line, element=key)
        try:
            _apply(b, key, np.array(nums, dtype=np.float64))
        except ValueError as e:
            raise DsphError(str(e), file=path, line=line, element=key) from None
        i = j
    pts = b.result()
    if len(pts.pos) == 0:
        raise DsphError("no points defined (expected POINTS, POINTSLIST or POINTSENDLIST)",
                        file=path, line=max(1, len(text.splitlines())), element="points")
    return pts


def parse_points_def(text: str) -> PointSet:
    """Points of ``-pointsdef:`` (``pt=x:y:z``, ``ptls[x=..,y=..,z=..]``, ``ptels[...]``)."""
    b = _Builder()
    for item in re.findall(r"[^,\[]+(?:\[[^\]]*\])?", text):
        item = item.strip()
        m = re.fullmatch(r"pt=([^:]+):([^:]+):([^:]+)", item, re.I)
        g = re.fullmatch(r"(ptls|ptels)\[(.*)\]", item, re.I)
        try:
            if m:
                b.add(np.array([float(x) for x in m.groups()]))
            elif g:
                axes = dict(a.split("=", 1) for a in g.group(2).split(","))
                v = np.array([[float(x) for x in axes[c].split(":")] for c in "xyz"])
                if v.shape != (3, 3):
                    raise ValueError
                _apply(b, "POINTSLIST" if g.group(1).lower() == "ptls" else "POINTSENDLIST",
                       v.T.ravel())
            else:
                raise ValueError
        except (ValueError, KeyError):
            raise DsphError(f"expected pt=x:y:z, ptls[x=x0:dx:n,y=...,z=...] or "
                            f"ptels[x=x0:dx:xend,y=...,z=...], found {item!r}",
                            element="-pointsdef") from None
    pts = b.result()
    if len(pts.pos) == 0:
        raise DsphError("no points defined", element="-pointsdef")
    return pts


def read_points_pos(path: str | Path) -> np.ndarray:
    """Positions per part of ``-pointspos``: array (nparts, npoints, 3)."""
    rows = []
    for lineno, line in enumerate(Path(path).read_text().splitlines(), start=1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        try:
            vals = [float(x) for x in line.rstrip(";").split(";")]
        except ValueError:
            raise DsphError("expected numbers separated by ';'", file=path, line=lineno,
                            element="-pointspos") from None
        if len(vals) % 3 or (rows and len(vals) != rows[0].size):
            raise DsphError(f"expected the same x;y;z triples on every line, found {len(vals)} numbers",
                            file=path, line=lineno, element="-pointspos")
        rows.append(np.array(vals))
    if not rows:
        raise DsphError("no positions found", file=path, line=1, element="-pointspos")
    return np.stack(rows).reshape(len(rows), -1, 3)
