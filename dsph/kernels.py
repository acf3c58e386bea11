r"""SPH kernels of DualSPHysics 5.4: Wendland C2 (``Kernel=2``) and cubic spline (``Kernel=1``).

Scalar numba functions of the squared distance ``rr2`` as ``FunSphKernel.h`` codes them
(solver-numerics.md §1.3), plus :class:`KernelConstants` computed from (h, dim) as the solver does:
in double from the float32 h, then stored as float32 (this reproduces ``Wendland.awen`` and
``Wendland.bwenh`` printed in the fixtures' Run.out).

``W`` is the kernel and ``fac`` = :math:`F=\frac{1}{r}\frac{dW}{dr}` (negative inside the support), so
:math:`\nabla_a W_{ab} = F_{ab}\,\mathbf r_{ab}`. The support radius is :math:`2h` (KernelSize).
The functions do not test the support (and divide without a zero check, numpy error model, so
that the solver's pair loops vectorise); callers keep pairs with
:math:`10^{-18} \le r^2 \le 4h^2` (self-pair excluded by the lower bound).

Literals are float32, so float32 arguments give the solver's float32 arithmetic; float64 arguments
evaluate the same formulas in double.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from dsph.constants import KERNEL_SUPPORT_FACTOR

# float32 literals: numba freezes module-level numpy scalars with their dtype.
_ONE = np.float32(1.0)
_HALF = np.float32(0.5)
_TWO = np.float32(2.0)
_C075 = np.float32(0.75)
_C15 = np.float32(1.5)
_TENSIL_POS = np.float32(0.01)
_TENSIL_NEG = np.float32(-0.2)

#: ``Kernel`` execution parameter: 1 cubic spline, 2 Wendland (solver-numerics §1.5).
KERNEL_CUBIC = 1
KERNEL_WENDLAND = 2
#: Pairs are kept for ``KERNEL_R2_MIN <= r^2 <= (2h)^2``; below is the particle itself (§1.3).
KERNEL_R2_MIN = 1e-18

#: Coded Wendland constants alpha_D h^dim and beta_D h^(dim+2) (truncations of 7/(4 pi), 21/(16 pi)
#: and -5 alpha).
WENDLAND_AWEN = {2: 0.557, 3: 0.41778}
WENDLAND_BWENH = {2: -2.7852, 3: -2.08891}
#: Cubic spline normalisation alpha_D h^dim: 10/(7 pi) in 2-D, 1/pi in 3-D.
CUBIC_ALPHA = {2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi}
#: The cubic tensile correction assumes the spacing h/1.5, i.e. q = 1/1.5.
CUBIC_TENSIL_Q = 1.0 / 1.5


@dataclass(frozen=True)
class KernelConstants:
    """Kernel constants for one (h, dim), float32 as the solver stores them.

    Attributes
    ----------
    dim : 2 or 3.
    h : smoothing length (float32).
    kernel_size, kernel_size2 : support 2h and (2h)^2.
    awen, bwenh : Wendland :math:`\\alpha_D` and :math:`\\beta_D`.
    cubic_a1, cubic_a2, cubic_aa : cubic :math:`\\alpha_D h^{dim}`, :math:`\\alpha_D`,
        :math:`A=\\alpha_D/h`.
    cubic_a24, cubic_c1, cubic_d1, cubic_c2 : :math:`\\alpha_D/4`, :math:`-3A`, :math:`9A/4`, :math:`-3A/4`.
    cubic_od_wdeltap : :math:`1/W(q=2/3)` for the tensile correction.
    """

    dim: int
    h: np.float32
    kernel_size: np.float32
    kernel_size2: np.float32
    awen: np.float32
    bwenh: np.float32
    cubic_a1: np.float32
    cubic_a2: np.float32
    cubic_aa: np.float32
    cubic_a24: np.float32
    cubic_c1: np.float32
    cubic_d1: np.float32
    cubic_c2: np.float32
    cubic_od_wdeltap: np.float32

    @classmethod
    def compute(cls, h: float, dim: int) -> "KernelConstants":
        r"""Constants from ``h`` and ``dim`` (solver-numerics.md §1.2-1.3).

        Wendland: :math:`\alpha_D = 0.557/h^2` (2-D) or :math:`0.41778/h^3` (3-D),
        :math:`\beta_D = -2.7852/h^4` or :math:`-2.08891/h^5`.
        Cubic: :math:`\alpha_D = 10/(7\pi h^2)` or :math:`1/(\pi h^3)`, :math:`A=\alpha_D/h`,
        :math:`W_{\Delta p} = W(q=2/3) = \tfrac59\alpha_D`.
        """
        if dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, not {dim}")
        if not h > 0:
            raise ValueError(f"h must be positive, not {h}")
        f32 = np.float32
        hd = float(f32(h))  # the solver keeps h as float and computes constants in double from it

        def hpow(n: int) -> float:
            # h*h*...*h left to right, as FunSphKernel.h writes it (hd**n may round differently)
            out = hd
            for _ in range(n - 1):
                out *= hd
            return out

        a1 = CUBIC_ALPHA[dim]
        a2 = a1 / hpow(dim)
        aa = a1 / hpow(dim + 1)
        q = CUBIC_TENSIL_Q
        wdeltap = a2 * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        ks = KERNEL_SUPPORT_FACTOR * hd
        return cls(dim=dim, h=f32(hd), kernel_size=f32(ks), kernel_size2=f32(ks * ks),
                   awen=f32(WENDLAND_AWEN[dim] / hpow(dim)), bwenh=f32(WENDLAND_BWENH[dim] / hpow(dim + 2)),
                   cubic_a1=f32(a1), cubic_a2=f32(a2), cubic_aa=f32(aa), cubic_a24=f32(0.25 * a2),
                   cubic_c1=f32(-3.0 * aa), cubic_d1=f32(9.0 * aa / 4.0), cubic_c2=f32(-3.0 * aa / 4.0),
                   cubic_od_wdeltap=f32(1.0 / wdeltap))

    def runout_lines(self, kernel: int) -> list[str]:
        """The constant lines Run.out prints after ``Kernel=`` (fsph::GetKernelConfig), 7 digits.

        ``kernel`` is the ``Kernel`` parameter: 1 cubic spline, 2 Wendland.
        """
        if kernel == 2:
            names = [("Wendland.awen", self.awen), ("Wendland.bwenh", self.bwenh)]
        elif kernel == 1:
            names = [("Cubic.a1", self.cubic_a1), ("Cubic.aa", self.cubic_aa), ("Cubic.a24", self.cubic_a24),
                     ("Cubic.c1", self.cubic_c1), ("Cubic.c2", self.cubic_c2), ("Cubic.d1", self.cubic_d1),
                     ("Cubic.od_wdeltap", self.cubic_od_wdeltap)]
        else:
            raise ValueError(f"kernel must be 1 (cubic) or 2 (Wendland), not {kernel}")
        return [f"  {n}={float(v):.7g}" for n, v in names]


@njit(cache=True, error_model="numpy")
def wendland_wab(rr2: float, h: float, awen: float) -> float:
    r"""Wendland C2 kernel :math:`W=\alpha_D(1-\tfrac q2)^4(2q+1)`, :math:`q=r/h` (GetKernelWendland_Wab)."""
    qq = math.sqrt(rr2) / h
    wqq = _TWO * qq + _ONE
    wqq1 = _ONE - _HALF * qq
    wqq2 = wqq1 * wqq1
    return awen * wqq * wqq2 * wqq2


@njit(cache=True, error_model="numpy")
def wendland_fac(rr2: float, h: float, bwenh: float) -> float:
    r"""Wendland C2 gradient factor :math:`F=\frac1r\frac{dW}{dr}=\beta_D(1-\tfrac q2)^3`
    (GetKernelWendland_Fac)."""
    qq = math.sqrt(rr2) / h
    wqq1 = _ONE - _HALF * qq
    return bwenh * wqq1 * wqq1 * wqq1


@njit(cache=True, error_model="numpy")
def cubic_wab(rr2: float, h: float, a2: float, a24: float) -> float:
    r"""Cubic spline :math:`W=\alpha_D(1-\tfrac32q^2+\tfrac34q^3)` for :math:`r\le h`,
    :math:`\tfrac14\alpha_D(2-q)^3` for :math:`h<r\le2h` (GetKernelCubic_Wab)."""
    rad = math.sqrt(rr2)
    qq = rad / h
    if rad > h:
        wqq1 = _TWO - qq
        return a24 * (wqq1 * wqq1 * wqq1)
    return a2 * (_ONE + (_C075 * qq - _C15) * qq * qq)


@njit(cache=True, error_model="numpy")
def cubic_fac(rr2: float, h: float, c1: float, d1: float, c2: float) -> float:
    r"""Cubic spline gradient factor :math:`F=A(-3q+\tfrac94q^2)/r` for :math:`r\le h`,
    :math:`-\tfrac34A(2-q)^2/r` beyond (GetKernelCubic_Fac; ``c1=-3A, d1=9A/4, c2=-3A/4``)."""
    rad = math.sqrt(rr2)
    qq = rad / h
    if rad > h:
        wqq1 = _TWO - qq
        return c2 * wqq1 * wqq1 / rad
    return (c1 * qq + d1 * qq * qq) / rad


@njit(cache=True, error_model="numpy")
def kernel_fac(rr2: float, kernel: int, h: float, bwenh: float, c1: float, d1: float, c2: float) -> float:
    r""":math:`F=\frac1r\frac{dW}{dr}` of ``kernel`` (:data:`KERNEL_WENDLAND`: :func:`wendland_fac`, else
    :func:`cubic_fac`); a constant ``kernel`` compiles the other branch out."""
    if kernel == KERNEL_WENDLAND:
        return wendland_fac(rr2, h, bwenh)
    return cubic_fac(rr2, h, c1, d1, c2)


@njit(cache=True, error_model="numpy")
def cubic_tensil(rr2: float, h: float, a2: float, a24: float, od_wdeltap: float,
                 prs1: float, rho1: float, prs2: float, rho2: float) -> float:
    r"""Tensile correction of the cubic kernel (GetKernelCubic_Tensil, solver-numerics §1.3):

    :math:`T_{ab}=(W_{ab}/W_{\Delta p})^4(R_a+R_b)`, :math:`R_k = 0.01\,p_k/\rho_k^2` if :math:`p_k>0`,
    else :math:`-0.2\,p_k/\rho_k^2`; added to the pressure term of the momentum equation.
    """
    fab = cubic_wab(rr2, h, a2, a24) * od_wdeltap
    fab *= fab
    fab *= fab
    t1 = (prs1 / (rho1 * rho1)) * (_TENSIL_POS if prs1 > 0 else _TENSIL_NEG)
    t2 = (prs2 / (rho2 * rho2)) * (_TENSIL_POS if prs2 > 0 else _TENSIL_NEG)
    return fab * (t1 + t2)
