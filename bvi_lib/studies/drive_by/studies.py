"""Studies of the drive-by prestress estimator (:mod:`bvi_lib.analysis.identify`):
calibration, the detectability budget and model error.

- :func:`calibrate`: synthetic truths drawn from the uniform prior, each with
  its own fresh roads (and noise); the posterior of each; the coverage of the
  credible intervals and the posterior quantile of every truth (a
  simulation-based-calibration rank: uniform on [0, 1] when calibrated).
  Data and likelihood may come from different hypotheses: that is the
  model-error study.
- :func:`budget`: median credible-interval width when one factor at a time
  (passes, speed, vehicle, road class, noise) departs from a base case.

Every truth, road and noise draw comes from ``numpy.random.SeedSequence``
children of the study's ``seed`` (one per truth, through
:func:`bvi_lib.sweep`), so the results do not depend on how many cores ran
them.  Units: % of the practical prestress, m/s, m/s^2.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ...model.bridge import Bridge
from ...infra.cache import cached
from ...infra.checks import (check_array, check_choice, check_instance, check_int, check_ints, check_path, check_real,
                             check_reals)
from ...analysis.identify import SyntheticLikelihood
from ...analysis.identify import PassModel, posterior, synthetic_likelihood
from ...model.modal import modal_analysis
from ...model.road import ISO_CLASSES, RoadProfile
from ...infra.sweep import sweep
from ..thesis.params import EI_G_CH4, P_CH4, chapter4_bridge, table_4_2_quarter_car
from ...model.vehicles import QuarterCar

if TYPE_CHECKING:                          # for the annotations (and the API pages); imported when used
    import pandas as pd

#: The two stiffness hypotheses: the thesis's effective rigidity (Eq. 4.17) with
#: the geometric stiffness, or the gross rigidity with the geometric stiffness only.
HYPOTHESES = ("effective", "geometric")

#: The prior's grid (% of practical prestress).
LEVELS = np.arange(0.0, 140.0 + 1e-9, 1.0)


def bridge_map(hypothesis: str):
    """``level -> Bridge`` of the chapter-4 bridge under a hypothesis (:data:`HYPOTHESES`)."""
    check_choice("hypothesis", hypothesis, HYPOTHESES)
    effective = hypothesis == "effective"
    return lambda pct: chapter4_bridge(pct, effective=effective)


def road_map(road_class: str = "A", length: float = 60.0):
    """``seed -> RoadProfile``: ISO 8608 class `road_class` over the bridge (``amplitude="iso"``)."""
    check_choice("road_class", road_class.upper() if isinstance(road_class, str) else road_class, tuple(ISO_CLASSES))
    length = check_real("length [m]", length, 0.0, lo_open=True)
    return lambda seed: RoadProfile(road_class, length, seed=seed, amplitude="iso")


def base_model(hypothesis: str = "effective", speed: float = 10.0, vehicle=None, road_class: str = "A",
               noise_std: float = 0.0, dt: float = 1e-3, **kw) -> PassModel:
    """The notebook's base case: the issue's quarter car (1000 kg, 4e4 N/m, no damper) at 10 m/s
    on a class-A road over the chapter-4 bridge, dt = 1e-3 s, no noise."""
    vehicle = QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0) if vehicle is None else \
        check_instance("vehicle", vehicle, QuarterCar, "(drive-by identification is written for a quarter car)")
    speed = check_real("speed [m/s]", speed, 0.0, lo_open=True)
    noise_std = check_real("noise_std [m/s^2]", noise_std, 0.0)
    approach = check_real("approach_length [m]", kw.get("approach_length", 0.0), 0.0)
    length = chapter4_bridge(0.0).length + approach    # the road covers the approach (level 0: no buckling load)
    return PassModel(vehicle, speed, dt, bridge_map(hypothesis), road_map(road_class, length), noise_std, **kw)


@dataclass(frozen=True)
class Calibration:
    """Posteriors of synthetic truths (:func:`calibrate`).

    Attributes
    ----------
    truths : ndarray, shape (n_truths,)
        True levels (%), drawn uniformly over the prior.
    n_passes : ndarray of int, shape (n_n,)
        Passes per truth (the first n of the truth's passes).
    means, lows, highs, quantiles : ndarray, shape (n_truths, n_n)
        Posterior mean, credible interval ends (%), and posterior CDF at the truth.
    prob : float
        Credible-interval probability.
    """

    truths: np.ndarray
    n_passes: np.ndarray
    means: np.ndarray
    lows: np.ndarray
    highs: np.ndarray
    quantiles: np.ndarray
    prob: float = 0.95

    def column(self, n: int | None = None) -> int:
        """Index into the n_passes axis of `n` passes (None: the last)."""
        if n is None:
            return -1
        n = check_int("n (passes)", n, 1)
        hit = np.flatnonzero(self.n_passes == n)
        if hit.size == 0:
            raise ValueError(f"n (passes) = {n} was not calibrated; calibrated: {[int(k) for k in self.n_passes]}")
        return int(hit[0])

    def coverage(self, n: int | None = None) -> float:
        """Fraction of truths inside their interval (for `n` passes; default the last)."""
        j = self.column(n)
        return float(np.mean((self.lows[:, j] <= self.truths) & (self.truths <= self.highs[:, j])))

    def width(self, n: int | None = None) -> np.ndarray:
        """Interval widths (%) for `n` passes (default the last)."""
        j = self.column(n)
        return self.highs[:, j] - self.lows[:, j]

    def bias(self, n: int | None = None) -> float:
        """Mean of posterior mean minus truth (%), for `n` passes (default the last)."""
        j = self.column(n)
        return float(np.mean(self.means[:, j] - self.truths))

    def rank_histogram(self, bins: int = 10, n: int | None = None) -> np.ndarray:
        """Counts of the truths' posterior quantiles in `bins` equal bins of [0, 1]."""
        bins = check_int("bins", bins, 1)
        j = self.column(n)
        return np.histogram(self.quantiles[:, j], bins=bins, range=(0.0, 1.0))[0]

    def to_arrays(self) -> dict:
        return {k: np.asarray(getattr(self, k)) for k in ("truths", "n_passes", "means", "lows", "highs",
                                                          "quantiles", "prob")}

    @classmethod
    def from_arrays(cls, d) -> "Calibration":
        return cls(d["truths"], d["n_passes"], d["means"], d["lows"], d["highs"], d["quantiles"], float(d["prob"]))


def calibrate(data_model: PassModel, likelihood, n_truths: int = 200, n_passes=(10,), levels=LEVELS,
              prob: float = 0.95, seed: int = 0, store=None, progress=None) -> Calibration:
    """Posteriors of `n_truths` synthetic truths (module docstring).

    Parameters
    ----------
    data_model : PassModel
        Makes the synthetic passes (its hypothesis is the "truth").
    likelihood : SyntheticLikelihood
        The estimator's table (possibly of another hypothesis: model error).
    n_passes : sequence of int
        Posterior from the first n passes of each truth, for each n.
    """
    check_instance("data_model", data_model, PassModel)
    check_instance("likelihood", likelihood, SyntheticLikelihood, "(from identify.synthetic_likelihood)")
    n_truths = check_int("n_truths", n_truths, 1)
    n_passes = sorted(check_ints("n_passes", n_passes, 1))
    levels = check_array("levels", levels)
    prob = check_real("prob", prob, 0.0, 1.0, lo_open=True, hi_open=True)
    seed = check_int("seed", seed, 0)
    if store is not None:
        store = check_path("store", store)
    lo_prior, hi_prior = float(levels[0]), float(levels[-1])

    def one(j, seed_sequence):
        truth_seed, pass_seed = seed_sequence.spawn(2)
        truth = float(np.random.default_rng(truth_seed).uniform(lo_prior, hi_prior))
        tables = data_model.tables(truth)
        Y = np.array([data_model.features(data_model.record(tables, s)) for s in pass_seed.spawn(n_passes[-1])])
        out = []
        for n in n_passes:
            post = posterior(Y[:n], likelihood, levels)
            out.append((post.mean, *post.interval(prob), float(post.cdf(truth))))
        return truth, np.array(out)

    rows = sweep(one, {"j": range(n_truths)}, seed=seed, desc="calibration", progress=progress, store=store,
                 key={"data": data_model.key([0.0, 50.0, 100.0, 140.0]), "likelihood": likelihood.settings,
                      "table": likelihood.samples, "n_passes": n_passes, "levels": np.asarray(levels, dtype=float),
                      "prob": prob})
    truths = np.array([r["result"][0] for r in rows])
    R = np.array([r["result"][1] for r in rows])              # (n_truths, n_n, 4)
    return Calibration(truths, np.array(n_passes), R[..., 0], R[..., 1], R[..., 2], R[..., 3], prob)


def cached_calibration(cache_dir, data_hypothesis: str, likelihood_hypothesis: str, n_truths: int = 200,
                       n_passes=(10,), n_sims: int = 100, seed: int = 0, **model_kw) -> Calibration:
    """:func:`calibrate` of the base model (:func:`base_model`), stored in `cache_dir`."""
    cache_dir = check_path("cache_dir", cache_dir)
    check_choice("data_hypothesis", data_hypothesis, HYPOTHESES)
    check_choice("likelihood_hypothesis", likelihood_hypothesis, HYPOTHESES)
    n_truths = check_int("n_truths", n_truths, 1)
    n_passes = check_ints("n_passes", n_passes, 1)
    n_sims = check_int("n_sims", n_sims, 8)
    seed = check_int("seed", seed, 0)
    data = base_model(data_hypothesis, **model_kw)
    lik_model = base_model(likelihood_hypothesis, **model_kw)
    lik = synthetic_likelihood(lik_model, n_sims=n_sims, seed=seed + 1, cache_dir=cache_dir)
    key = {"data": data_hypothesis, "likelihood": lik.settings, "n_truths": n_truths, "n_passes": list(n_passes),
           "seed": seed, "model": {k: repr(v) for k, v in model_kw.items()}, "version": 1}
    name = f"calibration_{data_hypothesis}_{likelihood_hypothesis}"
    return Calibration.from_arrays(cached(Path(cache_dir) / f"{name}.npz", key, lambda: calibrate(
        data, lik, n_truths, n_passes, seed=seed, store=Path(cache_dir) / "sweeps").to_arrays()))


#: The budget's factors and their values (one at a time, the others at the base case).
BUDGET_FACTORS = {
    "passes": (1, 3, 10, 30),
    "speed [m/s]": (10.0, 20.0, 30.0),
    "vehicle (Table 4.2 case)": tuple(range(1, 9)),
    "road class": ("A", "B", "C"),
    "noise [m/s^2]": (0.0, 0.05, 0.2),
}


def _variant(hypothesis: str, factor: str, value) -> PassModel:
    if factor in ("passes",):
        return base_model(hypothesis)
    if factor.startswith("speed"):
        return base_model(hypothesis, speed=value)
    if factor.startswith("vehicle"):
        return base_model(hypothesis, vehicle=table_4_2_quarter_car(int(value)))
    if factor == "road class":
        return base_model(hypothesis, road_class=value)
    if factor.startswith("noise"):
        return base_model(hypothesis, noise_std=value)
    raise ValueError(f"unknown budget factor {factor!r}; known: {list(BUDGET_FACTORS)}")


def budget(cache_dir=None, hypotheses=HYPOTHESES, factors=None, n_truths: int = 24, n_sims: int = 100,
           table_step: float = 10.0, seed: int = 10, prob: float = 0.95) -> "pd.DataFrame":
    """Median width of the `prob` credible interval, one factor at a time (module docstring).

    Returns
    -------
    pandas.DataFrame
        Index (hypothesis, factor, value as text, e.g. ``"10"``, ``"A"``); columns ``median width [%]``,
        ``+- [%]`` (half the median width), ``coverage`` (over the truths:
        with 24 truths its standard error is about 4.5 points).
    """
    if isinstance(hypotheses, (str, bytes)) or not hasattr(hypotheses, "__iter__"):
        raise TypeError(f"hypotheses must be a sequence of {HYPOTHESES}, got {type(hypotheses).__name__}")
    for i, h in enumerate(hypotheses):
        check_choice(f"hypotheses[{i}]", h, HYPOTHESES)
    if factors is not None and not isinstance(factors, dict):
        raise TypeError(f"factors must be a dict {{factor: values}} (keys of BUDGET_FACTORS), got {type(factors).__name__}")
    factors = dict(BUDGET_FACTORS if factors is None else factors)
    for f in factors:
        if f not in BUDGET_FACTORS:
            raise ValueError(f"factors: unknown budget factor {f!r}; known: {list(BUDGET_FACTORS)}")
    if cache_dir is not None:
        cache_dir = check_path("cache_dir", cache_dir)
    n_truths = check_int("n_truths", n_truths, 1)
    n_sims = check_int("n_sims", n_sims, 8)
    table_step = check_real("table_step [%]", table_step, 0.0, 35.0, lo_open=True)
    seed = check_int("seed", seed, 0)
    prob = check_real("prob", prob, 0.0, 1.0, lo_open=True, hi_open=True)
    table = np.arange(0.0, 140.0 + 1e-9, table_step)
    rows = []
    for h in hypotheses:
        for factor, values in factors.items():
            for value in (values[:1] if factor == "passes" else values):     # one table serves every n
                model = _variant(h, factor, value)
                lik = synthetic_likelihood(model, table, n_sims=n_sims, seed=seed, cache_dir=cache_dir)
                n = [int(k) for k in values] if factor == "passes" else [10]
                key = {"budget": [h, factor, repr(value)], "likelihood": lik.settings, "n": n,
                       "n_truths": n_truths, "seed": seed, "prob": prob, "version": 1}

                def run(model=model, lik=lik, n=n):
                    return calibrate(model, lik, n_truths, n, prob=prob, seed=seed + 1,
                                     store=None if cache_dir is None else Path(cache_dir) / "sweeps").to_arrays()
                cal = Calibration.from_arrays(
                    cached(Path(cache_dir) / f"budget_{hashlib.sha256(repr(key).encode()).hexdigest()[:16]}.npz",
                           key, run)
                    if cache_dir is not None else run())
                for k in (n if factor == "passes" else [10]):
                    w = float(np.median(cal.width(k)))
                    shown = k if factor == "passes" else value
                    rows.append((h, factor, shown if isinstance(shown, str) else f"{shown:g}", w, w / 2, cal.coverage(k)))
    import pandas as pd                    # here: the panel does not need pandas

    return pd.DataFrame(rows, columns=["hypothesis", "factor", "value", "median width [%]", "+- [%]", "coverage"]
                        ).set_index(["hypothesis", "factor", "value"])


def hypothesis_frequencies(levels=(0, 50, 100, 140)) -> "pd.DataFrame":
    """f1, f2 (Hz) of the chapter-4 bridge under both hypotheses, and P / P_cr of one span, per prestress level.

    (Named ``frequency_table`` before issue 23, a name that clashed with
    :func:`bvi_lib.studies.thesis.frequency_table`, the cell-by-cell comparison with Tables 2.2/3.1/4.1.)

    Returns
    -------
    pandas.DataFrame
        Index: level (%); columns ``P/P_cr``, then ``f1 [Hz]``, ``f2 [Hz]`` per hypothesis.
    """
    levels = check_reals("levels", levels, 0.0, 200.0)
    span = chapter4_bridge(100.0).spans[0]
    rows = []
    for lv in levels:
        label = int(lv) if float(lv).is_integer() else float(lv)      # whole percents label as 0, 50, 100
        row = {"level [%]": label, "P/P_cr": P_CH4 * lv / 100.0 / (np.pi**2 * EI_G_CH4 / span**2)}
        for h in HYPOTHESES:
            f = modal_analysis(bridge_map(h)(float(lv)), 2).frequencies_hz
            row[f"{h}: f1 [Hz]"], row[f"{h}: f2 [Hz]"] = round(float(f[0]), 3), round(float(f[1]), 3)
        rows.append(row)
    import pandas as pd

    return pd.DataFrame(rows).set_index("level [%]").round({"P/P_cr": 4})


#: Deprecated alias of :func:`hypothesis_frequencies` (the old name, kept because the stored source of
#: notebooks/04-drive-by-identification.ipynb calls ``drive_by.frequency_table``); silent, so the
#: notebook's stored outputs do not change.  New code: :func:`hypothesis_frequencies`.
frequency_table = hypothesis_frequencies


def line_frequencies(model: PassModel) -> np.ndarray:
    """Frequencies (Hz) of the spectral lines the features of `model` use (one per line, default bands)."""
    check_instance("model", model, PassModel)
    n = int(round(model.bridge_of(100.0).length / model.speed / model.dt)) + 1
    f = np.fft.rfftfreq(n, model.dt)
    lo, hi = model.band
    return f[(f >= lo) & (f < hi)]


def information(likelihood, model: PassModel, level: float = 70.0) -> tuple:
    """Per spectral line: ``|d mu / d level| / sigma`` at `level` (1/%), the one-line, one-pass
    signal-to-scatter ratio; returns ``(f, s)``, each (n_lines,)."""
    check_instance("likelihood", likelihood, SyntheticLikelihood, "(from identify.synthetic_likelihood)")
    check_instance("model", model, PassModel)
    level = check_real("level [%]", level, 1.0)
    if model.n_bands is not None:
        raise ValueError("information() pairs features with spectral lines: use the default bands (n_bands=None)")
    h = 1.0
    d = (likelihood.mu([level + h]) - likelihood.mu([level - h]))[0] / (2 * h)
    f = line_frequencies(model)
    if f.size != d.size:
        raise ValueError(f"the likelihood has {d.size} features, the model {f.size} spectral lines: another model?")
    return f, np.abs(d) / np.sqrt(np.diag(likelihood.cov))


def information_share(f, s, below: float) -> float:
    """Share of the (diagonal) information ``sum s^2`` held by the lines below `below` Hz."""
    f, s = check_array("f [Hz]", f), check_array("s", s)
    below = check_real("below [Hz]", below)
    if f.shape != s.shape:
        raise ValueError(f"f and s must have the same shape, got {f.shape} and {s.shape}")
    total = np.sum(s**2)
    if not total > 0:
        raise ValueError("s must hold some information (all of s is zero)")
    return float(np.sum(s[f < below] ** 2) / total)


# the demonstrations of notebook 04 (Yang-Lin-Yau verification, the approach) are a module of their own
from .demos import approach_demo, yang_demo  # noqa: E402,F401


__all__ = ["HYPOTHESES", "LEVELS", "BUDGET_FACTORS", "Calibration", "base_model", "bridge_map", "road_map",
           "calibrate", "cached_calibration", "budget", "hypothesis_frequencies", "frequency_table", "line_frequencies", "information", "information_share", "yang_demo",
           "approach_demo"]
