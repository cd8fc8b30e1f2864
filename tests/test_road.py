"""ISO 8608 road profiles, Eqs. (3.21)-(3.22)."""
import numpy as np
import pytest
from scipy.signal import welch

import bvi_lib as bvi


def iso8608_psd(n, gd_n0):
    """ISO 8608's displacement PSD written out, independently of bvi_lib: G_d(n) = G_d(n0) (n/n0)^-2
    with n0 = 0.1 cycle/m and waviness w = 2 (ISO 8608:2016, Eq. (1) with Table 1's w)."""
    return gd_n0 * (np.asarray(n) / 0.1) ** -2.0


#: ISO 8608 Table 2, geometric mean of G_d(n0) per class (m^3), n0 = 0.1 cycle/m.
ISO_GD_N0 = {"A": 16e-6, "B": 64e-6, "C": 256e-6}


@pytest.mark.parametrize("amplitude, factor, road_class", [("thesis", 2.0, "B"), ("iso", 1.0, "B"),
                                                            ("thesis", 2.0, "A"), ("iso", 1.0, "C")])
def test_psd_matches_iso8608_law(amplitude, factor, road_class):
    """Welch estimate over 0.02-0.8 cycle/m of a 2 km profile against factor * ISO 8608's law written
    out in the test (the thesis's sqrt(4 G dn) amplitudes give twice the ISO level): mean log-ratio
    within 5 %, and the log-log slope of the estimate -2 within 0.1 (a flipped or wrong exponent,
    or a wrong class level, fails; issue 21.6: dividing by the code's own psd could not)."""
    r = bvi.RoadProfile(road_class, length=2000.0, seed=7, spacing=0.5, taper=0.0, amplitude=amplitude)
    dx = 0.25
    x = np.arange(0, 2000.0, dx)
    n, S = welch(r(x), fs=1 / dx, nperseg=2048)
    band = (n > 0.02) & (n < 0.8)
    ratio = S[band] / (factor * iso8608_psd(n[band], ISO_GD_N0[road_class]))
    assert np.exp(np.mean(np.log(ratio))) == pytest.approx(1.0, rel=0.05)
    slope = np.polyfit(np.log(n[band]), np.log(S[band]), 1)[0]
    assert slope == pytest.approx(-2.0, abs=0.1)
    np.testing.assert_allclose(r.psd(n[band]), iso8608_psd(n[band], ISO_GD_N0[road_class]), rtol=1e-12)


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


def test_seedless_and_shared_generator_roads_are_different_roads():
    """Identity follows the realization: two seedless profiles, or two drawn from one shared
    Generator, differ -- and a ModalBasis shared by their runs must not serve one's table to
    the other (before, both compared equal and the second run returned the first's results)."""
    from bvi_lib import thesis

    bridge = thesis.chapter3_bridge()
    modes = bvi.modal_analysis(bridge, 6, n_functions=12)
    car = bvi.QuarterCar(1000.0, 4e5, 1e3)
    g = np.random.default_rng(7)
    pairs = [(bvi.RoadProfile("B", 36.0, seed=None), bvi.RoadProfile("B", 36.0, seed=None)),
             (bvi.RoadProfile("B", 36.0, seed=g), bvi.RoadProfile("B", 36.0, seed=g))]
    for r1, r2 in pairs:
        assert r1 != r2 and r1.fingerprint != r2.fingerprint and r1.seed != r2.seed
        a1 = bvi.simulate(bridge, car, 20.0, dt=1e-3, modes=modes, road=r1).vehicle_acceleration
        a2 = bvi.simulate(bridge, car, 20.0, dt=1e-3, modes=modes, road=r2).vehicle_acceleration
        assert np.abs(a1 - a2).max() > 1e-3 * np.abs(a1).max()
        # the recorded seed repeats the road exactly
        again = bvi.RoadProfile("B", 36.0, seed=r1.seed)
        assert again == r1 and hash(again) == hash(r1)
        x = np.linspace(0, 36, 101)
        np.testing.assert_array_equal(again(x), r1(x))
    assert pairs[0][0].seed_source == "drawn from entropy" and pairs[1][0].seed_source == "drawn from a Generator"


def test_equal_arguments_equal_roads_and_results_record_the_road():
    from bvi_lib import thesis

    r = bvi.RoadProfile("A", 36.0, seed=3)
    assert r == bvi.RoadProfile("A", 36.0, seed=3) and r != bvi.RoadProfile("A", 36.0, seed=4)
    assert r != bvi.RoadProfile("A", 36.0, seed=3, taper=2.0)
    res = bvi.simulate(thesis.chapter3_bridge(), bvi.QuarterCar(1000.0, 4e5, 1e3), 20.0, dt=1e-3, n_modes=4,
                       road=r)
    assert res.road is r and res.inputs["road"]["seed"] == 3 and res.inputs["method"] == "ritz"
    assert res.inputs["speed"] == 20.0 and res.inputs["dt"] == 1e-3 and res.inputs["scheme"] == "coupled"
    letter = bvi.simulate(thesis.chapter3_bridge(), bvi.QuarterCar(1000.0, 4e5, 1e3), 20.0, dt=1e-3, n_modes=4,
                          road="B")
    assert letter.road.road_class == "B" and letter.road.seed == 0


