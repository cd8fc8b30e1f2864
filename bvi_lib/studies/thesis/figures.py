"""The thesis's figures, drawn from the chapter studies' results.

Each function takes the results a notebook computed (sweeps of
:mod:`.studies` crossings, :class:`~bvi_lib.SimulationResult` objects) and
returns a new ``matplotlib.figure.Figure`` whose panels follow the thesis's
figure of the same number; save it with :func:`bvi_lib.infra.plotting.save`.
Nothing here computes a response: figures only read results, so a figure
can be redrawn without re-running a study.

Units on the axes: m, mm, s, Hz, m/s^2, 1e4 N; displacement upward
positive; tire forces on the bridge upward positive (negative under load).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...solve.metrics import amplitude_spectrum
from ...infra.plotting import legends

#: Line styles of the thesis's figures: speeds (Figs. 2.10-2.13), spans, prestress levels,
#: settlement cases (Figs. 3.8-3.18) and road classes.
SPEED_STYLE = {10.0: "D:", 20.0: "o-", 30.0: "*--", 40.0: "s-."}
SPAN_STYLE = {1: ":", 2: "-", 3: "--"}
SPAN_MARK = {1: "D:", 2: "o-", 3: "*--"}
LEVEL_STYLE = {0: ":", 50: "-", 80: "--", 100: "-."}
CH4_LEVEL_STYLE = {0: "-", 60: ":", 80: "-", 100: "--"}
CASE_STYLE = {"No": ":", "Left": "-", "Center": "--"}
CASE_MARK = {"No": "D:", "Left": "o-", "Center": "*-"}
CLASS_STYLE = {"S": ":", "A": "-", "B": "--", "C": "-."}
ACC = "body acceleration [m/s$^2$]"
MAX_ACC = "max |acceleration| [m/s$^2$]"
FRONT = "front wheel position [m]"


#: Spectra are drawn as their bins (a crossing of length L at speed v resolves only v/L): steps and markers.
SPECTRUM_BINS = {"drawstyle": "steps-mid", "marker": "o", "ms": 2.5}

def class_name(c: str) -> str:
    """'Smooth' for the smooth road "S", else 'Class A' etc."""
    return "Smooth" if c == "S" else f"Class {c}"


# ----------------------------------------------------------------- Chapter 2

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


# ----------------------------------------------------------------- Chapter 3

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


# ----------------------------------------------------------------- Chapter 4

def fig_4_4(x, curves: dict):
    """Fig. 4.4: initial deflection at 100 % prestress with EI_e.

    Parameters
    ----------
    curves : dict
        ``{(component, method): w}`` with component in "self-weight", "prestress",
        "total" and method in "proposed", "beam theory"; w in m, shape (n_x,).
    """
    fig, ax = plt.subplots(figsize=(8, 3.6))
    colour = {"self-weight": "g", "prestress": "b", "total": "k"}
    for (comp, how), w in curves.items():
        exact = how == "beam theory"
        c = "r" if (comp == "total" and exact) else colour[comp]
        ax.plot(x, 1e3 * w, c + (":" if exact else "-"), lw=2 if (exact or comp == "total") else 1.5,
                label=f"{comp}, {how}" + (" (10 modes)" if comp == "self-weight" and not exact else ""))
    ax.set(xlabel="x [m]", ylabel="initial deflection [mm] (up +)", title="Fig. 4.4: initial deflection, 100 % prestress, EI$_e$")
    ax.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.22))
    return fig


def fig_4_5_4_6(x_if, deflections: dict):
    """Figs. 4.5-4.6: maximum deflection and impact factor along the bridge for EI_e and EI_g.

    Parameters
    ----------
    deflections : dict {True (EI_e) / False (EI_g): (D_dynamic, D_static)}
        Largest downward deflections (m) at `x_if`, shape (n_x,) each.
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4))
    for eff, name, mk in ((True, "(EI)$_e$", "D"), (False, "EI$_g$", "*")):
        Dd, Ds = deflections[eff]
        axes[0].plot(x_if, 1e3 * Ds, mk + ":", ms=3, mfc="none", label=f"{name} - static")
        axes[0].plot(x_if, 1e3 * Dd, mk + "-", ms=3, mfc="none", label=f"{name} - dynamic")
        axes[1].plot(x_if, (Dd / Ds - 1) * 100, mk + "-", ms=3, mfc="none", label=name)
    axes[0].set(xlabel="x [m]", ylabel="max downward deflection [mm]", title="Fig. 4.5: maximum deflection")
    axes[1].set(xlabel="x [m]", ylabel="impact factor [%]", title="Fig. 4.6: impact factor along the bridge")
    legends(axes)
    return fig


