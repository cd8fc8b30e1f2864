"""The thesis's figures of Chapter 3 (foundation settlement: deflections, settlement cases, impact factors, roughness and its spectra).

Each function reads results a notebook computed and returns a new ``matplotlib.figure.Figure``
(conventions in :mod:`.figures`).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...infra.plotting import legends
from .figure_style import CASE_STYLE, CASE_MARK, CLASS_STYLE, ACC, FRONT, class_name


def fig_3_5(x, w_modal, w_exact):
    """Fig. 3.5: deflection under self-weight, Eq. (3.11) against beam theory (m, shape (n_x,))."""
    fig, ax = plt.subplots(figsize=(7.5, 3.0))
    ax.plot(x, 1e3 * w_modal, "k:", lw=2.2, label="proposed method, Eq. (3.11), 10 modes")
    ax.plot(x, 1e3 * w_exact, "r-", lw=1, label="theoretical (beam theory)")
    ax.set(xlabel="x [m]", ylabel="deflection [mm] (up +)", title="Fig. 3.5: deflection under self-weight")
    ax.legend(loc="upper center")
    return fig


def fig_3_6(t, fe_ref, modal: dict, w0):
    """Fig. 3.6 (c)-(d): harmonic point load, modal superposition against direct FE integration.

    Parameters
    ----------
    t : ndarray, shape (n_t,)
    fe_ref : PointHistory
        :func:`bvi_lib.solve.reference.fe_direct_time_history` at the load point.
    modal : dict {n_modes: (w, a)}
        Modal displacement (m) and acceleration (m/s^2) histories.
    w0 : float
        Initial deflection at the point (m), added for the absolute displacement.
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4))
    n = min(modal)
    axes[0].plot(t, 1e3 * (fe_ref.w + w0), "r-", lw=1, label="full FE, direct integration")
    axes[0].plot(t, 1e3 * (modal[n][0] + w0), "k:", lw=2, label=f"current study, {n} modes")
    axes[1].plot(t, fe_ref.a, "r-", lw=1, label="full FE, direct integration")
    axes[1].plot(t, modal[n][1], "k:", lw=2, label=f"current study, {n} modes")
    axes[0].set(xlabel="t [s]", ylabel="absolute displacement at 9 m [mm]", title="Fig. 3.6 (c): displacement")
    axes[1].set(xlabel="t [s]", ylabel="acceleration at 9 m [m/s$^2$]", title="Fig. 3.6 (d): acceleration")
    legends(axes)
    return fig


def fig_3_7(x, shapes: dict):
    """Fig. 3.7: settled shapes (m, shape (n_x,)) of the "Left" and "Center" cases."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 2.8))
    for ax, m in zip(axes, ("Left", "Center")):
        ax.plot(x, 1e3 * shapes[m], "k-")
        ax.set(xlabel="x [m]", ylabel="w$_{o,s}$ [mm] (up +)", title=f"Fig. 3.7: {m.lower()} support settled")
    return fig


def fig_3_8(base: dict, speed: float):
    """Fig. 3.8: responses of the three settlement cases; `base` {case: Chapter3Crossing with histories}."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.2))
    for m, r in base.items():
        axes[0, 0].plot(r.t, 1e3 * r.wA, CASE_STYLE[m], label=m)
        axes[0, 1].plot(r.t, 1e3 * r.wB, CASE_STYLE[m], label=m)
        axes[1, 0].plot(r.x_front, r.F_front / 1e4, CASE_STYLE[m], label=m)
        axes[1, 1].plot(r.t, r.a, CASE_STYLE[m], label=m)
    axes[0, 0].set(xlabel="t [s]", ylabel="w at A [mm]", title="(a) Point A (9 m)")
    axes[0, 1].set(xlabel="t [s]", ylabel="w at B [mm]", title="(b) Point B (27 m)")
    axes[1, 0].set(xlabel=FRONT, ylabel="front tire force [1e4 N]", title="(c) front tire force")
    axes[1, 1].set(xlabel="t [s]", ylabel=ACC, title="(d) vehicle acceleration")
    legends(axes)
    fig.suptitle(f"Fig. 3.8: settlement cases at {speed:g} m/s")
    return fig


def impact_factor_distribution(crossings: dict, title: str):
    """Impact factor along the bridge for each settlement case (Figs. 3.9, 3.18)."""
    fig, ax = plt.subplots(figsize=(7.5, 3.2))
    for m, r in crossings.items():
        ax.plot(r.x_if, r.IF_x, CASE_MARK[m], mfc="none", ms=4, label=m)
    ax.set(xlabel="x [m]", ylabel="impact factor [%]", title=title)
    ax.legend()
    return fig


