"""Solver scaling: time per particle-step from about 20 k to 1 M particles, 2-D and 3-D, 1 and 2
threads (``make bench``).

The dam breaks of :mod:`run_all` (the same definitions, Symplectic, Wendland, Molteni DDT), at four
dp each, over their first ``--steps`` steps (the water still at rest, so every size does the same
work per particle).  For each dimension and thread count the table gives the time per
particle-step (Simulation Runtime / particles / steps, compile time apart), the slope of
log(time per step) against log(particles) over the sizes (1.0: linear cost), and the 2-thread
speed-up at each size.

Usage: ``python benchmarks/scaling.py [--steps N] [--dims 2,3] [--workdir DIR]``.
"""
from __future__ import annotations

import argparse
import contextlib
import io
from pathlib import Path

import numpy as np

from run_all import dambreak_def, generated, runout_numbers, start
from solver.cli import main as solver_main

#: dimension -> dp of about 20 k, 80-100 k, 300 k and 1 M particles
SIZES = {2: (0.01, 0.005, 0.0025, 0.00125), 3: (0.0176, 0.0105, 0.0071, 0.0045)}
THREADS = (1, 2)


def measure(dim: int, dp: float, workdir: Path, steps: int) -> dict[int, tuple[int, float]]:
    """Thread count -> (particles, Simulation Runtime per step) of the dam break at ``dp``."""
    d = workdir / f"{dim}d_{dp:g}"
    with contextlib.redirect_stdout(io.StringIO()):
        generated(d, dambreak_def(dp, dim == 3))
    found = {}
    for nt in THREADS:
        out = d / f"out_{nt}"
        with contextlib.redirect_stdout(io.StringIO()):   # the table only; Run.out has the rest
            rc = solver_main([str(d / "Case"), str(out), f"-ompthreads:{nt}", f"-nsteps:{steps}",
                              "-sv:none", "-svres:0"])
        if rc != 0:
            raise SystemExit(f"solver failed on {d.name} (exit {rc})")
        n = runout_numbers((out / "Run.out").read_text())
        found[nt] = (int(n["np"]), n["sim"] / n["steps"])
    return found


def slope(particles: list[int], seconds: list[float]) -> float:
    """Least-squares slope of log(seconds) against log(particles)."""
    return float(np.polyfit(np.log(particles), np.log(seconds), 1)[0])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--dims", default="2,3")
    ap.add_argument("--workdir", default=None)
    a = ap.parse_args()
    work = start("pydsph solver scaling", a.workdir, "pydsph_scaling_", f"{a.steps} steps  ")
    print("| dim | particles | ns per particle-step, 1 thread | 2 threads | 2-thread speed-up |")
    print("|---|---|---|---|---|")
    for dim in (int(x) for x in a.dims.split(",")):
        rows = [measure(dim, dp, work, a.steps) for dp in SIZES[dim]]
        for r in rows:
            n = r[1][0]
            per = [r[nt][1] / n * 1e9 for nt in THREADS]
            print(f"| {dim}-D | {n:,} | {per[0]:.0f} | {per[1]:.0f} | {per[0] / per[1]:.2f}x |", flush=True)
        n = [r[1][0] for r in rows]
        fits = [slope(n, [r[nt][1] for r in rows]) for nt in THREADS]
        print(f"| {dim}-D | slope of time per step against particles | {fits[0]:.3f} | {fits[1]:.3f} | |",
              flush=True)


if __name__ == "__main__":
    main()
