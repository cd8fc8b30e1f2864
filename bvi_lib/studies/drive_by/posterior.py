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
from dataclasses import dataclass

import numpy as np
from scipy import stats

from ...model.bridge import Bridge
from ...infra.checks import check_instance, check_real
from ...analysis.identify import Posterior, settings_of
from .features import approach_lines, band_log_power, profile_features, profile_noise_covariance
from .profile_likelihood import (SpeedWarning, approach_model, checked_passes, hartlap_factor,  # noqa: F401
                                 log_ndtr_diff, noise_std_of, road_covariance)
from .tables import ProfileTables, profile_tables
# the priors and the results are modules of their own; their names stay reachable from here
from .priors import BridgePriors, SettlementPrior, camber_level, profile_coefficients, prior_states  # noqa: F401
from .results import DriveByPosterior, SettlementPosterior, VehiclePosterior  # noqa: F401
from .marginals import camber_marginal, density_on, settlement_marginal

#: The prior's level grid (% of the practical prestress).
LEVELS = np.arange(0.0, 140.0 + 1e-9, 1.0)


class FitWarning(UserWarning):
    """The passes are unlike what the model makes (fit_pvalue < 0.01)."""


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
    maps, passes, priors, settlement, levels, reference = _checked(passes, tables, bridge_of, reference, priors,
                                                                   settlement, levels, hypothesis)
    N = len(passes)
    sigma = (float(np.median([noise_std_of(p) for p in passes])) if noise_std is None
             else check_real("noise_std [m/s^2]", noise_std, 0.0, 100.0))
    m = _state_terms(tables, passes, sigma, maps, reference, levels, priors)
    L, post_s, sup, cols = _settlement_terms(tables, settlement, m, N)
    w, log_evidence = _normalised(L)
    n_lv, n_d = m["states"]["level"].shape
    w_state = w.sum(axis=(0, 2)).reshape(n_lv, n_d)
    per = n_d // len(maps)
    hyp = {name: float(w_state[:, i * per:(i + 1) * per].sum()) for i, name in enumerate(maps)}
    prestress = Posterior(levels, density_on(levels, w_state.sum(axis=1)), N)
    camber = camber_marginal(m["states"]["kappa"], w_state, levels, N)
    vehicle = VehiclePosterior(tables.cars, w.sum(axis=(0, 1)))
    settle = settlement_marginal(w, sup, post_s, settlement.max, settlement.p_none)
    chi2, dof, pvalue = _fit_check(tables, m, L, post_s, sup, cols, settlement.max, N)
    settings = dict(tables.settings, hypothesis=hypothesis or list(maps), priors=repr(priors), settlement=repr(settlement),
                    noise_std=sigma, levels=[float(levels[0]), float(levels[-1]), int(levels.size)])
    post = DriveByPosterior(camber, prestress, settle, vehicle, pvalue, float(chi2), dof, sigma, log_evidence, N,
                            hyp, settings)
    if post.flagged:
        warnings.warn(f"fit check: p = {pvalue:.2g} < 0.01 (chi^2 = {chi2:.0f} on {dof} dof): the passes are unlike "
                      f"anything the model makes -- check the road class, the vehicle prior, the noise and the "
                      f"speed before reading the posterior", FitWarning, stacklevel=2)
    return post


def _normalised(L) -> tuple:
    """Posterior weights ``exp(L)`` normalised to 1, and the log evidence (the mean likelihood over the
    equally weighted prior states and cars: ``L.shape[1] * L.shape[2]`` of them)."""
    top = np.max(L)
    if not np.isfinite(top):
        raise ValueError("the likelihood vanishes for every state of the prior (check the passes and the tables)")
    w = np.exp(L - top)
    total = w.sum()
    return w / total, float(top + np.log(total) - np.log(L.shape[1] * L.shape[2]))