def fig_3_10(runs: dict, x_A: float):
    """Fig. 3.10: time-step convergence; `runs` {dt: SimulationResult}."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.2))
    for (h, r), st in zip(runs.items(), (":", "-", "--")):
        lab = f"dt = {h:g} s"
        axes[0, 0].plot(r.time, 1e3 * r.bridge_displacement(x_A), st, label=lab)
        axes[0, 1].plot(r.positions[:, 0], r.contact_forces[:, 0] / 1e4, st, label=lab)
        axes[1, 0].plot(r.positions[:, 0], r.contact_forces[:, 1] / 1e4, st, label=lab)
        axes[1, 1].plot(r.time, r.vehicle_acceleration, st, label=lab)
    axes[0, 0].set(xlabel="t [s]", ylabel="w at A [mm]", title="(a) Point A")
    axes[0, 1].set(xlabel=FRONT, ylabel="front tire force [1e4 N]", title="(b) front tire force")
    axes[1, 0].set(xlabel=FRONT, ylabel="rear tire force [1e4 N]", title="(c) rear tire force")
    axes[1, 1].set(xlabel="t [s]", ylabel=ACC, title="(d) vehicle acceleration")
    legends(axes)
    fig.suptitle("Fig. 3.10: time-step convergence, left support settled")
    return fig


def fig_3_11(speed_study, history_speeds=(20.0, 30.0)):
    """Fig. 3.11: vehicle speed; sweep over ``settlement_case``, ``v`` of Chapter3Crossing."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.2))
    speeds = speed_study.values("v")
    for m in speed_study.values("settlement_case"):
        rs = [speed_study.result(settlement_case=m, v=v) for v in speeds]
        axes[0, 0].plot(speeds, [r.IF_A for r in rs], CASE_MARK[m], mfc="none", label=m)
        axes[0, 1].plot(speeds, [r.IF_B for r in rs], CASE_MARK[m], mfc="none", label=m)
        for ax, v in zip(axes[1], history_speeds):
            r = speed_study.result(settlement_case=m, v=v)
            ax.plot(r.x_front, r.F_front / 1e4, CASE_STYLE[m], label=m)
    axes[0, 0].set(xlabel="speed [m/s]", ylabel="impact factor at A [%]", title="(a) Point A")
    axes[0, 1].set(xlabel="speed [m/s]", ylabel="impact factor at B [%]", title="(b) Point B")
    for ax, v, tag in zip(axes[1], history_speeds, "cd"):
        ax.set(xlabel=FRONT, ylabel="front tire force [1e4 N]", title=f"({tag}) {v:g} m/s")
    legends(axes)
    fig.suptitle("Fig. 3.11: vehicle speed")
    return fig


def road_profiles(x, profiles: dict, title: str):
    """Road profiles r(x) (m) by class (Figs. 3.12, 4.27); `profiles` {class: RoadProfile}."""
    fig, ax = plt.subplots(figsize=(7.5, 3.0))
    for c, road in profiles.items():
        ax.plot(x, 1e3 * road(x), CLASS_STYLE[c], label=class_name(c))
    ax.set(xlabel="x [m]", ylabel="r(x) [mm]", title=title)
    ax.legend()
    return fig


def fig_3_13(rough, road_seed: int):
    """Fig. 3.13: impact factors by road class, one realization; sweep over ``road_class``,
    ``settlement_case``, ``v``."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.2))
    classes = rough.values("road_class")
    for j, v in enumerate(rough.values("v")[:2]):
        for i, key in enumerate(("IF_A", "IF_B")):
            ax = axes[j, i]
            for m in rough.values("settlement_case"):
                ax.plot(range(len(classes)), [getattr(rough.result(road_class=c, settlement_case=m, v=v), key) for c in classes],
                        CASE_MARK[m], mfc="none", label=m)
            ax.set_xticks(range(len(classes)), classes)
            ax.set(xlabel="road class", ylabel="impact factor [%]", title=f"{v:g} m/s, Point {key[-1]}")
    legends(axes)
    fig.suptitle(f"Fig. 3.13: impact factors, single realization (seed {road_seed})")
    return fig


def fig_3_14(spectra: dict):
    """Fig. 3.14: spectra of the traversed profiles; `spectra` {speed: ((f, A) settlement, (f, A) class C)}."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.2))
    for (v, pair), st in zip(spectra.items(), (":", "-")):
        for ax, (f, A) in zip(axes, pair):
            ax.plot(f, 1e3 * A, st, marker="o", ms=3, label=f"{v:g} m/s")
    for ax, ttl in zip(axes, ("(a) left settlement profile", "(b) Class C profile")):
        ax.set(xlim=(0, 12), xlabel="frequency [Hz]", ylabel="amplitude [mm]", title=ttl)
    legends(axes)
    fig.suptitle("Fig. 3.14: spectra of the traversed profiles")
    return fig


