"""The three SPH interaction passes of one force computation (solver-numerics.md §2).

* fluid pass: every particle ``a`` of the fluid block ``[npb, np)`` (fluid and floating) gathers
  from fluid/floating cells (pass "fluid-fluid") then from fixed/moving cells ("fluid-bound");
  it gets acceleration (no gravity), :math:`\\dot\\rho` (continuity + density diffusion) and the
  viscous dt term.
* bound pass: every boundary particle gathers :math:`\\dot\\rho` and the viscous dt term from
  fluid/floating neighbours only (DBC, §2.8).  Boundary–boundary pairs are never visited.

Each pass is compiled once per feature set by :func:`make_passes` (dimension, kernel,
viscosity, density diffusion, floating bodies): options are compile-time constants, so there is
no per-pair branching on them.  Pair arithmetic is float32 as in DualSPHysics (§0); positions
are float64 and their differences are cast to float32.  Each particle's sums run over its
neighbours in the fixed cell order (z, y, contiguous x strip, cell-sorted particles), in a
``prange`` over target particles without atomics: results do not depend on the thread count.

Speed (``benchmarks/run_all.py``): the neighbours are read from a packed copy with one array
per component (:func:`pack_pairdata`), and each x strip is one branch-free loop over whole
blocks of :data:`VW` candidates, masked outside the support, which LLVM vectorises (8 float32
lanes).  The sums are reassociated by the vectoriser, so they differ from a sequential sum by
float32 rounding (the same lane order every run; agreement with DualSPHysics is unchanged, see
tests/test_solver_fixtures.py).

The float32 constants travel in one array indexed by the ``C_*`` names below
(:func:`pack_constants`); kernel functions and constants come from :mod:`dsph.kernels`
(Wendland: KA=awen, KB=bwenh; cubic: KA..KF = a2, c1, d1, c2, a24, 1/W(Δp)).
"""
from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import njit, prange, types
from numba.extending import intrinsic

from dsph.constants import TYPE_FIXED, TYPE_FLOATING, TYPE_FLUID, VISCO_ARTIFICIAL, VISCO_LAMINARSPS
from dsph.kernels import KERNEL_WENDLAND, KernelConstants
from dsph.kernels import kernel_fac as _kernel_fac
from dsph.momentum import laminar_coef, momentum_coefs
from solver.density_diffusion import fourtakas, molteni, root_series
from solver import inline_copy  # noqa: F401  (before the first compile: see its docstring)

# Indices into the float32 constant array.
C_H, C_FOURH2, C_ETA2, C_KA, C_KB, C_KC, C_KD, C_KE, C_KF = range(9)
C_CS0, C_VISCO, C_VISCOB, C_DDTKHCS0, C_DDTGZ, C_RHO0, C_INVGAMMA = range(9, 16)
C_MASSF, C_MASSB, C_MASSF12 = range(16, 19)
C_ROOT1, C_ROOT2, C_ROOT3, C_ROOT4 = range(19, 23)   # series of (1+u)^(1/gamma), solver.density_diffusion
N_CONSTANTS = 23


ALMOSTZERO = np.float32(1e-18)
#: Strip loops run over whole blocks of VW candidates (the tail masked), so they vectorise with
#: no scalar remainder; the packed pair data has PAD >= VW harmless rows after the last particle.
VW = 8
PAD = 16
#: Reassociation lets LLVM vectorise the neighbour sums (as DualSPHysics is built with fast-math);
#: no NaN/inf assumptions, so a NaN still reaches the checks after the step.
FASTMATH = {"reassoc", "nsz"}


def pack_constants(*, h: float, kernel: int, dim3: bool, cs0: float, visco: float,
                   visco_bound_factor: float, ddt_value: float, gz: float, b: float, rho0: float,
                   gamma: float, massfluid: float, massbound: float) -> np.ndarray:
    """Float32 constant array of the interaction (solver-numerics §1.2).

    ``eta2 = (0.1 h)^2``, kernel support ``(2h)^2``, DDT prefactor
    ``DDTkh·cs0 = δ·2h·cs0`` and ``DDTgz = ρ0|gz|/B``.
    """
    c = np.zeros(N_CONSTANTS, dtype=np.float32)
    hf = float(np.float32(h))
    c[C_H] = hf
    c[C_FOURH2] = np.float32(2.0 * hf) ** 2
    c[C_ETA2] = np.float32(0.1 * hf) ** 2
    k = KernelConstants.compute(hf, 3 if dim3 else 2)
    if kernel == KERNEL_WENDLAND:
        c[C_KA], c[C_KB] = k.awen, k.bwenh
    else:
        c[C_KA:C_KF + 1] = (k.cubic_a2, k.cubic_c1, k.cubic_d1, k.cubic_c2, k.cubic_a24, k.cubic_od_wdeltap)
    c[C_CS0] = cs0
    c[C_VISCO] = visco
    c[C_VISCOB] = np.float32(visco) * np.float32(visco_bound_factor)
    # DDTkh = KernelSize * DensityDTvalue in float, then times (float)Cs0 in the pair loop.
    c[C_DDTKHCS0] = np.float32(np.float32(2.0 * hf) * np.float32(ddt_value)) * np.float32(cs0)
    c[C_DDTGZ] = rho0 * abs(gz) / b
    c[C_RHO0] = rho0
    c[C_INVGAMMA] = np.float32(1.0) / np.float32(gamma)
    c[C_MASSF] = massfluid
    c[C_MASSB] = massbound
    c[C_MASSF12] = np.float32(massfluid) * np.float32(1.2)
    c[C_ROOT1:C_ROOT4 + 1] = root_series(gamma)
    return c


