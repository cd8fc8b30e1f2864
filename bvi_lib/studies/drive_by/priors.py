"""Priors of the drive-by profile posterior (:mod:`bvi_lib.studies.drive_by.posterior`) and the
states they span: the bridge tolerances (:class:`BridgePriors`), the settlement prior
(:class:`SettlementPrior`), the profile coefficients of a bridge map over the prior
(:func:`profile_coefficients`, :func:`prior_states`) and the camber level (:func:`camber_level`).

Convention: levels in % of the practical prestress; displacements in m, upward positive.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np

from ...infra.checks import check_instance, check_int, check_ints, check_real
from ...model.bridge import Bridge, Prestress
from ...model.statics import initial_deflection
from .tables import as_range


@dataclass(frozen=True)
class BridgePriors:
    """Uniform priors on what, besides the prestress force, sets the ridden profile.

    Each a (low, high) factor on the design value.  Defaults: the tolerances
    the robustness study tests -- tendon eccentricity +-10 %, concrete modulus
    +-5 % (a modulus from cores; ACI 318's E_c = 4700 sqrt(f'c) alone scatters
    by about +-20 %: widen it without cores), self-weight +-5 % (densities and
    dimensions as built).  A real bridge's values belong in these ranges.

    Parameters
    ----------
    eccentricity, modulus, self_weight : (low, high)
    n_draws : int
        Stratified (Latin hypercube) draws of the three factors per level.
    seed : int
        Seed of the draws (recorded in the posterior's settings).
    """

    eccentricity: tuple = (0.9, 1.1)
    modulus: tuple = (0.95, 1.05)
    self_weight: tuple = (0.95, 1.05)
    n_draws: int = 48
    seed: int = 2026

    def __post_init__(self):
        for name in ("eccentricity", "modulus", "self_weight"):
            object.__setattr__(self, name, as_range(name, getattr(self, name), 0.01, 100.0))
        check_int("n_draws", self.n_draws, 1, 10000)
        check_int("seed", self.seed, 0, 2**63 - 1)

    def draws(self) -> np.ndarray:
        """Factors (n_draws, 3): eccentricity, modulus, self-weight (Latin hypercube, seeded)."""
        rng = np.random.default_rng(self.seed)
        u = (np.argsort(rng.random((3, self.n_draws)), axis=1).T + rng.random((self.n_draws, 3))) / self.n_draws
        ranges = np.array([self.eccentricity, self.modulus, self.self_weight])
        return ranges[:, 0] + u * (ranges[:, 1] - ranges[:, 0])


@dataclass(frozen=True)
class SettlementPrior:
    """Prior of a support settlement: none with probability `p_none`, else one of
    `supports` (equally likely) settled by ``U(0, max)`` m.  ``p_none=1`` switches
    settlement off."""

    p_none: float = 0.5
    max: float = 0.02
    supports: tuple | None = None

    def __post_init__(self):
        check_real("p_none", self.p_none, 0.0, 1.0)
        check_real("max [m]", self.max, 0.0, 1.0, lo_open=True)
        if self.supports is not None:
            object.__setattr__(self, "supports", tuple(check_ints("supports", self.supports, 0)))



# --- states of the prior: level x (eccentricity, modulus, self-weight) --------------------

_SHAPES: dict = {}


def _shape_factors(reference: Bridge, q_values) -> tuple:
    """Beam-column amplitude factors of the camber and sag shapes at axial loads ``P/EI = q``
    (1/m^2), each relative to the reference's shape (1 at the reference's q); memoised per
    reference and grid (every Bridge solves a buckling problem)."""
    memo = (repr(reference), tuple(np.round(q_values, 15)))
    if memo in _SHAPES:
        return _SHAPES[memo]
    x = np.linspace(0.0, reference.length, 121)
    EI, Mo = reference.EI, reference.prestress.Mo
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        def shape(q, camber):
            b = Bridge(spans=list(reference.spans), EI=EI, m=reference.m, zeta=reference.zeta,
                       prestress=Prestress(P=q * EI, Mo=Mo if camber else 0.0), gravity=not camber,
                       continuous=reference.continuous)
            return initial_deflection(b, x)
        ref_c, ref_s = shape(reference.prestress.P / EI, True), shape(reference.prestress.P / EI, False)
        A_c = np.array([shape(q, True) @ ref_c / (ref_c @ ref_c) for q in q_values])
        A_s = np.array([shape(q, False) @ ref_s / (ref_s @ ref_s) for q in q_values])
    if len(_SHAPES) > 32:
        _SHAPES.clear()
    _SHAPES[memo] = (A_c, A_s)
    return A_c, A_s


_LINES: dict = {}


def _bridge_line(bridge_of, levels) -> tuple:
    """P, Mo, EI, m (each (n_levels,)) of ``bridge_of`` on `levels`: from the two ends when the map is
    linear in the level (checked at the middle, as the thesis's maps are), else from 15 levels.
    Memoised per map object and grid (a Bridge solves a buckling problem: ms each, seconds under load)."""
    memo = (bridge_of, np.asarray(levels, float).tobytes())
    try:
        if memo in _LINES:
            return _LINES[memo]
    except TypeError:                                   # an unhashable callable: no memo
        memo = None
    out = _bridge_line_uncached(bridge_of, levels)
    if memo is not None:
        if len(_LINES) > 32:
            _LINES.clear()
        _LINES[memo] = out
    return out


def _bridge_line_uncached(bridge_of, levels) -> tuple:
    def props(lv):
        b = bridge_of(float(lv))
        check_instance("bridge_of(level)", b, Bridge, "(bridge_of maps a level in % to a Bridge)")
        return np.array([b.prestress.P, b.prestress.Mo, b.EI, b.m])
    lo, hi = float(levels[0]), float(levels[-1])
    ends = np.array([props(lo), props(hi)])
    mid = props(0.5 * (lo + hi))
    coarse, vals = np.array([lo, hi]), ends
    if not np.allclose(mid, ends.mean(axis=0), rtol=1e-9, atol=0.0):
        coarse = np.linspace(lo, hi, 15)
        vals = np.array([props(lv) for lv in coarse])
    return tuple(np.interp(levels, coarse, vals[:, i]) for i in range(4))


def profile_coefficients(bridge_of, reference: Bridge, levels, factors) -> dict:
    """Ridden-profile coefficients of the bridges ``bridge_of(level)`` with the factors applied.

    Parameters
    ----------
    bridge_of : callable level (%) -> Bridge
    reference : Bridge
    levels : ndarray, shape (n_levels,)
    factors : array_like, shape (n, 3)
        Eccentricity (on Mo), modulus (on EI) and self-weight (on m) factors.

    Returns
    -------
    dict of ndarray, each shape (n_levels, n)
        ``level``, ``kappa`` (camber level, %), ``beta_c``, ``beta_s``, ``gamma`` (module docstring).
        P, Mo, EI and m of ``bridge_of`` come from :func:`_bridge_line` (exact for maps linear in the
        level, as the thesis's are).
    """
    levels = np.asarray(levels, dtype=float)
    P, Mo, EI, m = _bridge_line(bridge_of, levels)
    d = np.atleast_2d(np.asarray(factors, dtype=float))
    fe, fE, fm = (d[:, i][None, :] for i in range(3))
    EId = EI[:, None] * fE
    q = P[:, None] / EId
    q_ref = reference.prestress.P / reference.EI
    q_hi = 2.5 * q_ref if q_ref > 0 else float(q.max())
    while q_hi < q.max():
        q_hi *= 1.5
    q_grid = np.linspace(0.0, max(q_hi, 1e-12), 9)
    if reference.prestress.Mo <= 0:
        raise ValueError("reference: the camber level needs a reference bridge with an end moment Mo > 0")
    A_c, A_s = _shape_factors(reference, q_grid)
    ac, as_ = np.interp(q, q_grid, A_c), np.interp(q, q_grid, A_s)
    beta_c = (Mo[:, None] * fe / EId) / (reference.prestress.Mo / reference.EI) * ac
    beta_s = fm * (m[:, None] / reference.m) * (reference.EI / EId) * as_
    gamma = (reference.EI / EId) * as_
    return {"level": np.broadcast_to(levels[:, None], beta_c.shape), "kappa": 100.0 * beta_c, "beta_c": beta_c,
            "beta_s": beta_s, "gamma": gamma}


def prior_states(bridge_of, reference: Bridge, levels, priors: BridgePriors) -> dict:
    """The prior's states (level x the priors' draws) and their ridden-profile coefficients
    (:func:`profile_coefficients`), each array of shape (n_levels, n_draws)."""
    return profile_coefficients(bridge_of, reference, levels, priors.draws())


def camber_level(bridge: Bridge, reference: Bridge) -> float:
    """The camber level (%) of `bridge` relative to `reference` (module docstring): the projection
    of its camber (end moment only, with its beam-column factor) on the reference's,
    ``100 <w_c, w_c,ref> / <w_c,ref, w_c,ref>`` over 121 points.  Exact beam theory
    (:func:`bvi_lib.model.statics.initial_deflection`)."""
    check_instance("bridge", bridge, Bridge)
    check_instance("reference", reference, Bridge)
    if abs(bridge.length - reference.length) > 1e-9 * reference.length:
        raise ValueError(f"bridge ({bridge.length:g} m) and reference ({reference.length:g} m) differ in length")
    x = np.linspace(0.0, reference.length, 121)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        w = initial_deflection(dataclasses.replace(bridge, gravity=False, settlement={}), x)
        w_ref = initial_deflection(dataclasses.replace(reference, gravity=False, settlement={}), x)
    if not np.any(w_ref):
        raise ValueError("reference: the camber level needs a reference bridge with an end moment Mo > 0")
    return float(100.0 * (w @ w_ref) / (w_ref @ w_ref))
