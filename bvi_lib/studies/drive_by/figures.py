"""Figures of the drive-by identification notebook, drawn from computed results
(no simulation here): the Yang-Lin-Yau verification, where the information
lies, posteriors, calibration, the detectability budget and model error.

Every function returns the figure; units on every axis (%, Hz, m/s^2).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...infra.checks import check_array, check_instance, check_int, check_mapping, check_real

HYP_STYLE = {"effective": {"color": "C0", "label": "effective rigidity (thesis, Eq. 4.17)"},
             "geometric": {"color": "C3", "label": "gross rigidity + geometric stiffness"}}


def fig_yang(t, simulated, closed, f, A_sim, A_closed, lines):
    """Contact-point deflection of a light car against Yang, Lin & Yau (2004), and its spectrum.

    `lines`: {label: frequency Hz} marked on the spectrum."""
    t = check_array("t [s]", t)
    check_mapping("lines", lines)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.6))
    a1.plot(t, 1e6 * simulated, "k-", lw=2.2, label="bvi_lib (Newmark, 1 mode)")
    a1.plot(t, 1e6 * closed, "C1--", lw=1.4, label="closed form (YLY 2004)")
    a1.set(xlabel="time [s]", ylabel="deflection under the wheel [µm]", title="contact point, smooth road")
    a1.legend(fontsize=8)
    a2.plot(f, A_sim, "k-", lw=2.0, label="bvi_lib, recovered from the body")
    a2.plot(f, A_closed, "C1--", lw=1.4, label="closed form")
    for i, (name, fr) in enumerate(lines.items()):
        a2.axvline(fr, color=f"C{i + 2}", lw=0.9, ls=":", label=f"{name} = {fr:.2f} Hz")
    a2.set(xlabel="frequency [Hz]", ylabel="contact acceleration amplitude [m/s$^2$]", xlim=(0, 2.5 * max(lines.values())),
           title="spectrum of the contact acceleration")
    a2.legend(fontsize=7)
    for a in (a1, a2):
        a.grid(True)
    return fig


def fig_approach(demo):
    """Body acceleration of a damped car entering from rest vs from an approach, and the entry velocities."""
    check_mapping("demo", demo, ("t", "a_rest", "a_steady", "v_entry_rest", "v_entry_steady"))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.4), gridspec_kw={"width_ratios": [2, 1]})
    n = min(demo["t"].size, demo["a_steady"].size)
    a1.plot(demo["t"][:n], demo["a_rest"][:n], color="0.5", lw=1.0, label="enters at rest (thesis)")
    a1.plot(demo["t"][:n], demo["a_steady"][:n], "k-", lw=1.2, label="enters from a 60 m approach")
    a1.set(xlabel="time on the bridge [s]", ylabel="body acceleration [m/s$^2$]", title="one road realization")
    a1.legend(fontsize=8)
    a2.hist(demo["v_entry_steady"], bins=12, color="C0", alpha=0.8, label="from the approach")
    a2.axvline(0.0, color="0.4", lw=2, label="at rest")
    a2.set(xlabel="body velocity at the entry [m/s]", ylabel="roads", title=f"{demo['v_entry_steady'].size} roads")
    a2.legend(fontsize=8)
    for a in (a1, a2):
        a.grid(True, alpha=0.5)
    return fig


def fig_information(info):
    """Information per spectral line: |d mu / d level| / sigma (1/%), per hypothesis and camber setting.

    `info`: {(hypothesis, "with camber" | "no camber"): (f, s)}."""
    check_mapping("info", info)
    fig, ax = plt.subplots(figsize=(9.5, 3.6))
    for (h, cam), (f, s) in info.items():
        ax.semilogy(f, s, color=HYP_STYLE[h]["color"], ls="-" if cam == "with camber" else ":",
                    marker="o" if cam == "with camber" else ".", ms=3, lw=1.4, label=f"{h}, {cam}")
    ax.set(xlabel="frequency of the spectral line [Hz]",
           ylabel="sensitivity / scatter [1/%]", title="where a pass carries information on the prestress level")
    ax.grid(True, which="both", alpha=0.5)
    ax.legend(fontsize=8)
    return fig


def fig_posteriors(posts, truth):
    """Posteriors for several numbers of passes under each hypothesis; `posts`: {hypothesis: {n: Posterior}}."""
    check_real("truth [%]", truth)
    check_mapping("posts", posts)
    fig, axes = plt.subplots(1, len(posts), figsize=(11, 3.6), sharey=True)
    for ax, (h, by_n) in zip(np.atleast_1d(axes), posts.items()):
        for i, (n, p) in enumerate(sorted(by_n.items())):
            lo, hi = p.interval(0.95)
            ax.plot(p.levels, p.density, color=plt.cm.viridis(i / max(1, len(by_n) - 1)), lw=1.8,
                    label=f"{n} pass{'es' if n > 1 else ''}: {p.mean:.0f} % [{lo:.0f}, {hi:.0f}]")
        ax.axvline(truth, color="k", ls="--", lw=1.2, label=f"truth {truth:g} %")
        ax.set(xlabel="prestress level [% of practical]", title=f"data and estimator: {h}")
        ax.grid(True)
        ax.legend(fontsize=7)
    np.atleast_1d(axes)[0].set_ylabel("posterior density [1/%]")
    return fig


def fig_calibration(cals, bins: int = 10):
    """Rank histograms (posterior quantile of the truth) and coverage against passes; `cals`: {hypothesis: Calibration}."""
    check_int("bins", bins, 1)
    check_mapping("cals", cals)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.6))
    width = 1.0 / bins
    for i, (h, cal) in enumerate(cals.items()):
        counts = cal.rank_histogram(bins)
        x = (np.arange(bins) + 0.5) * width + (i - (len(cals) - 1) / 2) * 0.4 * width
        a1.bar(x, counts, width=0.38 * width, color=HYP_STYLE[h]["color"], label=f"{h} ({cal.truths.size} truths)")
        cov = [cal.coverage(int(n)) for n in cal.n_passes]
        a2.plot(cal.n_passes, 100 * np.array(cov), "o-", color=HYP_STYLE[h]["color"], label=h)
    n = next(iter(cals.values())).truths.size
    a1.axhline(n / bins, color="k", lw=1.0, ls="--", label="uniform (calibrated)")
    a1.set(xlabel="posterior quantile of the truth", ylabel="truths", title="simulation-based calibration")
    a2.axhspan(90, 98, color="0.85", label="accepted 90-98 %")
    a2.axhline(95, color="k", lw=1.0, ls="--")
    a2.set(xscale="log", xlabel="passes", ylabel="truths inside the 95 % interval [%]", ylim=(50, 100),
           title="coverage of the 95 % credible interval")
    for a in (a1, a2):
        a.grid(True, alpha=0.5)
        a.legend(fontsize=8)
    return fig


def fig_budget(frame):
    """Median 95 % interval width per factor (one panel per factor), both hypotheses."""
    import pandas as pd                    # here: the panel (HYP_STYLE) does not need pandas

    check_instance("frame", frame, pd.DataFrame, "(from budget)")
    factors = list(dict.fromkeys(frame.index.get_level_values("factor")))
    fig, axes = plt.subplots(1, len(factors), figsize=(3.0 * len(factors), 3.4), sharey=True)
    for ax, fac in zip(np.atleast_1d(axes), factors):
        for h in dict.fromkeys(frame.index.get_level_values("hypothesis")):
            sub = frame.xs((h, fac), level=("hypothesis", "factor"))
            vals = list(sub.index)
            ax.plot(vals, sub["median width [%]"], "o-", color=HYP_STYLE[h]["color"], label=h)
        ax.set(xlabel=fac, title=fac.split(" [")[0].split(" (")[0])
        ax.grid(True, alpha=0.5)
    axes = np.atleast_1d(axes)
    axes[0].set_ylabel("median 95 % interval width [%]")
    axes[0].legend(fontsize=8)
    return fig


def fig_model_error(cals):
    """Posterior mean and 95 % interval against the truth; `cals`: {(data, estimator): Calibration}."""
    check_mapping("cals", cals)
    fig, axes = plt.subplots(1, len(cals), figsize=(3.2 * len(cals), 3.4), sharey=True)
    for ax, ((data, est), cal) in zip(np.atleast_1d(axes), cals.items()):
        o = np.argsort(cal.truths)
        t, m, lo, hi = cal.truths[o], cal.means[o, -1], cal.lows[o, -1], cal.highs[o, -1]
        inside = (lo <= t) & (t <= hi)
        ax.fill_between(t, lo, hi, color=HYP_STYLE[est]["color"], alpha=0.25, lw=0, label="95 % interval")
        ax.plot(t[inside], m[inside], ".", color=HYP_STYLE[est]["color"], ms=3, label="mean, truth inside")
        ax.plot(t[~inside], m[~inside], "x", color="k", ms=4, label="mean, truth outside")
        ax.plot([0, 140], [0, 140], "k--", lw=0.8)
        ax.set(xlabel="true level [%]", title=f"data {data}\nestimator {est}: {100 * cal.coverage():.0f} % covered",
               xlim=(0, 140), ylim=(0, 140))
        ax.title.set_fontsize(9)
        ax.grid(True, alpha=0.5)
    axes = np.atleast_1d(axes)
    axes[0].set_ylabel("estimated level [%]")
    axes[0].legend(fontsize=7, loc="upper left")
    return fig
