"""Marginals of the drive-by posterior (:func:`bvi_lib.studies.drive_by.posterior.drive_by_posterior`):
the prestress-level density on its grid, the camber level (%, of the design camber) from each prior
draw's curve kappa(level), and the settlement (m in, mm out; downward positive, as in the thesis).
"""
from __future__ import annotations

import numpy as np

from ...analysis.identify import Posterior
from .profile_likelihood import log_ndtr_diff
from .results import SettlementPosterior


def density_on(grid, mass) -> np.ndarray:
    """Density on `grid` whose trapezoid weights carry `mass` (mass per node)."""
    w = np.gradient(grid) if grid.size > 1 else np.ones(1)
    dens = mass / w
    return dens / np.trapezoid(dens, grid)


def camber_marginal(kappa, w_state, levels, n_passes, step: float = 0.5) -> Posterior:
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


def settlement_marginal(w, sup, post_s, S_max, p_none) -> SettlementPosterior:
    """The settlement marginal: P(no settlement), P(support k) and the density of each support's
    settlement (mm) from the posterior weights `w` and the per-support Gaussian terms `post_s` truncated
    to 0..`S_max` m."""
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
