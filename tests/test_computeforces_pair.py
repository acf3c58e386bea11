"""The force loop on single pairs, against the formulas of solver-numerics §1.3-2.5 written out here."""
from __future__ import annotations

import numpy as np
import pytest

from dsph.cells import build_cell_list
from dsph.kernels import KERNEL_CUBIC, KERNEL_WENDLAND, KernelConstants
from measuretool.forces import VISCO_ARTIFICIAL, VISCO_LAMINAR, ForceModel, boundary_acceleration

H, DIM = 0.02, 2
RA, RB = 1002.0, 1010.0
PA, PB = 500.0, 1500.0
MB = 0.4
CS0 = 30.0


def _ace(dpos, vb, model):
    tpos = np.zeros((1, 3))
    fpos = np.array([dpos], dtype=np.float64)
    kc = KernelConstants.compute(H, DIM)
    cl = build_cell_list(fpos, DIM, size=float(kc.kernel_size))
    return boundary_acceleration(tpos, np.zeros((1, 3), np.float32), np.array([RA], np.float32),
                                 np.array([PA], np.float32), cl, fpos, np.array([vb], np.float32),
                                 np.array([RB], np.float32), np.array([PB], np.float32), MB, kc, model)[0]


def test_pressure_term_wendland():
    d = 0.013                                           # fluid particle below the boundary one
    q = d / H
    fac = -2.7852 / H ** 4 * (1 - q / 2) ** 3           # F = (1/r) dW/dr
    expect_z = -MB * (PA + PB) / (RA * RB) * fac * d    # r_ab = (0, 0, +d)
    got = _ace((0, 0, -d), (0, 0, 0), ForceModel(KERNEL_WENDLAND, VISCO_ARTIFICIAL, 0.0, CS0))
    np.testing.assert_allclose(got, [0, 0, expect_z], rtol=2e-6, atol=1e-9)
    assert got[2] > 0                                   # fluid below pushes the boundary up


def test_artificial_viscosity_uses_2h_and_only_approaching_pairs():
    d, alpha, w = 0.013, 0.1, 2.0
    q = d / H
    fac = -2.7852 / H ** 4 * (1 - q / 2) ** 3
    base = _ace((0, 0, -d), (0, 0, 0), ForceModel(KERNEL_WENDLAND, VISCO_ARTIFICIAL, alpha, CS0))[2]
    # fluid moving up towards the boundary: v_ab . r_ab = (0 - w) d < 0
    dot = -w * d
    mu = 2 * H * dot / (d * d + 0.01 * H * H)
    pi = -alpha * CS0 * mu / ((RA + RB) / 2)
    got = _ace((0, 0, -d), (0, 0, w), ForceModel(KERNEL_WENDLAND, VISCO_ARTIFICIAL, alpha, CS0))[2]
    np.testing.assert_allclose(got - base, -MB * pi * fac * d, rtol=1e-5)
    away = _ace((0, 0, -d), (0, 0, -w), ForceModel(KERNEL_WENDLAND, VISCO_ARTIFICIAL, alpha, CS0))[2]
    assert away == base


def test_laminar_term():
    d, nu, w = 0.011, 1e-3, 1.5
    q = d / H
    fac = -2.7852 / H ** 4 * (1 - q / 2) ** 3
    rdotgrad = fac * d * d
    lam = MB * 4 * nu * rdotgrad / ((RA + RB) * (d * d + 0.01 * H * H))
    base = -MB * (PA + PB) / (RA * RB) * fac * d
    got = _ace((0, 0, -d), (w, 0, 0), ForceModel(KERNEL_WENDLAND, VISCO_LAMINAR, nu, CS0))
    np.testing.assert_allclose(got, [lam * (0 - w), 0, base], rtol=2e-5, atol=1e-9)


@pytest.mark.parametrize("d", [0.015, 0.03])          # both branches (r <= h, r > h)
def test_cubic_kernel_with_tensile_correction(d):
    a2 = 10 / (7 * np.pi * H * H)
    aa = a2 / H
    q = d / H
    if d > H:
        fac = -0.75 * aa * (2 - q) ** 2 / d
        w = 0.25 * a2 * (2 - q) ** 3
    else:
        fac = aa * (-3 * q + 2.25 * q * q) / d
        w = a2 * (1 - 1.5 * q * q + 0.75 * q ** 3)
    wdp = a2 * (1 - 1.5 * (1 / 1.5) ** 2 + 0.75 * (1 / 1.5) ** 3)
    tens = (w / wdp) ** 4 * (0.01 * PA / RA ** 2 + 0.01 * PB / RB ** 2)
    expect = -MB * ((PA + PB) / (RA * RB) + tens) * fac * d
    got = _ace((0, 0, -d), (0, 0, 0), ForceModel(KERNEL_CUBIC, VISCO_ARTIFICIAL, 0.0, CS0))
    np.testing.assert_allclose(got[2], expect, rtol=2e-5)


def test_outside_support_gives_nothing():
    got = _ace((0, 0, -2.0001 * H), (0, 0, 0), ForceModel(KERNEL_WENDLAND, VISCO_ARTIFICIAL, 0.1, CS0))
    assert np.all(got == 0)