@njit(cache=True, error_model="numpy")
def kernel_fac(rr2, cte, kernel):
    """:math:`F=\\frac1r\\frac{dW}{dr}` of the chosen kernel from the packed constants
    (:func:`dsph.kernels.kernel_fac`; KB is bwenh for Wendland, KB, KC, KD are c1, d1, c2 for the
    cubic spline)."""
    return _kernel_fac(rr2, kernel, cte[C_H], cte[C_KB], cte[C_KB], cte[C_KC], cte[C_KD])


@intrinsic
def f32_bits(typingctx, x):
    """The bits of a float32 as an int32 (an LLVM bitcast): for x >= 0 the integer order is the
    float order, so a maximum over non-negative floats can be an integer maximum (which vectorises;
    a float maximum does not without dropping NaN semantics)."""
    if x != types.float32:
        return None

    def codegen(context, builder, sig, args):
        return builder.bitcast(args[0], ir.IntType(32))
    return types.int32(types.float32), codegen


@intrinsic
def bits_f32(typingctx, x):
    """Inverse of :func:`f32_bits`."""
    if x != types.int32:
        return None

    def codegen(context, builder, sig, args):
        return builder.bitcast(args[0], ir.FloatType())
    return types.float32(types.int32), codegen


def new_pairdata(n: int) -> tuple:
    """Packed neighbour data for up to ``n`` particles plus :data:`PAD` rows of padding.

    ``(px, py, pz, vx, vy, vz, rho, press, mass, ptype, tau)``: float64 positions, float32
    velocities, density, pressure, mass, uint8 type, (n+PAD, 6) float32 SPS stress.  One array per
    component, so the strip loops read contiguous memory.
    """
    m = n + PAD
    return (np.full(m, 1e30), np.full(m, 1e30), np.full(m, 1e30), np.zeros(m, np.float32),
            np.zeros(m, np.float32), np.zeros(m, np.float32), np.ones(m, np.float32),
            np.zeros(m, np.float32), np.ones(m, np.float32), np.full(m, TYPE_FLUID, np.uint8),
            np.zeros((m, 6), np.float32))


