"""Response metrics: impact factor (Eq. 2.21 / 3.25), RMS acceleration
(Eq. 3.24), amplitude spectra with peak picking (Figs. 4.15-4.24, Table 4.3)
max/min summaries (Table 3.2), the detectability of prestress loss and the
straight-line fit used to judge "almost linear" (Section 2.5).

Impact factor
-------------
``I = (D_d / D_s - 1) x 100 %`` at a point x: ``D_d`` the largest downward
dynamic displacement at x during the run, ``D_s`` the largest downward
quasi-static displacement at x under the static axle loads at the same
positions (Eq. 2.8 with zero velocities and accelerations).  ``static="modal"``
computes ``D_s`` with the run's modes (the thesis's way, consistent
truncation); ``static="exact"`` with beam theory, through influence lines
(Maxwell-Betti: the deflection at x under a unit load at xi equals the
deflection at xi under a unit load at x).

Amplitude spectrum
------------------
One-sided, amplitude-normalised: ``A(f_k) = 2 |X_k| / N`` for ``0 < f_k <
f_Nyquist`` and ``|X_0|/N`` at f = 0, ``X = FFT(a)`` of the N samples, so a
sinusoid of amplitude ``a`` shows a peak of height ``a`` at its frequency (up
to leakage).  The bin width is ``df = 1/(N dt)``: the record length fixes
the frequency resolution.

The thesis's spectrum (``convention="thesis"``)
-----------------------------------------------
Only for comparing with the thesis (Table 4.3, Figs. 4.17-4.24); the
project's own results keep the physical axis.  The thesis's peaks are
reproduced by Matlab's old ``fft(y, NFFT)`` example: the record is padded
with zeros to ``NFFT = 2^nextpow2(N)`` samples, but bin k is labelled
``k / (N dt)`` (the axis ``Fs*(0:L/2)/L`` of the unpadded record) instead of
its true frequency ``k / (NFFT dt)``.  Every label is then the true
frequency x ``NFFT / N``: x 65536/60001 = 1.092 for a 6 s record at dt =
1e-4 s, x 32768/20001 = 1.638 for a 2 s one, and the labels still fall on
the grid ``k / T`` of the record length T.  ``N`` and ``NFFT`` are those of
the thesis's time step ``reference_dt`` (1e-4 s), whatever the step of the
given record: at a coarser dt the spectrum is evaluated at the same true
frequencies ``k / (NFFT reference_dt)`` (a chirp-z transform), so a coarse
simulation gives the thesis's axis too.  Amplitudes keep the normalisation
above (``2 |X_k| / N`` with the record's own N): padding does not change
them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..infra.checks import check_array, check_choice, check_number, check_positions, check_real
from ..model.statics import static_deflection


def static_response(res, x, static: str = "modal") -> np.ndarray:
    """Quasi-static displacement at x under the static axle loads at their
    positions of each step, shape (n_steps, n_x) (m, up +)."""
    x = check_positions("x", x, 0.0, res.bridge.length)
    check_choice("static", static, ("modal", "exact"))
    pos, on = res.positions, res.on_bridge
    loads = -np.broadcast_to(np.concatenate([s.Ws for s in res.systems]), pos.shape)  # downward
    out = np.zeros((res.n_steps, x.size))
    if static == "modal":
        Wx = res.modes.shapes(x) / res.modes.omega[:, None] ** 2           # (n_modes, n_x)
        for k in range(pos.shape[1]):
            m = on[:, k]
            W, _ = res.tables.mode_table(pos[m, k])                               # (n_on, n_modes)
            out[m] += loads[m, k][:, None] * (W @ Wx)
    elif static == "exact":
        grid = np.linspace(0.0, res.bridge.length, 2001)
        for j, xj in enumerate(x):
            infl = static_deflection(res.bridge, grid, [xj], [1.0])       # unit load at x_j
            for k in range(pos.shape[1]):
                m = on[:, k]
                out[m, j] += loads[m, k] * np.interp(pos[m, k], grid, infl)
    else:
        raise ValueError(f"static must be 'modal' or 'exact', got {static!r}")
    return out


def impact_factor(res, x, static: str = "modal") -> np.ndarray:
    """Impact factor in % at x (Eq. 2.21); scalar x gives a float.

    Parameters
    ----------
    res : SimulationResult
    x : float or array_like, shape (n_x,)
    static : {"modal", "exact"}
    """
    scalar = np.ndim(x) == 0
    xa = check_positions("x", x, 0.0, res.bridge.length)
    check_choice("static", static, ("modal", "exact"))
    Dd = np.max(-res.bridge_displacement(xa), axis=0)
    Ds = np.max(-static_response(res, xa, static), axis=0)
    if np.any(Ds <= 0):
        raise ValueError("the static displacement is not downward at some x (a support?): "
                         "the impact factor is undefined there")
    I = (Dd / Ds - 1.0) * 100.0
    return float(I[0]) if scalar else I


def rms(a) -> float:
    """Root mean square (Eq. 3.24): sqrt(mean(a^2)) over the record."""
    a = check_array("a", a)
    if a.size == 0:
        raise ValueError("a: empty record")
    return float(np.sqrt(np.mean(a * a)))


#: The thesis's time step (Sections 3.4.3, 4.4.1): its FFT lengths are those of records sampled at it.
THESIS_DT = 1e-4


def thesis_fft_length(n: int, dt: float, reference_dt: float = THESIS_DT) -> tuple:
    """``(N, NFFT)`` of the thesis's FFT of a record of `n` samples at step `dt`.

    ``N = round((n - 1) dt / reference_dt) + 1`` is the number of samples of
    the same record at the thesis's step, ``NFFT = 2^nextpow2(N)`` (Matlab's
    ``nextpow2``: the smallest power of two >= N).  E.g. 6 s at 1e-4 s:
    (60001, 65536); 2 s: (20001, 32768).
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
        raise ValueError(f"n (samples) must be an int >= 2, got {n!r}")
    dt = check_number("dt [s]", dt)
    reference_dt = check_number("reference_dt [s]", reference_dt)
    if dt < reference_dt * (1 - 1e-9):
        raise ValueError(f"dt must be >= reference_dt = {reference_dt:g} s (the thesis's step), got {dt:g} s")
    N = int(round((n - 1) * dt / reference_dt)) + 1
    return N, 1 << int(np.ceil(np.log2(N)))


