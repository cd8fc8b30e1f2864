"""Drive-by identification of the prestress level: a posterior over the level
from N passes of a known vehicle, with the road's randomness in the likelihood.

This is the spectral estimator of notebook 04.  It reads the prestress level
from the camber the car rides and needs the car, the road class and the noise
known exactly; :mod:`bvi_lib.studies.drive_by.posterior` (notebook 05) estimates what
the passes can tell -- the camber level and settlement -- with the car unknown,
sign-keeping features and a fit check.  Its entry points are also reachable
here: ``identify.VehiclePrior``, ``identify.profile_posterior``,
``identify.settlement_posterior``.

The question (beyond the thesis): given N passes of a known quarter car at a
known speed over a bridge whose prestress level is unknown, what is the level,
and how sure are we?  Each pass crossed its own unknown road realization, so
the data are random even for a known level.

Method: a Gaussian *synthetic likelihood* of spectral features
----------------------------------------------------------------
1. Features :func:`features`: the Hann-windowed amplitude spectrum of a pass
   record (body acceleration, or the contact-point acceleration of
   :mod:`bvi_lib.analysis.contact`), averaged as power over ``n_bands`` equal bands of
   ``band`` (Hz), ``y = log(power)``, shape (n_bands,).  The bridge
   frequencies and the shifted peaks ``f_b +- v/(2L)`` (Yang, Lin and Yau
   2004) move these band powers when the prestress changes the stiffness.
2. Simulation :func:`synthetic_likelihood`: at ``table_levels`` (default every
   10 % of 0-140 %) ``n_sims`` passes each on fresh roads drawn from
   ``road_of`` (seeded: one ``SeedSequence`` per simulation, recorded) with
   the sensor noise added; the same solver and record window as the data.
3. Model: ``y | level ~ N(mu(level), Sigma)``.  ``mu`` is a least-squares
   polynomial (degree 4) in the level through the per-level means (smooth in
   the level, less noisy than the means); ``Sigma`` is the covariance of the
   residuals pooled over all levels (the road scatter barely depends on the
   level), shrunk towards its diagonal by ``n_bands / (n_bands + n_residuals)``.
4. Posterior on the grid ``levels`` with a uniform prior.  For N passes with
   mean feature ``ybar`` the log-likelihood is
   ``-1/2 N_eff (ybar - mu)^T Sigma^-1 (ybar - mu)``, where
   ``1/N_eff = 1/N + 1/n_sims`` counts the simulation error of ``mu`` as
   well as the data's, so that the intervals are not overconfident when N
   approaches ``n_sims``.

Assumptions, stated: the vehicle, speed, record window, noise level and the
road *statistics* are known; the features are close to Gaussian (tested by
calibration, :mod:`bvi_lib.studies.drive_by`); the hypothesis (``bridge_of``, the map
level -> Bridge) is right -- under the wrong map the posterior can be
confidently wrong, and the notebook shows it.

Units: % of the practical prestress for levels, m/s^2 for records, Hz.
"""
from __future__ import annotations

import hashlib
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..infra.cache import cached
from ..model.bridge import Bridge
from ..infra.checks import (check_array, check_band, check_bool, check_callable, check_choice, check_instance,
                            check_entropy, check_int, check_number, check_path, check_real)
from .contact import contact_transfer
from ..model.modal import modal_analysis
from ..solve.precompute import Precomputation
from ..model.road import RoadProfile
from ..solve.simulate import simulate
from ..infra.sweep import sweep
from ..model.vehicles import QuarterCar

#: Degree of the polynomial mu(level).
MU_DEGREE = 4

#: Default likelihood table: every 10 % of the prior range.
TABLE_STEP = 10.0

_MEMO: dict = {}           # in-process likelihood tables (key -> SyntheticLikelihood), the last MEMO_SIZE
MEMO_SIZE = 64


def clear_memory() -> None:
    """Forget the likelihood tables kept in memory (the disk cache stays)."""
    _MEMO.clear()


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
    a = _record("record", record)
    dt = check_number("dt [s]", dt)
    f_lo, f_hi = check_band("band", band, 0.5 / dt)
    w = np.hanning(a.size)
    spec = np.abs(np.fft.rfft((a - a.mean()) * w)) * 2.0 / w.sum()
    f = np.fft.rfftfreq(a.size, dt)
    check_choice("response", response, ("body", "contact"))
    if response == "contact":
        if vehicle is None:
            raise ValueError("response='contact' needs the vehicle (a QuarterCar)")
        check_instance("vehicle", vehicle, QuarterCar, "(the contact-point relation is written for a quarter car)")
        spec = spec * np.abs(contact_transfer(f, vehicle))
    elif response != "body":
        raise ValueError(f"response must be 'body' or 'contact', got {response!r}")
    if n_bands is None:
        lines = f[(f >= f_lo) & (f < f_hi)]
        if lines.size == 0:
            raise ValueError(f"band {band} holds no spectral line of a {a.size * dt:.3g} s record")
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
                         f"({a.size * dt:.3g} s) resolves {1 / (a.size * dt):.3g} Hz; use fewer bands")
    power = np.bincount(which[inside], weights=spec[inside] ** 2, minlength=n_bands) / count   # band means
    return np.log(power + 1e-300)


