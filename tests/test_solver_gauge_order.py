"""The force gauge reads each particle's own pressure at every step.

The divisions that end each step reorder the particles; a gauge that reused the pressure array of
the last interaction (left in the old order) gave single-step drops of 50-90 % of the force on an
entering cylinder (found by the time-vs-error benchmark: 1335 vs 13673 N/m at one step).  An
entering body's force is smooth from step to step at this resolution, so no row may drop below
half of the mean of its two neighbours once the body is wet.
"""
import shutil

import numpy as np
import pandas as pd
from lxml import etree

from conftest import FIXTURES
from solver.cli import main as solver_main

GAUGES = """<gauges><default><output value="true"/><computedt value="0"/><outputdt value="0"/></default>
<force name="Cyl"><target mkbound="10"/></force></gauges>"""


def test_force_gauge_has_no_single_step_drops(tmp_path):
    src = FIXTURES / "gencase" / "cylinder_entry_2d"
    shutil.copy(src / "Case.bi4", tmp_path / "Case.bi4")
    tree = etree.parse(str(src / "Case.xml"))
    execution = tree.getroot().find("execution")
    special = execution.find("special")
    if special is None:
        special = etree.SubElement(execution, "special")
    special.append(etree.fromstring(GAUGES))
    tree.write(str(tmp_path / "Case.xml"))
    assert solver_main([str(tmp_path / "Case"), str(tmp_path / "out"), "-ompthreads:1", "-tmax:0.03",
                        "-tout:0.03"]) == 0
    df = pd.read_csv(tmp_path / "out" / "GaugesForce_Cyl.csv", sep=";")
    fz = df["forcez [N]"].to_numpy()
    wet = np.nonzero(fz > 0.05 * fz.max())[0][0]   # the first rows ramp up from dry contact
    f = fz[wet:]
    assert len(f) > 200
    ratio = f[1:-1] / (0.5 * (f[:-2] + f[2:]))
    t = df["time [s]"][wet + 1 + ratio.argmin()]
    assert ratio.min() > 0.5, f"drop to {ratio.min():.2f} of its neighbours at t={t}"
