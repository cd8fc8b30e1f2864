"""The thesis's figures of Chapter 2 (the prestressed bridge: modal vs exact camber, crossings, spans, prestress levels, convoys).

Each function reads results a notebook computed and returns a new ``matplotlib.figure.Figure``
(conventions in :mod:`.figures`).
"""
from __future__ import annotations

import matplotlib.pyplot as plt

from ...infra.plotting import legends
from .figure_style import SPEED_STYLE, SPAN_STYLE, SPAN_MARK, LEVEL_STYLE, ACC, MAX_ACC, FRONT


def fig_2_4(x, w_modal, w_exact, n_modes: int):
    """Fig. 2.4: initial camber, modal sum Eq. (2.10) against beam theory (m arrays, shape (n_x,))."""
    fig, ax = plt.subplots(figsize=(7.5, 3.2))
    ax.plot(x, 1e3 * w_modal, "k-", label=f"present study, Eq. (2.10), {n_modes} modes")
    ax.plot(x, 1e3 * w_exact, "r:", lw=2.2, label="beam theory (exact)")
    ax.set(xlabel="x [m]", ylabel="initial deflection [mm] (up +)", title="Fig. 2.4: initial camber of the Table 2.1 bridge")
    ax.legend(loc="upper center")
    return fig


def fig_2_6_2_8_2_9(verification: dict):
    """Figs. 2.6, 2.8, 2.9: Newmark against the ODE reference.

    Parameters
    ----------
    verification : dict
        ``{name: (SimulationResult, ReferenceRun, L, v)}`` for Ref. [6] and Ref. [21], in that order.
    """
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    (r6, o6, L6, v6), (r21, o21, L21, v21) = verification.values()
    panels = [(r6, o6, L6, v6, "disp", "Fig. 2.6: Ref. [6]", "midspan deflection [mm]"),
              (r21, o21, L21, v21, "disp", "Fig. 2.8: Ref. [21]", "midpoint displacement [mm]"),
              (r21, o21, L21, v21, "acc", "Fig. 2.9: Ref. [21]", "bar acceleration [m/s$^2$]")]
    for ax, (r, o, L, v, kind, title, ylabel) in zip(axes, panels):
        y = 1e3 * r.bridge_displacement(L / 2) if kind == "disp" else r.vehicle_acceleration
        yo = 1e3 * o.midspan if kind == "disp" else o.Zdd[:, 0]
        ax.plot(r.positions[:, 0] / L, y, "k-", label="present (Newmark)")
        ax.plot(o.t * v / L, yo, "o", mfc="none", ms=4, markevery=8, label="ODE reference")
        ax.set(xlabel="front axle position / L [-]", ylabel=ylabel, title=title)
    legends(axes)
    return fig


def fig_2_10(spans_study, history_speed: float):
    """Fig. 2.10: number of spans. `spans_study`: sweep over ``n_spans``, ``speed`` of
    :class:`~.studies.Chapter2Crossing` (histories at `history_speed`)."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5))
    speeds = spans_study.values("speed")
    for n in spans_study.values("n_spans"):
        lab = f"{n} span" + ("s" if n > 1 else "")
        h = spans_study.result(n_spans=n, speed=history_speed)
        axes[0, 0].plot(h.t, 1e3 * h.w, SPAN_STYLE[n], label=lab)
        axes[0, 1].plot(h.t, h.a, SPAN_STYLE[n], label=lab)
        sel = [spans_study.result(n_spans=n, speed=v) for v in speeds]
        axes[1, 0].plot(speeds, [r.IF for r in sel], SPAN_MARK[n], mfc="none", label=lab)
        axes[1, 1].plot(speeds, [r.a_max for r in sel], SPAN_MARK[n], mfc="none", label=lab)
    axes[0, 0].set(xlabel="t [s]", ylabel="w at 9 m [mm]", title=f"(a) mid first span, {history_speed:g} m/s")
    axes[0, 1].set(xlabel="t [s]", ylabel=ACC, title=f"(b) vehicle, {history_speed:g} m/s")
    axes[1, 0].set(xlabel="speed [m/s]", ylabel="impact factor [%]", title="(c) impact factor at mid first span")
    axes[1, 1].set(xlabel="speed [m/s]", ylabel=MAX_ACC, title="(d) maximum vehicle acceleration")
    legends(axes)
    fig.suptitle("Fig. 2.10: number of spans")
    return fig


def fig_2_11(force_study, history_speed: float, history_levels):
    """Fig. 2.11: prestress force. `force_study`: sweep over ``level`` (%), ``speed``."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5))
    levels, speeds = force_study.values("level"), force_study.values("speed")
    for lv in history_levels:
        h, st, lab = force_study.result(level=lv, speed=history_speed), LEVEL_STYLE.get(lv, "-"), f"P - {lv}%"
        axes[0, 0].plot(h.t, 1e3 * h.w_abs, st, label=lab)
        axes[0, 1].plot(h.t, h.a, st, label=lab)
        axes[1, 0].plot(h.x_front, 1e3 * h.w_front_abs, st, label=lab)
    for v in speeds:
        axes[1, 1].plot(levels, [force_study.result(level=lv, speed=v).a_max for lv in levels], SPEED_STYLE.get(v, "o-"),
                        mfc="none", label=f"{v:g} m/s")
    axes[0, 0].set(xlabel="t [s]", ylabel="absolute w at 9 m [mm]", title="(a) absolute displacement, mid first span")
    axes[0, 1].set(xlabel="t [s]", ylabel=ACC, title="(b) vehicle acceleration")
    axes[1, 0].set(xlabel=FRONT, ylabel="absolute w under front wheel [mm]", title="(c) bridge under the front wheel")
    axes[1, 1].set(xlabel="prestress [% of practical]", ylabel=MAX_ACC, title="(d) maximum vehicle acceleration")
    legends(axes)
    fig.suptitle(f"Fig. 2.11: prestress force (time histories at {history_speed:g} m/s)")
    return fig


