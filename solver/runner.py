"""One solver run from the command line: load, run, record (the ``dualsphysics`` program).

Phases: load Case.xml + Case.bi4 and resolve parameters (XML < command line) -> configure
(derived constants, domain, kernels compiled or loaded from the numba cache, timed apart) ->
initial cell division and Part_0000 -> steps until TimeMax (or -nsteps), a PART at the first step
end past each TimeOut multiple (and, with TimeOutExtra >= 0 and moving or floating bodies, an
extra record at the first step end past each TimeOutExtra multiple) -> summary, Run.csv,
RunPARTs.csv.
"""
from __future__ import annotations

import datetime as _dt
import math
import random
import string
import time as _time
from pathlib import Path

import numba
import numpy as np

from dsph import parameters as prm
from dsph.casexml import read_casexml
from dsph.errors import DsphError
from dsph.files import read_case_bi4, read_part
from dsph.kernels import KernelConstants
from solver import runlog
from solver.config import RunConfig
from solver.gauges import GaugeSystem
from solver.options import RunOptions
from solver.output import APP_NAME, DataWriter, PartFilesWriter
from solver.simulation import Simulation, SimulationAbort

def _check_supported(params: dict, case, file: str) -> None:
    """Refuse, with one clear line, the features this solver does not implement yet."""
    if int(params["Shifting"]) == 4:
        raise DsphError("advanced shifting (Shifting=4, fulladv) is not supported by pydsph yet "
                        "(use nobound, nofixed or full)", file=file, element='parameter key="Shifting"')
    periodic = any(k.endswith("Periodic") or "PeriodicInc" in k for k in params)
    if periodic and case.nfloat:
        raise DsphError("periodic boundaries with floating bodies are not supported by pydsph yet",
                        file=file, element="floating")
    if str(params.get("DtFixedFile", "NONE")).upper() != "NONE":
        raise DsphError("DtFixedFile is not supported yet", file=file, element='parameter key="DtFixedFile"')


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
    mass from the rasterised particles, not from the drawn shape), under the particle summary."""
    if floatings is None:
        return []
    per = "" if dim3 else "/m"
    vol = "dp^3" if dim3 else "dp^2"
    out = [f"Floating bodies (as used; {'3D' if dim3 else '2D: per metre of span'}):"]
    for b in floatings.bodies:
        rho = b.mass / (b.count * dp ** (3 if dim3 else 2))
        last = b.begin + b.count - 1
        out += [f"  Body mk={b.mk} (mkbound={b.mkbound}): {b.count:,} particles  id:({b.begin}-{last})",
                f"    Massbody....: {b.mass:g} kg{per}  (= {b.count} x {vol} x {rho:g} kg/m^3)",
                f"    Masspart....: {b.massp:g} kg{per}  (in the SPH sums; massbody/particles = "
                f"{b.mass / b.count:g})",
                f"    Center......: {_fmt3(b.center)} m",
                "    Inertia.....: (" + ",".join(_fmt3(r) for r in b.inertia) + f") kg m^2{per}"]
    return out + [""]


def _fmt3(v) -> str:
    return "(" + ",".join(f"{float(x):g}" for x in v) + ")"


def run(opts: RunOptions) -> int:
    """Execute one run; returns the exit code (DsphError for bad input or an aborted run)."""
    if opts.case is None:
        raise DsphError("no case given: dualsphysics <case> [<dirout>] [options]", element="command line")
    case_path = Path(opts.case)
    xml_file = Path(str(case_path) + ".xml")
    bi4_file = Path(str(case_path) + ".bi4")
    dirout = Path(opts.dirout) if opts.dirout is not None else case_path.parent
    dirout.mkdir(parents=True, exist_ok=True)
    dirdata = dirout if opts.dirdataout in (".", "") else dirout / opts.dirdataout
    t_start = _time.perf_counter()
    run_code = "".join(random.choice(string.ascii_lowercase + string.digits) for _ in range(8))
    date0 = runlog.date_str()
    log = runlog.RunLog(dirout / "Run.out")
    log(APP_NAME, "=" * len(APP_NAME), f"[Initialising pydsph solver  {date0}]",
        f'XmlFile="{xml_file}"', f'OutputDir="{dirout}"', f'OutputDataDir="{dirdata}"')

    case = read_casexml(xml_file)
    if case.app:
        log(f"XML-App: {case.app}")
    params = case.resolved_parameters(opts.overrides)
    _check_supported(params, case, str(xml_file))
    toutx = _time_out_extra(params, opts, str(xml_file))
    if opts.partbegin is not None:
        particles = read_part(opts.partbegin_dir / f"Part_{opts.partbegin:04d}.bi4")
        head = read_case_bi4(bi4_file).head
    else:
        particles = read_case_bi4(bi4_file)
        head = particles.head
    if (head.case_np, head.case_nfixed, head.case_nmoving, head.case_nfloat, head.case_nfluid) != (
            case.np, case.nfixed, case.nmoving, case.nfloat, case.nfluid):
        raise DsphError("Particle number does not match the case XML", file=str(bi4_file), element="CaseNp")
    cfg = RunConfig.build(case, params, head.case_pos_min, head.case_pos_max)
    if opts.cfl is not None:
        cfg.cfl = opts.cfl
    motion = None
    if case.nmoving:
        from solver.motion import MotionSystem
        motion = MotionSystem.from_case(case)
    floatings = None
    if case.nfloat:
        from solver.floating import FloatingSystem
        floatings = FloatingSystem.from_case(case, params)   # -ftpause included
    sim = Simulation(case, particles, cfg, motion, floatings)
    if opts.partbegin is not None:
        sim.time = float(particles.time)
        sim.nstep = int(particles.step)
        sim.dtpre = float(particles.values.stats.get("SymplecticDtPre", cfg.dtini))

    log(f"MapRealPos(border)={_fmt3(cfg.border_min)}-{_fmt3(cfg.border_max)}",
        f"MapRealPos(final)={_fmt3(cfg.mapmin)}-{_fmt3(cfg.mapmax)}",
        f"**{'3D' if cfg.dim3 else '2D'}-Simulation parameters:", f'CaseName="{case_path.name}"',
        f'RunName="{opts.runname or case_path.name}"')
    klines = KernelConstants.compute(cfg.h, 3 if cfg.dim3 else 2).runout_lines(sim.kernel)
    for line in prm.format_runout(params, len(case.blocks_of("floating"))):
        log(line)
        if line.startswith("Kernel="):
            log(*klines)
        if line.startswith("TimePartExtra="):
            if not (case.nfloat or case.nmoving):
                log("  (no moving or floating bodies: the extra output writes nothing)")
            elif not opts.sv_binx:
                log("  (binx output off: the extra output writes nothing)")
            else:
                log("  (extra output: data/" + ", data/".join(
                    (["PartFloatInfo2.ibi4"] if case.nfloat else []) + ["PartMotionRef2.ibi4"]) + ")")
    log(f"CaseNp={case.np:,}", f"CaseNbound={case.nb:,}", f"CaseNfixed={case.nfixed:,}",
        f"CaseNmoving={case.nmoving:,}", f"CaseNfloat={case.nfloat:,}", f"CaseNfluid={case.nfluid:,}",
        f'PeriodicActive="{cfg.periodic.label if cfg.periodic is not None else "None"}"',
        *cfg.derived_lines(), 'CellMode="Full"',
        f"MapCells=({sim.grid.ncx},{sim.grid.ncy},{sim.grid.ncz})  ({sim.grid.ncells:,} cells)",
        f'RunMode="pydsph numba - OpenMP-like prange (Threads:{numba.get_num_threads()})"', "",
        *_summary_lines(case), "", *_floating_lines(floatings, cfg.dim3, cfg.dp))

    compile_s = sim.compile()
    log(f"Compile (numba JIT or cache load) and first division: {compile_s:.3f} s")
    gauges = GaugeSystem(case.special, case, cfg, str(xml_file))
    for g in gauges.gauges:
        tm = g.timing
        log(f"Gauge '{g.name}': {g.kind}  compute {tm.cstart:g}-{tm.cend:g} dt:{tm.computedt:g}  "
            f"output {'on' if tm.output else 'off'} {tm.ostart:g}-{tm.oend:g} dt:{tm.outputdt:g}")
    for w in gauges.warnings:
        log(f"*** WARNING: {w}")
    gauges.measure(sim, first=True)
    tmax = float(params["TimeMax"])
    tout = float(params["TimeOut"])
    # -sv: binx (Part bi4 + the body files) and info (PartInfo) through DataWriter; vtk/csv apart.
    writer = DataWriter(dirdata, case, cfg, case_path.name, run_code, date0, head.case_pos_min,
                        head.case_pos_max, binx=opts.sv_binx, info=opts.sv_info) \
        if opts.sv_binx or opts.sv_info else None
    binx = writer is not None and writer.binx
    partfiles = PartFilesWriter(dirout, dirdata, case, vtk=opts.sv_vtk, csv=opts.sv_csv) \
        if opts.sv_vtk or opts.sv_csv else None
    parts_rows: list[dict] = []
    cpart = int(opts.partbegin or 0)
    state = {"last_wall": _time.perf_counter(), "last_step": sim.nstep, "dts": [], "dtmodif": 0,
             "sim_start": _time.perf_counter(), "nout": dict(sim.nout), "maxcells": 0,
             "first_step": sim.nstep, "cpu_start": _time.process_time()}

    def save_part(cp: int) -> None:
        st = sim.state
        now = _time.perf_counter()
        lo, hi, nct = sim.domain_box()
        state["maxcells"] = max(state["maxcells"], nct)
        out = sim.excluded.take()
        nout_part = len(out[0])
        dts = state["dts"]
        npbin = int(sim.grid.beginb[sim.grid.ncells])
        stats = {"NpTotal": case.np}
        if sim.symplectic:
            stats["SymplecticDtPre"] = sim.dtpre
        nsteps_part = sim.nstep - state["last_step"]
        stats.update(dtmean=(sim.time - (parts_rows[-1]["time"] if parts_rows else 0.0)) / nsteps_part
                     if nsteps_part else 0.0, dtmin=min(dts) if dts else 0.0, dtmax=max(dts) if dts else 0.0,
                     timesim=0.0, nct=nct, nctsize=sim.grid.ncells, npsim=st.np, npsize=len(st.idp),
                     npnormal=st.np, npsave=st.np, npnew=0, noutpos=sim.nout[1], noutrho=sim.nout[2],
                     noutmov=sim.nout[3], npbin=npbin, npbout=sim.npb - npbin, npf=st.np - sim.npb,
                     npbper=0, npfper=0, cpualloc=0)
        if writer is not None:
            n = st.np
            writer.part(cp, sim.time, sim.nstep, nout_part, (lo, hi), stats, st.idp[:n].copy(),
                        st.pos[:n].copy(), st.vel[:n].copy(), st.rho[:n].copy())
            writer.part_out(cp, sim.time, *out)
        if partfiles is not None:
            n = st.np
            partfiles.part(cp, st.idp[:n], st.pos[:n], st.vel[:n], st.rho[:n])
        partrun = now - state["last_wall"]
        dnout = {m: sim.nout[m] - state["nout"][m] for m in (1, 2, 3)}
        parts_rows.append(dict(part=cp, time=sim.time, steps=nsteps_part, dtsmin=sim.dtstep.dtmodif
                               - state["dtmodif"], partrun=partrun, npsave=st.np, npsim=st.np,
                               npout=nout_part, nct=nct, simrun=now - state["sim_start"], npb=sim.npb,
                               npf=st.np - sim.npb, noutpos=dnout[1], noutrho=dnout[2], noutmov=dnout[3],
                               dtmin=stats["dtmin"], dtmax=stats["dtmax"],
                               mem=sum(a.nbytes for a in vars(st).values() if isinstance(a, np.ndarray))
                               / 2 ** 20, npalloc=len(st.idp), nctalloc=sim.grid.ncells))
        if cp == 0 or opts.partbegin == cp:
            log(f"Part_{cp:04d}  {st.np:>11,} ({100.0 * st.np / case.np:.1f}%) particles successfully stored",
                "", f"[Initialising simulation ({run_code})  {runlog.date_str()}]", *runlog.TABLE_HEAD)
        else:
            simdt = sim.time - parts_rows[-2]["time"]
            rate = partrun / simdt if simdt > 0 else 0.0
            elapsed = now - state["sim_start"]
            total_rate = elapsed / max(sim.time - (parts_rows[0]["time"]), 1e-300)
            finish = _dt.datetime.now() + _dt.timedelta(seconds=max(tmax - sim.time, 0.0) * total_rate)
            log.part_row(cp, sim.time, sim.nstep, nsteps_part, st.np, nct, rate, finish)
            if nout_part:
                log(f"  Particles out: {nout_part:,}  (total out: {sum(sim.nout.values()):,})  -  "
                    f"Current np: {st.np:,}")
            log(f"  Dt: mean {stats['dtmean']:.6g}  min {stats['dtmin']:.6g}  max {stats['dtmax']:.6g}  "
                f"(DtMin adjustments {sim.dtstep.dtmodif - state['dtmodif']})")
        if binx and writer.motion_ref is not None:
            writer.motion_ref_part(cp, sim.time, sim.nstep, sim.motion_ref_positions())
        if binx and floatings is not None:
            writer.float_info(floatings, cp)
        if binx:
            writer.flush_extra()
        state.update(last_wall=now, last_step=sim.nstep, dts=[], dtmodif=sim.dtstep.dtmodif,
                     nout=dict(sim.nout))
        gauges.save(dirout)
        log.flush()

    def save_extra(cp: int) -> None:
        """One extra-output record (-toutx) of the state now, labelled with PART number cp."""
        writer.extra_record(cp, sim.time, sim.nstep,
                            floatings.float_info_part(cp) if floatings is not None else None,
                            sim.motion_ref_positions() if writer.motion_ref is not None else None)

    extra = binx and toutx >= 0 and (motion is not None or floatings is not None)
    if binx and (motion is not None or floatings is not None):
        writer.start_motion_ref(*sim.motion_ref_setup())
    if extra:
        writer.start_extra(toutx, floatings)
        save_extra(cpart)
    save_part(cpart)
    tnext = tout * (math.floor(sim.time / tout + 1e-9) + 1)
    tnextx = next_extra_time(sim.time, toutx) if extra else math.inf
    # The floatings keep their record (forces summed also during FtPause, step number) at both
    # output times: Simulation.run_floatings compares the step end with tnext.
    sim.tnext = min(tnext, tnextx)
    bar = None
    if runlog.is_terminal():
        from tqdm import tqdm
        bar = tqdm(total=tmax, unit="s(sim)",
                   bar_format="{l_bar}{bar}| {n:.4f}/{total:.4f} s [{elapsed}<{remaining}]")
        log.bar = bar
    aborted = None
    try:
        while sim.time < tmax and (opts.nsteps is None or sim.nstep < opts.nsteps):
            sim.step()
            state["dts"].append(sim.dtpre if sim.symplectic else sim.dt_stats[-1])
            gauges.measure(sim)
            if bar is not None:
                bar.update(min(sim.time, tmax) - bar.n)
            if sim.time >= tnextx:
                save_extra(cpart + 1)
                tnextx = next_extra_time(sim.time, toutx)
            if sim.time >= tnext or (opts.nsteps is not None and sim.nstep >= opts.nsteps):
                cpart += 1
                save_part(cpart)
                tnext = tout * (math.floor(sim.time / tout + 1e-9) + 1)
            sim.tnext = min(tnext, tnextx)
    except SimulationAbort as e:
        aborted = e
    finally:
        if bar is not None:
            bar.close()
            log.bar = None
        if binx:
            writer.flush_extra()       # records after the last PART (or before an abort)
    t_end = _time.perf_counter()
    sim_run = t_end - state["sim_start"]
    sim_cpu = _time.process_time() - state["cpu_start"]
    total = t_end - t_start
    log("", f"[Simulation {'aborted' if aborted else 'finished'}  {runlog.date_str()}]")
    if aborted:
        log(f"*** ABORTED: {aborted.oneline()}", "    (the last good PART written is kept)")
    pss = case.np * max(sim.nstep - state["first_step"], 1) / max(sim_run, 1e-9)
    log(f"Particles of simulation (initial): {case.np:,}",
        f"DTs adjusted to DtMin............: {sim.dtstep.dtmodif:,}",
        f"Excluded particles...............: {sum(sim.nout.values()):,}",
        f"Total Runtime....................: {total:f} sec.",
        f"Compile/cache-load time..........: {compile_s:f} sec. (not in the simulation runtime)",
        f"Simulation Runtime...............: {sim_run:f} sec.",
        f"Simulation CPU time (all threads): {sim_cpu:f} sec. (load of a shared machine shows here)",
        f"Runtime per physical second......: {sim_run / max(sim.time, 1e-300):f} sec.",
        f"Steps per second.................: {sim.nstep / max(sim_run, 1e-9):f}",
        f"Particle-steps per second........: {pss:,.0f}",
        f"Steps of simulation..............: {sim.nstep:,}",
        f"PART files.......................: {len(parts_rows)}",
        f"Maximum number of particles......: {case.np:,}",
        f"Maximum number of cells..........: {state['maxcells']:,}",
        "", "[Output files]",
        "- Run.out....................: Log file of the simulation.",
        "- Run.csv....................: One line CSV file with execution parameters and run data.",
        "- RunPARTs.csv...............: Saves extra information of simulated PARTs.")
    ddata = "" if dirdata == dirout else f"{opts.dirdataout.strip('/')}/"
    listed = [(opts.sv_info, ddata + "PartInfo.ibi4",
               "Binary file with execution information for each instant."),
              (binx, ddata + "PartOut_000.obi4", "Binary file with particles excluded during simulation."),
              (binx, ddata + "Part_????.bi4", "Binary file with particle data in different instants."),
              (binx, ddata + "Part_Head.ibi4", "Binary file with basic information of simulation data."),
              (opts.sv_vtk, "vtks/PartVtk_????.vtk", "VTK file with particle data (Idp, Vel, Rho, Type) "
               "of each PART."),
              (opts.sv_csv, ddata + "PartCsv_????.csv", "CSV file with particle data (Pos, Idp, Vel, Rho, "
               "Type) of each PART.")]
    log(*(f"- {name:.<27}: {text}" for on, name, text in listed if on))
    if binx and writer.motion_ref is not None:
        log("- data/PartMotionRef.ibi4....: Binary file with reference points of moving and floating bodies.")
    if binx and floatings is not None:
        log("- data/PartFloatInfo.ibi4....: Binary file with floating body data for each PART.")
    if extra:
        log("- data/PartMotionRef2.ibi4...: Extra binary file with reference points of moving and "
            f"floating bodies (every {toutx:g} s).")
        if floatings is not None:
            log(f"- data/PartFloatInfo2.ibi4...: Extra binary file with floating data (every {toutx:g} s).")
    for name in gauges.save(dirout):
        log(f"- {name + ':':<27} gauge measurements (time and values, one row per output).")
    log("", f"Finished execution (code={1 if aborted else 0}).")
    log.flush()
    runlog.write_run_parts(dirout / "RunPARTs.csv", parts_rows)
    if opts.svres:
        conf = (f"{case_path.name} - {'3D' if cfg.dim3 else '2D'} - DBC - "
                f"{'Symplectic' if sim.symplectic else 'Verlet - (%d)' % int(params['VerletSteps'])} - "
                f"{'Wendland' if sim.kernel == 2 else 'Cubic'} - "
                f"Visco_{prm.PARAMETERS['ViscoTreatment'].choices[sim.visco_kind]}"
                f"({float(params['Visco']):g}b{float(params['ViscoBoundFactor']):g})"
                + (f" - DDT{sim.ddt}({float(params['DensityDTvalue']):g})" if sim.ddt else "")
                + f" - RhopOut({float(params['RhopOutMin']):g}-{float(params['RhopOutMax']):g})")
        runlog.write_run_csv(dirout / "Run.csv", [
            opts.runname or case_path.name, f"{run_code}-{APP_NAME}", date0, f"{case.np:,}", f"{sim_run:f}",
            f"{sim_run / max(sim.time, 1e-300):f}", f"{total:f}", "0", "0", "0", f"{sim.nstep:,}", "",
            f"{sim.time:f}", str(len(parts_rows)), f"{sum(sim.nout.values()):,}", f"{case.np:,}",
            f"{state['maxcells']:,}", "CPU",
            f"CellsFull - Pos-Double - numba(Threads:{numba.get_num_threads()})",
            conf, f"{case.nb:,}", f"{case.nfixed:,}", f"{cfg.dp:f}", f"{cfg.h:f}", f"{sim.nout[2]:,}",
            f"{sim.nout[3]:,}", f"{compile_s:f}"])
    if aborted:
        raise aborted
    return 0
