"""The thesis's figures of Chapter 4 (prestress loss: deflections, impact factors and quarter-car spectra per prestress level, detectability).

Each function reads results a notebook computed and returns a new ``matplotlib.figure.Figure``
(conventions in :mod:`.figures`).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...infra.plotting import legends
from ...solve.metrics import amplitude_spectrum
from .figure_style import CH4_LEVEL_STYLE, CLASS_STYLE, ACC, SPECTRUM_BINS, class_name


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
