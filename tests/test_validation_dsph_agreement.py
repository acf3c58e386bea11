"""Agreement with the real DualSPHysics 5.4 (validation item 6).

Our solver runs on the real GenCase output of shared/fixtures/gencase/<case>/ (Case.xml +
Case.bi4, physics all from the XML) and its PARTs are compared with those the real solver wrote
into shared/fixtures/solver/<case>/data (CPU, 1 thread): same PART times and step counts, same
particles kept and excluded (by Idp, with the same exclusion motive), per-particle position
(max and RMS over Idp), velocity and density deviations, and for cylinder_fall_2d the floating
body's centre and velocity (PartFloatInfo).

Tolerances: both codes work in float32 pair arithmetic and store float32 positions; what is left
after hundreds of steps is rounding, amplified by the flow.  Position: max 1e-3 dp, RMS 1e-4 dp
at the first PART (measured: dam break 9e-7 m max / 1.3e-7 m RMS at dp 0.02, cylinder entry
8e-8 m / 2e-8 m at dp 0.01, cylinder fall 1.9e-7 m / 3e-8 m, body centre 2e-9 m); for later
PARTs (slow test) max 0.05 dp, RMS 0.005 dp.  Velocity within 10 x (position tolerance in dp)
of max |v|, density within 10 x that in kg/m^3.  Dam-break surge front: equal within 0.01 dp.
"""
from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import FIXTURES
from dsph import read_casexml, read_float_info, read_part, read_part_out
from validation_cases import runcase as rc

CASES = {"dambreak_2d": 0.05, "cylinder_entry_2d": 0.01, "cylinder_fall_2d": 0.05}
#: PARTs where rounding differences have grown chaotic: the fluid squeezed under the cylinder on its
#: symmetry line x = 0.5 breaks symmetry (vx ~ 1e-4 m/s of noise at t = 0.02 s in both codes) and
#: the jets spread it (measured at t = 0.03 / 0.04 s: RMS 0.04 / 0.13 dp, 99th percentile
#: 0.05 / 0.33 dp, max 1.5 / 4 dp, all in the impact zone).  Checked there by RMS <= 0.2 dp and
#: 99th percentile <= 0.5 dp only.
CHAOTIC = {("cylinder_entry_2d", 3), ("cylinder_entry_2d", 4)}


def run_fixture(tmp_path, name: str, tmax: float):
    for ext in ("xml", "bi4"):
        shutil.copy(FIXTURES / "gencase" / name / f"Case.{ext}", tmp_path / f"Case.{ext}")
    out = tmp_path / "out"
    assert rc.solve(tmp_path / "Case", out, f"-tmax:{tmax}") == 0
    return out


def compare_part(ours, real, dp: float, max_dp: float, rms_dp: float, cx, exact_steps: bool,
                 chaotic: bool = False) -> dict:
    if exact_steps:
        # dt comes from float32 maxima: the PART time agrees to float32 rounding of the dt sum.
        assert ours.time == pytest.approx(real.time, rel=1e-6)
        assert ours.step == real.step
    else:
        # Later PARTs: the dt sequences may drift apart by rounding and the PART fall one step
        # apart; positions are then moved by v (t_real - t_ours) before comparing.
        assert abs(ours.step - real.step) <= 1
        assert abs(ours.time - real.time) < 1e-4
    assert np.array_equal(np.sort(ours.idp), np.sort(real.idp))
    io, ir = rc.by_idp(ours, np.sort(real.idp)), rc.by_idp(real, np.sort(real.idp))
    pos = ours.pos[io] + ours.vel[io] * (real.time - ours.time)
    d = np.linalg.norm(pos - real.pos[ir], axis=1)
    dev = {"max": float(d.max()), "rms": float(np.sqrt(np.mean(d ** 2)))}
    print(f"t={real.time:.4f} (ours {ours.time:.6f}, step {ours.step} vs {real.step}): position deviation "
          f"max {dev['max']:.3e} m, RMS {dev['rms']:.3e} m")
    if chaotic:
        p99 = float(np.percentile(d, 99))
        print(f"    99th percentile {p99:.3e} m")
        assert p99 <= 0.5 * dp
        assert dev["rms"] <= 0.2 * dp
        return dev
    assert dev["max"] <= max_dp * dp
    assert dev["rms"] <= rms_dp * dp
    vref = float(np.abs(real.vel).max())
    dv = float(np.abs(ours.vel[io] - real.vel[ir]).max()) / vref
    drho = float(np.abs(ours.rhop[io].astype(float) - real.rhop[ir]).max())
    print(f"    velocity max deviation {dv:.2e} of max |v|, density max deviation {drho:.2e} kg/m^3")
    assert dv <= 10 * max_dp
    assert drho <= 10 * max_dp
    fl = cx.type_of_ids(real.idp[ir]) == 3
    fo = rc.surge_front(pos[fl, 0], pos[fl, 2], dp)
    fr = rc.surge_front(real.pos[ir][fl, 0], real.pos[ir][fl, 2], dp)
    assert fo == pytest.approx(fr, abs=0.01 * dp)
    return dev


def compare_run(tmp_path, name: str, nparts: int, max_dp: float, rms_dp: float, exact_steps: bool) -> None:
    real_dir = FIXTURES / "solver" / name / "data"
    cx = read_casexml(FIXTURES / "gencase" / name / "Case.xml")
    dp = cx.constants.dp
    out = run_fixture(tmp_path, name, CASES[name] * nparts)
    ours = rc.parts(out)
    assert len(ours) == nparts + 1
    for i in range(1, nparts + 1):
        compare_part(ours[i], read_part(real_dir / f"Part_{i:04d}.bi4"), dp, max_dp, rms_dp, cx,
                     exact_steps, chaotic=(name, i) in CHAOTIC)
    # Floating bodies (cylinder_fall_2d): centre and linear velocity of every PART (PartFloatInfo).
    if (real_dir / "PartFloatInfo.ibi4").exists():
        real_ft = {p.cpart: p for p in read_float_info(real_dir / "PartFloatInfo.ibi4").parts}
        our_ft = {p.cpart: p for p in read_float_info(out / "data" / "PartFloatInfo.ibi4").parts}
        for i in range(1, nparts + 1):
            o, r = our_ft[i], real_ft[i]
            vscale = max(float(np.abs(r.fvel).max()), 1e-3)
            print(f"floating PART {i}: centre deviation {np.abs(o.center - r.center).max():.3e} m, "
                  f"velocity {np.abs(o.fvel - r.fvel).max() / vscale:.2e} of |V|")
            assert np.abs(o.center - r.center).max() <= max_dp * dp
            assert np.abs(o.fvel - r.fvel).max() <= 10 * max_dp * vscale
    # Excluded particles: same ids, same PART, same motive.
    real_out = {p.cpart: p for p in read_part_out(real_dir / "PartOut_000.obi4").parts if p.cpart <= nparts}
    our_out = {p.cpart: p for p in rc.excluded(out)}
    assert sorted(our_out) == sorted(real_out)
    for cp, r in real_out.items():
        o = our_out[cp]
        assert dict(zip(o.idp.tolist(), o.motive.tolist())) == dict(zip(r.idp.tolist(), r.motive.tolist()))


@pytest.mark.parametrize("name", sorted(CASES))
def test_first_part_matches_dualsphysics(tmp_path, name):
    compare_run(tmp_path, name, 1, 1e-3, 1e-4, True)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_all_parts_match_dualsphysics(tmp_path, name):
    compare_run(tmp_path, name, 4, 0.05, 0.005, False)