@njit(cache=True, parallel=True, error_model="numpy")
def pack_pairdata(n, pos, vel, rho, press, ptype, mass, tau, sps, pk):
    """Copy particles ``[0, n)`` into the packed arrays ``pk`` (:func:`new_pairdata`), and make the
    :data:`PAD` rows after them harmless (far away, at rest, unit density) for the masked tails
    of the strip loops."""
    px, py, pz, vx, vy, vz, rh, pr, ms, pt, tu = pk
    for p in prange(n):
        px[p] = pos[p, 0]
        py[p] = pos[p, 1]
        pz[p] = pos[p, 2]
        vx[p] = vel[p, 0]
        vy[p] = vel[p, 1]
        vz[p] = vel[p, 2]
        rh[p] = rho[p]
        pr[p] = press[p]
        ms[p] = mass[p]
        pt[p] = ptype[p]
        if sps:
            for k in range(6):
                tu[p, k] = tau[p, k]
    for p in range(n, n + PAD):
        px[p] = 1e30
        py[p] = 1e30
        pz[p] = 1e30
        vx[p] = 0.0
        vy[p] = 0.0
        vz[p] = 0.0
        rh[p] = 1.0
        pr[p] = 0.0
        ms[p] = 1.0
        pt[p] = TYPE_FLUID
        for k in range(6):
            tu[p, k] = 0.0


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def _candidate(b, b1, pax, pay, paz, px, py, pz, fourh2, dim3):
    """``(r_ab, r^2, inside)`` of candidate b in float32; outside the support (or past the strip end
    ``b1``) ``r = 0`` and ``r^2 = 4h^2``, which makes every pair term exactly zero."""
    zero = np.float32(0.0)
    drx = np.float32(pax - px[b])
    dry = np.float32(pay - py[b]) if dim3 else zero
    drz = np.float32(paz - pz[b])
    if dim3:
        rr2 = drx * drx + dry * dry + drz * drz
    else:
        rr2 = drx * drx + drz * drz
    inside = (rr2 <= fourh2) & (rr2 >= ALMOSTZERO) & (b < np.uint64(b1))
    return (drx if inside else zero, dry if inside else zero, drz if inside else zero,
            rr2 if inside else fourh2, inside)


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _pair_sums(b0, b1, pax, pay, paz, vax, vay, vaz, rhoa, pra, pk, cte, acc, taua, dim3, kernel, visco_kind,
               ddt, ddt_series, floating, shift, boundp2, bound_target, mdbc):
    """Sum the contributions of particles ``b0..b1`` (one contiguous cell strip) on particle a.

    ``acc`` = (ace.x, ace.y, ace.z, rhodot, ddt sum, viscdt max (float bits, :func:`f32_bits`),
    DDT cancellations, gradC.x, gradC.y, gradC.z, div r, shifting cancellations, and with
    Laminar+SPS the velocity-gradient sums xx, xy+yx, xz+zx, yy, yz+zy, zz); the updated tuple is
    returned.  A fluid or floating target (``bound_target`` False) gets: momentum §2.3 (pressure
    :math:`(p_a+p_b)/(\\rho_a\\rho_b)` + tensile term), viscosity §2.4/2.5, continuity §2.6
    (:math:`m_b\\mathbf v_{ab}\\cdot\\nabla W\\,\\rho_a/\\rho_b`), DDT §2.7 (a DBC neighbour cancels
    DDT 1 and 2, a light floating neighbour cancels DDT 1, DDT 2/3 skip floating neighbours),
    viscous dt term §2.9, shifting sums of §8 (:math:`\\nabla C_a=\\sum_b V_b\\nabla_aW_{ab}`,
    :math:`\\nabla\\cdot\\mathbf r_a=-\\sum_b V_b\\mathbf r_{ab}\\cdot\\nabla_aW_{ab}`), cancelled by
    any boundary or floating neighbour (mode 1) or fixed neighbour (mode 2); Laminar+SPS (§2.5)
    with ``taua`` = :math:`\\tilde\\tau_a` (xx, xy, xz, yy, yz, zz) and the packed
    :math:`\\tilde\\tau` (0 for boundary and floating neighbours).  ``boundp2``: the strip holds
    boundary (fixed or moving) particles.  A boundary target (``bound_target``, DBC §2.8) gets
    the continuity sum and the viscous dt term only.

    ``floating``: 0 no floating bodies, 1 bodies in terms of SPH, and for collision-free bodies
    (RigidAlgorithm=0, FTMODE_Ext of 5.4 JSphCpu::InteractionForcesFluid/Bound) 2 for a fluid
    target, 3 for a boundary target (floating neighbours skipped), 4 for a floating target
    (boundary and floating neighbours skipped): a skipped pair gives nothing (no force,
    continuity or viscous dt term).

    ``mdbc`` (:mod:`solver.mdbc`, boundary neighbours of a fluid or floating target only): 0 DBC;
    :data:`MDBC_VEL0` mDBC, a boundary neighbour adds to Molteni's DDT 1 instead of cancelling it
    (5.4 cancels only under DBC); :data:`MDBC_SLIP` also the slip modes 2 and 3: the boundary
    neighbour's mass is the packed ``mass[b]`` (0 for a ghost node out of the fluid) and the
    viscosity (and viscous dt term) uses its tangential velocity, packed in ``tau[b, 0:3]`` (the
    stress rows of boundary particles are never read otherwise), while continuity keeps its own
    velocity (5.4 built with MDBC2_KEEPVEL).

    The loop runs over whole blocks of :data:`VW` candidates without branches, so that it
    vectorises: a candidate outside the support (or past ``b1``, in the next strip or the padding)
    gets :math:`\\mathbf r=0`, :math:`r^2=4h^2`, which makes every term exactly zero.
    """
    px, py, pz, vx, vy, vz, rho, press, mass, ptype, tau = pk
    fourh2 = cte[C_FOURH2]
    eta2 = cte[C_ETA2]
    zero = np.float32(0.0)
    if floating == 4 and boundp2:
        b1 = b0                             # an empty strip (no early return: the function is inlined)
    acx, acy, acz, arp, dl, visc, ncancel, sgx, sgy, sgz, sdiv, nscancel, gxx, gxy, gxz, gyy, gyz, gzz = acc
    # Unsigned indices: no negative-index wraparound, so the loads stay contiguous vector loads.
    for b in range(np.uint64(b0), np.uint64(b0 + ((b1 - b0 + VW - 1) // VW) * VW)):
        drx, dry, drz, rr2, inside = _candidate(b, b1, pax, pay, paz, px, py, pz, fourh2, dim3)
        if floating >= 3 and not boundp2:
            # a skipped floating neighbour is treated as outside the support: every term is zero
            keep = ptype[b] != TYPE_FLOATING
            inside = inside & keep
            drx, dry, drz = (drx, dry, drz) if keep else (zero, zero, zero)
            rr2 = rr2 if keep else fourh2
        fac = kernel_fac(rr2, cte, kernel)
        frx = fac * drx
        fry = fac * dry
        frz = fac * drz
        ftp2 = False
        if boundp2:
            massb = mass[b] if mdbc == MDBC_SLIP else cte[C_MASSB]
        else:
            massb = cte[C_MASSF]
            if floating:
                ftp2 = inside & (ptype[b] == TYPE_FLOATING)
                massb = mass[b]
                if ddt == 1 and not bound_target:
                    ncancel += np.int32(ftp2 & (massb <= cte[C_MASSF12]))
        rhob = rho[b]
        prb = press[b]
        dvx = vax - vx[b]
        dvy = (vay - vy[b]) if dim3 else zero
        dvz = vaz - vz[b]
        cdvx, cdvy, cdvz = dvx, dvy, dvz
        if mdbc == MDBC_SLIP and boundp2:
            dvx = vax - tau[b, 0]
            dvy = (vay - tau[b, 1]) if dim3 else zero
            dvz = vaz - tau[b, 2]
        if dim3:
            dot = drx * dvx + dry * dvy + drz * dvz
        else:
            dot = drx * dvx + drz * dvz
        dot_rr2 = dot / (rr2 + eta2)
        alpha = cte[C_VISCOB] if boundp2 else cte[C_VISCO]
        if not bound_target:
            # Momentum: pressure, cubic tensile correction, artificial viscosity (dsph.momentum).
            p_vpm, pi_visc = momentum_coefs(pra, prb, rhoa, rhob, massb, rr2, dot, dot_rr2, alpha, cte[C_CS0],
                                            cte[C_H], visco_kind == VISCO_ARTIFICIAL, kernel, cte[C_H],
                                            cte[C_KA], cte[C_KE], cte[C_KF])
            acx += p_vpm * frx
            if dim3:
                acy += p_vpm * fry
            acz += p_vpm * frz
            if visco_kind == VISCO_ARTIFICIAL:
                acx -= pi_visc * frx
                if dim3:
                    acy -= pi_visc * fry
                acz -= pi_visc * frz
        # Continuity.
        if dim3:
            arp += massb * (cdvx * frx + cdvy * fry + cdvz * frz) * (rhoa / rhob)
            dot3 = drx * frx + dry * fry + drz * frz
        else:
            arp += massb * (cdvx * frx + cdvz * frz) * (rhoa / rhob)
            dot3 = drx * frx + drz * frz
        # Density diffusion; its cancellation is counted here and applied by the caller.
        if ddt != 0 and not bound_target:
            if boundp2 and not (ddt == 1 and mdbc != 0):
                if ddt <= 2:
                    ncancel += np.int32(inside)
            elif ddt == 1:
                dl += molteni(rhoa, rhob, massb, dot3, rr2, eta2, cte[C_DDTKHCS0])
            else:
                dd = fourtakas(rhoa, rhob, massb, dot3, rr2, eta2, cte[C_DDTKHCS0], drz, cte[C_DDTGZ],
                               cte[C_RHO0], cte[C_INVGAMMA],
                               (cte[C_ROOT1], cte[C_ROOT2], cte[C_ROOT3], cte[C_ROOT4]), ddt_series)
                dl += zero if ftp2 else dd
        # Shifting sums (boundary neighbours with massbound and their own density).
        if shift != 0 and not bound_target:
            if shift == 1:
                nscancel += np.int32(inside) if boundp2 else np.int32(ftp2)
            elif shift == 2 and boundp2:
                nscancel += np.int32(inside & (ptype[b] == TYPE_FIXED))
            vb = massb / rhob
            sgx += vb * frx
            sgy += vb * fry
            sgz += vb * frz
            sdiv -= vb * dot3
        # Viscous dt term, then laminar viscosity (and SPS).
        vbits = f32_bits(dot_rr2 if dot_rr2 > zero else zero)
        visc = vbits if vbits > visc else visc
        if not bound_target and visco_kind != VISCO_ARTIFICIAL:
            if visco_kind == VISCO_LAMINARSPS:
                # Velocity gradient (-V_b v_ab (x) gradW) and SPS stress term m_b (tau_a+tau_b).gradW.
                volp2 = -massb / rhob
                dv = dvx * volp2
                gxx += dv * frx
                gxy += dv * fry
                gxz += dv * frz
                dv = dvy * volp2
                gxy += dv * frx
                gyy += dv * fry
                gyz += dv * frz
                dv = dvz * volp2
                gxz += dv * frx
                gyz += dv * fry
                gzz += dv * frz
                own = not (boundp2 or ftp2)
                txx = taua[0] + (tau[b, 0] if own else zero)
                txy = taua[1] + (tau[b, 1] if own else zero)
                txz = taua[2] + (tau[b, 2] if own else zero)
                tyy = taua[3] + (tau[b, 3] if own else zero)
                tyz = taua[4] + (tau[b, 4] if own else zero)
                tzz = taua[5] + (tau[b, 5] if own else zero)
                acx += massb * (txx * frx + txy * fry + txz * frz)
                acy += massb * (txy * frx + tyy * fry + tyz * frz)
                acz += massb * (txz * frx + tyz * fry + tzz * frz)
            vtemp = laminar_coef(rr2, eta2, rhoa, rhob, alpha, dot3, massb)
            acx += vtemp * dvx
            if dim3:
                acy += vtemp * dvy
            acz += vtemp * dvz
    return (acx, acy, acz, arp, dl, visc, ncancel, sgx, sgy, sgz, sdiv, nscancel,
            gxx, gxy, gxz, gyy, gyz, gzz)


@njit(cache=True, error_model="numpy")
def strip_reach(cte):
    """Half-width in x of the candidate range of a strip: 2h, widened by 1e-5 so that no pair the
    float32 support test keeps is trimmed."""
    return np.sqrt(np.float64(cte[C_FOURH2])) * 1.00001


@njit(cache=True, error_model="numpy")
def trimmed_strip(begin, c0, c1, px, qx, reach):
    """Particle range of the cells ``c0..c1`` of one row (each cell sorted by x,
    :func:`solver.neighbours.sort_cells_by_x`) without the particles of the first cell left of
    ``qx - reach`` and those of the last cell right of ``qx + reach``."""
    b0 = begin[c0]
    e0 = begin[c0 + 1]
    while b0 < e0 and px[b0] < qx - reach:
        b0 += 1
    b1 = begin[c1 + 1]
    e1 = begin[c1]
    while b1 > e1 and px[b1 - 1] > qx + reach:
        b1 -= 1
    return b0, max(b1, b0)


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def neighbour_sums(begin, cella, shifts, mapmin, scell, ncx, ncy, ncz, pax, pay, paz, va, rhoa,
                   pra, pk, cte, acc, taua, dim3, kernel, visco_kind, ddt, ddt_series, floating, shift,
                   periodic, boundp2, bound_target, mdbc):
    """:func:`_pair_sums` over the neighbours of particle a in one block (``begin``: the boundary
    or the fluid begin table): every x strip of the 3x3(x3) cells around ``cella``, then, with
    ``periodic``, of the cells around each periodic image :math:`\\mathbf r_a-\\mathbf s` for the
    further ``shifts`` (the zero shift first).  Without ``periodic`` the image loop is one pass.
    ``va``: the velocity of a, (vx, vy, vz) (one argument, so that a call stays under 30 and
    numba inlines it)."""
    vax, vay, vaz = va
    nshift = shifts.shape[0] if periodic else 1
    reach = strip_reach(cte)
    for k in range(nshift):
        if k == 0:
            qx, qy, qz = pax, pay, paz
            x0, x1, y0, y1, z0, z1 = cell_ranges(cella[0], cella[1], cella[2], ncx, ncy, ncz, dim3)
        else:
            qx, qy, qz = pax - shifts[k, 0], pay - shifts[k, 1], paz - shifts[k, 2]
            x0, x1, y0, y1, z0, z1 = near_cells(qx, qy, qz, mapmin, scell, ncx, ncy, ncz, dim3)
        if x0 <= x1:
            for z in range(z0, z1 + 1):
                for y in range(y0, y1 + 1):
                    base = ncx * (y + ncy * z)
                    b0, b1 = trimmed_strip(begin, base + x0, base + x1, pk[0], qx, reach)
                    acc = _pair_sums(b0, b1, qx, qy, qz, vax, vay, vaz, rhoa, pra, pk, cte, acc, taua, dim3,
                                     kernel, visco_kind, ddt, ddt_series, floating, shift, boundp2,
                                     bound_target, mdbc)
    return acc


_PASS_CACHE: dict = {}
#: ``floating`` of the passes: no floating bodies, bodies colliding in terms of SPH
#: (RigidAlgorithm=1), collision-free bodies (RigidAlgorithm=0). True / False mean SPH / none.
FT_NONE, FT_SPH, FT_FREE = 0, 1, 2
#: ``mdbc`` of the fluid pass (:func:`_pair_sums`): DBC, mDBC SlipMode 1, mDBC SlipMode 2 or 3.
MDBC_NONE, MDBC_VEL0, MDBC_SLIP = 0, 1, 2


def make_passes(dim3: bool, kernel: int, visco_kind: int, ddt: int, floating: int, shift: int = 0,
                periodic: bool = False, ddt_series: bool = True, mdbc: int = MDBC_NONE):
    """Compiled ``(fluid_pass, bound_pass)`` for one feature set (built once, cached on disk).

    ``floating``: :data:`FT_NONE`, :data:`FT_SPH` or :data:`FT_FREE` (collision-free bodies).

    ``mdbc``: :data:`MDBC_NONE`, :data:`MDBC_VEL0` or :data:`MDBC_SLIP` (:func:`_pair_sums`; the
    bound pass is the same for all three).

    ``ddt_series``: DDT 2/3 take the root of :func:`solver.density_diffusion.fourtakas` from its
    series (vectorises) rather than ``powf``; the caller checks it is exact for the case
    (:func:`solver.density_diffusion.series_is_exact`).

    Both read the neighbours from the packed pair data ``pk`` (:func:`new_pairdata`, filled by
    :func:`pack_pairdata` from the particle arrays before every interaction).
    ``fluid_pass(npb, npt, pk, cell, beginb, beginf, ncx, ncy, ncz, cte, ace, ar, viscdt, shiftacc,
    gradvel, shifts, mapmin, scell)`` writes ``ace[a]``, ``ar[a]``, ``viscdt[a]`` and, with
    shifting (mode 1-3), ``shiftacc[a]`` = (gradC, div r) or ``shiftacc[a, 0] = inf`` when
    shifting is off for a, and with Laminar+SPS the velocity-gradient sums ``gradvel[a]``, for
    ``a in [npb, npt)``; ``bound_pass(npb, pk, cell, beginf, ncx, ncy, ncz, cte, ar, viscdt, shifts,
    mapmin, scell)`` writes ``ar`` and ``viscdt`` of ``[0, npb)``.  ``cell`` holds the (cx, cy, cz)
    cell of every particle, ``beginb``/``beginf`` the first index of every cell in the boundary /
    fluid block (length ncells+1, cell index ``cx + ncx*(cy + ncy*cz)``).  Summation grouping as
    DualSPHysics: ``ace = ff + fb``, ``rhodot = (ff + fb) + (Dff + Dfb)``.

    ``periodic=True`` (:mod:`solver.periodic`) compiles the variant with periodic images: after
    the ordinary cells, the neighbours of ``r_a - s`` for every further row ``s`` of ``shifts``
    ((n, 3) float64 image offsets, the zero shift first) are summed in the cells around that point
    (``mapmin``, ``scell``: the map grid).  The other variants take :data:`NO_IMAGES` and compile
    the image loop out (no per-pair cost).

    The options are constants of the closures below, so each variant is its own compiled code
    (no per-pair branch on them); numba caches each variant on disk, keyed by those constants.
    """
    key = (bool(dim3), int(kernel), int(visco_kind), int(ddt), int(floating), int(shift), bool(periodic),
           bool(ddt_series) and ddt in (2, 3), int(mdbc))
    bkey = (bool(dim3), int(kernel), int(floating), bool(periodic))
    if key not in _PASS_CACHE:
        _PASS_CACHE[key] = _build_fluid_pass(*key)
    if bkey not in _PASS_CACHE:
        _PASS_CACHE[bkey] = _build_bound_pass(*bkey)
    return _PASS_CACHE[key], _PASS_CACHE[bkey]


#: ``(shifts, mapmin, scell)`` of a run without periodic images.
NO_IMAGES = (np.zeros((1, 3)), np.zeros(3), 1.0)


@njit(cache=True, error_model="numpy")
def near_cells(px, py, pz, mapmin, scell, ncx, ncy, ncz, dim3):
    """Clipped cell ranges (x0, x1, y0, y1, z0, z1) around the point (px, py, pz) (an image)."""
    cx = int(np.floor((px - mapmin[0]) / scell))
    cy = int(np.floor((py - mapmin[1]) / scell)) if dim3 else 0
    cz = int(np.floor((pz - mapmin[2]) / scell))
    return cell_ranges(cx, cy, cz, ncx, ncy, ncz, dim3)


@njit(cache=True, error_model="numpy")
def cell_ranges(cx, cy, cz, ncx, ncy, ncz, dim3):
    """The 3x3(x3) cells around cell (cx, cy, cz), clipped to the grid: (x0, x1, y0, y1, z0, z1)."""
    return (max(cx - 1, 0), min(cx + 1, ncx - 1), max(cy - 1, 0) if dim3 else 0,
            min(cy + 1, ncy - 1) if dim3 else 0, max(cz - 1, 0), min(cz + 1, ncz - 1))


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def fluid_particle(a, pk, cella, beginb, beginf, ncx, ncy, ncz, cte, shifts, mapmin, scell, dim3, kernel,
                   visco_kind, ddt, ddt_series, floating, shift, periodic, mdbc):
    """Everything the fluid pass computes for fluid or floating particle ``a``: its fluid-block
    sums (``ff``), then its boundary sums (``fb``), combined as DualSPHysics groups them
    (``ace = ff + fb``, ``rhodot = (ff + fb) + (Dff + Dfb)``, DDT off when a DBC neighbour
    cancels it, shifting off (``inf``) when a neighbour cancels it).

    Returns ``(ace.x, ace.y, ace.z, rhodot, viscdt, gradvel (6), shiftacc (4))``; ace.y is 0 in
    2-D, gradvel is set with Laminar+SPS only and shiftacc with shifting only (else zeros).
    Called from Python with the options as ordinary arguments it computes one particle of any
    variant (the tests do that: one compilation for every option).
    """
    px, py, pz, vx, vy, vz, rho, press, mass, ptype, tau = pk
    zero = np.float32(0.0)
    izero = np.int32(0)
    # A floating particle never gets density diffusion nor shifting.
    own = np.int32(1) if (floating and ptype[a] == TYPE_FLOATING) else izero
    # collision-free bodies: the pair mode of a floating target (see _pair_sums)
    fpair = floating if floating != FT_FREE else (4 if own else 2)
    ff = (zero, zero, zero, zero, zero, izero, own, zero, zero, zero, zero, own,
          zero, zero, zero, zero, zero, zero)
    if visco_kind == VISCO_LAMINARSPS:
        taua = (tau[a, 0], tau[a, 1], tau[a, 2], tau[a, 3], tau[a, 4], tau[a, 5])
    else:
        taua = (zero, zero, zero, zero, zero, zero)
    ff = neighbour_sums(beginf, cella, shifts, mapmin, scell, ncx, ncy, ncz, px[a], py[a], pz[a],
                        (vx[a], vy[a], vz[a]), rho[a], press[a], pk, cte, ff, taua, dim3, kernel, visco_kind,
                        ddt, ddt_series, fpair, shift, periodic, False, False, mdbc)
    fb = (zero, zero, zero, zero, zero, izero, ff[6], zero, zero, zero, zero, ff[11],
          ff[12], ff[13], ff[14], ff[15], ff[16], ff[17])
    fb = neighbour_sums(beginb, cella, shifts, mapmin, scell, ncx, ncy, ncz, px[a], py[a], pz[a],
                        (vx[a], vy[a], vz[a]), rho[a], press[a], pk, cte, fb, taua, dim3, kernel, visco_kind,
                        ddt, ddt_series, fpair, shift, periodic, True, False, mdbc)
    arp = ff[3] + fb[3]
    if ddt != 0 and fb[6] == 0:
        arp += ff[4] + fb[4]
    sps = visco_kind == VISCO_LAMINARSPS
    none6 = (zero, zero, zero, zero, zero, zero)
    gradvel = (fb[12], fb[13], fb[14], fb[15], fb[16], fb[17]) if sps else none6
    if shift != 0 and fb[11] != 0:
        shiftacc = (np.float32(np.inf), zero, zero, zero)
    elif shift != 0:
        shiftacc = (ff[7] + fb[7], ff[8] + fb[8], ff[9] + fb[9], ff[10] + fb[10])
    else:
        shiftacc = (zero, zero, zero, zero)
    return (ff[0] + fb[0], (ff[1] + fb[1]) if dim3 else zero, ff[2] + fb[2], arp, bits_f32(max(ff[5], fb[5])),
            gradvel, shiftacc)


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def bound_particle(a, pk, cella, beginf, ncx, ncy, ncz, cte, shifts, mapmin, scell, dim3, kernel, visco_kind,
                   ddt, ddt_series, floating, shift, periodic):
    """``(rhodot, viscdt)`` of boundary particle ``a`` from its fluid-block neighbours (DBC, §2.8);
    callable from Python as :func:`fluid_particle`."""
    px, py, pz, vx, vy, vz, rho, press, mass, ptype, tau = pk
    zero = np.float32(0.0)
    izero = np.int32(0)
    acc = (zero, zero, zero, zero, zero, izero, izero, zero, zero, zero, zero, izero,
           zero, zero, zero, zero, zero, zero)
    none6 = (zero, zero, zero, zero, zero, zero)
    acc = neighbour_sums(beginf, cella, shifts, mapmin, scell, ncx, ncy, ncz, px[a], py[a], pz[a],
                         (vx[a], vy[a], vz[a]), rho[a], zero, pk, cte, acc, none6, dim3, kernel, visco_kind,
                         ddt, ddt_series, 3 if floating == FT_FREE else floating, shift, periodic, False,
                         True, MDBC_NONE)
    return acc[3], bits_f32(acc[5])


def _build_fluid_pass(dim3, kernel, visco_kind, ddt, floating, shift, periodic, ddt_series, mdbc):
    @njit(cache=True, parallel=True, error_model="numpy", fastmath=FASTMATH)
    def fluid_pass(npb, npt, pk, cell, beginb, beginf, ncx, ncy, ncz, cte, ace, ar, viscdt, shiftacc,
                   gradvel, shifts, mapmin, scell):
        for a in prange(npb, npt):
            r = fluid_particle(a, pk, cell[a], beginb, beginf, ncx, ncy, ncz, cte, shifts, mapmin, scell,
                               dim3, kernel, visco_kind, ddt, ddt_series, floating, shift, periodic, mdbc)
            ace[a, 0] = r[0]
            ace[a, 1] = r[1]
            ace[a, 2] = r[2]
            ar[a] = r[3]
            viscdt[a] = r[4]
            if visco_kind == VISCO_LAMINARSPS:
                for k in range(6):
                    gradvel[a, k] = r[5][k]
            if shift != 0:
                for k in range(4):
                    shiftacc[a, k] = r[6][k]

    return fluid_pass


def _build_bound_pass(dim3, kernel, floating, periodic):
    """The bound pass: continuity and viscous dt only, so the viscosity, DDT and shifting options
    do not enter it (one compiled bound pass serves every variant of the fluid pass)."""
    @njit(cache=True, parallel=True, error_model="numpy", fastmath=FASTMATH)
    def bound_pass(npb, pk, cell, beginf, ncx, ncy, ncz, cte, ar, viscdt, shifts, mapmin, scell):
        for a in prange(npb):
            ar[a], viscdt[a] = bound_particle(a, pk, cell[a], beginf, ncx, ncy, ncz, cte, shifts, mapmin,
                                              scell, dim3, kernel, VISCO_ARTIFICIAL, 0, False, floating, 0,
                                              periodic)

    return bound_pass


def interact_state(passes, pk, st, npb: int, npt: int, grid, cte: np.ndarray, sps: bool = False,
                   images: tuple = NO_IMAGES, repack=None) -> None:
    """One force computation on a :class:`solver.state.ParticleState`: pack ``st`` into ``pk``
    (:func:`pack_pairdata`; then ``repack(pk)`` when given: the mDBC slip modes' boundary mass and
    tangential velocity), then the fluid and the bound pass of ``passes`` (:func:`make_passes`)
    with the cells of ``grid``; ``images`` = (shifts, mapmin, scell) for the periodic variant."""
    fluid_pass, bound_pass = passes
    pack_pairdata(npt, st.pos, st.vel, st.rho, st.press, st.ptype, st.mass, st.tau, sps, pk)
    if repack is not None:
        repack(pk)
    fluid_pass(npb, npt, pk, st.cell, grid.beginb, grid.beginf, grid.ncx, grid.ncy, grid.ncz, cte, st.ace,
               st.ar, st.viscdt, st.shiftacc, st.gradvel, *images)
    bound_pass(npb, pk, st.cell, grid.beginf, grid.ncx, grid.ncy, grid.ncz, cte, st.ar, st.viscdt, *images)


@njit(cache=True, parallel=True, error_model="numpy")
def compute_sps_tau(npb, npt, gradvel, rho, ptype, smag, blin, tau):
    """SPS stress :math:`\\tilde\\tau=\\tau/\\rho` after an interaction [ComputeSpsTau, §2.5].

    .. math:: \\Pi_S=2(S_{xx}^2+S_{yy}^2+S_{zz}^2)+S_{xy}^2+S_{xz}^2+S_{yz}^2,\\quad
              \\nu'=\\text{SpsSmag}\\sqrt{\\Pi_S},\\quad K=\\nu'(S_{xx}+S_{yy}+S_{zz}),\\quad
              Bl=\\text{SpsBlin}\\,\\Pi_S,

    :math:`\\tilde\\tau_{ii}=(2\\nu'S_{ii}-K-Bl)/\\rho`, :math:`\\tilde\\tau_{ij}=\\nu'S_{ij}/\\rho`;
    floating particles keep :math:`\\tilde\\tau=0`.  Used by the next interaction (one-step lag).
    """
    for p in prange(npb, npt):
        if ptype[p] == TYPE_FLOATING:
            for k in range(6):
                tau[p, k] = 0.0
            continue
        sxx, sxy, sxz, syy, syz, szz = (gradvel[p, 0], gradvel[p, 1], gradvel[p, 2], gradvel[p, 3],
                                        gradvel[p, 4], gradvel[p, 5])
        pow1 = sxx * sxx + syy * syy + szz * szz
        prr = pow1 + pow1 + sxy * sxy + sxz * sxz + syz * syz
        visc_sps = smag * np.sqrt(prr)
        sumsps = -(visc_sps * (sxx + syy + szz) + blin * prr)
        twovisc = visc_sps + visc_sps
        one_rho = np.float32(1.0) / rho[p]
        tau[p, 0] = one_rho * (twovisc * sxx + sumsps)
        tau[p, 1] = one_rho * (visc_sps * sxy)
        tau[p, 2] = one_rho * (visc_sps * sxz)
        tau[p, 3] = one_rho * (twovisc * syy + sumsps)
        tau[p, 4] = one_rho * (visc_sps * syz)
        tau[p, 5] = one_rho * (twovisc * szz + sumsps)
