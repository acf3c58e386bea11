"""Binary output of a run: ``data/`` files in DualSPHysics format (bi4-and-tools.md §2.2–2.7).

Written through :mod:`dsph.files` (every file atomically): ``Part_NNNN.bi4`` (float ``Pos``
unless SavePosDouble), ``PartInfo.ibi4`` (one item per part), ``Part_Head.ibi4``,
``PartOut_000.obi4`` (created at start, one item per part with exclusions),
``PartMotionRef.ibi4`` when moving or floating bodies exist and ``PartFloatInfo.ibi4`` with floatings.

Extra output (``-toutx:<t>`` / TimeOutExtra >= 0, spec §2.5, §5.1): ``PartMotionRef2.ibi4`` (moving
or floating bodies) and ``PartFloatInfo2.ibi4`` (floatings), heads with ``MainFile`` false and
``TimeOut`` = t.  As DualSPHysics (``JDsPartFloatSave`` / ``JDsPartMotionSave``), the records of one
PART number are kept and appended as one item at that PART (plain with one record, the buffered
``Count`` variant with several): one record at the start (Cpart of the first PART), then one after
the step that reaches each extra output time, labelled with the number of the next PART.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from dsph import files
from dsph.casexml import CaseXml

APP_NAME = "pydsph-DualSPHysics5 v5.4.355 (pydsph 0.1)"


def _mk_blocks(case: CaseXml) -> list[files.MkBlock]:
    return [files.MkBlock(b.kind, b.mk, b.mktype, b.begin, b.count) for b in case.blocks]


class DataWriter:
    """Writes the ``data/`` folder of a run.

    Parameters
    ----------
    dirdata : output data folder (created).
    case : the Case.xml model; cfg : :class:`solver.config.RunConfig`.
    case_name, run_code, date : names written in the headers.
    case_pos_min, case_pos_max : particle box of Case.bi4.
    """

    def __init__(self, dirdata: Path, case: CaseXml, cfg, case_name: str, run_code: str, date: str,
                 case_pos_min, case_pos_max):
        self.dir = Path(dirdata)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.case = case
        self.cfg = cfg
        self.pos_double = bool(int(cfg.p("SavePosDouble")))
        c = case.constants
        common = dict(case_name=case_name, data2d=c.dim == 2, data2d_posy=cfg.posy2d,
                      map_pos_min=tuple(cfg.mapmin), map_pos_max=tuple(cfg.mapmax),
                      peri_mode=cfg.periodic.peri_mode if cfg.periodic is not None else 0,
                      axis_div=0, case_np=case.np, case_nfixed=case.nfixed, case_nmoving=case.nmoving,
                      case_nfloat=case.nfloat, case_nfluid=case.nfluid,
                      case_pos_min=tuple(case_pos_min), case_pos_max=tuple(case_pos_max),
                      dp=float(c.dp), h=cfg.h, b=cfg.b, rhop0=cfg.rho0, gamma=cfg.gamma,
                      massbound=cfg.massbound, massfluid=cfg.massfluid, symmetry=False, splitting=False)
        # Part files carry the blanked run code and date (-nortimes, default on); PartInfo the real ones.
        self.head = files.CaseHeader(app_name=APP_NAME, **common)
        self.info_head = files.CaseHeader(app_name=APP_NAME, run_code=run_code, date=date, **common)
        self.out_head = files.PartOutHead(
            app_name=APP_NAME, data2d=c.dim == 2, map_pos_min=tuple(cfg.mapmin),
            map_pos_max=tuple(cfg.mapmax), rhop_min=float(cfg.p("RhopOutMin")),
            rhop_max=float(cfg.p("RhopOutMax")), case_np=case.np, case_nfixed=case.nfixed,
            case_nmoving=case.nmoving, case_nfloat=case.nfloat, case_nfluid=case.nfluid)
        visco_kind = int(cfg.p("ViscoTreatment"))
        files.write_part_head(self.dir / "Part_Head.ibi4", files.PartHead(
            app_name=APP_NAME, date=date, run_code=run_code, case_name=case_name, data2d=c.dim == 2,
            data2d_posy=cfg.posy2d, case_pos_min=tuple(case_pos_min), case_pos_max=tuple(case_pos_max),
            map_pos_min=tuple(cfg.mapmin), map_pos_max=tuple(cfg.mapmax), visco_type=visco_kind,
            visco_value=float(cfg.p("Visco")), visco_bound_factor=float(cfg.p("ViscoBoundFactor")),
            dp=float(c.dp), h=cfg.h, b=cfg.b, gamma=cfg.gamma, rhop_zero=cfg.rho0,
            massbound=cfg.massbound, massfluid=cfg.massfluid, gravity=tuple(float(g) for g in cfg.gravity),
            case_np=case.np, case_nfixed=case.nfixed, case_nmoving=case.nmoving,
            case_nfloat=case.nfloat, case_nfluid=case.nfluid, blocks=_mk_blocks(case)))
        files.write_part_out(self.dir / "PartOut_000.obi4", files.PartOut(self.out_head, []))
        self.motion_ref = None
        self.extra_timeout: float | None = None     # TimeOutExtra when the extra output is on
        self._extra_float: list[files.FloatInfoPart] = []
        self._extra_motion: list[files.MotionRefPart] = []
        self._extra_float_head = None

    def part(self, cpart: int, time: float, step: int, nout: int, domain: tuple, stats: dict,
             idp: np.ndarray, pos: np.ndarray, vel: np.ndarray, rho: np.ndarray) -> Path:
        """Write ``Part_<cpart>.bi4`` and append its values to PartInfo.ibi4."""
        values = files.PartValues(cpart=cpart, time=float(time), npok=len(idp), nout=nout, step=step,
                                  runtime=0.0, domain_min=tuple(domain[0]), domain_max=tuple(domain[1]),
                                  stats=stats)
        path = self.dir / f"Part_{cpart:04d}.bi4"
        files.write_part(path, files.PartData(head=self.head, values=values, idp=idp, pos=pos, vel=vel,
                                              rhop=rho, pos_double=self.pos_double))
        files.append_part_info(self.dir / "PartInfo.ibi4", self.info_head, values)
        return path

    def part_out(self, cpart: int, time: float, idp, pos, vel, rho, motive) -> None:
        """Append the particles excluded since the previous part (nothing when none)."""
        if len(idp) == 0:
            return
        files.append_part_out(self.dir / "PartOut_000.obi4", self.out_head, files.PartOutPart(
            cpart=cpart, time=float(time), nout=len(idp), idp=idp, pos=pos, vel=vel, rhop=rho,
            motive=motive, pos_double=self.pos_double))

    def float_info(self, floatings, cpart: int) -> None:
        """Append the floating bodies' record of this part to PartFloatInfo.ibi4."""
        head = floatings.float_info_head(float(self.cfg.p("TimeOut")), self.case.mkboundfirst, APP_NAME)
        files.append_float_info(self.dir / "PartFloatInfo.ibi4", head, floatings.float_info_part(cpart))

    # -- extra output (-toutx) ------------------------------------------------------------------
    def start_extra(self, time_out_extra: float, floatings) -> None:
        """Switch the extra output on (call after :meth:`start_motion_ref`, before the first part)."""
        self.extra_timeout = float(time_out_extra)
        if floatings is not None:
            self._extra_float_head = floatings.float_info_head(self.extra_timeout, self.case.mkboundfirst,
                                                               APP_NAME, main_file=False)

    def extra_record(self, cpart: int, time: float, step: int, float_part, posref) -> None:
        """Keep one extra-output record (``float_part`` a :class:`dsph.files.FloatInfoPart` or None,
        ``posref`` the reference positions or None); records of an earlier PART number are
        written first, as DualSPHysics does when the number changes."""
        if self.extra_timeout is None:
            return
        kept = self._extra_float or self._extra_motion
        if kept and kept[0].cpart != cpart:
            self.flush_extra()
        if float_part is not None and self._extra_float_head is not None:
            self._extra_float.append(replace(float_part, cpart=cpart))
        if posref is not None and self.motion_ref is not None:
            self._extra_motion.append(files.MotionRefPart(
                cpart=cpart, time=float(time), step=step, posref=np.asarray(posref, dtype=np.float64)))

    def flush_extra(self) -> None:
        """Append the kept extra records to PartFloatInfo2.ibi4 / PartMotionRef2.ibi4 (at every part
        and at the end of the run)."""
        if self._extra_float:
            files.append_float_info_records(self.dir / "PartFloatInfo2.ibi4", self._extra_float_head,
                                            self._extra_float)
            self._extra_float = []
        if self._extra_motion:
            head = replace(self.motion_ref, main_file=False, time_out=self.extra_timeout)
            files.append_motion_ref_records(self.dir / "PartMotionRef2.ibi4", head, self._extra_motion)
            self._extra_motion = []

    def start_motion_ref(self, mkbound: list[int], nmoving: int, nid: np.ndarray, ref_ids: np.ndarray,
                         ref_pos: np.ndarray, dis: np.ndarray) -> None:
        """Start PartMotionRef.ibi4 (written with the first part): three reference particles per
        moving body, then per floating body (``Simulation.motion_ref_setup``)."""
        n = len(mkbound)
        self.motion_ref = files.MotionRefHead(
            app_name=APP_NAME, time_out=float(self.cfg.p("TimeOut")),
            mk_bound_first=self.case.mkboundfirst, mk_moving_count=nmoving, mk_float_count=n - nmoving,
            mk_count=n, mkbound=np.asarray(mkbound, dtype=np.uint16), nid=np.asarray(nid, dtype=np.uint32),
            id=np.asarray(ref_ids, dtype=np.uint32), ps=np.asarray(ref_pos, dtype=np.float64),
            dis=np.asarray(dis, dtype=np.float64))

    def motion_ref_part(self, cpart: int, time: float, step: int, posref: np.ndarray) -> None:
        """Append the reference positions of one part."""
        if self.motion_ref is not None:
            files.append_motion_ref(self.dir / "PartMotionRef.ibi4", self.motion_ref, files.MotionRefPart(
                cpart=cpart, time=float(time), step=step, posref=np.asarray(posref, dtype=np.float64)))