def amplitude_spectrum(a, dt: float, convention: str = "physical", reference_dt: float = THESIS_DT):
    """One-sided amplitude spectrum (module docstring normalisation).

    Parameters
    ----------
    a : array_like, shape (N,)
    dt : float
        Sampling step (s).
    convention : {"physical", "thesis"}
        ``"physical"`` (default): lines ``k / (N dt)``, ``k = 0 .. N//2``.
        ``"thesis"``: the thesis's zero-padded FFT with its mislabelled axis
        (module docstring): true frequencies ``k / (NFFT reference_dt)``,
        returned labelled ``k / (N_ref reference_dt)``, ``k = 0 .. K`` with
        ``K = NFFT/2`` at ``dt = reference_dt`` (fewer below a coarser
        record's Nyquist); ``(N_ref, NFFT) =``
        :func:`thesis_fft_length`.  Multiply a label by ``N_ref / NFFT`` for
        the true frequency.
    reference_dt : float
        The thesis's step (s), used by ``convention="thesis"`` only.

    Returns
    -------
    f : ndarray, shape (N//2 + 1,) or (K + 1,)  Hz (the thesis's labels with ``"thesis"``)
    A : ndarray, same shape, units of `a`
    """
    a = check_array("a", a)
    dt = check_number("dt [s]", dt)
    check_choice("convention", convention, ("physical", "thesis"))
    N = a.size
    if N < 2:
        raise ValueError(f"a must hold at least 2 samples, got {N}")
    if convention == "thesis":
        return _thesis_spectrum(a, dt, reference_dt)
    X = np.fft.rfft(a)
    A = 2.0 * np.abs(X) / N
    A[0] /= 2.0
    if N % 2 == 0:
        A[-1] /= 2.0
    return np.fft.rfftfreq(N, dt), A