def _record(name: str, record) -> np.ndarray:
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
        levels = check_array("table_levels", table_levels, finite=False)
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
    levels = _check_levels(levels)
    ll = likelihood.log_likelihood(Y, levels)
    if not np.all(np.isfinite(ll)):
        raise ValueError("the log-likelihood is not finite on the level grid (check the table and the features)")
    p = np.exp(ll - ll.max())
    p /= np.trapezoid(p, levels)
    return Posterior(levels, p, int(np.atleast_2d(Y).shape[0]), likelihood)


def _check_levels(levels) -> np.ndarray:
    levels = check_array("levels", levels, ndim=None, finite=False)
    if levels.ndim != 1 or levels.size < 3 or not np.all(np.diff(levels) > 0) or not np.all(np.isfinite(levels)):
        raise ValueError("levels must be an increasing 1-D grid of at least 3 finite prestress levels (%)")
    if levels[0] < 0:
        raise ValueError(f"levels must be >= 0 % of practical prestress, got {levels[0]:g}")
    return levels


@dataclass(frozen=True)
class PassModel:
    """How one pass is simulated: the vehicle, speed, dt, hypothesis, road statistics, noise, features.

    ``bridge_of(level)`` -> Bridge is the hypothesis; ``road_of(seed)`` ->
    RoadProfile gives the road statistics (a realization per seed).
    ``n_record`` (set from the bridge length) is the number of samples of a
    pass record, ``L / (v dt) + 1``.
    """

    vehicle: QuarterCar
    speed: float
    dt: float
    bridge_of: object
    road_of: object
    noise_std: float = 0.0
    band: tuple = (0.0, 8.5)
    n_bands: int | None = None
    response: str = "body"
    n_modes: int = 6
    approach_length: float = 0.0
    initial: str = "exact"
    n_record: int = field(default=0, init=False, repr=False, compare=False)

    def __post_init__(self):
        check_instance("vehicle", self.vehicle, QuarterCar, "(drive-by identification is written for a quarter car)")
        for name in ("speed", "dt"):
            object.__setattr__(self, name, check_number(name, getattr(self, name)))
        object.__setattr__(self, "noise_std", check_number("noise_std [m/s^2]", self.noise_std, positive=False))
        object.__setattr__(self, "approach_length", check_number("approach_length [m]", self.approach_length,
                                                                 positive=False))
        check_choice("response", self.response, ("body", "contact"))
        check_choice("initial", self.initial, ("exact", "modal", "none"))
        check_int("n_modes", self.n_modes, 1, 400)
        if self.n_bands is not None:
            check_int("n_bands", self.n_bands, 1, 4096)
        object.__setattr__(self, "band", check_band("band", self.band, 0.5 / self.dt))
        check_callable("bridge_of", self.bridge_of, "level (%) -> Bridge")
        check_callable("road_of", self.road_of, "seed -> RoadProfile")
        bridge = check_instance("bridge_of(100.0)", self.bridge_of(100.0), Bridge, "(bridge_of maps a level to a Bridge)")
        # samples of a pass record, entry to exit of the axle: L / (v dt) + 1 (computed once: a Bridge costs ms)
        object.__setattr__(self, "n_record", int(round(bridge.length / (self.speed * self.dt))) + 1)

    def tables(self, level: float) -> Precomputation:
        level = check_real("level [%]", level, 0.0)
        return Precomputation(modal_analysis(check_instance(f"bridge_of({level:g})", self.bridge_of(level), Bridge),
                                             self.n_modes))

    def record(self, tables: Precomputation, seed_sequence) -> np.ndarray:
        """One simulated pass record (body acceleration on the bridge + noise), seeded."""
        check_instance("tables", tables, Precomputation, "(from PassModel.tables(level))")
        check_instance("seed_sequence", seed_sequence, np.random.SeedSequence)
        road_seed, noise_seed = seed_sequence.spawn(2)
        road = self.road_of(road_seed)
        with warnings.catch_warnings():
            # coarse-dt notes for modes above the band; every other warning (a road shorter than the bridge) passes
            warnings.filterwarnings("ignore", message=r"dt = .* is coarse for", category=UserWarning)
            res = simulate(tables.bridge, self.vehicle, self.speed, dt=self.dt, modes=tables, road=road,
                           approach_length=self.approach_length, initial=self.initial)
        a = res.vehicle_acceleration[res.bridge_record()]
        if a.size < self.n_record - 1:
            raise ValueError(f"a simulated pass has {a.size} samples, expected {self.n_record}")
        a = np.pad(a, (0, max(0, self.n_record - a.size)), mode="edge")[:self.n_record]   # +-1 from rounding
        if self.noise_std > 0:
            a = a + np.random.default_rng(noise_seed).normal(0.0, self.noise_std, a.size)
        return a

    def features(self, record) -> np.ndarray:
        return features(record, self.dt, self.band, self.n_bands, self.response, self.vehicle)

    def passes(self, level: float, n: int, seed) -> list:
        """`n` synthetic pass records (each (n_record,)) at `level`, roads and noise from the
        children of ``SeedSequence(seed)``."""
        n = check_int("n", n, 1, 100000)
        seed = check_entropy("seed", seed)
        root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        tables = self.tables(level)
        return [self.record(tables, s) for s in root.spawn(n)]

    def key(self, levels) -> dict:
        """What a likelihood table depends on (exact, for the cache)."""
        road = self.road_of(np.random.SeedSequence(0))
        check_instance("road_of(seed)", road, RoadProfile, "(a RoadProfile of the road statistics)")
        stats = {k: getattr(road, k) for k in ("road_class", "length", "spacing", "taper", "amplitude", "n0",
                                               "waviness")}
        stats["realizations"] = [road.fingerprint, self.road_of(np.random.SeedSequence(1)).fingerprint]
        return {"vehicle": repr(self.vehicle), "speed": self.speed, "dt": self.dt, "noise": self.noise_std,
                "band": list(self.band), "n_bands": self.n_bands, "response": self.response,
                "n_modes": self.n_modes, "approach": self.approach_length, "initial": self.initial, "road": stats,
                "bridges": [repr(self.bridge_of(float(lv))) for lv in levels]}


