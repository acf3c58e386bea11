"""One solver run from the command line (the ``dualsphysics`` program), read as its phases.

:func:`run` is load -> configure -> compile -> loop -> summary:

- :func:`load`: Case.xml with its parameters resolved (XML < command line) and the starting
  particles (Case.bi4, or the PART of -partbegin);
- :func:`configure`: derived constants, domain, forced motion, floating bodies, the
  :class:`~solver.simulation.Simulation`, listed in Run.out;
- ``Simulation.compile``: kernels compiled or loaded from the numba cache, timed apart, and the
  first cell division; then the gauges (:func:`start_gauges`);
- :func:`loop`: Part_0000, then steps until TimeMax (or -nsteps), the gauges in each, a PART at
  the first step end past each TimeOut multiple (and, with TimeOutExtra >= 0 and moving or floating
  bodies, an extra record at the first step end past each TimeOutExtra multiple), all written by
  the :class:`Recorder` (with a :class:`PartClock` of the counts from PART to PART);
- :func:`summary`: the end of Run.out, RunPARTs.csv, Run.csv.
"""
from __future__ import annotations

import datetime as _dt
import math
import random
import string
import time as _time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np

from dsph import parameters as prm
from dsph.casexml import CaseXml, read_casexml
from dsph.errors import DsphError
from dsph.files import CaseHeader, PartData, read_case_bi4, read_float_info, read_part, read_part_head
from dsph.kernels import KernelConstants
from solver import cfgvtk, runlog
from solver.config import RunConfig
from solver.damping import config_lines as damping_lines
from solver.damping import read_damping
from solver.gauges import FORCE_MODES, GaugeSystem
from solver.options import RunOptions
from solver.output import APP_NAME, DataWriter, PartFilesWriter
from solver.simulation import Simulation, SimulationAbort

#: The ``<special>`` blocks the solver implements; 5.4 reads many more (inout, chrono, moorings,
#: wavepaddles, relaxationzones, initialize, accinputs, ...): each is refused, never ignored.
SPECIAL_BLOCKS = ("gauges", "damping")


def _check_special(case, file: str) -> None:
    """Refuse the first active ``<special>`` child the solver does not implement (5.4 skips a block
    with ``active="false"`` and names starting with ``_``, and so do we)."""
    if case.special is None:
        return
    for el in case.special:
        if not isinstance(el.tag, str) or el.tag.startswith("_") or el.tag in SPECIAL_BLOCKS:
            continue
        if (el.get("active") or "true").strip().lower() in ("false", "0"):
            continue
        raise DsphError(f"not supported yet (supported: {', '.join(SPECIAL_BLOCKS)})", file=file,
                        line=el.sourceline, element=f"special/{el.tag}")


def _check_parameters(case, file: str) -> None:
    """Refuse a ``<parameter>`` whose value pydsph does not implement (the table's ``supported``
    values), naming its line."""
    for it in case.parameters:
        if not it.active:
            continue
        why = prm.unsupported(it.key, it.value, case.nfloat > 0)
        if why is not None:
            raise DsphError(why, file=file, line=it.line,
                            element=f'parameter key="{it.key}" value="{it.value}"')


def _check_supported(params: dict, case, file: str) -> None:
    """Refuse, with one clear line, the features this solver does not implement yet."""
    _check_parameters(case, file)
    _check_special(case, file)
    if int(params["Shifting"]) == 4:
        raise DsphError("advanced shifting (Shifting=4, fulladv) is not supported by pydsph yet "
                        "(use nobound, nofixed or full)", file=file, element='parameter key="Shifting"')
    periodic = any(k.endswith("Periodic") or "PeriodicInc" in k for k in params)
    if periodic and case.nfloat:
        raise DsphError("periodic boundaries with floating bodies are not supported by pydsph yet",
                        file=file, element="floating")
    if str(params.get("DtFixedFile", "NONE")).upper() != "NONE":
        raise DsphError("DtFixedFile is not supported yet", file=file, element='parameter key="DtFixedFile"')
    if int(params["Boundary"]) == 2:
        _check_mdbc(params, case, file, periodic)


def _check_mdbc(params: dict, case, file: str, periodic: bool) -> None:
    """Refuse the mDBC settings pydsph does not implement yet (:mod:`solver.mdbc`)."""
    if periodic:
        raise DsphError("periodic boundaries with mDBC are not supported yet (supported: DBC)", file=file,
                        element='parameter key="Boundary" value="2"')


def _mdbc_normals(particles: PartData, case, bi4: Path, partbegin: bool) -> np.ndarray:
    """Case.bi4's ``BoundNor`` (boundary particle to boundary surface, one per boundary particle in
    id order), checked as 5.4 checks them (JSphCpuSingle::ConfigDomain, JSph::ConfigBoundNormals)."""
    if partbegin:
        raise DsphError("-partbegin with mDBC is not supported yet (supported: a run from Case.bi4)",
                        element="-partbegin")
    arr = particles.arrays.get("BoundNor")
    if arr is None:
        raise DsphError("No normal data for mDBC in the input file (Boundary=2 needs the BoundNor array "
                        "that GenCase writes for <normals>)", file=str(bi4), element="BoundNor")
    normals = np.asarray(arr.data, dtype=np.float32).reshape(-1, 3)
    if len(normals) != case.nb:
        raise DsphError(f"BoundNor holds {len(normals)} normals, expected one per boundary particle "
                        f"({case.nb})", file=str(bi4), element="BoundNor")
    if not normals.any():
        raise DsphError("No valid normal vectors for using mDBC (every BoundNor is zero)", file=str(bi4),
                        element="BoundNor")
    return normals


def _time_out_extra(params: dict, opts: RunOptions, file: str) -> float:
    """TimeOutExtra [s] (XML, or -toutx which overrides it): -1 off, 0 every step, else the interval."""
    v = float(params["TimeOutExtra"])
    if v != -1 and not (v >= 0 and math.isfinite(v)):
        cli = "TimeOutExtra" in opts.overrides
        raise DsphError(f"TimeOutExtra={v:g}: expected a time >= 0 [s] (0: every step) or -1 (off)",
                        file=None if cli else file,
                        element="-toutx" if cli else 'parameter key="TimeOutExtra"')
    return v


