"""Validation runs of the whole chain (gencase -> dualsphysics) against analytic solutions.

* Hydrostatic tank with a fixed, fully submerged 2-D block (0.4 x 0.3 m tank, 0.2 m of water,
  Symplectic, Wendland, DDT2, artificial viscosity 0.3 to damp the start-up sloshing), run to
  0.8 s: the force gauge on the block, averaged over the last 0.2 s, equals the buoyancy rho0 g V
  with V = (particles of the block) x dp^2, and the bottom-row fluid pressure at the last PART
  equals rho0 g (H - z) (H = free surface, half a spacing above the highest fluid particle), both
  within the brief's 2 % (benchmarks/stress/run.py).  Measured (2026-12-22, at what the tests
  run): dp 0.01: force -0.64 %, |F_x| 0.03 %, bottom row +1.76 % (rows above +0.05 .. +1.3 %);
  dp 0.02: force -0.88 %, |F_x| 0.02 %, bottom row +2.90 % (rows above alternate between -2.1 %
  and +3.2 %).  KNOWN GAP (strict xfail): the bottom row at dp 0.02, a DBC bias next to the wall
  that falls with dp.
* Dam break front (slow): column L x 2L (L = 0.2 m, dp 0.005), front max x + dp/2 against Martin &
  Moyce (1952, n^2 = 2, a = 1.125 in) in T = t sqrt(2g/L), Z = x/L for T in [1.5, 2.9], the same
  physics as test_validation_dambreak and the same bands: not behind the experiment by more than
  0.05 L, and (KNOWN GAP, strict xfail) ahead of it by no more than the experiments' mutual
  scatter over that window (test_validation_dambreak.experiment_scatter).  Measured lead
  0.258 L at T = 1.60 and 0.301 L at T = 2.28 (2026-12-22; +13.7 % and +11.2 % in Z).
"""
import numpy as np
import pandas as pd
import pytest

from conftest import REFDATA
from dsph.files import read_part
from gencase.cli import main as gencase_main
from solver.cli import main as solver_main
from test_validation_dambreak import LEAD_MIN, experiment_scatter

CONSTANTS = """<constantsdef><lattice bound="1" fluid="1" /><gravity x="0" y="0" z="-9.81" />
 <rhop0 value="1000" /><rhopgradient value="2" /><hswl value="0" auto="true" /><gamma value="7" />
 <speedsystem value="0" auto="true" /><coefsound value="20" /><speedsound value="0" auto="true" />
 <coefh value="1.0" /><cflnumber value="0.2" /><h value="0" auto="true" /><b value="0" auto="true" />
 <massbound value="0" auto="true" /><massfluid value="0" auto="true" /></constantsdef>
 <mkconfig boundcount="240" fluidcount="9" />"""

TANK = f"""<?xml version="1.0" encoding="UTF-8" ?>
<case><casedef>{CONSTANTS}
<geometry><definition dp="0.01"><pointref x="0" y="0" z="0" />
 <pointmin x="-0.05" y="0" z="-0.05" /><pointmax x="0.45" y="0" z="0.4" /></definition>
<commands><mainlist><setdrawmode mode="full" />
 <setmkfluid mk="0" /><drawbox><boxfill>solid</boxfill><point x="0" y="-0.1" z="0" />
  <size x="0.4" y="0.2" z="0.2" /></drawbox>
 <setmkbound mk="1" /><drawbox><boxfill>solid</boxfill><point x="0.17" y="-0.1" z="0.07" />
  <size x="0.05" y="0.2" z="0.05" /></drawbox>
 <setmkbound mk="0" /><drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="-0.1" z="0" />
  <size x="0.4" y="0.2" z="0.3" /><layers vdp="0,1" /></drawbox>
</mainlist></commands></geometry></casedef>
<execution><special><gauges><force name="Body"><output value="true" /><computedt value="0.01" />
 <outputdt value="0.01" /><target mkbound="1" /></force></gauges></special>
<parameters><parameter key="StepAlgorithm" value="2" /><parameter key="Visco" value="0.3" />
 <parameter key="DensityDT" value="2" /><parameter key="TimeMax" value="{{tmax}}" />
 <parameter key="TimeOut" value="{{tmax}}" /></parameters></execution></case>
"""


def build_and_run(tmp_path, definition: str, dp: float, *opts) -> object:
    (tmp_path / "Val_Def.xml").write_text(definition)
    assert gencase_main([str(tmp_path / "Val_Def"), str(tmp_path / "out" / "Case"), f"-dp:{dp}"]) == 0
    assert solver_main([str(tmp_path / "out" / "Case"), str(tmp_path / "out"), *opts]) == 0
    return tmp_path / "out"


_TANKS: dict = {}


