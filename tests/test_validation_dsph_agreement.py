"""Agreement with the real DualSPHysics 5.4 (validation item 6).

Our solver runs on the real GenCase output of fixtures/gencase/<case>/ (Case.xml + Case.bi4,
physics all from the XML) and its PARTs are compared with those the real solver wrote into
fixtures/solver/<case>/data (CPU, 1 thread): same PART times and step counts, same particles kept
and excluded (by Idp, with the same exclusion motive), per-particle position (max and RMS over
Idp), velocity and density deviations, the dam-break surge front, and for cylinder_fall_2d the
floating body's centre and velocity (PartFloatInfo).

First PART: what float32 rounding supports.  Both codes keep densities in float32 and take the
same steps; one ulp of rho0 (6.1e-5 kg/m^3) is a pressure quantum c0^2 ulp(rho0), over one spacing
an acceleration quantum da = c0^2 ulp(rho0) / (rho0 dp).  A quantum of random sign at each of the
n steps of length dt moves a particle, by time T, by sigma = da dt T sqrt(n/3) (the random walk of
the velocity, integrated): 1.2e-6 m (dam break, dp 0.02), 6.1e-8 m (cylinder entry, dp 0.01),
4.1e-7 m (cylinder fall, dp 0.01).  Bands: RMS <= sigma, max <= 5 sigma (the largest of ~5000
normal deviates is ~4 sigma); velocity max <= 2 (5 sigma) / T (a velocity difference dv held over
[0, T] moves a particle by dv T / 2); density max <= 5 ulp(rho0) sqrt(n/12) (one float32 rounding
of rho per step).  Measured (2026-12-22, c323931; freshly compiled / cache-loaded builds):

==================  ===================  ===================  ===================  ===================
case                max |dpos| / sigma   RMS / sigma          max |dv| [m/s]       max |drho| [kg/m^3]
==================  ===================  ===================  ===================  ===================
dambreak_2d         0.61 / 0.53          0.11 / 0.11          4.8e-5 (band 2.4e-4) 1.3e-3 (band 2.5e-3)
cylinder_entry_2d   1.6 / 1.5            0.35 / 0.35          3.2e-5 / 4.1e-5      7.3e-4 (band 1.3e-3)
                                                              (band 6.1e-5)
cylinder_fall_2d    0.50 / 0.49          0.07 / 0.07          1.5e-5 (band 8.2e-5) 6.1e-4 (band 2.1e-3)
==================  ===================  ===================  ===================  ===================

The floating body: centre within 1e-6 m and velocity within 1e-4 m/s at every PART, the bands of
test_floating_validation::test_impact_matches_real_dualsphysics on the same run (measured 2e-9 m and
1.2e-7 m/s at PART 1, 7e-8 m and 1.2e-5 m/s at PART 4).  Dam-break surge front: equal within 0.01 dp
(measured < 1e-4 dp).

Later PARTs (slow test), where the steps still agree (measured: the same step at every PART of the
three cases, cylinder entry PARTs 1-2): PART time within 5e-6 relative, the spread of
rounding-equivalent builds of one source (test_solver_fixtures' docstring; measured up to 2.5e-6);
position max 0.05 dp and RMS 0.005 dp: rounding differences grow with the flow, by how much no
estimate here derives, so these are wide bounds (measured at PART 4: dam break 2.1e-4 m = 0.010 dp
max, 5.1e-6 m RMS; cylinder fall 1.7e-4 m = 0.017 dp, 3.4e-6 m; cylinder entry PART 2 1.2e-6 m).
The random-walk estimate above does not hold there, so velocity and density beyond the first PART,
and the cylinder entry's chaotic PARTs 3-4 (the splash under the cylinder breaks the mirror
symmetry in both codes), are held to measured bounds in test_regression_solver.py.
"""
from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import FIXTURES
from dsph import read_casexml, read_float_info, read_part, read_part_out
from validation_cases import runcase as rc

CASES = {"dambreak_2d": 0.05, "cylinder_entry_2d": 0.01, "cylinder_fall_2d": 0.05}     # TimeOut [s]
#: PARTs the slow test compares; cylinder_entry_2d's PARTs 3-4 are chaotic (test_regression_solver.py).
SLOW_PARTS = {"dambreak_2d": 4, "cylinder_entry_2d": 2, "cylinder_fall_2d": 4}
RUN_PARTS = 4
#: Floating body against the real PartFloatInfo: centre [m], velocity [m/s].
FLOAT_CENTRE, FLOAT_VEL = 1e-6, 1e-4

_RUNS: dict = {}


def fixture_run(tmp_path_factory, name: str, nparts: int):
    """Our solver on the real GenCase output of ``name`` for ``nparts`` PARTs: the run's out folder.
    One run per (case, nparts) in the session (test_regression_solver.py reads the same runs)."""
    key = (name, nparts)
    if key not in _RUNS:
        tmp = tmp_path_factory.mktemp(f"{name}_{nparts}parts")
        for ext in ("xml", "bi4"):
            shutil.copy(FIXTURES / "gencase" / name / f"Case.{ext}", tmp / f"Case.{ext}")
        assert rc.solve(tmp / "Case", tmp / "out", f"-tmax:{CASES[name] * nparts}") == 0
        _RUNS[key] = tmp / "out"
    return _RUNS[key]


