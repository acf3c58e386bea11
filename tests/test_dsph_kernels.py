"""dsph.kernels: normalisation and gradient moment by quadrature (2-D, 3-D, several h), the fac form
against a numerical derivative of W, the coded constants against the exact ones and against the
values the real solver printed in Run.out, float32 arithmetic, and the cubic tensile term."""
import math
import re

import numpy as np
import pytest
from conftest import FIXTURES

from dsph.casexml import read_casexml
from dsph.kernels import (KernelConstants, cubic_fac, cubic_tensil, cubic_wab, wendland_fac, wendland_wab)

HS = [0.01, 0.3, 1.7]
# The coded Wendland constants are 4-5 digit truncations: 0.557 / (7/(4 pi)) = 1 - 7.6e-5 in 2-D.
TOL = {"wendland": 1e-4, "cubic": 1e-6}


def _w(kind, kc, rr2):
    h = float(kc.h)
    if kind == "wendland":
        return wendland_wab(rr2, h, kc.awen)
    return cubic_wab(rr2, h, kc.cubic_a2, kc.cubic_a24)


def _f(kind, kc, rr2):
    h = float(kc.h)
    if kind == "wendland":
        return wendland_fac(rr2, h, kc.bwenh)
    return cubic_fac(rr2, h, kc.cubic_c1, kc.cubic_d1, kc.cubic_c2)


def _radial_nodes(h, n=24):
    """Gauss-Legendre nodes and weights on [0, h] and [h, 2h] (the cubic changes form at r = h)."""
    x, w = np.polynomial.legendre.leggauss(n)
    r = np.concatenate([0.5 * h * (x + 1), h + 0.5 * h * (x + 1)])
    return r, np.concatenate([0.5 * h * w, 0.5 * h * w])


