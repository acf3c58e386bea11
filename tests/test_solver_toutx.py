"""Extra output of the solver: ``-toutx:<t>`` / TimeOutExtra (bi4-and-tools.md §2.5, §5.1).

Short runs of the real GenCase output ``cylinder_fall_2d`` (one floating cylinder, 20 steps to
t = 0.002 s): ``data/PartFloatInfo2.ibi4`` and ``PartMotionRef2.ibi4`` get heads with MainFile
false and TimeOut = the extra interval, a record at the start and one after the step that reaches
each multiple of it, grouped by PART number as DualSPHysics writes them; the records at the PART
times are PartFloatInfo's.  ``floatinginfo -dirdatax`` gives the finer series.  The XML key
behaves as the option (which overrides it); bad values are refused; cases without floating
bodies run and write no PartFloatInfo2 (a moving body still gets PartMotionRef2, as in
DualSPHysics; a fluid-only case nothing extra).
"""
from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import FIXTURES
from dsph import bi4
from dsph.errors import DsphError
from dsph.files import read_float_info, read_motion_ref
from solver import options
from solver.runner import _time_out_extra, next_extra_time

BIN = Path(sys.executable).parent
TOUTX = 0.0002
ARRAYS = ("center", "fvel", "fomega", "facelin", "faceang", "extforcelin", "extforceang",
          "fluforcelin", "fluforceang", "preacelin", "preaceang")


