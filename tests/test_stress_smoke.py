"""The benchmark scripts' own logic, fast: time limit, NaN detection, convergence order, reference front.

The stress runs themselves are in the slow tests ``test_stress_runs.py``.
"""
from __future__ import annotations

import shutil
import sys
import time

import numpy as np
import pandas as pd
import pytest
from conftest import FIXTURES, REPO

sys.path.insert(0, str(REPO))

from benchmarks.time_vs_error import pipeline, run  # noqa: E402
from dsph.files import read_part, write_part  # noqa: E402

REAL_DATA = FIXTURES / "solver" / "dambreak_2d" / "data"


def test_run_step_kills_a_hang_at_the_limit(tmp_path):
    t0 = time.perf_counter()
    res = pipeline.run_step("sleeper", [sys.executable, "-c", "import time; time.sleep(60)"], tmp_path, 1.0)
    assert res.timed_out and not res.ok
    assert time.perf_counter() - t0 < 15
    assert res.failure.startswith("timeout: killed after 1 s")


def test_run_steps_skips_finished_steps_and_stops_at_a_failure(tmp_path):
    ok = [sys.executable, "-c", "print('fine')"]
    bad = [sys.executable, "-c", "import sys; print('x: broken input'); sys.exit(1)"]
    res = pipeline.run_steps([("a", ok), ("b", bad), ("c", ok)], tmp_path, 30)
    assert res.name == "b" and res.rc == 1 and res.failure == "exit 1: x: broken input"
    assert (tmp_path / "logs" / "a.done").exists() and not (tmp_path / "logs" / "c.log").exists()
    # a second pass does not run "a" again: make it fail if it were run
    res = pipeline.run_steps([("a", bad), ("b", ok), ("c", ok)], tmp_path, 30)
    assert res.ok and (tmp_path / "logs" / "c.done").exists()


def test_nonfinite_outputs_finds_a_nan_in_a_real_part_file_and_a_csv(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    shutil.copy(REAL_DATA / "Part_Head.ibi4", data)
    shutil.copy(REAL_DATA / "Part_0001.bi4", data)
    assert pipeline.nonfinite_outputs(tmp_path) == []
    d = read_part(data / "Part_0001.bi4")
    d.vel[[3, 7], 2] = np.nan
    write_part(data / "Part_0002.bi4", d)
    (tmp_path / "Run.csv").write_text("a;b;text\n1;2;word\n")
    (tmp_path / "csv").mkdir()
    (tmp_path / "csv" / "Force.csv").write_text("time [s];force [N]\n0.1;nan\n0.2;inf\n")
    assert pipeline.nonfinite_outputs(tmp_path) == ["data/Part_0002.bi4: vel (2 values)",
                                                   "csv/Force.csv: 2 NaN/inf values"]


def test_observed_order_of_a_second_order_error():
    dp = np.array([0.04, 0.02, 0.01])
    df = pd.DataFrame({"case": "c", "variant": "v", "dp": dp, "err": 3.0 * dp ** 2})
    p = run.observed_orders(df, "err")
    assert np.isnan(p.iloc[0]) and np.allclose(p.iloc[1:], 2.0, rtol=1e-12)


@pytest.mark.parametrize("name", ["cylinder", "fall"])
def test_reference_front_is_read_from_perf_reference(name):
    front = run.reference_front(run.CASES[name])
    text = run.PERF_REFERENCE.read_text()
    # every dp of the table is found, finer dp costs more and errs less (the front perf-reference describes)
    assert len(front) >= 2 and all(f"| {dp:g} |" in text for dp in front["dp"])
    assert (np.diff(front["tsim_s"]) > 0).all() and (np.diff(front["error"]) < 0).all()
    assert (front["error"] < 2).all() and (front["error"] > 0).all()


def test_still_water_bottom_pressure_is_read_at_the_waters_bottom(tmp_path):
    """On GenCase's hydrostatic state p = rho0 g (hswl - z) (hswl = H): rho0 g H at the wall row z = 0,
    rho0 g (H - dp/2) at the water's bottom dp/2 above it, where a settled tank carries rho0 g H."""
    from benchmarks.stress import run as stress
    from dsph.files import read_case_bi4
    from examples.common import casedata, setvars

    setvars.set_vars(stress.STILL, tmp_path / "StillWater2D_Def.xml", {})
    res = pipeline.run_steps([("gencase", [pipeline.tool("gencase"), str(tmp_path / "StillWater2D_Def"),
                                           str(tmp_path / "Case"), "-dp:0.025"])], tmp_path, 120)
    assert res.ok, res.failure
    c = casedata.read_case_xml(tmp_path / "Case.xml")
    state = read_case_bi4(tmp_path / "Case.bi4")
    r = stress.bottom_pressure_ratios(c, state, state)
    assert abs(r["bottom_pressure_ratio0"]) < 1e-3 and abs(r["bottom_pressure_ratio_z0"]) < 1e-3
    assert r["bottom_pressure_ratio"] == pytest.approx(-0.025 / 2 / c["depth"], abs=1e-3)


def test_time_vs_error_table_and_figure_carry_the_machine_note(tmp_path):
    rows = [{"case": "cylinder", "variant": v, "dp": dp, "np": 1000, "steps": 100, "tsim_s": t,
             "threads": 1, "status": "ok", "mean_dev_cw": e}
            for v, dp, t, e in [("default", 0.02, 1.0, 2.0), ("default", 0.01, 4.0, 1.0),
                                ("cubic", 0.02, 1.1, 1.5)]]
    note = "times from a machine 4.9x slower than quiet"
    df = run.write_table(rows, tmp_path, note)
    run.draw(df, tmp_path, note)
    md = (tmp_path / "results.md").read_text().splitlines()
    assert md[0] == note and any(line.startswith("| default | 0.01 | 1000 |") for line in md)
    assert df.loc[(df["variant"] == "default") & (df["dp"] == 0.01), "order"].item() == pytest.approx(1.0)
    assert (tmp_path / "time_vs_error.png").stat().st_size > 10_000