def _thesis_spectrum(a, dt, reference_dt):
    """The thesis's padded FFT (see :func:`amplitude_spectrum`)."""
    n_ref, nfft = thesis_fft_length(a.size, dt, reference_dt)
    if abs(dt / reference_dt - 1) < 1e-9:
        X = np.fft.rfft(a, nfft)                        # a padded with zeros to nfft samples
        K = nfft // 2
    else:                                               # the same true lines, below this record's Nyquist
        df_true = 1.0 / (nfft * reference_dt)
        K = int(np.floor(0.5 / (dt * df_true) * (1 - 1e-12)))
        from scipy.signal import czt      # here: import bvi_lib does not need scipy.signal
        X = czt(a, K + 1, np.exp(-2j * np.pi * df_true * dt), 1.0)
    A = 2.0 * np.abs(X) / a.size
    A[0] /= 2.0
    if abs(dt / reference_dt - 1) < 1e-9:
        A[-1] /= 2.0                                    # the Nyquist line of the padded record
    return np.arange(K + 1) / (n_ref * reference_dt), A


def traversed_spectrum(profile, speed: float, length: float, dt: float = 1e-3):
    """Amplitude spectrum of a profile as a vehicle at `speed` sees it crossing `length`.

    The profile ``r(x)`` is sampled at ``x = v t``, ``t = 0, dt, ... < L / v``,
    so a wavelength ``lambda`` appears at ``f = v / lambda`` (Fig. 3.14).

    Parameters
    ----------
    profile : callable
        ``profile(x) -> ndarray`` (m), e.g. a :class:`~bvi_lib.model.road.RoadProfile`
        or ``lambda x: settlement_deflection(bridge, x)``.
    speed, length, dt : float
        m/s, m, s.

    Returns
    -------
    f, A : ndarray
        As :func:`amplitude_spectrum` (A in m).
    """
    speed, length, dt = (check_number(n, v) for n, v in
                         (("speed", speed), ("length", length), ("dt", dt)))
    t = np.arange(0.0, length / speed, dt)
    return amplitude_spectrum(check_array("profile(x)", profile(speed * t)), dt)


def spectral_peak(f, A, fmin: float = 0.0, fmax: float = np.inf):
    """Largest spectral value in ``fmin < f <= fmax``: (frequency, amplitude)."""
    f, A = check_array("f", f), check_array("A", A)
    if f.shape != A.shape:
        raise ValueError(f"f and A must have the same length, got {f.size} and {A.size}")
    fmin = check_real("fmin [Hz]", fmin, lo=0.0)
    fmax = float(fmax) if fmax == np.inf else check_real("fmax [Hz]", fmax, lo=0.0)
    if not fmax > fmin:
        raise ValueError(f"fmax must be > fmin, got fmin = {fmin:g}, fmax = {fmax:g} Hz")
    m = (f > fmin) & (f <= fmax)
    if not np.any(m):
        raise ValueError(f"no spectral line in ({fmin}, {fmax}] Hz")
    i = np.argmax(np.where(m, A, -np.inf))
    return float(f[i]), float(A[i])


def extremes(a) -> dict:
    """{'min', 'max', 'rms'} of a record (Table 3.2 style)."""
    a = check_array("a", a)
    if a.size == 0:
        raise ValueError("a: empty record")
    return {"min": float(np.min(a)), "max": float(np.max(a)), "rms": rms(a)}


def peak_error(y, reference) -> float:
    """Largest difference from a reference record, relative to the reference's peak.

    ``max |y - reference| / max |reference|`` -- the error measure every
    verification in the notebooks quotes ("% of the peak"): insensitive to
    zero crossings, where a pointwise relative error blows up.

    Parameters
    ----------
    y, reference : array_like, same shape
        ``reference`` not identically zero.
    """
    y, reference = check_array("y", y), check_array("reference", reference)
    if y.shape != reference.shape:
        raise ValueError(f"y and reference must have the same shape, got {y.shape} and {reference.shape}")
    peak = np.abs(reference).max() if reference.size else 0.0
    if peak == 0.0:
        raise ValueError("reference is identically zero (or empty): no peak to relate the error to")
    return float(np.abs(y - reference).max() / peak)


