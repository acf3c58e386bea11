"""isosurface (DualSPHysics IsoSurface) against geometry nobody here chose: the real DualSPHysics 5.4
dam break run of the fixtures (2-D) and a 3-D block of water made by our gencase from a Def below.

No real IsoSurface output exists among the fixtures, so the checks are physical:

* dam break PART 0 (fixtures/gencase/dambreak_2d/CaseDambreakVal2D_Def.xml: water column
  ``point (0, 0)``, ``size (1, 2)``, dp 0.02; its lowest row is z = dp, z = 0 is the tank bottom):
  the iso-line lies on the particle box, top at z = 2 + dp/2 and front at x = 1 + dp/2.
  Measured: 0.006 dp above the top face, 0.004..0.006 dp beyond the front face.
* dam break PARTs 0-4: the area enclosed by the iso-line equals the fluid volume sum(m/rho)
  (per unit width) of the particles still in the domain: measured ratio 1.0011 .. 1.0030.
* 3-D block 16 x 11 x 8 dp (dp 0.02, h = 2.08 dp): the surface is closed, its bounds are the particle
  box +- dp/2 within 0.003 dp, the top face (away from the edges) lies within 0.015 dp of
  z_top + dp/2.  The kernel sum rounds the edges and corners (on an edge the kernel sum at the box
  face is 1/4 instead of 1/2) over a radius ~h, so the enclosed volume (0.899 of the particle box)
  and the slice's area (0.949 of the rectangle) have no independent value here: their bands, and
  the one on the line's error with nodes 2 dp apart, are regressions in test_regression_tools.py.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import vtk
from vtk.util.numpy_support import vtk_to_numpy

from conftest import FIXTURES
from dsph.cells import build_cell_list
from dsph.files import read_case_bi4, read_part
from dsph.kernels import KernelConstants
from dsph.pointsums import node_sums, point_sums
from dsph.vtkio import read_polydata
from gencase.cli import main as gencase_main
from partvtk.isosurface import main

DATA = FIXTURES / "solver" / "dambreak_2d" / "data"
# Water column of CaseDambreakVal2D_Def.xml (fixtures README, dambreak_2d): x 0..1, z 0..2 m.
COLUMN_X1, COLUMN_Z1 = 1.0, 2.0

BLOCK_DEF = """<?xml version="1.0" encoding="UTF-8" ?>
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.2" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.02">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.1" y="-0.1" z="-0.1" />
                <pointmax x="0.5" y="0.4" z="0.3" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0.02" />
                        <size x="0.3" y="0.2" z="0.14" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.06" y="-0.06" z="0" />
                        <size x="0.42" y="0.32" z="0" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <parameters>
            <parameter key="Visco" value="0.01" />
            <parameter key="TimeMax" value="0.1" />
            <parameter key="TimeOut" value="0.1" />
        </parameters>
    </execution>