def synthetic_likelihood(model: PassModel, table_levels=None, n_sims: int = 100, seed: int = 0,
                         cache_dir=None, progress=None) -> SyntheticLikelihood:
    """Simulate the feature table of `model` (module docstring, steps 2-3); cached.

    Parameters
    ----------
    model : PassModel
    table_levels : array_like, optional
        Levels to simulate (default 0, 10, ..., 140 %).
    n_sims : int
        Passes per level (fresh roads; default 100).
    seed : int
        Root of the simulations' ``SeedSequence`` (recorded in ``settings``).
    cache_dir : path-like, optional
        Folder for the disk cache (:func:`bvi_lib.infra.cache.cached`) and the
        resumable sweep store; the table is also kept in memory for the process.
    """
    check_instance("model", model, PassModel)
    table_levels = np.arange(0.0, 140.0 + 1e-9, TABLE_STEP) if table_levels is None else \
        check_array("table_levels", table_levels, finite=False)
    if table_levels.ndim != 1 or np.unique(table_levels).size < MU_DEGREE + 1 or not np.all(np.isfinite(table_levels)) \
            or table_levels.min() < 0:
        raise ValueError(f"table_levels must hold at least {MU_DEGREE + 1} distinct finite levels >= 0 % "
                         f"(mu is a degree-{MU_DEGREE} polynomial), got {table_levels}")
    n_sims = check_int("n_sims", n_sims, 8, 100000)
    seed = check_int("seed", seed, 0)
    if cache_dir is not None:
        cache_dir = check_path("cache_dir", cache_dir)
    if progress is not None:
        check_bool("progress", progress)
    key = dict(model.key(table_levels), table_levels=list(table_levels), n_sims=n_sims, seed=int(seed))
    memo_key = hashlib.sha256(repr(sorted(key.items())).encode()).hexdigest()
    if memo_key in _MEMO:
        return _MEMO[memo_key]

    def compute():
        tables = {i: model.tables(lv) for i, lv in enumerate(table_levels)}
        rows = sweep(lambda li, k, seed_sequence: model.features(model.record(tables[li], seed_sequence)),
                     {"li": range(len(table_levels)), "k": range(n_sims)}, seed=seed, desc="likelihood table",
                     progress=progress, store=None if cache_dir is None else Path(cache_dir) / "sweeps", key=key)
        Y = np.array([r["result"] for r in rows]).reshape(len(table_levels), n_sims, -1)
        return {"table_levels": table_levels, "samples": Y}

    data = cached(Path(cache_dir) / f"likelihood_{memo_key[:16]}.npz", key, compute) if cache_dir else compute()
    settings = dict(key, seed_root=int(seed))
    lik = SyntheticLikelihood.fit(data["table_levels"], data["samples"], settings)
    if len(_MEMO) >= MEMO_SIZE:
        _MEMO.pop(next(iter(_MEMO)))
    _MEMO[memo_key] = lik
    return lik


