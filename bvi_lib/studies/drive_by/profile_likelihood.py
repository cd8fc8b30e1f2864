"""The likelihood pieces of the drive-by profile posterior (:mod:`bvi_lib.studies.drive_by.posterior`):
the passes checked against the tables' windows (:func:`checked_passes`), the Hartlap factor, the
road covariance of the profile features, the Gaussian model of the approach band powers, a stable
``log(Phi(b) - Phi(a))`` and the noise level of a record.

Convention: records in m/s^2, features as :mod:`bvi_lib.studies.drive_by.features`.
"""
from __future__ import annotations

import warnings

import numpy as np
from scipy import special

from ...infra.checks import check_instance
from .features import as_record, approach_lines, band_log_power, noise_std
from .passes import PassRecord
from .tables import ProfileTables


# --- the likelihood pieces -----------------------------------------------------------------

class SpeedWarning(UserWarning):
    """A bridge record's length implies another speed than the tables were made for."""


def checked_passes(passes, tables: ProfileTables) -> list:
    """Validated passes on the tables' windows.

    A bridge record is cut by position (left to right support), so its length
    gives the speed it was driven at: ``v = L / ((n - 1) dt)``.  A record of
    another length than the tables' (within 10 %) is resampled onto their
    window and scaled by ``(v_tables / v)^2`` -- the quasi-static law ``a = v^2
    w0''`` of a car riding a profile well below its own frequency -- with a
    :class:`SpeedWarning` above 1 %.  Of a longer approach record the last
    ``n_approach`` samples are used.
    """
    if isinstance(passes, PassRecord):
        passes = [passes]
    if passes is None or isinstance(passes, (str, bytes, np.ndarray)) or not hasattr(passes, "__iter__"):
        raise TypeError(f"passes must be a list of PassRecord or (approach, bridge) pairs, got "
                        f"{type(passes).__name__}")
    out = []
    for j, p in enumerate(passes):
        if not isinstance(p, PassRecord):
            try:
                a, b = p
            except (TypeError, ValueError):
                raise TypeError(f"passes[{j}] must be a PassRecord or an (approach, bridge) pair of records, got "
                                f"{type(p).__name__}") from None
            p = PassRecord(a, b)
        a = as_record(f"passes[{j}].approach", p.approach)
        b = as_record(f"passes[{j}].bridge", p.bridge)
        if a.size < tables.n_approach:
            raise ValueError(f"passes[{j}].approach has {a.size} samples; the setup records {tables.n_approach} "
                             f"(approach_record / (v dt))")
        a = a[a.size - tables.n_approach:]
        nb = tables.n_bridge
        if b.size != nb:
            ratio = (nb - 1) / (b.size - 1)                       # v_record / v_tables
            if abs(ratio - 1) > 0.1:
                raise ValueError(f"passes[{j}].bridge has {b.size} samples; the setup records {nb} "
                                 f"(L / (v dt) + 1): a speed {100 * (ratio - 1):+.0f} % off the tables' (more than 10 %)")
            if abs(ratio - 1) > 0.01:
                warnings.warn(f"passes[{j}].bridge has {b.size} samples for the tables' {nb}: driven "
                              f"{100 * (ratio - 1):+.1f} % faster than the tables' speed; resampled and scaled by "
                              f"(v_tables / v)^2 (quasi-static)", SpeedWarning, stacklevel=3)
            b = np.interp(np.linspace(0.0, 1.0, nb), np.linspace(0.0, 1.0, b.size), b) / ratio**2
        out.append(PassRecord(a, b))
    if not out:
        raise ValueError("passes must hold at least one pass")
    return out


def hartlap_factor(nu: int, p: int) -> float:
    """Hartlap et al. (2007) factor ``nu / (nu - p - 1)`` by which an estimated covariance is inflated
    so that its inverse is unbiased; `nu` degrees of freedom, `p` features.

    Raises
    ------
    ValueError
        If ``nu <= p + 1`` (too few road samples: raise ``n_road``).
    """
    if nu <= p + 1:
        raise ValueError(f"{nu} degrees of freedom cannot estimate a {p} x {p} covariance: raise n_road")
    return nu / (nu - p - 1)


def road_covariance(tables: ProfileTables) -> np.ndarray:
    """Road covariance of the profile features (K, K), pooled over the nodes, Hartlap-scaled."""
    R = tables.road - tables.road.mean(axis=1, keepdims=True)
    n_nodes, n_road, K = R.shape
    nu = n_nodes * (n_road - 1)
    S = np.einsum("jri,jrk->ik", R, R) / nu
    return S * hartlap_factor(nu, K)


def approach_model(tables: ProfileTables, sigma: float, seed: int = 0) -> tuple:
    """Node means (n_nodes, n_bands) and pooled covariance (n_bands, n_bands) of the approach
    features with white noise `sigma` added to the simulated lines (seeded)."""
    X = tables.lines
    if sigma > 0:
        rng = np.random.default_rng([seed, 17])
        s = sigma * np.sqrt(tables.window_power / 2.0)
        X = X + s * (rng.standard_normal(X.shape) + 1j * rng.standard_normal(X.shape))
    Z = band_log_power(tables.f_lines, np.abs(X) ** 2, tables.edges)    # (n_nodes, n_road, n_bands)
    mu = Z.mean(axis=1)
    R = Z - mu[:, None, :]
    nu = Z.shape[0] * (Z.shape[1] - 1)
    C = np.einsum("jri,jrk->ik", R, R) / nu * hartlap_factor(nu, Z.shape[2])
    return mu, C


def log_ndtr_diff(a, b):
    """``log(Phi(b) - Phi(a))`` for ``a < b`` (broadcast arrays), Phi the standard normal CDF,
    stable in both tails (the upper tail through ``Phi(-a) - Phi(-b)``)."""
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    flip = a > 0                                      # upper tail: Phi(b) - Phi(a) = Phi(-a) - Phi(-b)
    hi = np.where(flip, -a, b)
    lo = np.where(flip, -b, a)
    lhi, llo = special.log_ndtr(hi), special.log_ndtr(lo)
    return lhi + np.log1p(-np.exp(np.minimum(llo - lhi, -1e-300)))


def noise_std_of(p: PassRecord) -> float:
    """Sensor-noise estimate (m/s^2) of one pass: :func:`~bvi_lib.studies.drive_by.features.noise_std` of both parts."""
    check_instance("p", p, PassRecord)
    return noise_std(np.concatenate([np.asarray(p.approach, float), np.asarray(p.bridge, float)]))
