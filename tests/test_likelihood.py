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


# --- Session 6 (issue 21.6): the survivors of a complete mutation run of this module ----------------

import re                                                                    # noqa: E402

from scipy.stats import multivariate_normal                                 # noqa: E402

from bvi_lib.analysis.likelihood import band_lines, features_many           # noqa: E402
from bvi_lib.model.vehicles import QuarterCar                                # noqa: E402


def _direct_features(a, dt, edges):
    """Log band powers written out from their definition, with no FFT: the Hann window
    w_m = 0.5 - 0.5 cos(2 pi m / (n - 1)), the DFT X_k = sum_m (x_m - mean x) w_m exp(-2 pi i k m / n) by a
    direct sum, the amplitude 2 |X_k| / sum w at f_k = k / (n dt), and the mean of its square over the
    lines with edges[b] <= f_k < edges[b + 1]."""
    n = a.size
    m = np.arange(n)
    w = 0.5 - 0.5 * np.cos(2.0 * np.pi * m / (n - 1))
    k = np.arange(n // 2 + 1)
    X = np.exp(-2j * np.pi * np.outer(k, m) / n) @ ((a - a.mean()) * w)
    amp2 = (2.0 * np.abs(X) / w.sum()) ** 2
    f = k / (n * dt)
    return np.log([amp2[(f >= lo) & (f < hi)].mean() for lo, hi in zip(edges[:-1], edges[1:])])


def test_band_powers_match_a_direct_dft_and_the_amplitude_of_a_sine():
    """A 2 s record at dt = 0.01 s (lines every 0.5 Hz) cut into 4 bands of 0-8.5 Hz holds 5, 4, 4 and
    4 lines (edges 0, 2.125, 4.25, 6.375, 8.5 Hz): its features equal the direct DFT sum of
    `_direct_features` (an independent definition, no FFT) to round-off, record by record.  A pure
    sine A sin(2 pi 3 t) on the line k = 6 has, one band per line, the Hann-windowed amplitude A at
    3 Hz and A / 2 at the two neighbouring lines (the Hann window's coherent gain and its first
    side lines; the symmetric window of numpy misses the periodic one's values by < 2 %)."""
    n, dt, A = 200, 0.01, 0.3
    t = np.arange(n) * dt
    rng = np.random.default_rng(21)
    records = np.vstack([A * np.sin(2 * np.pi * 3.0 * t) + 0.1, rng.normal(size=n)])
    got = features_many(records, dt, (0.0, 8.5), 4)
    assert band_lines(n, dt, (0.0, 8.5), 4)[2].tolist() == [5, 4, 4, 4]
    edges = np.linspace(0.0, 8.5, 5)
    np.testing.assert_allclose(got, [_direct_features(r, dt, edges) for r in records], rtol=1e-10)
    one = features(records[0], dt)                                         # one band per line
    assert one.shape == (17,)                                              # 0, 0.5, ..., 8.0 Hz
    np.testing.assert_allclose(np.exp(one[[5, 6, 7]] / 2), [A / 2, A, A / 2], rtol=0.02)


def test_a_silent_record_has_the_finite_floor_in_every_band():
    """A record of zeros (no vibration at all) has zero power in every band: its features are the
    documented floor log(0 + 1e-300) = -690.78, finite, not -inf or NaN."""
    y = features_many(np.zeros((2, 64)), 0.01, (0.0, 8.5), 2)
    np.testing.assert_array_equal(y, np.full((2, 2), np.log(1e-300)))
    assert np.all(np.isfinite(y))


def test_contact_features_add_the_quarter_car_transfer_written_out():
    """The contact-point spectrum is the body spectrum times |U_c''/Z''|: from m z'' + c (z' - u') +
    k (z - u) = 0, U/Z = (k - m w^2 + i w c) / (k + i w c), so one band per line the contact features
    exceed the body features by log(((k - m w^2)^2 + (w c)^2) / (k^2 + (w c)^2)) at w = 2 pi k / (n dt)
    (here dt = 0.02 s, lines every 0.25 Hz: a spacing that differs from 1 / n)."""
    car = QuarterCar(mv=1000.0, kv=4.0e5, cv=2.0e3)
    n, dt = 200, 0.02
    rec = np.random.default_rng(5).normal(size=n)
    band = (0.4, 8.5)
    body = features(rec, dt, band)
    contact = features(rec, dt, band, response="contact", vehicle=car)
    w = 2 * np.pi * np.arange(2, 34) / (n * dt)                            # 0.5 ... 8.25 Hz
    assert body.shape == w.shape
    gain2 = ((car.kv - car.mv * w**2) ** 2 + (w * car.cv) ** 2) / (car.kv**2 + (w * car.cv) ** 2)
    np.testing.assert_allclose(contact - body, np.log(gain2), rtol=0, atol=1e-9)


@pytest.mark.parametrize("n, dt, band, lines", [
    (100, 0.01, (0.0, 8.0), np.arange(8)),          # 1 Hz lines; f_hi = 8 Hz is a line: excluded
    (500, 0.01, (0.0, 2.5), np.arange(13)),         # 0.2 Hz lines up to 2.4 Hz (2.4 + 0.2 rounds above 2.6)
    (100, 0.01, (2.9, 3.1), np.array([3])),         # a band holding a single line
])
def test_default_bands_are_the_lines_of_the_half_open_band_one_each(n, dt, band, lines):
    """With n_bands=None every line f_j = j / (n dt) with f_lo <= f_j < f_hi is its own band (counted by
    hand for each case): lines = j, starts = 0, 1, ..., count = 1.  The 0.2 Hz case is one where the
    floating-point sum 2.4 + 0.2 exceeds the line 2.6 = 13 * 0.2, so a band edge one full spacing above
    the last line would take the next line in."""
    got_lines, starts, count = band_lines(n, dt, band)
    np.testing.assert_array_equal(got_lines, lines)
    np.testing.assert_array_equal(starts, np.arange(lines.size))
    np.testing.assert_array_equal(count, np.ones(lines.size))


def test_equal_bands_take_the_lines_on_their_lower_edge():
    """1 Hz lines, 0-8 Hz in 4 bands (edges 0, 2, 4, 6, 8 Hz): a line on an edge belongs to the band
    above it (bands are [lo, hi)), so the bands hold lines 0-1, 2-3, 4-5, 6-7: two each.  One band
    is allowed; 4096 bands over the 0-50 Hz of a 16384-sample record (2 lines each) are allowed."""
    lines, starts, count = band_lines(100, 0.01, (0.0, 8.0), 4)
    np.testing.assert_array_equal(lines, np.arange(8))
    np.testing.assert_array_equal(starts, [0, 2, 4, 6])
    np.testing.assert_array_equal(count, [2, 2, 2, 2])
    lines, starts, count = band_lines(100, 0.01, (0.0, 8.0), 1)
    assert lines.tolist() == list(range(8)) and starts.tolist() == [0] and count.tolist() == [8]
    assert band_lines(16384, 0.01, (0.0, 49.99), 4096)[2].size == 4096


@pytest.mark.parametrize("call, exc, message", [
    (lambda: band_lines(100, 0.01, "x"), TypeError, "band must be a pair (f_lo, f_hi) of frequencies in Hz, got str 'x'"),
    (lambda: band_lines(100, 0.01, (0, 60)), ValueError,
     "band must satisfy 0 <= f_lo < f_hi < Nyquist = 50 Hz, got (0, 60)"),
    (lambda: band_lines(100, 0.02, (0.1, 0.4)), ValueError, "band (0.1, 0.4) holds no spectral line of a 2 s record"),
    (lambda: band_lines(100, 0.01, (0, 8), 0), ValueError, "n_bands must be an integer in [1, 4096], got 0"),
    (lambda: band_lines(100, 0.01, (0, 8), 4097), ValueError, "n_bands must be an integer in [1, 4096], got 4097"),
    (lambda: band_lines(100, 0.01, (0, 8), 2.5), TypeError, "n_bands must be an integer in [1, 4096], got float 2.5"),
    # 0.5 Hz lines, 32 bands of 0.25 Hz: the first empty band is 0.25-0.5 Hz (0.5 Hz belongs to the next)
    (lambda: band_lines(100, 0.02, (0, 8), 32), ValueError,
     "band 0.25-0.5 Hz holds no spectral line: the record (2 s) resolves 0.5 Hz; use fewer bands"),
    (lambda: features_many("abc", 0.01), TypeError, "records must be an array of numbers, got str 'abc'"),
    (lambda: features_many(np.zeros((2, 8)), 0.01), ValueError,
     "records must have shape (n, n_samples >= 16), got (2, 8)"),
    (lambda: features_many(np.zeros(32), 0.01), ValueError, "records must have shape (n, n_samples >= 16), got (32,)"),
    (lambda: features_many(np.zeros((2, 32)), "x"), TypeError, "dt [s] must be a real number > 0, got str 'x'"),
    (lambda: features_many(np.zeros((2, 32)), 0.0), ValueError, "dt [s] must be a finite number > 0, got 0.0"),
    (lambda: features_many(np.zeros((2, 32)), 0.01, response="x"), ValueError,
     "response must be one of 'body', 'contact'; got 'x'"),
    (lambda: features_many(np.zeros((2, 32)), 0.01, response="contact"), ValueError,
     "response='contact' needs the vehicle (a QuarterCar)"),
    (lambda: features_many(np.zeros((2, 32)), 0.01, response="contact", vehicle="car"), TypeError,
     "vehicle must be a QuarterCar (the contact-point relation is written for a quarter car), got str 'car'"),
    (lambda: features("abc", 0.01), TypeError, "record must be an array of numbers, got str 'abc'"),
    (lambda: features(np.zeros((2, 16)), 0.01), ValueError,
     "record (a pass record) must be a 1-D array of at least 16 samples, got shape (2, 16)"),
    (lambda: features(np.zeros(15), 0.01), ValueError,
     "record (a pass record) must be a 1-D array of at least 16 samples, got shape (15,)"),
    (lambda: Posterior([0.0, 100.0], [1.0, 1.0], 1).cdf("x"), TypeError, "level [%] must be an array of numbers, got str 'x'"),
])
def test_feature_and_band_refusals_word_for_word(call, exc, message):
    """Each public refusal names its parameter and the valid range (or what to do), in full."""
    with pytest.raises(exc, match="^" + re.escape(message) + "$"):
        call()


def test_sixteen_samples_are_the_shortest_record():
    """The documented minimum record is 16 samples: 16 are taken (0.16 s at dt = 0.01 s: lines at 0 and
    6.25 Hz inside 0-8.5 Hz), by features and by features_many."""
    assert features(np.arange(16.0), 0.01).shape == (2,)
    assert features_many(np.ones((3, 16)), 0.01).shape == (3, 2)


def test_cdf_is_elementwise_over_an_array_of_levels():
    """cdf accepts levels of any shape (a scalar, a 2-D array) and returns that shape: on the linear
    density of GRID, F(x) = (x / 100)^2 elementwise at grid levels."""
    post = Posterior(GRID, LINEAR, 3)
    x = GRID[[[0, 100], [250, 400]]]
    np.testing.assert_allclose(post.cdf(x), (x / 100.0) ** 2, rtol=1e-9, atol=1e-15)
    assert np.ndim(post.cdf(50.0)) == 0


def _quadratic_table(levels, n_sims=4, n_b=2):
    """Samples whose means per level lie exactly on q_b(x) = 1 + b + 2 x - 3 x^2 (x = level / 100):
    residuals +-e in pairs, so each level's mean is q exactly (up to round-off)."""
    x = np.asarray(levels) / 100.0
    q = (1.0 + np.arange(n_b))[None, :] + (2 * x - 3 * x**2)[:, None]
    e = np.random.default_rng(8).normal(size=(len(x), n_sims // 2, n_b))
    return q[:, None, :] + np.concatenate([e, -e], axis=1), q


def test_mean_model_through_three_levels_is_their_quadratic():
    """Three table levels fix a polynomial of degree 2 (the fit uses min(MU_DEGREE, n_levels - 1)):
    features whose level means lie on a quadratic give mu equal to that quadratic at the table levels
    and between them (Lagrange: the only degree-2 polynomial through three points)."""
    levels = [0.0, 40.0, 100.0]
    samples, _ = _quadratic_table(levels)
    lik = SyntheticLikelihood.fit(levels, samples)
    x = np.linspace(0.0, 1.2, 13)
    np.testing.assert_allclose(lik.mu(100 * x), np.array([1.0, 2.0])[None, :] + (2 * x - 3 * x**2)[:, None],
                               rtol=0, atol=1e-12)
    assert lik.coef.shape == (3, 2)


def test_mean_model_over_seven_levels_is_the_least_squares_quartic():
    """Seven table levels: mu is the least-squares polynomial of degree MU_DEGREE = 4 through the level
    means (numpy.polyfit, an independent fit), coef of shape (5, n_bands): not an interpolant."""
    levels = np.linspace(0.0, 120.0, 7)
    x = levels / 100
    means = np.column_stack([np.exp(2 * x), np.cos(3 * x)])
    e = np.random.default_rng(3).normal(size=(7, 3, 2))
    samples = means[:, None, :] + np.concatenate([e, -e], axis=1)
    lik = SyntheticLikelihood.fit(levels, samples)
    assert lik.coef.shape == (5, 2)
    expected = np.column_stack([np.polyval(np.polyfit(x, means[:, b], 4), x) for b in range(2)])
    np.testing.assert_allclose(lik.mu(levels), expected, rtol=0, atol=1e-10)
    assert np.abs(lik.mu(levels) - means).max() > 1e-4                   # the fit does not interpolate


def test_smallest_table_the_hartlap_factor_allows():
    """Hartlap et al. (2007) needs nu > p + 1 degrees of freedom (nu = n_levels (n_sims - 1)): 3 levels
    x 2 sims x 1 band give nu = 3 = p + 2, the smallest allowed; the covariance is then
    S nu / (nu - p - 1) = (sum of squared residuals / 3) * 3 / 1 = the sum of squared residuals (one
    band: the shrinkage towards the diagonal changes nothing).  nu = p + 1 (2 levels x 2 sims) and nu = p
    (4 levels x 2 sims, 3 bands) are refused with the counts."""
    Y = np.array([[[1.0], [2.0]], [[0.0], [4.0]], [[3.0], [3.5]]])          # residuals +-0.5, +-2, +-0.25
    lik = SyntheticLikelihood.fit([0.0, 50.0, 100.0], Y)
    np.testing.assert_allclose(lik.cov, [[2 * (0.5**2 + 2.0**2 + 0.25**2)]], rtol=1e-14)
    msg = ("n_sims = 2 per level x 2 levels leave 2 degrees of freedom for a 1 x 1 covariance: raise n_sims "
           "(or use fewer bands, n_bands=)")
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        SyntheticLikelihood.fit([0.0, 100.0], Y[:2])
    msg = ("n_sims = 2 per level x 4 levels leave 4 degrees of freedom for a 3 x 3 covariance: raise n_sims "
           "(or use fewer bands, n_bands=)")
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        SyntheticLikelihood.fit([0.0, 30.0, 60.0, 100.0], np.random.default_rng(1).normal(size=(4, 2, 3)))


def test_log_likelihood_differences_are_the_gaussian_of_the_mean_feature():
    """Up to a constant, the log-likelihood of N passes at a level is the log density of their mean
    feature under N(mu(level), cov / N_eff), N_eff = 1 / (1/N + 1/n_sims) (scipy's multivariate_normal,
    written independently); the posterior on a uniform prior is that density normalised by the
    trapezoidal rule.  The features lie far from the table (log-likelihood about -1e3 at its best):
    the posterior still is the normalised density."""
    samples, _ = _quadratic_table([0.0, 50.0, 100.0], n_sims=6)
    lik = SyntheticLikelihood.fit([0.0, 50.0, 100.0], samples)
    levels = np.linspace(0.0, 100.0, 41)
    Y = np.array([[40.0, 42.0], [41.0, 42.5], [40.5, 41.5]])
    n_eff = 1.0 / (1.0 / 3 + 1.0 / 6)
    logpdf = np.array([multivariate_normal(lik.mu([lv])[0], lik.cov / n_eff).logpdf(Y.mean(axis=0))
                       for lv in levels])
    ll = lik.log_likelihood(Y, levels)
    np.testing.assert_allclose(ll - ll[0], logpdf - logpdf[0], rtol=1e-10)
    assert ll.max() < -500.0
    post = posterior(Y, lik, levels)
    p = np.exp(logpdf - logpdf.max())
    np.testing.assert_allclose(post.density, p / np.trapezoid(p, levels), rtol=1e-9)
    assert post.n_passes == 3 and post.likelihood is lik


def test_three_increasing_non_negative_levels_are_a_posterior_grid():
    """The smallest grid posterior takes: 3 levels, starting at 0 %."""
    lik = _likelihood()
    post = posterior(np.zeros((2, 2)), lik, [0.0, 50.0, 100.0])
    assert post.levels.tolist() == [0.0, 50.0, 100.0]


@pytest.mark.parametrize("levels, exc, message", [
    ([0.0, 50.0], ValueError, "levels must be an increasing 1-D grid of at least 3 finite prestress levels (%)"),
    ([100.0, 50.0, 0.0], ValueError, "levels must be an increasing 1-D grid of at least 3 finite prestress levels (%)"),
    ([0.0, 50.0, 50.0, 100.0], ValueError,
     "levels must be an increasing 1-D grid of at least 3 finite prestress levels (%)"),
    ([0.0, np.nan, 100.0], ValueError, "levels must be an increasing 1-D grid of at least 3 finite prestress levels (%)"),
    ([[0.0, 50.0], [60.0, 100.0]], ValueError,
     "levels must be an increasing 1-D grid of at least 3 finite prestress levels (%)"),
    ("abc", TypeError, "levels must be an array of numbers, got str 'abc'"),
    ([-10.0, 0.0, 100.0], ValueError, "levels must be >= 0 % of practical prestress, got -10"),
    ([-10.0, -5.0, 100.0], ValueError, "levels must be >= 0 % of practical prestress, got -10"),
])
def test_posterior_grids_are_refused_word_for_word(levels, exc, message):
    with pytest.raises(exc, match="^" + re.escape(message) + "$"):
        posterior(np.zeros((1, 2)), _likelihood(), levels)


def test_likelihood_refusals_word_for_word():
    """The refusals of SyntheticLikelihood.fit, log_likelihood and posterior name the argument and what
    it must be, in full.  A NaN table level is refused by name (it made the least-squares fit fail with
    'SVD did not converge' and LAPACK noise before)."""
    lik = _likelihood()
    nan3 = np.zeros((3, 4, 2))
    nan3[1, 2, 0] = np.nan
    cases = [
        (lambda: SyntheticLikelihood.fit("abc", np.zeros((3, 4, 2))), TypeError,
         "table_levels must be an array of numbers, got str 'abc'"),
        (lambda: SyntheticLikelihood.fit([0.0, np.nan, 100.0], np.zeros((3, 4, 2))), ValueError,
         "table_levels must hold finite numbers only (found NaN or inf)"),
        (lambda: SyntheticLikelihood.fit([0.0, 50.0, 100.0], "abc"), TypeError,
         "samples must be an array of numbers, got str 'abc'"),
        (lambda: SyntheticLikelihood.fit([0.0, 50.0, 100.0], np.zeros((3, 4))), ValueError,
         "samples must have shape (n_levels, n_sims, n_bands), got (3, 4)"),
        (lambda: SyntheticLikelihood.fit([0.0, 50.0], np.zeros((3, 4, 2))), ValueError,
         "table_levels holds 2 levels, samples 3 (its first axis)"),
        (lambda: SyntheticLikelihood.fit([0.0, 50.0, 100.0], nan3), ValueError,
         "the simulated features contain NaN or inf"),
        (lambda: lik.log_likelihood("abc", [0.0, 50.0]), TypeError, "Y (features) must be an array of numbers, got str 'abc'"),
        (lambda: lik.log_likelihood(np.zeros((2, 3)), [0.0, 50.0]), ValueError,
         "features must have shape (n_passes, 2) for this likelihood, got (2, 3)"),
        (lambda: lik.log_likelihood([[np.nan, 0.0]], [0.0, 50.0]), ValueError, "features contain NaN or inf"),
        (lambda: posterior(np.zeros((1, 2)), "x", [0.0, 50.0, 100.0]), TypeError,
         "likelihood must be a SyntheticLikelihood (from synthetic_likelihood), got str 'x'"),
        (lambda: posterior(np.full((1, 2), 1e200), lik, [0.0, 50.0, 100.0]), ValueError,
         "the log-likelihood is not finite on the level grid (check the table and the features)"),
    ]
    for call, exc, message in cases:
        with pytest.raises(exc, match="^" + re.escape(message) + "$"):
            call()