def fig_4_7_4_10(runs: dict, x_if, impact_factors: dict, speed: float):
    """Figs. 4.7-4.10: half car at the prestress levels; `runs` {level: SimulationResult},
    `impact_factors` {level: ndarray (n_x,)} at `x_if`."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.4))
    for lv, r in runs.items():
        st, lab = CH4_LEVEL_STYLE.get(lv, "-"), f"P - {lv}%"
        axes[0, 0].plot(x_if, impact_factors[lv], st, marker="o", ms=2.5, mfc="none", label=lab)
        axes[0, 1].plot(r.time, r.vehicle_acceleration, st, label=lab)
        axes[1, 0].plot(r.positions[:, 0], r.contact_forces[:, 0] / 1e4, st, label=lab)
        axes[1, 1].plot(r.positions[:, 0], r.contact_forces[:, 1] / 1e4, st, label=lab)
    axes[0, 0].set(xlabel="x [m]", ylabel="impact factor [%]", title="Fig. 4.7: impact factor")
    axes[0, 1].set(xlabel="t [s]", ylabel=ACC, title="Fig. 4.8: vehicle acceleration")
    axes[1, 0].set(xlabel="front axle position [m]", ylabel="front tire force [1e4 N]", title="Fig. 4.9: front tire force")
    axes[1, 1].set(xlabel="front axle position [m]", ylabel="rear tire force [1e4 N]", title="Fig. 4.10: rear tire force")
    legends(axes)
    fig.suptitle(f"Half car at {speed:g} m/s")
    return fig


def fig_4_11_4_13(x_if, impact_factors: dict, classes="SABC"):
    """Figs. 4.11-4.13: impact factors on rough roads; `impact_factors` {(level, class): ndarray (n_x,)}."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    for ax, lv, fig_no in ((axes[0], 0, "4.11"), (axes[1], 100, "4.12")):
        for c in classes:
            ax.plot(x_if, impact_factors[(lv, c)], CLASS_STYLE[c], label=class_name(c))
        ax.set(xlabel="x [m]", ylabel="impact factor [%]", title=f"Fig. {fig_no}: P {lv} %")
    for lv, mk in ((0, "D"), (100, "*")):
        for xx, st in ((15.0, ":"), (45.0, "-")):
            axes[2].plot(range(len(classes)), [np.interp(xx, x_if, impact_factors[(lv, c)]) for c in classes], mk + st,
                         mfc="none", label=f"P - {lv}%, {xx:g} m")
    axes[2].set_xticks(range(len(classes)), list(classes))
    axes[2].set(xlabel="road", ylabel="impact factor [%]", title="Fig. 4.13: mid spans")
    legends(axes)
    return fig


