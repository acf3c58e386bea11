"""Periodic boundaries (solver-numerics.md §6; solver/periodic.py): images in the neighbour search.

* A periodic pass equals the ordinary pass run on the explicitly tiled particle set (3 x 3 copies
  shifted by the offset vectors, increments included), at the middle tile.
* On a uniform periodic lattice the particles next to the seam get the same density rate and
  force as those in the middle.
* A particle leaving through a periodic side is wrapped by the offset vector (with increments).
"""
import numpy as np
import pytest

from dsph.errors import DsphError
from particle_sets import constants, in_input_order, interact, particle_state, tait_pressure
from solver.interaction import NO_IMAGES
from solver.periodic import Periodicity, wrap_positions

DP = 0.02
H = DP * np.sqrt(2.0)
RHO0, GAMMA, B, CS0 = 1000.0, 7.0, 1.0e5, np.sqrt(7.0 * 1.0e5 / 1000.0)
MF = RHO0 * DP * DP


def run_passes(pos, vel, rho, ptype, mapmin, mapmax, periodic=None, visco_kind=1, ddt=2):
    """One interaction of the set (the passes' per-particle sums); results in input order."""
    st, npb, grid = particle_state(pos, vel, rho, ptype, MF, mapmin, mapmax, np.float32(2 * H))
    cte = constants(h=H, cs0=CS0, visco=0.05, b=B, rho0=RHO0, gamma=GAMMA, massfluid=MF, massbound=MF)
    tait_pressure(st, RHO0, B, GAMMA)
    images = NO_IMAGES if periodic is None else (periodic.shifts, grid.mapmin, grid.scell)
    interact(st, npb, grid, cte, visco_kind=visco_kind, ddt=ddt, images=images)
    return in_input_order(st, "ace"), in_input_order(st, "ar")


def lattice(nx, nz, jitter=0.0, seed=1):
    rng = np.random.default_rng(seed)
    x, z = np.meshgrid((np.arange(nx) + 0.5) * DP, (np.arange(nz) + 0.5) * DP)
    pos = np.zeros((nx * nz, 3))
    pos[:, 0] = x.ravel()
    pos[:, 2] = z.ravel()
    pos[:, [0, 2]] += jitter * DP * rng.uniform(-1, 1, (nx * nz, 2))
    return pos


@pytest.mark.parametrize("keys", [
    {"XPeriodicIncZ": 0.0, "ZPeriodicIncX": 0.0},
    {"XPeriodicIncZ": 0.013, "ZPeriodicIncX": -0.021},
    {"XZPeriodic": ""},
])
def test_periodic_pass_equals_tiled_set(keys):
    """Fluid periodic in x and z (with increments): the image search gives the sums of the
    explicitly tiled set; only the order of the float32 terms differs."""
    nx, nz = 8, 7
    rng = np.random.default_rng(5)
    pos = lattice(nx, nz, jitter=0.2)
    n = len(pos)
    vel = rng.normal(0, 0.3, (n, 3)).astype(np.float32)
    vel[:, 1] = 0
    rho = rng.uniform(995, 1005, n).astype(np.float32)
    per = Periodicity.from_params(keys, dim3=False)
    lo = np.array([0.0, -H, 0.0])
    hi = np.array([nx * DP, H, nz * DP])
    lo, hi = per.domain(lo, hi, [DP / 2, 0, DP / 2], [(nx - 0.5) * DP, 0, (nz - 0.5) * DP], DP)
    ace, ar = run_passes(pos, vel, rho, [3] * n, lo, hi, per)
    sx, sz = per.shift_axes[0], per.shift_axes[2]
    tiles = [pos + i * sx + k * sz for k in (-1, 0, 1) for i in (-1, 0, 1)]
    big = np.concatenate(tiles)
    ace_t, ar_t = run_passes(big, np.tile(vel, (9, 1)), np.tile(rho, 9), [3] * (9 * n), big.min(0) - DP,
                             big.max(0) + DP)
    mid = slice(4 * n, 5 * n)
    scale_a = np.abs(ace_t[mid]).max()
    np.testing.assert_allclose(ace, ace_t[mid], rtol=0, atol=1e-5 * scale_a)
    np.testing.assert_allclose(ar, ar_t[mid], rtol=0, atol=1e-5 * np.abs(ar_t[mid]).max())


