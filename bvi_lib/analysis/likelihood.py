"""The spectral features of a drive-by pass and the Gaussian synthetic likelihood over the
prestress level (:mod:`bvi_lib.analysis.identify`, steps 1, 3 and 4 of its docstring).

- :func:`features` (one record) and :func:`features_many` (many, vectorised): the log band
  powers of the Hann-windowed amplitude spectrum, shape (n_bands,) / (n, n_bands);
- :class:`SyntheticLikelihood`: ``y | level ~ N(mu(level), Sigma)`` fitted to simulated features;
- :class:`Posterior` and :func:`posterior`: the posterior on a level grid under a uniform prior.

Units: % of the practical prestress for levels, m/s^2 for records, Hz for frequencies.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..infra.checks import check_array, check_band, check_choice, check_instance, check_int, check_number
from ..model.vehicles import QuarterCar
from .contact import contact_transfer

#: Degree of the polynomial mu(level).
MU_DEGREE = 4


def features(record, dt: float, band=(0.0, 8.5), n_bands: int | None = None, response: str = "body",
             vehicle: QuarterCar | None = None) -> np.ndarray:
    """Log band powers of one pass record (module docstring, step 1).

    Parameters
    ----------
    record : array_like, shape (n,)
        Body acceleration (m/s^2) sampled every `dt` while the vehicle is on the bridge.
    dt : float
    band : (f_lo, f_hi)
        Frequency range (Hz) split into `n_bands` equal bands.
    n_bands : int, optional
        Default: one band per spectral line in `band` (line spacing
        ``1 / (n dt)``, the record's resolution).
    response : {"body", "contact"}
        Spectrum of the record itself, or of the contact-point acceleration
        (the record's spectrum times :func:`bvi_lib.analysis.contact.contact_transfer`).
    vehicle : QuarterCar
        Needed for ``response="contact"``.

    Returns
    -------
    ndarray, shape (n_bands,)
        ``log`` of the mean squared amplitude ((m/s^2)^2) in each band.
    """
    return features_many(check_record("record", record)[None, :], dt, band, n_bands, response, vehicle)[0]


def features_many(records, dt: float, band=(0.0, 8.5), n_bands: int | None = None, response: str = "body",
                  vehicle: QuarterCar | None = None) -> np.ndarray:
    """:func:`features` of many records of one length at once: (n, n_samples) -> (n, n_bands).

    The band means are sums over the contiguous runs of spectral lines of :func:`band_lines`,
    in the order of the record-by-record sums.
    """
    a = check_array("records", records, ndim=None)
    if a.ndim != 2 or a.shape[1] < 16:
        raise ValueError(f"records must have shape (n, n_samples >= 16), got {a.shape}")
    dt = check_number("dt [s]", dt)
    w = np.hanning(a.shape[1])
    spec = np.abs(np.fft.rfft((a - a.mean(axis=1, keepdims=True)) * w, axis=1)) * 2.0 / w.sum()
    check_choice("response", response, ("body", "contact"))
    f = np.fft.rfftfreq(a.shape[1], dt)
    if response == "contact":
        if vehicle is None:
            raise ValueError("response='contact' needs the vehicle (a QuarterCar)")
        check_instance("vehicle", vehicle, QuarterCar, "(the contact-point relation is written for a quarter car)")
        spec = spec * np.abs(contact_transfer(f, vehicle))
    lines, starts, count = band_lines(a.shape[1], dt, band, n_bands)
    power = np.add.reduceat(spec[:, lines] ** 2, starts, axis=1) / count            # band means
    return np.log(power + 1e-300)


def band_lines(n: int, dt: float, band=(0.0, 8.5), n_bands: int | None = None) -> tuple:
    """The bands of :func:`features` for records of `n` samples at `dt`: ``lines`` (the indices
    into ``rfftfreq(n, dt)`` inside `band`, increasing), ``starts`` (n_bands,: where each band's
    run of lines begins in ``lines``) and ``count`` (n_bands,: lines per band, all >= 1)."""
    f_lo, f_hi = check_band("band", band, 0.5 / dt)
    f = np.fft.rfftfreq(n, dt)
    if n_bands is None:
        lines = f[(f >= f_lo) & (f < f_hi)]
        if lines.size == 0:
            raise ValueError(f"band {band} holds no spectral line of a {n * dt:.3g} s record")
        edges = np.append(lines - 0.5 * (f[1] - f[0]), lines[-1] + 0.5 * (f[1] - f[0]))
        n_bands = lines.size
    else:
        edges = np.linspace(f_lo, f_hi, check_int("n_bands", n_bands, 1, 4096) + 1)
    which = np.searchsorted(edges, f, side="right") - 1
    inside = (which >= 0) & (which < n_bands)
    count = np.bincount(which[inside], minlength=n_bands)
    if not np.all(count):
        b = int(np.argmin(count))
        raise ValueError(f"band {edges[b]:.3g}-{edges[b + 1]:.3g} Hz holds no spectral line: the record "
                         f"({n * dt:.3g} s) resolves {1 / (n * dt):.3g} Hz; use fewer bands")
    lines = np.flatnonzero(inside)
    return lines, np.searchsorted(which[lines], np.arange(n_bands)), count


def check_record(name: str, record) -> np.ndarray:
    """A pass record: a real, finite 1-D array of at least 16 samples (m/s^2)."""
    a = check_array(name, record, ndim=None)
    if a.ndim != 1 or a.size < 16:
        raise ValueError(f"{name} (a pass record) must be a 1-D array of at least 16 samples, got shape {a.shape}")
    return a


@dataclass(frozen=True)
class SyntheticLikelihood:
    """Feature model ``y | level ~ N(mu(level), Sigma)`` from simulations.

    Attributes
    ----------
    table_levels : ndarray, shape (n_levels,)
        Levels simulated (%).
    samples : ndarray, shape (n_levels, n_sims, n_bands)
        Simulated features.
    coef : ndarray, shape (MU_DEGREE + 1, n_bands)
        Polynomial coefficients of mu in the scaled level ``level / 100``.
    cov : ndarray, shape (n_bands, n_bands)
        Pooled, shrunk residual covariance.
    n_sims : int
    settings : dict
        Everything the simulations used (vehicle, speed, dt, band, response,
        noise, seeds root) -- recorded for the report.
    """

    table_levels: np.ndarray
    samples: np.ndarray
    coef: np.ndarray
    cov: np.ndarray
    n_sims: int
    settings: dict = field(default_factory=dict)

    @classmethod
    def fit(cls, table_levels, samples, settings=None) -> "SyntheticLikelihood":
        levels = check_array("table_levels", table_levels)                   # finite: lstsq fails on NaN
        Y = check_array("samples", samples, ndim=None, finite=False)
        if Y.ndim != 3:
            raise ValueError(f"samples must have shape (n_levels, n_sims, n_bands), got {Y.shape}")
        n_lv, n_sims, n_b = Y.shape
        if levels.size != n_lv:
            raise ValueError(f"table_levels holds {levels.size} levels, samples {n_lv} (its first axis)")
        deg = min(MU_DEGREE, n_lv - 1)
        V = np.vander(levels / 100.0, deg + 1, increasing=True)               # (n_lv, deg+1)
        coef, *_ = np.linalg.lstsq(V, Y.mean(axis=1), rcond=None)
        if not np.all(np.isfinite(Y)):
            raise ValueError("the simulated features contain NaN or inf")
        resid = (Y - Y.mean(axis=1, keepdims=True)).reshape(-1, n_b)
        dof = resid.shape[0] - n_lv
        if dof <= n_b + 1:
            raise ValueError(f"n_sims = {n_sims} per level x {n_lv} levels leave {dof} degrees of freedom for a "
                             f"{n_b} x {n_b} covariance: raise n_sims (or use fewer bands, n_bands=)")
        S = resid.T @ resid / dof
        lam = n_b / (n_b + resid.shape[0])
        cov = (1 - lam) * S + lam * np.diag(np.diag(S))
        # Hartlap et al. (2007): the inverse of an estimated covariance overstates the precision
        # by dof / (dof - n_b - 1); inflate the covariance by that factor
        cov = cov * dof / (dof - n_b - 1)
        return cls(levels, Y, coef, cov, n_sims, dict(settings or {}))

    def mu(self, levels) -> np.ndarray:
        """Mean features at `levels`, shape (n, n_bands)."""
        V = np.vander(check_array("levels", levels) / 100.0, self.coef.shape[0], increasing=True)
        return V @ self.coef

    def log_likelihood(self, Y, levels) -> np.ndarray:
        """Log-likelihood (up to a constant) of the passes' features `Y` (N, n_bands) at `levels`."""
        Y = np.atleast_2d(check_array("Y (features)", Y, ndim=None, finite=False))
        if Y.ndim != 2 or Y.shape[1] != self.cov.shape[0]:
            raise ValueError(f"features must have shape (n_passes, {self.cov.shape[0]}) for this likelihood, "
                             f"got {Y.shape}")
        if not np.all(np.isfinite(Y)):
            raise ValueError("features contain NaN or inf")
        n = Y.shape[0]
        n_eff = 1.0 / (1.0 / n + 1.0 / self.n_sims)
        d = Y.mean(axis=0)[None, :] - self.mu(levels)
        sol = np.linalg.solve(self.cov, d.T).T
        return -0.5 * n_eff * np.einsum("ij,ij->i", d, sol)

    def to_arrays(self) -> dict:
        return {"table_levels": self.table_levels, "samples": self.samples}


@dataclass(frozen=True)
class Posterior:
    """Posterior of the prestress level on a grid (uniform prior).

    Attributes
    ----------
    levels : ndarray, shape (n,)
        Grid (% of practical prestress).
    density : ndarray, shape (n,)
        Normalised density (1/%): ``trapezoid(density, levels) == 1``.
    n_passes : int
    likelihood : SyntheticLikelihood
    """

    levels: np.ndarray
    density: np.ndarray
    n_passes: int
    likelihood: SyntheticLikelihood = field(repr=False, default=None)

    def __post_init__(self):
        levels = check_array("levels", self.levels, ndim=None)
        if levels.ndim != 1 or levels.size < 2 or not np.all(np.diff(levels) > 0):
            raise ValueError(f"levels must be an increasing 1-D grid of at least 2 finite values, got shape "
                             f"{levels.shape}")
        d = check_array("density", self.density, ndim=None)
        if d.shape != levels.shape:
            raise ValueError(f"density must have the shape of levels {levels.shape}, got {d.shape}")
        if np.any(d < 0) or not np.any(d > 0):
            raise ValueError("density must be >= 0 everywhere and > 0 somewhere")
        check_int("n_passes", self.n_passes, 0)
        object.__setattr__(self, "levels", levels)
        object.__setattr__(self, "density", d)

    @property
    def mean(self) -> float:
        """Posterior mean (%)."""
        return float(np.trapezoid(self.levels * self.density, self.levels))

    @property
    def map(self) -> float:
        """Grid level of the highest density (%)."""
        return float(self.levels[int(np.argmax(self.density))])

    def cdf(self, level) -> np.ndarray:
        """Posterior probability of a level below `level`."""
        level = check_array("level [%]", level, ndim=None)
        c = _cumulative(self.levels, self.density)
        return np.interp(level, self.levels, c)

    def width(self, prob: float = 0.95) -> float:
        """Width (%) of :meth:`interval`."""
        lo, hi = self.interval(prob)
        return hi - lo

    def interval(self, prob: float = 0.95) -> tuple:
        """Central credible interval ``(low, high)`` (%) holding `prob` of the posterior."""
        prob = check_number("prob", prob)
        if not prob < 1.0:
            raise ValueError(f"prob must satisfy 0 < prob < 1, got {prob!r}")
        c = _cumulative(self.levels, self.density)
        lo, hi = (1 - prob) / 2, (1 + prob) / 2
        return float(_invert(c, self.levels, lo)), float(_invert(c, self.levels, hi))


def _cumulative(x, p):
    c = np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] + p[:-1]) * np.diff(x))])
    return c / c[-1]


