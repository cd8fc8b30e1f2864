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


def test_thesis_spectrum_is_the_hand_built_padded_fft_with_the_record_axis():
    """convention="thesis" against a hand-built Matlab ``fft(y, NFFT)`` example: zeros
    appended to NFFT = 2^nextpow2(N) samples, bin k labelled k/(N dt) (not k/(NFFT dt)),
    amplitude 2|Y_k|/N.  A 6 s record at dt = 1e-4 s has N = 60001, NFFT = 65536."""
    dt, N = 1e-4, 60001
    t = dt * np.arange(N)
    a = 0.3 * np.sin(2 * np.pi * 10.07 * t) + 0.05 * np.cos(2 * np.pi * 1.3 * t)
    assert bvi.metrics.thesis_fft_length(N, dt) == (60001, 65536)
    assert bvi.metrics.thesis_fft_length(20001, dt) == (20001, 32768)
    padded = np.concatenate([a, np.zeros(65536 - N)])
    Y = np.fft.fft(padded)[:65536 // 2 + 1]
    A_hand = 2 * np.abs(Y) / N
    A_hand[0] /= 2
    A_hand[-1] /= 2
    f_hand = np.arange(65536 // 2 + 1) / (N * dt)
    f, A = bvi.amplitude_spectrum(a, dt, convention="thesis")
    np.testing.assert_allclose(f, f_hand, rtol=1e-14)
    np.testing.assert_allclose(A, A_hand, rtol=1e-12, atol=1e-15)
    # the mislabelling: the 10.07 Hz sinusoid peaks on the label 10.07 x NFFT/N = 11.0 Hz
    fp, Ap = bvi.spectral_peak(f, A, fmin=5.0)
    assert fp == pytest.approx(10.07 * 65536 / N, abs=0.5 / (N * dt))
    assert Ap == pytest.approx(0.3, rel=0.02)                     # padding keeps the amplitude (up to leakage)
    # the physical convention is unchanged by the new keyword
    f0, A0 = bvi.amplitude_spectrum(a, dt)
    f1, A1 = bvi.amplitude_spectrum(a, dt, convention="physical")
    assert np.array_equal(f0, f1) and np.array_equal(A0, A1) and f0[1] == pytest.approx(1 / (N * dt))


def test_thesis_spectrum_of_a_coarse_record_uses_the_thesis_lines():
    """At dt = 1e-3 s (6001 samples for 6 s) the thesis's spectrum is evaluated on the
    true lines k/(65536 x 1e-4 s), labelled k/(60001 x 1e-4 s); checked against a direct
    DTFT sum  X(f) = sum_n a_n exp(-2 pi i f n dt)  and, for a band-limited signal,
    against the padded FFT of the same signal sampled at 1e-4 s."""
    T = 6.0
    sig = lambda t: 0.2 * np.sin(2 * np.pi * 3.18 * t) + 0.1 * np.sin(2 * np.pi * 0.9 * t + 0.4)
    dt = 1e-3
    a = sig(np.arange(6001) * dt)
    f, A = bvi.amplitude_spectrum(a, dt, convention="thesis")
    assert f[1] == pytest.approx(1 / (60001 * 1e-4))
    assert f[-1] * 60001 / 65536 < 0.5 / dt                        # below the coarse Nyquist
    k = np.array([0, 7, 21, 300])
    f_true = k / (65536 * 1e-4)
    X = np.exp(-2j * np.pi * np.outer(f_true, np.arange(a.size) * dt)) @ a
    A_direct = 2 * np.abs(X) / a.size
    A_direct[0] /= 2
    np.testing.assert_allclose(A[k], A_direct, rtol=1e-9, atol=1e-12)
    fine = sig(np.arange(60001) * 1e-4)
    f_fine, A_fine = bvi.amplitude_spectrum(fine, 1e-4, convention="thesis")
    np.testing.assert_allclose(f_fine[:f.size], f, rtol=1e-14)
    np.testing.assert_allclose(A[:200], A_fine[:200], atol=2e-3 * 0.2)
    assert bvi.spectral_peak(f, A, fmin=2.0)[0] == bvi.spectral_peak(f_fine, A_fine, fmin=2.0)[0]
    T_rec = (a.size - 1) * dt
    assert T_rec == pytest.approx(T)


def test_thesis_spectrum_rejects_bad_input():
    with pytest.raises(ValueError, match="convention"):
        bvi.amplitude_spectrum(np.ones(8), 1e-3, convention="matlab")
    with pytest.raises(ValueError, match="reference_dt"):
        bvi.amplitude_spectrum(np.ones(8), 1e-5, convention="thesis")
    with pytest.raises(ValueError, match="n \\(samples\\)"):
        bvi.metrics.thesis_fft_length(1, 1e-4)


def test_metrics_messages_and_edges_written_out():
    """Mutation testing (issue 21.6): each metric names the bad parameter exactly, a one-sample
    record is legal (min = max = rms = the sample), an empty or all-zero reference has no peak,
    spectral_peak searches from 0 Hz by default, traversed_spectrum samples at dt = 1 ms by default
    (a record of length / (speed dt) samples: 10 m at 10 m/s -> 1000 samples -> 501 lines)."""
    import bvi_lib.solve.metrics as mt

    assert mt.extremes([2.0]) == {"min": 2.0, "max": 2.0, "rms": 2.0}
    for call, exc, msg in [
            (lambda: mt.extremes("abc"), TypeError, r"^a must be an array of numbers"),
            (lambda: mt.extremes([]), ValueError, r"^a: empty record$"),
            (lambda: mt.peak_error("abc", [1.0]), TypeError, r"^y must be an array of numbers"),
            (lambda: mt.peak_error([1.0], "abc"), TypeError, r"^reference must be an array of numbers"),
            (lambda: mt.peak_error([], []), ValueError,
             r"^reference is identically zero \(or empty\): no peak to relate the error to$"),
            (lambda: mt.peak_error([1.0], [0.0]), ValueError, r"^reference is identically zero"),
            (lambda: mt.linear_r2("abc", [1.0, 2.0, 3.0]), TypeError, r"^x must be an array of numbers"),
            (lambda: mt.linear_r2([1.0, 2.0, 3.0], "abc"), TypeError, r"^y must be an array of numbers"),
            (lambda: mt.linear_r2([1.0, 1.0, 1.0], [1.0, 2.0, 3.0]), ValueError,
             r"^x and y must not be constant \(R\^2 undefined\)$"),
            (lambda: mt.spectral_peak("abc", [1.0]), TypeError, r"^f must be an array of numbers"),
            (lambda: mt.traversed_spectrum(np.sin, "10", 10.0), TypeError, r"^speed must be"),
            (lambda: mt.traversed_spectrum(np.sin, 10.0, "10"), TypeError, r"^length must be"),
            (lambda: mt.traversed_spectrum(np.sin, 10.0, 10.0, "1e-3"), TypeError, r"^dt must be")]:
        with pytest.raises(exc, match=msg):
            call()
    assert mt.spectral_peak([0.5, 2.0], [3.0, 1.0]) == (0.5, 3.0)
    f, A = mt.traversed_spectrum(lambda x: np.sin(2 * np.pi * x), 10.0, 10.0)
    assert f.size == 501


def test_peak_statistics_mode_and_messages():
    """Mutation testing (issue 21.6): three spectra on lines 1, 2, 3 Hz peaking at 3, 3 and 1 Hz:
    the modal peak is 3 Hz (not the lowest peak), held by 2 of 3 realizations, on a line spacing of
    1 Hz; bad f and S are named, and a 1-D S is refused (S must be (n_realizations, n_f))."""
    import bvi_lib.solve.metrics as mt

    f = np.array([1.0, 2.0, 3.0])
    S = np.array([[0.0, 1.0, 2.0], [0.0, 1.0, 5.0], [4.0, 1.0, 0.0]])
    st = mt.peak_statistics(f, S)
    assert st.df == 1.0 and st.f_mode == 3.0 and st.share == pytest.approx(2 / 3)
    for call, exc, msg in [(lambda: mt.peak_statistics("abc", S), TypeError, r"^f must be an array of numbers"),
                           (lambda: mt.peak_statistics(f, "abc"), TypeError, r"^S must be an array of numbers"),
                           (lambda: mt.peak_statistics(f, S[0]), ValueError, r"^S must be 2-dimensional")]:
        with pytest.raises(exc, match=msg):
            call()


def test_amplitude_spectrum_of_cosines_on_the_lines_and_at_nyquist_closed_form():
    """Mutation testing (issue 21.6), closed forms of the one-sided normalisation: for N = 8,
    a = 0.5 + 0.3 cos(2 pi n/8) + 0.2 (-1)^n has lines 0.5 (DC), 0.3 (bin 1) and 0.2 (the
    Nyquist bin 4, whose FFT value is N c, not N c / 2, so it is halved like DC); for odd N = 9
    the last bin k = 4 is an ordinary line: 0.3 cos(2 pi 4 n/9) shows 0.3.  A sine off the lines
    (2.5 periods in N = 10) leaks: its line at 2 and 3 cycles is |X_k| 2/N of the closed-form
    DTFT of a sampled sine.  N = 2 is the shortest record: [1, 3] = 2 - cos(pi n) -> [2, 1];
    N = 1 is refused, naming a."""
    import bvi_lib.solve.metrics as mt

    n = np.arange(8)
    f, A = mt.amplitude_spectrum(0.5 + 0.3 * np.cos(2 * np.pi * n / 8) + 0.2 * (-1.0) ** n, 0.25)
    np.testing.assert_allclose(f, [0.0, 0.5, 1.0, 1.5, 2.0], rtol=1e-15)
    np.testing.assert_allclose(A, [0.5, 0.3, 0.0, 0.0, 0.2], atol=1e-15)
    n = np.arange(9)
    f, A = mt.amplitude_spectrum(0.3 * np.cos(2 * np.pi * 4 * n / 9), 1.0)
    np.testing.assert_allclose(f, np.arange(5) / 9, rtol=1e-15)
    np.testing.assert_allclose(A, [0.0, 0.0, 0.0, 0.0, 0.3], atol=1e-15)
    # off a line: a_n = sin(w n), w = 2 pi 2.5/10; X_k = sum_n sin(w n) e^{-i 2 pi k n / N} (DTFT, by hand)
    N, nu = 10, 2.5
    n = np.arange(N)
    a = np.sin(2 * np.pi * nu * n / N)
    f, A = mt.amplitude_spectrum(a, 1.0)
    for k in (2, 3):
        z = lambda w: (1 - np.exp(1j * w * N)) / (1 - np.exp(1j * w))          # sum_n e^{i w n}
        wp, wm = 2 * np.pi * (nu - k) / N, 2 * np.pi * (-nu - k) / N
        X = (z(wp) - z(wm)) / 2j
        assert A[k] == pytest.approx(2 * abs(X) / N, rel=1e-12)
    f, A = mt.amplitude_spectrum([1.0, 3.0], 0.5)
    np.testing.assert_allclose(f, [0.0, 1.0])
    np.testing.assert_allclose(A, [2.0, 1.0], rtol=1e-15)
    with pytest.raises(ValueError, match=r"^a must hold at least 2 samples, got 1$"):
        mt.amplitude_spectrum([1.0], 1e-3)


def test_amplitude_spectrum_and_rms_refusals_read_exactly():
    """Mutation testing (issue 21.6): each refusal names its parameter and range in full."""
    import bvi_lib.solve.metrics as mt

    for call, exc, msg in [
            (lambda: mt.amplitude_spectrum("abc", 1e-3), TypeError, r"^a must be an array of numbers, got str 'abc'$"),
            (lambda: mt.amplitude_spectrum([1.0, 2.0], -1.0), ValueError,
             r"^dt \[s\] must be a finite number > 0, got -1\.0$"),
            (lambda: mt.amplitude_spectrum([1.0, 2.0], 1e-3, convention="matlab"), ValueError,
             r"^convention must be one of 'physical', 'thesis'; got 'matlab'$"),
            (lambda: mt.rms("abc"), TypeError, r"^a must be an array of numbers, got str 'abc'$"),
            (lambda: mt.rms([]), ValueError, r"^a: empty record$")]:
        with pytest.raises(exc, match=msg):
            call()


def test_rms_of_known_records():
    """RMS closed forms (Eq. 3.24): a constant c -> |c|; a square wave +-2 -> 2; the samples
    3, 4 -> sqrt((9 + 16)/2); a cosine of amplitude 3 over whole periods -> 3/sqrt(2)."""
    assert bvi.rms([-1.5] * 7) == pytest.approx(1.5, rel=1e-15)
    assert bvi.rms([2.0, -2.0] * 5) == pytest.approx(2.0, rel=1e-15)
    assert bvi.rms([3.0, 4.0]) == pytest.approx(np.sqrt(12.5), rel=1e-15)
    assert bvi.rms(3.0 * np.cos(2 * np.pi * np.arange(64) / 16)) == pytest.approx(3 / np.sqrt(2), rel=1e-13)


def test_spectral_peak_bands_and_refusals_written_out():
    """Mutation testing (issue 21.6): spectral_peak searches fmin < f <= fmax (open below,
    closed above) and does not interpolate: against 0.3 sin(2 pi 5 t) + 0.5 sin(2 pi 12 t) on
    whole periods (1 s at 1 ms), the band (0, 8] gives (5 Hz, 0.3) and (8, inf) gives
    (12 Hz, 0.5); a 5.5 Hz sine (between lines 5 and 6) peaks on a line, not at 5.5.  On made-up
    lines: DC is excluded by default, fmax is included, fmin is not, a band below 1 Hz is legal;
    refusals name the parameter and range."""
    import bvi_lib.solve.metrics as mt

    dt = 1e-3
    t = dt * np.arange(1000)
    f, A = mt.amplitude_spectrum(0.3 * np.sin(2 * np.pi * 5 * t) + 0.5 * np.sin(2 * np.pi * 12 * t), dt)
    fp, Ap = mt.spectral_peak(f, A, fmax=8.0)
    assert fp == pytest.approx(5.0) and Ap == pytest.approx(0.3, rel=1e-9)
    fp, Ap = mt.spectral_peak(f, A, fmin=8.0)
    assert fp == pytest.approx(12.0) and Ap == pytest.approx(0.5, rel=1e-9)
    fp, _ = mt.spectral_peak(*mt.amplitude_spectrum(np.sin(2 * np.pi * 5.5 * t), dt))
    assert fp in (5.0, 6.0)
    lines, amp = [0.0, 0.25, 0.5, 1.0, 2.0], [9.0, 1.0, 2.0, 3.0, 7.0]
    assert mt.spectral_peak(lines, amp) == (2.0, 7.0)                    # DC (9) excluded
    assert mt.spectral_peak(lines, amp, fmax=1.0) == (1.0, 3.0)          # fmax included, 2 Hz out
    assert mt.spectral_peak(lines, amp, fmax=0.5) == (0.5, 2.0)          # below 1 Hz is legal
    assert mt.spectral_peak(lines, amp, fmin=0.5, fmax=1.0) == (1.0, 3.0)
    assert mt.spectral_peak(lines, [9.0, 1.0, 8.0, 3.0, 7.0], fmin=0.5) == (2.0, 7.0)   # fmin excluded
    for call, exc, msg in [
            (lambda: mt.spectral_peak([1.0], "abc"), TypeError, r"^A must be an array of numbers, got str 'abc'$"),
            (lambda: mt.spectral_peak([1.0, 2.0], [1.0]), ValueError,
             r"^f and A must have the same length, got 2 and 1$"),
            (lambda: mt.spectral_peak(lines, amp, fmin=-1.0), ValueError,
             r"^fmin \[Hz\] must be a finite number >= 0, got -1\.0$"),
            (lambda: mt.spectral_peak(lines, amp, fmax=-1.0), ValueError,
             r"^fmax \[Hz\] must be a finite number >= 0, got -1\.0$"),
            (lambda: mt.spectral_peak(lines, amp, fmax="2"), TypeError,
             r"^fmax \[Hz\] must be a real number >= 0, got str '2'$"),
            (lambda: mt.spectral_peak(lines, amp, fmin=1.0, fmax=1.0), ValueError,
             r"^fmax must be > fmin, got fmin = 1, fmax = 1 Hz$"),
            (lambda: mt.spectral_peak(lines, amp, fmin=5.0), ValueError, r"^no spectral line in \(5\.0, inf\] Hz$")]:
        with pytest.raises(exc, match=msg):
            call()


def test_thesis_fft_length_rule_written_out():
    """Mutation testing (issue 21.6): the rule in thesis_fft_length's docstring, by hand:
    N = round((n - 1) dt / reference_dt) + 1 samples at the thesis's step, NFFT = the smallest
    power of two >= N (Matlab's 2^nextpow2(N)); n = 2 is the shortest record; a power of two is
    its own NFFT; dt equal to reference_dt up to a relative 1e-9 (round-off) is accepted;
    refusals name n, dt and reference_dt with their ranges."""
    import bvi_lib.solve.metrics as mt

    for (n, dt), want in [((2, 1e-4), (2, 2)), ((3, 1e-4), (3, 4)), ((5, 1e-4), (5, 8)),
                          ((4096, 1e-4), (4096, 4096)), ((4097, 1e-4), (4097, 8192)),
                          ((6001, 1e-3), (60001, 65536)), ((np.int64(9), 2e-4), (17, 32))]:
        assert mt.thesis_fft_length(n, dt) == want
    assert mt.thesis_fft_length(10, 2e-4, reference_dt=2e-4) == (10, 16)
    assert mt.thesis_fft_length(10, 1e-4 * (1 - 1e-9)) == (10, 16)
    for call, msg in [(lambda: mt.thesis_fft_length(2.5, 1e-4), r"^n \(samples\) must be an int >= 2, got 2\.5$"),
                      (lambda: mt.thesis_fft_length(True, 1e-4), r"^n \(samples\) must be an int >= 2, got True$"),
                      (lambda: mt.thesis_fft_length(10, -1.0), r"^dt \[s\] must be a finite number > 0, got -1\.0$"),
                      (lambda: mt.thesis_fft_length(10, 1e-4, -1.0),
                       r"^reference_dt \[s\] must be a finite number > 0, got -1\.0$"),
                      (lambda: mt.thesis_fft_length(10, 5e-5),
                       r"^dt must be >= reference_dt = 0\.0001 s \(the thesis's step\), got 5e-05 s$")]:
        with pytest.raises(ValueError, match=msg):
            call()


def test_thesis_spectrum_at_twice_the_step_and_its_own_reference_step():
    """Mutation testing (issue 21.6): 9 samples at dt = 2e-4 s are N_ref = 17 samples at the
    thesis's step, NFFT = 32: true lines k / (32 x 1e-4 s) = k x 312.5 Hz strictly below this
    record's Nyquist 2500 Hz, i.e. k = 0..7 (k = 8 would sit ON the Nyquist), labelled
    k / (17 x 1e-4 s); every amplitude (the last one too, not halved) is 2|X(f)|/n of the direct
    DTFT sum X(f) = sum_n a_n exp(-2 pi i f n dt), DC halved.  With reference_dt = 2e-4 s the
    same record is its own reference: the zero-padded FFT of 9 -> 16 samples labelled k/(9 dt)."""
    import bvi_lib.solve.metrics as mt

    rng = np.random.default_rng(28)
    a = rng.normal(size=9)
    dt = 2e-4
    f, A = mt.amplitude_spectrum(a, dt, convention="thesis")
    np.testing.assert_allclose(f, np.arange(8) / (17 * 1e-4), rtol=1e-14)
    f_true = np.arange(8) / (32 * 1e-4)
    X = np.exp(-2j * np.pi * np.outer(f_true, np.arange(9) * dt)) @ a
    A_direct = 2 * np.abs(X) / 9
    A_direct[0] /= 2
    np.testing.assert_allclose(A, A_direct, rtol=1e-9, atol=1e-12)
    f, A = mt.amplitude_spectrum(a, dt, convention="thesis", reference_dt=dt)
    Y = np.fft.fft(np.concatenate([a, np.zeros(7)]))[:9]
    A_hand = 2 * np.abs(Y) / 9
    A_hand[0] /= 2
    A_hand[-1] /= 2
    np.testing.assert_allclose(f, np.arange(9) / (9 * dt), rtol=1e-14)
    np.testing.assert_allclose(A, A_hand, rtol=1e-12, atol=1e-15)


def test_detectability_formula_on_exact_batched_spectra():
    """Mutation testing (issue 21.6): D = |mu_hi - mu_lo| / sigma, sigma^2 = the mean over the two
    levels of the mean squared Euclidean scatter of single spectra.  Two seeds per level at
    c_j +- s per frequency line j (n_f = 3): scatter norm^2 = n_f s^2 exactly, the means differ by
    d on every line, so D = d sqrt(n_f) / sqrt(n_f (s_lo^2 + s_hi^2) / 2) = d / sqrt((s_lo^2 + s_hi^2)/2).
    Batched over a leading axis of two cases (d, s_lo, s_hi) = (1.5, 0.5, 0.5) -> 3 and
    (2, 1, sqrt 7) -> 1: each case on its own, shape (2,).  A complex S (raw FFT values) is
    refused, not silently cast to its real part."""
    import bvi_lib.solve.metrics as mt

    c = np.array([1.0, -2.0, 0.5])

    def case(d, s_lo, s_hi):
        lo = np.stack([c - s_lo, c + s_lo])
        hi = np.stack([c + d - s_hi, c + d + s_hi])
        return np.stack([lo, hi])                                   # (n_levels, n_seeds, n_f)

    S = np.stack([case(1.5, 0.5, 0.5), case(2.0, 1.0, np.sqrt(7.0))])
    D = mt.detectability(S)
    assert D.shape == (2,)
    np.testing.assert_allclose(D, [3.0, 1.0], rtol=1e-12)
    assert mt.detectability(S[1]) == pytest.approx(1.0, rel=1e-12)
    assert mt.detectability(S[0].tolist()) == pytest.approx(3.0, rel=1e-12)
    with pytest.raises(TypeError, match=r"^S must hold real numbers, got complex values$"):
        mt.detectability(S + 0j)


def test_traversed_spectrum_refuses_a_complex_profile():
    """A profile returning complex values is refused by name (it was cast to its real part
    with only a ComplexWarning)."""
    import bvi_lib.solve.metrics as mt

    with pytest.raises(TypeError, match=r"^profile\(x\) must hold real numbers, got complex values$"):
        mt.traversed_spectrum(lambda x: np.exp(1j * x), 10.0, 10.0)
    with pytest.raises(TypeError, match=r"^profile\(x\) must be an array of numbers"):
        mt.traversed_spectrum(lambda x: "flat", 10.0, 10.0)


def test_peak_statistics_within_bin_is_inclusive_at_the_edge():
    """within_bin counts |f_peak - f| <= 1.01 df: peaks on 1 Hz lines (df = 1) at 1 Hz, queried at
    -0.01 Hz (|1 - (-0.01)| = 1.01 exactly in floating point) -> inside; at -0.02 -> outside."""
    import bvi_lib.solve.metrics as mt

    st = mt.peak_statistics(np.array([0.0, 1.0, 2.0]), np.array([[0.0, 5.0, 1.0], [0.0, 4.0, 2.0]]))
    assert abs(1.0 - (-0.01)) == st.df * 1.01
    assert st.within_bin(-0.01) == 1.0 and st.within_bin(-0.02) == 0.0


def test_static_response_defaults_to_the_modal_static_displacement():
    """metrics.static_response's default is static="modal": the same array as the result's
    static_displacement(x, "modal") (a moving force, few modes, coarse step: fast)."""
    import bvi_lib.solve.metrics as mt

    bridge = thesis.table_2_1_bridge(2)
    res = bvi.simulate(bridge, bvi.MovingForce(1e5), speed=30.0, dt=2e-3, n_modes=3, method="fe")
    np.testing.assert_array_equal(mt.static_response(res, [9.0, 27.0]), res.static_displacement([9.0, 27.0], "modal"))
