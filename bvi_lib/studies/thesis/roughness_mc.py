"""The roughness Monte Carlo of Chapter 3 (Section 3.4.3.3): impact factors at points A and B
over many road realizations (seeds recorded in the result), resumable and cached.

Units SI; impact factors in percent.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ...infra.cache import cached
from ...infra.checks import check_choice
from ...infra.sweep import sweep
from ...model.road import RoadProfile
from .crossings import chapter3_crossing
from .params import CH3_SETTLEMENT


def roughness_monte_carlo(seeds, classes=("A", "B", "C"), settlement_cases=("No", "Left", "Center"),
                          speeds=(30.0, 40.0), dt: float = 1e-4, settlement: float = CH3_SETTLEMENT,
                          progress=None, store=None) -> "RoughnessMonteCarlo":
    """Impact factors at A and B over many roughness realizations (Section 3.4.3.3).

    The crossings run through :func:`bvi_lib.sweep` (on every core when the
    sweep is long; resumable per chunk in the folder `store`, if given).

    Returns
    -------
    RoughnessMonteCarlo
    """
    seeds, classes, cases, speeds = list(seeds), list(classes), list(settlement_cases), list(speeds)
    cache = {}
    IF_A = np.zeros((len(classes), len(cases), len(speeds), len(seeds)))
    IF_B = np.zeros_like(IF_A)
    rows = sweep(lambda seed, ci, mi, si: chapter3_crossing(cases[mi], speeds[si], RoadProfile(classes[ci], 36.0, seed=seed),
                                                             dt=dt, settlement=settlement, x_if=[], tables_cache=cache),
                 {"seed": seeds, "ci": range(len(classes)), "mi": range(len(cases)), "si": range(len(speeds))},
                 progress=progress, desc="roughness Monte Carlo", store=store,
                 key={"study": "roughness_monte_carlo", "classes": classes, "cases": cases, "speeds": speeds,
                      "dt": dt, "settlement": settlement})
    for r in rows:
        k = seeds.index(r["seed"])
        IF_A[r["ci"], r["mi"], r["si"], k] = r["result"].IF_A
        IF_B[r["ci"], r["mi"], r["si"], k] = r["result"].IF_B
    return RoughnessMonteCarlo(IF_A, IF_B, np.array(seeds), np.array(classes), np.array(cases), np.array(speeds))


@dataclass(frozen=True)
class RoughnessMonteCarlo:
    """Impact factors over road realizations (:func:`roughness_monte_carlo`).

    Attributes
    ----------
    IF_A, IF_B : ndarray, shape (n_classes, n_settlement_cases, n_speeds, n_seeds)
        Impact factors (%) at points A (9 m) and B (27 m).
    seeds : ndarray of int, shape (n_seeds,)
        Road seeds (``RoadProfile(class, 36.0, seed)``).
    classes, settlement_cases, speeds : ndarray
        The axes: ISO classes, settlement cases ("No", "Left", "Center"), speeds (m/s).
    """

    IF_A: np.ndarray
    IF_B: np.ndarray
    seeds: np.ndarray
    classes: np.ndarray
    settlement_cases: np.ndarray
    speeds: np.ndarray

    @property
    def n_seeds(self) -> int:
        return self.seeds.size

    def spread(self, relative_to: str | None = None) -> pd.DataFrame:
        """Median and 5-95 % band over the realizations, per speed, point, case and class.

        Parameters
        ----------
        relative_to : str, optional
            A settlement case (e.g. ``"No"``): give the statistics of the
            difference ``IF(case) - IF(relative_to)`` on the same road instead
            (the settlement effect), for the other cases.

        Returns
        -------
        pandas.DataFrame
            Index (speed [m/s], point, settlement case, class); columns
            ``median``, ``5 %``, ``95 %`` (impact factor points).
        """
        cases = [str(c) for c in self.settlement_cases]
        if relative_to is not None:
            check_choice("relative_to", relative_to, tuple(cases))
        rows = []
        for si, v in enumerate(self.speeds):
            for point, IF in (("A", self.IF_A), ("B", self.IF_B)):
                for mi, m in enumerate(cases):
                    if m == relative_to:
                        continue
                    for ci, c in enumerate(self.classes):
                        s = IF[ci, mi, si] - (0.0 if relative_to is None else IF[ci, cases.index(relative_to), si])
                        rows.append((float(v), point, str(m), str(c), *np.percentile(s, [50, 5, 95])))
        return pd.DataFrame(rows, columns=["speed [m/s]", "point", "settlement case", "class", "median", "5 %", "95 %"]
                            ).set_index(["speed [m/s]", "point", "settlement case", "class"])

    def to_arrays(self) -> dict:
        """Flat dict of arrays (for :func:`bvi_lib.infra.cache.cached`)."""
        return {k: getattr(self, k) for k in ("IF_A", "IF_B", "seeds", "classes", "settlement_cases", "speeds")}

    @classmethod
    def from_arrays(cls, d: dict) -> "RoughnessMonteCarlo":
        """Inverse of :meth:`to_arrays`."""
        return cls(d["IF_A"], d["IF_B"], d["seeds"], d["classes"], d["settlement_cases"], d["speeds"])


def cached_roughness_monte_carlo(cache_dir, n_seeds: int = 50, speeds=(30.0, 40.0), dt: float = 1e-4,
                                 settlement: float = CH3_SETTLEMENT) -> RoughnessMonteCarlo:
    """:func:`roughness_monte_carlo` over seeds ``0 .. n_seeds-1``, stored in ``cache_dir`` and reused
    (:func:`bvi_lib.infra.cache.cached`: keyed on these parameters and the code, atomic, self-healing); an
    interrupted computation resumes from its finished chunks in ``cache_dir/sweeps``."""
    key = {"seeds": n_seeds, "speeds": list(speeds), "dt": dt, "settlement": settlement, "version": 2}
    return RoughnessMonteCarlo.from_arrays(cached(
        Path(cache_dir) / "ch3_roughness_mc.npz", key,
        lambda: roughness_monte_carlo(range(n_seeds), speeds=list(speeds), dt=dt, settlement=settlement,
                                      store=Path(cache_dir) / "sweeps").to_arrays()))
