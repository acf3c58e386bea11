"""The 3-D solver and force gauge give the 2-D slamming force on a periodic strip.

A cylinder spanning a slab of the 2-D tank that is periodic in y is a 2-D flow computed by the 3-D
code: per unit length its force must be the 2-D force, when both use the same particle spacing and
the same smoothing length h (coefh is defined on sqrt(dim) dp, so the 3-D coefh is the 2-D one times
sqrt(2/3)).  This checks the 3-D kernel, momentum and density sums, the periodic images and the 3-D
force gauge against the 2-D code, which the fixtures check against DualSPHysics.

Case: examples/01_cylinder_entry_2d (r 0.1 m, 5 m/s, water 2.0 x 0.5 m) at dp 0.04 to vt/r = 1;
the strip is 8 dp wide at h/dp 1.70 (2-D coefh 1.2) and 9 dp at h/dp 2.08 (3-D coefh 1.2), more
than 4h.  Compared over -0.3 <= vt/r <= 1: the ratio of the mean C_S (3-D/2-D) and the mean |C_S,3D
- C_S,2D| relative to the mean 2-D C_S.  Measured (2 threads, deterministic):

    h/dp 1.70: ratio 1.010, deviation 6.0 %  (gauge blind to periodic images: ratio 0.932)
    h/dp 2.08: ratio 1.075, deviation 8.5 %; C_S 9-10 at 0.6 <= vt/r <= 1 in both

Tolerances: ratio within 5 % (the blind gauge fails), deviation 10 %; at h/dp 2.08 the ratio within
10 %.  The second case is why the finite 3-D cylinder of examples/04 at dp 0.04 (h = 0.83 r) gives
C_S 8-12 after contact where the 2-D study run at dp 0.01 gives 1-2: the plateau comes with h ~ r
in 2-D as well, so it is resolution, not the 3-D code.
"""
from __future__ import annotations

import math
import sys

import numpy as np
import pytest
from lxml import etree

from conftest import EXAMPLES
from gencase.cli import main as gencase_main
from solver.cli import main as solver_main

sys.path.insert(0, str(EXAMPLES))
from common import analysis, setvars  # noqa: E402

DP = 0.04
VARS = {"tankL": "2.0", "depth": "0.5", "pen": "0.1"}   # the entry to vt/r = 1


def _strip(src, dst, cells: int) -> None:
    """The 2-D Def made a y-periodic slab ``cells`` dp wide: domain, boxes and cylinder span y."""
    tree = etree.parse(str(src))
    root = tree.getroot()
    last = f"#{cells - 1}*Dp"
    root.find(".//definition/pointmin").set("y", "-0.1")
    root.find(".//definition/pointmax").set("y", "1.0")
    for box in root.iter("drawbox"):
        box.find("point").set("y", "0")
        box.find("size").set("y", last)
    ends = root.find(".//drawcylinder").findall("point")
    ends[0].set("y", "0")
    ends[1].set("y", last)
    coefh = root.find(".//constantsdef/coefh")
    coefh.set("value", repr(float(coefh.get("value")) * math.sqrt(2.0 / 3.0)))
    params = root.find(".//execution/parameters")
    for key in ("YPeriodicIncX", "YPeriodicIncZ"):
        etree.SubElement(params, "parameter", key=key, value="0")
    tree.write(str(dst))


def _run(tmp, name, coefh: str, cells: int = 0):
    """C_S(vt/r) per unit length of the 2-D case (cells = 0) or of its periodic 3-D strip."""
    d = tmp / name
    d.mkdir()
    setvars.set_vars(EXAMPLES / "01_cylinder_entry_2d" / "CylinderEntry2D_Def.xml", d / "Case_Def.xml",
                     {**VARS, "constantsdef.coefh": coefh})
    if cells:
        _strip(d / "Case_Def.xml", d / "Case_Def.xml", cells)
    assert gencase_main([str(d / "Case_Def"), str(d / "Case"), f"-dp:{DP}"]) == 0
    assert solver_main([str(d / "Case"), str(d), "-ompthreads:2", "-sv:none"]) == 0
    df, p = analysis.cylinder_cs(d)
    assert p["dim"] == (3 if cells else 2)
    return df["vt_r"].to_numpy(), df["cs"].to_numpy() / (cells * DP if cells else 1.0), p


@pytest.mark.slow   # 3-D runs to vt/r = 1 (about a minute cold); the default suite runs the 3-D code in
#                    examples/04's steps and the 3-D pair terms in test_solver_terms
@pytest.mark.parametrize("coefh, cells, ratio_tol, late", [
    ("1.2", 8, 0.05, (2.0, 6.0)), ("1.4696938", 9, 0.10, (7.0, 12.0))])
def test_periodic_strip_has_the_2d_force(tmp_path, coefh, cells, ratio_tol, late):
    """coefh is the 2-D one; the strip gets the same h (checked) and the curves must agree; both
    mean C_S over 0.6 <= vt/r <= 1 lie in ``late`` (the plateau that grows with h/r)."""
    x2, c2, p2 = _run(tmp_path, "plane", coefh)
    x3, c3, p3 = _run(tmp_path, "strip", coefh, cells)
    assert p3["h"] == pytest.approx(p2["h"], rel=1e-6)
    grid = np.linspace(-0.3, 1.0, 131)
    a, b = np.interp(grid, x2, c2), np.interp(grid, x3, c3)
    assert a.mean() > 2.0                     # a real slamming force, not two zeros
    ratio = b.mean() / a.mean()
    dev = np.abs(b - a).mean() / a.mean()
    assert abs(ratio - 1.0) < ratio_tol, f"mean C_S 3-D / 2-D = {ratio:.3f}"
    tail = grid >= 0.6
    assert late[0] < a[tail].mean() < late[1] and late[0] < b[tail].mean() < late[1]
    assert dev < 0.10, f"3-D strip C_S differs from 2-D by {100 * dev:.1f} % (mean over -0.3 <= vt/r <= 1)"
