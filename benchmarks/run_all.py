"""Solver speed benchmark: dam breaks at fixed step counts, 1 and 2 threads (``make bench``).

Physics as perf-reference.md (the DualSPHysics 5.4 CPU reference): Symplectic, Wendland,
artificial viscosity 0.01, DBC, Molteni DDT 0.1, CFL 0.2, coefh 1, coefsound 20, hydrostatic
initial density, single-layer walls; 2-D tank 4 x 3 m with a 1 x 2 m column (dp 0.01 / 0.005 /
0.0025: about 21 k, 82 k, 324 k particles) and a 3-D dam break of about 100 k particles.  Each
case is generated with ``gencase`` and run with ``dualsphysics -nsteps:N``; the solver's own
"Simulation Runtime" (compile time excluded, reported apart) gives particle-steps/s, and a
pair count on the initial state gives pair interactions/s (neighbours within 2h, both fluid passes
and the boundary pass, two interactions per symplectic step).

On a shared machine the wall-clock rates fall with the other load; the rate per CPU second
(process CPU time of the run, all threads) is printed too.

``perf3d`` and ``perf2d`` are perf-reference.md's 3-D dam break and 2-D dam break on the study's
settings, timed over the whole solver process at 2 threads, as DualSPHysics's figures for them.

Usage: ``python benchmarks/run_all.py [--cases 2d20k,2d80k,2d300k,3d100k,2d80k-ddt2,perf3d,perf2d]
[--threads 1,2] [--steps N] [--workdir DIR] [--profile]``.  The machine is shared: report the load
printed at the start.  ``--profile`` runs each solver call under cProfile and prints where the time goes (each
compiled kernel is one entry: the share of the force passes against sort, integration and output).
"""
from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

from dsph.files import read_part
from gencase.cli import main as gencase_main
from solver.cli import main as solver_main

CONSTANTS = """<constantsdef><lattice bound="1" fluid="1" /><gravity x="0" y="0" z="-9.81" />
 <rhop0 value="1000" /><rhopgradient value="2" /><hswl value="0" auto="true" /><gamma value="7" />
 <speedsystem value="0" auto="true" /><coefsound value="20" /><speedsound value="0" auto="true" />
 <coefh value="1.0" /><cflnumber value="0.2" /><h value="0" auto="true" /><b value="0" auto="true" />
 <massbound value="0" auto="true" /><massfluid value="0" auto="true" /></constantsdef>"""
PARAMS = """<parameters><parameter key="StepAlgorithm" value="2" /><parameter key="Kernel" value="2" />
 <parameter key="ViscoTreatment" value="1" /><parameter key="Visco" value="0.01" />
 <parameter key="ViscoBoundFactor" value="1" /><parameter key="DensityDT" value="1" />
 <parameter key="DensityDTvalue" value="0.1" /><parameter key="TimeMax" value="1" />
 <parameter key="TimeOut" value="1" /></parameters>"""


def dambreak_def(dp: float, dim3: bool) -> str:
    """GenCase definition of the benchmark dam break."""
    if dim3:
        tank, col, ymin, ymax = (1.6, 0.6, 0.6), (0.4, 0.6, 0.3), -0.05, 0.65
    else:
        tank, col, ymin, ymax = (4.0, 0.0, 3.0), (1.0, 0.0, 2.0), 0.0, 0.0
    ty = tank[1] if dim3 else 0.2
    py = 0.0 if dim3 else -0.1
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<case><casedef>{CONSTANTS}<mkconfig boundcount="240" fluidcount="9" />
<geometry><definition dp="{dp}"><pointref x="0" y="0" z="0" />
 <pointmin x="-0.05" y="{ymin}" z="-0.05" /><pointmax x="{tank[0] + 0.05}" y="{ymax}" z="{tank[2] + 0.05}" />
</definition><commands><mainlist><setdrawmode mode="full" />
 <setmkfluid mk="0" /><drawbox><boxfill>solid</boxfill><point x="0" y="{py}" z="0" />
 <size x="{col[0]}" y="{col[1] if dim3 else 0.2}" z="{col[2]}" /></drawbox>
 <setmkbound mk="0" /><drawbox><boxfill>bottom | left | right | front | back</boxfill>
 <point x="0" y="{py}" z="0" /><size x="{tank[0]}" y="{ty}" z="{tank[2]}" /></drawbox>