def next_extra_time(t: float, toutx: float) -> float:
    """First multiple of ``toutx`` after ``t`` (JSph::TimeOutExtraUpdate); ``t`` itself when
    ``toutx`` is 0, so that every later step gives a record."""
    if toutx == 0:
        return t
    ct = int(t / toutx)
    tnext = toutx * ct
    while tnext <= t:
        ct += 1
        tnext = toutx * ct
    return tnext


def _summary_lines(case) -> list[str]:
    """Run.out's particle summary: count, ids and MKs of each kind, then the totals."""
    out = ["Particle summary:"]
    for kind, label in (("fixed", "Fixed...."), ("moving", "Moving..."), ("floating", "Floating."),
                        ("fluid", "Fluid....")):
        blocks = case.blocks_of(kind)
        n = sum(b.count for b in blocks)
        if n:
            b0 = blocks[0].begin
            mks = ",".join(str(b.mk) for b in blocks)
            out.append(f"  {label}: {n:,}  id:({b0}-{b0 + n - 1})   MKs:{len(blocks)} ({mks})")
        else:
            out.append(f"  {label}: 0")
    out.append("")
    out.append(f"Total particles: {case.np:,} (bound={case.nb:,} (fx={case.nfixed} mv={case.nmoving} "
               f"ft={case.nfloat}) fluid={case.nfluid})")
    return out


def _floating_lines(floatings, dim3: bool, dp: float) -> list[str]:
    """Each floating body as the solver uses it (Case.xml's rigid-body data: GenCase computes the
    mass from the rasterised particles, gencase's ``massfrom="shape"`` from the drawn shape),
    under the particle summary."""
    if floatings is None:
        return []
    per = "" if dim3 else "/m"
    vol = "dp^3" if dim3 else "dp^2"
    out = [f"Floating bodies (as used; {'3D' if dim3 else '2D: per metre of span'}):"]
    for b in floatings.bodies:
        rho = b.mass / (b.count * dp ** (3 if dim3 else 2))
        last = b.begin + b.count - 1
        out += [f"  Body mk={b.mk} (mkbound={b.mkbound}): {b.count:,} particles  id:({b.begin}-{last})",
                f"    Massbody....: {b.mass:g} kg{per}  ("
                + ("the drawn shape's exact volume x density, massfrom=\"shape\"; " if b.mass_from == "shape"
                   else "") + f"= {b.count} x {vol} x {rho:g} kg/m^3)",
                f"    Masspart....: {b.massp:g} kg{per}  (in the SPH sums; massbody/particles = "
                f"{b.mass / b.count:g})",
                f"    Center......: {_fmt3(b.center)} m",
                "    Inertia.....: (" + ",".join(_fmt3(r) for r in b.inertia) + f") kg m^2{per}"]
    return out + [""]


def _fmt3(v) -> str:
    """A vector as Run.out writes it: ``(x,y,z)``, each ``%g``."""
    return "(" + ",".join(f"{float(x):g}" for x in v) + ")"


# -- the run's parts -------------------------------------------------------------------------------
@dataclass(frozen=True)
class RunPaths:
    """Where one run reads and writes: the case (path and name without extension), the output
    folder and its data folder; ``ddata`` is the data folder as Run.out lists it ("" or "data/")."""

    case: Path
    dirout: Path
    dirdata: Path
    ddata: str

    @classmethod
    def from_options(cls, opts: RunOptions) -> RunPaths:
        """The paths of the command line; creates the output folder (unless -createdirs:0)."""
        if opts.case is None:
            raise DsphError("no case given: dualsphysics <case> [<dirout>] [options]", element="command line")
        case = Path(opts.case)
        dirout = Path(opts.dirout) if opts.dirout is not None else case.parent
        dirdata = dirout if opts.dirdataout in (".", "") else dirout / opts.dirdataout
        if opts.createdirs:
            dirout.mkdir(parents=True, exist_ok=True)
        else:
            # -createdirs:0: 5.4 creates no folder, so its first write there fails
            for d in (dirout, dirdata):
                if not d.is_dir():
                    raise DsphError("the output folder does not exist and -createdirs:0 does not create it",
                                    file=d, element="-createdirs")
        return cls(case, dirout, dirdata, "" if dirdata == dirout else f"{opts.dirdataout.strip('/')}/")

    @property
    def xml(self) -> Path:
        """<case>.xml."""
        return Path(str(self.case) + ".xml")

    @property
    def bi4(self) -> Path:
        """<case>.bi4."""
        return Path(str(self.case) + ".bi4")


@dataclass(frozen=True)
class RunStamp:
    """What names a run and when it began: the random run code, the start date, the wall clock [s]."""

    code: str
    date: str
    t0: float

    @classmethod
    def now(cls) -> RunStamp:
        """A new run code and the start time, now."""
        t0 = _time.perf_counter()
        code = "".join(random.choice(string.ascii_lowercase + string.digits) for _ in range(8))
        return cls(code, runlog.date_str(), t0)


@dataclass
class LoadedCase:
    """A case as read: the Case.xml model, its parameters (XML < command line), TimeOutExtra [s], the
    starting particles (Case.bi4, or the -partbegin PART) and the head of Case.bi4."""

    case: CaseXml
    params: dict
    toutx: float
    particles: PartData
    head: CaseHeader
    damping: list = field(default_factory=list)
    #: mDBC: Case.bi4's boundary normals (None for DBC)
    normals: np.ndarray | None = None


@dataclass(frozen=True)
class RunTimes:
    """Wall clock [s] of the whole run, of the compilation and of the step loop; CPU time [s] of
    the loop (all threads)."""

    total: float
    compile: float
    simulation: float
    cpu: float


