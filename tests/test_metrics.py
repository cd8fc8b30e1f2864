"""Metrics: spectrum normalisation, RMS, impact factor."""
import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import thesis


def test_amplitude_spectrum_normalisation():
    """A sinusoid of amplitude 0.3 on a bin frequency gives a 0.3 peak there;
    a constant c gives c at 0 Hz; the bin is 1/(N dt)."""
    dt, N = 1e-3, 4000
    t = dt * np.arange(N)
    f, A = bvi.amplitude_spectrum(0.3 * np.sin(2 * np.pi * 5.0 * t) + 0.1, dt)
    assert f[1] == pytest.approx(1 / (N * dt))
    fp, Ap = bvi.spectral_peak(f, A, fmin=0.5)
    assert fp == pytest.approx(5.0) and Ap == pytest.approx(0.3, rel=1e-9)
    assert A[0] == pytest.approx(0.1)


def test_rms_of_sine():
    t = np.linspace(0, 1, 100001)[:-1]
    assert bvi.rms(2.0 * np.sin(2 * np.pi * 10 * t)) == pytest.approx(np.sqrt(2.0), rel=1e-9)
    e = bvi.extremes([-1.0, 2.0])
    assert e["min"] == -1.0 and e["max"] == 2.0


def test_impact_factor_vanishes_for_a_creeping_load():
    bridge = thesis.table_2_1_bridge(2)
    res = bvi.simulate(bridge, bvi.MovingForce(1e5), speed=0.5, dt=3e-3, n_modes=4, method="fe")
    I = res.impact_factor(np.array([9.0, 27.0]))
    assert np.all(np.abs(I) < 0.5)


def test_impact_factor_definition():
    """I = (max(-w_dyn)/max(-w_static) - 1) x 100, computed independently here."""
    bridge = thesis.table_2_1_bridge(2)
    res = bvi.simulate(bridge, thesis.half_car(), speed=30.0, dt=2e-4, n_modes=10)
    Dd = np.max(-res.bridge_displacement(9.0))
    Ds = np.max(-res.static_displacement(9.0)[:, 0])
    assert res.impact_factor(9.0) == pytest.approx((Dd / Ds - 1) * 100)
    with pytest.raises(ValueError, match="static"):
        res.impact_factor(9.0, static="quasi")


def test_detectability_index_on_synthetic_truth():
    """Two levels with a known mean shift d and unit noise per frequency:
    D -> d sqrt(n_f) / sqrt(n_f) = d (noise norm sqrt(n_f), shift norm d sqrt(n_f))."""
    rng = np.random.default_rng(0)
    n_seeds, n_f, d = 4000, 5, 1.5
    S = np.stack([rng.normal(0.0, 1.0, (n_seeds, n_f)), rng.normal(d, 1.0, (n_seeds, n_f))])
    assert bvi.detectability(S) == pytest.approx(d, rel=0.03)
    assert bvi.detectability(S[::-1]) == pytest.approx(d, rel=0.03)
    S_same = np.stack([rng.normal(0, 1, (n_seeds, n_f))] * 2)
    assert bvi.detectability(S_same) < 0.01


def test_peak_statistics_on_synthetic_spectra():
    """Peaks of known spectra: realizations peaking on lines 3, 3, 5 give f_mode = line 3, share 2/3."""
    f = np.arange(10) * 0.5
    S = np.zeros((3, 10))
    S[0, 3], S[1, 3], S[2, 5] = 1.0, 2.0, 4.0
    ps = bvi.peak_statistics(f, S)
    assert ps.f_mode == 1.5 and ps.share == pytest.approx(2 / 3) and ps.n == 3
    np.testing.assert_array_equal(ps.frequencies, [1.5, 1.5, 2.5])
    np.testing.assert_array_equal(ps.amplitudes, [1.0, 2.0, 4.0])
    assert ps.median() == 2.0 and ps.rank_of(2.0) == pytest.approx(200 / 3)
    assert ps.within_bin(2.0) == 1.0 and ps.within_bin(0.5) == 0.0
    with pytest.raises(ValueError, match="one column per frequency"):
        bvi.peak_statistics(f, S[:, :5])


