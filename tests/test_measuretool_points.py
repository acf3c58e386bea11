"""Points-file grammar, -pointsdef, -pointspos; interpolation checked on analytic fields."""
from __future__ import annotations

import numpy as np
import pytest

from dsph.cells import build_cell_list
from dsph.errors import DsphError
from dsph.kernels import KernelConstants
from measuretool.interpolate import kernel_sums, shepard
from measuretool.points import parse_points_def, read_points_file, read_points_pos

#: Wendland alpha_D times h^dim as DualSPHysics codes it (spec 1.3): 0.557 (2-D), 0.41778 (3-D).
WENDLAND_ALPHA = {2: 0.557, 3: 0.41778}


def _pts(tmp_path, text):
    f = tmp_path / "p.txt"
    f.write_text(text)
    return read_points_file(f).pos


def test_points_and_lists(tmp_path):
    pos = _pts(tmp_path, "# header\nPOINTS\n0.3 0 0.15  # first\n0.5 0 0.10\n"
                         "POINTSLIST\n0 0 0\n0.5 0 0.1\n2 1 3\n")
    expect = [[0.3, 0, 0.15], [0.5, 0, 0.1], [0, 0, 0], [0, 0, 0.1], [0, 0, 0.2],
              [0.5, 0, 0], [0.5, 0, 0.1], [0.5, 0, 0.2]]
    np.testing.assert_allclose(pos, expect, atol=1e-15)
    same = _pts(tmp_path, "POINTSENDLIST 0 0 0  0.5 0 0.1  0.5 0 0.2")
    np.testing.assert_allclose(same, expect[2:], atol=1e-15)


def test_transformations(tmp_path):
    # GenCase order: the last transformation given acts first: scale then move.
    pos = _pts(tmp_path, "MOVE 1 0 0\nSCALE 2 2 2\nPOINTS 1 0 0\nRESET\nPOINTS 1 0 0\n")
    np.testing.assert_allclose(pos, [[3, 0, 0], [1, 0, 0]])
    rot = _pts(tmp_path, "ROTATEAXIS 90 0 0 0 0 0 1\nPOINTS 1 0 0 0 1 0")
    np.testing.assert_allclose(rot, [[0, 1, 0], [-1, 0, 0]], atol=1e-12)
    off = _pts(tmp_path, "ROTATEAXIS 180 1 0 0 1 0 1\nPOINTS 2 0 5")   # axis x=1, y=0
    np.testing.assert_allclose(off, [[0, 0, 5]], atol=1e-12)


@pytest.mark.parametrize("text,line,what", [
    ("POINTS\n0 0 0\n1 2\n", 3, "triples"),
    ("POINTS\n0 0 x\n", 2, "expected a number"),
    ("\n\nPOINTSLIST\n0 0 0\n1 1 1\n2 2\n", 6, "expected 9 numbers"),
    ("POINTSLIST 0 0 0 1 1 1 2 0.5 1\n", 1, "whole numbers"),
    ("POINT 0 0 0\n", 1, "expected one of"),
    ("# only a comment\n", 1, "no points"),
])
def test_syntax_errors_name_the_line(tmp_path, text, line, what):
    f = tmp_path / "bad.txt"
    f.write_text(text)
    with pytest.raises(DsphError) as e:
        read_points_file(f)
    assert e.value.line == line and what in e.value.message
    assert e.value.oneline().startswith(f"{f}:{line}: ")


def test_pointsdef_equals_file(tmp_path):
    d = parse_points_def("pt=0.3:0:0.15,ptls[x=0:0.5:2,y=0:0:1,z=0:0.1:3],ptels[x=1:1:2,y=0:0:0,z=0:0:0]")
    f = _pts(tmp_path, "POINTS 0.3 0 0.15\nPOINTSLIST 0 0 0 0.5 0 0.1 2 1 3\nPOINTSENDLIST 1 0 0 1 0 0 2 0 0")
    np.testing.assert_allclose(d.pos, f, atol=1e-15)
    with pytest.raises(DsphError):
        parse_points_def("pt=1:2")