</case>
"""
# The block of BLOCK_DEF: fluid particles x 0..0.3, y 0..0.2, z 0.02..0.16 (the plate is at z = 0).
BLOCK_LO = np.array([0.0, 0.0, 0.02])
BLOCK_HI = np.array([0.3, 0.2, 0.16])


def _points(poly: vtk.vtkPolyData) -> np.ndarray:
    if poly.GetNumberOfPoints() == 0:
        return np.zeros((0, 3))
    return vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float64)


def _arrays(poly: vtk.vtkPolyData) -> dict[str, np.ndarray]:
    pd = poly.GetPointData()
    return {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}


def _loops(poly: vtk.vtkPolyData, axes: tuple[int, int]) -> list[tuple[bool, float]]:
    """(closed, |area|) of every polyline the line segments of ``poly`` join into."""
    strip = vtk.vtkStripper()
    strip.SetInputData(poly)
    strip.JoinContiguousSegmentsOn()
    strip.Update()
    out = strip.GetOutput()
    pts = _points(out)[:, list(axes)]
    lines = out.GetLines()
    off = vtk_to_numpy(lines.GetOffsetsArray())
    conn = vtk_to_numpy(lines.GetConnectivityArray())
    loops = []
    for a, b in zip(off[:-1], off[1:]):
        ids = conn[a:b]
        p = pts[ids]
        area = 0.5 * abs(np.sum(p[:-1, 0] * p[1:, 1] - p[1:, 0] * p[:-1, 1]))
        loops.append((bool(ids[0] == ids[-1]), float(area)))
    return loops


@pytest.fixture(scope="module")
def dambreak(tmp_path_factory):
    """isosurface on the real dam break run: -saveiso and -saveslice, every PART, all variables."""
    out = tmp_path_factory.mktemp("iso2d")
    assert main(["-dirin", str(DATA), "-saveiso", str(out / "Surface.vtk"), "-saveslice",
                 str(out / "Slices"), "-vars:+idp,rhop,press,mass,type,mk"]) == 0
    return out


def make_block(d: Path) -> Path:
    """Case.bi4 of the 3-D block (our gencase) in ``d`` and isosurface -casein on it: the surface
    ``out/Surface_0000.vtk`` and the slice x = 0.15 ``out/Slice_0000.vtk``."""
    (d / "Block_Def.xml").write_text(BLOCK_DEF)
    assert gencase_main([str(d / "Block_Def"), str(d / "Case"), "-save:-vtkcells,-vtkfreept"]) == 0
    assert main(["-casein", str(d / "Case"), "-saveiso", str(d / "out" / "Surface"),
                 "-saveslice", str(d / "out" / "Slice"), "-slicevec:0.15:0.1:0:1:0:0",
                 "-vars:+idp,mk"]) == 0
    return d


@pytest.fixture(scope="module")
def block(tmp_path_factory):
    return make_block(tmp_path_factory.mktemp("iso3d"))


def test_dambreak_part0_line_on_the_column_box(dambreak):
    part = read_part(DATA / "Part_0000.bi4")
    dp = part.head.dp
    fluid = part.pos[part.ptype == 3]
    # The fixture's particles fill the Def's column (the row z = 0 is the tank bottom).
    assert np.allclose(fluid.max(axis=0)[[0, 2]], [COLUMN_X1, COLUMN_Z1], atol=1e-6)
    poly = read_polydata(dambreak / "Surface_0000.vtk")
    assert poly.GetNumberOfLines() == poly.GetNumberOfCells() > 0
    pts = _points(poly)
    assert np.all(pts[:, 1] == 0.0)                         # the 2-D plane, y = Data2dPosY
    top = pts[(pts[:, 0] > 0.1) & (pts[:, 0] < 0.9) & (pts[:, 2] > 1.5), 2]
    front = pts[(pts[:, 2] > 0.1) & (pts[:, 2] < 1.9) & (pts[:, 0] > 0.5), 0]
    assert len(top) > 30 and len(front) > 80
    assert np.abs(top - (COLUMN_Z1 + dp / 2)).max() < 0.05 * dp        # measured 0.006 dp
    assert np.abs(front - (COLUMN_X1 + dp / 2)).max() < 0.05 * dp      # measured 0.006 dp
    # The whole line is the particle box +- dp/2 (the fluid only: the tank is not selected).
    lo = fluid.min(axis=0) - dp / 2
    hi = fluid.max(axis=0) + dp / 2
    assert np.abs(pts.min(axis=0)[[0, 2]] - lo[[0, 2]]).max() < 0.05 * dp
    assert np.abs(pts.max(axis=0)[[0, 2]] - hi[[0, 2]]).max() < 0.05 * dp
    arrays = _arrays(poly)
    assert sorted(arrays) == ["Idp", "Mass", "Mk", "Press", "Rhop", "Type", "Vel"]
    assert arrays["Vel"].shape == (len(pts), 3) and np.all(arrays["Vel"] == 0)   # at rest
    assert np.all(arrays["Type"] == 3) and np.all(arrays["Mk"] == 1)            # fluid mk 1
    assert np.all((arrays["Idp"] >= 301) & (arrays["Idp"] <= 5350))            # fluid ids
    assert np.allclose(arrays["Mass"], part.head.massfluid, rtol=1e-6)         # Shepard of m
    assert np.all(arrays["Rhop"] >= 1000.0) and np.all(arrays["Press"] >= 0)


@pytest.mark.parametrize("cpart", range(5))
def test_dambreak_enclosed_area_is_the_fluid_volume(dambreak, cpart):
    part = read_part(DATA / f"Part_{cpart:04d}.bi4")
    fluid = part.ptype == 3
    volume = float(np.sum(part.head.massfluid / part.rhop[fluid].astype(np.float64)))
    loops = _loops(read_polydata(dambreak / f"Surface_{cpart:04d}.vtk"), (0, 2))
    assert loops and all(closed for closed, _ in loops)
    area = sum(a for _, a in loops)
    assert area / volume == pytest.approx(1.0, abs=0.01)                 # measured 1.0011..1.0030


def test_dambreak_2d_slice_is_the_iso_line(dambreak):
    for cpart in range(5):
        iso = dambreak / f"Surface_{cpart:04d}.vtk"
        assert (dambreak / f"Slices_{cpart:04d}.vtk").read_bytes() == iso.read_bytes()


def test_3d_block_surface(block):
    case = read_case_bi4(block / "Case.bi4")
    dp = case.head.dp
    fluid = case.pos[case.ptype == 3]
    assert np.allclose(fluid.min(axis=0), BLOCK_LO) and np.allclose(fluid.max(axis=0), BLOCK_HI)
    poly = read_polydata(block / "out" / "Surface_0000.vtk")
    pts = _points(poly)
    lo, hi = BLOCK_LO - dp / 2, BLOCK_HI + dp / 2
    assert np.abs(pts.min(axis=0) - lo).max() < 0.02 * dp               # measured 0.003 dp
    assert np.abs(pts.max(axis=0) - hi).max() < 0.02 * dp
    inner = ((pts[:, 0] > lo[0] + 3 * dp) & (pts[:, 0] < hi[0] - 3 * dp)
             & (pts[:, 1] > lo[1] + 3 * dp) & (pts[:, 1] < hi[1] - 3 * dp) & (pts[:, 2] > hi[2] - dp))
    assert inner.sum() > 20
    assert np.abs(pts[inner, 2] - hi[2]).max() < 0.05 * dp             # measured 0.015 dp
    edges = vtk.vtkFeatureEdges()
    edges.SetInputData(poly)
    edges.BoundaryEdgesOn()
    edges.NonManifoldEdgesOn()
    edges.FeatureEdgesOff()
    edges.ManifoldEdgesOff()
    edges.Update()
    assert edges.GetOutput().GetNumberOfCells() == 0                   # a closed surface
    arrays = _arrays(poly)
    assert sorted(arrays) == ["Idp", "Mk", "Vel"]
    assert np.all(arrays["Vel"] == 0) and np.all(arrays["Mk"] == 1)
    nbound = case.head.case_nfixed
    assert np.all(arrays["Idp"] >= nbound)                             # the plate is not selected


def test_3d_block_slice(block):
    dp = read_case_bi4(block / "Case.bi4").head.dp
    poly = read_polydata(block / "out" / "Slice_0000.vtk")
    pts = _points(poly)
    assert np.allclose(pts[:, 0], 0.15, atol=1e-6)
    lo, hi = BLOCK_LO - dp / 2, BLOCK_HI + dp / 2
    assert np.abs(pts.min(axis=0)[1:] - lo[1:]).max() < 0.02 * dp
    assert np.abs(pts.max(axis=0)[1:] - hi[1:]).max() < 0.02 * dp
    loops = _loops(poly, (1, 2))
    assert len(loops) == 1 and loops[0][0]
    assert loops[0][1] < (hi[1] - lo[1]) * (hi[2] - lo[2])             # inside the rectangle (round corners)


def test_3d_slice_data_modes(block, tmp_path):
    args = ["-casein", str(block / "Case"), "-slice3pt:0:0.1:0:1:0.1:0:0:0.1:1", "-vars:+idp"]
    for mode in ("none", "nearest"):
        assert main([*args, "-saveslice", str(tmp_path / mode), f"-slicedata:{mode}"]) == 0
    none = read_polydata(tmp_path / "none_0000.vtk")
    nearest = read_polydata(tmp_path / "nearest_0000.vtk")
    assert none.GetNumberOfCells() == nearest.GetNumberOfCells() > 0
    assert np.allclose(_points(none)[:, 1], 0.1, atol=1e-6)
    assert _arrays(none) == {}
    surface = _arrays(read_polydata(block / "out" / "Surface_0000.vtk"))
    assert set(np.unique(_arrays(nearest)["Idp"])) <= set(np.unique(surface["Idp"]))


def test_3d_move_and_mk_filter(block, tmp_path):
    assert main(["-casein", str(block / "Case"), "-filexml", "AUTO", "-onlymk:1", "-move:0.5:0:-1",
                 "-saveiso", str(tmp_path / "M")]) == 0
    moved = read_polydata(tmp_path / "M_0000.vtk")
    base = read_polydata(block / "out" / "Surface_0000.vtk")
    assert moved.GetNumberOfCells() == base.GetNumberOfCells()
    assert np.allclose(_points(moved), _points(base) + [0.5, 0.0, -1.0], atol=1e-5)
    assert main(["-casein", str(block / "Case"), "-onlymk:10", "-saveiso", str(tmp_path / "P"),
                 "-onlytype:-all,+bound"]) == 0
    # The plate is one layer of particles: thinner than the kernel resolves, its mass field stays
    # below 0.5 m everywhere (max 0.36 m), so the file is written with no surface.
    plate = read_polydata(tmp_path / "P_0000.vtk")
    assert plate.GetNumberOfPoints() == 0


def test_default_threshold_is_half_the_fluid_mass(dambreak, tmp_path):
    mass = read_part(DATA / "Part_0002.bi4").head.massfluid
    assert main(["-dirin", str(DATA), "-files:2", "-saveiso", str(tmp_path / "S"),
                 f"-isovar:mass:{0.5 * mass!r}", "-vars:+idp,rhop,press,mass,type,mk"]) == 0
    assert (tmp_path / "S_0002.vtk").read_bytes() == (dambreak / "Surface_0002.vtk").read_bytes()
    # A lower threshold encloses more: the line moves outwards.
    assert main(["-dirin", str(DATA), "-files:0", "-saveiso", str(tmp_path / "L"),
                 f"-isovar:mass:{0.3 * mass!r}"]) == 0
    top = _points(read_polydata(tmp_path / "L_0000.vtk"))[:, 2].max()
    assert top > COLUMN_Z1 + 0.5 * read_part(DATA / "Part_0000.bi4").head.dp


def test_thread_count_does_not_change_the_file(tmp_path, thread_counts):
    for n in (1, 2):
        assert main(["-dirin", str(DATA), "-first:4", "-saveiso", str(tmp_path / f"T{n}"),
                     f"-threads:{n}"]) == 0
    assert {1, 2} <= set(thread_counts)
    assert (tmp_path / "T1_0004.vtk").read_bytes() == (tmp_path / "T2_0004.vtk").read_bytes()


def test_no_particle_selected_gives_an_empty_file(tmp_path):
    assert main(["-dirin", str(DATA), "-last:0", "-onlypos:10:10:10:11:11:11",
                 "-saveiso", str(tmp_path / "E")]) == 0
    poly = read_polydata(tmp_path / "E_0000.vtk")
    assert poly.GetNumberOfPoints() == 0 and poly.GetNumberOfCells() == 0


def test_node_and_vertex_sums_are_the_shared_point_sums():
    """The sums isosurface takes from dsph.pointsums: at the nodes of a grid they are the point sums at
    those nodes bit for bit, the nearest particle of a vertex is the brute-force one, and in 2-D the
    vertex variant measures in the x-z plane (MeasureTool's variant in space)."""
    rng = np.random.default_rng(13)
    dp = 0.02
    kc = KernelConstants.compute(1.2 * dp, 3)
    pos = rng.uniform(0.0, 10 * dp, (600, 3))
    vol = np.full(len(pos), np.float32(dp ** 3))
    values = rng.uniform(-1.0, 1.0, (len(pos), 2)).astype(np.float32)
    cells = build_cell_list(pos, 3, size=float(kc.kernel_size))
    origin, d, shape = np.array([-0.01, 0.003, -0.02]), 0.7 * dp, np.array([17, 15, 19])
    i = np.arange(int(np.prod(shape)))
    t = i // shape[0]
    nodes = np.column_stack([origin[0] + (i % shape[0]) * d, origin[1] + (t % shape[1]) * d,
                             origin[2] + (t // shape[1]) * d])
    ksum, sums, near = point_sums(nodes, cells, pos, vol, values, kc, nearest=True, plane=True)
    assert np.array_equal(node_sums(origin, d, shape, cells, pos, vol, kc), ksum)
    assert ksum.min() == 0 and ksum.max() > 0.5 and sums.shape == (len(nodes), 2)
    d2 = ((nodes[:, None, :] - pos[None, :, :]) ** 2).sum(axis=2)
    inside = d2.min(axis=1) <= kc.kernel_size2
    clear = np.abs(d2.min(axis=1) / kc.kernel_size2 - 1) > 1e-5      # float32 and float64 agree
    assert np.array_equal(near[clear], np.where(inside, d2.argmin(axis=1), -1)[clear])
    # 2-D: a vertex dp off the plane y = 0 has the sums of the one on it; MeasureTool's sums do not.
    flat = pos * [1, 0, 1]
    kc2 = KernelConstants.compute(1.2 * dp, 2)
    cells2 = build_cell_list(flat, 2, size=float(kc2.kernel_size))
    on, off = np.array([[0.1, 0.0, 0.1]]), np.array([[0.1, dp, 0.1]])
    args = (cells2, flat, vol, values, kc2)
    assert point_sums(off, *args, nearest=True, plane=True)[0] == point_sums(on, *args, nearest=True,
                                                                               plane=True)[0]
    assert point_sums(off, *args)[0] < point_sums(on, *args)[0]


def top_line_error(tmp_path: Path, distnode_dp: float) -> float:
    """Largest distance, in dp, of dam break PART 0's iso-line top (0.1 < x < 0.9) from z = 2 + dp/2,
    with nodes ``distnode_dp`` dp apart."""
    dp = read_part(DATA / "Part_0000.bi4").head.dp
    assert main(["-dirin", str(DATA), "-last:0", "-saveiso", str(tmp_path / "C"),
                 f"-distnode_dp:{distnode_dp}"]) == 0
    pts = _points(read_polydata(tmp_path / "C_0000.vtk"))
    top = pts[(pts[:, 0] > 0.1) & (pts[:, 0] < 0.9) & (pts[:, 2] > 1.5), 2]
    assert len(top) > 10
    return float(np.abs(top - (COLUMN_Z1 + dp / 2)).max() / dp)


def test_node_distance_and_limits(tmp_path):
    dp = read_part(DATA / "Part_0000.bi4").head.dp
    # Nodes 2 dp apart: the option takes effect (worse than the 0.05 dp that 1 dp nodes meet), and the
    # line stays between the two nodes that straddle the iso-value, within one node distance (2 dp)
    # of the box.  Measured 0.19 dp; its tighter band is a regression (test_regression_tools.py).
    assert 0.05 < top_line_error(tmp_path, 2) < 2.0
    # -iso_limits: only the part of the line inside them.
    assert main(["-dirin", str(DATA), "-last:0", "-saveiso", str(tmp_path / "Q"),
                 "-iso_limits:0.5:-1:1.5:2:1:3"]) == 0
    pts = _points(read_polydata(tmp_path / "Q_0000.vtk"))
    assert pts[:, 0].min() >= 0.5 - 1e-6 and pts[:, 2].min() >= 1.5 - 1e-6
    assert np.abs(pts[pts[:, 0] < 0.9, 2] - (COLUMN_Z1 + dp / 2)).max() < 0.05 * dp


@pytest.mark.parametrize("args, message", [
    (["-dirin", "{o}/missing", "-saveiso", "{o}/S"], "data folder not found"),
    (["-dirin", str(DATA), "-saveiso", "{o}/S", "-unknown:3"], '"-unknown:3" unrecognised or invalid'),
    (["-dirin", str(DATA), "-saveiso", "{o}/S", "-onlyid:3"], '"-onlyid:3" unrecognised or invalid'),
    (["-dirin", str(DATA)], "no output"),
    (["-dirin", str(DATA), "-saveiso", "{o}/S", "-onlymk:99"], "mk 99 does not exist"),
    (["-dirin", str(DATA), "-saveiso", "{o}/S", "-vars:+vor"], "needs the particle interaction"),
    (["-dirin", str(DATA), "-saveiso", "{o}/S", "-isovar:rhop:1000"], "mass field only"),
    (["-dirin", str(DATA), "-saveiso", "{o}/S", "-distnode_dp:0"], "expected a positive value"),
    (["-dirin", str(DATA), "-saveiso", "{o}/S", "-slicedata:all"], "expected one of"),
    (["-casein", "{o}/NoCase", "-saveiso", "{o}/S"], "case file not found"),
])
def test_bad_input_is_one_line(tmp_path, capsys, args, message):
    assert main([a.format(o=tmp_path) for a in args]) == 1
    err = capsys.readouterr().err
    assert err.startswith("isosurface: ") and message in err and err.count("\n") == 1
    assert not list(tmp_path.glob("S_*.vtk"))


def test_3d_slice_needs_planes(block, tmp_path, capsys):
    assert main(["-casein", str(block / "Case"), "-saveslice", str(tmp_path / "S")]) == 1
    assert "-slicevec" in capsys.readouterr().err
    assert not list(tmp_path.glob("S_*.vtk"))


def test_command_line(tmp_path):
    cmd = [sys.executable, "-m", "partvtk.isosurface"]
    ok = subprocess.run([*cmd, "-dirin", str(DATA), "-saveiso", str(tmp_path / "sub" / "Surface"),
                         "-last:0"], capture_output=True, text=True, cwd=Path(__file__).parents[1])
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "sub" / "Surface_0000.vtk").is_file()
    assert "SaveIso> " in ok.stdout
    bad = subprocess.run([*cmd, "-dirin", str(DATA), "-saveiso", str(tmp_path / "S"), "-nope"],
                         capture_output=True, text=True)
    assert bad.returncode == 1
    assert bad.stderr.startswith('isosurface: Parameter "-nope" unrecognised or invalid: not an option of '
                                 'isosurface, which takes -dirin, -dirdata,')
    assert bad.stderr.count("\n") == 1 and "-saveiso" in bad.stderr
    usage = subprocess.run([*cmd, "-h"], capture_output=True, text=True)
    assert usage.returncode == 0 and usage.stdout.startswith("usage: isosurface")