def prestress_posterior(passes, vehicle, speed: float, dt: float, bridge_of, road_of, levels,
                        noise_std: float = 0.0, *, response: str = "body", band=(0.0, 8.5),
                        n_bands: int | None = None, initial: str = "exact",
                        n_sims: int = 100, table_levels=None, n_modes: int = 6, approach_length: float = 0.0,
                        seed: int = 0, cache_dir=None, progress=None) -> Posterior:
    """Posterior of the prestress level from drive-by passes (module docstring).

    Parameters
    ----------
    passes : list of array_like, each shape (n,)
        Measured body accelerations (m/s^2), sampled every `dt` from the front
        axle reaching the left support until the axle leaves the bridge.
    vehicle : QuarterCar
        The known vehicle.
    speed, dt : float
        m/s and s, as in the measurement.
    bridge_of : callable level (%) -> Bridge
        The hypothesis, e.g. ``lambda pct: thesis.chapter4_bridge(pct, effective=True)``.
    road_of : callable seed -> RoadProfile
        The road statistics; each pass had its own unknown realization.
    levels : array_like, shape (n,)
        Prior support (% of practical prestress), uniform prior.
    noise_std : float
        Known sensor noise (m/s^2, white, added to the simulations too).
    response, band, n_bands : see :func:`features`.
    initial : {"exact", "none"}
        Whether the simulated vehicle rides the bridge's camber and self-weight
        deflection (the thesis's ``w_0``; default) or not.  ``"none"`` keeps
        only the dynamic (frequency) information: see the notebook for what
        each carries.
    n_sims, table_levels, n_modes, approach_length, seed, cache_dir
        The likelihood table (:func:`synthetic_likelihood`).

    Returns
    -------
    Posterior
        ``.levels``, ``.density``, ``.mean``, ``.map``, ``.interval(0.95)``.
    """
    check_instance("vehicle", vehicle, QuarterCar, "(drive-by identification is written for a quarter car)")
    check_callable("bridge_of", bridge_of, "level (%) -> Bridge")
    check_callable("road_of", road_of, "seed -> RoadProfile")
    levels = _check_levels(levels)
    if isinstance(passes, np.ndarray) and passes.ndim == 1:
        passes = [passes]
    if isinstance(passes, (str, bytes, dict)) or not hasattr(passes, "__iter__"):
        raise TypeError(f"passes must be a list of pass records (1-D arrays, m/s^2), got {type(passes).__name__}")
    passes = [_record(f"passes[{j}]", rec) for j, rec in enumerate(passes)]
    if not passes:
        raise ValueError("passes must hold at least one record")
    check_int("n_sims", n_sims, 8, 100000)
    check_int("seed", seed, 0)
    noise_std = check_number("noise_std [m/s^2]", noise_std, positive=False)
    model = PassModel(vehicle, check_number("speed [m/s]", speed), check_number("dt [s]", dt), bridge_of, road_of,
                      noise_std, tuple(band), n_bands, response, n_modes, approach_length, initial)
    for j, rec in enumerate(passes):
        n = np.asarray(rec).size
        if n != model.n_record:
            raise ValueError(f"passes[{j}] has {n} samples; a record from entry to exit at {model.speed:g} m/s "
                             f"and dt = {model.dt:g} s has {model.n_record} (L / (v dt) + 1)")
    lik = synthetic_likelihood(model, table_levels, n_sims, seed, cache_dir, progress)
    if levels[0] < lik.table_levels[0] - 1e-9 or levels[-1] > lik.table_levels[-1] + 1e-9:
        warnings.warn(f"levels {levels[0]:g}-{levels[-1]:g} % extend beyond the simulated table "
                      f"{lik.table_levels[0]:g}-{lik.table_levels[-1]:g} %: mu is extrapolated there",
                      UserWarning, stacklevel=2)
    Y = np.array([model.features(rec) for rec in passes])
    return posterior(Y, lik, levels)


#: The trustworthy drive-by estimate (camber level, settlement, unknown vehicle, fit check) lives in
#: :mod:`bvi_lib.studies.drive_by`; these names are reachable from here too, for the users of this module.
_DRIVE_BY = {"VehiclePrior": "tables", "PassSetup": "passes", "PassRecord": "passes", "BridgePriors": "posterior",
             "SettlementPrior": "posterior", "drive_by_posterior": "posterior", "profile_posterior": "posterior",
             "settlement_posterior": "posterior", "FitWarning": "posterior"}


def __getattr__(name):
    if name in _DRIVE_BY:
        import importlib
        return getattr(importlib.import_module(f"bvi_lib.studies.drive_by.{_DRIVE_BY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
