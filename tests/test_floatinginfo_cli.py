"""floatinginfo against the real FloatingInfo v5.4 outputs of cylinder_fall_2d (tools/logs/06, 07).

The command lines are those of the logs; the files must be identical to the real ones except for
the line ends (the Windows tool wrote CRLF, we write LF).
"""
import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from dsph.files import read_part
from floatinginfo.cli import main

CASE = "cylinder_fall_2d"


@pytest.fixture()
def data(fixtures_dir):
    return fixtures_dir / "solver" / CASE / "data"


def real_text(fixtures_dir, name):
    return (fixtures_dir / "tools" / CASE / name).read_bytes().decode("ascii").replace("\r\n", "\n")


@pytest.mark.parametrize("args, name", [
    (["-savedata", "{out}/FloatingMotion"], "FloatingMotion_mk60.csv"),
    (["-onlymk:60", "-savemotion:0", "-savedata", "{out}/FloatingNoMotion"], "FloatingNoMotion_mk60.csv"),
])
def test_output_identical_to_real_floatinginfo(fixtures_dir, data, tmp_path, args, name):
    argv = ["-dirdata", str(data)] + [a.format(out=tmp_path) for a in args]
    assert main(argv) == 0
    ours = (tmp_path / name).read_text()
    real = real_text(fixtures_dir, name)
    assert ours.splitlines()[0] == real.splitlines()[0]          # header, every name and unit
    assert ours == real                                          # every number, same format
    # and the values parse back equal (e.g. for readers that do not compare text)
    a = pd.read_csv(tmp_path / name, sep=";")
    b = pd.read_csv(fixtures_dir / "tools" / CASE / name, sep=";")
    assert list(a.columns) == list(b.columns)
    np.testing.assert_array_equal(a.to_numpy(), b.to_numpy())