def rounding_sigma(name: str, real) -> tuple[float, float]:
    """(sigma of the position random walk [m], float32 rounding walk of rho [kg/m^3]) at ``real``'s
    time and step, from the case's constants (module docstring)."""
    k = read_casexml(FIXTURES / "gencase" / name / "Case.xml").constants
    n, t = real.step, real.time
    ulp = float(np.spacing(np.float32(k.rhop0)))
    da = k.cs0 ** 2 * ulp / (k.rhop0 * k.dp)
    return da * (t / n) * t * np.sqrt(n / 3.0), ulp * np.sqrt(n / 12.0)


def deviations(ours, real, cx, dp: float) -> dict:
    """Per-particle deviations of ``ours`` from ``real`` (matched by Idp; our positions moved by
    v (t_real - t_ours) first): position max / RMS / 99th percentile [m], velocity max [m/s] and
    relative to max |v|, density max [kg/m^3], surge front [m]; printed."""
    assert np.array_equal(np.sort(ours.idp), np.sort(real.idp))
    io, ir = rc.by_idp(ours, np.sort(real.idp)), rc.by_idp(real, np.sort(real.idp))
    pos = ours.pos[io] + ours.vel[io] * (real.time - ours.time)
    d = np.linalg.norm(pos - real.pos[ir], axis=1)
    dv = float(np.abs(ours.vel[io] - real.vel[ir]).max())
    fl = cx.type_of_ids(real.idp[ir]) == 3
    dev = {"max": float(d.max()), "rms": float(np.sqrt(np.mean(d ** 2))), "p99": float(np.percentile(d, 99)),
           "dv": dv, "dv_rel": dv / float(np.abs(real.vel).max()),
           "drho": float(np.abs(ours.rhop[io].astype(float) - real.rhop[ir]).max()),
           "front": abs(rc.surge_front(pos[fl, 0], pos[fl, 2], dp)
                        - rc.surge_front(real.pos[ir][fl, 0], real.pos[ir][fl, 2], dp)),
           "dstep": ours.step - real.step, "dtime": ours.time - real.time}
    print(f"t={real.time:.4f} (ours {ours.time:.6f}, step {ours.step} vs {real.step}): position max "
          f"{dev['max']:.3e} m, RMS {dev['rms']:.3e} m, p99 {dev['p99']:.3e} m; velocity max {dv:.2e} m/s "
          f"({dev['dv_rel']:.2e} of max |v|); density max {dev['drho']:.2e} kg/m^3; "
          f"front {dev['front']:.1e} m")
    return dev


def compare_run(tmp_path_factory, name: str, nrun: int, ncompare: int) -> None:
    real_dir = FIXTURES / "solver" / name / "data"
    cx = read_casexml(FIXTURES / "gencase" / name / "Case.xml")
    dp = cx.constants.dp
    out = fixture_run(tmp_path_factory, name, nrun)
    ours = rc.parts(out)
    assert len(ours) == nrun + 1
    for i in range(1, ncompare + 1):
        real = read_part(real_dir / f"Part_{i:04d}.bi4")
        assert ours[i].step == real.step
        dev = deviations(ours[i], real, cx, dp)
        assert dev["front"] <= 0.01 * dp
        if i == 1:
            # dt comes from float32 maxima: the PART time agrees to float32 rounding of the dt sum.
            assert ours[i].time == pytest.approx(real.time, rel=1e-6)
            sigma, rho_walk = rounding_sigma(name, real)
            print(f"    rounding estimate: sigma {sigma:.2e} m, density walk {rho_walk:.2e} kg/m^3")
            assert dev["rms"] <= sigma
            assert dev["max"] <= 5 * sigma
            assert dev["dv"] <= 2 * 5 * sigma / real.time
            assert dev["drho"] <= 5 * rho_walk
        else:
            assert ours[i].time == pytest.approx(real.time, rel=5e-6)
            assert dev["max"] <= 0.05 * dp
            assert dev["rms"] <= 0.005 * dp
    # Floating bodies (cylinder_fall_2d): centre and linear velocity of every PART (PartFloatInfo).
    if (real_dir / "PartFloatInfo.ibi4").exists():
        real_ft = {p.cpart: p for p in read_float_info(real_dir / "PartFloatInfo.ibi4").parts}
        our_ft = {p.cpart: p for p in read_float_info(out / "data" / "PartFloatInfo.ibi4").parts}
        for i in range(1, ncompare + 1):
            o, r = our_ft[i], real_ft[i]
            dc, dv = np.abs(o.center - r.center).max(), np.abs(o.fvel - r.fvel).max()
            print(f"floating PART {i}: centre deviation {dc:.3e} m, velocity {dv:.3e} m/s")
            assert dc <= FLOAT_CENTRE
            assert dv <= FLOAT_VEL
    # Excluded particles: same ids, same PART, same motive.
    real_out = {p.cpart: p for p in read_part_out(real_dir / "PartOut_000.obi4").parts if p.cpart <= ncompare}
    our_out = {p.cpart: p for p in rc.excluded(out) if p.cpart <= ncompare}
    assert sorted(our_out) == sorted(real_out)
    for cp, r in real_out.items():
        o = our_out[cp]
        assert dict(zip(o.idp.tolist(), o.motive.tolist())) == dict(zip(r.idp.tolist(), r.motive.tolist()))


@pytest.mark.parametrize("name", sorted(CASES))
def test_first_part_matches_dualsphysics(tmp_path_factory, name):
    compare_run(tmp_path_factory, name, 1, 1)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_all_parts_match_dualsphysics(tmp_path_factory, name):
    compare_run(tmp_path_factory, name, RUN_PARTS, SLOW_PARTS[name])
