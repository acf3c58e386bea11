"""The solver's main loop (solver-numerics.md §3.1), read as its phases.

load (Case.xml + Case.bi4) -> divide cells -> [interact -> integrate] -> move bodies ->
divide (exclusions) -> record (parts, gauges, logs).  Symplectic does two interactions and two
divisions per step, Verlet one of each.
"""
from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field

import numpy as np

from dsph.casexml import CaseXml
from dsph.constants import TYPE_FLOATING, TYPE_FLUID, TYPE_MOVING
from dsph.errors import DsphError
from solver import integrators as integ
from solver.config import RunConfig
from dsph.eos import compute_pressure
from solver.density_diffusion import series_is_exact
from solver.interaction import (C_DDTGZ, C_RHO0, FT_FREE, FT_NONE, FT_SPH, MDBC_NONE, MDBC_SLIP, MDBC_VEL0,
                                NO_IMAGES, compute_sps_tau, interact_state, make_passes, new_pairdata,
                                pack_constants)
from solver.neighbours import CellDivision, cell_domain
from solver.periodic import wrap_positions
from solver.shifting import compute_shift
from solver.state import SYMPLECTIC_ARRAYS, ParticleState
from solver.timestep import TimeStep, max_norm, max_value



class SimulationAbort(DsphError):
    """The run cannot go on (boundary particle lost, NaN); the last good part is saved."""


@dataclass
class Excluded:
    """Particles excluded since the last saved part."""

    idp: list = field(default_factory=list)
    pos: list = field(default_factory=list)
    vel: list = field(default_factory=list)
    rho: list = field(default_factory=list)
    motive: list = field(default_factory=list)

    def add(self, st: ParticleState, i0: int, i1: int) -> None:
        self.idp.append(st.idp[i0:i1].copy())
        self.pos.append(st.pos[i0:i1].copy())
        self.vel.append(st.vel[i0:i1].copy())
        self.rho.append(st.rho[i0:i1].copy())
        self.motive.append(st.outcode[i0:i1].copy())

    def take(self):
        """Concatenated arrays (idp, pos, vel, rho, motive), then reset."""
        if not self.idp:
            out = (np.zeros(0, np.uint32), np.zeros((0, 3)), np.zeros((0, 3), np.float32),
                   np.zeros(0, np.float32), np.zeros(0, np.uint8))
        else:
            out = tuple(np.concatenate(v) for v in (self.idp, self.pos, self.vel, self.rho, self.motive))
        self.__init__()
        return out


