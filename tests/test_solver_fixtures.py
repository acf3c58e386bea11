"""The solver against real DualSPHysics 5.4 runs on the same Case.xml + Case.bi4 (fixtures).

Measured agreement (pydsph vs DualSPHysics 5.4.355 CPU, 1 thread), particles matched by Idp:
dambreak_2d (Verlet, DDT2): same steps (784, 1571, 2363, 3158), same particle counts and the same
excluded ids at every part, max |dpos| 9.2e-7 m at part 1 and 4.5e-5 m at part 4 (dp = 0.02);
cylinder_entry_2d (Symplectic, moving cylinder): max |dpos| 7e-8 m at part 1, 3e-6 m at part 2,
then the splash diverges (1.5 cm at part 3); cylinder_fall_2d (floating): 1.9e-7 m at part 1.
The default tests check part 1 with tolerance 1e-5 m (dp/2000); the slow ones every part.
Densities are compared with a tolerance tied to the position one (0.05 kg/m^3 per 1e-5 m: a
displacement error of that size changes the continuity sums by about that much); at part 4 of the
dam break (position tolerance 2e-4 m) 10 of 5 235 densities differ by 0.05-0.20 kg/m^3.
Since the pair sums are vectorised (reassociated float32 sums, as DualSPHysics's fast-math build
may also do) the agreement is unchanged: dam break 9.8e-7 m at part 1, 1.7e-4 m at part 4.
"""
import numpy as np
import pandas as pd
import pytest

from conftest import FIXTURES
from dsph.files import read_part, read_part_out
from solver.cli import main


def run_case(tmp_path, name, *opts):
    case_dir = tmp_path / name
    case_dir.mkdir()
    for ext in ("xml", "bi4"):
        (case_dir / f"Case.{ext}").write_bytes((FIXTURES / "gencase" / name / f"Case.{ext}").read_bytes())
    assert main([str(case_dir / "Case"), str(case_dir), *opts]) == 0
    return case_dir


def cell_order(part):
    """The particles of a Part file as (cell, id) in file order, the cells of side 2h from the map
    minimum; within a cell the ids are sorted, so this is the order of the cells and their contents."""
    h = part.head
    c = np.floor((part.pos - np.array(h.map_pos_min)) / (2 * h.h)).astype(np.int64)
    key = c[:, 0] + 100000 * c[:, 2]
    change = np.r_[True, key[1:] != key[:-1]]
    run = np.cumsum(change)
    order = np.lexsort((part.idp, run))
    return np.stack([key[order], part.idp[order].astype(np.int64)])


def compare_part(ours, ref, pos_tol):
    assert ours.np == ref.np
    assert ours.step == ref.step
    assert ours.time == pytest.approx(ref.time, rel=1e-6)
    o, r = np.argsort(ours.idp), np.argsort(ref.idp)
    np.testing.assert_array_equal(ours.idp[o], ref.idp[r])
    err = np.abs(ours.pos[o] - ref.pos[r]).max()
    assert err < pos_tol, f"max position difference {err:.3g} m"
    np.testing.assert_allclose(ours.rhop[o], ref.rhop[r], atol=0.05 * pos_tol / 1e-5)


def test_dambreak_first_part_matches_dualsphysics(tmp_path):
    out = run_case(tmp_path, "dambreak_2d", "-tmax:0.05")
    ref_dir = FIXTURES / "solver" / "dambreak_2d"
    ref = read_part(ref_dir / "data" / "Part_0001.bi4")
    ours = read_part(out / "data" / "Part_0001.bi4")
    compare_part(ours, ref, 1e-5)
    # Same cell order as DualSPHysics (stable counting sort with the boundary "ignore" box); within
    # a cell pydsph orders by x (solver.neighbours.sort_cells_by_x), DualSPHysics keeps id order.
    p0, r0 = read_part(out / "data" / "Part_0000.bi4"), read_part(ref_dir / "data" / "Part_0000.bi4")
    assert np.array_equal(cell_order(p0), cell_order(r0))
    # The 27 particles excluded (all by position) are the real run's.
    ref_out = read_part_out(ref_dir / "data" / "PartOut_000.obi4").parts[0]
    our_out = read_part_out(out / "data" / "PartOut_000.obi4").parts[0]
    np.testing.assert_array_equal(np.sort(our_out.idp), np.sort(ref_out.idp))
    np.testing.assert_array_equal(our_out.motive, 1)
    parts = pd.read_csv(out / "RunPARTs.csv", sep=";", thousands=",", nrows=2)
    refparts = pd.read_csv(ref_dir / "RunPARTs.csv", sep=";", thousands=",", nrows=2)
    for col in ("Steps", "NpSim", "NpOut", "NctSim", "NpOutPos"):
        assert list(parts[col]) == list(refparts[col]), col
    np.testing.assert_allclose(parts["DtMin [s]"], refparts["DtMin [s]"], rtol=1e-6)
    # In-run SWL gauges: same rows as DualSPHysics (times %f, values %g) inside the run's window.
    for name in ("GaugesSWL_Swl_x02.csv", "GaugesSWL_Swl_z003.csv"):
        ours_rows = (out / name).read_text().splitlines()
        ref_rows = (ref_dir / name).read_text().splitlines()
        assert len(ours_rows) > 1
        assert ours_rows == ref_rows[:len(ours_rows)], name


def test_cylinder_entry_first_part_matches_dualsphysics(tmp_path):
    out = run_case(tmp_path, "cylinder_entry_2d", "-tmax:0.01")
    ref = read_part(FIXTURES / "solver" / "cylinder_entry_2d" / "data" / "Part_0001.bi4")
    compare_part(read_part(out / "data" / "Part_0001.bi4"), ref, 1e-5)
    assert (out / "data" / "PartMotionRef.ibi4").is_file()


@pytest.mark.slow
@pytest.mark.parametrize("name, nparts, tol", [("dambreak_2d", 4, 2e-4), ("cylinder_entry_2d", 2, 2e-5),
                                                ("cylinder_fall_2d", 4, 1e-3)])
def test_all_parts_match_dualsphysics(tmp_path, name, nparts, tol):
    out = run_case(tmp_path, name)
    for k in range(1, nparts + 1):
        ref = read_part(FIXTURES / "solver" / name / "data" / f"Part_{k:04d}.bi4")
        compare_part(read_part(out / "data" / f"Part_{k:04d}.bi4"), ref, tol)
