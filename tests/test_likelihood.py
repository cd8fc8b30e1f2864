"""bvi_lib.analysis.likelihood: the Posterior on a level grid (its checks, CDF and credible interval
against closed forms) and the names its errors give.  Written to kill the mutants that survived the
mutation run of this module (tools/mutation-report.md); tests/test_identify.py covers the features
and the synthetic likelihood against simulations."""
import numpy as np
import pytest

from bvi_lib.analysis.likelihood import Posterior, SyntheticLikelihood, features, posterior

#: An uneven grid on [0, 100] % (the index arithmetic of the CDF and its inverse is not hidden by a
#: uniform step) and the linear density p(x) = 2 x / 100^2, whose CDF is F(x) = (x / 100)^2.
GRID = 100.0 * np.linspace(0.0, 1.0, 401) ** 1.5
LINEAR = 2.0 * GRID / 100.0**2


def test_cdf_of_a_linear_density_is_the_closed_form_at_the_grid_levels():
    """The trapezoidal rule is exact for a piecewise-linear density, so at the grid levels the CDF is
    F(x) = (x / 100)^2 to round-off, from F(0) = 0 to F(100) = 1."""
    post = Posterior(GRID, LINEAR, 3)
    np.testing.assert_allclose(post.cdf(GRID), (GRID / 100.0) ** 2, rtol=1e-12, atol=1e-15)
    assert post.cdf(0.0) == 0.0 and post.cdf(100.0) == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize("prob", [0.5, 0.95, 0.999])
def test_credible_interval_of_a_linear_density_is_its_closed_form(prob):
    """Quantile of F(x) = (x / 100)^2: x_q = 100 sqrt(q); the central interval holding `prob` is
    (x_{(1-p)/2}, x_{(1+p)/2}).  The inverse interpolates linearly between grid levels, so on this
    grid (steps <= 0.4 %) it is within 0.01 % of the closed form; 0.999 puts both ends in the first
    and last steps of the grid."""
    post = Posterior(GRID, LINEAR, 3)
    lo, hi = post.interval(prob)
    exact = 100.0 * np.sqrt([(1 - prob) / 2, (1 + prob) / 2])
    np.testing.assert_allclose([lo, hi], exact, rtol=0, atol=1e-2)
    assert post.width(prob) == pytest.approx(hi - lo)


def test_interval_ends_in_the_first_and_last_grid_steps_interpolate_linearly():
    """Three levels 0, 50, 100 % with density 0, 0.008, 0.024 (1/%): trapezoidal masses 0.2 and 0.8, so
    the CDF is 0, 0.2, 1 at the grid levels, with a kink at 50 %.  Inverting it linearly between grid
    levels, the 95 % interval's ends q = 0.025 and 0.975 fall in the first and the last step:
    x = 50 (0.025 / 0.2) = 6.25 and x = 50 + 50 (0.975 - 0.2) / 0.8 = 98.4375 (by hand); the 50 % interval
    lies in the second step."""
    post = Posterior(np.array([0.0, 50.0, 100.0]), np.array([0.0, 0.008, 0.024]), 1)
    np.testing.assert_allclose(post.cdf([0.0, 50.0, 100.0]), [0.0, 0.2, 1.0], rtol=1e-12)
    assert post.interval() == pytest.approx((6.25, 98.4375), abs=1e-12)
    assert post.width() == pytest.approx(98.4375 - 6.25, abs=1e-12)
    assert post.interval(0.5) == pytest.approx((50.0 + 50.0 * 0.05 / 0.8, 50.0 + 50.0 * 0.55 / 0.8), abs=1e-12)


def test_the_grid_and_density_are_stored_as_float_arrays():
    post = Posterior([0, 50, 100], [1, 2, 1], 0)
    assert isinstance(post.levels, np.ndarray) and post.levels.dtype == float
    assert isinstance(post.density, np.ndarray) and post.density.dtype == float
    assert Posterior([10.0, 20.0], [1.0, 0.0], 0).levels.size == 2          # two levels are a grid


