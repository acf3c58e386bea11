"""Forced motion against the real DualSPHysics run cylinder_entry_2d (mvrect, vz = -5 m/s, 0.04 s).

The moving cylinder's particles in each real ``data/Part_NNNN.bi4`` (float32 positions) must equal
the GenCase positions (``Case.bi4``, double) moved by our motion up to that PART's time.
"""
import numpy as np
import pytest

from dsph.bi4 import read_bi4
from dsph.casexml import read_casexml
from dsph.files import read_case_bi4, read_motion_ref
from solver.motion import MotionSystem, move_particles, reference_particles


def moving_block(path, first, count, pos_name):
    part = read_bi4(path).items[0]
    idp = part.array("Idp")
    sel = (idp >= first) & (idp < first + count)
    return part.get("TimeStep", default=0.0), part.array(pos_name)[sel][np.argsort(idp[sel])]


@pytest.mark.parametrize("cpart", [1, 2, 3, 4])
def test_cylinder_entry_positions_match_real_parts(fixtures_dir, cpart):
    case = fixtures_dir / "gencase" / "cylinder_entry_2d"
    data = fixtures_dir / "solver" / "cylinder_entry_2d" / "data"
    ms = MotionSystem.from_case(read_casexml(case / "Case.xml"))
    assert ms.mkbounds == [10]
    _, pos = moving_block(case / "Case.bi4", 615, 349, "Posd")
    tpart, real = moving_block(data / f"Part_{cpart:04d}.bi4", 615, 349, "Pos")
    t, nsteps = 0.0, 150
    for dt in np.full(nsteps, tpart / nsteps):
        for st in ms.step(t, dt):
            assert st.mk == 10 and st.linear
            pos, vel = move_particles(st, pos, dt, True)
        t += dt
    # float32 rounding of our double positions must give the solver's stored values
    np.testing.assert_array_equal(pos.astype(np.float32), real)
    # the motion stops at duration 0.04 (float32) inside the last PART's final step
    expected_vz = -5.0 if tpart < np.float32(0.04) else -5.0 * (np.float32(0.04) - (t - dt)) / dt
    np.testing.assert_allclose(vel[0], [0, 0, expected_vz], rtol=1e-6)


def test_from_case_file_reads_the_same_motion(fixtures_dir):
    path = fixtures_dir / "gencase" / "cylinder_entry_2d" / "Case.xml"
    a = MotionSystem.from_case_file(path).step(0.0, 0.01)
    b = MotionSystem.from_case(read_casexml(path)).step(0.0, 0.01)
    assert len(a) == len(b) == 1
    np.testing.assert_array_equal(a[0].displacement, [0, 0, -0.05])
    np.testing.assert_array_equal(a[0].displacement, b[0].displacement)


@pytest.mark.parametrize("case, begin, count", [("cylinder_entry_2d", 615, 349),
                                                 ("cylinder_fall_2d", 675, 97)])
def test_reference_particles_match_real_partmotionref(fixtures_dir, case, begin, count):
    start = read_case_bi4(fixtures_dir / "gencase" / case / "Case.bi4")
    sel = (start.idp >= begin) & (start.idp < begin + count)
    o = np.argsort(start.idp[sel])
    ids, ps, dis = reference_particles(start.idp[sel][o], start.pos[sel][o])
    real = read_motion_ref(fixtures_dir / "solver" / case / "data" / "PartMotionRef.ibi4").head
    np.testing.assert_array_equal(ids, real.id)
    np.testing.assert_array_equal(ps, real.ps)
    np.testing.assert_array_equal(dis, real.dis)


def test_reference_positions_follow_the_motion_in_double(fixtures_dir):
    """PartMotionRef.ibi4 stores the moving body's reference particles in double: our motion up
    to each PART time must give them to double rounding (accumulated over ~400 solver steps)."""
    case = fixtures_dir / "gencase" / "cylinder_entry_2d"
    real = read_motion_ref(fixtures_dir / "solver" / "cylinder_entry_2d" / "data" / "PartMotionRef.ibi4")
    for part in real.parts[1:]:
        ms = MotionSystem.from_case(read_casexml(case / "Case.xml"))
        pos, t = real.head.ps.copy(), 0.0
        for dt in np.full(40, part.time / 40):
            for st in ms.step(t, dt):
                pos, _ = move_particles(st, pos, dt, True)
            t += dt
        np.testing.assert_allclose(pos, part.posref, rtol=0, atol=1e-13)
