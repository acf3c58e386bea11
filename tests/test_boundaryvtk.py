"""boundaryvtk: GenCase's shapes moved with the bodies of a real DualSPHysics 5.4 run.

No real BoundaryVTK output is among the fixtures, so the checks are physical: on the real runs
``solver/cylinder_fall_2d`` (floating cylinder mk 60, R 0.05, 97 particles) and
``solver/cylinder_entry_2d`` (moving cylinder mk 20, R 0.1, 349 particles), with GenCase's
``Case__Actual.vtk`` of the same cases (``gencase/*/``), the moved shape of every PART must sit on
the body's particles of that PART (Part files read with dsph.files; dp = 0.01 m):

* centroid of the moved shape points (the 24-gon rims and the two axis points) = centroid of the
  body particles within 1e-3 dp in x and z (measured: 1e-5 dp);
* rim radius about the particle centroid = R within 1e-3 dp (measured 1e-5 dp);
* every rim point within dp of a particle (measured 0.71 dp floating, 0.53 dp moving) and every
  particle within dp of the moved disc (at most 0.39 dp / 0.44 dp outside the rim).

The fixture body hardly rotates (|fomega| < 1e-3 rad/s), so the rotation is checked on synthetic
records built from the real ones: the body turned by 0.25 rad per PART (2-D, about +y) or about a
tilted axis (3-D), every shape point compared with ``c(t) + R(t) (x - c0)``.
"""
from __future__ import annotations

import dataclasses
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from vtk.util.numpy_support import vtk_to_numpy

from conftest import FIXTURES, REPO
from dsph import vtkio
from dsph.errors import DsphError
from dsph.files import (read_float_info, read_motion_ref, read_part, read_part_head, write_float_info,
                        write_motion_ref, write_part_head)
from dsph.toolargs import OptionReader
from partvtk import boundaryvtk
from partvtk.boundaryvtk import main, rigid_motion

DP = 0.01
FALL = ("cylinder_fall_2d", 60, 0.05, 97)       # case, mk, radius, particles
ENTRY = ("cylinder_entry_2d", 20, 0.1, 349)


def _case(tmp_path: Path, case: str) -> Path:
    """``tmp/Case__Actual.vtk`` + ``tmp/data`` (the layout GenCase + solver give in a dirout)."""
    shutil.copytree(FIXTURES / "solver" / case / "data", tmp_path / "data")
    shutil.copy(FIXTURES / "gencase" / case / "Case__Actual.vtk", tmp_path)
    return tmp_path


def _points(path: Path) -> np.ndarray:
    return vtk_to_numpy(vtkio.read_polydata(path).GetPoints().GetData()).astype(np.float64)


def _cell_mk(path: Path) -> np.ndarray:
    return vtk_to_numpy(vtkio.read_polydata(path).GetCellData().GetArray("Mk"))


@pytest.mark.parametrize("case,mk,radius,count", [FALL, ENTRY])
def test_moved_shape_sits_on_the_body_particles(tmp_path, capsys, case, mk, radius, count):
    d = _case(tmp_path, case)
    sel = "-onlytype:floating" if mk == 60 else f"-onlymk:{mk}"
    assert main(["-loadvtk", "AutoActual", "-motiondata", str(d / "data"),
                 "-savevtkdata", str(d / "out" / "Body"), sel]) == 0
    log = capsys.readouterr().out
    assert f"Body mk {mk} (" in log and "Case__Actual.vtk" in log
    head = read_part_head(d / "data" / "Part_Head.ibi4")
    for c in range(5):
        out = d / "out" / f"Body_{c:04d}.vtk"
        assert set(_cell_mk(out)) == {mk}
        pts = _points(out)
        assert len(pts) == 50                     # 2 x 24 rim points + 2 axis points
        part = read_part(d / "data" / f"Part_{c:04d}.bi4", head.blocks)
        body = part.pos[part.mk == mk]
        assert len(body) == count
        centre = body.mean(axis=0)
        assert np.all(np.abs(pts.mean(axis=0) - centre)[[0, 2]] < 1e-3 * DP), c
        r = np.hypot(pts[:, 0] - centre[0], pts[:, 2] - centre[2])
        rim = r > 0.5 * radius
        assert np.all(np.abs(r[rim] - radius) < 1e-3 * DP), c
        gap = np.hypot(pts[rim, 0][:, None] - body[None, :, 0], pts[rim, 2][:, None] - body[None, :, 2])
        assert gap.min(axis=1).max() < DP, c
        rp = np.hypot(body[:, 0] - centre[0], body[:, 2] - centre[2])
        assert rp.max() < radius + DP, c
        assert np.all(np.abs(pts[:, 1]) == pytest.approx(0.1))   # 2-D: y of the shape kept
    # The body moved as the fixture says: the floating cylinder's centre in the real PartFloatInfo
    # (0.132 m down by PART 4), the moving one's reference points in the real PartMotionRef (0.2 m).
    # Within 1e-6 m (1e-4 dp; float32 particle positions at ~0.4 m: ulp 3e-8 m); measured 1e-9 m
    # (floating) and 4e-9 m (moving), 2026-12-22.
    if mk == 60:
        fi = read_float_info(d / "data" / "PartFloatInfo.ibi4").parts
        fell = fi[0].center[0, 2] - fi[4].center[0, 2]
    else:
        mr = read_motion_ref(d / "data" / "PartMotionRef.ibi4").parts
        fell = mr[0].posref[:, 2].mean() - mr[4].posref[:, 2].mean()
    assert fell > 0.1
    z0, z4 = (_points(d / "out" / f"Body_{c:04d}.vtk")[:, 2].mean() for c in (0, 4))
    assert z0 - z4 == pytest.approx(fell, abs=1e-6)


