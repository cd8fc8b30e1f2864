"""How far the profile posterior can be trusted: coverage, bias and fit-check flags
when the truth departs from what the estimator assumes.

Each row of :data:`ROWS` is a perturbation of the *truth* that the estimator
does not know (vehicle mass, suspension stiffness, damping, speed, modulus,
tendon eccentricity, self-weight, road class, sensor noise, a settlement);
``as modelled`` is the calibration within the model.  For each row,
``n_truths`` bridges with a level drawn uniformly from [5, 135] % (a ``+-``
row alternates the sign between truths) each give ``n_passes`` passes on
fresh roads, and the posterior (:func:`bvi_lib.studies.drive_by.posterior.drive_by_posterior`)
of each is compared with the truth's camber level
(:func:`~bvi_lib.studies.drive_by.posterior.camber_level`) and prestress level.

Every draw comes from one ``SeedSequence`` per (row, truth) child of the
study's seed, through :func:`bvi_lib.sweep`; the study's seeds are disjoint
from those of the tables.  Calibrated *within the model*: the passes come from
the same solver as the tables.

Goal (per row): coverage of the camber level's 95 % interval >= 90 % and
|bias| <= half the interval's half-width; where a row cannot meet it, the fit
check flags >= 80 % of its cases.
"""
from __future__ import annotations

import dataclasses
import hashlib
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ...model.bridge import Prestress
from ...infra.cache import cached, key_string
from ...infra.checks import check_bool, check_choice, check_instance, check_int, check_real, check_text
from ...model.modal import modal_analysis
from ...solve.precompute import Precomputation
from ...model.road import ISO_CLASSES
from ...infra.sweep import sweep
from ...model.vehicles import QuarterCar
from .passes import PassSetup
from .posterior import BridgePriors, SettlementPrior, camber_level, drive_by_posterior


@dataclass(frozen=True)
class Perturbation:
    """What the truth does differently from the estimator's assumptions.

    Factors (``1 +- x``; the sign alternates between truths when ``signed``):
    mv, kv (vehicle), speed, modulus (EI), eccentricity (Mo), self_weight (m).
    Absolute: ``cv`` (N s/m, None = the base car's), ``road_class`` (None =
    the estimator's), ``noise`` (m/s^2, unknown to the estimator),
    ``settlement`` ({support: m}).
    """

    name: str
    mv: float = 0.0
    kv: float = 0.0
    speed: float = 0.0
    modulus: float = 0.0
    eccentricity: float = 0.0
    self_weight: float = 0.0
    cv: float | None = None
    road_class: str | None = None
    noise: float = 0.0
    settlement: tuple = ()
    signed: bool = True

    def __post_init__(self):
        check_text("name", self.name)
        for f in ("mv", "kv", "speed", "modulus", "eccentricity", "self_weight"):
            check_real(f"{f} (relative change)", getattr(self, f), -0.9, 0.9)
        if self.cv is not None:
            check_real("cv [N s/m]", self.cv, 0.0)
        if self.road_class is not None:
            check_choice("road_class", self.road_class, tuple(ISO_CLASSES))
        check_real("noise [m/s^2]", self.noise, 0.0, 100.0)
        check_bool("signed", self.signed)

    def car(self, base: QuarterCar, sign: int) -> QuarterCar:
        check_instance("base", base, QuarterCar)
        check_choice("sign", sign, (1, -1))
        return QuarterCar(mv=base.mv * (1 + sign * self.mv), kv=base.kv * (1 + sign * self.kv),
                          cv=base.cv if self.cv is None else self.cv)

    def bridge(self, bridge, sign: int):
        check_choice("sign", sign, (1, -1))
        ps = bridge.prestress
        return dataclasses.replace(bridge, EI=bridge.EI * (1 + sign * self.modulus),
                                   m=bridge.m * (1 + sign * self.self_weight),
                                   prestress=Prestress(P=ps.P, Mo=ps.Mo * (1 + sign * self.eccentricity)),
                                   settlement=dict(self.settlement))

    def setup(self, setup: PassSetup, sign: int) -> PassSetup:
        check_instance("setup", setup, PassSetup)
        check_choice("sign", sign, (1, -1))
        return dataclasses.replace(setup, speed=setup.speed * (1 + sign * self.speed),
                                   road_class=self.road_class or setup.road_class, noise_std=self.noise,
                                   approach_record=setup.approach_record * 1.05)   # the estimator takes the last part


#: The base car of the study: inside the default VehiclePrior (zeta = 0.16).
BASE_CAR = QuarterCar(mv=1000.0, kv=4.0e4, cv=2000.0)

#: The rows of the robustness table.
ROWS = (
    Perturbation("as modelled", signed=False),
    Perturbation("vehicle mass +-5 %", mv=0.05),
    Perturbation("suspension stiffness +-10 %", kv=0.10),
    Perturbation("undamped car (cv = 0)", cv=0.0, signed=False),
    Perturbation("speed +-2 %", speed=0.02),
    Perturbation("modulus +-5 %", modulus=0.05),
    Perturbation("eccentricity +-10 %", eccentricity=0.10),
    Perturbation("self-weight +-5 %", self_weight=0.05),
    Perturbation("road class B (estimator: A)", road_class="B", signed=False),
    Perturbation("unknown noise 0.1 m/s^2", noise=0.1, signed=False),
    Perturbation("settlement 1 mm at the centre", settlement=((1, 1e-3),), signed=False),
)

COLUMNS = ("level", "kappa", "kappa_mean", "kappa_lo", "kappa_hi", "level_mean", "level_lo", "level_hi",
           "fit_pvalue", "p_none", "kappa_quantile")


