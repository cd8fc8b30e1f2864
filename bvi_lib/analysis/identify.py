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
   ``road_of`` (seeded: one ``SeedSequence`` per simulation, point
   ``level_index * n_sims + k`` of the root ``SeedSequence(seed)``, recorded)
   with the sensor noise added; the same solver and record window as the data.
   The passes of a level share one modal basis, one set of axle tables and
   one batched road evaluation (:class:`~bvi_lib.analysis.pass_batch.PassBatch`),
   in this process: 1500 passes take seconds, less than a Dask cluster takes to start.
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

Where the parts live: :mod:`bvi_lib.analysis.likelihood` (features, the likelihood, the
posterior), :mod:`bvi_lib.analysis.pass_model` (:class:`PassModel`) and
:mod:`bvi_lib.analysis.pass_batch` (many passes per bridge at once); their public names are
re-exported here.  The settings of the likelihood table are one type, :class:`Likelihood`.

Units: % of the practical prestress for levels, m/s^2 for records, Hz.
"""
from __future__ import annotations

import dataclasses
import hashlib
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm.std import tqdm

from ..infra import cluster
from ..infra.cache import cached
from ..infra.checks import (check_array, check_bool, check_callable, check_instance, check_int, check_number,
                            check_path)
from ..infra.sweep import point_seed
from ..model.vehicles import QuarterCar
from .likelihood import (MU_DEGREE, Posterior, SyntheticLikelihood, band_lines, check_levels, check_record,
                         features, features_many, posterior)
from .pass_batch import PassBatch
from .pass_model import PassModel

__all__ = ["MU_DEGREE", "TABLE_STEP", "Likelihood", "PassBatch", "PassModel", "Posterior", "SyntheticLikelihood",
           "band_lines", "check_levels", "check_record", "clear_memory", "settings_of", "features", "features_many", "posterior",
           "prestress_posterior", "synthetic_likelihood"]

#: Default likelihood table: every 10 % of the prior range.
TABLE_STEP = 10.0

_MEMO: dict = {}           # in-process likelihood tables (key -> SyntheticLikelihood), the last MEMO_SIZE
MEMO_SIZE = 64


def clear_memory() -> None:
    """Forget the likelihood tables kept in memory (the disk cache stays)."""
    _MEMO.clear()


@dataclass(frozen=True)
class Likelihood:
    """Settings of the simulated likelihood table (:func:`synthetic_likelihood`).

    Attributes
    ----------
    n_sims : int
        Passes per table level, each on a fresh road (default 100; >= 8).
    table_levels : array_like, optional
        Levels simulated (%, at least MU_DEGREE + 1 distinct; default 0, 10, ..., 140).
    seed : int
        Root of the simulations' ``SeedSequence`` (recorded in the table's ``settings``).
    """

    n_sims: int = 100
    table_levels: object = None
    seed: int = 0

    def __post_init__(self):
        object.__setattr__(self, "n_sims", check_int("n_sims", self.n_sims, 8, 100000))
        object.__setattr__(self, "seed", check_int("seed", self.seed, 0))
        if self.table_levels is not None:
            object.__setattr__(self, "table_levels", tuple(float(v) for v in
                                                           check_array("table_levels", self.table_levels,
                                                                       finite=False).ravel()))

    def levels(self) -> np.ndarray:
        """The table levels (%), checked (module docstring, step 2)."""
        lv = np.arange(0.0, 140.0 + 1e-9, TABLE_STEP) if self.table_levels is None else \
            np.asarray(self.table_levels, dtype=float)
        if np.unique(lv).size < MU_DEGREE + 1 or not np.all(np.isfinite(lv)) or lv.min() < 0:
            raise ValueError(f"table_levels must hold at least {MU_DEGREE + 1} distinct finite levels >= 0 % "
                             f"(mu is a degree-{MU_DEGREE} polynomial), got {lv}")
        return lv


def simulate_table(model: PassModel, table_levels, n_sims: int, seed: int, progress=None) -> np.ndarray:
    """The simulated features (n_levels, n_sims, n_bands) of :func:`synthetic_likelihood`: simulation
    ``k`` at level ``i`` is seeded by point ``i * n_sims + k`` of ``SeedSequence(seed)``."""
    root = np.random.SeedSequence(int(seed))
    show = (not cluster.quiet()) if progress is None else progress
    out = []
    with tqdm(total=len(table_levels) * n_sims, desc="likelihood table", leave=False,
              file=cluster.notice_stream(), disable=not show) as bar:
        for i, level in enumerate(table_levels):
            seeds = [point_seed(root, i * n_sims + k) for k in range(n_sims)]
            out.append(model.features_many(model.records(model.tables(float(level)), seeds)))
            bar.update(n_sims)
    return np.array(out)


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
        Folder for the disk cache (:func:`bvi_lib.infra.cache.cached`); the table is also kept in
        memory for the process.
    progress : bool, optional
        A progress bar of the simulations (default: unless ``BVI_QUIET`` is 1).
    """
    check_instance("model", model, PassModel)
    settings = Likelihood(n_sims, table_levels, seed)
    table_levels, n_sims, seed = settings.levels(), settings.n_sims, settings.seed
    if cache_dir is not None:
        cache_dir = check_path("cache_dir", cache_dir)
    if progress is not None:
        check_bool("progress", progress)
    # the key leaves out how a pass is simulated: PassBatch and simulate agree to ~1e-8 (pass_batch), so the
    # tables cached before it stay valid
    key = dict(model.key(table_levels), table_levels=list(table_levels), n_sims=n_sims, seed=int(seed))
    memo_key = hashlib.sha256(repr(sorted(key.items())).encode()).hexdigest()
    if memo_key in _MEMO:
        return _MEMO[memo_key]

    def compute():
        return {"table_levels": table_levels, "samples": simulate_table(model, table_levels, n_sims, seed, progress)}

    data = cached(Path(cache_dir) / f"likelihood_{memo_key[:16]}.npz", key, compute) if cache_dir else compute()
    lik = SyntheticLikelihood.fit(data["table_levels"], data["samples"], dict(key, seed_root=int(seed)))
    if len(_MEMO) >= MEMO_SIZE:
        _MEMO.pop(next(iter(_MEMO)))
    _MEMO[memo_key] = lik
    return lik