def test_savevtk_of_all_shapes_is_gencase_file_again(tmp_path):
    src = FIXTURES / "gencase" / "cylinder_fall_2d" / "Case__Actual.vtk"
    assert main(["-loadvtk", str(src), "-savevtk", str(tmp_path / "All.vtk")]) == 0
    assert (tmp_path / "All.vtk").read_bytes() == src.read_bytes()
    # split by mk, then loaded together again (two -loadvtk): the same file
    for m in (10, 60):
        assert main(["-loadvtk", str(src), f"-onlymk:{m}", "-savevtk", str(tmp_path / f"mk{m}.vtk")]) == 0
    assert set(_cell_mk(tmp_path / "mk10.vtk")) == {10} and len(_points(tmp_path / "mk60.vtk")) == 50
    assert main(["-loadvtk", str(tmp_path / "mk10.vtk"), "-loadvtk", str(tmp_path / "mk60.vtk"),
                 "-savevtk", str(tmp_path / "Again.vtk")]) == 0
    assert (tmp_path / "Again.vtk").read_bytes() == src.read_bytes()


def test_fixed_shapes_stay_and_first_last(tmp_path):
    d = _case(tmp_path, "cylinder_fall_2d")
    assert main(["-loadvtk", "AutoActual", "-motiondata", str(d / "data"), "-first:1", "-last:3",
                 "-savevtkdata", str(d / "o" / "All.vtk")]) == 0
    assert sorted(p.name for p in (d / "o").iterdir()) == [f"All_{c:04d}.vtk" for c in (1, 2, 3)]
    full = _points(d / "Case__Actual.vtk")
    mk = _cell_mk(d / "o" / "All_0003.vtk")
    assert len(mk) == 81 and set(mk) == {10, 60}
    moved = _points(d / "o" / "All_0003.vtk")
    np.testing.assert_array_equal(moved[:24], full[:24])      # tank (mk 10, the first 24 points)
    assert not np.allclose(moved[24:], full[24:])
    assert main(["-loadvtk", "AutoActual", "-motiondata", str(d / "data"), "-onlytype:fixed",
                 "-savevtkdata", str(d / "f" / "Tank")]) == 0
    np.testing.assert_array_equal(_points(d / "f" / "Tank_0004.vtk"), full[:24])


def _rot_y(th: float) -> np.ndarray:
    c, s = math.cos(th), math.sin(th)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rot_axis(axis, th: float) -> np.ndarray:
    k = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(th) * kx + (1 - math.cos(th)) * kx @ kx


def _synthetic_rotation(d: Path, rot_of_part) -> tuple[np.ndarray, list]:
    """Rewrite the fixture's PartMotionRef/PartFloatInfo: body turned by ``rot_of_part(c)`` about
    its centre, centre shifted by (0.02 c, 0, -0.03 c). Returns c0 and (c1, R) per PART."""
    mref = read_motion_ref(d / "data" / "PartMotionRef.ibi4")
    finfo = read_float_info(d / "data" / "PartFloatInfo.ibi4")
    c0 = finfo.parts[0].center[0].copy()
    ps = mref.head.ps
    moves, mparts, fparts = [], [], []
    for p, f in zip(mref.parts, finfo.parts):
        c = p.cpart
        rot, c1 = rot_of_part(c), c0 + np.array([0.02 * c, 0.0, -0.03 * c])
        moves.append((c1, rot))
        mparts.append(dataclasses.replace(p, posref=c1 + (ps - c0) @ rot.T))
        fparts.append(dataclasses.replace(f, center=c1[None, :]))
    write_motion_ref(d / "data" / "PartMotionRef.ibi4", dataclasses.replace(mref, parts=mparts))
    write_float_info(d / "data" / "PartFloatInfo.ibi4", dataclasses.replace(finfo, parts=fparts))
    return c0, moves