</mainlist></commands></geometry></casedef><execution>{PARAMS}</execution></case>
"""


#: name: (dp, 3-D, steps, extra solver options).  The 2-D step counts are those of the reference
#: runs in perf-reference.md (throughput falls as the dam break develops: compare the same window);
#: "2d80k-ddt2" is the same case with Fourtakas DDT (the study's setting; DualSPHysics 0.75 M/s on 1 thread).
CASES = {"2d20k": (0.01, False, 940, ()), "2d80k": (0.005, False, 374, ()),
         "2d300k": (0.0025, False, 185, ()), "3d100k": (0.0105, True, 40, ()),
         "2d80k-ddt2": (0.005, False, 374, ("-ddt:2",))}


#: DualSPHysics 5.4 CPU on the same cases, M particle-steps/s with 1 and 2 threads (perf-reference.md).
REFERENCE = {"2d20k": (0.98, 1.79), "2d80k": (0.98, 1.78), "2d300k": (1.01, 2.01), "2d80k-ddt2": (0.75, None)}

#: Whole-process cases (perf-reference.md, "3-D, and 2-D on the study's settings"): the Def file in
#: tests/data/cases, the steps, and DualSPHysics 5.4's particle-steps/s over its whole solver
#: process (start to exit, 2 threads).  Timed the same way: the console solver in a new process.
WHOLE = {"perf3d": ("PerfDamBreak3D_Def.xml", 60, 0.26), "perf2d": ("PerfDamBreak2D_Def.xml", 200, 0.77)}
CASE_DIR = Path(__file__).resolve().parents[1] / "tests" / "data" / "cases"


def count_pairs(pos: np.ndarray, ptype: np.ndarray, h: float, dim3: bool) -> int:
    """Pairs within 2h seen by the three passes (fluid-fluid, fluid-bound, bound-fluid; no
    boundary-boundary pairs), with a 2h cell list."""
    c = ((pos - pos.min(axis=0)) / (2.0 * h)).astype(np.int64)
    nc = c.max(axis=0) + 1
    key = c[:, 0] + nc[0] * (c[:, 1] + nc[1] * c[:, 2])
    order = np.argsort(key, kind="stable")
    begin = np.zeros(int(nc.prod()) + 1, np.int64)
    np.add.at(begin, key + 1, 1)
    return _count(pos, ptype, c, nc, order, np.cumsum(begin), h, dim3)


@njit(cache=True)
def _count(pos, ptype, c, nc, order, begin, h, dim3):
    total = 0
    for a in range(pos.shape[0]):
        for dz in range(-1, 2):
            for dy in range(-1 if dim3 else 0, 2 if dim3 else 1):
                for dx in range(-1, 2):
                    cx, cy, cz = c[a, 0] + dx, c[a, 1] + dy, c[a, 2] + dz
                    if cx < 0 or cy < 0 or cz < 0 or cx >= nc[0] or cy >= nc[1] or cz >= nc[2]:
                        continue
                    k = cx + nc[0] * (cy + nc[1] * cz)
                    for j in range(begin[k], begin[k + 1]):
                        b = order[j]
                        if b == a or (ptype[a] < 2 and ptype[b] < 2):
                            continue
                        d2 = ((pos[a] - pos[b]) ** 2).sum()
                        if d2 <= 4 * h * h:
                            total += 1
    return total


def generated(d: Path, definition: str, name: str = "Bench_Def") -> Path:
    """The case ``d/Case`` of the GenCase ``definition`` (XML text, written to ``d/<name>.xml``),
    generated once: a work folder reused keeps its Case.bi4."""
    d.mkdir(parents=True, exist_ok=True)
    (d / f"{name}.xml").write_text(definition)
    if not (d / "Case.bi4").is_file():
        assert gencase_main([str(d / name), str(d / "Case")]) == 0
    return d / "Case"


def run_case(name: str, workdir: Path, threads: list[int], steps: int | None,
             profile: bool = False) -> list[str]:
    dp, dim3, nsteps, extra = CASES[name]
    nsteps = steps or nsteps
    d = workdir / name
    generated(d, dambreak_def(dp, dim3))
    rows = []
    for nt in threads:
        out = d / f"out_{nt}"
        args = [str(d / "Case"), str(out), f"-ompthreads:{nt}", f"-nsteps:{nsteps}", "-sv:none",
                "-svres:0", *extra]
        rc = _profiled(solver_main, args) if profile else solver_main(args)
        if rc != 0:
            raise SystemExit(f"solver failed on {name} (exit {rc})")
        n = runout_numbers((out / "Run.out").read_text())
        sim, comp, cpu, npart, nst = n["sim"], n["compile"], n["cpu"], int(n["np"]), int(n["steps"])
        pairs = count_pairs(*initial_state(d), dim3)
        ref = REFERENCE.get(name, (None, None))[min(nt, 2) - 1]
        ratio = f"  = {npart * nst / sim / 1e6 / ref:4.2f} x DualSPHysics ({ref} M)" if ref else ""
        rows.append(f"{name:10s} {nt:2d} thr  {npart:8,d} particles  {nst:5d} steps  {sim:8.2f} s "
                    f"(compile {comp:5.2f} s)  {npart * nst / sim / 1e6:6.3f} M particle-steps/s  "
                    f"{2 * pairs * nst / sim / 1e6:7.1f} M pair interactions/s  "
                    f"[CPU time {cpu:7.2f} s: {npart * nst / cpu / 1e6:6.3f} M particle-steps per CPU-s]"
                    + ratio)
        print(rows[-1], flush=True)
    return rows


def run_whole(name: str, workdir: Path, steps: int | None) -> str:
    """A :data:`WHOLE` case at 2 threads: wall time of ``python -m solver`` from start to exit
    (start-up, cache load and output included), beside DualSPHysics's figure."""
    deffile, nsteps, ref = WHOLE[name]
    nsteps = steps or nsteps
    d = workdir / name
    generated(d, (CASE_DIR / deffile).read_text(), deffile.removesuffix(".xml"))
    out = d / "out_2"
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "solver", str(d / "Case"), str(out), "-ompthreads:2",
                        f"-nsteps:{nsteps}", "-sv:none", "-svres:0"], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(f"solver failed on {name} (exit {r.returncode}): {r.stderr[-500:]}")
    n = runout_numbers((out / "Run.out").read_text())
    rate = n["np"] * n["steps"] / wall / 1e6
    row = (f"{name:10s}  2 thr  {int(n['np']):8,d} particles  {int(n['steps']):5d} steps  whole process "
           f"{wall:6.2f} s (compile {n['compile']:5.2f} s, simulation {n['sim']:6.2f} s)  {rate:6.3f} M "
           f"particle-steps/s  = {rate / ref:4.2f} x DualSPHysics ({ref} M, whole process)")
    print(row, flush=True)
    return row