def tank(tmp_path_factory, dp: float) -> dict:
    """The hydrostatic tank run at ``dp`` to 0.8 s, once per session: buoyancy, mean F_z and
    max |F_x| over the last 0.2 s, bottom-row pressure and its hydrostatic value at the last PART."""
    if dp not in _TANKS:
        tmax = 0.8
        out = build_and_run(tmp_path_factory.mktemp(f"tank_dp{dp}"), TANK.replace("{tmax}", str(tmax)), dp,
                            "-ompthreads:1")
        last = read_part(out / "data" / "Part_0001.bi4")
        g, rho0 = 9.81, 1000.0
        force = pd.read_csv(out / "GaugesForce_Body.csv", sep=";")
        settled = force[force["time [s]"] > tmax - 0.2]
        fluid = last.ptype == 3
        z = last.pos[fluid, 2]
        p = float(last.head.b) * ((last.rhop[fluid] / rho0) ** 7 - 1)
        bottom = np.abs(z - z.min()) < 0.25 * dp
        r = {"buoyancy": rho0 * g * int(np.sum(last.mk == 11)) * dp * dp,
             "fz": float(settled["forcez [N]"].mean()), "fx": float(settled["forcex [N]"].abs().max()),
             "p_bottom": float(np.mean(p[bottom])),
             "p_expect": float(np.mean(rho0 * g * (z.max() + 0.5 * dp - z[bottom])))}
        print(f"dp {dp}: force {r['fz'] / r['buoyancy'] - 1:+.4f}, |F_x| {r['fx'] / r['buoyancy']:.4f}, "
              f"bottom row {r['p_bottom'] / r['p_expect'] - 1:+.4f} (relative)")
        _TANKS[dp] = r
    return _TANKS[dp]


@pytest.mark.parametrize("dp", [0.01, 0.02])
def test_hydrostatic_tank_buoyancy(tmp_path_factory, dp):
    r = tank(tmp_path_factory, dp)
    assert r["fz"] == pytest.approx(r["buoyancy"], rel=0.02)
    assert r["fx"] < 0.02 * r["buoyancy"]


@pytest.mark.parametrize("dp", [0.01, pytest.param(0.02, marks=pytest.mark.xfail(
    strict=True, raises=AssertionError,
    reason="known gap: bottom-row pressure measured +2.90 % of rho0 g (H - z) at dp 0.02 "
           "(2026-12-22; +1.76 % at dp 0.01); the brief's tolerance is 2 %"))])
def test_hydrostatic_tank_bottom_row_pressure(tmp_path_factory, dp):
    r = tank(tmp_path_factory, dp)
    assert r["p_bottom"] == pytest.approx(r["p_expect"], rel=0.02)


DAMBREAK = f"""<?xml version="1.0" encoding="UTF-8" ?>
<case><casedef>{CONSTANTS}
<geometry><definition dp="0.01"><pointref x="0" y="0" z="0" />
 <pointmin x="-0.05" y="0" z="-0.05" /><pointmax x="1.05" y="0" z="0.5" /></definition>
<commands><mainlist><setdrawmode mode="full" />
 <setmkfluid mk="0" /><drawbox><boxfill>solid</boxfill><point x="0" y="-0.1" z="0" />
  <size x="0.2" y="0.2" z="0.4" /></drawbox>
 <setmkbound mk="0" /><drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="-0.1" z="0" />
  <size x="1.0" y="0.2" z="0.45" /><layers vdp="0,1" /></drawbox>
</mainlist></commands></geometry></casedef>
<execution><parameters><parameter key="StepAlgorithm" value="2" /><parameter key="Visco" value="0.01" />
 <parameter key="DensityDT" value="1" /><parameter key="TimeMax" value="0.32" />
 <parameter key="TimeOut" value="0.02" /></parameters></execution></case>
"""


_FRONTS: dict = {}


def martin_moyce_leads(tmp_path_factory) -> tuple[np.ndarray, np.ndarray]:
    """(T, lead of the simulated front in units of L) at the Martin & Moyce points with T in
    [1.5, 2.9], from one run per session."""
    if not _FRONTS:
        L, g, dp = 0.2, 9.81, 0.005
        out = build_and_run(tmp_path_factory.mktemp("mm_dambreak"), DAMBREAK, dp, "-ompthreads:1")
        ref = pd.read_csv(REFDATA / "martin_moyce_1952_n2_2_a1p125in_pysph.csv", comment="#")
        times, fronts = [], []
        for f in sorted((out / "data").glob("Part_*.bi4")):
            p = read_part(f)
            fl = p.ptype == 3
            times.append(p.time * np.sqrt(2 * g / L))
            fronts.append((p.pos[fl, 0].max() + 0.5 * dp) / L)
        T, Z = ref.iloc[:, 0].to_numpy(), ref.iloc[:, 1].to_numpy()
        sel = (T >= 1.5) & (T <= 2.9)
        lead = np.interp(T[sel], times, fronts) - Z[sel]
        print("Martin & Moyce: " + ", ".join(f"T={a:.3f} lead {d:+.3f} L" for a, d in zip(T[sel], lead)))
        _FRONTS["mm"] = (T[sel], lead)
    return _FRONTS["mm"]


@pytest.mark.slow
def test_dambreak_front_not_behind_martin_moyce(tmp_path_factory):
    T, lead = martin_moyce_leads(tmp_path_factory)
    assert len(T) >= 2
    assert lead.min() >= LEAD_MIN


@pytest.mark.slow
@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="known gap: measured lead 0.258 L (T = 1.60) and 0.301 L (T = 2.28) "
                          "(2026-12-22); the experiments' mutual scatter supports ~0.1 L")
def test_dambreak_front_within_the_experiments_scatter_martin_moyce(tmp_path_factory):
    T, lead = martin_moyce_leads(tmp_path_factory)
    g = 9.81
    scatter = experiment_scatter(T.max() / np.sqrt(2 * g), tmin=T.min() / np.sqrt(2 * g) - 1e-9)
    print(f"largest lead {lead.max():.3f} L, experiments' scatter {scatter:.3f} L")
    assert lead.max() <= scatter