def test_pointspos(tmp_path):
    f = tmp_path / "pp.csv"
    f.write_text("# moving points\n0;0;0;1;0;1\n0.1;0;0;1.1;0;1\n")
    p = read_points_pos(f)
    assert p.shape == (2, 2, 3)
    np.testing.assert_allclose(p[1, 1], [1.1, 0, 1])
    f.write_text("0;0;0\n1;2\n")
    with pytest.raises(DsphError) as e:
        read_points_pos(f)
    assert e.value.line == 2


@pytest.mark.parametrize("dim", [2, 3])
def test_interpolation_of_constant_and_linear_fields(dim):
    """On a regular lattice the Shepard interpolation returns a constant exactly and, at lattice
    points (symmetric neighbourhood), a linear field exactly; the kernel sum is ~1 (lattice
    quadrature of the Wendland kernel at h/dp = 1.2-1.5: within 3 %).

    Off the lattice, Shepard of a linear field f is f at the kernel-weighted centroid
    x_W = sum_j W_j x_j / sum_j W_j, not f(x) (the first moment of the lattice does not vanish
    there): an independent float64 evaluation of x_W (Wendland (1 - q/2)^4 (2q + 1); the constant
    alpha_D cancels) gives the expected value to float32 rounding (measured 1e-9 to 2e-8
    relative), and so does the kernel sum with the coded alpha_D (measured 1e-7).  The off-lattice
    point's Shepard error f(x_W) - f(x) is -3.0e-4 (2-D) and -1.5e-5 (3-D) here."""
    dp = 0.01
    h = (1.2 if dim == 2 else 1.5) * dp
    n = 21
    ax = np.arange(n) * dp
    if dim == 2:
        gx, gz = np.meshgrid(ax, ax, indexing="ij")
        pos = np.column_stack([gx.ravel(), np.zeros(gx.size), gz.ravel()])
    else:
        gx, gy, gz = np.meshgrid(ax, ax, ax, indexing="ij")
        pos = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()])
    vol = np.full(len(pos), np.float32(dp ** dim))
    field = (3.0 + 2.0 * pos[:, 0] - 5.0 * pos[:, 2]).astype(np.float32)
    values = np.column_stack([np.full(len(pos), 7.5, np.float32), field])
    kc = KernelConstants.compute(h, dim)
    cells = build_cell_list(pos, dim, size=float(kc.kernel_size))
    mid = 10 * dp
    y = 0 if dim == 2 else mid
    points = np.array([[mid, y, mid], [mid + 0.003, y, mid - 0.004]])
    ksum, sums = kernel_sums(points, cells, pos, vol, values, kc)
    out = shepard(ksum, sums, 0.5, 0.0, True)
    np.testing.assert_allclose(ksum, 1.0, atol=0.03)
    np.testing.assert_allclose(out[:, 0], 7.5, rtol=1e-6)
    np.testing.assert_allclose(out[0, 1], 3.0 + 2.0 * mid - 5.0 * mid, rtol=1e-6)
    # independent float64 lattice sums: kernel sum and the Shepard centroid of each point
    q = np.linalg.norm(points[:, None, :] - pos[None, :, :], axis=2) / h
    w = np.where(q <= 2.0, (1.0 - q / 2.0) ** 4 * (2.0 * q + 1.0), 0.0)
    np.testing.assert_allclose(ksum, WENDLAND_ALPHA[dim] / h ** dim * w.sum(axis=1) * dp ** dim, rtol=1e-6)
    centroid = w @ pos / w.sum(axis=1)[:, None]
    np.testing.assert_allclose(out[:, 1], 3.0 + 2.0 * centroid[:, 0] - 5.0 * centroid[:, 2], rtol=1e-6)
    # the off-lattice point really is off: Shepard does not give f(x) there
    exact = 3.0 + 2.0 * points[1, 0] - 5.0 * points[1, 2]
    assert abs(out[1, 1] - exact) > 5e-6       # 5 x the rtol above at |f| = 2.7
    # far away: no particle, kernel sum 0, dummy value
    far, s = kernel_sums(np.array([[5.0, 0.0, 5.0]]), cells, pos, vol, values, kc)
    assert far[0] == 0 and np.all(shepard(far, s, 0.5, -1.0, True) == -1.0)
