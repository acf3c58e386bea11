"""Dam-break surge front (validation item 2) against experiments.

Case ``validation_cases/dambreak_Def.xml`` = DualSPHysics' CaseDambreakVal2D: column L = 1 m wide,
2L high, tank 4L.  References (``shared/refdata``), all as Z = x/L vs time, with L = a = 1 m:

* koshizuka_oka_1996_damtip_dualsphysics.csv: K&O (1996) experiment as shipped with the
  DualSPHysics example, already in metres and seconds for this geometry;
* koshizuka_oka_1996_damtip_pysph.csv and martin_moyce_1952_n2_2_*_pysph.csv: K&O and Martin &
  Moyce (1952, n^2 = 2, i.e. the same 1:2 column) as T = t sqrt(2g/L).

Tolerance: SPH without gate and floor friction runs ahead of the experiments, and the lead grows
with time.  The real DualSPHysics 5.4 at dp 0.02 (shared/fixtures/solver/dambreak_2d, PART 4)
has its front at 1.42 m at t = 0.2 s, 0.17 L ahead of K&O; the two digitisations of K&O differ
by up to 0.3 L (refdata note).  So the simulated front must lie in [x_exp - 0.05 L,
x_exp + 0.35 L] at every reference time after the first 0.05 s (measured largest lead: 0.28 L at
dp 0.04, 0.315 L at dp 0.02, both against Martin & Moyce a = 2.25 in at t = 0.45 s).  The pysph
K&O digitisation is used only for T <= 2.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from conftest import REFDATA
from validation_cases import runcase as rc

L = 1.0
G = 9.81
LEAD_MIN, LEAD_MAX = -0.05 * L, 0.35 * L


def references(tmax: float) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(name, t [s], x_front [m]) of every reference point with 0.05 s < t <= tmax."""
    out = []
    ko = pd.read_csv(REFDATA / "koshizuka_oka_1996_damtip_dualsphysics.csv", comment="#")
    out.append(("K&O (DualSPHysics)", ko["t_s"].to_numpy(), ko["x_tip_m"].to_numpy()))
    for name, tmax_ref in (("koshizuka_oka_1996_damtip_pysph", 2.0),
                           ("martin_moyce_1952_n2_2_a1p125in_pysph", np.inf),
                           ("martin_moyce_1952_n2_2_a2p25in_pysph", np.inf)):
        r = pd.read_csv(REFDATA / f"{name}.csv", comment="#")
        T, Z = r.iloc[:, 0].to_numpy(), r.iloc[:, 1].to_numpy()
        keep = T <= tmax_ref
        out.append((name, T[keep] / np.sqrt(2.0 * G / L), Z[keep] * L))
    return [(n, t[(t > 0.05) & (t <= tmax)], x[(t > 0.05) & (t <= tmax)]) for n, t, x in out]


def front_history(case, out) -> tuple[np.ndarray, np.ndarray]:
    dp = rc.constants(case).dp
    ps = rc.parts(out)
    xf = []
    for p in ps:
        f = rc.fluid_mask(p, case)
        xf.append(rc.surge_front(p.pos[f, 0], p.pos[f, 2], dp))
    return np.array([p.time for p in ps]), np.array(xf)


def check_front(tmp_path, dp: float, tmax: float) -> None:
    case = rc.build("dambreak", tmp_path, dp=dp)
    out = tmp_path / "out"
    assert rc.solve(case, out, f"-tmax:{tmax}") == 0
    t, xf = front_history(case, out)
    assert t[-1] >= tmax - 0.02          # last PART (TimeOut 0.02 s)
    assert xf[0] == pytest.approx(L, abs=1e-9)
    lines, bad = [], []
    for name, tr, xr in references(tmax):
        lead = np.interp(tr, t, xf) - xr
        lines.append(f"{name}: " + ", ".join(f"t={a:.3f} {d:+.3f}" for a, d in zip(tr, lead)))
        bad += [f"{name} t={a:.3f}: lead {d:+.3f} m" for a, d in zip(tr, lead)
                if not LEAD_MIN <= d <= LEAD_MAX]
    print("\n".join(lines))
    assert not bad, "; ".join(bad)


def test_dambreak_front_dp004_to_0p3s(tmp_path):
    check_front(tmp_path, 0.04, 0.3)


@pytest.mark.slow
def test_dambreak_front_dp002_to_0p56s(tmp_path):
    check_front(tmp_path, 0.02, 0.56)
