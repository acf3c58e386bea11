"""dsph.eos (the tools' Tait equation) against the real PartVTK CSV and the real solver's Run.out."""
from __future__ import annotations

import re

import numpy as np

from conftest import FIXTURES
from dsph.eos import sound_speed, tait_pressure
from dsph.files import read_part

CASE = "cylinder_entry_2d"


def _real_press_text() -> list[str]:
    """The Press column of PartVTK's PartAll_0004.csv, as printed (%15.7E)."""
    lines = (FIXTURES / "tools" / CASE / "PartAll_0004.csv").read_text().splitlines()
    col = lines[3].split(";").index("Press [Pa]")
    return [line.split(";")[col] for line in lines[4:]]


def test_double_evaluation_prints_every_real_partvtk_pressure():
    part = read_part(FIXTURES / "solver" / CASE / "data" / "Part_0004.bi4")
    h = part.head
    real = _real_press_text()
    ours = ["%15.7E" % v for v in tait_pressure(part.rhop, h.b, h.rhop0, h.gamma)]
    assert len(ours) == len(real) == 3934
    assert ours == real
    # In float32 (the solver's arithmetic) most printed values differ: the tools work in double.
    f32 = ["%15.7E" % v for v in tait_pressure(part.rhop, h.b, h.rhop0, h.gamma, np.float32)]
    assert sum(a == b for a, b in zip(f32, real)) < len(real) // 2


def test_sound_speed_is_cs0_of_run_out():
    part = read_part(FIXTURES / "solver" / CASE / "data" / "Part_0000.bi4")
    h = part.head
    cs0 = float(re.search(r"^Cs0=(\S+)", (FIXTURES / "solver" / CASE / "Run.out").read_text(),
                          re.M).group(1))
    # Run.out prints 12 significant digits (Cs0=49.9999990625)
    assert abs(sound_speed(h.b, h.rhop0, h.gamma) - cs0) <= 1e-11 * cs0