def _profiled(fn, args) -> int:
    """Run ``fn(args)`` under cProfile; print the 15 entries of most own time (compile included:
    run twice to see a cached run)."""
    prof = cProfile.Profile()
    rc = prof.runcall(fn, args)
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(15)
    print(buf.getvalue(), flush=True)
    return rc


#: what a benchmark reads off a Run.out: name -> pattern of its number
RUNOUT_NUMBERS = {"sim": r"Simulation Runtime\.*: ([0-9.]+)",
                  "compile": r"Compile/cache-load time\.*: ([0-9.]+)",
                  "cpu": r"Simulation CPU time \(all threads\): ([0-9.]+)",
                  "np": r"Particles of simulation \(initial\): ([0-9,]+)",
                  "steps": r"Steps of simulation\.*: ([0-9,]+)"}


def runout_numbers(text: str) -> dict[str, float]:
    """The numbers of :data:`RUNOUT_NUMBERS` that a Run.out holds (ours has all of them; DualSPHysics
    5.4's has ``sim`` but gives steps per second instead of steps)."""
    found = {k: re.search(rx, text) for k, rx in RUNOUT_NUMBERS.items()}
    return {k: float(m.group(1).replace(",", "")) for k, m in found.items() if m}


def initial_state(d: Path):
    """Positions, types and h of the case ``d/Case`` (for the pair count)."""
    from dsph.casexml import read_casexml
    case = read_casexml(d / "Case.xml")
    p = read_part(d / "Case.bi4")
    return p.pos, p.ptype.astype(np.int64), float(case.constants.h)


def start(title: str, workdir: str | None, prefix: str, extra: str = "") -> Path:
    """The work folder (``workdir`` or a new temporary one), after printing the benchmark's header:
    its title, the date, the load average (the machine is shared) and the folder."""
    work = Path(workdir) if workdir else Path(tempfile.mkdtemp(prefix=prefix))
    load = os.getloadavg()
    print(f"{title}  {time.strftime('%Y-%m-%d %H:%M:%S')}  load average {load[0]:.2f} {load[1]:.2f} "
          f"{load[2]:.2f}  (cpu count {os.cpu_count()})  {extra}work dir {work}", flush=True)
    return work


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default=",".join([*CASES, *WHOLE]))
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--steps", type=int, default=None)
    ap.add_argument("--workdir", default=None)
    ap.add_argument("--profile", action="store_true", help="print a cProfile summary of each run")
    a = ap.parse_args()
    work = start("pydsph solver benchmark", a.workdir, "pydsph_bench_")
    for name in a.cases.split(","):
        if name in WHOLE:
            run_whole(name, work, a.steps)
        else:
            run_case(name, work, [int(t) for t in a.threads.split(",")], a.steps, a.profile)


if __name__ == "__main__":
    main()
