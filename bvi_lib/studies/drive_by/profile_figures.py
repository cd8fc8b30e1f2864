"""Figures of notebook 05 (the profile posterior), drawn from computed results only.

Every function returns the figure; units on every axis (%, mm, m, m/s^2).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ...infra.checks import check_instance, check_int, check_mapping, check_real
from .features import cosine_basis


def fig_pass(recs_by_level: dict, setup, length: float, K: int):
    """One pass per camber level: the body acceleration on the approach and the bridge (grey), and the
    bridge record's profile features as a curve (the cosines kept, in colour).

    `recs_by_level`: {label: PassRecord}."""
    check_int("K (cosines)", K, 1)
    check_real("length [m]", length, 0.0, lo_open=True)
    check_mapping("recs_by_level", recs_by_level)
    fig, ax = plt.subplots(figsize=(11, 3.8))
    for i, (label, rec) in enumerate(recs_by_level.items()):
        na, nb = rec.approach.size, rec.bridge.size
        x_a = (np.arange(na) - na) * setup.speed * setup.dt
        x_b = np.arange(nb) * setup.speed * setup.dt
        ax.plot(x_a, rec.approach, color="0.75", lw=0.6)
        ax.plot(x_b, rec.bridge, color="0.75", lw=0.6)
        ax.plot(x_b, _lowpass(rec.bridge, K),
                color=f"C{i}", lw=2.2, label=f"{label}: the {K} cosines kept")
    ax.axvspan(-setup.approach_record, 0.0, color="C7", alpha=0.08)
    ax.text(-setup.approach_record + 2, ax.get_ylim()[1] * 0.85, "recorded approach: the car on the road", fontsize=8)
    ax.text(2, ax.get_ylim()[1] * 0.85, "bridge: the car rides camber, sag and settlement", fontsize=8)
    ax.set(xlabel="axle position x [m] (0 = left support)", ylabel="body acceleration [m/s$^2$]",
           title="one pass per camber level (grey: as recorded)")
    ax.legend(fontsize=8, loc="lower left", ncol=3)
    ax.grid(True, alpha=0.4)
    return fig


def _lowpass(a, K: int) -> np.ndarray:
    """The record rebuilt from its first K cosine amplitudes (the inverse of the features' DCT-II)."""
    n = a.size
    B = cosine_basis(n, K)
    c = B @ a
    i = np.arange(n)
    return sum(c[k] * np.cos(np.pi * k * (i + 0.5) / n) for k in range(K))


def fig_unimodal(uni: dict):
    """Camber-level posteriors (10 passes) of truths across the prior, each with its truth."""
    check_mapping("uni", uni)
    fig, ax = plt.subplots(figsize=(11, 3.6))
    for i, (lv, (post, kappa, modes)) in enumerate(uni.items()):
        c = f"C{i % 10}"
        ax.plot(post.levels, post.density, color=c, lw=1.6, label=f"level {lv:g} % ({modes} mode{'s' if modes > 1 else ''})")
        ax.axvline(kappa, color=c, lw=0.8, ls=":")
    ax.set(xlabel="camber level κ [% of the design camber]", ylabel="posterior density [1/%]",
           title="10 passes per truth (dotted: the true camber level)", xlim=(-2, 170))
    ax.legend(fontsize=7, ncol=5, loc="upper center", bbox_to_anchor=(0.5, -0.2))
    ax.grid(True, alpha=0.4)
    return fig


def fig_example(post, kappa_true: float, level_true: float, ridge: dict):
    """The worked example: camber level, prestress level under the priors, and the P-e ridge."""
    check_real("kappa_true [%]", kappa_true)
    check_real("level_true [%]", level_true)
    check_mapping("ridge", ridge, ("levels", "eccentricity", "kappa"))
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(13, 3.8))
    a1.plot(post.camber.levels, post.camber.density, "k-", lw=1.8)
    a1.axvline(kappa_true, color="C3", ls="--", label=f"truth {kappa_true:.1f} %")
    lo, hi = post.camber.interval(0.95)
    a1.axvspan(lo, hi, color="C0", alpha=0.15, label=f"95 %: [{lo:.1f}, {hi:.1f}]")
    a1.set(xlabel="camber level κ [%]", ylabel="density [1/%]", title="what the passes measure",
           xlim=(max(0, lo - 25), hi + 25))
    a2.plot(post.prestress.levels, post.prestress.density, "k-", lw=1.8)
    a2.axvline(level_true, color="C3", ls="--", label=f"truth {level_true:.0f} %")
    lo2, hi2 = post.prestress.interval(0.95)
    a2.axvspan(lo2, hi2, color="C1", alpha=0.15, label=f"95 %: [{lo2:.1f}, {hi2:.1f}]")
    a2.set(xlabel="prestress level [% of practical]", ylabel="density [1/%]",
           title="prestress, through the priors on e, E, self-weight", xlim=(max(0, lo2 - 25), min(140, hi2 + 25)))
    cs = a3.contour(ridge["levels"], ridge["eccentricity"], ridge["kappa"].T, levels=np.arange(20, 200, 20),
                    colors="0.5", linewidths=0.8)
    a3.clabel(cs, fontsize=7, fmt="κ=%g")
    a3.contourf(ridge["levels"], ridge["eccentricity"], ridge["kappa"].T, levels=[lo, hi], colors=["C0"], alpha=0.35)
    a3.axhspan(0.9, 1.1, color="C1", alpha=0.12, label="eccentricity prior")
    a3.plot([level_true], [1.0], "C3*", ms=12, label="truth")
    a3.set(xlabel="prestress level [% of practical]", ylabel="tendon eccentricity [× design]",
           title="the P–e ridge: one camber, many (P, e)")
    for a in (a1, a2, a3):
        a.legend(fontsize=7, loc="upper right")
        a.grid(True, alpha=0.4)
    fig.tight_layout()
    return fig