@dataclass
class PartClock:
    """Bookkeeping from PART to PART: at the last PART its wall clock, step, DtMin adjustments and
    exclusions by motive; the dts of the steps since; over the run, the step and clocks (wall,
    CPU) at which the loop began and the most cells used."""

    first_step: int
    last_step: int
    dtmodif: int
    nout: dict
    sim_start: float = field(default_factory=_time.perf_counter)
    cpu_start: float = field(default_factory=_time.process_time)
    last_wall: float = field(default_factory=_time.perf_counter)
    dts: list = field(default_factory=list)
    maxcells: int = 0

    @classmethod
    def start(cls, sim: Simulation) -> PartClock:
        """The clock at the start of the loop, now."""
        return cls(sim.nstep, sim.nstep, sim.dtstep.dtmodif, dict(sim.nout))

    def step_done(self, dt: float) -> None:
        """Count one step's dt for the next PART's Dt range."""
        self.dts.append(dt)

    def dt_range(self) -> tuple[float, float]:
        """Smallest and largest dt since the last PART (0, 0 without steps)."""
        return (min(self.dts), max(self.dts)) if self.dts else (0.0, 0.0)

    def part_done(self, sim: Simulation, now: float) -> None:
        """Start counting for the next PART at this one."""
        self.last_wall, self.last_step, self.dts = now, sim.nstep, []
        self.dtmodif, self.nout = sim.dtstep.dtmodif, dict(sim.nout)

    def times(self, t0: float, compile_s: float) -> RunTimes:
        """The run's times, now (``t0``: the wall clock at the start of the run)."""
        t_end = _time.perf_counter()
        return RunTimes(t_end - t0, compile_s, t_end - self.sim_start, _time.process_time() - self.cpu_start)


@dataclass
class OutputTimes:
    """When the next PART is due (first step end past each TimeOut multiple) and the next extra
    record (past each TimeOutExtra multiple; never without extra output)."""

    tout: float
    toutx: float
    tpart: float = math.inf
    textra: float = math.inf

    @classmethod
    def after(cls, t: float, tout: float, toutx: float, extra: bool) -> OutputTimes:
        """The output times after the records at time ``t``."""
        times = cls(tout, toutx)
        times.part_saved(t)
        if extra:
            times.extra_saved(t)
        return times

    def part_saved(self, t: float) -> None:
        """A PART at ``t``: the next one is due at the first TimeOut multiple after it."""
        self.tpart = self.tout * (math.floor(t / self.tout + 1e-9) + 1)

    def extra_saved(self, t: float) -> None:
        """An extra record at ``t``: the next one is due at the next TimeOutExtra time."""
        self.textra = next_extra_time(t, self.toutx)

    @property
    def next(self) -> float:
        """The next output of either kind."""
        return min(self.tpart, self.textra)


