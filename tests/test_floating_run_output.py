"""What our ``dualsphysics`` writes about floating and moving bodies, against the real runs.

Short runs (a few steps) of the real GenCase outputs ``cylinder_fall_2d`` (floating cylinder mk 60,
no motion) and ``cylinder_entry_2d`` (moving cylinder mk 20): PartMotionRef.ibi4 must have the
real file's head (reference ids, positions, distances x 1.1, body counts) and one record per PART;
floatinginfo's default motion columns must work on it; Run.out must count bodies and report each
body's data as used.
"""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import FIXTURES
from dsph.casexml import read_casexml
from dsph.files import read_float_info, read_motion_ref

BIN = Path(sys.executable).parent


def _run(tmp_path_factory, case: str) -> Path:
    run = tmp_path_factory.mktemp(case)
    for ext in ("xml", "bi4"):
        shutil.copy(FIXTURES / "gencase" / case / f"Case.{ext}", run / f"Case.{ext}")
    r = subprocess.run([str(BIN / "dualsphysics"), str(run / "Case"), "-tmax:0.002", "-tout:0.001",
                        "-ompthreads:1"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return run


@pytest.fixture(scope="module")
def fall(tmp_path_factory) -> Path:
    return _run(tmp_path_factory, "cylinder_fall_2d")


@pytest.fixture(scope="module")
def entry(tmp_path_factory) -> Path:
    return _run(tmp_path_factory, "cylinder_entry_2d")


@pytest.mark.parametrize("name", ["fall", "entry"])
def test_motion_ref_head_as_the_real_solver(name, request):
    run = request.getfixturevalue(name)
    case = {"fall": "cylinder_fall_2d", "entry": "cylinder_entry_2d"}[name]
    real = read_motion_ref(FIXTURES / "solver" / case / "data" / "PartMotionRef.ibi4")
    ours = read_motion_ref(run / "data" / "PartMotionRef.ibi4")
    for k in ("format_ver", "main_file", "mk_bound_first", "mk_moving_count", "mk_float_count", "mk_count"):
        assert getattr(ours.head, k) == getattr(real.head, k), k
    for k in ("mkbound", "nid", "id", "ps", "dis"):
        np.testing.assert_array_equal(getattr(ours.head, k), getattr(real.head, k), err_msg=k)
        assert getattr(ours.head, k).dtype == getattr(real.head, k).dtype, k
    assert [p.cpart for p in ours.parts] == [0, 1, 2]
    np.testing.assert_array_equal(ours.parts[0].posref, real.parts[0].posref)


def test_motion_ref_follows_the_floating_body(fall):
    """One record per PART, at the PartFloatInfo steps; the reference particles move with the
    centre (free fall, no rotation yet: float32 particle positions, 1e-6 m)."""
    mr = read_motion_ref(fall / "data" / "PartMotionRef.ibi4")
    fi = read_float_info(fall / "data" / "PartFloatInfo.ibi4")
    assert [p.step for p in mr.parts] == [p.step for p in fi.parts]
    for m, f in zip(mr.parts, fi.parts):
        shift = f.center[0] - fi.parts[0].center[0]
        np.testing.assert_allclose(m.posref - mr.head.ps, np.broadcast_to(shift, (3, 3)), atol=1e-6)
    assert mr.parts[-1].posref[0, 2] < mr.head.ps[0, 2] - 1e-5


def test_floatinginfo_default_motion_columns(fall, tmp_path):
    """Plain ``floatinginfo -dirdata data -savedata X``: the real tool's columns; heave is the
    centre's drop, pitch 0."""
    r = subprocess.run([str(BIN / "floatinginfo"), "-dirdata", str(fall / "data"), "-savedata",
                        str(tmp_path / "F")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    real = pd.read_csv(FIXTURES / "tools" / "cylinder_fall_2d" / "FloatingMotion_mk60.csv", sep=";")
    ours = pd.read_csv(tmp_path / "F_mk60.csv", sep=";")
    assert list(ours.columns) == list(real.columns) and len(ours) == 3
    np.testing.assert_allclose(ours["heave [m]"], ours["center.z [m]"] - 0.45, atol=1e-9)
    assert ours["heave [m]"].iloc[-1] < -1e-5
    assert (ours["pitch [deg]"].abs() < 1e-4).all()


def test_run_out_counts_bodies_and_reports_each(fall, entry):
    """FloatingCount is the number of bodies (the real Run.out: 1); the body report gives the
    massbody, masspart, centre and inertia of Case.xml; no report without floating bodies."""
    text = (fall / "Run.out").read_text()
    assert re.findall(r"^FloatingCount=.*$", text, re.M) == ["FloatingCount=1"]
    assert re.findall(r"^FloatingCount=.*$", (entry / "Run.out").read_text(), re.M) == ["FloatingCount=0"]
    assert "Floating bodies" not in (entry / "Run.out").read_text()
    (b,) = read_casexml(fall / "Case.xml").blocks_of("floating")
    fd = b.floating
    lines = text.splitlines()
    i = lines.index("  Body mk=60 (mkbound=50): 97 particles  id:(675-771)")
    assert lines[i - 1].startswith("Floating bodies")
    assert lines[i + 1] == f"    Massbody....: {fd.massbody:g} kg/m  (= 97 x dp^2 x 500 kg/m^3)"
    assert lines[i + 2].startswith(f"    Masspart....: {fd.masspart:g} kg/m")
    assert lines[i + 3] == "    Center......: (0.5,0,0.45) m"
    got = [float(v) for v in re.findall(r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?", lines[i + 4].split(":", 1)[1])[:-1]]
    np.testing.assert_allclose(got, np.ravel(fd.inertia), rtol=1e-5, atol=1e-12)
