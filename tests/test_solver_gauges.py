"""Force gauge: equal and opposite to the force the boundary exerts on the fluid (gauges.md)."""
import numpy as np

from conftest import FIXTURES
from dsph.casexml import read_casexml
from dsph.files import read_case_bi4
from dsph.kernels import KernelConstants
from solver.config import RunConfig
from solver.gauges import boundary_force
from solver.interaction import C_ETA2, C_VISCOB, NO_IMAGES
from solver.motion import MotionSystem
from solver.simulation import Simulation


def test_force_gauge_is_minus_the_force_on_the_fluid():
    """Cylinder entering water (fixture case), 150 steps: sum_a m_b a_b over all boundary particles
    from the gauge kernel equals -sum_a m_f (fluid acceleration due to boundary neighbours)."""
    d = FIXTURES / "gencase" / "cylinder_entry_2d"
    case = read_casexml(d / "Case.xml")
    parts = read_case_bi4(d / "Case.bi4")
    cfg = RunConfig.build(case, case.resolved_parameters(), parts.head.case_pos_min, parts.head.case_pos_max)
    sim = Simulation(case, parts, cfg, MotionSystem.from_case(case))
    sim.compile()
    while sim.time < 0.006:          # the cylinder touches the water at about 0.0044 s (within 2h)
        sim.step()
    st, g, npb, n = sim.state, sim.grid, sim.npb, sim.state.np
    sim.interact()
    ace_all = st.ace[npb:n].astype(np.float64).copy()
    empty = np.zeros_like(g.beginb)  # no boundary cells: fluid-fluid contributions only
    fluid_pass, _ = sim.passes
    fluid_pass(npb, n, sim.pairdata, st.cell, empty, g.beginf, g.ncx, g.ncy, g.ncz, sim.cte, st.ace, st.ar,
               st.viscdt, st.shiftacc, st.gradvel, *NO_IMAGES)   # sim.pairdata: packed by sim.interact()
    on_fluid = cfg.massfluid * (ace_all - st.ace[npb:n]).sum(axis=0)
    sel = np.arange(npb)
    out = np.zeros((npb, 3), np.float32)
    kc = KernelConstants.compute(cfg.h, 2)
    boundary_force(sel, np.zeros((1, 3)), st.pos, st.vel, st.rho, st.press, st.ptype, st.mass,
                   np.float32(cfg.massbound), g.beginf, g.mapmin, g.scell, g.ncx, g.ncy, g.ncz, kc.h,
                   kc.bwenh, sim.cte[C_ETA2], np.float32(cfg.cs0), sim.cte[C_VISCOB], False, out)
    on_bound = out.astype(np.float64).sum(axis=0)
    assert abs(on_bound[2]) > 100.0          # a real impact force, not two zeros
    np.testing.assert_allclose(on_bound, -on_fluid, rtol=1e-4, atol=1e-3 * abs(on_bound[2]))