@dataclass(frozen=True)
class Robustness:
    """Results of :func:`robustness` (module docstring).

    Attributes
    ----------
    rows : tuple of str
    results : ndarray, shape (n_rows, n_truths, len(COLUMNS))
        Per truth: true level and camber level (%), the camber level's posterior
        mean and 95 % interval, the prestress level's, the fit p-value, P(no
        settlement) and the posterior CDF at the true camber level.
    """

    rows: tuple
    results: np.ndarray

    def column(self, name: str) -> np.ndarray:
        """One column of :data:`COLUMNS`, shape (n_rows, n_truths)."""
        return self.results[..., COLUMNS.index(name)]

    def table(self) -> pd.DataFrame:
        """The robustness table: per row, n, bias, coverage, half-width, |bias| / half-width,
        flag rate, whether the goal is met, and the prestress level's coverage."""
        k, lo, hi, m = (self.column(c) for c in ("kappa", "kappa_lo", "kappa_hi", "kappa_mean"))
        lv, llo, lhi = (self.column(c) for c in ("level", "level_lo", "level_hi"))
        cover = np.mean((lo <= k) & (k <= hi), axis=1)
        bias = np.mean(m - k, axis=1)
        half = np.median(hi - lo, axis=1) / 2
        flags = np.mean(self.column("fit_pvalue") < 0.01, axis=1)
        ok = ((cover >= 0.9) & (np.abs(bias) <= 0.5 * half)) | (flags >= 0.8)
        return pd.DataFrame({"n": self.results.shape[1], "bias [points]": bias, "coverage": cover,
                             "half-width [points]": half, "|bias|/half-width": np.abs(bias) / half,
                             "flagged": flags, "goal met": ok,
                             "prestress coverage": np.mean((llo <= lv) & (lv <= lhi), axis=1)},
                            index=pd.Index(self.rows, name="truth departs from the model by"))

    def to_arrays(self) -> dict:
        return {"rows": np.array(self.rows), "results": self.results}

    @classmethod
    def from_arrays(cls, d) -> "Robustness":
        return cls(tuple(str(r) for r in d["rows"]), np.asarray(d["results"]))


def robustness(tables, bridge_of, reference, setup: PassSetup, rows=ROWS, base_car: QuarterCar = BASE_CAR,
               n_truths: int = 20, n_passes: int = 10, priors: BridgePriors | None = None,
               settlement: SettlementPrior | None = None, seed: int = 4040, cache_dir=None,
               progress=None) -> Robustness:
    """Run the robustness study (module docstring) against one estimator (`tables`, `bridge_of`).

    Parameters
    ----------
    tables : ProfileTables
        The estimator's tables (its vehicle prior should cover `base_car`).
    bridge_of : callable level -> Bridge
        The truth's and the estimator's hypothesis.
    reference : Bridge
        The tables' reference.
    setup : PassSetup
        The estimator's setup; each row perturbs it for the truth.
    rows : sequence of Perturbation
    n_truths, n_passes : int
    seed : int
        Root of the truths' seeds (disjoint from the tables').
    cache_dir : path-like, optional
    """
    rows = tuple(rows)
    n_truths = check_int("n_truths", n_truths, 2, 100000)
    n_passes = check_int("n_passes", n_passes, 1, 10000)
    priors = priors or BridgePriors()
    settlement = settlement or SettlementPrior()

    def one(row, j, seed_sequence):
        pert = rows[row]
        sign = 1 if (j % 2 == 0 or not pert.signed) else -1
        lv_seed, pass_seed = seed_sequence.spawn(2)
        level = float(np.random.default_rng(lv_seed).uniform(5.0, 135.0))
        bridge = pert.bridge(bridge_of(level), sign)
        car, st = pert.car(base_car, sign), pert.setup(setup, sign)
        pre = Precomputation(modal_analysis(bridge, st.n_modes))
        recs = [st.simulate_pass(bridge, car, s, tables=pre) for s in pass_seed.spawn(n_passes)]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)             # fit and speed warnings: counted, not shown
            post = drive_by_posterior(recs, tables, bridge_of, reference, priors, settlement)
        kappa = camber_level(bridge, reference)
        return np.array([level, kappa, post.camber.mean, *post.camber.interval(0.95), post.prestress.mean,
                         *post.prestress.interval(0.95), post.fit_pvalue, post.settlement.p_none,
                         float(post.camber.cdf(kappa))])

    key = {"tables": tables.settings, "rows": [repr(r) for r in rows], "base_car": repr(base_car),
           "n_truths": n_truths, "n_passes": n_passes, "priors": repr(priors), "settlement": repr(settlement),
           "setup": setup.key(), "reference": repr(reference), "bridges": [repr(bridge_of(lv)) for lv in (0.0, 140.0)],
           "seed": seed, "version": 1}

    def compute():
        res = sweep(one, {"row": range(len(rows)), "j": range(n_truths)}, seed=seed, desc="robustness",
                    progress=progress, store=None if cache_dir is None else Path(cache_dir) / "sweeps", key=key)
        return Robustness(tuple(r.name for r in rows),
                          np.array([r["result"] for r in res]).reshape(len(rows), n_truths, -1)).to_arrays()

    name = f"driveby_robustness_{hashlib.sha256(key_string(key).encode()).hexdigest()[:16]}.npz"
    data = cached(Path(cache_dir) / name, key, compute) if cache_dir else compute()
    return Robustness.from_arrays(data)


__all__ = ["Perturbation", "BASE_CAR", "ROWS", "COLUMNS", "Robustness", "robustness"]