def _angular_nodes(dim, n=32):
    """Unit directions and weights integrating exactly the quadratic forms over the circle / sphere."""
    if dim == 2:
        th = 2 * np.pi * np.arange(n) / n
        return np.stack([np.cos(th), np.sin(th)], axis=1), np.full(n, 2 * np.pi / n)
    mu, wmu = np.polynomial.legendre.leggauss(n // 2)
    ph = 2 * np.pi * np.arange(n) / n
    s = np.sqrt(1 - mu ** 2)
    e = np.stack([np.outer(s, np.cos(ph)), np.outer(s, np.sin(ph)), np.outer(mu, np.ones(n))], axis=-1)
    return e.reshape(-1, 3), np.outer(wmu, np.full(n, 2 * np.pi / n)).ravel()


@pytest.mark.parametrize("kind", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("h", HS)
def test_normalisation(kind, dim, h):
    """The integral of W over its support (r <= 2h) is 1."""
    kc = KernelConstants.compute(h, dim)
    r, wr = _radial_nodes(float(kc.h))
    w = np.array([_w(kind, kc, x * x) for x in r])
    shell = 2 * np.pi * r if dim == 2 else 4 * np.pi * r ** 2
    assert np.sum(wr * shell * w) == pytest.approx(1.0, rel=TOL[kind])
    assert _w(kind, kc, (2 * float(kc.h)) ** 2) == pytest.approx(0.0, abs=1e-12 * _w(kind, kc, 0.0))


@pytest.mark.parametrize("kind", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("h", HS)
def test_gradient_moment(kind, dim, h):
    """The integral of r (x) grad W over the support is -I, with grad W = fac * r (fac = dW/dr / r)."""
    kc = KernelConstants.compute(h, dim)
    r, wr = _radial_nodes(float(kc.h))
    fac = np.array([_f(kind, kc, x * x) for x in r])
    e, we = _angular_nodes(dim)
    # x_i d_j W = fac r^2 e_i e_j ; dV = r^(dim-1) dr dOmega
    radial = np.sum(wr * fac * r ** 2 * r ** (dim - 1))
    tensor = radial * np.einsum("k,ki,kj->ij", we, e, e)
    np.testing.assert_allclose(tensor, -np.eye(dim), rtol=0, atol=TOL[kind])


@pytest.mark.parametrize("kind", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
def test_fac_is_derivative_of_w_over_r(kind, dim):
    kc = KernelConstants.compute(0.3, dim)
    h = float(kc.h)
    for q in (0.1, 0.5, 0.9, 1.3, 1.9):
        r, d = q * h, 1e-6 * h
        dwdr = (_w(kind, kc, (r + d) ** 2) - _w(kind, kc, (r - d) ** 2)) / (2 * d)
        # Wendland: beta_D and alpha_D are truncated separately (-2.7852 vs -5 x 0.557).
        assert _f(kind, kc, r * r) == pytest.approx(dwdr / r, rel=1e-4 if kind == "wendland" else 1e-6)


def test_coded_constants_against_exact():
    for dim, a_exact in ((2, 7 / (4 * math.pi)), (3, 21 / (16 * math.pi))):
        kc = KernelConstants.compute(0.5, dim)
        h = float(kc.h)
        assert float(kc.awen) * h ** dim == pytest.approx(a_exact, rel=1e-4)
        assert float(kc.bwenh) * h ** (dim + 2) == pytest.approx(-5 * a_exact, rel=1e-4)
        cub = 10 / (7 * math.pi) if dim == 2 else 1 / math.pi
        assert float(kc.cubic_a2) * h ** dim == pytest.approx(cub, rel=1e-7)
        assert float(kc.cubic_od_wdeltap) == pytest.approx(1 / (5 / 9 * cub / h ** dim), rel=1e-6)
    assert float(KernelConstants.compute(0.5, 2).kernel_size) == 1.0


@pytest.mark.parametrize("case", ["cylinder_entry_2d", "cylinder_fall_2d", "dambreak_2d"])
def test_constants_equal_solver_runout(case):
    """awen and bwenh as the real solver computed and printed them (float32, 7 digits)."""
    text = (FIXTURES / "solver" / case / "Run.out").read_text()
    kc = KernelConstants.compute(read_casexml(FIXTURES / "gencase" / case / "Case.xml").constants.h, 2)
    assert f"{float(kc.awen):.7g}" == re.search(r"Wendland\.awen=(\S+)", text).group(1)
    assert f"{float(kc.bwenh):.7g}" == re.search(r"Wendland\.bwenh=(\S+)", text).group(1)
    assert f"{float(kc.kernel_size):.7g}" == re.search(r"^KernelSize=(\S+)", text, re.M).group(1)
    lines = text.splitlines()
    i = lines.index('Kernel="Wendland"')
    assert lines[i + 1:i + 3] == kc.runout_lines(2)


def test_cubic_runout_lines():
    kc = KernelConstants.compute(0.5, 2)
    names = [ln.split("=")[0] for ln in kc.runout_lines(1)]
    assert names == ["  Cubic.a1", "  Cubic.aa", "  Cubic.a24", "  Cubic.c1", "  Cubic.c2", "  Cubic.d1",
                     "  Cubic.od_wdeltap"]
    with pytest.raises(ValueError):
        kc.runout_lines(3)


def test_float32_arguments_give_float32_arithmetic():
    f32 = np.float32
    kc = KernelConstants.compute(0.014142135624, 2)
    rr2 = f32(0.0123) ** 2
    qq = f32(np.sqrt(rr2)) / kc.h
    w1 = f32(1) - f32(0.5) * qq
    assert wendland_fac(rr2, kc.h, kc.bwenh) == float(kc.bwenh * w1 * w1 * w1)
    assert wendland_wab(rr2, kc.h, kc.awen) == float(kc.awen * (f32(2) * qq + f32(1)) * w1 * w1 * w1 * w1)


def test_cubic_tensile_correction():
    """At the reference spacing q = 2/3 the weight (W/W_dp)^4 is 1, so T = R_a + R_b."""
    kc = KernelConstants.compute(0.3, 2)
    h = float(kc.h)
    rr2 = (2 * h / 3) ** 2
    args = (rr2, h, kc.cubic_a2, kc.cubic_a24, kc.cubic_od_wdeltap)
    t = cubic_tensil(*args, 1000.0, 1000.0, -500.0, 990.0)
    assert t == pytest.approx(0.01 * 1000 / 1000 ** 2 + (-0.2) * (-500) / 990 ** 2, rel=1e-6)
    # beyond the reference spacing the weight falls as (W/W_dp)^4
    w = cubic_wab(h * h, h, kc.cubic_a2, kc.cubic_a24) * float(kc.cubic_od_wdeltap)
    t2 = cubic_tensil(h * h, h, kc.cubic_a2, kc.cubic_a24, kc.cubic_od_wdeltap, 1000.0, 1000.0, 0.0, 1000.0)
    assert t2 == pytest.approx(w ** 4 * 1e-5, rel=1e-6)