@pytest.mark.parametrize("dim", [2, 3])
def test_rotation_of_a_floating_body(tmp_path, capsys, dim):
    d = _case(tmp_path, "cylinder_fall_2d")
    if dim == 2:
        c0, moves = _synthetic_rotation(d, lambda c: _rot_y(0.25 * c))
    else:   # the same records read as a 3-D run, turned about a tilted axis
        head = read_part_head(d / "data" / "Part_Head.ibi4")
        write_part_head(d / "data" / "Part_Head.ibi4", dataclasses.replace(head, data2d=False))
        c0, moves = _synthetic_rotation(d, lambda c: _rot_axis((0.3, 1.0, -0.5), 0.4 * c))
    assert main(["-loadvtk", "AutoActual", "-motiondata", str(d / "data"), "-onlymk:60",
                 "-savevtkdata", str(d / "out" / "Float")]) == 0
    resid = float(capsys.readouterr().out.split("largest fit residual ")[1].split()[0])
    assert resid < 1e-12
    shape = _points(d / "Case__Actual.vtk")[24:]          # the cylinder's 50 points
    for c, (c1, rot) in enumerate(moves):
        got = _points(d / "out" / f"Float_{c:04d}.vtk")
        np.testing.assert_allclose(got, c1 + (shape - c0) @ rot.T, atol=1e-6)
    if dim == 2:  # PART 4 turned by 1 rad: the rim point at +x of the axis went to -z (right hand about +y)
        i = int(np.argmax(shape[:, 0]))
        got = _points(d / "out" / "Float_0004.vtk")[i] - moves[4][0]
        assert got[0] == pytest.approx(0.05 * math.cos(1.0), abs=1e-6)
        assert got[2] == pytest.approx(-0.05 * math.sin(1.0), abs=1e-6)


def test_fitted_rotation_is_the_real_floatinginfo_pitch():
    """The rotation fitted on the real reference particles is the pitch the real FloatingInfo wrote
    (same sign convention: right hand about +y); its acos form resolves ~6e-7 deg."""
    data = FIXTURES / "solver" / "cylinder_fall_2d" / "data"
    mref, finfo = read_motion_ref(data / "PartMotionRef.ibi4"), read_float_info(data / "PartFloatInfo.ibi4")
    lines = (FIXTURES / "tools" / "cylinder_fall_2d" / "FloatingMotion_mk60.csv").read_text().splitlines()
    col = lines[0].split(";").index("pitch [deg]")
    pitch = [float(line.split(";")[col]) for line in lines[1:]]
    ours = []
    for p, f in zip(mref.parts, finfo.parts):
        r, _ = rigid_motion(mref.head.ps, p.posref, True, finfo.parts[0].center[0], f.center[0])
        ours.append(math.degrees(math.atan2(r[0, 2], r[0, 0])))
    np.testing.assert_allclose(ours, pitch, atol=1e-6)
    assert pitch[4] > 1e-5 and ours[4] > 1e-5      # 9.79e-5 deg at PART 4


def test_rigid_motion_fits():
    rng = np.random.default_rng(1)
    ref0 = rng.normal(size=(3, 3))
    rot = _rot_axis((1.0, -2.0, 0.5), 2.5)
    t = np.array([0.3, -1.0, 2.0])
    r, tt = rigid_motion(ref0, ref0 @ rot.T + t, data2d=False)
    np.testing.assert_allclose(r, rot, atol=1e-12)
    np.testing.assert_allclose(tt, t, atol=1e-12)
    flat = ref0 * [1, 0, 1]
    r, tt = rigid_motion(flat, flat @ _rot_y(-0.7).T + t * [1, 0, 1], data2d=True)
    np.testing.assert_allclose(r, _rot_y(-0.7), atol=1e-12)
    r, tt = rigid_motion(ref0[:1], ref0[:1] + t, data2d=False)   # one reference particle: translation
    np.testing.assert_allclose(r, np.eye(3))
    np.testing.assert_allclose(tt, t)


def test_onlytype_lists():
    def types(text):
        (opt,) = list(OptionReader([f"-onlytype:{text}"]))
        return boundaryvtk._parse_types(opt)

    assert types("floating") == ["floating"]
    assert types("moving,floating") == ["moving", "floating"]
    assert types("-fixed") == ["moving", "floating", "fluid"]
    assert types("+bound,-moving") == ["fixed", "floating"]
    assert types("-all,+fluid") == ["fluid"]
    with pytest.raises(DsphError, match="unknown type 'boats'"):
        types("boats")