def _run(tmp_path_factory, case: str, args: list[str], xml_toutx: str | None = None) -> Path:
    run = tmp_path_factory.mktemp(case)
    for ext in ("xml", "bi4"):
        shutil.copy(FIXTURES / "gencase" / case / f"Case.{ext}", run / f"Case.{ext}")
    if xml_toutx is not None:
        xml = run / "Case.xml"
        text = xml.read_text()
        assert text.count("<parameters>") == 1
        xml.write_text(text.replace("<parameters>", "<parameters>\n            <parameter "
                                    f'key="TimeOutExtra" value="{xml_toutx}" units_comment="seconds" />'))
    r = subprocess.run([str(BIN / "dualsphysics"), str(run / "Case"), "-ompthreads:1", *args],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return run


@pytest.fixture(scope="module")
def fall(tmp_path_factory) -> Path:
    """XML TimeOutExtra=0.0005, overridden by -toutx:0.0002."""
    return _run(tmp_path_factory, "cylinder_fall_2d", ["-tmax:0.002", "-tout:0.001", f"-toutx:{TOUTX}"],
                xml_toutx="0.0005")


@pytest.fixture(scope="module")
def fall_xml(tmp_path_factory) -> Path:
    """XML TimeOutExtra=0.0003 alone, bodies paused until 0.0008 s."""
    return _run(tmp_path_factory, "cylinder_fall_2d", ["-tmax:0.0012", "-tout:0.001", "-ftpause:0.0008"],
                xml_toutx="0.0003")


def test_extra_heads(fall):
    main = read_float_info(fall / "data" / "PartFloatInfo.ibi4")
    extra = read_float_info(fall / "data" / "PartFloatInfo2.ibi4")
    assert main.head.main_file is True and extra.head.main_file is False
    assert main.head.time_out == 0.001 and extra.head.time_out == TOUTX     # -toutx beat the XML
    for k in ("format_ver", "mk_bound_first", "ft_count", "fpt_count"):
        assert getattr(extra.head, k) == getattr(main.head, k), k
    for k in ("mkbound", "beginp", "countp", "mass", "massp", "radius"):
        np.testing.assert_array_equal(getattr(extra.head, k), getattr(main.head, k), err_msg=k)
    mref = read_motion_ref(fall / "data" / "PartMotionRef.ibi4")
    mref2 = read_motion_ref(fall / "data" / "PartMotionRef2.ibi4")
    assert mref2.head.main_file is False and mref2.head.time_out == TOUTX
    for k in ("mkbound", "nid", "id", "ps", "dis"):
        np.testing.assert_array_equal(getattr(mref2.head, k), getattr(mref.head, k), err_msg=k)


def test_extra_times_follow_toutx(fall):
    """Start record, then the first step end past each multiple of toutx (the run's dt, ~1e-4 s
    after a first step of 4.2e-4 s, is below toutx): every record in a later toutx interval than
    the one before, and within one step of the interval's start."""
    extra = read_float_info(fall / "data" / "PartFloatInfo2.ibi4")
    t = extra.time
    assert t[0] == 0 and extra.parts[0].step == 0
    steps = [p.step for p in extra.parts]
    assert steps == sorted(set(steps))
    k = np.floor(t / TOUTX + 1e-9)
    assert (np.diff(k) >= 1).all()
    dtmax = 4.2e-4
    assert ((t[1:] - k[1:] * TOUTX) < dtmax).all()
    assert (np.diff(t) < TOUTX + dtmax).all()
    assert len(t) >= 0.002 / TOUTX - 1
    # what the run's own loop gives: each record past the previous record's next extra time
    for a, b in zip(t[:-1], t[1:]):
        assert b >= next_extra_time(a, TOUTX)


def test_extra_records_at_parts_are_the_main_records(fall):
    """Cpart of an extra record = the next PART; its last record is that PART's (same step, same
    centre, velocity and forces)."""
    main = read_float_info(fall / "data" / "PartFloatInfo.ibi4")
    extra = read_float_info(fall / "data" / "PartFloatInfo2.ibi4")
    assert [p.cpart for p in main.parts] == [0, 1, 2]
    by_step = {p.step: p for p in extra.parts}
    for m in main.parts:
        x = by_step[m.step]
        assert x.cpart == m.cpart and x.time == m.time
        for name in ARRAYS:
            np.testing.assert_array_equal(getattr(x, name), getattr(m, name), err_msg=name)
        group = [p for p in extra.parts if p.cpart == m.cpart]
        assert group[-1].step == m.step
        prev = [q.time for q in main.parts if q.cpart == m.cpart - 1]
        assert all(p.time > prev[0] for p in group) if prev else len(group) == 1


def test_extra_items_grouped_by_part(fall):
    """One appended item per PART number: plain with one record, else the buffered variant
    (Cpart, Count; arrays TimeStep, Step, then the record arrays) that DualSPHysics writes and
    whose loader wants Cpart to grow by one."""
    for name in ("PartFloatInfo2", "PartMotionRef2"):
        items = bi4.read_list(fall / "data" / f"{name}.ibi4")[1:]
        assert [it.get("Cpart") for it in items] == [0, 1, 2], name
        assert all(it.hide for it in items)
        assert "Count" not in items[0].values
        for it in items[1:]:
            assert list(it.values) == ["Cpart", "Count"]
            assert list(it.arrays)[:2] == ["TimeStep", "Step"]
            assert len(it.array("TimeStep")) == it.get("Count") > 1


def test_motion_ref_extra_matches_float_extra(fall):
    fi = read_float_info(fall / "data" / "PartFloatInfo2.ibi4")
    mr = read_motion_ref(fall / "data" / "PartMotionRef2.ibi4")
    assert [(p.cpart, p.step, p.time) for p in mr.parts] == [(p.cpart, p.step, p.time) for p in fi.parts]
    for m, f in zip(mr.parts, fi.parts):   # free fall, no rotation yet: the points follow the centre
        shift = f.center[0] - fi.parts[0].center[0]
        np.testing.assert_allclose(m.posref - mr.head.ps, np.broadcast_to(shift, (3, 3)), atol=1e-6)


def test_floatinginfo_dirdatax_gives_the_finer_series(fall, tmp_path):
    for opt, base in (("-dirdata", "main"), ("-dirdatax", "extra")):
        r = subprocess.run([str(BIN / "floatinginfo"), opt, str(fall / "data"), "-savedata",
                            str(tmp_path / base)], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
    main = pd.read_csv(tmp_path / "main_mk60.csv", sep=";")
    extra = pd.read_csv(tmp_path / "extra_mk60.csv", sep=";")
    fi = read_float_info(fall / "data" / "PartFloatInfo2.ibi4")
    assert len(main) == 3 and len(extra) == len(fi.parts) > 3
    np.testing.assert_allclose(extra["time [s]"], fi.time, rtol=1e-11)
    np.testing.assert_array_equal(extra["part"], [p.cpart for p in fi.parts])
    np.testing.assert_allclose(extra["center.z [m]"], fi.series("center")[:, 0, 2], rtol=1e-11)
    rows = extra.set_index("time [s]").loc[main["time [s]"]].reset_index()
    pd.testing.assert_frame_equal(rows, main[rows.columns], check_exact=False, rtol=1e-12)
    assert (extra["heave [m]"].diff().iloc[2:] < 0).all()


def test_xml_time_out_extra_and_ftpause(fall_xml):
    """TimeOutExtra from <parameters> alone works as the option; during FtPause the records still
    carry their own time and step (the forces are summed for them: the cylinder, in the air,
    gets gravity alone; the body stays put)."""
    extra = read_float_info(fall_xml / "data" / "PartFloatInfo2.ibi4")
    assert extra.head.time_out == 0.0003
    t = extra.time
    assert t[0] == 0 and (np.diff(np.floor(t / 0.0003 + 1e-9)) >= 1).all() and len(t) >= 4
    paused = [p for p in extra.parts if 0 < p.time <= 0.0008]
    assert paused
    for p in paused:
        np.testing.assert_array_equal(p.center, extra.parts[0].center)
        assert p.preacelin[0, 2] == pytest.approx(-9.81, rel=1e-6)
    assert extra.parts[-1].center[0, 2] < extra.parts[0].center[0, 2]
    run_out = (fall_xml / "Run.out").read_text()
    assert "TimePartExtra=0.0003" in run_out and "PartFloatInfo2.ibi4" in run_out


def test_no_floating_bodies_write_nothing_extra(tmp_path_factory):
    run = _run(tmp_path_factory, "dambreak_2d", ["-nsteps:2", "-toutx:0.00001"])
    names = {p.name for p in (run / "data").iterdir()}
    assert "Part_0001.bi4" in names
    assert not names & {"PartFloatInfo.ibi4", "PartFloatInfo2.ibi4", "PartMotionRef2.ibi4"}
    assert "the extra output writes nothing" in (run / "Run.out").read_text()


def test_moving_body_only_gets_the_motion_reference_file(tmp_path_factory):
    """As DualSPHysics: PartMotionRef2.ibi4 serves moving bodies too; no PartFloatInfo2."""
    run = _run(tmp_path_factory, "cylinder_entry_2d", ["-nsteps:3", "-toutx:0"])
    names = {p.name for p in (run / "data").iterdir()}
    assert "PartMotionRef2.ibi4" in names and "PartFloatInfo2.ibi4" not in names
    mr = read_motion_ref(run / "data" / "PartMotionRef2.ibi4")
    assert mr.head.main_file is False and mr.head.time_out == 0
    assert [(p.cpart, p.step) for p in mr.parts] == [(0, 0), (1, 1), (1, 2), (1, 3)]   # 0: every step
    last = read_motion_ref(run / "data" / "PartMotionRef.ibi4").parts[-1]
    np.testing.assert_array_equal(mr.parts[-1].posref, last.posref)


@pytest.mark.parametrize("value", ["abc", "-2", "-0.5", "nan", "inf", ""])
def test_bad_toutx_values_are_refused(value):
    with pytest.raises(DsphError, match="toutx"):
        options.parse(["Case", f"-toutx:{value}"])


@pytest.mark.parametrize("value, want", [("-1", -1.0), ("0", 0.0), ("0.01", 0.01)])
def test_good_toutx_values(value, want):
    assert options.parse(["Case", f"-toutx:{value}"]).overrides == {"TimeOutExtra": want}


def test_bad_xml_time_out_extra_names_the_key():
    with pytest.raises(DsphError, match='parameter key="TimeOutExtra"') as e:
        _time_out_extra({"TimeOutExtra": -3.0}, options.RunOptions(), "Case.xml")
    assert "Case.xml" in str(e.value)
    ok = options.parse(["Case", "-toutx:0.5"])
    assert _time_out_extra({"TimeOutExtra": 0.5}, ok, "Case.xml") == 0.5


def test_next_extra_time():
    assert next_extra_time(0.0, 0.1) == 0.1
    assert next_extra_time(0.1, 0.1) == pytest.approx(0.2)
    assert next_extra_time(0.25, 0.1) == pytest.approx(0.3)
    assert next_extra_time(0.0123, 0.0) == 0.0123      # 0: every step
    for t in np.linspace(0.0, 1.0, 101):      # as JSph::TimeOutExtraUpdate: the first multiple > t
        tn = next_extra_time(float(t), 0.1)
        assert t < tn <= t + 0.1 + 1e-12
        assert math.isclose(tn / 0.1, round(tn / 0.1))


def test_help_text_describes_toutx():
    text = options.help_text()
    assert "-toutx:<t>" in text and "PartFloatInfo2.ibi4" in text and "writes nothing extra" in text