def fig_4_14_4_15(runs, levels, classes="SABC"):
    """Figs. 4.14-4.15: vehicle accelerations and their spectra by road class and prestress level;
    `runs` {(level, class): SimulationResult}."""
    fig, axes = plt.subplots(2, len(classes), figsize=(14, 6))
    for j, c in enumerate(classes):
        for lv in levels:
            r = runs[(lv, c)]
            axes[0, j].plot(r.time, r.vehicle_acceleration, CH4_LEVEL_STYLE.get(lv, "-"), label=f"P - {lv}%")
            f, A = amplitude_spectrum(r.vehicle_acceleration, r.dt)
            axes[1, j].plot(f, A, CH4_LEVEL_STYLE.get(lv, "-"), label=f"P - {lv}%", **SPECTRUM_BINS)
        axes[0, j].set(xlabel="t [s]", ylabel="acceleration [m/s$^2$]", title=f"Fig. 4.14: {class_name(c)}")
        axes[1, j].set(xlim=(0, 10), xlabel=f"frequency [Hz] (bins of {f[1] - f[0]:.2f} Hz)", ylabel="amplitude [m/s$^2$]",
                       title=f"Fig. 4.15: {class_name(c)}")
    legends(axes, fontsize=7)
    return fig


def quarter_car_spectra_case(qc, case: int, vehicle, seed_index: int = 0):
    """Figs. 4.17-4.24: spectra of one Table 4.2 case by speed and class, one realization
    over the 5-95 % band of all of them (:class:`~.studies.QuarterCarSpectra`)."""
    ci = int(np.flatnonzero(np.asarray(qc.cases) == case)[0])
    fig, axes = plt.subplots(len(qc.classes), len(qc.speeds), figsize=(10, 7), sharex="col", squeeze=False)
    for si, v in enumerate(qc.speeds):
        f = qc.frequencies[si]
        for ki, c in enumerate(qc.classes):
            ax = axes[ki, si]
            for li, lv in enumerate(qc.levels):
                S = qc.spectra[si][ci, ki, li]
                ax.fill_between(f, np.percentile(S, 5, axis=0), np.percentile(S, 95, axis=0), alpha=0.12, color=f"C{li}",
                                step="mid")
                ax.plot(f, S[seed_index], CH4_LEVEL_STYLE.get(int(lv), "-"), color=f"C{li}",
                        label=f"P - {lv}% (seed {qc.seeds[seed_index]})", **SPECTRUM_BINS)
            ax.set(xlim=(0, 6 if case < 5 else (12 if case < 7 else 20)), ylabel="amplitude [m/s$^2$]",
                   title=f"{v:g} m/s, Class {c}; bins \u0394f = v/L = {f[1] - f[0]:.2f} Hz")
        axes[-1, si].set_xlabel("frequency [Hz]")
    legends(axes, fontsize=6)
    fig.suptitle(f"Fig. 4.{16 + case}: case {case} (m$_v$ = {vehicle.mv:g} kg, k$_v$ = {vehicle.kv:g} N/m, "
                 f"f$_v$ = {vehicle.frequency_hz:.2f} Hz); bands: 5-95 % over {qc.n_seeds} roads")
    return fig


def thesis_axis_figure(qc, case: int, vehicle, thesis_peak, road_class: str = "A", level=100, seed_index: int = 0):
    """Why Table 4.3's peaks sit above f_v: one case's spectrum (one road) at each
    speed, the thesis's zero-padded FFT drawn on its true frequencies and on the
    thesis's labels (true x NFFT/N), beside the unpadded spectrum.

    Parameters
    ----------
    qc : QuarterCarSpectra
    vehicle : QuarterCar
        The case's car (for f_v).
    thesis_peak : callable
        ``thesis_peak(case, speed, level, road_class) -> Hz`` (Table 4.3).
    """
    fig, axes = plt.subplots(1, len(qc.speeds), figsize=(11, 3.6), squeeze=False)
    for ax, v in zip(axes[0], qc.speeds):
        f, S = qc.of(case, v, road_class, level)
        ft, St = qc.thesis_of(case, v, road_class, level)
        r = qc.thesis_axis_factor(v)
        ax.plot(f, S[seed_index], "o", ms=3, color="0.5", label="unpadded FFT, lines k/(N dt)")
        ax.plot(ft / r, St[seed_index], "-", color="C0", label="padded FFT, true frequency k/(NFFT dt)")
        ax.plot(ft, St[seed_index], "--", color="C3", label=f"padded FFT, thesis's label k/(N dt) (x {r:.3f})")
        ax.axvline(vehicle.frequency_hz, color="k", ls=":", lw=1, label=f"f$_v$ = {vehicle.frequency_hz:.2f} Hz")
        ax.axvline(thesis_peak(case, v, level, road_class), color="C3", lw=3, alpha=0.3, label="Table 4.3 peak")
        lo, hi = 0.6 * vehicle.frequency_hz, 2.0 * vehicle.frequency_hz
        ax.set(xlim=(lo, hi), xlabel="frequency [Hz]", ylabel="amplitude [m/s$^2$]",
               title=f"case {case}, {v:g} m/s, class {road_class}, {level} %, seed {qc.seeds[seed_index]}")
    legends(axes, fontsize=7)
    fig.suptitle("The thesis's frequency axis: zero padding to 2$^{nextpow2(N)}$ with bins labelled k/(N dt)")
    return fig


