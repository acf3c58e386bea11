"""Speed of the post-processing tools on many large parts: partvtk and measuretool.

Synthesises ``--parts`` Part files of ``--np`` particles (a 3-D box of water on a one-layer floor,
dp 0.01 m, jittered positions and random velocities per part) with dsph's writers, then times

* ``partvtk -savevtk <out>/PartFluid -onlytype:-all,+fluid`` (one legacy VTK per part), and
* ``measuretool -points <grid of 500 points> -onlytype:-all,+fluid -vars:-all,+vel,+press -savecsv``

as separate processes (numba compilation is cached after a first run, which is excluded).
Target (task brief): each under a minute for 100 parts of 200 k particles on 2 cores.

Usage::

    .venv/bin/python benchmarks/bench_post.py [--parts 100] [--np 200000] [--dir /tmp/bench_post]
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from dsph.files import CaseHeader, MkBlock, PartData, PartHead, PartValues, write_part, write_part_head  # noqa: E402

DP = 0.01


def _lattice(nx: int, ny: int, nz: int, origin) -> np.ndarray:
    g = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    return np.column_stack([a.ravel() for a in g]) * DP + np.asarray(origin)


def synthesise(folder: Path, nparts: int, npart_target: int) -> int:
    """Write Part_Head.ibi4 and Part_0000..N-1.bi4 into ``folder``; return the particle count."""
    folder.mkdir(parents=True, exist_ok=True)
    nfloor = max(npart_target // 10, 1)
    side = int(np.sqrt(nfloor))
    floor = _lattice(side, side, 1, (0, 0, 0))
    nfluid = npart_target - len(floor)
    nz = max(int(round((nfluid / 4) ** (1 / 3))), 1)
    nx = nz * 2
    ny = nfluid // (nx * nz)
    fluid = _lattice(nx, ny, nz, (DP, DP, DP))
    pos0 = np.vstack([floor, fluid])
    nb, nf = len(floor), len(fluid)
    n = nb + nf
    h = 1.5 * DP
    cs0 = 20.0
    b = cs0 ** 2 * 1000.0 / 7.0
    mass = 1000.0 * DP ** 3
    lo, hi = pos0.min(axis=0), pos0.max(axis=0)
    blocks = [MkBlock("fixed", 11, 0, 0, nb), MkBlock("fluid", 1, 0, nb, nf)]
    write_part_head(folder / "Part_Head.ibi4", PartHead(
        data2d=False, case_pos_min=tuple(lo), case_pos_max=tuple(hi), map_pos_min=tuple(lo - h),
        map_pos_max=tuple(hi + h), visco_type=1, visco_value=0.01, visco_bound_factor=1.0,
        dp=DP, h=h, b=b, gamma=7.0, rhop_zero=1000.0, massbound=mass, massfluid=mass,
        gravity=(0.0, 0.0, -9.81), case_np=n, case_nfixed=nb, case_nmoving=0, case_nfloat=0,
        case_nfluid=nf, blocks=blocks))
    head = CaseHeader(data2d=False, case_np=n, case_nfixed=nb, case_nmoving=0, case_nfloat=0,
                      case_nfluid=nf, case_pos_min=tuple(lo), case_pos_max=tuple(hi), dp=DP, h=h, b=b,
                      rhop0=1000.0, gamma=7.0, massbound=mass, massfluid=mass)
    rng = np.random.default_rng(1)
    idp = np.arange(n, dtype=np.uint32)
    for k in range(nparts):
        pos = pos0.copy()
        pos[nb:] += rng.normal(0.0, 0.05 * DP, size=(nf, 3))
        vel = np.zeros((n, 3), dtype=np.float32)
        vel[nb:] = rng.normal(0.0, 0.5, size=(nf, 3))
        rhop = np.full(n, 1000.0, dtype=np.float32)
        rhop[nb:] += rng.normal(0.0, 2.0, size=nf).astype(np.float32)
        write_part(folder / f"Part_{k:04d}.bi4",
                   PartData(head=head, values=PartValues(cpart=k, time=0.01 * k, npok=n),
                            idp=idp, pos=pos, vel=vel, rhop=rhop))
    return n


def timed(cmd: list[str]) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=REPO, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=100)
    ap.add_argument("--np", type=int, default=200_000)
    ap.add_argument("--dir", type=Path, default=Path("/tmp/bench_post"))
    ap.add_argument("--keep", action="store_true", help="keep the synthetic data and outputs")
    args = ap.parse_args()
    data, out = args.dir / "data", args.dir / "out"
    shutil.rmtree(args.dir, ignore_errors=True)
    t = time.perf_counter()
    n = synthesise(data, args.parts, args.np)
    print(f"synthesised {args.parts} parts of {n:,} particles in {time.perf_counter() - t:.1f} s")
    pts = args.dir / "pts.txt"
    pts.write_text("POINTSLIST\n0.05 0.05 0.02\n0.1 0.1 0.01\n10 5 10\n")
    py = sys.executable
    partvtk = [py, "-m", "partvtk", "-dirdata", str(data), "-savevtk", str(out / "PartFluid"),
               "-onlytype:-all,+fluid"]
    measure = [py, "-m", "measuretool", "-dirdata", str(data), "-points", str(pts), "-onlytype:-all,+fluid",
               "-vars:-all,+vel,+press", "-savecsv", str(out / "Measure")]
    # Warm the numba cache on one part, then time the full runs.
    for cmd in (partvtk, measure):
        timed(cmd + ["-last:0"])
    load = os.getloadavg()[0]
    tp = timed(partvtk)
    tm = timed(measure)
    rate = args.parts * n
    print(f"load average before: {load:.2f} (2-core machine shared with other work)")
    print(f"partvtk     : {tp:6.1f} s  ({rate / tp / 1e6:.2f} M particles/s)")
    print(f"measuretool : {tm:6.1f} s  ({rate / tm / 1e6:.2f} M particles/s, 500 points)")
    if not args.keep:
        shutil.rmtree(args.dir, ignore_errors=True)


if __name__ == "__main__":
    main()
