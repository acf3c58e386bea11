"""Running the pydsph executables for the benchmark scripts, and checking what a run left behind.

Shared by ``benchmarks/time_vs_error/run.py`` and ``benchmarks/stress/run.py``:

* :func:`run_step` runs one executable under a wall-clock limit (its whole process group is
  killed when the limit is reached, so a hanging solver never blocks the batch), its console output
  kept in ``<run>/logs/<step>.log``; :func:`run_steps` a pipeline of them, skipping finished steps;
* :func:`run_info` reads the solver's ``Run.csv`` (steps, runtime, particles, exclusions);
* :func:`nonfinite_outputs` lists every NaN/inf value in the Part files and CSVs of a run;
* :func:`disk_usage` is ``du`` of a run folder; :func:`load` the machine's other load;
  :func:`code_version` the commit the tools ran from.
"""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from dsph.atomic import write_text

REPO = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent


def tool(name: str) -> str:
    """Path of a pydsph console script of the running interpreter's environment (``.venv/bin/name``)."""
    path = BIN / name
    return str(path) if path.exists() else name


@dataclass
class StepResult:
    """Outcome of one executable: exit code (None when killed at the limit), wall time, last message."""

    name: str
    rc: int | None
    wall_s: float
    last_line: str

    @property
    def ok(self) -> bool:
        return self.rc == 0

    @property
    def timed_out(self) -> bool:
        return self.rc is None

    @property
    def failure(self) -> str:
        """'timeout: ...' or 'exit <rc>: <last line of its output>'."""
        return f"{'timeout' if self.timed_out else f'exit {self.rc}'}: {self.last_line}"


def run_step(name: str, cmd: list[str], folder: Path, timeout_s: float,
             env: dict[str, str] | None = None) -> StepResult:
    """Run ``cmd`` with its output in ``folder/logs/<name>.log``; kill its process group after ``timeout_s``.

    The child gets its own session so that the kill reaches the numba worker threads and any
    grandchild, and only them.
    """
    logs = folder / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    log = logs / f"{name}.log"
    t0 = time.perf_counter()
    with open(log, "w") as fh:
        fh.write("$ " + " ".join(cmd) + "\n")
        fh.flush()
        proc = subprocess.Popen(cmd, stdout=fh, stderr=subprocess.STDOUT, start_new_session=True,
                                env={**os.environ, **(env or {})})
        try:
            rc: int | None = proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            rc = None
    wall = time.perf_counter() - t0
    lines = [s for s in log.read_text(errors="replace").splitlines() if s.strip()]
    last = lines[-1].strip() if len(lines) > 1 else ""
    if rc is None:
        last = f"killed after {timeout_s:g} s wall time (last output: {last!r})"
    return StepResult(name, rc, wall, last)


def run_steps(steps: list[tuple[str, list[str]]], folder: Path, timeout_s: float,
              redo: bool = False) -> StepResult:
    """Run ``(name, cmd)`` steps in order until one fails; a step that succeeded before (its
    ``logs/<name>.done``) is skipped unless ``redo``, and every later step is then run again.

    Returns the failing step's result, or the last one's.
    """
    res = StepResult("none", 0, 0.0, "")
    for name, cmd in steps:
        stamp = folder / "logs" / f"{name}.done"
        if stamp.exists() and not redo:
            continue
        redo = True      # what follows a redone step uses its new output
        res = run_step(name, cmd, folder, timeout_s)
        if not res.ok:
            return res
        write_text(stamp, f"{res.wall_s:.3f} s\n")
    return res


def run_info(folder: Path) -> dict[str, float]:
    """Steps, simulated time, solver runtime, particles and exclusions from the solver's ``Run.csv``.

    Keys: ``steps``, ``tsim_s`` (the solver's own "Simulation Runtime"), ``physical_time_s``, ``np``,
    ``parts_out``, ``threads`` (from the Hardware/RunMode text), ``config`` (the Configuration text).
    """
    df = pd.read_csv(folder / "Run.csv", sep=";", thousands=",", dtype=str)
    row = df.iloc[0]

    def num(col: str) -> float:
        return float(str(row[col]).replace(",", ""))

    mode = str(row.get("RunMode", ""))
    threads = math.nan
    if "Threads:" in mode:
        threads = float(mode.split("Threads:")[1].split(")")[0])
    return {"steps": num("Steps"), "tsim_s": num("TSimul"), "physical_time_s": num("PhysicalTime"),
            "np": num("Np"), "parts_out": num("PartsOut"), "threads": threads,
            "config": str(row.get("Configuration", ""))}


def nonfinite_outputs(folder: Path) -> list[str]:
    """Every output of a run holding NaN or inf: ``'<file>: <field> (<count> values)'``.

    Checks positions, velocities and densities of every ``data/Part_*.bi4`` and every numeric column
    of the CSVs in the folder and its ``csv/`` subfolder.
    """
    from dsph.files import read_part

    bad = []
    for part in sorted((folder / "data").glob("Part_*.bi4")):
        d = read_part(part)
        for field_name in ("pos", "vel", "rhop"):
            n = int((~np.isfinite(getattr(d, field_name))).sum())
            if n:
                bad.append(f"{part.relative_to(folder)}: {field_name} ({n} values)")
    for csv in sorted([*folder.glob("*.csv"), *folder.glob("csv/*.csv")]):
        df = pd.read_csv(csv, sep=";", dtype=str, keep_default_na=False, on_bad_lines="skip")
        values = df.apply(pd.to_numeric, errors="coerce").to_numpy(dtype=float)
        n = int(np.isinf(values).sum())
        # a NaN from text like "nan" (not from an empty or non-numeric cell) is a written NaN
        n += int(df.apply(lambda col: col.str.strip().str.lower().isin(["nan", "-nan"])).to_numpy().sum())
        if n:
            bad.append(f"{csv.relative_to(folder)}: {n} NaN/inf values")
    return bad


def disk_usage(folder: Path) -> int:
    """Bytes the files of ``folder`` occupy on disk (as ``du -s`` counts them: allocated blocks)."""
    total = 0
    for root, _, files in os.walk(folder):
        for f in files:
            total += os.lstat(os.path.join(root, f)).st_blocks * 512
    return total


def code_version() -> str:
    """Commit of the checkout the tools run from (``+``: the tools' packages have local changes)."""
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True).stdout.strip()

    dirty = git("status", "--porcelain", "--", "solver", "gencase", "dsph", "floatinginfo", "measuretool")
    return git("rev-parse", "--short", "HEAD") + ("+" if dirty else "")


def load() -> float:
    """One-minute load average of the machine (the benchmark's own process included)."""
    return os.getloadavg()[0]
