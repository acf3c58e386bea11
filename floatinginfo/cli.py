"""``floatinginfo``: one CSV per floating body from ``PartFloatInfo.ibi4`` (spec §4.6).

Reads PartFloatInfo.ibi4 (PartFloatInfo2.ibi4 with ``-dirdatax``), Part_Head.ibi4 (2-D or 3-D,
gravity) and PartMotionRef.ibi4 (rotation angles) of a data folder; optionally the run's
Case.xml (checked against the bodies; still-water level) and the Part files (penetration).
Every table is built before the first file is written, so bad input leaves no partial CSV.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from dsph.casexml import read_casexml
from dsph.errors import DsphError, cli_entry
from dsph.files import read_float_info, read_motion_ref, read_part_head
from dsph.toolargs import tool_main
from floatinginfo.angles import body_angles
from floatinginfo.options import USAGE, Options, parse
from floatinginfo.penetration import contact_time, lowest_z, still_water_level
from floatinginfo.table import F_LONG, F_SHORT, VECTOR_GROUPS, Table


def _case_xml(opts: Options, case_name: str | None):
    """The run's Case.xml: -filexml, else <dirdata>/../<CaseName>.xml when it exists."""
    if opts.source.filexml is None:
        guess = opts.dirdata.parent / f"{case_name}.xml"
        return read_casexml(guess) if case_name and guess.is_file() else None
    path = Path(opts.source.filexml)
    if path.name.upper() != "AUTO" and not path.is_file():
        raise DsphError("Case.xml not found", path, element="-filexml")
    return opts.source.case_xml()


def _check_case(case, fi, path: Path) -> None:
    """PartFloatInfo must describe the floating blocks of this Case.xml."""
    blocks = case.blocks_of("floating")
    h = fi.head
    found = [(int(m), int(b), int(c), float(np.float32(ms))) for m, b, c, ms in
             zip(h.mkbound, h.beginp, h.countp, h.mass)]
    want = [(b.mktype, b.begin, b.count, float(np.float32(b.floating.massbody))) for b in blocks]
    if found != want:
        raise DsphError(f"does not belong to this case: bodies (mkbound, begin, count, mass) {found} "
                        f"but Case.xml has {want}", path, element=case.file)
    # the record at t = 0 holds Case.xml's <center> (a restarted run's file starts later: not checked)
    first = fi.parts[0] if fi.parts else None
    if first is None or first.time != 0:
        return
    tol = 1e-3 * float(case.constants.dp)
    for k, b in enumerate(blocks):
        c0 = np.asarray(first.center[k], dtype=np.float64)
        cx = np.asarray(b.floating.center, dtype=np.float64)
        if np.abs(c0 - cx).max() > tol:
            raise DsphError(f"does not belong to this case: body mk={b.mk} starts at centre "
                            f"({','.join(f'{v:g}' for v in c0)}) but Case.xml has "
                            f"({','.join(f'{v:g}' for v in cx)}) (tolerance dp/1000)", path,
                            element=case.file)