class Recorder:
    """What a run writes while it runs: each PART (Part_NNNN.bi4, PartInfo, PartOut, the body files
    PartMotionRef / PartFloatInfo, VTK / CSV), the extra records (-toutx), the gauges' CSV files,
    the RunPARTs rows and the PART table of Run.out.

    Parameters
    ----------
    opts : run options (output formats); paths : run folders; stamp : run code and date;
    loaded : the case as read; sim : the simulation it records; gauges : its gauges;
    log : Run.out; cfg_files : the configuration files written, (name, what it holds).
    """

    def __init__(self, opts: RunOptions, paths: RunPaths, stamp: RunStamp, loaded: LoadedCase,
                 sim: Simulation, gauges: GaugeSystem, log: runlog.RunLog, cfg_files=()):
        """Open the writers of the output formats asked for; the PART clock starts now."""
        case, head = loaded.case, loaded.head
        self.opts, self.paths, self.stamp, self.case = opts, paths, stamp, case
        self.sim, self.gauges, self.log = sim, gauges, log
        self.tmax = float(loaded.params["TimeMax"])
        self.toutx = loaded.toutx
        # -sv: binx (Part bi4 + the body files) and info (PartInfo) through DataWriter; vtk/csv apart.
        self.writer = DataWriter(paths.dirdata, case, sim.cfg, paths.case.name, stamp.code, stamp.date,
                                 head.case_pos_min, head.case_pos_max, binx=opts.sv_binx, info=opts.sv_info,
                                 first_part=int(opts.partbegin_first or 0)) \
            if opts.sv_binx or opts.sv_info else None
        self.binx = self.writer is not None and self.writer.binx
        self.partfiles = PartFilesWriter(paths.dirout, paths.dirdata, case, vtk=opts.sv_vtk,
                                         csv=opts.sv_csv) if opts.sv_vtk or opts.sv_csv else None
        # binx with moving or floating bodies: PartMotionRef (+ PartFloatInfo), and the extra records
        self.bodies = self.binx and (sim.motion is not None or sim.floatings is not None)
        self.extra = self.bodies and self.toutx >= 0
        self.rows: list[dict] = []
        self.clock = PartClock.start(sim)
        # MinFluidStop: the run stops (INTERRUPTED) below NpfMinimum fluid particles
        self.npf_min = prm.npf_minimum(float(loaded.params["MinFluidStop"]), case.nfluid)
        self.stopped = False
        # WrnPartsOut: warnings at 1, 2, 5, 10, 20 ... % excluded in one PART, 10, 20 ... % in all
        self.wrn_parts_out = bool(int(loaded.params["WrnPartsOut"]))
        self.wrn_part, self.wrn_total = 1, 10
        #: particles at the start (the most of the run: exclusions only remove; fewer after -partbegin)
        self.np_start = sim.state.np
        self.cfg_files = list(cfg_files)
        self.terminate = cfgvtk.Termination(paths.dirout)

    def start(self, cpart: int) -> None:
        """The bodies' reference points, the first extra record and the first PART (``cpart``)."""
        if self.bodies:
            self.writer.start_motion_ref(*self.sim.motion_ref_setup())
        if self.extra:
            self.writer.start_extra(self.toutx, self.sim.floatings)
            self.save_extra(cpart)
        self.save_part(cpart)

    def step_done(self) -> None:
        """Count the step just made (its dt: the next one, SymplecticDtPre, with Symplectic)."""
        sim = self.sim
        self.clock.step_done(sim.dtpre if sim.symplectic else sim.dt_stats[-1])

    def save_part(self, cp: int) -> None:
        """PART ``cp`` of the state now: its data files, RunPARTs row, Run.out lines, body files,
        the gauges' CSV files and PART VTKs; Run.out is flushed."""
        sim = self.sim
        now = _time.perf_counter()
        lo, hi, nct = sim.domain_box()
        self.clock.maxcells = max(self.clock.maxcells, nct)
        out = sim.excluded.take()
        stats = self._part_stats(nct)
        self._write_part(cp, (lo, hi), stats, out)
        first = not self.rows
        self.rows.append(self._part_row(cp, now, nct, len(out[0]), stats))
        if first:
            self._log_first_part(cp)
        else:
            self._log_part(cp, now, len(out[0]), stats)
        self._write_bodies(cp)
        self.clock.part_done(sim, now)
        self.gauges.save(self.paths.dirout)
        self.gauges.save_vtk(self.paths.dirout, cp)
        if self.opts.svdomainvtk:
            cfgvtk.write_domain(self.paths.dirdata / f"Domain_{cp:04d}.vtk", lo, hi, sim.cfg.h)
        self.tmax, warning = self.terminate.check(sim.time, self.tmax)
        if warning:
            self.log(f"*** WARNING: {warning}")
        self.log.flush()

    def save_extra(self, cp: int) -> None:
        """One extra-output record (-toutx) of the state now, labelled with PART number ``cp``."""
        sim, fl = self.sim, self.sim.floatings
        self.writer.extra_record(cp, sim.time, sim.nstep, fl.float_info_part(cp) if fl is not None else None,
                                 sim.motion_ref_positions() if self.writer.motion_ref is not None else None)

    def close(self) -> None:
        """Write the extra records and gauge rows kept since the last PART (the end of the run, or
        an abort)."""
        if self.binx:
            self.writer.flush_extra()
        self.gauges.save(self.paths.dirout)

    def _part_stats(self, nct: int) -> dict:
        """The PART's statistics as Part_NNNN.bi4 and PartInfo store them (key order kept)."""
        sim, st, clock = self.sim, self.sim.state, self.clock
        npbin = int(sim.grid.beginb[sim.grid.ncell])
        stats = {"NpTotal": self.case.np}
        if sim.symplectic:
            stats["SymplecticDtPre"] = sim.dtpre
        nsteps = sim.nstep - clock.last_step
        tprev = self.rows[-1]["time"] if self.rows else 0.0
        dtmin, dtmax = clock.dt_range()
        stats.update(dtmean=(sim.time - tprev) / nsteps if nsteps else 0.0, dtmin=dtmin, dtmax=dtmax,
                     timesim=0.0, nct=nct, nctsize=sim.grid.ncell, npsim=st.np, npsize=len(st.idp),
                     npnormal=st.np, npsave=st.np, npnew=0, noutpos=sim.nout[1], noutrho=sim.nout[2],
                     noutmov=sim.nout[3], npbin=npbin, npbout=sim.npb - npbin, npf=st.np - sim.npb,
                     npbper=0, npfper=0, cpualloc=0)
        return stats

    def _write_part(self, cp: int, domain: tuple, stats: dict, out: tuple) -> None:
        """Part_NNNN.bi4 + PartInfo + PartOut (binx, info) and the VTK / CSV files of the PART."""
        sim, st = self.sim, self.sim.state
        n = st.np
        if self.writer is not None:
            self.writer.part(cp, sim.time, sim.nstep, len(out[0]), domain, stats, st.idp[:n].copy(),
                             st.pos[:n].copy(), st.vel[:n].copy(), st.rho[:n].copy())
            self.writer.part_out(cp, sim.time, *out)
        if self.partfiles is not None:
            self.partfiles.part(cp, st.idp[:n], st.pos[:n], st.vel[:n], st.rho[:n])
        if self.opts.svnormals and sim.mdbc:
            from solver.output import write_normals_vtk
            (self.paths.dirout / "vtks").mkdir(exist_ok=True)
            write_normals_vtk(self.paths.dirout / "vtks" / f"Normals_{cp:04d}.vtk", sim, 1.0)

    def _part_row(self, cp: int, now: float, nct: int, nout_part: int, stats: dict) -> dict:
        """The PART's row of RunPARTs.csv (counts since the last PART)."""
        sim, st, clock = self.sim, self.sim.state, self.clock
        dnout = {m: sim.nout[m] - clock.nout[m] for m in (1, 2, 3)}
        mem = sim.memory()[0] / 2 ** 20
        return dict(part=cp, time=sim.time, steps=sim.nstep - clock.last_step,
                    dtsmin=sim.dtstep.dtmodif - clock.dtmodif, partrun=now - clock.last_wall, npsave=st.np,
                    npsim=st.np, npout=nout_part, nct=nct, simrun=now - clock.sim_start, npb=sim.npb,
                    npf=st.np - sim.npb, noutpos=dnout[1], noutrho=dnout[2], noutmov=dnout[3],
                    dtmin=stats["dtmin"], dtmax=stats["dtmax"], mem=mem, npalloc=len(st.idp),
                    nctalloc=sim.grid.ncell)

    def _log_first_part(self, cp: int) -> None:
        """Run.out after the first PART: how many particles it stored, the PART table's head."""
        n = self.sim.state.np
        nbytes, narrays = self.sim.memory()
        # DualSPHysics gives the share of the particles in the simulation that the PART stores: all
        # of them here (no <outputparts> filter), also after -partbegin from a PART with fewer.
        self.log(f"Initial allocated memory in CPU: {nbytes:,} ({nbytes / 2 ** 20:.2f} MiB)  ({narrays} "
                 f"particle arrays, {nbytes / len(self.sim.state.idp):.1f} bytes per particle)",
                 f"Part_{cp:04d}  {n:>11,} (100.0%) particles successfully stored",
                 "", f"[Initialising simulation ({self.stamp.code})  {runlog.date_str()}]",
                 *runlog.TABLE_HEAD)

    def _log_part(self, cp: int, now: float, nout_part: int, stats: dict) -> None:
        """The PART's row of the Run.out table (with the estimated finish), exclusions and Dt range."""
        sim, row, rows = self.sim, self.rows[-1], self.rows
        simdt = sim.time - rows[-2]["time"]
        rate = row["partrun"] / simdt if simdt > 0 else 0.0
        total_rate = (now - self.clock.sim_start) / max(sim.time - rows[0]["time"], 1e-300)
        finish = _dt.datetime.now() + _dt.timedelta(seconds=max(self.tmax - sim.time, 0.0) * total_rate)
        self.log.part_row(cp, sim.time, sim.nstep, row["steps"], sim.state.np, row["nct"], rate, finish)
        if nout_part:
            self.log(f"  Particles out: {nout_part:,}  (total out: {sum(sim.nout.values()):,})  -  "
                     f"Current np: {sim.state.np:,}")
            if self.wrn_parts_out:
                self._warn_parts_out(nout_part)
        self.log(f"  Dt: mean {stats['dtmean']:.6g}  min {stats['dtmin']:.6g}  max {stats['dtmax']:.6g}  "
                 f"(DtMin adjustments {row['dtsmin']})")

    def _warn_parts_out(self, nout_part: int) -> None:
        """The excluded-particle warnings of 5.4 (JSph::SaveData, float32 thresholds): the share
        of the fluid excluded in this PART passes 1, 2, 5, 10, 20 ... %, or the share of all
        particles excluded so far passes 10, 20 ... %."""
        sim, f32 = self.sim, np.float32
        if self.wrn_part <= 100 and nout_part >= f32(self.case.nfluid) * (f32(self.wrn_part) / f32(100)):
            self.log(f"*** WARNING: More than {self.wrn_part}% of current fluid particles were excluded in "
                     f"one PART (t:{sim.time:g}, nstep:{sim.nstep})")
            self.wrn_part = {1: 2, 2: 5, 5: 10}.get(self.wrn_part, self.wrn_part + 10)
        total = sum(sim.nout.values())
        if self.wrn_total <= 100 and total >= f32(self.case.np) * (f32(self.wrn_total) / f32(100)):
            self.log(f"*** WARNING: More than {self.wrn_total}% of particles were excluded "
                     f"(t:{sim.time:g}, nstep:{sim.nstep})")
            self.wrn_total += 10

    def min_fluid_reached(self) -> bool:
        """MinFluidStop (JSphCpuSingle::Run): fewer fluid particles than NpfMinimum remain; says so
        in Run.out once."""
        sim = self.sim
        if sim.state.np - self.case.nb >= self.npf_min and sim.state.np:
            return False
        self.stopped = True
        self.log(f"*** WARNING: The minimum number of fluid particles ({self.npf_min:,}) was reached.")
        return True

    def _write_bodies(self, cp: int) -> None:
        """The PART's records of PartMotionRef and PartFloatInfo, and the extra records kept (binx)."""
        if not self.binx:
            return
        sim = self.sim
        if self.writer.motion_ref is not None:
            self.writer.motion_ref_part(cp, sim.time, sim.nstep, sim.motion_ref_positions())
        if sim.floatings is not None:
            self.writer.float_info(sim.floatings, cp)
        self.writer.flush_extra()

    def output_lines(self) -> list[str]:
        """Run.out's list of the files the run wrote, one line each on what it holds."""
        o, d, binx = self.opts, self.paths.ddata, self.binx
        floating = self.sim.floatings is not None
        every = f"(every {self.toutx:g} s)"
        listed = [
            (True, "Run.out", "Log file of the simulation."),
            (True, "Run.csv", "One line CSV file with execution parameters and run data."),
            (True, "RunPARTs.csv", "Saves extra information of simulated PARTs."),
            *((True, name, text) for name, text in self.cfg_files),
            (o.svdomainvtk, d + "Domain_????.vtk", "VTK file with the domain of the particles of each PART."),
            (self.sim.mdbc, "CfgInit_Normals.vtk",
             "Saves VTK file with initial normals (from boundary particles to boundary limit)."),
            (self.sim.mdbc, "CfgInit_NormalsGhost.vtk",
             "Saves VTK file with initial normals (from boundary particles to ghost node)."),
            (o.svnormals and self.sim.mdbc, "vtks/Normals_????.vtk",
             "Saves VTK file with the normals of the boundary particles (to the ghost node) of each PART."),
            (o.sv_info, d + "PartInfo.ibi4", "Binary file with execution information for each instant."),
            (binx, d + "PartOut_000.obi4", "Binary file with particles excluded during simulation."),
            (binx, d + "Part_????.bi4", "Binary file with particle data in different instants."),
            (binx, d + "Part_Head.ibi4", "Binary file with basic information of simulation data."),
            (o.sv_vtk, "vtks/PartVtk_????.vtk",
             "VTK file with particle data (Idp, Vel, Rho, Type) of each PART."),
            (o.sv_csv, d + "PartCsv_????.csv",
             "CSV file with particle data (Pos, Idp, Vel, Rho, Type) of each PART."),
            (binx and self.writer.motion_ref is not None, "data/PartMotionRef.ibi4",
             "Binary file with reference points of moving and floating bodies."),
            (binx and floating, "data/PartFloatInfo.ibi4",
             "Binary file with floating body data for each PART."),
            (self.extra, "data/PartMotionRef2.ibi4",
             f"Extra binary file with reference points of moving and floating bodies {every}."),
            (self.extra and floating, "data/PartFloatInfo2.ibi4",
             f"Extra binary file with floating data {every}.")]
        return ([f"- {name:.<27}: {text}" for on, name, text in listed if on]
                + [f"- {name + ':':<27} gauge measurements (time and values, one row per output)."
                   for name in self.gauges.files()])


