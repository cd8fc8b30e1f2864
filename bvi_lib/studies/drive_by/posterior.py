"""Drive-by posterior of the ridden static profile -- camber level, sag, support
settlement -- with the vehicle unknown, a fit check, and what it means for the
prestress force.

What the passes can tell
------------------------
A car crossing a bridge rides its static profile ``w0`` (camber from the end
moment ``Mo = P e`` over ``EI``, self-weight sag, settlement).  That profile is
what the passes measure; the prestress force reaches them only through it
(and, a hundred times more weakly, through the frequencies).  So the primary
result is the **camber level**

    kappa = 100 % x (camber ridden) / (camber of the reference bridge),

the reference being the design bridge (``bridge_of(100)`` unless given):
``kappa = 100 (Mo/EI) / (Mo/EI)_ref`` up to the beam-column factor.  A bridge
with P at 100 % and e at 50 % has kappa near 50, and so has one with P at 50 %
and e at 100 %: no drive-by record can tell them apart.

The prestress level follows only through priors on what else sets the camber
(:class:`BridgePriors`: tendon eccentricity, concrete modulus, self-weight),
under a stiffness hypothesis ``bridge_of`` (level -> Bridge): each state
(level, eccentricity, modulus, self-weight) of the prior gives a ridden profile
(camber coefficient ``beta_c``, sag coefficient ``beta_s``, compliance
``gamma``), and the posterior weighs the states by the likelihood of the
passes.  The marginal over the states is the camber level's posterior; over
the other factors, the prestress level's.

Likelihood (:mod:`bvi_lib.studies.drive_by.passes`, :mod:`bvi_lib.studies.drive_by.features`)
-----------------------------------------------------------------------------
Profile features ``y`` (linear cosine amplitudes of the bridge record) of N
passes, mean ``ybar``; given vehicle node j, state theta and settlement s_k at
support k::

    ybar ~ N( G_j [gamma, beta_c, beta_s, s_k], C_y / N ),

``G_j`` exact from smooth runs, ``C_y`` the road's covariance pooled over the
nodes plus the white noise's (estimated from the records unless given), scaled
by Hartlap's factor ``nu / (nu - K - 1)`` for an estimated inverse covariance.
Approach features ``z`` (log band powers of the car on the road) of the same
passes: ``zbar ~ N(mu_j, C_z / N_eff)``, ``1/N_eff = 1/N + 1/n_road`` counting
the simulation error of the node means ``mu_j``.  Settlement: "none" with
probability ``p_none``, otherwise one support (equally likely) settled by
``s ~ U(0, s_max)``, integrated in closed form (the likelihood is Gaussian in s).

Fit check
---------
``fit_pvalue``: the upper tail of chi^2 = (mean misfit at the best state) + (the
passes' scatter about their mean), each in the model's covariance, with
``K + n_bands - n_free + (N - 1)(K + n_bands)`` degrees of freedom.  Below 0.01
the posterior warns: the data are unlike anything the model makes (wrong road
class, a car outside the prior, a noise the model does not know...).

Calibrated within the model: the coverage studies (:mod:`bvi_lib.studies.drive_by.robustness`)
simulate passes with the same solver.  On a real bridge it also needs the
solver's physics (a quarter car, a beam, ISO 8608 roads) to hold.

Units: % for levels, m for settlement (reported in mm where named so), SI elsewhere.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy import special, stats

from ...model.bridge import Bridge, Prestress
from ...infra.checks import check_instance, check_int, check_ints, check_real
from ...analysis.identify import Posterior
from ...model.statics import initial_deflection
from .features import as_record, approach_lines, band_log_power, noise_std, profile_features, profile_noise_covariance
from .passes import PassRecord
from .tables import ProfileTables, as_range, profile_tables

#: The prior's level grid (% of the practical prestress).
LEVELS = np.arange(0.0, 140.0 + 1e-9, 1.0)


class FitWarning(UserWarning):
    """The passes are unlike what the model makes (fit_pvalue < 0.01)."""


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


# --- the likelihood pieces -----------------------------------------------------------------

class SpeedWarning(UserWarning):
    """A bridge record's length implies another speed than the tables were made for."""


