"""Results of the drive-by profile posterior (:mod:`bvi_lib.studies.drive_by.posterior`): the
settlement, the vehicle and the whole posterior (camber level, prestress, fit check).

Convention: levels in % of the practical prestress; settlement in m (mm where named), down positive
as a settlement.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...analysis.likelihood import Posterior


@dataclass(frozen=True)
class SettlementPosterior:
    """Settlement from the passes.

    Attributes
    ----------
    p_none : float
        Probability of no settlement.
    p_support : dict {int: float}
        Probability that support k settled.
    grid : ndarray, shape (n,)
        Settlement (mm).
    density : dict {int: ndarray (n,)}
        Density (1/mm) of the settlement of support k, given that it settled.
    """

    p_none: float
    p_support: dict
    grid: np.ndarray
    density: dict

    def mean(self, k: int) -> float:
        """Posterior mean settlement (mm) of support k, given that it settled."""
        return float(np.trapezoid(self.grid * self.density[k], self.grid))

    def interval(self, k: int, prob: float = 0.95) -> tuple:
        """Central interval (mm) of support k's settlement, given that it settled."""
        return Posterior(self.grid, self.density[k], 0).interval(prob)

    def detected_support(self) -> int | None:
        """The support settled with probability >= 0.95, or None."""
        k = max(self.p_support, key=self.p_support.get) if self.p_support else None
        return k if k is not None and self.p_support[k] >= 0.95 else None


@dataclass(frozen=True)
class VehiclePosterior:
    """The car, as the passes see it (marginal over the nodes of the prior)."""

    cars: list
    probability: np.ndarray

    def _moments(self, values):
        v = np.asarray(values, dtype=float)
        m = float(self.probability @ v)
        return m, float(np.sqrt(max(self.probability @ (v - m) ** 2, 0.0)))

    def summary(self) -> dict:
        """``{name: (mean, sd)}`` for mv (kg), kv (N/m), cv (N s/m), fv (Hz), zeta."""
        out = {}
        for name, get in (("mv", lambda c: c.mv), ("kv", lambda c: c.kv), ("cv", lambda c: c.cv),
                          ("fv", lambda c: np.sqrt(c.kv / c.mv) / (2 * np.pi)),
                          ("zeta", lambda c: c.cv / (2 * np.sqrt(c.kv * c.mv)))):
            out[name] = self._moments([get(c) for c in self.cars])
        return out


@dataclass(frozen=True)
class DriveByPosterior:
    """Posterior of the ridden profile from N passes (module docstring).

    Attributes
    ----------
    camber : Posterior
        Camber level (% of the reference's camber).
    prestress : Posterior
        Prestress level (% of the practical prestress) under `hypothesis`
        and the bridge priors.
    settlement : SettlementPosterior
    vehicle : VehiclePosterior
    fit_pvalue : float
    chi2, dof : float, int
        The fit check's statistic and degrees of freedom.
    noise_std : float
        Sensor noise used (m/s^2; estimated unless given).
    log_evidence : float
        Log marginal likelihood (up to a constant shared by every posterior of the same tables).
    n_passes : int
    hypotheses : dict {str: float}
        Posterior probability of each stiffness hypothesis (one, probability 1, unless
        ``bridge_of`` was a dict).
    settings : dict
    """

    camber: Posterior
    prestress: Posterior
    settlement: SettlementPosterior
    vehicle: VehiclePosterior
    fit_pvalue: float
    chi2: float
    dof: int
    noise_std: float
    log_evidence: float
    n_passes: int
    hypotheses: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict, repr=False)

    @property
    def flagged(self) -> bool:
        """Whether the fit check rejects the model at the 1 % level."""
        return self.fit_pvalue < 0.01
