"""gencase on the study's own free-fall Def against the real GenCase 5.4 counts (perf-reference.md).

tests/data/cases/CaseCylinderFall2D_Def.xml: a floating disc (drawcylinder, axis along y) of radius
0.055 m centred on a lattice node. The real GenCase gave 11 422 particles (137 in the body,
6.85 kg/m) at dp 0.01 and 42 976 (421, 5.26 kg/m) at dp 0.005. At dp 0.01 the radius is 5.5 dp:
GenCase draws it as a whole 6 dp (rounded to the nearest dp, ties upwards) with the tube's
+-0.6 dp band, i.e. the nodes with r <= 6.6 dp; the unrounded radius gives 121.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import CASES
from gencase.case import build_case

STUDY_FALL = CASES / "CaseCylinderFall2D_Def.xml"


@pytest.mark.parametrize("dp, n_all, n_body", [(0.01, 11422, 137), (0.005, 42976, 421)])
def test_study_fall_counts_of_real_gencase(dp, n_all, n_body):
    case = build_case(STUDY_FALL, "Case", dp)
    counts = {(b.kind, b.mktype): b.count for b in case.parts.blocks}
    assert len(case.parts.pos) == n_all
    assert counts[("floating", 50)] == n_body
    assert case.floating[50].massbody == pytest.approx(n_body * dp ** 2 * 500, rel=1e-9)


def test_study_fall_body_is_the_disc_of_the_rounded_radius():
    """At dp 0.01 the body holds exactly the nodes within (6 + 0.6) dp of the centre (1, 1)."""
    dp = 0.01
    case = build_case(STUDY_FALL, "Case", dp)
    b = next(b for b in case.parts.blocks if b.kind == "floating")
    pos = case.parts.pos[case.parts.slice(b)]
    r = np.hypot(pos[:, 0] - 1.0, pos[:, 2] - 1.0) / dp
    assert r.max() == pytest.approx(np.sqrt(41))          # 6.40 dp: (4, 5) and the like
    i, j = np.mgrid[-8:9, -8:9]
    assert len(pos) == int((np.hypot(i, j) <= 6.6).sum())