def _passes(passes, tables: ProfileTables) -> list:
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


# --- the posterior --------------------------------------------------------------------------

def drive_by_posterior(passes, tables: ProfileTables, bridge_of, reference: Bridge | None = None,
                       priors: BridgePriors | None = None, settlement: SettlementPrior | None = None,
                       levels=None, noise_std: float | None = None, hypothesis: str = "") -> DriveByPosterior:
    """Posterior of the camber level, prestress level, settlement and vehicle (module docstring).

    Parameters
    ----------
    passes : list of PassRecord or (approach, bridge) pairs
        Measured body accelerations (m/s^2), every ``dt``; lengths as the
        tables' setup records them (:class:`~bvi_lib.studies.drive_by.passes.PassSetup`).
    tables : ProfileTables
        From :func:`bvi_lib.studies.drive_by.tables.profile_tables` (its reference
        bridge, vehicle prior and setup).
    bridge_of : callable level (%) -> Bridge, or dict {name: callable}
        The stiffness hypothesis.  It sets the prestress level's meaning and
        also the sag the estimator expects for a camber (through EI), so a
        wrong one biases the camber level too.  A dict averages over the
        hypotheses (equal prior odds): the camber level is then marginalised
        over them, and ``post.hypotheses`` gives their posterior probabilities.
    reference : Bridge, optional
        The tables' reference (default ``bridge_of(100)``, the first map's for
        a dict; must be the one the tables were made for).
    priors : BridgePriors, optional
    settlement : SettlementPrior, optional
    levels : array_like, optional
        Prestress grid (%), default 0, 1, ..., 140.
    noise_std : float, optional
        Sensor noise (m/s^2); default: estimated from the records.
    hypothesis : str
        Label recorded in the settings.
    """
    check_instance("tables", tables, ProfileTables)
    maps = dict(bridge_of) if isinstance(bridge_of, dict) else {hypothesis or "hypothesis": bridge_of}
    if not maps or not all(callable(f) for f in maps.values()):
        raise TypeError(f"bridge_of must be a callable level (%) -> Bridge or a dict of them, got "
                        f"{type(bridge_of).__name__}")
    passes = _passes(passes, tables)
    priors = BridgePriors() if priors is None else check_instance("priors", priors, BridgePriors)
    settlement = SettlementPrior() if settlement is None else check_instance("settlement", settlement,
                                                                             SettlementPrior)
    levels = LEVELS if levels is None else np.asarray(levels, dtype=float)
    if levels.ndim != 1 or levels.size < 3 or not np.all(np.isfinite(levels)) or np.any(np.diff(levels) <= 0) \
            or levels[0] < 0:
        raise ValueError("levels must be an increasing 1-D grid of at least 3 finite prestress levels >= 0 (%)")
    reference = next(iter(maps.values()))(100.0) if reference is None else check_instance("reference", reference,
                                                                                         Bridge)
    if repr(reference) != tables.settings.get("reference"):
        raise ValueError("reference is not the bridge the tables were simulated for: pass the tables' reference")
    N = len(passes)
    sigma = (float(np.median([noise_std_of(p) for p in passes])) if noise_std is None
             else check_real("noise_std [m/s^2]", noise_std, 0.0, 100.0))

    # data features
    Y = np.array([profile_features(p.bridge, tables.K) for p in passes])             # (N, K)
    Zs = []
    for p in passes:
        f, X, _ = approach_lines(p.approach, tables.dt)
        Zs.append(band_log_power(f, np.abs(X) ** 2, tables.edges))
    Z = np.array(Zs)                                                                  # (N, n_bands)
    ybar, zbar = Y.mean(axis=0), Z.mean(axis=0)

    # model pieces
    C_y = road_covariance(tables) + profile_noise_covariance(tables.n_bridge, tables.K, sigma)
    W_y = np.linalg.inv(C_y)
    mu_z, C_z = approach_model(tables, sigma, seed=int(tables.settings.get("seed_root", 0)))
    W_z = np.linalg.inv(C_z)
    n_eff_z = 1.0 / (1.0 / N + 1.0 / tables.n_road)
    dz = zbar[None, :] - mu_z                                                         # (J, nb)
    ll_z = -0.5 * n_eff_z * np.einsum("ji,ik,jk->j", dz, W_z, dz)                     # (J,)

    blocks = [prior_states(f, reference, levels, priors) for f in maps.values()]    # each (n_levels, n_draws)
    states = {k: np.concatenate([b[k] for b in blocks], axis=1) for k in blocks[0]}
    theta = np.stack([states["gamma"], states["beta_c"], states["beta_s"]], axis=-1).reshape(-1, 3)   # (S, 3)
    G = tables.basis                                                                  # (J, K, 3 + n_sup)
    Gt, U = G[:, :, :3], G[:, :, 3:]
    b = np.einsum("jkc,kl,l->jc", G, W_y, ybar)                                       # (J, C)
    A = np.einsum("jkc,kl,jld->jcd", G, W_y, G)                                       # (J, C, C)
    yy = ybar @ W_y @ ybar
    th_b = theta @ b[:, :3].T                                                         # (S, J)
    th_A_th = np.einsum("sc,jcd,sd->sj", theta, A[:, :3, :3], theta)
    ll0 = -0.5 * N * (yy - 2 * th_b + th_A_th) + ll_z[None, :]                       # (S, J)

    sup = tables.supports if settlement.supports is None else tuple(settlement.supports)
    cols = [tables.supports.index(k) for k in sup if k in tables.supports]
    if len(cols) != len(sup):
        raise ValueError(f"settlement.supports {sup} must be among the tables' supports {tables.supports}")
    logs = [np.log(settlement.p_none) + ll0 if settlement.p_none > 0 else np.full_like(ll0, -np.inf)]
    S_max = settlement.max
    post_s = {}
    for k, c in zip(sup, cols):
        alpha = N * A[:, 3 + c, 3 + c][None, :]                                      # (1, J)
        eta = N * (b[:, 3 + c][None, :] - theta @ A[:, :3, 3 + c].T)                  # (S, J)
        mu = eta / alpha
        rs = np.sqrt(alpha)
        lint = (eta**2 / (2 * alpha) + 0.5 * np.log(2 * np.pi / alpha)
                + log_ndtr_diff(-mu * rs, (S_max - mu) * rs) - np.log(S_max))
        p_k = (1 - settlement.p_none) / len(sup) if sup else 0.0
        logs.append((np.log(p_k) if p_k > 0 else -np.inf) + ll0 + lint)
        post_s[k] = (mu, 1.0 / rs)
    L = np.stack(logs)                                                                # (M, S, J)
    top = np.max(L)
    if not np.isfinite(top):
        raise ValueError("the likelihood vanishes for every state of the prior (check the passes and the tables)")
    w = np.exp(L - top)
    total = w.sum()
    log_evidence = float(top + np.log(total) - np.log(L.shape[1] * L.shape[2]))
    w /= total

    # marginals
    n_lv, n_d = states["level"].shape
    w_state = w.sum(axis=(0, 2)).reshape(n_lv, n_d)
    per = n_d // len(maps)
    hyp = {name: float(w_state[:, i * per:(i + 1) * per].sum()) for i, name in enumerate(maps)}
    prestress = Posterior(levels, _density(levels, w_state.sum(axis=1)), N)
    camber = _camber_marginal(states["kappa"], w_state, levels, N)
    vehicle = VehiclePosterior(tables.cars, w.sum(axis=(0, 1)))
    settle = _settlement_marginal(w, sup, post_s, S_max, settlement.p_none)

    # fit check at the best state
    m_, s_, j_ = np.unravel_index(np.argmax(L), L.shape)
    pred = Gt[j_] @ theta[s_]
    if m_ > 0:
        mu_k, _ = post_s[sup[m_ - 1]]
        pred = pred + U[j_][:, cols[m_ - 1]] * float(np.clip(mu_k[s_, j_], 0.0, S_max))
    d = ybar - pred
    chi2 = N * d @ W_y @ d + n_eff_z * dz[j_] @ W_z @ dz[j_]
    chi2 += np.einsum("ni,ik,nk->", Y - ybar, W_y, Y - ybar) + np.einsum("ni,ik,nk->", Z - zbar, W_z, Z - zbar)
    n_feat = tables.K + Z.shape[1]
    n_free = 3 + (1 if m_ > 0 else 0) + sum(n > 1 for n in _prior_nodes(tables))
    dof = int(max(1, n_feat - n_free) + (N - 1) * n_feat)
    pvalue = float(stats.chi2.sf(chi2, dof))
    settings = dict(tables.settings, hypothesis=hypothesis or list(maps), priors=repr(priors), settlement=repr(settlement),
                    noise_std=sigma, levels=[float(levels[0]), float(levels[-1]), int(levels.size)])
    post = DriveByPosterior(camber, prestress, settle, vehicle, pvalue, float(chi2), dof, sigma, log_evidence, N,
                            hyp, settings)
    if post.flagged:
        warnings.warn(f"fit check: p = {pvalue:.2g} < 0.01 (chi^2 = {chi2:.0f} on {dof} dof): the passes are unlike "
                      f"anything the model makes -- check the road class, the vehicle prior, the noise and the "
                      f"speed before reading the posterior", FitWarning, stacklevel=2)
    return post