def test_callable_road_sampled_on_the_bridge_only():
    """A road defined only on [0, L] (sqrt(x)) is accepted: slopes are one-sided at the ends."""
    from bvi_lib import thesis

    seen = []

    def r(x):
        seen.append((x.min(), x.max()))
        return 1e-3 * np.sqrt(x)
    bvi.simulate(thesis.chapter3_bridge(), bvi.QuarterCar(1000.0, 4e5, 1e3), 20.0, dt=1e-3, n_modes=4, road=r)
    assert min(s[0] for s in seen) >= 0.0 and max(s[1] for s in seen) <= 36.0


def test_function_road_table_identity_and_bad_input():
    """The Hermite table a FunctionRoad hands the solver is within (2 pi h/lambda)^4/384 of the
    function (h = spacing/20); equal samples are equal roads; NaN, a class or a bad spacing are refused."""
    f = lambda s: 1e-3 * np.sin(2 * np.pi * s / 0.5)          # noqa: E731, lambda = spacing * 5
    road = bvi.FunctionRoad(f, 20.0, spacing=0.1)
    s = np.random.default_rng(1).uniform(0, 20, 2000)
    assert np.abs(road.fast(s) - f(s)).max() < 1e-3 * (2 * np.pi * 0.005 / 0.5) ** 4 / 384 * 1.01
    np.testing.assert_allclose(road(s, 1), 1e-3 * 2 * np.pi / 0.5 * np.cos(2 * np.pi * s / 0.5), rtol=1e-6, atol=1e-9)
    assert road == bvi.FunctionRoad(lambda u: 1e-3 * np.sin(2 * np.pi * u / 0.5), 20.0, spacing=0.1)
    assert road != bvi.FunctionRoad(f, 20.0, spacing=0.05) and road(25.0)[0] == pytest.approx(f(20.0))
    for bad, exc, match in [(lambda: bvi.FunctionRoad(lambda u: u * np.nan, 10.0), ValueError, "non-finite"),
                            (lambda: bvi.FunctionRoad(bvi.RoadProfile, 10.0), TypeError, "not a class"),
                            (lambda: bvi.FunctionRoad(f, 10.0, spacing=20.0), ValueError, "spacing"),
                            (lambda: bvi.FunctionRoad(f, -1.0), ValueError, "length"),
                            (lambda: road(1.0, 2), ValueError, "derivative")]:
        with pytest.raises(exc, match=match):
            bad()


def test_hermite_grid_step_and_size_limit():
    """Mutation testing (issue 21.6): the FunctionRoad table has step exactly spacing/20 from 0 to
    length (``ceil(20 L / spacing) + 1`` points); exactly MAX_GRID_POINTS points are allowed, one
    more is refused with the ratio length/spacing in the message."""
    from bvi_lib.model.road import MAX_GRID_POINTS, hermite_grid

    g = hermite_grid(2.0, 0.1)
    assert g.size == 401 and g[0] == 0.0 and g[-1] == 2.0
    assert np.allclose(np.diff(g), 0.005, rtol=1e-12, atol=0)
    assert hermite_grid(float(MAX_GRID_POINTS - 1), 20.0).size == MAX_GRID_POINTS
    with pytest.raises(ValueError, match=r"^length/spacing = 2e\+05: the road's table would need 4000001 points "
                                         r"\(at most 4000000\); raise spacing or shorten length$"):
        hermite_grid(1e4, 0.05)


def test_function_road_defaults_and_slope_argument():
    """Mutation testing (issue 21.6): FunctionRoad's documented defaults (spacing 0.1 m, as
    RoadProfile; not kinked), a callable slope is used as given (a slope of 2x the true one makes
    another table, so another fingerprint), and a non-callable slope is refused naming its type."""
    road = bvi.FunctionRoad(lambda s: 1e-3 * s, 10.0)
    assert road.spacing == 0.1 and road.kinked is False
    given = bvi.FunctionRoad(lambda s: 1e-3 * s, 10.0, slope=lambda s: np.full_like(s, 2e-3))
    assert given.fingerprint != road.fingerprint
    with pytest.raises(TypeError, match=r"^slope must be None or a callable dr/ds, got int$"):
        bvi.FunctionRoad(lambda s: 1e-3 * s, 10.0, slope=5)