#: The legacy keywords of :func:`prestress_posterior`, by the settings type each belongs to.
MODEL_KEYWORDS = ("vehicle", "speed", "dt", "bridge_of", "road_of", "noise_std", "band", "n_bands", "response",
                  "n_modes", "approach_length", "initial")
LIKELIHOOD_KEYWORDS = ("n_sims", "table_levels", "seed")
#: The positional order of the legacy call ``prestress_posterior(passes, vehicle, speed, dt, bridge_of,
#: road_of, levels, noise_std)``.
LEGACY_POSITIONAL = ("vehicle", "speed", "dt", "bridge_of", "road_of", "levels", "noise_std")


def posterior_settings(args: tuple, model, levels, likelihood, legacy: dict) -> tuple:
    """``(model, levels, likelihood)`` of :func:`prestress_posterior` from its typed arguments or the
    legacy positional and keyword form (each legacy keyword is a field of PassModel or Likelihood)."""
    if args and not isinstance(args[0], PassModel):
        if len(args) > len(LEGACY_POSITIONAL):
            raise TypeError(f"prestress_posterior takes at most {len(LEGACY_POSITIONAL)} positional settings "
                            f"after passes ({', '.join(LEGACY_POSITIONAL)}), got {len(args)}")
        for name, value in zip(LEGACY_POSITIONAL, args):
            if name in legacy:
                raise TypeError(f"prestress_posterior got {name} both by position and by keyword")
            legacy[name] = value
        args = ()
    if len(args) > 2:
        raise TypeError("prestress_posterior(passes, model, levels) takes 3 positional arguments, "
                        f"got {1 + len(args)}")
    model = args[0] if args else model
    if len(args) > 1:
        levels = args[1]
    levels = legacy.pop("levels", None) if levels is None else levels
    if "levels" in legacy:
        raise TypeError("prestress_posterior got levels twice")
    valid = MODEL_KEYWORDS + LIKELIHOOD_KEYWORDS
    unknown = sorted(set(legacy) - set(valid))
    if unknown:
        raise TypeError(f"prestress_posterior got unknown keyword(s) {', '.join(unknown)}; valid: model, levels, "
                        f"likelihood, cache_dir, progress and the fields {', '.join(valid)}")
    model = _typed("model", model, PassModel, MODEL_KEYWORDS, legacy)
    likelihood = _typed("likelihood", likelihood, Likelihood, LIKELIHOOD_KEYWORDS, legacy)
    if levels is None:
        raise TypeError("prestress_posterior needs levels (the prior grid, %)")
    return model, levels, likelihood


def settings_of(func: str, name: str, value, cls, legacy: dict):
    """`value` (a `cls`, a frozen settings dataclass), or a `cls` made from the keywords in `legacy`
    that are its fields (taken out of `legacy`); a TypeError naming both when both are given.

    The shorthand of :func:`prestress_posterior` and
    :func:`bvi_lib.studies.drive_by.posterior.profile_posterior`: each legacy keyword is a field.
    """
    fields = [f.name for f in dataclasses.fields(cls) if f.init]
    given = [k for k in fields if k in legacy]
    if value is not None:
        if given:
            raise TypeError(f"{func}: give either {name}= (a {cls.__name__}) or its fields ({', '.join(given)}), "
                            f"not both")
        return check_instance(name, value, cls)
    return cls(**{k: legacy.pop(k) for k in given})