def _fails(capsys, argv, *expected):
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.startswith("boundaryvtk: ") and err.count("\n") == 1 and "Traceback" not in err, err
    for e in expected:
        assert e in err, err
    return err


def test_errors(tmp_path, capsys):
    d = _case(tmp_path, "cylinder_fall_2d")
    data = str(d / "data")
    out = ["-savevtkdata", str(d / "o" / "F")]
    _fails(capsys, ["-loadvtk", "AutoActual", "-motiondata", data, "-bogus:1", *out],
           'Parameter "-bogus:1" unrecognised or invalid')
    _fails(capsys, ["-loadvtk", str(d / "Nope.vtk"), "-savevtk", str(d / "x.vtk")], "Nope.vtk",
           "shape file not found")
    (d / "junk.vtk").write_text("not a vtk file\n")
    _fails(capsys, ["-loadvtk", str(d / "junk.vtk"), "-savevtk", str(d / "x.vtk")], "junk.vtk",
           "not a legacy VTK POLYDATA file")
    vtkio.write_legacy(d / "nomk.vtk", vtkio.box_polydata([0, 0, 0], [1, 1, 1]))
    _fails(capsys, ["-loadvtk", str(d / "nomk.vtk"), "-savevtk", str(d / "x.vtk")], "nomk.vtk", "no Mk array")
    _fails(capsys, ["-loadvtk", "AutoActual", "-onlytype:floating", *out], "-savevtkdata needs",
           "-motiondata")
    _fails(capsys, ["-loadvtk", "AutoActual", "-motiondata", data, "-onlymk:99", *out],
           "no loaded shape has mk 99", "10, 60")
    _fails(capsys, ["-loadvtk", "AutoActual", "-motiondata", data], "no output")
    _fails(capsys, ["-loadvtk", "AutoActual", "-motiondata", str(d / "nodata"), *out], "nodata",
           "motion data folder not found")
    (d / "Case__Actual.vtk").rename(d / "Other.vtk.bak")
    _fails(capsys, ["-loadvtk", "AutoActual", "-motiondata", data, *out], "Case__Actual.vtk", "AutoActual")
    (d / "Other.vtk.bak").rename(d / "Case__Actual.vtk")
    (d / "data" / "PartFloatInfo.ibi4").rename(d / "PartFloatInfo.ibi4")
    _fails(capsys, ["-loadvtk", "AutoActual", "-motiondata", data, "-onlytype:floating", *out],
           "PartFloatInfo.ibi4", "centre of the floating body mk 60 not found")
    (d / "data" / "PartMotionRef.ibi4").unlink()
    _fails(capsys, ["-loadvtk", "AutoActual", "-motiondata", data, "-onlytype:floating", *out],
           "PartMotionRef.ibi4", "reference positions of the floating body mk 60 not found")
    assert not (d / "o").exists() or not any((d / "o").iterdir())
    # fixed shapes need no motion file
    assert main(["-loadvtk", "AutoActual", "-motiondata", data, "-onlytype:fixed", *out]) == 0
    assert len(list((d / "o").iterdir())) == 5


def test_moving_body_missing_from_motion_file(tmp_path, capsys):
    d = _case(tmp_path, "cylinder_entry_2d")
    mref = read_motion_ref(d / "data" / "PartMotionRef.ibi4")
    head = dataclasses.replace(mref.head, mkbound=np.array([33], dtype=np.uint16))
    write_motion_ref(d / "data" / "PartMotionRef.ibi4", dataclasses.replace(mref, head=head))
    _fails(capsys, ["-loadvtk", "AutoActual", "-motiondata", str(d / "data"), "-onlymk:20",
                    "-savevtkdata", str(d / "o" / "M")],
           "PartMotionRef.ibi4", "no reference particles of the moving body mk 20", "mk 43")
    assert not (d / "o").exists() or not any((d / "o").iterdir())   # nothing written


def test_command_line(tmp_path):
    d = _case(tmp_path, "cylinder_fall_2d")
    cmd = [sys.executable, "-m", "partvtk.boundaryvtk", "-loadvtk", "AutoActual", "-motiondata",
           str(d / "data"), "-savevtkdata", str(d / "boundary" / "Floating"), "-onlytype:floating"]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO, timeout=120)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (d / "boundary").iterdir()) == [f"Floating_{c:04d}.vtk" for c in range(5)]
    r = subprocess.run(cmd[:3] + ["-loadvtk", "AutoActual", "-savevtkdata", "x", "-what"],
                       capture_output=True, text=True, cwd=REPO, timeout=120)
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and r.stderr.startswith(
        'boundaryvtk: Parameter "-what" unrecognised or invalid: not an option of boundaryvtk, which takes '
        '-loadvtk, -motiondata,')
