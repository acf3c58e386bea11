"""dsph.slamming: the slamming coefficient and vt/r, shared by computeforces -cs and the study."""
from __future__ import annotations

import numpy as np
import pytest

from dsph.slamming import slamming_coefficient, submergence


def test_cs_is_force_over_half_rho_v2_d():
    rho, v, r = 1000.0, 5.0, 0.1
    f = np.array([0.0, 7853.98, -100.0])
    cs = slamming_coefficient(f, rho, v, r)
    np.testing.assert_allclose(cs, f / (0.5 * rho * v * v * 2 * r), rtol=1e-15)
    assert slamming_coefficient(2500.0 * np.pi * 0.1, rho, v, r, length=0.1)[()] == pytest.approx(np.pi)


def test_submergence_from_contact():
    np.testing.assert_allclose(submergence([0.0, 0.01, 0.03], 0.01, 5.0, 0.1), [-0.5, 0.0, 1.0], atol=1e-15)