def noise_std_of(p: PassRecord) -> float:
    """Sensor-noise estimate (m/s^2) of one pass: :func:`~bvi_lib.studies.drive_by.features.noise_std` of both parts."""
    check_instance("p", p, PassRecord)
    return noise_std(np.concatenate([np.asarray(p.approach, float), np.asarray(p.bridge, float)]))


def _prior_nodes(tables: ProfileTables) -> tuple:
    cars = tables.cars
    return tuple(len({getattr(c, name) for c in cars}) for name in ("mv", "kv", "cv"))


def _density(grid, mass) -> np.ndarray:
    """Density on `grid` whose trapezoid weights carry `mass` (mass per node)."""
    w = np.gradient(grid) if grid.size > 1 else np.ones(1)
    dens = mass / w
    return dens / np.trapezoid(dens, grid)


def _camber_marginal(kappa, w_state, levels, n_passes, step: float = 0.5) -> Posterior:
    """Camber-level density on a grid of `step` %.

    Each draw's states form a curve kappa_d(level), increasing for the usual maps: its mass per
    level is a density in kappa of ``w / (dlevel dkappa/dlevel)``, interpolated linearly onto the
    grid and summed over the draws (smooth even when the posterior spans few grid levels).  A
    draw whose curve is not increasing is assigned cloud-in-cell instead."""
    hi = max(float(kappa.max()), 1.0)
    grid = np.arange(0.0, hi + 2 * step, step)
    dens = np.zeros(grid.size)
    dl = np.gradient(levels)
    for d in range(kappa.shape[1]):
        k, w = kappa[:, d], w_state[:, d]
        if not np.any(w > 0):
            continue
        dk = np.gradient(k, levels)
        if np.all(np.diff(k) > 0) and np.all(dk > 0):
            dens += np.interp(grid, k, w / (dl * dk), left=0.0, right=0.0)
        else:
            pos = np.clip(k / step, 0, grid.size - 1.000001)
            i0 = np.floor(pos).astype(int)
            frac = pos - i0
            mass = np.zeros(grid.size)
            np.add.at(mass, i0, w * (1 - frac))
            np.add.at(mass, i0 + 1, w * frac)
            dens += mass / step
    return Posterior(grid, dens / np.trapezoid(dens, grid), n_passes)