def test_uniform_periodic_lattice_seam_equals_middle():
    """Uniform fluid lattice periodic in x between two DBC walls: density rate and force do not
    depend on x, the seam columns included."""
    nx, nz = 10, 6
    fl = lattice(nx, nz)
    walls = np.concatenate([lattice(nx, 3) - [0, 0, 3 * DP], lattice(nx, 3) + [0, 0, nz * DP]])
    pos = np.concatenate([walls, fl])
    ptype = [0] * len(walls) + [3] * len(fl)
    n = len(pos)
    vel = np.zeros((n, 3), np.float32)
    vel[len(walls):, 0] = 0.1 * np.sin(np.pi * fl[:, 2] / (nz * DP))   # shear flow along x
    rho = np.full(n, 1001.0, np.float32)
    per = Periodicity.from_params({"XPeriodicIncY": 0.0}, dim3=False)
    lo, hi = per.domain(pos.min(0) - 0.05 * H, pos.max(0) + 0.05 * H, pos.min(0), pos.max(0), DP)
    assert hi[0] - lo[0] == pytest.approx(nx * DP)
    ace, ar = run_passes(pos, vel, rho, ptype, lo, hi, per, visco_kind=3, ddt=0)
    tol_a = 1e-5 * np.abs(ace).max()
    col = np.rint((pos[:, 0] - DP / 2) / DP).astype(int)
    layer = np.rint((pos[:, 2] - DP / 2) / DP).astype(int)
    for lay in np.unique(layer):
        sel = layer == lay
        seam = sel & ((col == 0) | (col == nx - 1))
        middle = sel & (col == nx // 2)
        assert seam.sum() == 2 and middle.sum() == 1
        np.testing.assert_allclose(ar[seam], ar[middle][0], rtol=0, atol=1e-4)   # float32 round-off
        np.testing.assert_allclose(ace[seam], np.broadcast_to(ace[middle][0], (2, 3)), rtol=0, atol=tol_a)
        assert np.abs(ace[sel, 0] - ace[middle, 0][0]).max() <= tol_a
    # Without periodicity the seam columns see a free surface: the test would notice.
    ace0, ar0 = run_passes(pos, vel, rho, ptype, pos.min(0) - 0.05 * H, pos.max(0) + 0.05 * H)
    assert np.abs(ar0[col == 0] - ar0[col == nx // 2]).max() > 1e-2
    assert np.abs(ace0[col == 0] - ace0[col == nx // 2]).max() > 1e3 * tol_a


def test_wrap_crossing_seam_with_increment():
    per = Periodicity.from_params({"XPeriodicIncZ": 0.1}, dim3=False)
    lo, hi = per.domain([0.0, -0.1, -1.0], [1.0, 0.1, 2.0], [0.05, 0, 0], [0.95, 0, 1], 0.1)
    assert (lo[0], hi[0]) == pytest.approx((0.0, 1.0))
    pos = np.array([[1.02, 0.0, 0.5], [-0.01, 0.0, 0.5], [0.5, 0.0, 0.5], [-0.03, 0.0, 1.95]])
    out = np.zeros(4, np.uint8)
    wrap_positions(0, 4, pos, out, lo, hi - lo, per.axes, per.shift_axes)
    np.testing.assert_allclose(pos[:3], [[0.02, 0.0, 0.4], [0.99, 0.0, 0.6], [0.5, 0.0, 0.5]])
    assert list(out) == [0, 0, 0, 1]       # the increment carries the last one out in z


def test_refusals():
    with pytest.raises(DsphError, match="Y is not allowed"):
        Periodicity.from_params({"YPeriodicIncX": 0.0}, dim3=False)
    per = Periodicity.from_params({"XPeriodicIncZ": 0.0}, dim3=False)
    per.domain([0, 0, 0], [1, 0, 1], [0, 0, 0], [0.05, 0, 1], 0.05)
    with pytest.raises(DsphError, match="longer than 4h"):
        per.check_size(0.05)
    assert Periodicity.from_params({"Visco": 0.1}, dim3=False) is None
