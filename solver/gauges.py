"""In-run gauges of ``<execution><special><gauges>`` (gauges.md): velocity, swl, maxz, force.

Timing (per gauge, its own value over ``<default>``): a gauge is computed on the state at the end
of a step when the time is inside ``computetime`` and has reached the next multiple of
``computedt`` (0 = every step; default TimeOut), and at t = 0; a computed value is written when
``output`` is true, the time is inside ``outputtime`` and past the next ``outputdt`` multiple.
Windows default to [0, TimeMax], so a last step that ends after TimeMax is not recorded (as the
dambreak fixture's GaugesSWL files show).  The CSV files are rewritten atomically at each PART
and at the end: ``Gauges<Kind>_<name>.csv``, ``;``-separated, time ``%f``, values ``%g``.

Kernel sums use the Wendland kernel whatever the case kernel (as DualSPHysics, which warns).
Formulas:

* swl: interpolated particle mass :math:`M(\\mathbf x)=\\sum_b m_b V_b W(\\mathbf x-\\mathbf x_b)`
  (:math:`\\approx m_f` inside the fluid) over fluid particles at
  points from ``point0`` to ``point2`` every ``pointdp``; the surface is where M first drops
  below ``masslimit`` (default 0.4 m_f in 2-D, 0.5 m_f in 3-D), linearly interpolated between
  the last point above and the first point below (point2 when never).
* velocity: Shepard interpolation :math:`\\sum_b \\mathbf v_b W V_b / \\sum_b W V_b` at ``point``.
* maxz: highest fluid z within ``distlimit`` of the vertical line from ``point0`` (up to
  ``height``).
* force: :math:`\\mathbf F=\\sum_{a\\in\\text{target}} m_a\\sum_{b\\,\\text{fluid}} -m_b
  \\big[\\frac{p_a+p_b}{\\rho_a\\rho_b}+\\Pi_{ab}\\big]\\nabla_aW_{ab}` (momentum equation of §2.3-2.4
  evaluated on the target's boundary particles, artificial viscosity with ViscoBoundFactor).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree
from numba import njit, prange

from dsph.atomic import write_text
from dsph.errors import DsphError
from dsph.constants import TYPE_FLUID
from dsph.kernels import KERNEL_R2_MIN, KERNEL_WENDLAND, KernelConstants, wendland_fac, wendland_wab
from dsph.momentum import momentum_coefs
from dsph.eos import compute_pressure
from solver.interaction import C_ETA2, C_RHO0, C_VISCOB, near_cells


@njit(cache=True, parallel=True, error_model="numpy")
def point_sums(points, shifts, pos, vel, rho, ptype, mass, beginf, mapmin, scell, ncx, ncy, ncz, h, awen,
               dim3, out):
    """Per point: [sum m V W, sum V W, sum V W v (3)] over fluid particles within 2h (Wendland),
    periodic images included: the point shifted by -s for each s in ``shifts`` (zero first)."""
    fourh2 = np.float32(2.0 * h) ** 2
    for i in prange(points.shape[0]):
        sm = 0.0
        sv = 0.0
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        for s in range(shifts.shape[0]):
            px = points[i, 0] - shifts[s, 0]
            py = points[i, 1] - shifts[s, 1]
            pz = points[i, 2] - shifts[s, 2]
            x0, x1, y0, y1, z0, z1 = near_cells(px, py, pz, mapmin, scell, ncx, ncy, ncz, dim3)
            if x0 > x1:
                continue
            for z in range(z0, z1 + 1):
                for y in range(y0, y1 + 1):
                    base = ncx * (y + ncy * z)
                    for b in range(beginf[base + x0], beginf[base + x1 + 1]):
                        if ptype[b] != TYPE_FLUID:
                            continue
                        dx = np.float32(px - pos[b, 0])
                        dy = np.float32(py - pos[b, 1])
                        dz = np.float32(pz - pos[b, 2])
                        rr2 = dx * dx + dy * dy + dz * dz
                        if rr2 <= fourh2:
                            w = wendland_wab(rr2, h, awen)
                            vw = mass[b] / rho[b] * w
                            sm += mass[b] * vw
                            sv += vw
                            s0 += vw * vel[b, 0]
                            s1 += vw * vel[b, 1]
                            s2 += vw * vel[b, 2]
        out[i, 0] = sm
        out[i, 1] = sv
        out[i, 2] = s0
        out[i, 3] = s1
        out[i, 4] = s2


@njit(cache=True, parallel=True, error_model="numpy")
def boundary_force(sel, shifts, pos, vel, rho, press, ptype, mass, massb, beginf, mapmin, scell, ncx, ncy,
                   ncz, h, bwenh, eta2, cs0, alpha, dim3, out):
    """Acceleration of each selected boundary particle from fluid neighbours (pressure + artificial
    viscosity, §2.3-2.4, float32), periodic images included as in :func:`point_sums`; the force
    is ``massb * sum`` (see module docstring)."""
    fourh2 = np.float32(2.0 * h) ** 2
    zero = np.float32(0.0)
    for k in prange(sel.shape[0]):
        a = sel[k]
        ax = np.float32(0.0)
        ay = np.float32(0.0)
        az = np.float32(0.0)
        for s in range(shifts.shape[0]):
            pax = pos[a, 0] - shifts[s, 0]
            pay = pos[a, 1] - shifts[s, 1]
            paz = pos[a, 2] - shifts[s, 2]
            x0, x1, y0, y1, z0, z1 = near_cells(pax, pay, paz, mapmin, scell, ncx, ncy, ncz, dim3)
            if x0 > x1:
                continue
            for z in range(z0, z1 + 1):
                for y in range(y0, y1 + 1):
                    base = ncx * (y + ncy * z)
                    for b in range(beginf[base + x0], beginf[base + x1 + 1]):
                        if ptype[b] != TYPE_FLUID:
                            continue
                        drx = np.float32(pax - pos[b, 0])
                        dry = np.float32(pay - pos[b, 1])
                        drz = np.float32(paz - pos[b, 2])
                        rr2 = drx * drx + dry * dry + drz * drz
                        if rr2 <= fourh2 and rr2 >= np.float32(KERNEL_R2_MIN):
                            fac = wendland_fac(rr2, h, bwenh)
                            dvx = vel[a, 0] - vel[b, 0]
                            dvy = vel[a, 1] - vel[b, 1]
                            dvz = vel[a, 2] - vel[b, 2]
                            dot = drx * dvx + dry * dvy + drz * dvz
                            c_p, c_v = momentum_coefs(press[a], press[b], rho[a], rho[b], mass[b], rr2, dot,
                                                      dot / (rr2 + eta2), alpha, cs0, h, True,
                                                      KERNEL_WENDLAND, h, zero, zero, zero)
                            c = (c_p - c_v) * fac
                            ax += c * drx
                            ay += c * dry
                            az += c * drz
        out[k, 0] = ax * massb
        out[k, 1] = ay * massb
        out[k, 2] = az * massb


def _flag(el, default=True) -> bool:
    v = el.get("active") if el is not None else None
    return default if v is None else v.strip().lower() in ("true", "1")


@dataclass
class GaugeTiming:
    """computedt, computetime, output, outputdt, outputtime of one gauge."""

    computedt: float
    cstart: float
    cend: float
    output: bool
    outputdt: float
    ostart: float
    oend: float
    next_compute: float = 0.0
    next_output: float = 0.0


@dataclass
class Gauge:
    """One gauge: kind, name, geometry, timing and its recorded rows."""

    kind: str
    name: str
    timing: GaugeTiming
    geo: dict
    rows: list = field(default_factory=list)

    @property
    def filename(self) -> str:
        prefix = {"velocity": "GaugesVel", "swl": "GaugesSWL", "maxz": "GaugesMaxZ", "force": "GaugesForce"}
        return f"{prefix[self.kind]}_{self.name}.csv"


HEADERS = {
    "swl": "time [s];swlx [m];swly [m];swlz [m];pos0x [m];pos0y [m];pos0z [m];pos2x [m];pos2y [m];pos2z [m]",
    "velocity": "time [s];velx [m/s];vely [m/s];velz [m/s];posx [m];posy [m];posz [m]",
    "maxz": "time [s];zmax [m];posx [m];posy [m];posz [m]",
    "force": "time [s];force [N];forcex [N];forcey [N];forcez [N]",
}


def _g(v: float) -> str:
    return f"{v:g}"


class GaugeSystem:
    """The gauges of a case, computed on a :class:`solver.simulation.Simulation`.

    Parameters
    ----------
    special : ``<special>`` element of Case.xml (or None).
    case, cfg : Case.xml model and run configuration.
    file : Case.xml path (named in errors).
    """

    def __init__(self, special: etree._Element | None, case, cfg, file: str):
        self.cfg = cfg
        self.case = case
        self.kc = KernelConstants.compute(cfg.h, 3 if cfg.dim3 else 2)
        self.gauges: list[Gauge] = []
        self.warnings: list[str] = []
        node = None if special is None else special.find("gauges")
        if node is None or not _flag(node):
            return
        if int(cfg.p("Kernel")) == 1:
            self.warnings.append("The kernel Cubic Spline is not available in GaugeSystem, so kernel "
                                 "Wendland is used.")
        tmax, tout = float(cfg.p("TimeMax")), float(cfg.p("TimeOut"))
        default = node.find("default")
        for el in node:
            if not isinstance(el.tag, str) or el.tag == "default" or not _flag(el):
                continue
            if el.tag not in HEADERS:
                # a run without a gauge the case asks for would look complete: refuse it
                what = "is not supported yet" if el.tag == "mesh" else "is unknown"
                raise DsphError(f"gauge <{el.tag}> {what} (supported: {', '.join(HEADERS)})", file=file,
                                line=el.sourceline, element=el.tag)
            name = el.get("name") or f"{el.tag}{len(self.gauges)}"

            def setting(tag, attr="value", dflt=None):
                for src in (el, default):
                    if src is not None:
                        s = src.find(tag)
                        if s is not None and s.get(attr) is not None:
                            if tag == "output":
                                return s.get(attr)
                            try:
                                return float(s.get(attr))
                            except ValueError:
                                raise DsphError(f"expected a number in {attr}", file=file, line=s.sourceline,
                                                element=tag) from None
                return dflt

            out = setting("output")
            timing = GaugeTiming(
                computedt=setting("computedt", dflt=tout), cstart=setting("computetime", "start", 0.0),
                cend=setting("computetime", "end", tmax),
                output=str(out).strip().lower() in ("true", "1") if out is not None else False,
                outputdt=setting("outputdt", dflt=tout), ostart=setting("outputtime", "start", 0.0),
                oend=setting("outputtime", "end", tmax))
            self.gauges.append(Gauge(el.tag, name, timing, self._geometry(el, file)))

    def _geometry(self, el, file) -> dict:
        def vec(tag):
            s = el.find(tag)
            if s is None:
                raise DsphError(f"gauge {el.tag} needs <{tag} x= y= z=>", file=file, line=el.sourceline,
                                element=el.tag)
            return np.array([float(s.get(a, 0)) for a in "xyz"])

        dp = self.cfg.dp
        mf = self.cfg.massfluid
        if el.tag == "swl":
            pd_ = el.find("pointdp")
            step = float(pd_.get("value")) if pd_ is not None and pd_.get("value") else \
                dp * float(pd_.get("coefdp", 1.0)) if pd_ is not None else dp
            ml = el.find("masslimit")
            coef = 0.5 if self.cfg.dim3 else 0.4
            limit = float(ml.get("value")) if ml is not None and ml.get("value") else \
                mf * float(ml.get("coef", coef)) if ml is not None else mf * coef
            p0, p2 = vec("point0"), vec("point2")
            npt = int(round(np.linalg.norm(p2 - p0) / step))
            return dict(p0=p0, p2=p2, npt=npt, limit=limit,
                        points=p0 + np.outer(np.arange(npt + 1), (p2 - p0) / max(npt, 1)))
        if el.tag == "velocity":
            return dict(point=vec("point"))
        if el.tag == "maxz":
            dl = el.find("distlimit")
            dist = 2 * self.cfg.h
            if dl is not None:
                if dl.get("value"):
                    dist = float(dl.get("value"))
                elif dl.get("coefdp"):
                    dist = dp * float(dl.get("coefdp"))
                else:
                    dist = self.cfg.h * float(dl.get("coefh", 2))
            hg = el.find("height")
            return dict(p0=vec("point0"), height=float(hg.get("value")) if hg is not None else math.inf,
                        dist=dist)
        tg = el.find("target")
        if tg is None or tg.get("mkbound") is None:
            raise DsphError("force gauge needs <target mkbound=>", file=file, line=el.sourceline,
                            element="force")
        mkb = int(tg.get("mkbound"))
        if not any(b.mktype == mkb and b.kind in ("fixed", "moving") for b in self.case.blocks):
            raise DsphError(f"no fixed or moving block with mkbound={mkb}", file=file, line=tg.sourceline,
                            element="target")
        return dict(mkbound=mkb)

    # -- measuring ---------------------------------------------------------------------------
    def measure(self, sim, first: bool = False) -> None:
        """Compute the gauges due at the simulation's current time."""
        t = sim.time
        for g in self.gauges:
            tm = g.timing
            if not (first or (tm.cstart <= t <= tm.cend and t >= tm.next_compute)):
                continue
            values = self._compute(g, sim)
            tm.next_compute = (math.floor(t / tm.computedt + 1e-9) + 1) * tm.computedt if tm.computedt else t
            if tm.output and (first or (tm.ostart <= t <= tm.oend and t >= tm.next_output)):
                g.rows.append((t, values))
                tm.next_output = (math.floor(t / tm.outputdt + 1e-9) + 1) * tm.outputdt if tm.outputdt else t

    @staticmethod
    def _shifts(sim) -> np.ndarray:
        """Periodic image offsets the kernel sums visit (one zero shift without periodicity)."""
        return np.zeros((1, 3)) if sim.periodic is None else sim.periodic.shifts

    def _compute(self, g: Gauge, sim) -> list[float]:
        st, grid, cfg = sim.state, sim.grid, self.cfg
        n = st.np
        h = self.kc.h
        if g.kind in ("swl", "velocity"):
            pts = g.geo["points"] if g.kind == "swl" else g.geo["point"][None, :]
            out = np.zeros((len(pts), 5))
            point_sums(pts, self._shifts(sim), st.pos[:n], st.vel[:n], st.rho[:n], st.ptype[:n], st.mass[:n],
                       grid.beginf, grid.mapmin, grid.scell, grid.ncx, grid.ncy, grid.ncz, h, self.kc.awen,
                       cfg.dim3, out)
            if g.kind == "velocity":
                v = out[0, 2:] / out[0, 1] if out[0, 1] > 0 else np.zeros(3)
                return [*v, *g.geo["point"]]
            mass = out[:, 0]
            limit = g.geo["limit"]
            surf = g.geo["p2"]
            above = np.nonzero(mass > limit)[0]
            if len(above):
                below = np.nonzero((mass < limit) & (np.arange(len(mass)) > above[0]))[0]
                if len(below):
                    j = below[0]
                    i = j - 1
                    f = (limit - mass[i]) / (mass[j] - mass[i])
                    surf = g.geo["points"][i] + f * (g.geo["points"][j] - g.geo["points"][i])
            return [*surf, *g.geo["p0"], *g.geo["p2"]]
        if g.kind == "maxz":
            p0 = g.geo["p0"]
            fl = st.ptype[:n] == TYPE_FLUID
            d = np.hypot(st.pos[:n, 0] - p0[0], 0 if not cfg.dim3 else st.pos[:n, 1] - p0[1])
            z = st.pos[:n, 2]
            m = fl & (d <= g.geo["dist"]) & (z >= p0[2]) & (z <= p0[2] + g.geo["height"])
            return [float(z[m].max()) if m.any() else float(p0[2]), *p0]
        sel = np.nonzero((st.mk[:sim.npb] == g.geo["mkbound"]))[0]
        # Artificial viscosity enters the gauge only with ViscoTreatment=1 (laminar: pressure only).
        alpha = sim.cte[C_VISCOB] if sim.visco_kind == 1 else np.float32(0.0)
        out = np.zeros((len(sel), 3), dtype=np.float32)
        # press is a work array of the last interaction, left in the particle order before the
        # division that ended the step: recompute it for the current order and densities.
        compute_pressure(st.rho, n, sim.cte[C_RHO0], np.float32(cfg.b), np.float32(cfg.gamma), st.press)
        boundary_force(sel, self._shifts(sim), st.pos, st.vel, st.rho, st.press, st.ptype, st.mass,
                       np.float32(cfg.massbound), grid.beginf, grid.mapmin, grid.scell, grid.ncx, grid.ncy,
                       grid.ncz, h, self.kc.bwenh, sim.cte[C_ETA2], np.float32(cfg.cs0), alpha, cfg.dim3, out)
        f = out.astype(np.float64).sum(axis=0)
        return [float(np.linalg.norm(f)), *f]

    def save(self, dirout: Path) -> list[str]:
        """Rewrite every output CSV; returns the file names."""
        names = []
        for g in self.gauges:
            if not g.timing.output:
                continue
            lines = [HEADERS[g.kind]] + [";".join([f"{t:f}", *(_g(v) for v in vals)]) for t, vals in g.rows]
            write_text(Path(dirout) / g.filename, "\n".join(lines) + "\n")
            names.append(g.filename)
        return names