def test_python_dash_m_and_csvsep_and_range(data, tmp_path):
    out = tmp_path / "sub" / "F"
    r = subprocess.run([sys.executable, "-m", "floatinginfo", "-dirdata", str(data), "-first:1", "-last:3",
                        "-csvsep:1", "-savedata", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(tmp_path / "sub" / "F_mk60.csv", sep=",")
    assert list(df["part"]) == [1, 2, 3]
    assert df["pitch [deg]"].iloc[2] == pytest.approx(-3.8181918e-06, rel=1e-7)   # real value, PART 3


def test_penetration_and_nondim(fixtures_dir, data, tmp_path):
    D = 0.1
    xml = fixtures_dir / "gencase" / CASE / "Case.xml"
    assert main(["-dirdata", str(data), "-filexml", str(xml), f"-nondim:{D}",
                 "-savedata", str(tmp_path / "P")]) == 0
    df = pd.read_csv(tmp_path / "P_mk60.csv", sep=";")
    # our columns come after the real ones, which stay unchanged
    real = pd.read_csv(fixtures_dir / "tools" / CASE / "FloatingMotion_mk60.csv", sep=";")
    assert list(df.columns[:len(real.columns)]) == list(real.columns)
    assert list(df.columns[len(real.columns):]) == ["penetration [m]", "t*sqrt(g/D) [-]", "depth/D [-]"]
    # still water from the fluid particles of PART 0 (hswl automatic) and the body's lowest particle
    p0 = read_part(data / "Part_0000.bi4")
    zsurf = p0.pos[p0.idp >= 772, 2].max()
    low = []
    for k in range(5):
        p = read_part(data / f"Part_{k:04d}.bi4")
        low.append(p.pos[(p.idp >= 675) & (p.idp < 772), 2].min())
    np.testing.assert_allclose(df["penetration [m]"], zsurf - np.array(low), rtol=1e-6)
    # README: the cylinder bottom starts 0.1 m above the water
    assert df["penetration [m]"].iloc[0] == pytest.approx(-0.1, abs=1e-6)
    assert (df["penetration [m]"].iloc[:4] < 0).all() and df["penetration [m]"].iloc[4] > 0
    np.testing.assert_allclose(df["depth/D [-]"], df["penetration [m]"] / D, rtol=1e-6)
    # t* is zero at the contact time, which lies between PART 3 and PART 4
    tstar = df["t*sqrt(g/D) [-]"].to_numpy()
    t = df["time [s]"].to_numpy()
    np.testing.assert_allclose(np.diff(tstar), np.diff(t) * math.sqrt(9.81 / D), rtol=1e-6)
    assert tstar[3] < 0 < tstar[4]
    t0 = t[3] - tstar[3] / math.sqrt(9.81 / D)
    d = df["penetration [m]"].to_numpy()
    assert t0 == pytest.approx(t[3] + (t[4] - t[3]) * -d[3] / (d[4] - d[3]), rel=1e-6)


def test_penetration_with_given_surface(data, tmp_path):
    assert main(["-dirdata", str(data), "-penetration:0.35", "-savemotion:0", "-savedata",
                 str(tmp_path / "P")]) == 0
    df = pd.read_csv(tmp_path / "P_mk60.csv", sep=";")
    assert df["penetration [m]"].iloc[0] == pytest.approx(0.35 - 0.40, abs=1e-6)


@pytest.mark.parametrize("make_args, where, what", [
    (lambda f, d, o: ["-dirdata", str(d / "missing"), "-savedata", o], "-dirdata", "data folder not found"),
    (lambda f, d, o: ["-dirdata", str(f / "solver" / "cylinder_entry_2d" / "data"), "-savedata", o],
     "PartFloatInfo.ibi4", "PartFloatInfo file not found"),
    (lambda f, d, o: ["-dirdata", str(d), "-onlymk:20", "-savedata", o], "-onlymk", "not a floating body"),
    (lambda f, d, o: ["-dirdata", str(d), "-filexml", str(f / "gencase" / "cylinder_entry_2d" / "Case.xml"),
                      "-savedata", o], "PartFloatInfo.ibi4", "does not belong to this case"),
    (lambda f, d, o: ["-dirdata", str(d), "-onlymk:6x", "-savedata", o], "-onlymk:6x", "unrecognised"),
    (lambda f, d, o: ["-dirdata", str(d), "-nondim:0", "-savedata", o], "-nondim:0", "must be > 0"),
])
def test_bad_input_one_line_no_csv(fixtures_dir, data, tmp_path, capsys, make_args, where, what):
    out = str(tmp_path / "F")
    assert main(make_args(fixtures_dir, data, out)) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("floatinginfo: ") and "Traceback" not in err
    assert where in err and what in err, err
    assert list(tmp_path.iterdir()) == []


@pytest.fixture()
def run_copy(fixtures_dir, tmp_path):
    """A run folder like DualSPHysics leaves it: out/Case.xml next to out/data."""
    import shutil

    out = tmp_path / "out"
    shutil.copytree(fixtures_dir / "solver" / CASE / "data", out / "data")
    shutil.copy(fixtures_dir / "gencase" / CASE / "Case.xml", out / "Case.xml")
    return out


def test_case_xml_found_beside_data_and_checked(run_copy, capsys):
    xml = run_copy / "Case.xml"
    xml.write_text(xml.read_text().replace('<massbody value="4.85"', '<massbody value="5.85"'))
    assert main(["-dirdata", str(run_copy / "data"), "-savedata", str(run_copy / "F")]) == 1
    err = capsys.readouterr().err
    assert "does not belong to this case" in err and str(xml) in err
    assert not (run_copy / "F_mk60.csv").exists()


@pytest.mark.parametrize("missing, args, what", [
    ("PartMotionRef.ibi4", [], "PartMotionRef file not found"),
    ("Part_Head.ibi4", [], "Part_Head.ibi4 not found"),
    ("Part_0003.bi4", ["-savemotion:0", "-penetration"], "PART file needed by -penetration is missing"),
])
def test_missing_companion_files(run_copy, capsys, missing, args, what):
    (run_copy / "data" / missing).unlink()
    assert main(["-dirdata", str(run_copy / "data"), *args, "-savedata", str(run_copy / "F")]) == 1
    err = capsys.readouterr().err
    assert what in err and missing in err and err.count("\n") == 1
    assert not (run_copy / "F_mk60.csv").exists()


def test_no_motion_needs_only_partfloatinfo(run_copy, fixtures_dir):
    for name in ("PartMotionRef.ibi4", "Part_Head.ibi4"):
        (run_copy / "data" / name).unlink()
    assert main(["-dirdata", str(run_copy / "data"), "-savemotion:0", "-savedata", str(run_copy / "F")]) == 0
    assert (run_copy / "F_mk60.csv").read_text() == real_text(fixtures_dir, "FloatingNoMotion_mk60.csv")


@pytest.mark.parametrize("center, refused", [('x="0.7" y="0" z="0.45"', True),
                                             ('x="0.5" y="0" z="0.45002"', True),
                                             ('x="0.500005" y="0" z="0.45"', False)])
def test_case_xml_with_the_body_elsewhere(run_copy, capsys, center, refused):
    """Same body layout and mass but another initial centre: another case (tolerance dp/1000)."""
    xml = run_copy / "Case.xml"
    old = '<center x="0.5" y="0" z="0.45" '
    assert xml.read_text().count(old) == 1
    xml.write_text(xml.read_text().replace(old, f"<center {center} "))
    rc = main(["-dirdata", str(run_copy / "data"), "-savemotion:0", "-savedata", str(run_copy / "F")])
    err = capsys.readouterr().err
    if refused:
        assert rc == 1 and err.count("\n") == 1 and "does not belong to this case" in err, err
        assert "centre" in err and "PartFloatInfo.ibi4" in err and str(xml) in err
        assert not (run_copy / "F_mk60.csv").exists()
    else:
        assert rc == 0, err