@pytest.mark.filterwarnings("ignore:dt = 0.001 s is coarse")
@pytest.mark.slow
def test_quarter_car_spectra_result_round_trips_and_indexes():
    """QuarterCarSpectra: to_arrays/from_arrays round trip (the cache format) and named access."""
    qc = thesis.quarter_car_spectra([0, 1], cases=[1], speeds=(30.0,), classes=("A", "B"), levels=(60, 100),
                                    dt=1e-3, fmax=5.0, progress=False)
    again = thesis.QuarterCarSpectra.from_arrays(qc.to_arrays())
    f, S = again.of(1, 30.0, "B", 100)
    assert S.shape == (2, f.size) and np.array_equal(S, qc.spectra[0][0, 1, 1])
    assert qc.detectability(30.0).shape == (1, 2)
    with pytest.raises(ValueError, match="speed 10.0 is not in this sweep"):
        qc.of(1, 10.0, "A", 60)


@pytest.mark.filterwarnings("ignore:dt = 0.001 s is coarse")          # a coarse, fast run on purpose
def test_roughness_monte_carlo_result_round_trips():
    """RoughnessMonteCarlo: axes and shapes as documented, cache round trip exact."""
    mc = thesis.roughness_monte_carlo([0, 1], classes=("A",), settlement_cases=("No", "Left"), speeds=(30.0,),
                                      dt=1e-3, progress=False)
    assert mc.IF_A.shape == mc.IF_B.shape == (1, 2, 1, 2) and mc.n_seeds == 2
    again = thesis.RoughnessMonteCarlo.from_arrays(mc.to_arrays())
    assert np.array_equal(again.IF_A, mc.IF_A) and list(again.settlement_cases) == ["No", "Left"]
    assert mc.IF_A[0, 0, 0, 0] != mc.IF_A[0, 0, 0, 1]          # two seeds, two roads


def test_linear_r2_closed_forms():
    """R^2 by hand: 1 on a line; 0 for y = x^2 on symmetric x (best line is flat);
    x = 0..3, y = 0,1,0,1: slope 1/5, SS_reg = 1/5 of SS_tot = 1, so R^2 = 0.2."""
    assert bvi.linear_r2([50, 60, 80, 140], [1.0, 1.5, 2.5, 5.5]) == pytest.approx(1.0, abs=1e-12)
    assert bvi.linear_r2([-1, 0, 1], [1, 0, 1]) == pytest.approx(0.0, abs=1e-12)
    assert bvi.linear_r2([0, 1, 2, 3], [0, 1, 0, 1]) == pytest.approx(0.2, abs=1e-12)


@pytest.mark.parametrize("x, y, match", [([1, 2], [1, 2], "length"), ([1, 2, 3], [1, 2], "length"),
                                         ([1, 2, 3], [4, 4, 4], "constant"), ([2, 2, 2], [1, 2, 3], "constant")])
def test_linear_r2_refuses_undefined_fits(x, y, match):
    with pytest.raises(ValueError, match=match):
        bvi.linear_r2(x, y)


def test_traversed_spectrum_puts_a_wavelength_at_v_over_lambda():
    """A sinusoidal profile of wavelength 4 m and amplitude 2 mm crossed at 20 m/s over 40 m:
    a line of height 2 mm at f = v / lambda = 5 Hz (an integer number of periods: no leakage)."""
    f, A = bvi.traversed_spectrum(lambda x: 2e-3 * np.sin(2 * np.pi * x / 4.0), 20.0, 40.0, dt=1e-3)
    assert f[1] == pytest.approx(20.0 / 40.0)
    k = np.argmax(A)
    assert f[k] == pytest.approx(5.0) and A[k] == pytest.approx(2e-3, rel=1e-9)


@pytest.mark.parametrize("kw, match", [({"speed": 0.0}, "speed"), ({"length": -1.0}, "length"), ({"dt": float("nan")}, "dt")])
def test_traversed_spectrum_refuses_bad_numbers(kw, match):
    args = {"speed": 20.0, "length": 40.0, "dt": 1e-3, **kw}
    with pytest.raises(ValueError, match=match):
        bvi.traversed_spectrum(np.sin, args["speed"], args["length"], args["dt"])


def test_peak_error_closed_form():
    """reference peak 4 (at the negative end), largest difference 0.5: 0.5 / 4 = 0.125;
    zero at a zero crossing of the reference does not blow it up."""
    ref = np.array([0.0, 2.0, -4.0, 1.0])
    assert bvi.peak_error(ref + np.array([0.0, 0.5, -0.25, 0.0]), ref) == pytest.approx(0.125)
    assert bvi.peak_error(ref, ref) == 0.0


@pytest.mark.parametrize("y, ref, match", [([1.0, 2.0], [1.0], "same shape"), ([0.0, 0.0], [0.0, 0.0], "identically zero"),
                                           ([np.nan, 1.0], [1.0, 1.0], "y")])
def test_peak_error_refuses(y, ref, match):
    with pytest.raises(ValueError, match=match):
        bvi.peak_error(y, ref)
