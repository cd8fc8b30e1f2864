"""The thesis's admissible functions (sines corrected by support polynomials)."""
import numpy as np
import pytest

from bvi_lib.model.admissible import admissible_functions


@pytest.mark.parametrize("sup", [[0, 1], [0, 0.5, 1], [0, 0.3, 0.65, 1]])
def test_vanish_at_every_support(sup):
    phi, _, _ = admissible_functions(20, sup, np.asarray(sup, float), 36.0)
    np.testing.assert_allclose(phi, 0.0, atol=1e-12)


def test_derivatives_match_finite_differences():
    L, sup = 40.0, [0, 0.3, 0.65, 1]
    xi = np.linspace(0.05, 0.95, 13)
    h = 1e-5
    phi, d1, d2 = admissible_functions(12, sup, xi, L)
    p_plus = admissible_functions(12, sup, xi + h, L)[0]
    p_minus = admissible_functions(12, sup, xi - h, L)[0]
    np.testing.assert_allclose(d1, (p_plus - p_minus) / (2 * h * L), rtol=1e-6, atol=1e-8)
    d1p = admissible_functions(12, sup, xi + h, L)[1]
    d1m = admissible_functions(12, sup, xi - h, L)[1]
    np.testing.assert_allclose(d2, (d1p - d1m) / (2 * h * L), rtol=1e-5, atol=1e-8)


def test_single_span_functions_are_the_exact_modes():
    xi = np.linspace(0, 1, 11)
    phi, _, _ = admissible_functions(5, [0, 1], xi, 18.0)
    np.testing.assert_allclose(phi, np.sin(np.pi * np.arange(1, 6)[:, None] * xi), atol=1e-15)


def test_rejects_zero_functions():
    with pytest.raises(ValueError, match="admissible functions"):
        admissible_functions(0, [0, 1], np.array([0.5]), 1.0)


def test_one_function_is_allowed_and_is_the_corrected_half_sine():
    """n = 1 is the smallest legal basis (mutation testing: `n < 1` -> `n <= 1` survived): on two
    equal spans the one function is sin(pi xi) - sin(pi/2) 4 xi (1 - xi), zero at the three supports."""
    xi = np.linspace(0, 1, 21)
    phi, _, _ = admissible_functions(1, [0, 0.5, 1], xi, 36.0)
    assert phi.shape == (1, 21)
    np.testing.assert_allclose(phi[0], np.sin(np.pi * xi) - 4 * xi * (1 - xi), atol=1e-15)
