"""measuretool on real DualSPHysics 5.4 output gives what the real MeasureTool gave.

The command lines are those of fixtures/README.md. Definition VTKs must be byte-identical; CSV
headers identical; values equal to float32 rounding: the real tool sums in float32 in its own
particle order, so values from heavy cancellation (a velocity of 1e-7 m/s from terms of 1e-2)
differ in their last digits. Tolerance: 2e-5 relative plus 2e-6 x the largest magnitude of that
variable in the same part.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import FIXTURES
from measuretool.cli import main

SOLVER = FIXTURES / "solver"
TOOLS = FIXTURES / "tools"
CASES = ["cylinder_entry_2d", "cylinder_fall_2d", "dambreak_2d"]


def _table(path):
    lines = path.read_text().replace("\r\n", "\n").splitlines()
    nhead = next(i for i, ln in enumerate(lines) if ln.startswith("Part;"))
    data = np.array([[float(x) for x in ln.split(";")] for ln in lines[nhead + 1:]])
    return lines[:nhead + 1], data


def _compare_csv(ours, real):
    head_o, data_o = _table(ours)
    head_r, data_r = _table(real)
    assert head_o == head_r
    assert data_o.shape == data_r.shape
    np.testing.assert_array_equal(data_o[:, 0], data_r[:, 0])
    np.testing.assert_allclose(data_o[:, 1], data_r[:, 1], rtol=1e-5)
    vals_o, vals_r = data_o[:, 2:], data_r[:, 2:]
    scale = np.abs(vals_r).max(axis=1, keepdims=True)
    assert np.all(np.abs(vals_o - vals_r) <= 2e-5 * np.abs(vals_r) + 2e-6 * scale + 1e-12), \
        f"{ours.name}: max diff {np.abs(vals_o - vals_r).max()}"


@pytest.mark.parametrize("case", CASES)
def test_measure_vel_press(tmp_path, case):
    argv = ["-dirdata", str(SOLVER / case / "data"), "-points", str(TOOLS / case / "pts.txt"),
            "-onlytype:-all,+fluid", "-vars:-all,+vel,+press", "-savecsv", str(tmp_path / "Measure")]
    assert main(argv) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == \
        ["Measure_PointsDef.vtk", "Measure_Press.csv", "Measure_Vel.csv"]
    assert (tmp_path / "Measure_PointsDef.vtk").read_bytes() == \
        (TOOLS / case / "Measure_PointsDef.vtk").read_bytes()
    for name in ("Measure_Press.csv", "Measure_Vel.csv"):
        _compare_csv(tmp_path / name, TOOLS / case / name)


@pytest.mark.parametrize("case", CASES)
def test_elevation(tmp_path, case):
    argv = ["-dirdata", str(SOLVER / case / "data"), "-points", str(TOOLS / case / "elev.txt"),
            "-onlytype:-all,+fluid", "-elevation", "-savecsv", str(tmp_path / "Elevation")]
    assert main(argv) == 0
    names = ["Elevation_Elevation.csv", "Elevation_EtaLinesDef.vtk", "Elevation_PointsDef.vtk"]
    assert sorted(p.name for p in tmp_path.iterdir()) == names
    for name in names[1:]:
        assert (tmp_path / name).read_bytes() == (TOOLS / case / name).read_bytes(), name
    ours = (tmp_path / names[0]).read_text()
    real = (TOOLS / case / names[0]).read_text().replace("\r\n", "\n")
    assert ours == real


def test_results_do_not_depend_on_thread_count(tmp_path, thread_counts):
    case = "dambreak_2d"
    for n in (1, 2):
        assert main(["-dirdata", str(SOLVER / case / "data"), "-points", str(TOOLS / case / "elev.txt"),
                     "-vars:+kcorr", f"-threads:{n}", "-savecsv", str(tmp_path / f"M{n}")]) == 0
    assert {1, 2} <= set(thread_counts)
    for var in ("Vel", "Rhop", "Press", "Kcorr"):
        assert (tmp_path / f"M1_{var}.csv").read_bytes() == (tmp_path / f"M2_{var}.csv").read_bytes()