# -- the run, phase by phase -----------------------------------------------------------------------
def run(opts: RunOptions) -> int:
    """Execute one run: load -> configure -> compile -> loop (step, gauges, record) -> summary.

    Returns the exit code 0; bad input raises DsphError, and an aborted run its SimulationAbort
    after the summary (the last good PART written is kept).
    """
    paths = RunPaths.from_options(opts)
    stamp = RunStamp.now()
    log = start_log(paths, stamp)
    loaded = load(opts, paths, log)
    sim = configure(opts, paths, loaded, log)
    gauges = start_gauges(loaded.case, sim, paths.xml, opts.gaugeforce, log)
    compile_s = sim.compile()
    log(f"Compile (numba JIT or cache load) and first division: {compile_s:.3f} s")
    gauges.measure(sim, sim.time, first=True)
    cfg_files, warnings = cfgvtk.write_run_config(paths.dirout, sim, loaded.head.case_pos_min,
                                                  loaded.head.case_pos_max, gauges)
    log(*[f"*** WARNING: {w}" for w in warnings])
    rec = Recorder(opts, paths, stamp, loaded, sim, gauges, log, cfg_files)
    aborted = loop(sim, rec, gauges, float(loaded.params["TimeOut"]), opts)
    summary(opts, paths, stamp, rec, rec.clock.times(stamp.t0, compile_s), aborted)
    if aborted is not None:
        raise aborted
    return 0


def start_log(paths: RunPaths, stamp: RunStamp) -> runlog.RunLog:
    """Open Run.out with its banner: the program, the start date, the input and output paths."""
    log = runlog.RunLog(paths.dirout / "Run.out")
    log(APP_NAME, "=" * len(APP_NAME), f"[Initialising pydsph solver  {stamp.date}]",
        f'XmlFile="{paths.xml}"', f'OutputDir="{paths.dirout}"', f'OutputDataDir="{paths.dirdata}"')
    return log