def _settlement_marginal(w, sup, post_s, S_max, p_none) -> SettlementPosterior:
    grid = np.linspace(0.0, S_max, 201)
    dens = {}
    p_sup = {}
    for i, k in enumerate(sup):
        wk = w[i + 1]
        p_sup[k] = float(wk.sum())
        mu, sd = post_s[k]
        sd = np.broadcast_to(sd, mu.shape)
        top = np.argsort(wk.ravel())[-4000:]                   # the components that carry the mass
        m_, s_, ww = mu.ravel()[top], sd.ravel()[top], wk.ravel()[top]
        if p_sup[k] <= 0 or ww.sum() <= 0:
            dens[k] = np.full(grid.size, 1.0 / (S_max * 1e3))
            continue
        z = (grid[None, :] - m_[:, None]) / s_[:, None]
        norm = np.exp(log_ndtr_diff(-m_ / s_, (S_max - m_) / s_))
        pdf = np.exp(-0.5 * z**2) / (np.sqrt(2 * np.pi) * s_[:, None] * np.maximum(norm[:, None], 1e-300))
        d = (ww[:, None] * pdf).sum(axis=0)
        dens[k] = d / np.trapezoid(d, grid * 1e3)
    return SettlementPosterior(float(w[0].sum()) if p_none > 0 else 0.0, p_sup, grid * 1e3, dens)