class Simulation:
    """A run of the solver on one case.

    Parameters
    ----------
    case : Case.xml model; particles : Case.bi4 data (``dsph.files.PartData``).
    cfg : resolved configuration; motion : ``solver.motion.MotionSystem`` or None;
    floatings : ``solver.floating.FloatingSystem`` or None (needed when the case has floatings).
    damping : the ``<damping>`` zones (:func:`solver.damping.read_damping`), applied after each step's
        update.
    normals : mDBC (``Boundary=2``): Case.bi4's ``BoundNor``, one per boundary particle in id order
        (:mod:`solver.mdbc`); None for DBC.
    """

    def __init__(self, case: CaseXml, particles, cfg: RunConfig, motion=None, floatings=None, damping=(),
                 normals=None):
        self.case = case
        self.cfg = cfg
        self.motion = motion
        self.floatings = floatings
        self.damping = list(damping)
        #: next output time, so that floating bodies keep the data of the step that reaches it
        self.tnext = math.inf
        p = cfg.params
        self.mdbc = int(p["Boundary"]) == 2
        if self.mdbc and normals is None:
            raise DsphError("mDBC (Boundary=2) needs the boundary normals", element="BoundNor")
        slip_mode = int(p["SlipMode"]) if self.mdbc else 1
        #: mDBC SlipMode 2 (no-slip) or 3 (free slip), corrected before both symplectic stages
        self.slip = slip_mode >= 2
        self.noslip = slip_mode == 2
        self.nopen = self.slip and bool(int(p["NoPenetration"]))
        #: mDBC normals on floating bodies (5.4's UseNormalsFt): their particles are corrected too
        self.ft_normals = self.mdbc and bool(np.any(np.asarray(normals)[case.npb:] != 0))
        #: wall clock [s] of the mDBC corrections (Run.out's CF-PreMDBC)
        self.mdbc_time = 0.0
        self.dim3 = cfg.dim3
        self.floating = case.nfloat > 0
        if self.floating and floatings is None:
            raise DsphError("the case has floating bodies: a FloatingSystem is needed", element="floating")
        self.ridp = np.zeros(case.nfloat, dtype=np.int64)
        # RigidAlgorithm 0: collision-free bodies (no floating-boundary or floating-floating pairs)
        self.ft_mode = (FT_NONE if not self.floating
                        else FT_FREE if int(p["RigidAlgorithm"]) == 0 else FT_SPH)
        self.kernel = int(p["Kernel"])
        self.visco_kind = int(p["ViscoTreatment"])
        self.ddt = int(p["DensityDT"])
        self.shifting = int(p["Shifting"])
        # SPS constants (§1.2): Delta = dp/sqrt(3) (3-D) or dp/sqrt(2) (2-D).
        delta_sps = cfg.dp / math.sqrt(3.0 if cfg.dim3 else 2.0)
        self.sps_smag = np.float32(2.0 / 3.0 * (0.12 * delta_sps) ** 2)
        self.sps_blin = np.float32(2.0 / 3.0 * 0.0066 * delta_sps ** 2)
        self.symplectic = cfg.symplectic
        n = case.np
        self.npb = case.npb
        # Arrays for every particle of the case; a -partbegin PART may hold fewer (the ones excluded
        # before it stay out), in id order boundaries come first as the layout wants.
        st = ParticleState(n, self.npb, self.symplectic, sps=self.visco_kind == 2, mdbc=self.mdbc,
                           slip=self.slip)
        npt = st.np = len(particles.idp)
        order = np.argsort(particles.idp, kind="stable")
        live = slice(0, npt)
        st.idp[live] = particles.idp[order]
        st.pos[live] = particles.pos[order]
        st.vel[live] = particles.vel[order]
        st.rho[live] = particles.rhop[order]
        idp = st.idp[live]
        st.ptype[live] = case.type_of_ids(idp)
        mkbound = np.zeros(len(case.blocks), dtype=np.uint16)
        for i, b in enumerate(case.blocks):
            mkbound[i] = b.mktype
        blk = np.searchsorted(np.array([b.begin for b in case.blocks]), idp.astype(np.int64),
                              side="right") - 1
        st.mk[live] = mkbound[blk]
        st.mass[live] = np.where(st.ptype[live] == TYPE_FLUID, cfg.massfluid, cfg.massbound)
        for b in case.blocks_of("floating"):
            st.mass[live][(idp >= b.begin) & (idp < b.begin + b.count)] = b.floating.masspart
        if not self.dim3:
            st.pos[live, 1] = cfg.posy2d
        if self.mdbc:
            from solver.mdbc import ghost_normals
            bound = np.nonzero(idp < case.nb)[0]
            st.boundnor[bound] = ghost_normals(normals)[idp[bound]]
        if not self.symplectic:
            st.vel_m1[live] = st.vel[live]
            st.rho_m1[live] = st.rho[live]
        self.state = st
        self.pairdata = new_pairdata(n)
        self.grid = CellDivision.of_domain(cfg.mapmin, cfg.mapmax, cfg.scell, cfg.dim3)
        self.cte = pack_constants(h=cfg.h, kernel=self.kernel, dim3=self.dim3, cs0=cfg.cs0,
                                  visco=float(p["Visco"]), visco_bound_factor=float(p["ViscoBoundFactor"]),
                                  ddt_value=float(p["DensityDTvalue"]), gz=float(cfg.gravity[2]), b=cfg.b,
                                  rho0=cfg.rho0, gamma=cfg.gamma, massfluid=cfg.massfluid,
                                  massbound=cfg.massbound)
        self.periodic = cfg.periodic
        # UpdatePos checks OUTPOS on non-periodic axes only: periodic ones are opened here
        # (±1e300) and wrapped after each update (:func:`wrap`).
        open_lo, open_hi = np.array(cfg.mapmin, dtype=np.float64), np.array(cfg.mapmax, dtype=np.float64)
        if self.periodic is not None:
            open_lo[self.periodic.axes] = -1e300
            open_hi[self.periodic.axes] = 1e300
        self.dom = integ.pack_domain(open_lo, open_hi, cfg.movlimit, cfg.posy2d,
                                     (float(p["RhopOutMin"]), float(p["RhopOutMax"])), cfg.rho0)
        self.dtstep = TimeStep(cfg.h, cfg.cs0, cfg.cfl, cfg.dtmin, float(p["DtFixed"]))
        self.dt_all = bool(int(p["DtAllParticles"]))
        self.time = 0.0
        #: added to the time the forced motion is evaluated at (-partbegin:n:0, JDsMotion::TimeMod)
        self.motion_time_offset = 0.0
        self.nstep = 0
        self.verlet_count = 0
        self.dtpre = cfg.dtini
        self.excluded = Excluded()
        self.nout = {1: 0, 2: 0, 3: 0}
        self.dt_stats: list[float] = []
        self.compile_time = 0.0
        self.passes = None

    # -- phases ----------------------------------------------------------------------------
    def compile(self) -> float:
        """Build (or load from the numba cache) the interaction kernels; returns seconds."""
        t0 = _time.perf_counter()
        series = series_is_exact(self.cfg.gamma, float(self.cte[C_DDTGZ]), self.cfg.h)
        mdbc = MDBC_SLIP if self.slip else MDBC_VEL0 if self.mdbc else MDBC_NONE
        self.passes = make_passes(self.dim3, self.kernel, self.visco_kind, self.ddt, self.ft_mode,
                                  self.shifting, self.periodic is not None, series, mdbc)
        self.divide()
        if self.mdbc:
            self.run_mdbc(n=0)   # compiles (or loads) the correction without applying it
        try:
            self.interact()
        except SimulationAbort:
            pass   # bad initial data: the first step reports it, after Part_0000 is saved
        self._warm_integrators()
        self.compile_time = _time.perf_counter() - t0
        self.dtstep.dtmodif = 0
        return self.compile_time

    def _warm_integrators(self) -> None:
        """Compile (or load) the update and damping kernels by calling them on an empty particle range."""
        st, cfg, g = self.state, self.cfg, self.cfg.gravity
        for zone in self.damping:
            zone.apply(0.0, st.pos, st.vel, st.ptype, st.outcode, 0, 0, True, st.rho)
        if self.periodic is not None:
            wrap_positions(0, 0, st.pos, st.outcode, cfg.mapmin, cfg.mapmax - cfg.mapmin,
                           self.periodic.axes, self.periodic.shift_axes)
        if self.shifting:
            compute_shift(0, 0, st.shiftacc, st.vel, 0.0, 0.0, 0.0, 2.0, 0.0, st.shift)
        if self.symplectic:
            integ.symplectic_predictor(0, 0, 0.0, self.dom, g, st.pos_pre, st.vel_pre, st.rho_pre, st.ace,
                                       st.ar, st.ptype, st.pos, st.vel, st.rho, st.outcode, self.dim3,
                                       self.floating)
            integ.symplectic_corrector(0, 0, 0.0, self.dom, g, st.pos_pre, st.vel_pre, st.rho_pre, st.ace,
                                       st.ar, st.ptype, st.ace, st.pos, st.vel, st.rho, st.outcode, self.dim3,
                                       self.floating, False, st.ace, False)
        else:
            integ.verlet_fluid(0, 0, 0.0, 0.0, self.dom, g, st.pos, st.vel, st.rho, st.vel_m1, st.rho_m1,
                               st.ace, st.ar, st.ptype, st.ace, st.outcode, st.vel_new, st.rho_new, self.dim3,
                               self.floating, False, st.ace, False)
            integ.update_bound_density(0, 0.0, st.rho_m1, st.ar, np.float32(cfg.rho0), st.vel_new,
                                       st.rho_new)

    def divide(self, dead: tuple = ()) -> int:
        """Cell division: exclusions leave the arrays, everything is re-sorted by cell (§7); the
        arrays named in ``dead`` are left unsorted (they are rewritten before they are read)."""
        st = self.state
        npt = st.np
        out = st.outcode[:npt]
        if out[:self.npb].any():
            i = int(np.nonzero(out[:self.npb])[0][0])
            raise SimulationAbort(f"boundary particle id {int(st.idp[i])} left the domain at t={self.time:g}"
                                  f" (motive {int(out[i])}): the run cannot go on", element="boundary")
        if self.floating and (out[self.npb:] & (st.ptype[self.npb:npt] == TYPE_FLOATING)).any():
            raise SimulationAbort(f"a floating particle left the domain at t={self.time:g}",
                                  element="floating")
        nout = self.grid.divide(self.npb, npt, st.pos, st.outcode, st.cell, st.perm)
        st.reorder(st.perm, npt, dead)
        if nout:
            # outcode is not a sorted array: gather the motives of the excluded tail explicitly.
            st.outcode[npt - nout:npt] = st.outcode[st.perm[npt - nout:npt]]
            self.excluded.add(st, npt - nout, npt)
            for m in (1, 2, 3):
                self.nout[m] += int(np.count_nonzero(st.outcode[npt - nout:npt] == m))
            st.np = npt - nout
        st.outcode[:npt] = 0
        if self.floating:
            sel = np.nonzero(st.ptype[self.npb:st.np] == TYPE_FLOATING)[0] + self.npb
            self.ridp[st.idp[sel].astype(np.int64) - self.floatings.first_id] = sel
        return nout

    def interact(self) -> float:
        """One force computation at the current state; returns the new variable dt (§2, §3.4)."""
        st = self.state
        npt, npb = st.np, self.npb
        cte = self.cte
        compute_pressure(st.rho, npt, cte[C_RHO0], np.float32(self.cfg.b), np.float32(self.cfg.gamma),
                         st.press)
        velmax = max_norm(st.vel, 0 if self.dt_all else npb, npt)
        g = self.grid
        images = NO_IMAGES if self.periodic is None else (self.periodic.shifts, g.mapmin, g.scell)
        interact_state(self.passes, self.pairdata, st, npb, npt, g, cte, self.visco_kind == 2, images,
                       self._repack_slip if self.slip else None)
        if self.nopen:
            from solver.mdbc import nopen_shift
            nopen_shift(npb, npt, st.pos, st.vel, st.ptype, st.boundnor, st.motionvel, st.cell, g.beginb,
                        g.ncx, g.ncy, g.ncz, cte, self.cfg.dp, self.dim3, st.nopen)
        if self.visco_kind == 2:
            compute_sps_tau(npb, npt, st.gradvel, st.rho, st.ptype, self.sps_smag, self.sps_blin, st.tau)
        acemax = max_norm(st.ace, npb, npt)
        viscdtmax = max_value(st.viscdt, 0, npt)
        try:
            return self.dtstep.compute(float(acemax), float(velmax), float(viscdtmax))
        except FloatingPointError as e:
            raise SimulationAbort(f"NaN or infinite value at step {self.nstep + 1}, t={self.time:g}: {e}",
                                  element="interaction") from None

    def step(self, measure=None) -> float:
        """Advance one time step with the run's scheme (§3.1); returns its dt.

        The scheme's own part (:meth:`_step_symplectic` or :meth:`_step_verlet`), the damping zones
        (after the floatings, as 5.4's ComputeStep), then ``measure(t + dt)`` when given (the
        gauges), then what every step ends with: the forced motion over [t, t+dt], the cell division
        (exclusions), time and step counters. DualSPHysics measures its gauges at that point
        (RunGaugeSystem, before RunMotion and RunCellDivide): on the updated fluid, the moving bodies
        where the step found them, the cells of the last division.
        """
        dt = self._step_symplectic() if self.symplectic else self._step_verlet()
        self.run_damping(dt)
        if measure is not None:
            measure(self.time + dt)
        if self.motion is not None:
            self.move_bodies(self.time + self.motion_time_offset, dt)
        # the Symplectic state n is kept again at the start of the next step (_keep_pre)
        self.divide(tuple(SYMPLECTIC_ARRAYS) if self.symplectic else ())
        self.time += dt
        self.nstep += 1
        self.dt_stats.append(dt)
        return dt

    def _step_symplectic(self) -> float:
        """Symplectic predictor-corrector (§3.3); returns dt, the previous step's SymplecticDtPre.

        mDBC correction -> interact at n -> predictor (dt/2) -> floatings (dt/2) -> divide ->
        interact at n+1/2 -> shifting -> corrector (dt) -> floatings (dt); the next dt is the smaller
        of the two interactions' dt.
        """
        dt = self.dtpre
        # mDBC before the state n is kept: 5.4's predictor starts from the corrected densities.
        # SlipMode 1 corrects at the predictor only (MdbcBoundCorrection without mDBC-Corrector),
        # the slip modes before the corrector too.
        self.run_mdbc()
        self._keep_pre()
        dt_p = self.interact()
        self._symplectic_predictor(dt)
        self.run_floatings(dt * 0.5, predictor=True)
        self.divide()
        if self.slip:
            self.run_mdbc()     # mDBC-Corrector: the slip modes correct before both stages
        dt_c = self.interact()
        self.run_shifting(dt)
        self._symplectic_corrector(dt)
        self.run_floatings(dt, predictor=False)
        self.dtpre = min(dt_p, dt_c)
        return dt

    def _step_verlet(self) -> float:
        """Verlet (§3.2); returns dt, the variable dt of this step's interaction.

        mDBC correction -> interact at n -> shifting -> update (leap-frog from n-1, every VerletSteps-th
        step an Euler step from n) -> floatings (dt).
        """
        self.run_mdbc()
        dt = self.interact()
        vel_base, rho_base, dtmul = self._verlet_base(dt)
        self.run_shifting(dt)
        self._verlet_update(dt, dtmul, vel_base, rho_base)
        self.run_floatings(dt, predictor=False)
        return dt

    def _keep_pre(self) -> None:
        """Keep the state at n (pos, vel, rho) for both Symplectic stages."""
        st = self.state
        npt = st.np
        st.pos_pre[:npt] = st.pos[:npt]
        st.vel_pre[:npt] = st.vel[:npt]
        st.rho_pre[:npt] = st.rho[:npt]

    def _symplectic_predictor(self, dt: float) -> None:
        """State n+1/2 from n and the first interaction (ComputeSymplecticPre), periodic wrap."""
        st = self.state
        integ.symplectic_predictor(self.npb, st.np, dt, self.dom, self.cfg.gravity, st.pos_pre, st.vel_pre,
                                   st.rho_pre, st.ace, st.ar, st.ptype, st.pos, st.vel, st.rho, st.outcode,
                                   self.dim3, self.floating)
        self._keep_slip_density(st.rho_pre, st.rho)
        self.wrap()

    def _symplectic_corrector(self, dt: float) -> None:
        """State n+1 from n and the second interaction (ComputeSymplecticCorr), periodic wrap."""
        st = self.state
        integ.symplectic_corrector(self.npb, st.np, dt, self.dom, self.cfg.gravity, st.pos_pre, st.vel_pre,
                                   st.rho_pre, st.ace, st.ar, st.ptype, st.shift, st.pos, st.vel, st.rho,
                                   st.outcode, self.dim3, self.floating, self.shifting != 0,
                                   st.nopen if self.nopen else st.ace, self.nopen)
        self._keep_slip_density(st.rho_pre, st.rho, st.vel_pre, st.vel)
        self.wrap()

    def _verlet_base(self, dt: float) -> tuple[np.ndarray, np.ndarray, float]:
        """Count the Verlet step: (vel, rho) base and dt multiplier, (n-1, 2 dt) for leap-frog or
        (n, dt) for the Euler step every VerletSteps-th step (the counter then restarts)."""
        st = self.state
        self.verlet_count += 1
        if self.verlet_count < int(self.cfg.p("VerletSteps")):
            return st.vel_m1, st.rho_m1, 2.0 * dt
        self.verlet_count = 0
        return st.vel, st.rho, dt

    def _verlet_update(self, dt: float, dtmul: float, vel_base: np.ndarray, rho_base: np.ndarray) -> None:
        """Fluid and boundary update to n+1 (ComputeVerlet), periodic wrap, then n becomes n-1."""
        st, cfg = self.state, self.cfg
        integ.verlet_fluid(self.npb, st.np, dt, dtmul, self.dom, cfg.gravity, st.pos, st.vel, st.rho,
                           vel_base, rho_base, st.ace, st.ar, st.ptype, st.shift, st.outcode, st.vel_new,
                           st.rho_new, self.dim3, self.floating, self.shifting != 0,
                           st.nopen if self.nopen else st.ace, self.nopen)
        self.wrap()
        integ.update_bound_density(self.npb, dtmul, rho_base, st.ar, np.float32(cfg.rho0), st.vel_new,
                                   st.rho_new)
        # The slip modes: boundary particles keep the base state, floating ones the current density.
        self._keep_slip_density(rho_base, st.rho_new, vel_base, st.vel_new, floating_rho=st.rho)
        # Rotate: state n becomes n-1, the new state becomes current.
        st.vel_m1, st.vel, st.vel_new = st.vel, st.vel_new, st.vel_m1
        st.rho_m1, st.rho, st.rho_new = st.rho, st.rho_new, st.rho_m1

    def wrap(self) -> None:
        """Bring fluid positions that left through a periodic side back in (§6, UpdatePos)."""
        if self.periodic is None:
            return
        st, cfg = self.state, self.cfg
        wrap_positions(self.npb, st.np, st.pos, st.outcode, cfg.mapmin, cfg.mapmax - cfg.mapmin,
                       self.periodic.axes, self.periodic.shift_axes)

    def run_mdbc(self, n: int | None = None) -> None:
        """mDBC correction of the boundary densities (MdbcBoundCorrection, :mod:`solver.mdbc`; ``n``
        particles when given): SlipMode 1 on the boundary particles inside the cell domain (5.4's
        NpbOk), the slip modes on every boundary particle (Npb), both on every particle with
        floating normals (Np)."""
        if not self.mdbc:
            return
        from solver.mdbc import correct_slip, correct_vel0

        t0 = _time.perf_counter()
        st, g = self.state, self.grid
        if n is None:
            n = st.np if self.ft_normals else self.npb if self.slip else int(g.beginb[g.ncell])
        if self.slip:
            correct_slip(n, st.pos, st.vel, st.boundnor, st.rho, st.ptype, st.motionvel, st.motionace,
                         g.beginf, g.ncx, g.ncy, g.ncz, g.mapmin, g.scell, self.cte, self.kernel, self.dim3,
                         self.noslip, self.cfg.cs0, self.cfg.dp, self.cfg.gravity.astype(np.float32),
                         st.bmode, st.tangvel)
        else:
            correct_vel0(n, st.pos, st.vel, st.boundnor, st.rho, st.ptype, g.beginf, g.ncx, g.ncy, g.ncz,
                         g.mapmin, g.scell, self.cte, self.kernel, self.dim3)
        self.mdbc_time += _time.perf_counter() - t0

    def _repack_slip(self, pk) -> None:
        """The slip modes' boundary rows of the packed pair data (:func:`solver.mdbc.repack_slip`)."""
        from solver.mdbc import repack_slip
        st = self.state
        repack_slip(self.npb, st.bmode, st.tangvel, np.float32(self.cfg.massbound), pk[8], pk[10])

    def _keep_slip_density(self, rho_src, rho_dst, vel_src=None, vel_dst=None, floating_rho=None) -> None:
        """The slip modes: a corrected particle (mode >= 1) takes no continuity update (5.4's
        ComputeVelrhoBound, ComputeSymplecticPre/Corr): boundary ones take ``rho_src`` (and
        ``vel_src``), floating ones ``floating_rho`` (default ``rho_src``)."""
        if not self.slip:
            return
        from solver.mdbc import keep_corrected
        st = self.state
        keep_corrected(self.npb, st.np if self.ft_normals else self.npb, st.bmode, rho_src,
                       rho_src if floating_rho is None else floating_rho, rho_dst,
                       vel_src if vel_src is not None else st.vel, vel_dst if vel_dst is not None else st.vel,
                       vel_src is not None)

    def run_shifting(self, dt: float) -> None:
        """Shifting displacements of this update (§8), from the last interaction's sums."""
        if self.shifting == 0:
            return
        st, p = self.state, self.cfg.params
        compute_shift(self.npb, st.np, st.shiftacc, st.vel, dt, float(p["ShiftCoef"]) * self.cfg.h,
                      float(p["ShiftTFS"]), 3.0 if self.dim3 else 2.0, 0.1 * self.cfg.dp, st.shift)

    def run_damping(self, dt: float) -> None:
        """Velocity reduction of the damping zones on the fluid block (JSphCpu::RunDamping), and the
        density relaxation of absorbing layers: the particle code is checked only with floating
        bodies or periodic edges, as 5.4 does."""
        st = self.state
        check = self.floating or self.periodic is not None
        for zone in self.damping:
            zone.apply(dt, st.pos, st.vel, st.ptype, st.outcode, self.npb, st.np, check, st.rho)

    def run_floatings(self, tau: float, predictor: bool) -> None:
        """Rigid-body update of the floating bodies (RunFloating, §4); a body leaving the domain aborts."""
        if not self.floating:
            return
        st = self.state
        save = self.nstep + 1 if (not predictor and self.time + tau >= self.tnext) else None
        self.floatings.run(self.time, tau, st.pos, st.vel, st.ace, self.ridp, predictor=predictor,
                           save_step=save)
        if self.mdbc and self.time >= self.floatings.ftpause:
            self._floating_walls(tau, predictor)
        p = st.pos[self.ridp]
        if (~np.isfinite(p)).any() or (p < self.cfg.mapmin).any() or (p >= self.cfg.mapmax).any():
            raise SimulationAbort(f"a floating particle left the domain at t={self.time:g}",
                                  element="floating")

    def _floating_walls(self, tau: float, predictor: bool) -> None:
        """mDBC on floating bodies after their update (FtPartsUpdate): the slip modes' wall velocity
        and acceleration :math:`(\\mathbf v^{new}-\\mathbf v_w)/\\tau` (both stages), and after the
        corrector the floating normals turned by each body's rotation of the step."""
        st, k = self.state, self.ridp
        if self.slip:
            v = st.vel[k]
            st.motionace[k] = ((v.astype(np.float64) - st.motionvel[k]) / tau).astype(np.float32)
            st.motionvel[k] = v
        if self.ft_normals and not predictor:
            from solver.mdbc import rotation_deg
            fs = self.floatings
            omega = np.float32(fs.omega).astype(np.float64)
            for b in range(len(fs.bodies)):
                sel = k[fs.body_of == b]
                rot = rotation_deg(omega[b] * tau)
                st.boundnor[sel] = (st.boundnor[sel].astype(np.float64) @ rot.T).astype(np.float32)

    def move_bodies(self, t: float, dt: float) -> None:
        """Apply the forced motion of [t, t+dt] to the moving boundaries (RunMotion, §5)."""
        from solver.motion import move_particles

        st = self.state
        npb = self.npb
        for ms in self.motion.step(t, dt):
            sel = np.nonzero((st.mk[:npb] == ms.mk) & (st.ptype[:npb] == TYPE_MOVING))[0]
            newpos, vel = move_particles(ms, st.pos[sel], dt, not self.dim3)
            disp = newpos - st.pos[sel]
            over = np.abs(disp.astype(np.float32)) > np.float32(self.cfg.movlimit)
            lo, hi = self.cfg.mapmin, self.cfg.mapmax
            out = ((newpos < lo) | (newpos >= hi)).any(axis=1) | np.isnan(newpos).any(axis=1)
            st.outcode[sel[over.any(axis=1)]] = 3
            st.outcode[sel[out]] = 1
            if not self.dim3:
                newpos[:, 1] = self.cfg.posy2d
            if self.mdbc and not ms.linear:
                # a rotation turns the normals too: the ghost node moves with the body (MoveMatBound)
                ghost, _ = move_particles(ms, st.pos[sel] + st.boundnor[sel], dt, not self.dim3)
                st.boundnor[sel] = (ghost - newpos).astype(np.float32)
            st.pos[sel] = newpos
            st.vel[sel] = vel
        if self.slip:
            # the wall velocity and acceleration of the slip modes (CopyMotionVelAce)
            mv = np.nonzero(st.ptype[:npb] == TYPE_MOVING)[0]
            v = st.vel[mv]
            st.motionace[mv] = ((v.astype(np.float64) - st.motionvel[mv]) / dt).astype(np.float32)
            st.motionvel[mv] = v

    def motion_ref_setup(self) -> tuple[list[int], int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Reference particles of every moving and floating block for PartMotionRef.ibi4 (§2.7).

        Moving blocks first, then floating ones (block order), three slots each, chosen by
        :func:`solver.motion.reference_particles` (JComputeMotionRef) on the positions at the start
        of the run; a body with fewer than three distinct choices repeats its last one.

        Returns
        -------
        (mkbound per body, number of moving bodies, particles per body (Nid), ids (3 n),
        positions (3 n, 3), distances from the first x 1.1 (3 n))
        """
        from solver.motion import reference_particles

        st = self.state
        idp = st.idp[:st.np].astype(np.int64)       # floating particles lie past npb, with the fluid
        mks, nids, ids, ps, dis = [], [], [], [], []
        blocks = self.case.blocks_of("moving") + self.case.blocks_of("floating")
        for b in blocks:
            sel = np.nonzero((idp >= b.begin) & (idp < b.begin + b.count))[0]
            sel = sel[np.argsort(idp[sel], kind="stable")]
            rid, rps, rdis = reference_particles(idp[sel], st.pos[sel].astype(np.float64))
            k = len(rid)
            pad = [k - 1] * (3 - k)
            mks.append(b.mktype)
            nids.append(k)
            ids += [int(rid[i]) for i in list(range(k)) + pad]
            ps += [rps[i] for i in list(range(k)) + pad]
            dis += [float(rdis[i]) for i in list(range(k)) + pad]
        self.ref_ids = np.array(ids, dtype=np.int64)
        return (mks, len(self.case.blocks_of("moving")), np.array(nids, dtype=np.uint32),
                np.array(ids, dtype=np.uint32), np.array(ps, dtype=np.float64).reshape(-1, 3),
                np.array(dis, dtype=np.float64))

    def motion_ref_positions(self) -> np.ndarray:
        """Current positions of the reference particles (moving and floating particles are never
        excluded: a floating one leaving the domain aborts the run)."""
        st = self.state
        idp = st.idp[:st.np]
        order = np.argsort(idp)
        k = order[np.searchsorted(idp, self.ref_ids, sorter=order)]
        return st.pos[k].copy()

    # -- views -------------------------------------------------------------------------------
    def memory(self) -> tuple[int, int]:
        """``(bytes, arrays)`` of the particle arrays, the packed pair data and the cell begin tables:
        what 5.4 reports as allocated memory in CPU (its most memory-intensive objects)."""
        arrays = self.state.arrays() + list(self.pairdata) + [self.grid.beginb, self.grid.beginf]
        return sum(a.nbytes for a in arrays), len(arrays)

    def domain_box(self) -> tuple[np.ndarray, np.ndarray, int]:
        """Cell-domain corners and its number of cells (DomainMin/Max, "Cells")."""
        st = self.state
        cd = cell_domain(self.npb, st.np, st.cell)
        lo = self.cfg.mapmin + cd[:, 0] * self.cfg.scell
        hi = self.cfg.mapmin + (cd[:, 1] + 1) * self.cfg.scell
        return lo, hi, int(np.prod(cd[:, 1] - cd[:, 0] + 1))

    def finished(self, tmax: float) -> bool:
        return self.time >= tmax or not math.isfinite(self.time)
