"""Dam-break surge front (validation item 2) against experiments.

Case ``validation_cases/dambreak_Def.xml`` = DualSPHysics' CaseDambreakVal2D: column L = 1 m wide,
2L high, tank 4L.  References (``tests/data/refdata``), all as Z = x/L vs time, with L = a = 1 m:

* koshizuka_oka_1996_damtip_dualsphysics.csv: K&O (1996) experiment as shipped with the
  DualSPHysics example, already in metres and seconds for this geometry;
* koshizuka_oka_1996_damtip_pysph.csv and martin_moyce_1952_n2_2_*_pysph.csv: K&O and Martin &
  Moyce (1952, n^2 = 2, i.e. the same 1:2 column) as T = t sqrt(2g/L).  The pysph K&O
  digitisation is used only for T <= 2 (it departs from the DualSPHysics one by up to 0.3 L at
  T ~ 3, refdata note).

What the references support: the four experimental curves agree with each other within
``experiment_scatter`` (the largest spread between them at any reference time compared: 0.09 L to
0.3 s, 0.12 L to 0.56 s, both at t ~ 0.27 s), so the simulated front should lie within that of
each of them.  The front must not
lag them by more than 0.05 L (the gate and floor friction of the experiments only delay the real
front).  KNOWN GAP (strict xfail): SPH without gate and floor friction runs ahead, and the lead
grows with time; measured (2026-12-22) largest lead 0.248 L at dp 0.04 (to 0.3 s; Martin & Moyce
a = 1.125 in at t = 0.274 s) and 0.315 L at dp 0.02 (to 0.56 s; Martin & Moyce a = 2.25 in at
t = 0.45 s).  The real DualSPHysics 5.4 at dp 0.02 (fixtures/solver/dambreak_2d, PART 4) has its
front at 1.42 m at t = 0.2 s, 0.17 L ahead of K&O: the gap is the model's, shared with
DualSPHysics (our front against DualSPHysics's: test_validation_dsph_agreement).  The band
round our lead is a regression (test_regression_solver.py).
"""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from conftest import REFDATA
from validation_cases import runcase as rc

L = 1.0
G = 9.81
LEAD_MIN = -0.05 * L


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


def experiment_scatter(tmax: float, tmin: float = 0.05) -> float:
    """Largest spread [m] between the references at any of their times in (tmin, tmax], each curve
    interpolated where it is defined (in units of L for any column: the curves are for L = 1 m)."""
    refs = references(tmax)
    spread = 0.0
    for t in np.unique(np.concatenate([tr for _, tr, _ in refs])):
        if t <= tmin:
            continue
        xs = [np.interp(t, tr, xr) for _, tr, xr in refs if len(tr) and tr.min() <= t <= tr.max()]
        spread = max(spread, max(xs) - min(xs))
    return float(spread)


_RESULTS: dict = {}


def front_leads(tmp_path_factory, dp: float, tmax: float) -> dict:
    """Run the case at ``dp`` to ``tmax`` once per session: PART times, fronts and, per reference,
    (times, lead of the simulated front) (test_regression_solver.py reads the same result)."""
    key = (dp, tmax)
    if key not in _RESULTS:
        tmp_path = tmp_path_factory.mktemp(f"dambreak_dp{dp}")
        case = rc.build("dambreak", tmp_path, dp=dp)
        out = tmp_path / "out"
        assert rc.solve(case, out, f"-tmax:{tmax}") == 0
        t, xf = front_history(case, out)
        leads = [(name, tr, np.interp(tr, t, xf) - xr) for name, tr, xr in references(tmax)]
        print("\n".join(f"dp {dp} {name}: " + ", ".join(f"t={a:.3f} {d:+.3f}" for a, d in zip(tr, lead))
                        for name, tr, lead in leads))
        _RESULTS[key] = {"t": t, "xf": xf, "leads": leads}
    return _RESULTS[key]


@pytest.fixture(scope="module", params=[(0.04, 0.3), pytest.param((0.02, 0.56), marks=pytest.mark.slow)],
                ids=["dp004_to_0p3s", "dp002_to_0p56s"])
def dambreak(request, tmp_path_factory):
    dp, tmax = request.param
    return tmax, front_leads(tmp_path_factory, dp, tmax)


def test_dambreak_front_starts_at_the_column_and_runs_to_tmax(dambreak):
    tmax, r = dambreak
    assert r["t"][-1] >= tmax - 0.02          # last PART (TimeOut 0.02 s)
    assert r["xf"][0] == pytest.approx(L, abs=1e-9)


def test_dambreak_front_not_behind_the_experiments(dambreak):
    _, r = dambreak
    bad = [f"{name} t={a:.3f}: lead {d:+.3f} m" for name, tr, lead in r["leads"] for a, d in zip(tr, lead)
           if d < LEAD_MIN]
    assert not bad, "; ".join(bad)


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="known gap: measured largest lead 0.248 L (dp 0.04, to 0.3 s) and "
                          "0.315 L (dp 0.02, to 0.56 s) (2026-12-22); the experiments' "
                          "mutual scatter supports 0.09 L / 0.12 L")
def test_dambreak_front_within_the_experiments_scatter(dambreak):
    tmax, r = dambreak
    scatter = experiment_scatter(tmax)
    lead = max(float(d.max()) for _, _, d in r["leads"] if len(d))
    print(f"largest lead {lead:.3f} m, experiments' scatter {scatter:.3f} m")
    assert lead <= scatter
