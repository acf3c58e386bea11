"""What mDBC costs over DBC, against what it costs DualSPHysics 5.4 on the same case (``make bench``).

The case is the real GenCase output of the 2-D cylinder entry, run to its TimeMax of 0.04 s:
3,934 particles, 964 of them boundary, the cylinder moving at 5 m/s. The DBC run reads
``tests/data/fixtures/gencase/cylinder_entry_2d``. The mDBC runs read
``tests/data/fixtures/mdbc/cylinder_entry_mdbc_2d``, the same case with GenCase's normals: SlipMode 1,
then ``-mdbc_freeslip:1``. The fixtures' Run.out files give DualSPHysics 5.4's own runs of these
three (1 thread, the machine of that delivery). The machines differ, so compare the ratio
mDBC / DBC run time, not the rates.

Each run is timed by the solver's own "Simulation Runtime" (compile time reported apart). Rates are
particle-steps/s, and pair interactions/s from a pair count on the initial state (both fluid passes
and the boundary pass, two interactions per symplectic step).

Usage::

    .venv/bin/python benchmarks/bench_mdbc.py [--threads 1,2] [--workdir DIR]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from run_all import count_pairs, initial_state, runout_numbers, start  # noqa: E402
from solver.cli import main as solver_main  # noqa: E402

FIXTURES = REPO / "tests" / "data" / "fixtures"
#: name: (case folder, solver options, the fixture run of DualSPHysics 5.4)
RUNS = {
    "DBC": (FIXTURES / "gencase" / "cylinder_entry_2d", (), FIXTURES / "solver" / "cylinder_entry_2d"),
    "mDBC SlipMode 1": (FIXTURES / "mdbc" / "cylinder_entry_mdbc_2d", (),
                        FIXTURES / "mdbc" / "cylinder_entry_mdbc_2d" / "run"),
    "mDBC free slip": (FIXTURES / "mdbc" / "cylinder_entry_mdbc_2d", ("-mdbc_freeslip:1",),
                       FIXTURES / "mdbc" / "cylinder_entry_mdbc_2d" / "run_freeslip"),
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--workdir", default=None)
    a = ap.parse_args()
    work = start("pydsph mDBC benchmark", a.workdir, "pydsph_bench_mdbc_")
    ref = {name: runout_numbers((r / "Run.out").read_text())["sim"] for name, (_, _, r) in RUNS.items()}
    for nt in [int(t) for t in a.threads.split(",")]:
        ours = {}
        for name, (case, extra, _) in RUNS.items():
            out = work / f"{name.replace(' ', '_')}_{nt}"
            args = [str(case / "Case"), str(out), f"-ompthreads:{nt}", "-sv:none", "-svres:0", *extra]
            if solver_main(args) != 0:
                raise SystemExit(f"solver failed on {name} (exit code not 0)")
            n = runout_numbers((out / "Run.out").read_text())
            sim, comp, steps, npart = n["sim"], n["compile"], int(n["steps"]), int(n["np"])
            pairs = count_pairs(*initial_state(case), False)
            ours[name] = sim
            print(f"{name:16s} {nt:2d} thr  {npart:6,d} particles  {steps:5d} steps  {sim:7.2f} s "
                  f"(compile {comp:5.2f} s)  {npart * steps / sim / 1e6:6.3f} M particle-steps/s  "
                  f"{2 * pairs * steps / sim / 1e6:6.1f} M pair interactions/s  "
                  f"time / DBC {sim / ours['DBC']:4.2f} (DualSPHysics 5.4, 1 thread: "
                  f"{ref[name] / ref['DBC']:4.2f})", flush=True)


if __name__ == "__main__":
    main()