def displacement_spectra(rough, pairs, fig_no: int, subtitle: str):
    """Figs. 3.15-3.16: spectra of the dynamic displacement at A and B.

    Parameters
    ----------
    rough : SweepResult
        Over ``road_class``, ``settlement_case``, ``v`` of Chapter3Crossing with histories.
    pairs : list of (settlement_case, road_class)
        The curves of each panel.
    """
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.2))
    by_case = len({m for m, _ in pairs}) > 1
    for j, v in enumerate(rough.values("v")[:2]):
        for i, key in enumerate(("wA", "wB")):
            ax = axes[j, i]
            for m, c in pairs:
                f, A = rough.result(road_class=c, settlement_case=m, v=v).spectrum(key)
                ax.plot(f, 1e3 * A, CASE_STYLE[m] if by_case else CLASS_STYLE[c], label=m if by_case else class_name(c))
            ax.set(xlim=(0, 15), xlabel="frequency [Hz]", ylabel="amplitude [mm]", title=f"Point {key[1]}, {v:g} m/s")
    legends(axes)
    fig.suptitle(f"Fig. 3.{fig_no}: spectra of the dynamic displacement, {subtitle}")
    return fig


def fig_3_17(rough, pairs=((30.0, "A"), (40.0, "C"))):
    """Fig. 3.17: front tire forces with and without settlement and roughness, and the settlement effect."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.2))
    get = lambda c, m, v: rough.result(road_class=c, settlement_case=m, v=v)   # noqa: E731
    for j, (v, c) in enumerate(pairs):
        cases = {"No-S": get("S", "No", v), "Left-S": get("S", "Left", v), f"No-{c}": get(c, "No", v), f"Left-{c}": get(c, "Left", v)}
        for (name, r), st in zip(cases.items(), (":", "-", "--", "-.")):
            axes[j, 0].plot(r.x_front, r.F_front / 1e4, st, label=name)
        x = cases["No-S"].x_front
        axes[j, 1].plot(x, (cases["Left-S"].F_front - cases["No-S"].F_front) / 1e4, ":", label="T(Left-S) - T(No-S)")
        axes[j, 1].plot(x, (cases[f"Left-{c}"].F_front - cases[f"No-{c}"].F_front) / 1e4, "-", label=f"T(Left-{c}) - T(No-{c})")
        axes[j, 0].set(xlabel=FRONT, ylabel="front tire force [1e4 N]", title=f"{v:g} m/s")
        axes[j, 1].set(xlabel=FRONT, ylabel="difference [1e4 N]", title=f"{v:g} m/s, settlement effect")
    legends(axes)
    fig.suptitle("Fig. 3.17: front tire forces")
    return fig


def fig_3_13_monte_carlo(mc, rough, road_seed: int):
    """Fig. 3.13 over road realizations: median and 5-95 % band of
    :class:`~.studies.RoughnessMonteCarlo`, with the single realization of `rough`."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.4))
    classes = ["S"] + list(mc.classes)
    for si, v in enumerate(list(mc.speeds)[:2]):
        for i, key in enumerate(("IF_A", "IF_B")):
            ax = axes[si, i]
            for mi, m in enumerate(mc.settlement_cases):
                s = getattr(mc, key)[:, mi, si, :]
                smooth = getattr(rough.result(road_class="S", settlement_case=m, v=v), key)
                lo, med, hi = ([smooth] + list(np.percentile(s, q, axis=1)) for q in (5, 50, 95))
                ax.fill_between(range(len(classes)), lo, hi, alpha=0.15, color=f"C{mi}")
                ax.plot(range(len(classes)), med, CASE_STYLE[m], color=f"C{mi}", label=f"{m}: median, 5-95 %")
                ax.plot(range(len(classes)), [getattr(rough.result(road_class=c, settlement_case=m, v=v), key) for c in classes],
                        "o", color=f"C{mi}", mfc="none", label=f"{m}: seed {road_seed}")
            ax.set_xticks(range(len(classes)), classes)
            ax.set(xlabel="road class", ylabel="impact factor [%]", title=f"{v:g} m/s, Point {key[-1]}")
    legends(axes, fontsize=6, ncol=2)
    fig.suptitle(f"Fig. 3.13 over {mc.n_seeds} road realizations")
    return fig