# --- convenience: tables and posterior in one call -----------------------------------------

def profile_posterior(passes, vehicle, setup, bridge_of, reference: Bridge | None = None,
                      priors: BridgePriors | None = None, settlement: SettlementPrior | None = None, levels=None,
                      noise_std: float | None = None, n_road: int = 16, seed: int = 0, cache_dir=None,
                      progress=None, hypothesis: str = "") -> DriveByPosterior:
    """:func:`drive_by_posterior` with its tables (:func:`bvi_lib.studies.drive_by.tables.profile_tables`) made or loaded.

    Parameters
    ----------
    passes : list of PassRecord or (approach, bridge) pairs
    vehicle : QuarterCar (known) or VehiclePrior (ranges)
    setup : PassSetup
        How the passes were recorded (speed, dt, approach) and the road class.
    bridge_of : callable level (%) -> Bridge
        The stiffness hypothesis.
    reference : Bridge, optional
        Unit of the camber level (default ``bridge_of(100)``).
    n_road, seed, cache_dir, progress
        The tables.
    Other parameters as :func:`drive_by_posterior`.
    """
    reference = bridge_of(100.0) if reference is None else reference
    tab = profile_tables(reference, vehicle, setup, n_road=n_road, seed=seed, cache_dir=cache_dir, progress=progress)
    return drive_by_posterior(passes, tab, bridge_of, reference, priors, settlement, levels, noise_std, hypothesis)


def settlement_posterior(passes, vehicle, setup, bridge_of, **kw) -> SettlementPosterior:
    """The settlement part of :func:`profile_posterior` (same parameters): P(no settlement), P(support k),
    and each support's settlement (mm), jointly with the camber level."""
    return profile_posterior(passes, vehicle, setup, bridge_of, **kw).settlement


def hypothesis_probabilities(passes, tables: ProfileTables, maps: dict, reference: Bridge, **kw) -> dict:
    """Posterior probabilities of stiffness hypotheses ``{name: bridge_of}`` (equal prior odds, same tables
    and priors): :attr:`DriveByPosterior.hypotheses` of the posterior averaged over them."""
    if not isinstance(maps, dict) or len(maps) < 2:
        raise TypeError("maps must be a dict of at least two {name: bridge_of} hypotheses")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return drive_by_posterior(passes, tables, maps, reference, **kw).hypotheses


__all__ = ["LEVELS", "FitWarning", "SpeedWarning", "BridgePriors", "SettlementPrior", "SettlementPosterior", "VehiclePosterior",
           "DriveByPosterior", "camber_level", "profile_coefficients", "prior_states", "road_covariance", "approach_model", "drive_by_posterior",
           "noise_std_of", "profile_posterior", "settlement_posterior", "hypothesis_probabilities"]