def linear_r2(x, y) -> float:
    """Coefficient of determination of the least-squares straight line through (x, y).

    ``R^2 = 1 - sum (y - y_fit)^2 / sum (y - mean y)^2``; 1 for points on a
    line, 0 when the line explains nothing.  Section 2.5 calls the maximum
    acceleration "almost linear" in the prestress force from 50 to 140 %;
    Chapter 2's notebook tests that statement with this number.

    Parameters
    ----------
    x, y : array_like, shape (n,), n >= 3
        ``y`` must not be constant.
    """
    x, y = check_array("x", x), check_array("y", y)
    if x.shape != y.shape or x.size < 3:
        raise ValueError(f"x and y must be of equal length >= 3, got {x.size} and {y.size}")
    if np.ptp(x) == 0 or np.ptp(y) == 0:
        raise ValueError("x and y must not be constant (R^2 undefined)")
    c = np.polyfit(x, y, 1)
    return float(1 - np.sum((y - np.polyval(c, x)) ** 2) / np.sum((y - y.mean()) ** 2))


def detectability(S: np.ndarray, lo: int = 0, hi: int = -1) -> np.ndarray:
    """Detectability index of prestress loss from acceleration spectra.

    ``D = |mu_hi - mu_lo| / sigma``: the distance between the mean spectra at
    two prestress levels (default the lowest and highest), relative to the
    root-mean-square scatter of single spectra about their level's mean over
    the roughness realizations (Euclidean norms over frequency).  D > 2 means
    a single drive separates the two levels against the road noise.

    Parameters
    ----------
    S : ndarray, shape (..., n_levels, n_seeds, n_f)
        Real, finite amplitudes (complex FFT values are refused: take ``abs`` first).

    Returns
    -------
    ndarray, shape (...)
    """
    S = check_array("S", S, ndim=None)
    a, b = S[..., lo, :, :], S[..., hi, :, :]
    mu_a, mu_b = a.mean(axis=-2), b.mean(axis=-2)
    sep = np.linalg.norm(mu_b - mu_a, axis=-1)
    var = 0.5 * (np.mean(np.sum((a - mu_a[..., None, :]) ** 2, axis=-1), axis=-1)
                 + np.mean(np.sum((b - mu_b[..., None, :]) ** 2, axis=-1), axis=-1))
    return sep / np.sqrt(var)


@dataclass(frozen=True)
class PeakStatistics:
    """Spectral peaks of many realizations of one spectrum (Table 4.3 style).

    Attributes
    ----------
    frequencies, amplitudes : ndarray, shape (n_realizations,)
        Peak frequency (Hz) and amplitude of each realization
        (:func:`spectral_peak` over the whole band).
    df : float
        Line spacing (Hz).
    f_mode : float
        The most frequent peak line (Hz); ties go to the lower line.
    share : float
        Fraction of realizations peaking on `f_mode`.
    """

    frequencies: np.ndarray
    amplitudes: np.ndarray
    df: float
    f_mode: float
    share: float

    @property
    def n(self) -> int:
        return self.frequencies.size

    def median(self) -> float:
        return float(np.median(self.amplitudes))

    def percentile(self, q) -> float:
        """The q-th percentile of the peak amplitudes."""
        return float(np.percentile(self.amplitudes, q))

    def rank_of(self, amplitude: float) -> float:
        """Percentage of realizations whose peak amplitude is <= `amplitude`."""
        return float(100 * np.mean(self.amplitudes <= amplitude))

    def within_bin(self, f: float) -> float:
        """Fraction of realizations whose peak lies within one line (x 1.01) of `f`."""
        return float(np.mean(np.abs(self.frequencies - f) <= self.df * 1.01))


def peak_statistics(f, S) -> PeakStatistics:
    """:class:`PeakStatistics` of spectra `S` (n_realizations, n_f) on the lines `f` (n_f,)."""
    f, S = check_array("f", f), check_array("S", S, ndim=2)
    if S.shape[1] != f.size:
        raise ValueError(f"S must have one column per frequency line ({f.size}), got shape {S.shape}")
    df = f[1] - f[0]
    peaks = np.array([spectral_peak(f, s) for s in S])
    vals, counts = np.unique(np.round(peaks[:, 0] / df).astype(int), return_counts=True)
    return PeakStatistics(peaks[:, 0], peaks[:, 1], float(df), float(vals[np.argmax(counts)] * df),
                          float(counts.max() / len(peaks)))