def load(opts: RunOptions, paths: RunPaths, log: runlog.RunLog) -> LoadedCase:
    """Read Case.xml (parameters: XML < command line) and the starting particles (Case.bi4, or the
    -partbegin PART); refuse unsupported features and a Case.bi4 that does not match the XML."""
    xml = str(paths.xml)
    zone0 = Path(str(paths.case) + "_vres00.bi4")
    if zone0.is_file():  # 5.4 then runs the case's variable-resolution zones (VRes mode)
        raise DsphError("not supported yet (supported: a single-resolution case, Case.xml + Case.bi4)",
                        file=zone0, element="vres (variable-resolution zones)")
    case = read_casexml(paths.xml)
    if case.vres is not None:  # one zone of a VRes case: it runs only together with the others
        raise DsphError("not supported yet (supported: a single-resolution case without <vres>)",
                        file=xml, line=case.vres.sourceline, element="execution/vres")
    if case.app:
        log(f"XML-App: {case.app}")
    if case.nfluid == 0:  # GenCase writes such a case as geometry only, with B = 0
        raise DsphError("the case has no fluid particles: nothing to simulate", file=xml, element="particles")
    if case.properties is not None:  # material values for DEM / Chrono, which pydsph does not run
        raise DsphError("not supported yet (supported: a case without material properties)", file=xml,
                        line=case.properties.sourceline, element="particles/properties")
    params = case.resolved_parameters(opts.overrides)
    _check_supported(params, case, xml)
    damping = read_damping(case.special, xml, case.constants)
    toutx = _time_out_extra(params, opts, xml)
    particles = read_case_bi4(paths.bi4) if opts.partbegin is None else _restart_particles(opts, case)
    head = particles.head
    if (head.case_np, head.case_nfixed, head.case_nmoving, head.case_nfloat, head.case_nfluid) != (
            case.np, case.nfixed, case.nmoving, case.nfloat, case.nfluid):
        raise DsphError("Particle number does not match the case XML", file=particles.source,
                        element="CaseNp")
    normals = None
    if int(params["Boundary"]) == 2:
        case_bi4 = read_case_bi4(paths.bi4) if opts.partbegin is not None else particles
        normals = _mdbc_normals(case_bi4, case, paths.bi4, opts.partbegin is not None)
    warnings = prm.load_warnings(case.parameter_values())
    if warnings:
        log("", *[f"*** WARNING: {w}" for w in warnings])
    return LoadedCase(case, params, toutx, particles, head, damping, normals)


def _restart_file(opts: RunOptions, name: str) -> Path:
    """A file of the -partbegin folder, which must exist."""
    path = opts.partbegin_dir / name
    if not path.is_file():
        raise DsphError(f"not found (a restart from PART {opts.partbegin} reads it from the run's data "
                        "folder)", file=path, element="-partbegin")
    return path


def _restart_particles(opts: RunOptions, case: CaseXml) -> PartData:
    """The particles of the -partbegin PART (JPartsLoad4::LoadParticles, JSph::RestartCheckData):
    the run's Part_Head.ibi4 must list the case's Mk blocks (type, mk, mktype, count); the PART
    holds every boundary particle (fixed, moving, floating: one leaving ends a run) and the fluid
    particles not excluded before it, each id once."""
    head_file = _restart_file(opts, "Part_Head.ibi4")
    blocks = read_part_head(head_file).blocks
    if [(b.kind, b.mk, b.mktype, b.count) for b in blocks] != [
            (b.kind, b.mk, b.mktype, b.count) for b in case.blocks]:
        raise DsphError("the Mk blocks (type, mk, mktype, count) do not match the case XML", file=head_file,
                        element="MkBlocks")
    part_file = _restart_file(opts, f"Part_{opts.partbegin:04d}.bi4")
    part = read_part(part_file, blocks)
    idp = part.idp.astype(np.int64)
    if len(idp) and (idp.max() >= case.np or len(np.unique(idp)) != len(idp)):
        raise DsphError(f"particle ids must be distinct and below CaseNp={case.np}", file=part_file,
                        element="Idp")
    nbound = int(np.count_nonzero(idp < case.nb))
    if nbound != case.nb:
        raise DsphError(f"{case.nb - nbound} of the {case.nb} boundary particles (fixed, moving, floating) "
                        "are missing", file=part_file, element="Idp")
    return part


def configure(opts: RunOptions, paths: RunPaths, loaded: LoadedCase, log: runlog.RunLog) -> Simulation:
    """The derived constants and domain (RunConfig, -cfl), the forced motion, the floating bodies
    (-ftpause included) and the Simulation, continuing the PART's state with -partbegin
    (:func:`_restart_state`); Run.out lists the configuration."""
    case, params = loaded.case, loaded.params
    cfg = RunConfig.build(case, params, loaded.head.case_pos_min, loaded.head.case_pos_max)
    if opts.cfl is not None:
        cfg.cfl = opts.cfl
    motion = None
    if case.nmoving:
        from solver.motion import MotionSystem
        motion = MotionSystem.from_case(case)
    floatings = None
    if case.nfloat:
        from solver.floating import FloatingSystem
        floatings = FloatingSystem.from_case(case, params)
    sim = Simulation(case, loaded.particles, cfg, motion, floatings, loaded.damping, loaded.normals)
    if opts.partbegin is not None:
        _restart_state(opts, loaded.particles, sim)
    log(*_configuration_lines(opts, paths, loaded, sim))
    if sim.mdbc:
        from solver.output import write_normals_vtk
        for name, scale in (("CfgInit_Normals.vtk", 0.5), ("CfgInit_NormalsGhost.vtk", 1.0)):
            write_normals_vtk(paths.dirout / name, sim, scale)
    return sim


def _restart_state(opts: RunOptions, part: PartData, sim: Simulation) -> None:
    """Continue from the -partbegin PART as DualSPHysics 5.4 (JSph::InitRun, InitFloatingsRestart):
    the step count restarts at 0; the time is the PART's, or 0 with first PART 0, the forced motion
    then running at the PART's time on (TimeMod); Symplectic takes SymplecticDtPre from the PART;
    Verlet starts as a new run (v^{n-1} = v^n, its step counter at 0, JSphCpu::InitRunCpu); the
    floating bodies continue from their record of that PART in PartFloatInfo.ibi4."""
    t_part = float(part.time)
    sim.time = t_part if opts.partbegin_first else 0.0
    sim.motion_time_offset = 0.0 if opts.partbegin_first else t_part
    sim.nstep = 0
    dtpre = float(part.values.stats.get("SymplecticDtPre", 0.0))
    if sim.symplectic and dtpre:
        sim.dtpre = dtpre
    if sim.floatings is not None:
        path = _restart_file(opts, "PartFloatInfo.ibi4")
        sim.floatings.restore(read_float_info(path), opts.partbegin, sim.time, str(path))


