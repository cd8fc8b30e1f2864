"""Features of a drive-by pass: what the posterior compares with the model.

Profile features (the bridge record): linear, so they keep the sign
-------------------------------------------------------------------
The body acceleration on the bridge, ``a_i`` (i = 0..n-1, every dt), is
projected on the first ``K`` cosines of the record window (a DCT-II)::

    c_0 = (1/n) sum_i a_i,     c_k = (2/n) sum_i a_i cos(pi k (i + 1/2) / n),  k = 1..K-1,

each the amplitude (m/s^2) of a cosine of frequency ``k / (2 T)`` (``T = n
dt``).  ``K`` keeps the cosines below ``f_max`` -- below the car's own
resonance, where the ridden profile's curvature (``a ~ v^2 w0''``) lives and
the road's response is weakest.  Being linear in the record, they are linear
in the ridden profile: a camber (w0 up) and a sag (w0 down) give features of
opposite sign, so levels on either side of the camber/sag balance cannot be
confused -- unlike log powers, which are quadratic in it.  White noise of
standard deviation sigma adds ``sigma^2 B B^T`` to their covariance
(:func:`profile_noise_covariance`).

Vehicle features (the approach record): log band powers
--------------------------------------------------------
On the approach the car only rides the road, so the spectrum of its body
acceleration is the road's shaped by the car's transmissibility: its peak
tells the car's frequency and its width the damping.  ``z_b = log(mean
|X_l|^2)`` over the Hann-windowed lines ``X_l`` of each of ``n_bands`` equal
bands (:func:`approach_lines`, :func:`band_log_power`).

Noise level
-----------
:func:`noise_std` estimates white sensor noise from the record itself: the
second difference of a signal band-limited well below the Nyquist frequency
is tiny, and that of white noise has variance ``6 sigma^2``; a median
absolute deviation makes the estimate robust to the rare large step.

Units: m/s^2, s, Hz.
"""
from __future__ import annotations

import numpy as np

from ...infra.checks import check_array, check_int, check_real


def as_record(name: str, a, min_size: int = 16) -> np.ndarray:
    """`a` as a finite real 1-D float record of at least `min_size` samples, else TypeError/ValueError naming `name`."""
    if isinstance(a, (str, bytes)) or a is None:
        raise TypeError(f"{name} must be a 1-D array of accelerations (m/s^2), got {type(a).__name__}")
    try:
        arr = np.asarray(a)
    except Exception as exc:                                  # ragged lists and the like
        raise TypeError(f"{name} must be a 1-D array of accelerations (m/s^2): {exc}") from None
    if np.iscomplexobj(arr):
        raise TypeError(f"{name} must hold real accelerations (m/s^2), got complex values")
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool):
        raise TypeError(f"{name} must hold numbers (m/s^2), got dtype {arr.dtype}")
    arr = arr.astype(float)
    if arr.ndim != 1 or arr.size < min_size:
        raise ValueError(f"{name} must be a 1-D record of at least {min_size} samples, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or inf")
    return arr


def n_cosines(n: int, dt: float, f_max: float) -> int:
    """Cosines of an `n`-sample record at or below `f_max` Hz (``k / (2 n dt) <= f_max``), at least 2."""
    n = check_int("n (samples)", n, 2)
    dt = check_real("dt [s]", dt, 0.0, lo_open=True)
    f_max = check_real("f_max [Hz]", f_max, 0.0, 0.5 / dt, lo_open=True)
    return max(2, int(np.floor(2 * n * dt * f_max + 1e-9)) + 1)


def cosine_basis(n: int, K: int) -> np.ndarray:
    """The projection of the profile features, shape (K, n) (module docstring)."""
    n = check_int("n (samples)", n, 1)
    K = check_int("K (cosines)", K, 1, n)
    i = np.arange(n)
    k = np.arange(K)[:, None]
    B = np.cos(np.pi * k * (i[None, :] + 0.5) / n) * (2.0 / n)
    B[0] *= 0.5
    return B


def profile_features(record, K: int) -> np.ndarray:
    """The first `K` cosine amplitudes of a bridge record (m/s^2), shape (K,)."""
    a = as_record("bridge record", record)
    K = check_int("K (cosines)", K)
    if not 2 <= K <= a.size // 2:
        raise ValueError(f"K (cosines) must be between 2 and half the record ({a.size // 2}), got {K}")
    return cosine_basis(a.size, K) @ a


def profile_noise_covariance(n: int, K: int, sigma: float) -> np.ndarray:
    """Covariance (K, K) that white noise of std `sigma` adds to :func:`profile_features`."""
    sigma = check_real("sigma [m/s^2]", sigma, 0.0)
    B = cosine_basis(n, K)
    return sigma**2 * (B @ B.T)


def approach_lines(record, dt: float):
    """Hann-windowed spectrum lines of an approach record.

    Returns
    -------
    f : ndarray, shape (n_lines,)
        Hz.
    X : ndarray, shape (n_lines,), complex
        ``rfft((a - mean(a)) w)`` (m/s^2 per sample, unscaled).
    window_power : float
        ``sum w^2``: white noise of std sigma adds ``sigma^2 sum w^2`` to every ``E|X|^2``.
    """
    a = as_record("approach record", record)
    dt = check_real("dt [s]", dt, 0.0, lo_open=True)
    w = np.hanning(a.size)
    return np.fft.rfftfreq(a.size, dt), np.fft.rfft((a - a.mean()) * w), float(np.sum(w**2))


def band_edges(f_lo: float, f_hi: float, n_bands: int) -> np.ndarray:
    """``n_bands + 1`` equal band edges (Hz)."""
    f_lo = check_real("f_lo [Hz]", f_lo, 0.0)
    f_hi = check_real("f_hi [Hz]", f_hi, f_lo, lo_open=True)
    n_bands = check_int("n_bands", n_bands, 1)
    return np.linspace(f_lo, f_hi, n_bands + 1)


def band_log_power(f, power, edges) -> np.ndarray:
    """``log`` of the mean of `power` (..., n_lines) over the lines of each band; shape (..., n_bands).

    Raises ValueError if a band holds no line (the record is too short for the bands).
    """
    f = check_array("f [Hz]", f)
    power = np.asarray(power)
    if power.shape[-1:] != f.shape:
        raise ValueError(f"power must have one value per line of f ({f.size}) on its last axis, got shape {power.shape}")
    which = np.searchsorted(edges, f, side="right") - 1
    out = []
    for b in range(len(edges) - 1):
        sel = which == b
        if not np.any(sel):
            raise ValueError(f"band {edges[b]:.3g}-{edges[b + 1]:.3g} Hz holds no spectral line: the approach "
                             f"record resolves {f[1] - f[0]:.3g} Hz; record a longer approach or use fewer bands")
        out.append(np.log(np.mean(power[..., sel], axis=-1) + 1e-300))
    return np.stack(out, axis=-1)


def noise_std(record) -> float:
    """White-noise standard deviation (m/s^2) estimated from a record (module docstring)."""
    a = as_record("record", record)
    d2 = np.diff(a, 2)
    return float(np.median(np.abs(d2 - np.median(d2))) / 0.6744897501960817 / np.sqrt(6.0))


__all__ = ["as_record", "n_cosines", "cosine_basis", "profile_features", "profile_noise_covariance", "approach_lines",
           "band_edges", "band_log_power", "noise_std"]