def by_case(runs: dict, cases, y, ylabel: str, fig_no: str, x="time", xlabel="t [s]"):
    """One panel per Table 4.2 case, one curve per road class (Figs. 4.25, 4.28).

    Parameters
    ----------
    runs : dict {(case, class): SimulationResult}
    y : callable
        ``y(result) -> ndarray`` to plot.
    x : {"time", "tire"}
        Against time or the (front) tire position.
    """
    fig, axes = plt.subplots(1, len(cases), figsize=(15, 3.2))
    classes = list(dict.fromkeys(c for _, c in runs))
    for ax, case in zip(axes, cases):
        for c in classes:
            r = runs[(case, c)]
            ax.plot(r.time if x == "time" else r.positions[:, 0], y(r), CLASS_STYLE[c], label=class_name(c))
        ax.set(xlabel=xlabel, ylabel=ylabel, title=f"Fig. {fig_no}: case {case}")
    legends(axes, fontsize=7)
    return fig


def fig_4_26_4_27(x, deflections: dict, profiles: dict, road_seed: int):
    """Figs. 4.26-4.27: the two excitation sources, initial deflection by level {level: w (m)}
    and road profiles {class: RoadProfile}."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.2))
    for lv, w in deflections.items():
        axes[0].plot(x, 1e3 * w, CH4_LEVEL_STYLE.get(lv, "-"), label=f"P - {lv}%")
    for c, road in profiles.items():
        axes[1].plot(x, 1e3 * road(x), CLASS_STYLE[c], label=class_name(c))
    axes[0].set(xlabel="x [m]", ylabel="initial deflection [mm] (up +)", title="Fig. 4.26: self-weight + prestress")
    axes[1].set(xlabel="x [m]", ylabel="r(x) [mm]", title=f"Fig. 4.27: road profiles (seed {road_seed})")
    legends(axes)
    return fig


def detectability_figure(D, cases, vehicles, speeds, classes, n_seeds: int):
    """Detectability D (60 % vs 100 %) per case, speed and class; D shape (n_speeds, n_cases, n_classes)."""
    fig, axes = plt.subplots(1, len(speeds), figsize=(11, 3.6), sharey=True, squeeze=False)
    for si, v in enumerate(speeds):
        ax = axes[0, si]
        for ki, c in enumerate(classes):
            ax.semilogy(cases, D[si, :, ki], "o" + CLASS_STYLE[c], mfc="none", label=class_name(c))
        ax.axhline(2.0, color="0.5", lw=1)
        ax.axhline(1.0, color="0.7", lw=1, ls=":")
        ax.set_xticks(cases, [f"{c}\n{q.frequency_hz:.2f} Hz\n{q.mv:g} kg" for c, q in zip(cases, vehicles)], fontsize=7)
        ax.set(xlabel="case (f$_v$, m$_v$)", title=f"{v:g} m/s")
    axes[0, 0].set_ylabel("detectability D (60 % vs 100 %)")
    legends(axes)
    fig.suptitle(f"Detectability of prestress loss over {n_seeds} road realizations")
    return fig