def fig_2_12(x, cambers: dict, combo_study: dict, series, history_speed: float):
    """Fig. 2.12: force and eccentricity at equal initial moment.

    Parameters
    ----------
    x : ndarray, shape (n_x,)
    cambers : dict {name: ndarray (n_x,)}
        Initial deflection (m) of each (force, eccentricity) combination.
    combo_study : dict {name: Chapter2Crossing}
        Crossings with histories, same names.
    series : SweepResult
        Over ``kind`` ("force", "eccentricity") and ``level`` (%).
    """
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5))
    for (name, h), st in zip(combo_study.items(), (":", "-", "--")):
        axes[0, 0].plot(x, 1e3 * cambers[name], st, label=name)
        axes[0, 1].plot(h.t, 1e3 * h.w, st, label=name)
        axes[1, 0].plot(h.t, h.a, st, label=name)
    levels = series.values("level")
    for kind, st, lab in (("force", "D:", "prestress force"), ("eccentricity", "o-", "eccentricity")):
        axes[1, 1].plot(levels, [series.result(kind=kind, level=lv).a_max for lv in levels], st, mfc="none", label=lab)
    axes[0, 0].set(xlabel="x [m]", ylabel="initial deflection [mm]", title="(a) initial deflection")
    axes[0, 1].set(xlabel="t [s]", ylabel="w at 9 m [mm]", title="(b) mid first span")
    axes[1, 0].set(xlabel="t [s]", ylabel=ACC, title="(c) vehicle acceleration")
    axes[1, 1].set(xlabel="level [% of practical]", ylabel=MAX_ACC, title=f"(d) maximum acceleration, {history_speed:g} m/s")
    legends(axes)
    fig.suptitle("Fig. 2.12: force and eccentricity at equal initial moment")
    return fig


def fig_2_13(length_study):
    """Fig. 2.13: maximum acceleration for other span lengths; sweep over ``spans``, ``level``, ``speed``."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    levels, speeds = length_study.values("level"), length_study.values("speed")
    for ax, sp, tag in zip(axes, length_study.values("spans"), ("(a)", "(b)")):
        for v in speeds:
            ax.plot(levels, [length_study.result(spans=sp, level=lv, speed=v).a_max for lv in levels],
                    SPEED_STYLE.get(v, "o-"), mfc="none", label=f"{v:g} m/s")
        ax.set(xlabel="prestress [% of practical]", ylabel=MAX_ACC, title=f"{tag} span length ({sp} m)")
    legends(axes)
    fig.suptitle("Fig. 2.13: maximum vehicle acceleration for other span lengths")
    return fig


def fig_2_14(convoys: dict, t24, speeds, history_speed: float):
    """Fig. 2.14: multiple vehicles 10 m apart.

    Parameters
    ----------
    convoys : dict {n_vehicles: Chapter2Crossing}
        Crossings with histories at `history_speed`.
    t24 : list of dict
        :func:`~.tables.table_2_4_cells` rows.
    """
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for (n, h), st in zip(convoys.items(), (":", "-", "--")):
        axes[0].plot(h.t, 1e3 * h.w, st, label=f"{n} vehicle(s)")
    axes[0].set(xlabel="t [s]", ylabel="w at 9 m [mm]", title=f"(a) mid first span, {history_speed:g} m/s")
    for n, mk in zip((1, 2, 3), ("o", "s", "^")):
        for v in speeds:
            rows = [r for r in t24 if r["n_vehicles"] == n and r["speed_m_s"] == v]
            xs = [v + 0.6 * (r["vehicle"] - 2) for r in rows]
            axes[1].plot(xs, [r["reproduced"] for r in rows], mk, color=f"C{n - 1}", label=f"{n} vehicle(s)" if v == speeds[0] else None)
            axes[1].plot(xs, [r["max_acc_m_s2"] for r in rows], mk, color=f"C{n - 1}", mfc="none")
    axes[1].set(xlabel="speed [m/s] (vehicles side by side)", ylabel=MAX_ACC, title="(b) Table 2.4: filled = reproduced, open = thesis")
    legends(axes)
    fig.suptitle("Fig. 2.14: multiple vehicles 10 m apart")
    return fig
