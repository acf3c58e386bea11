r"""Water-entry scalings: the slamming coefficient and the non-dimensional submergence.

For a cylinder of radius :math:`r` (diameter :math:`D=2r`) entering calm water of density
:math:`\rho` at speed :math:`v`, with :math:`F_z` the vertical force on it (positive upwards,
against the entry; per unit length in 2-D):

.. math::
    C_S = \frac{F_z}{\tfrac12\rho v^2 D\,L} = \frac{F_z}{\rho v^2 r L}, \qquad
    \frac{vt}{r} = \frac{v\,(t-t_0)}{r}

with :math:`L` the body length (3-D; 1 for a force per unit length) and :math:`t_0` the time of
first contact. Von Karman's (1929) momentum theory gives :math:`C_S=\pi` at first contact, Wagner's
(1932) :math:`2\pi`. Source: the header of ``shared/refdata/cylinder_cs_campbell_weynberg_1980.csv``
(Campbell & Weynberg 1980, as written in Zhong 2016: :math:`C_S = F/(\tfrac12\rho V^2 D)` against
:math:`Vt/R`).

Used by ``computeforces -cs:rho:v:r[:L]`` (:mod:`measuretool.slamming`) and the study's analysis
(``examples/common/slamming.py``).
"""
from __future__ import annotations

import numpy as np


def slamming_coefficient(force: np.ndarray, rho: float, v: float, r: float,
                         length: float = 1.0) -> np.ndarray:
    r""":math:`C_S = F_z / (\rho v^2 r L)` (float64).

    ``force`` in N (3-D, ``length`` the body length in m) or N/m (2-D, ``length`` = 1).
    """
    return np.asarray(force, dtype=np.float64) / (rho * v ** 2 * r * length)


def submergence(t: np.ndarray, t_contact: float, v: float, r: float) -> np.ndarray:
    r"""Non-dimensional submergence :math:`v(t-t_0)/r`; negative before the contact ``t_contact``."""
    return v * (np.asarray(t, dtype=np.float64) - t_contact) / r