def _configuration_lines(opts: RunOptions, paths: RunPaths, loaded: LoadedCase, sim: Simulation) -> list[str]:
    """Run.out's configuration: domain, names, parameters, case counts, derived constants, cells,
    threads, the particle summary and the floating bodies."""
    case, cfg = loaded.case, sim.cfg
    klines = KernelConstants.compute(cfg.h, 3 if cfg.dim3 else 2).runout_lines(sim.kernel)
    restart = [] if opts.partbegin is None else [
        f"PartBegin={opts.partbegin}", f'PartBeginDir="{opts.partbegin_dir}"',
        f"PartBeginFirst={opts.partbegin_first}", f"Loaded particles: {sim.state.np:,}"]
    return [*restart, f"MapRealPos(border)={_fmt3(cfg.border_min)}-{_fmt3(cfg.border_max)}",
            f"MapRealPos(final)={_fmt3(cfg.mapmin)}-{_fmt3(cfg.mapmax)}",
            f"**{'3D' if cfg.dim3 else '2D'}-Simulation parameters:", f'CaseName="{paths.case.name}"',
            f'RunName="{opts.runname or paths.case.name}"',
            *_parameter_lines(opts, case, loaded.params, klines),
            f"CaseNp={case.np:,}", f"CaseNbound={case.nb:,}", f"CaseNfixed={case.nfixed:,}",
            f"CaseNmoving={case.nmoving:,}", f"CaseNfloat={case.nfloat:,}", f"CaseNfluid={case.nfluid:,}",
            f'PeriodicActive="{cfg.periodic.label if cfg.periodic is not None else "None"}"',
            *cfg.derived_lines(), 'CellMode="Full"',
            f"MapCells=({sim.grid.ncx},{sim.grid.ncy},{sim.grid.ncz})  ({sim.grid.ncell:,} cells)",
            *_normals_lines(loaded),
            f'RunMode="pydsph numba - OpenMP-like prange (Threads:{numba.get_num_threads()})"', "",
            *_summary_lines(case), "", *_floating_lines(sim.floatings, cfg.dim3, cfg.dp),
            *damping_lines(sim.damping)]


def _normals_lines(loaded: LoadedCase) -> list[str]:
    """mDBC: 5.4's warning on the fixed and moving boundary particles without a normal (they stay
    DBC particles: no ghost node, their density from the continuity equation only)."""
    if loaded.normals is None:
        return []
    from solver.mdbc import count_missing
    npb = loaded.case.npb
    nerr = count_missing(loaded.normals[:npb])
    lines = [f"*** WARNING: There are {nerr} of {npb} fixed or moving boundary particles without normal data."
             ] if nerr else []
    ftnor = loaded.normals[npb:]
    if ftnor.any():
        # normals on floating bodies (5.4's UseNormalsFt); pydsph has no Chrono collisions
        nerrft = count_missing(ftnor)
        if nerrft:
            lines.append(f"*** WARNING: There are {nerrft} of {len(ftnor)} floating particles without normal "
                         "data.")
        lines.append("*** WARNING: When mDBC is applied to floating bodies, their collisions should be "
                     "solved using Chrono (RigidAlgorithm=3).")
    return lines


def _parameter_lines(opts: RunOptions, case: CaseXml, params: dict, kernel_lines: list[str]) -> list[str]:
    """The execution parameters as Run.out lists them, the kernel's constants after ``Kernel=`` and
    what the extra output writes after ``TimePartExtra=``."""
    out = []
    for line in prm.format_runout(params, len(case.blocks_of("floating")), case_nfluid=case.nfluid):
        out.append(line)
        if line.startswith("Kernel="):
            out += kernel_lines
        if line.startswith("TimePartExtra="):
            if not (case.nfloat or case.nmoving):
                out.append("  (no moving or floating bodies: the extra output writes nothing)")
            elif not opts.sv_binx:
                out.append("  (binx output off: the extra output writes nothing)")
            else:
                out.append("  (extra output: data/" + ", data/".join(
                    (["PartFloatInfo2.ibi4"] if case.nfloat else []) + ["PartMotionRef2.ibi4"]) + ")")
    return out


def start_gauges(case: CaseXml, sim: Simulation, xml_file: Path, force_mode: str, log: runlog.RunLog
                 ) -> GaugeSystem:
    """The gauges of Case.xml (bad ones refused before the compilation), listed in Run.out with
    their timing, the force gauges' definition (``-gaugeforce``) and the warnings."""
    gauges = GaugeSystem(case.special, case, sim.cfg, str(xml_file), force_mode)
    for g in gauges.gauges:
        tm = g.timing
        log(f"Gauge '{g.name}': {g.kind}  compute {tm.cstart:g}-{tm.cend:g} dt:{tm.computedt:g}  "
            f"output {'on' if tm.output else 'off'} {tm.ostart:g}-{tm.oend:g} dt:{tm.outputdt:g}")
        if g.kind == "force":
            log(f"  force: -gaugeforce:{force_mode} ({FORCE_MODES[force_mode]})")
    for w in gauges.warnings:
        log(f"*** WARNING: {w}")
    return gauges


def loop(sim: Simulation, rec: Recorder, gauges: GaugeSystem, tout: float, opts: RunOptions
         ) -> SimulationAbort | None:
    """The first PART, then steps until TimeMax (or -nsteps): in each step the gauges (before the
    motion and the division, :meth:`Simulation.step`), then an extra record and a PART when due.
    Returns the SimulationAbort that stopped the run, or None."""
    nsteps = opts.nsteps
    cpart = int(opts.partbegin_first or 0)
    rec.start(cpart)
    times = OutputTimes.after(sim.time, tout, rec.toutx, rec.extra)
    # The floatings keep their record (forces summed also during FtPause, step number) at both
    # output times: Simulation.run_floatings compares the step end with sim.tnext.
    sim.tnext = times.next
    with _progress(rec.log, rec.tmax) as progress:
        try:
            while sim.time < rec.tmax and (nsteps is None or sim.nstep < nsteps):
                sim.step(lambda t: gauges.measure(sim, t))
                rec.step_done()
                progress(sim.time)
                if sim.time >= times.textra:
                    rec.save_extra(cpart + 1)
                    times.extra_saved(sim.time)
                stop = rec.min_fluid_reached()
                if sim.time >= times.tpart or (nsteps is not None and sim.nstep >= nsteps) or stop:
                    cpart += 1
                    rec.save_part(cpart)
                    times.part_saved(sim.time)
                if stop:
                    break
                sim.tnext = times.next
        except SimulationAbort as e:
            return e
        finally:
            rec.close()
    return None


