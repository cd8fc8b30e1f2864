"""ISO 8608 road profiles, Eqs. (3.21)-(3.22)."""
import numpy as np
import pytest
from scipy.signal import welch

import bvi_lib as bvi


@pytest.mark.parametrize("amplitude, factor", [("thesis", 2.0), ("iso", 1.0)])
def test_psd_matches_class_level(amplitude, factor):
    """Welch estimate over 0.02-0.8 cycle/m against factor * G_d(n) (the thesis's
    sqrt(4 G dn) amplitudes give twice the ISO level): mean log-ratio within 5 %."""
    r = bvi.RoadProfile("B", length=2000.0, seed=7, spacing=0.5, taper=0.0, amplitude=amplitude)
    dx = 0.25
    x = np.arange(0, 2000.0, dx)
    n, S = welch(r(x), fs=1 / dx, nperseg=2048)
    band = (n > 0.02) & (n < 0.8)
    ratio = S[band] / (factor * r.psd(n[band]))
    assert np.exp(np.mean(np.log(ratio))) == pytest.approx(1.0, rel=0.05)


def test_class_scaling_identity_and_taper():
    x = np.linspace(0, 36.0, 3601)
    rA, rB, rC = (bvi.RoadProfile(c, 36.0, seed=11)(x) for c in "ABC")
    np.testing.assert_allclose(rC, 2 * rB, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(rB, 2 * rA, rtol=1e-12, atol=1e-18)
    assert rC[0] == 0.0 and rC[-1] == 0.0
    assert np.std(rC) > 0
    assert bvi.ISO_CLASSES["H"] == pytest.approx(262144e-6)


def test_slope_matches_finite_differences():
    r = bvi.RoadProfile("C", 36.0, seed=2)
    x = np.linspace(0.3, 35.7, 200)
    h = 1e-6
    np.testing.assert_allclose(r(x, 1), (r(x + h) - r(x - h)) / (2 * h), rtol=1e-5, atol=1e-9)


def test_same_seed_same_profile_other_seed_other_profile():
    x = np.linspace(0, 36, 100)
    assert np.array_equal(bvi.RoadProfile("A", 36, seed=1)(x), bvi.RoadProfile("A", 36, seed=1)(x))
    assert not np.allclose(bvi.RoadProfile("A", 36, seed=1)(x), bvi.RoadProfile("A", 36, seed=2)(x))


@pytest.mark.parametrize("kw, match", [(dict(road_class="Q"), "road_class"),
                                       (dict(length=-1.0), "length"),
                                       (dict(amplitude="psd"), "amplitude"),
                                       (dict(taper=30.0), "taper")])
def test_bad_profiles(kw, match):
    args = dict(road_class="A", length=36.0)
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        bvi.RoadProfile(**args)


def test_fast_interpolant_matches_the_exact_sum():
    """The FFT-sampled Hermite interpolant used by the solver agrees with
    Eq. (3.22) evaluated term by term."""
    r = bvi.RoadProfile("C", 36.0, seed=5)
    x = np.random.default_rng(0).uniform(0, 36, 500)
    scale = np.abs(r(x)).max()
    np.testing.assert_allclose(r.fast(x), r(x), atol=1e-6 * scale)
    np.testing.assert_allclose(r.fast(x, 1), r(x, 1), atol=1e-4 * np.abs(r(x, 1)).max())