def _checked(passes, tables, bridge_of, reference, priors, settlement, levels, hypothesis) -> tuple:
    """The inputs of :func:`drive_by_posterior`, checked: maps, passes, priors, settlement, levels, reference."""
    check_instance("tables", tables, ProfileTables)
    maps = dict(bridge_of) if isinstance(bridge_of, dict) else {hypothesis or "hypothesis": bridge_of}
    if not maps or not all(callable(f) for f in maps.values()):
        raise TypeError(f"bridge_of must be a callable level (%) -> Bridge or a dict of them, got "
                        f"{type(bridge_of).__name__}")
    passes = checked_passes(passes, tables)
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
    return maps, passes, priors, settlement, levels, reference


def _state_terms(tables, passes, sigma, maps, reference, levels, priors) -> dict:
    """The data features and the Gaussian terms of every prior state and car (module docstring):
    Y (N, K), Z (N, n_bands), their means, weights W_y, W_z, the approach misfit dz (J, nb), states,
    theta (S, 3), the basis products b (J, C), A (J, C, C) and the log-likelihood ll0 (S, J)."""
    N = len(passes)
    Y = np.array([profile_features(p.bridge, tables.K) for p in passes])             # (N, K)
    Zs = []
    for p in passes:
        f, X, _ = approach_lines(p.approach, tables.dt)
        Zs.append(band_log_power(f, np.abs(X) ** 2, tables.edges))
    Z = np.array(Zs)                                                                  # (N, n_bands)
    ybar, zbar = Y.mean(axis=0), Z.mean(axis=0)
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
    b = np.einsum("jkc,kl,l->jc", G, W_y, ybar)                                       # (J, C)
    A = np.einsum("jkc,kl,jld->jcd", G, W_y, G)                                       # (J, C, C)
    yy = ybar @ W_y @ ybar
    th_b = theta @ b[:, :3].T                                                         # (S, J)
    th_A_th = np.einsum("sc,jcd,sd->sj", theta, A[:, :3, :3], theta)
    ll0 = -0.5 * N * (yy - 2 * th_b + th_A_th) + ll_z[None, :]                       # (S, J)
    return dict(Y=Y, Z=Z, ybar=ybar, zbar=zbar, W_y=W_y, W_z=W_z, n_eff_z=n_eff_z, dz=dz, states=states,
                theta=theta, G=G, b=b, A=A, ll0=ll0)


def _settlement_terms(tables, settlement, m: dict, N: int) -> tuple:
    """Log-weights (M, S, J) of no settlement and of each support's settlement (integrated over its
    uniform prior in closed form), the per-support (mean, sd) of the settlement, the supports and
    their columns in the basis."""
    A, b, theta, ll0 = m["A"], m["b"], m["theta"], m["ll0"]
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
    return np.stack(logs), post_s, sup, cols


def _fit_check(tables, m: dict, L, post_s, sup, cols, S_max: float, N: int) -> tuple:
    """chi^2, its degrees of freedom and p-value of the passes at the best state (module docstring)."""
    m_, s_, j_ = np.unravel_index(np.argmax(L), L.shape)
    G, theta = m["G"], m["theta"]
    pred = G[j_, :, :3] @ theta[s_]
    if m_ > 0:
        mu_k, _ = post_s[sup[m_ - 1]]
        pred = pred + G[j_, :, 3:][:, cols[m_ - 1]] * float(np.clip(mu_k[s_, j_], 0.0, S_max))
    Y, Z, ybar, zbar, W_y, W_z, dz = (m[k] for k in ("Y", "Z", "ybar", "zbar", "W_y", "W_z", "dz"))
    d = ybar - pred
    chi2 = N * d @ W_y @ d + m["n_eff_z"] * dz[j_] @ W_z @ dz[j_]
    chi2 += np.einsum("ni,ik,nk->", Y - ybar, W_y, Y - ybar) + np.einsum("ni,ik,nk->", Z - zbar, W_z, Z - zbar)
    n_feat = tables.K + Z.shape[1]
    n_free = 3 + (1 if m_ > 0 else 0) + sum(n > 1 for n in _prior_nodes(tables))
    dof = int(max(1, n_feat - n_free) + (N - 1) * n_feat)
    return chi2, dof, float(stats.chi2.sf(chi2, dof))