@contextmanager
def _progress(log: runlog.RunLog, tmax: float):
    """A progress bar of simulated time on an interactive terminal (Run.out's lines print above
    it); yields the function that moves it to a time."""
    if not runlog.is_terminal():
        yield lambda t: None
        return
    from tqdm import tqdm
    bar = tqdm(total=tmax, unit="s(sim)",
               bar_format="{l_bar}{bar}| {n:.4f}/{total:.4f} s [{elapsed}<{remaining}]")
    log.bar = bar
    try:
        yield lambda t: bar.update(min(t, tmax) - bar.n)
    finally:
        bar.close()
        log.bar = None


def summary(opts: RunOptions, paths: RunPaths, stamp: RunStamp, rec: Recorder, times: RunTimes,
            aborted: SimulationAbort | None) -> None:
    """The end of Run.out (how the run ended, its totals, the files it wrote), RunPARTs.csv and
    Run.csv (-svres)."""
    log = rec.log
    how = "aborted" if aborted else ("INTERRUPTED" if rec.stopped else "finished")
    log("", f"[Simulation {how}  {runlog.date_str()}]")
    if aborted:
        log(f"*** ABORTED: {aborted.oneline()}", "    (the last good PART written is kept)")
    log(*_totals_lines(rec, times), "", "[Output files]", *rec.output_lines(), "",
        f"Finished execution (code={1 if aborted else 0}).")
    log.flush()
    runlog.write_run_parts(paths.dirout / "RunPARTs.csv", rec.rows)
    if opts.svres:
        runlog.write_run_csv(paths.dirout / "Run.csv", _run_csv_values(opts, paths, stamp, rec, times))


def _totals_lines(rec: Recorder, times: RunTimes) -> list[str]:
    """Run.out's closing figures: particles, exclusions, run times and rates, steps, PARTs, cells."""
    sim, case, t = rec.sim, rec.case, times
    mem = sim.memory()[0]
    pss = rec.np_start * max(sim.nstep - rec.clock.first_step, 1) / max(t.simulation, 1e-9)
    return [f"Particles of simulation (initial): {case.np:,}",
            f"DTs adjusted to DtMin............: {sim.dtstep.dtmodif:,}",
            f"Excluded particles...............: {sum(sim.nout.values()):,}",
            f"Total Runtime....................: {t.total:f} sec.",
            f"Compile/cache-load time..........: {t.compile:f} sec. (not in the simulation runtime)",
            f"Simulation Runtime...............: {t.simulation:f} sec.",
            f"Simulation CPU time (all threads): {t.cpu:f} sec. (load of a shared machine shows here)",
            *([f"CF-PreMDBC.......................: {sim.mdbc_time:f} sec. (mDBC corrections, in the "
               "simulation runtime)"] if sim.mdbc else []),
            f"Runtime per physical second......: {t.simulation / max(sim.time, 1e-300):f} sec.",
            f"Steps per second.................: {sim.nstep / max(t.simulation, 1e-9):f}",
            f"Particle-steps per second........: {pss:,.0f}",
            f"Steps of simulation..............: {sim.nstep:,}",
            f"PART files.......................: {len(rec.rows)}",
            f"Maximum number of particles......: {rec.np_start:,}",
            f"Maximum number of cells..........: {rec.clock.maxcells:,}",
            f"CPU Memory.......................: {mem:,} ({mem / 2 ** 20:.2f} MiB)",
            f"CPU Memory per particle..........: {mem / len(sim.state.idp):.1f} bytes"]


def _run_csv_values(opts: RunOptions, paths: RunPaths, stamp: RunStamp, rec: Recorder, times: RunTimes
                    ) -> list[str]:
    """Run.csv's data row (columns of ``runlog.RUN_CSV_HEADER``)."""
    sim, case, cfg, t = rec.sim, rec.case, rec.sim.cfg, times
    p = cfg.params
    bound = (f"mDBC({prm.PARAMETERS['SlipMode'].choices[int(p['SlipMode'])]}"
             f"{' - Corrector' if sim.slip else ''})" if sim.mdbc else "DBC")
    conf = (f"{paths.case.name} - {'3D' if cfg.dim3 else '2D'} - {bound} - "
            f"{'Symplectic' if sim.symplectic else 'Verlet - (%d)' % int(p['VerletSteps'])} - "
            f"{'Wendland' if sim.kernel == 2 else 'Cubic'} - "
            f"Visco_{prm.PARAMETERS['ViscoTreatment'].choices[sim.visco_kind]}"
            f"({float(p['Visco']):g}b{float(p['ViscoBoundFactor']):g})"
            + (f" - DDT{sim.ddt}({float(p['DensityDTvalue']):g})" if sim.ddt else "")
            + f" - RhopOut({float(p['RhopOutMin']):g}-{float(p['RhopOutMax']):g})")
    return [opts.runname or paths.case.name, f"{stamp.code}-{APP_NAME}", stamp.date, f"{case.np:,}",
            f"{t.simulation:f}", f"{t.simulation / max(sim.time, 1e-300):f}", f"{t.total:f}", "0", "0", "0",
            f"{sim.nstep:,}", "", f"{sim.time:f}", str(len(rec.rows)), f"{sum(sim.nout.values()):,}",
            f"{case.np:,}", f"{rec.clock.maxcells:,}", "CPU",
            f"CellsFull - Pos-Double - numba(Threads:{numba.get_num_threads()})", conf, f"{case.nb:,}",
            f"{case.nfixed:,}", f"{cfg.dp:f}", f"{cfg.h:f}", f"{sim.nout[2]:,}", f"{sim.nout[3]:,}",
            f"{t.compile:f}"]