def fig_robustness(table):
    """Bias with the interval half-width, and coverage / flag rate, per robustness row."""
    check_instance("table", table, pd.DataFrame, "(Robustness.table())")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 0.45 * len(table) + 1.6), sharey=True)
    y = np.arange(len(table))[::-1]
    a1.errorbar(table["bias [points]"], y, xerr=table["half-width [points]"], fmt="ko", capsize=3,
                label="mean error ± median half-width of the 95 % interval")
    a1.axvline(0, color="0.4", lw=0.8)
    a1.set(yticks=y, yticklabels=list(table.index), xlabel="camber level: posterior mean − truth [points]")
    a1.legend(fontsize=7, loc="lower left")
    a2.barh(y + 0.18, table["coverage"], height=0.35, color="C0", label="coverage of the 95 % interval")
    a2.barh(y - 0.18, table["flagged"], height=0.35, color="C3", label="flagged by the fit check (p < 0.01)")
    a2.axvline(0.9, color="C0", ls="--", lw=0.9)
    a2.axvline(0.8, color="C3", ls=":", lw=0.9)
    a2.set(xlabel="fraction of truths", xlim=(0, 1.05))
    a2.legend(fontsize=7, loc="lower right")
    for a in (a1, a2):
        a.grid(True, axis="x", alpha=0.4)
    fig.tight_layout()
    return fig


def fig_detectability(table):
    """Fraction of truths whose centre-support settlement is found (P >= 0.95), per class and speed."""
    check_instance("table", table, pd.DataFrame, "(from settlement_detection)")
    fig, ax = plt.subplots(figsize=(8, 3.6))
    for i, ((cls, v), sub) in enumerate(table.groupby(level=[0, 1])):
        s = sub.reset_index()
        ax.plot(s["settlement [mm]"], s["detected"], "o-", color=f"C{i}", label=f"class {cls}, {v:g} m/s")
    ax.axhline(0.8, color="0.5", ls=":", lw=0.9)
    ax.set(xlabel="settlement of the centre support [mm]", ylabel="found with P ≥ 0.95 [fraction]",
           title="settlement from 10 passes", ylim=(-0.05, 1.05))
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(True, alpha=0.4)
    return fig


def fig_hypotheses(frame):
    """Posterior probability of the true hypothesis against the number of passes."""
    check_instance("frame", frame, pd.DataFrame, "(from hypothesis_separation)")
    fig, ax = plt.subplots(figsize=(8, 3.6))
    for i, ((h, lv), sub) in enumerate(frame.groupby(level=[0, 1])):
        s = sub.reset_index()
        ax.semilogx(s["passes"], s[h], "o-", color=f"C{i}", label=f"truth: {h}, {lv:g} %")
    ax.axhline(1 / 3, color="0.5", ls=":", lw=0.9, label="prior (1/3 each)")
    ax.set(xlabel="passes", ylabel="P(true hypothesis | passes)", ylim=(-0.02, 1.02),
           title="which stiffness hypothesis holds")
    ax.legend(fontsize=7, loc="center right")
    ax.grid(True, alpha=0.4)
    return fig


__all__ = ["fig_pass", "fig_unimodal", "fig_example", "fig_robustness", "fig_detectability", "fig_hypotheses"]