def _prior_nodes(tables: ProfileTables) -> tuple:
    cars = tables.cars
    return tuple(len({getattr(c, name) for c in cars}) for name in ("mv", "kv", "cv"))


# --- convenience: tables and posterior in one call -----------------------------------------

@dataclass(frozen=True)
class ProfileSettings:
    """Settings of :func:`profile_posterior` besides the passes, the car, the setup and the hypothesis.

    Attributes
    ----------
    reference : Bridge, optional
        Unit of the camber level (default ``bridge_of(100)``); the tables are simulated for it.
    priors : BridgePriors, optional
    settlement : SettlementPrior, optional
    levels : array_like, optional
        Prestress grid (%), default 0, 1, ..., 140.
    noise_std : float, optional
        Sensor noise (m/s^2); default: estimated from the records.
    n_road, seed : int
        Road realizations per table node and the tables' root seed
        (:func:`~bvi_lib.studies.drive_by.tables.profile_tables`).
    hypothesis : str
        Label recorded in the settings.
    """

    reference: Bridge | None = None
    priors: BridgePriors | None = None
    settlement: SettlementPrior | None = None
    levels: object = None
    noise_std: float | None = None
    n_road: int = 16
    seed: int = 0
    hypothesis: str = ""


def profile_posterior(passes, vehicle, setup, bridge_of, settings: ProfileSettings | None = None, *,
                      cache_dir=None, progress=None, **legacy) -> DriveByPosterior:
    """:func:`drive_by_posterior` with its tables (:func:`bvi_lib.studies.drive_by.tables.profile_tables`) made or loaded.

    Parameters
    ----------
    passes : list of PassRecord or (approach, bridge) pairs
    vehicle : QuarterCar (known) or VehiclePrior (ranges)
    setup : PassSetup
        How the passes were recorded (speed, dt, approach) and the road class.
    bridge_of : callable level (%) -> Bridge
        The stiffness hypothesis.
    settings : ProfileSettings, optional
        Reference, priors, level grid, noise, the tables' n_road and seed, label.  Its fields may be
        given as keywords instead (``reference=..., n_road=...``, the older form); not both.
    cache_dir, progress
        The tables' disk cache and progress bar.
    """
    if isinstance(settings, Bridge):                           # the older positional form: reference 5th
        legacy = dict(legacy, reference=settings)
        settings = None
    legacy = dict(legacy)
    settings = settings_of("profile_posterior", "settings", settings, ProfileSettings, legacy)
    if legacy:
        valid = [f.name for f in dataclasses.fields(ProfileSettings)]
        raise TypeError(f"profile_posterior got unknown keyword(s) {', '.join(sorted(legacy))}; valid: settings, "
                        f"cache_dir, progress and the fields {', '.join(valid)}")
    st = settings
    reference = bridge_of(100.0) if st.reference is None else st.reference
    tab = profile_tables(reference, vehicle, setup, n_road=st.n_road, seed=st.seed, cache_dir=cache_dir,
                         progress=progress)
    return drive_by_posterior(passes, tab, bridge_of, reference, st.priors, st.settlement, st.levels, st.noise_std,
                              st.hypothesis)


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


__all__ = ["LEVELS", "ProfileSettings", "FitWarning", "SpeedWarning", "BridgePriors", "SettlementPrior", "SettlementPosterior", "VehiclePosterior",
           "DriveByPosterior", "camber_level", "profile_coefficients", "prior_states", "road_covariance", "approach_model", "drive_by_posterior",
           "noise_std_of", "profile_posterior", "settlement_posterior", "hypothesis_probabilities"]