@pytest.mark.parametrize("levels, density, exc, match", [
    ([5.0], [1.0], ValueError, r"^levels must be an increasing 1-D grid of at least 2 finite values, got shape \(1,\)$"),
    ([[0.0, 50.0], [60.0, 100.0]], [1.0, 1.0], ValueError, r"^levels must be an increasing 1-D grid .* got shape \(2, 2\)$"),
    ([50.0, 0.0], [1.0, 1.0], ValueError, r"^levels must be an increasing 1-D grid"),
    ([0.0, 50.0, 50.0], [1.0, 1.0, 1.0], ValueError, r"^levels must be an increasing 1-D grid"),
    ("abc", [1.0], TypeError, r"^levels must be an array of numbers, got"),
    ([0.0, np.nan], [1.0, 1.0], ValueError, r"^levels must hold finite numbers only"),
    ([0.0, 50.0], [1.0, 1.0, 1.0], ValueError, r"^density must have the shape of levels \(2,\), got \(3,\)$"),
    ([0.0, 50.0], [[1.0, 1.0]], ValueError, r"^density must have the shape of levels \(2,\), got \(1, 2\)$"),
    ([0.0, 50.0], "ab", TypeError, r"^density must be an array of numbers, got"),
    ([0.0, 50.0], [1.0, np.inf], ValueError, r"^density must hold finite numbers only"),
    ([0.0, 50.0, 100.0], [1.0, -0.1, 1.0], ValueError, r"^density must be >= 0 everywhere and > 0 somewhere$"),
    ([0.0, 50.0], [0.0, 0.0], ValueError, r"^density must be >= 0 everywhere and > 0 somewhere$"),
])
def test_bad_grids_and_densities_are_refused_by_name(levels, density, exc, match):
    with pytest.raises(exc, match=match):
        Posterior(levels, density, 1)


def test_n_passes_is_a_count_from_zero():
    assert Posterior([0.0, 100.0], [1.0, 1.0], 0).n_passes == 0
    with pytest.raises(ValueError, match=r"^n_passes must be an integer"):
        Posterior([0.0, 100.0], [1.0, 1.0], -1)
    with pytest.raises(TypeError, match=r"^n_passes must be an integer"):
        Posterior([0.0, 100.0], [1.0, 1.0], 2.5)


def test_interval_probability_is_checked_by_name():
    post = Posterior([0.0, 100.0], [1.0, 1.0], 1)
    for bad in (1.0, 1.5):
        with pytest.raises(ValueError, match=rf"^prob must satisfy 0 < prob < 1, got {bad}$"):
            post.interval(bad)
    with pytest.raises(TypeError, match=r"^prob must be"):
        post.interval("x")


def _likelihood():
    rng = np.random.default_rng(2027)
    levels = np.array([0.0, 50.0, 100.0])
    samples = levels[:, None, None] / 100.0 + rng.normal(size=(3, 20, 2))
    return SyntheticLikelihood.fit(levels, samples)


def test_public_entry_points_name_their_arguments():
    lik = _likelihood()
    with pytest.raises(TypeError, match=r"^levels must be an array of numbers"):
        lik.mu("x")
    with pytest.raises(TypeError, match=r"^likelihood must be"):
        posterior(np.zeros((1, 2)), "not a likelihood", [0.0, 50.0, 100.0])
    with pytest.raises(ValueError, match=r"^record \(a pass record\) must be a 1-D array of at least 16 samples"):
        features(np.zeros(8), 0.01)


def test_to_arrays_holds_what_the_likelihood_is_refitted_from():
    """The cached form of a likelihood is its simulated table: fitting again from to_arrays() gives the
    same mean model and covariance."""
    lik = _likelihood()
    arrays = lik.to_arrays()
    assert set(arrays) == {"table_levels", "samples"}
    assert arrays["table_levels"] is lik.table_levels and arrays["samples"] is lik.samples
    again = SyntheticLikelihood.fit(**arrays)
    np.testing.assert_array_equal(again.coef, lik.coef)
    np.testing.assert_array_equal(again.cov, lik.cov)