def _invert(c, x, q):
    i = int(np.clip(np.searchsorted(c, q), 1, len(c) - 1))
    c0, c1 = c[i - 1], c[i]
    return x[i - 1] + (x[i] - x[i - 1]) * ((q - c0) / (c1 - c0) if c1 > c0 else 0.0)


def posterior(Y, likelihood: SyntheticLikelihood, levels) -> Posterior:
    """Posterior from the features `Y` (N, n_bands) of N passes (uniform prior on `levels`)."""
    check_instance("likelihood", likelihood, SyntheticLikelihood, "(from synthetic_likelihood)")
    levels = check_levels(levels)
    ll = likelihood.log_likelihood(Y, levels)
    if not np.all(np.isfinite(ll)):
        raise ValueError("the log-likelihood is not finite on the level grid (check the table and the features)")
    p = np.exp(ll - ll.max())
    p /= np.trapezoid(p, levels)
    return Posterior(levels, p, int(np.atleast_2d(Y).shape[0]), likelihood)


def check_levels(levels) -> np.ndarray:
    levels = check_array("levels", levels, ndim=None, finite=False)
    if levels.ndim != 1 or levels.size < 3 or not np.all(np.diff(levels) > 0) or not np.all(np.isfinite(levels)):
        raise ValueError("levels must be an increasing 1-D grid of at least 3 finite prestress levels (%)")
    if levels[0] < 0:
        raise ValueError(f"levels must be >= 0 % of practical prestress, got {levels[0]:g}")
    return levels