def _typed(name: str, value, cls, keywords: tuple, legacy: dict):
    """`value` (a `cls`), or a `cls` made from the legacy keywords of its fields; never both."""
    if value is not None or cls is Likelihood:
        return settings_of("prestress_posterior", name, value, cls, legacy)
    missing = [k for k in ("vehicle", "speed", "dt", "bridge_of", "road_of") if k not in legacy]
    if missing:
        raise TypeError(f"prestress_posterior needs model= (a PassModel) or {', '.join(missing)}")
    check_instance("vehicle", legacy["vehicle"], QuarterCar, "(drive-by identification is written for a quarter car)")
    check_callable("bridge_of", legacy["bridge_of"], "level (%) -> Bridge")
    check_callable("road_of", legacy["road_of"], "seed -> RoadProfile")
    legacy["speed"] = check_number("speed [m/s]", legacy["speed"])
    legacy["dt"] = check_number("dt [s]", legacy["dt"])
    if "band" in legacy:
        legacy["band"] = tuple(legacy["band"])
    return settings_of("prestress_posterior", name, None, cls, legacy)


def as_records(passes) -> list:
    """The measured passes as a list of checked 1-D records (m/s^2)."""
    if isinstance(passes, np.ndarray) and passes.ndim == 1:
        passes = [passes]
    if isinstance(passes, (str, bytes, dict)) or not hasattr(passes, "__iter__"):
        raise TypeError(f"passes must be a list of pass records (1-D arrays, m/s^2), got {type(passes).__name__}")
    passes = [check_record(f"passes[{j}]", rec) for j, rec in enumerate(passes)]
    if not passes:
        raise ValueError("passes must hold at least one record")
    return passes


def prestress_posterior(passes, *args, model: PassModel | None = None, levels=None,
                        likelihood: Likelihood | None = None, cache_dir=None, progress=None,
                        **legacy) -> Posterior:
    """Posterior of the prestress level from drive-by passes (module docstring).

    ``prestress_posterior(passes, model, levels, likelihood=Likelihood(...), cache_dir=...)``; the
    older form ``prestress_posterior(passes, vehicle, speed, dt, bridge_of, road_of, levels,
    noise_std, response=..., n_sims=..., ...)`` is a shorthand: each of its keywords is a field of
    :class:`PassModel` (vehicle, speed, dt, bridge_of, road_of, noise_std, band, n_bands, response,
    n_modes, approach_length, initial) or of :class:`Likelihood` (n_sims, table_levels, seed).
    Giving a type and one of its fields is a TypeError, as is an unknown keyword.

    Parameters
    ----------
    passes : list of array_like, each shape (n,)
        Measured body accelerations (m/s^2), sampled every ``model.dt`` from the front
        axle reaching the left support until the axle leaves the bridge.
    model : PassModel
        The known vehicle, speed, dt, sensor noise and features, and the hypothesis
        ``bridge_of`` (level % -> Bridge, e.g. ``lambda pct: thesis.chapter4_bridge(pct,
        effective=True)``) with the road statistics ``road_of`` (each pass had its own unknown
        realization).  ``initial="none"`` keeps only the dynamic (frequency) information (the
        vehicle does not ride the camber and self-weight deflection ``w_0``): see notebook 04.
    levels : array_like, shape (n,)
        Prior support (% of practical prestress), uniform prior.
    likelihood : Likelihood, optional
        The simulated table (default ``Likelihood()``: 15 levels x 100 passes, seed 0).
    cache_dir, progress
        Disk cache and progress bar of :func:`synthetic_likelihood`.

    Returns
    -------
    Posterior
        ``.levels``, ``.density``, ``.mean``, ``.map``, ``.interval(0.95)``.
    """
    model, levels, likelihood = posterior_settings(args, model, levels, likelihood, dict(legacy))
    levels = check_levels(levels)
    passes = as_records(passes)
    for j, rec in enumerate(passes):
        if rec.size != model.n_record:
            raise ValueError(f"passes[{j}] has {rec.size} samples; a record from entry to exit at {model.speed:g} m/s "
                             f"and dt = {model.dt:g} s has {model.n_record} (L / (v dt) + 1)")
    lik = synthetic_likelihood(model, likelihood.table_levels, likelihood.n_sims, likelihood.seed, cache_dir, progress)
    if levels[0] < lik.table_levels[0] - 1e-9 or levels[-1] > lik.table_levels[-1] + 1e-9:
        warnings.warn(f"levels {levels[0]:g}-{levels[-1]:g} % extend beyond the simulated table "
                      f"{lik.table_levels[0]:g}-{lik.table_levels[-1]:g} %: mu is extrapolated there",
                      UserWarning, stacklevel=2)
    return posterior(model.features_many(np.array(passes)), lik, levels)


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
