"""Stability stress runs of benchmarks/stress/run.py (slow: minutes each on 2 cores).

Still water must stay still for 10 s (no particle excluded, largest spurious speed below 2 % of
sqrt(gH), bottom pressure within 2 % of the hydrostatic rho0 g H). Every other hard run must reach
its TimeMax, or stop with the one-line ``dualsphysics: ...`` diagnostic (no traceback, no hang), and
never write a NaN.
"""
from __future__ import annotations

import re
import sys

import pytest
from conftest import REPO
from lxml import etree

sys.path.insert(0, str(REPO))

from benchmarks.stress import run as stress  # noqa: E402

RUNS = {r.name: r for r in stress.RUNS}
HARD = [r.name for r in stress.RUNS if r.def_file != stress.STILL and not r.fine]


def _time_max(case_xml) -> float:
    tree = etree.parse(str(case_xml), etree.XMLParser(resolve_entities=False, no_network=True))
    return float(tree.find(".//parameters/parameter[@key='TimeMax']").get("value"))


@pytest.mark.slow
# the pressure is read at the water's bottom, dp/2 above the wall row: at the wall row (z = 0) the
# depth is H + dp/2, 3.1 % of H at H/dp 16 (``bottom_pressure_ratio_z0``, reported, not asserted)
@pytest.mark.parametrize("name", ["still_water", "still_water_verlet", "still_water_deep",
                                  "still_water_deep_verlet"])
def test_still_water_stays_still_for_10_s(name, tmp_path):
    row = stress.run_one(RUNS[name], tmp_path, threads=2, redo=True)
    assert row["status"] == "ok"
    assert row["nonfinite_outputs"] == ""
    assert row["physical_time_s"] >= 10.0
    assert row["parts_out"] == 0
    # the pressure measure itself, on GenCase's exact hydrostatic initial state (gencase-xml.md 2.2)
    assert abs(row["bottom_pressure_ratio0"]) < 1e-3
    assert row["speed_ratio"] < stress.STILL_SPEED_TOL
    # the static balance: the tank carries the weight of the fluid particles
    assert abs(row["wall_load_ratio"]) < stress.STILL_PRESSURE_TOL
    assert abs(row["bottom_pressure_ratio"]) < stress.STILL_PRESSURE_TOL


@pytest.mark.slow
@pytest.mark.parametrize("name", HARD)
def test_hard_run_finishes_or_stops_with_a_diagnostic(name, tmp_path):
    row = stress.run_one(RUNS[name], tmp_path, threads=2, redo=True)
    assert "timeout" not in row["status"], row["status"]
    assert row["nonfinite_outputs"] == ""
    if row["status"] == "ok":
        assert row["physical_time_s"] >= _time_max(tmp_path / name / "Case.xml") * (1 - 1e-9)
    else:
        log = (tmp_path / name / "logs" / "dualsphysics.log").read_text()
        assert "Traceback" not in log
        assert re.match(r"dualsphysics exit 1: dualsphysics: \S", row["status"]), row["status"]