def build_tables(opts: Options) -> dict[Path, Table]:
    """Every output file and its table (nothing is written here)."""
    d = opts.dirdata
    if not d.is_dir():
        raise DsphError("data folder not found", d, element="-dirdata")
    suffix = "2" if opts.extra else ""
    fpath = d / f"PartFloatInfo{suffix}.ibi4"
    if not fpath.is_file():
        raise DsphError("PartFloatInfo file not found (does the case have floating bodies?)", fpath)
    fi = read_float_info(fpath)
    head_path = d / "Part_Head.ibi4"
    head = read_part_head(head_path) if head_path.is_file() else None
    case = _case_xml(opts, head.case_name if head else None)
    if case is not None:
        _check_case(case, fi, fpath)
    need_head = opts.savemotion or opts.penetration
    if need_head and head is None:
        raise DsphError("Part_Head.ibi4 not found (needed for the motion and penetration columns)", head_path)
    mks = [int(m) + fi.head.mk_bound_first for m in fi.head.mkbound]
    sel = list(range(len(mks)))
    if opts.mks is not None:
        bad = [m for m in opts.mks if m not in mks]
        if bad:
            raise DsphError(f"mk {','.join(map(str, bad))} is not a floating body (floating mk: "
                            f"{','.join(map(str, mks))})", fpath, element="-onlymk")
        sel = [k for k in sel if mks[k] in opts.mks]
    recs = [p for p in fi.parts if opts.source.selects(int(p.cpart))]
    if not recs:
        raise DsphError("no PART in the selected range", fpath, element="-first/-last/-files")
    cparts = np.array([p.cpart for p in recs])
    time = np.array([p.time for p in recs])
    series = {name: np.stack([getattr(p, name) for p in recs]) for name in
              ("center", "fvel", "fomega") + tuple(g[2] for g in VECTOR_GROUPS)}
    center0 = fi.parts[0].center
    motion = None
    if opts.savemotion:
        mpath = d / f"PartMotionRef{suffix}.ibi4"
        if not mpath.is_file():
            raise DsphError("PartMotionRef file not found (needed for roll/pitch/yaw)", mpath)
        motion = read_motion_ref(mpath)
        # records are matched by step number (the same in both files, main or extra output)
        by_step = {p.step: p.posref for p in motion.parts}
        steps = [p.step for p in recs]
        missing = [s for s in steps if s not in by_step]
        if missing:
            raise DsphError(f"no reference positions for step {missing[0]}", mpath)
        posref = [by_step[s] for s in steps]
    tables = {}
    for k in sel:
        t = Table()
        t.add("part", "%u", cparts)
        t.add("time [s]", F_LONG, time)
        t.add_vector("fvel", "m/s", F_SHORT, series["fvel"][:, k])
        t.add_vector("fomega", "rad/s", F_SHORT, series["fomega"][:, k])
        t.add_vector("center", "m", F_LONG, series["center"][:, k])
        if motion is not None:
            _motion_columns(t, motion, fi.head.mkbound[k], posref, series["center"][:, k],
                            center0[k], head.data2d, mpath)
        for name, unit, arr in VECTOR_GROUPS:
            t.add_vector(name, unit, F_SHORT, series[arr][:, k])
        if opts.penetration:
            _penetration_columns(t, opts, head, case, fi, k, cparts, time)
        tables[Path(f"{opts.savedata}_mk{mks[k]}.csv")] = t
    return tables


def _motion_columns(t: Table, motion, mkbound: int, posref: list, center, center0,
                    data2d: bool, mpath: Path) -> None:
    """surge/sway/heave (centre minus its first value) and roll/pitch/yaw [deg]."""
    mh = motion.head
    idx = np.nonzero(mh.mkbound == mkbound)[0]
    if not len(idx):
        raise DsphError(f"the floating body mkbound={mkbound} has no reference particles in this file", mpath)
    m = int(idx[0])
    start, n = 3 * m, int(mh.nid[m])        # three reference slots per body (spec §2.7)
    ref0 = mh.ps[start:start + n]                # reference positions at the start of the run
    ang = np.array([body_angles(center0, ref0, center[i], pr[start:start + n], data2d)
                    for i, pr in enumerate(posref)])
    disp = center - center0
    axes = ((0, "surge"), (2, "heave")) if data2d else ((0, "surge"), (1, "sway"), (2, "heave"))
    rots = ((1, "pitch"),) if data2d else ((0, "roll"), (1, "pitch"), (2, "yaw"))
    for i, name in axes:
        t.add(f"{name} [m]", F_SHORT, disp[:, i])
    for i, name in rots:
        t.add(f"{name} [deg]", F_SHORT, ang[:, i])


def _penetration_columns(t: Table, opts: Options, head, case, fi, k: int, cparts, time) -> None:
    d = opts.dirdata
    nbound = head.case_nfixed + head.case_nmoving + head.case_nfloat
    zsurf = opts.zsurf
    if zsurf is None:
        hswl = None
        if case is not None:
            h = case.constantsdef().get("hswl", {})
            if h.get("auto", "true").strip().lower() in ("false", "0") and "value" in h:
                hswl = float(h["value"])
        zsurf = still_water_level(d, int(fi.parts[0].cpart), nbound, hswl)
    depth = zsurf - lowest_z(d, cparts, int(fi.head.beginp[k]), int(fi.head.countp[k]))
    t.add("penetration [m]", F_SHORT, depth)
    if opts.nondim is not None:
        g = math.sqrt(sum(float(v) ** 2 for v in head.gravity))
        t0 = contact_time(time, depth)
        t.add("t*sqrt(g/D) [-]", F_SHORT, (time - t0) * math.sqrt(g / opts.nondim))
        t.add("depth/D [-]", F_SHORT, depth / opts.nondim)


def run(opts: Options) -> None:
    """Build every table, then write them."""
    tables = build_tables(opts)
    for path, table in tables.items():
        opts.common.make_dirs(path)
        table.write(path, opts.common.sep)
        print(f"Save> {path}")


@cli_entry("floatinginfo")
def main(argv: list[str]) -> int:
    """Entry point of ``floatinginfo`` (console script and ``python -m floatinginfo``)."""
    return tool_main(argv, USAGE, lambda a: run(parse(a)))


if __name__ == "__main__":
    sys.exit(main())
