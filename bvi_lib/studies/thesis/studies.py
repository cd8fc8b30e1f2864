"""The chapter studies: one Chapter 2 and one Chapter 3 crossing with their
summaries, the roughness Monte Carlo of Chapter 3 and the quarter-car
spectra of Chapter 4 over road realizations (seeds recorded in the results).

Units SI; displacement upward positive; tire forces on the bridge upward
positive (negative under load); impact factors in percent.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ...infra.cache import cached
from ...infra.checks import check_choice, check_real
from ...solve.metrics import THESIS_DT, amplitude_spectrum, detectability, rms, thesis_fft_length
from ...model.modal import modal_analysis
from ...solve.precompute import Precomputation
from ...model.road import ISO_CLASSES, RoadProfile
from ...solve.simulate import simulate
from ...infra.sweep import sweep
from .params import (
    CH2_DT,
    CH3_POINT_A,
    CH3_POINT_B,
    CH3_SETTLEMENT,
    CH4_LEVELS,
    RITZ_FUNCTIONS,
    SETTLEMENT_SUPPORT,
    chapter3_bridge,
    chapter4_bridge,
    half_car,
    table_4_2_quarter_car,
)


def chapter2_crossing(bridge, speed: float, vehicles=None, histories: bool = False, x_mid: float = 9.0,
                      dt: float = CH2_DT, n_modes: int = 10, method: str = "ritz",
                      n_functions: int | None = None, initial: str = "modal") -> "Chapter2Crossing":
    """One crossing with the settings of Section 2.4.3 and its summary.

    Parameters
    ----------
    bridge : Bridge
        E.g. :func:`~bvi_lib.studies.thesis.params.table_2_1_bridge`.
    speed : float
        m/s.
    vehicles : vehicle or list of vehicles, optional
        Default: the thesis half car (:func:`~bvi_lib.studies.thesis.params.half_car`).
    histories : bool
        Also return the time histories (every 20th step).
    x_mid : float
        Where the impact factor is taken (m), the middle of the first span.
    dt, n_modes, method, initial
        As in :func:`bvi_lib.simulate` and :func:`bvi_lib.modal_analysis`.
    n_functions : int, optional
        Ritz basis size (default the thesis's, ``RITZ_FUNCTIONS["Table 2.2"]``);
        leave None with ``method="fe"``.

    Returns
    -------
    Chapter2Crossing
    """
    if method == "ritz" and n_functions is None:
        n_functions = RITZ_FUNCTIONS["Table 2.2"]
    modes = modal_analysis(bridge, n_modes, method, n_functions=n_functions)
    res = simulate(bridge, vehicles or half_car(), speed, dt=dt, modes=modes, initial=initial)
    out = {"a_max": float(np.abs(res.vehicle_acceleration).max()), "IF": float(res.impact_factor(x_mid))}
    if histories:
        s = slice(None, None, 20)
        out.update(t=res.time[s], w=res.bridge_displacement(x_mid)[s], w_abs=res.bridge_displacement(x_mid, absolute=True)[s],
                   a=res.vehicle_acceleration[s], x_front=res.positions[s, 0],
                   w_front_abs=res.displacement_under_wheels(absolute=True)[s, 0])
    return Chapter2Crossing(**out)


@dataclass(frozen=True)
class Chapter2Crossing:
    """Summary of one Chapter 2 crossing (:func:`chapter2_crossing`).

    Attributes
    ----------
    a_max : float
        Largest body acceleration magnitude of the first vehicle (m/s^2), Figs. 2.10-2.14.
    IF : float
        Impact factor (%) at ``x_mid``, Eq. (2.21).
    t, w, w_abs, a, x_front, w_front_abs : ndarray, shape (n_steps / 20,) or None
        With ``histories=True``: time (s); bridge displacement at ``x_mid``
        from static equilibrium and absolute, i.e. with the initial
        deflection (m, up +); body acceleration (m/s^2); front-axle position
        (m); absolute bridge displacement under the front wheel (m).
    """

    a_max: float
    IF: float
    t: np.ndarray | None = None
    w: np.ndarray | None = None
    w_abs: np.ndarray | None = None
    a: np.ndarray | None = None
    x_front: np.ndarray | None = None
    w_front_abs: np.ndarray | None = None


def chapter3_crossing(settlement_case: str = "No", speed: float = 30.0, road=None, dt: float = 1e-4,
                      continuous: bool = True, settlement: float = CH3_SETTLEMENT, x_if=None,
                      histories: bool = False, tables_cache: dict | None = None, car=None) -> "Chapter3Crossing":
    """One Chapter 3 crossing and its summary.

    Parameters
    ----------
    settlement_case : {"No", "Left", "Center"}
        Settlement case (Fig. 3.7): none, left support, centre support.
    road : None or RoadProfile or class letter
    continuous : bool
        False: two simply supported spans (Section 3.4.3.4).
    x_if : array_like, optional
        Where to compute the impact factor distribution (default every metre
        from 1 to 35 m except the centre support).
    histories : bool
        Also return the time histories (every 10th step).

    Returns
    -------
    Chapter3Crossing
    """
    check_choice("settlement_case", settlement_case, tuple(SETTLEMENT_SUPPORT))
    sup = SETTLEMENT_SUPPORT[settlement_case]
    bridge = chapter3_bridge(settlement=None if sup is None else {sup: settlement}, continuous=continuous)
    cache = {} if tables_cache is None else tables_cache
    key = repr(bridge)
    if key not in cache:
        cache[key] = Precomputation(modal_analysis(bridge, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 3.1"]))
    res = simulate(bridge, car or half_car(), speed, dt=dt, modes=cache[key], road=road)
    x_if = np.setdiff1d(np.arange(1.0, 36.0), [18.0]) if x_if is None else np.asarray(x_if, dtype=float)
    IF = res.impact_factor(np.concatenate([[CH3_POINT_A, CH3_POINT_B], x_if]))
    a, F = res.vehicle_acceleration, res.contact_forces
    out = dict(IF_A=float(IF[0]), IF_B=float(IF[1]), IF_x=IF[2:], x_if=x_if, speed=float(speed), length=bridge.length,
               a_min=float(a.min()), a_max=float(a.max()), a_rms=rms(a),
               F_front_least=float(F[:, 0].max()), F_front_most=float(F[:, 0].min()),
               F_rear_least=float(F[:, 1].max()), F_rear_most=float(F[:, 1].min()))
    if histories:
        s = slice(None, None, 10)
        out.update(t=res.time[s], x_front=res.positions[s, 0], wA=res.bridge_displacement(CH3_POINT_A)[s],
                   wB=res.bridge_displacement(CH3_POINT_B)[s], a=a[s], F_front=F[s, 0], F_rear=F[s, 1])
    return Chapter3Crossing(**out)


@dataclass(frozen=True)
class Chapter3Crossing:
    """Summary of one Chapter 3 crossing (:func:`chapter3_crossing`).

    Attributes
    ----------
    IF_A, IF_B : float
        Impact factors (%) at points A (9 m) and B (27 m), Eq. (3.25).
    IF_x, x_if : ndarray, shape (n_x,)
        Impact factor distribution (%) and its positions (m).
    speed, length : float
        Vehicle speed (m/s) and bridge length (m).
    a_min, a_max, a_rms : float
        Body acceleration extremes and RMS (m/s^2), Eq. (3.24).
    F_front_least, F_front_most, F_rear_least, F_rear_most : float
        Tire forces on the bridge (N, negative under load): the least and the
        most compressive values -- what Table 3.2 prints as "min" and "max".
    t, x_front, wA, wB, a, F_front, F_rear : ndarray, shape (n_steps / 10,) or None
        With ``histories=True``: time (s), front-axle position (m), bridge
        displacement at A and B (m, up +), body acceleration (m/s^2), tire
        forces (N), every 10th step.
    """

    IF_A: float
    IF_B: float
    IF_x: np.ndarray
    x_if: np.ndarray
    speed: float
    length: float
    a_min: float
    a_max: float
    a_rms: float
    F_front_least: float
    F_front_most: float
    F_rear_least: float
    F_rear_most: float
    t: np.ndarray | None = None
    x_front: np.ndarray | None = None
    wA: np.ndarray | None = None
    wB: np.ndarray | None = None
    a: np.ndarray | None = None
    F_front: np.ndarray | None = None
    F_rear: np.ndarray | None = None

    def table_3_2_row(self) -> tuple:
        """The 7 cells of a Table 3.2 row in its order and units: acceleration min,
        max, RMS (m/s^2), front and rear tire force "min" and "max" (1e4 N)."""
        return (self.a_min, self.a_max, self.a_rms, self.F_front_least * 1e-4, self.F_front_most * 1e-4,
                self.F_rear_least * 1e-4, self.F_rear_most * 1e-4)

    def spectrum(self, quantity: str) -> tuple:
        """Amplitude spectrum of a stored history while the front axle is on the bridge.

        Parameters
        ----------
        quantity : {"wA", "wB", "a", "F_front", "F_rear"}

        Returns
        -------
        f, A : ndarray, shape (n_f,)
            Frequencies (Hz, line spacing about v / L) and amplitudes (unit of
            the quantity), :func:`bvi_lib.solve.metrics.amplitude_spectrum`.
        """
        check_choice("quantity", quantity, ("wA", "wB", "a", "F_front", "F_rear"))
        if self.t is None:
            raise ValueError("this crossing has no histories; run chapter3_crossing(..., histories=True)")
        on = self.t <= self.length / self.speed + 1e-9
        return amplitude_spectrum(getattr(self, quantity)[on], self.t[1] - self.t[0])


def roughness_monte_carlo(seeds, classes=("A", "B", "C"), settlement_cases=("No", "Left", "Center"),
                          speeds=(30.0, 40.0), dt: float = 1e-4, settlement: float = CH3_SETTLEMENT,
                          progress=None, store=None) -> "RoughnessMonteCarlo":
    """Impact factors at A and B over many roughness realizations (Section 3.4.3.3).

    The crossings run through :func:`bvi_lib.sweep` (on every core when the
    sweep is long; resumable per chunk in the folder `store`, if given).

    Returns
    -------
    RoughnessMonteCarlo
    """
    seeds, classes, cases, speeds = list(seeds), list(classes), list(settlement_cases), list(speeds)
    cache = {}
    IF_A = np.zeros((len(classes), len(cases), len(speeds), len(seeds)))
    IF_B = np.zeros_like(IF_A)
    rows = sweep(lambda seed, ci, mi, si: chapter3_crossing(cases[mi], speeds[si], RoadProfile(classes[ci], 36.0, seed=seed),
                                                             dt=dt, settlement=settlement, x_if=[], tables_cache=cache),
                 {"seed": seeds, "ci": range(len(classes)), "mi": range(len(cases)), "si": range(len(speeds))},
                 progress=progress, desc="roughness Monte Carlo", store=store,
                 key={"study": "roughness_monte_carlo", "classes": classes, "cases": cases, "speeds": speeds,
                      "dt": dt, "settlement": settlement})
    for r in rows:
        k = seeds.index(r["seed"])
        IF_A[r["ci"], r["mi"], r["si"], k] = r["result"].IF_A
        IF_B[r["ci"], r["mi"], r["si"], k] = r["result"].IF_B
    return RoughnessMonteCarlo(IF_A, IF_B, np.array(seeds), np.array(classes), np.array(cases), np.array(speeds))


@dataclass(frozen=True)
class RoughnessMonteCarlo:
    """Impact factors over road realizations (:func:`roughness_monte_carlo`).

    Attributes
    ----------
    IF_A, IF_B : ndarray, shape (n_classes, n_settlement_cases, n_speeds, n_seeds)
        Impact factors (%) at points A (9 m) and B (27 m).
    seeds : ndarray of int, shape (n_seeds,)
        Road seeds (``RoadProfile(class, 36.0, seed)``).
    classes, settlement_cases, speeds : ndarray
        The axes: ISO classes, settlement cases ("No", "Left", "Center"), speeds (m/s).
    """

    IF_A: np.ndarray
    IF_B: np.ndarray
    seeds: np.ndarray
    classes: np.ndarray
    settlement_cases: np.ndarray
    speeds: np.ndarray

    @property
    def n_seeds(self) -> int:
        return self.seeds.size

    def spread(self, relative_to: str | None = None) -> pd.DataFrame:
        """Median and 5-95 % band over the realizations, per speed, point, case and class.

        Parameters
        ----------
        relative_to : str, optional
            A settlement case (e.g. ``"No"``): give the statistics of the
            difference ``IF(case) - IF(relative_to)`` on the same road instead
            (the settlement effect), for the other cases.

        Returns
        -------
        pandas.DataFrame
            Index (speed [m/s], point, settlement case, class); columns
            ``median``, ``5 %``, ``95 %`` (impact factor points).
        """
        cases = [str(c) for c in self.settlement_cases]
        if relative_to is not None:
            check_choice("relative_to", relative_to, tuple(cases))
        rows = []
        for si, v in enumerate(self.speeds):
            for point, IF in (("A", self.IF_A), ("B", self.IF_B)):
                for mi, m in enumerate(cases):
                    if m == relative_to:
                        continue
                    for ci, c in enumerate(self.classes):
                        s = IF[ci, mi, si] - (0.0 if relative_to is None else IF[ci, cases.index(relative_to), si])
                        rows.append((float(v), point, str(m), str(c), *np.percentile(s, [50, 5, 95])))
        return pd.DataFrame(rows, columns=["speed [m/s]", "point", "settlement case", "class", "median", "5 %", "95 %"]
                            ).set_index(["speed [m/s]", "point", "settlement case", "class"])

    def to_arrays(self) -> dict:
        """Flat dict of arrays (for :func:`bvi_lib.infra.cache.cached`)."""
        return {k: getattr(self, k) for k in ("IF_A", "IF_B", "seeds", "classes", "settlement_cases", "speeds")}

    @classmethod
    def from_arrays(cls, d: dict) -> "RoughnessMonteCarlo":
        """Inverse of :meth:`to_arrays`."""
        return cls(d["IF_A"], d["IF_B"], d["seeds"], d["classes"], d["settlement_cases"], d["speeds"])


def quarter_car_spectra(seeds, cases=range(1, 9), speeds=(10.0, 30.0), classes=("A", "B", "C"),
                        levels=CH4_LEVELS, dt: float = 1e-4, fmax: float = 20.0, progress=None,
                        store=None, zeta: float = 0.0) -> "QuarterCarSpectra":
    """Amplitude spectra of the quarter-car accelerations of Section 4.4.4
    over many roughness realizations, on the physical axis and on the
    thesis's (``amplitude_spectrum(..., convention="thesis")``, for Table 4.3).

    By linearity (tested in tests/test_simulate.py) the acceleration on a
    rough road is the smooth-road acceleration (initial deflection + weight)
    plus ``s_c`` times the response to the class A roughness alone, with
    ``s_c = 1, 2, 4`` for A, B, C (same phases).  So each (case, speed,
    level, seed) costs one roughness-only run instead of three.  The runs go
    through :func:`bvi_lib.sweep` (every core; resumable in `store`).

    ``zeta`` > 0 gives the quarter cars a viscous damper ``c = 2 zeta
    sqrt(k m)`` (Table 4.2 lists none; a sensitivity study only).

    Returns
    -------
    QuarterCarSpectra
    """
    seeds, cases, speeds, classes, levels = (list(a) for a in (seeds, cases, speeds, classes, levels))
    scale = [np.sqrt(ISO_CLASSES[c] / ISO_CLASSES["A"]) for c in classes]
    bridges = {lv: chapter4_bridge(lv) for lv in levels}
    modes = {lv: Precomputation(modal_analysis(b, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 4.1"]))
             for lv, b in bridges.items()}
    zeta = check_real("zeta (vehicle damping ratio)", zeta, lo=0.0)
    cars = {c: _damped(table_4_2_quarter_car(c), zeta) for c in cases}
    freqs, spectra, smooth_spectra, freqs_t, spectra_t = [], [], [], [], []
    for i, v in enumerate(speeds):
        smooth = {}
        for c in cases:
            for lv in levels:
                smooth[(c, lv)] = simulate(bridges[lv], cars[c], v, dt=dt, modes=modes[lv]).vehicle_acceleration
        f, _ = amplitude_spectrum(next(iter(smooth.values())), dt)
        in_band = f <= fmax
        f_t, _ = amplitude_spectrum(next(iter(smooth.values())), dt, convention="thesis")
        in_band_t = f_t <= fmax
        S = np.zeros((len(cases), len(classes), len(levels), len(seeds), in_band.sum()))
        S_t = np.zeros((len(cases), len(classes), len(levels), len(seeds), in_band_t.sum()))
        rows = sweep(lambda seed, ci, li: simulate(bridges[levels[li]], cars[cases[ci]], v, dt=dt, modes=modes[levels[li]],
                                                   road=RoadProfile("A", 60.0, seed=seed), initial="none",
                                                   weight=False).vehicle_acceleration,
                     {"seed": seeds, "ci": range(len(cases)), "li": range(len(levels))}, progress=progress,
                     desc=f"quarter cars, {v:g} m/s", store=store,
                     key={"study": "quarter_car_spectra", "cases": cases, "levels": levels, "speed": v, "dt": dt,
                          **({"zeta": zeta} if zeta else {})})
        for r in rows:
            a0 = smooth[(cases[r["ci"]], levels[r["li"]])]
            for k, s in enumerate(scale):
                a = a0 + s * r["result"]
                S[r["ci"], k, r["li"], seeds.index(r["seed"])] = amplitude_spectrum(a, dt)[1][in_band]
                S_t[r["ci"], k, r["li"], seeds.index(r["seed"])] = \
                    amplitude_spectrum(a, dt, convention="thesis")[1][in_band_t]
        freqs.append(f[in_band])
        spectra.append(S)
        freqs_t.append(f_t[in_band_t])
        spectra_t.append(S_t)
        smooth_spectra.append(np.array([[amplitude_spectrum(smooth[(c, lv)], dt)[1][in_band] for lv in levels]
                                        for c in cases]))
    return QuarterCarSpectra(np.array(seeds), np.array(cases), np.array(speeds), np.array(classes),
                             np.array(levels), tuple(freqs), tuple(spectra), tuple(smooth_spectra),
                             tuple(freqs_t), tuple(spectra_t), zeta)


def _damped(car, zeta):
    """`car` with a viscous damper of ratio `zeta` (unchanged at 0)."""
    if zeta == 0.0:
        return car
    return type(car)(mv=car.mv, kv=car.kv, cv=2 * zeta * np.sqrt(car.kv * car.mv))


@dataclass(frozen=True)
class QuarterCarSpectra:
    """Amplitude spectra of the quarter-car body accelerations of Section 4.4.4
    over road realizations (:func:`quarter_car_spectra`).

    Attributes
    ----------
    seeds : ndarray of int, shape (n_seeds,)
        Road seeds (``RoadProfile("A", 60.0, seed)``, scaled to B and C).
    cases, speeds, classes, levels : ndarray
        Table 4.2 cases, speeds (m/s), ISO classes, prestress levels (%).
    frequencies : tuple of ndarray, one per speed, shape (n_f,)
        Frequency lines (Hz); the bin width is v / L of the crossing.
    spectra : tuple of ndarray, one per speed, shape (n_cases, n_classes, n_levels, n_seeds, n_f)
        Amplitude spectra (m/s^2) on the rough roads.
    smooth : tuple of ndarray, one per speed, shape (n_cases, n_levels, n_f)
        Spectra on the smooth road.
    thesis_frequencies : tuple of ndarray, one per speed, shape (n_ft,)
        The thesis's frequency labels (Hz) of its zero-padded FFT
        (:func:`bvi_lib.solve.metrics.amplitude_spectrum` with
        ``convention="thesis"``): true frequency x NFFT/N.
    thesis_spectra : tuple of ndarray, one per speed, shape (n_cases, n_classes, n_levels, n_seeds, n_ft)
        The rough-road spectra on those labels.
    zeta : float
        Vehicle damping ratio (0: Table 4.2's cars, no damper).
    """

    seeds: np.ndarray
    cases: np.ndarray
    speeds: np.ndarray
    classes: np.ndarray
    levels: np.ndarray
    frequencies: tuple
    spectra: tuple
    smooth: tuple
    thesis_frequencies: tuple = ()
    thesis_spectra: tuple = ()
    zeta: float = 0.0

    @property
    def n_seeds(self) -> int:
        return self.seeds.size

    def _index(self, name, values, value):
        hits = np.flatnonzero(np.asarray(values) == value)
        if hits.size != 1:
            raise ValueError(f"{name} {value!r} is not in this sweep; available: {list(values)}")
        return int(hits[0])

    def speed_index(self, speed) -> int:
        return self._index("speed", self.speeds, speed)

    def of(self, case, speed, road_class, level) -> tuple:
        """``(f, S)``: frequencies (n_f,) and spectra (n_seeds, n_f) of one cell."""
        si = self.speed_index(speed)
        ci = self._index("case", self.cases, case)
        ki = self._index("road_class", self.classes, road_class)
        li = self._index("level", self.levels, level)
        return self.frequencies[si], self.spectra[si][ci, ki, li]

    def thesis_axis_factor(self, speed) -> float:
        """``NFFT / N`` at `speed`: the thesis's label over the true frequency of a bin
        (1.092 for 6 s, 1.638 for 2 s at dt = 1e-4 s)."""
        f = self.thesis_frequencies[self.speed_index(speed)]
        n_ref = int(round(1.0 / ((f[1] - f[0]) * THESIS_DT)))
        return thesis_fft_length(n_ref, THESIS_DT)[1] / n_ref

    def thesis_of(self, case, speed, road_class, level) -> tuple:
        """As :meth:`of` on the thesis's axis: ``(labels (n_ft,), spectra (n_seeds, n_ft))``."""
        if not self.thesis_spectra:
            raise ValueError("these spectra were stored without the thesis's axis; recompute them")
        si = self.speed_index(speed)
        ci = self._index("case", self.cases, case)
        ki = self._index("road_class", self.classes, road_class)
        li = self._index("level", self.levels, level)
        return self.thesis_frequencies[si], self.thesis_spectra[si][ci, ki, li]

    def detectability(self, speed, lo: int = 0, hi: int = -1) -> np.ndarray:
        """:func:`bvi_lib.solve.metrics.detectability` at one speed, shape (n_cases, n_classes)."""
        return detectability(self.spectra[self.speed_index(speed)], lo, hi)

    def to_arrays(self) -> dict:
        """Flat dict of arrays (for :func:`bvi_lib.infra.cache.cached`)."""
        out = {"seeds": self.seeds, "cases": self.cases, "speeds": self.speeds, "classes": self.classes,
               "levels": self.levels, "zeta": np.array(self.zeta)}
        for i in range(len(self.speeds)):
            out[f"frequencies_{i}"], out[f"spectra_{i}"], out[f"smooth_{i}"] = \
                self.frequencies[i], self.spectra[i], self.smooth[i]
            if self.thesis_spectra:
                out[f"thesis_frequencies_{i}"], out[f"thesis_spectra_{i}"] = \
                    self.thesis_frequencies[i], self.thesis_spectra[i]
        return out

    @classmethod
    def from_arrays(cls, d: dict) -> "QuarterCarSpectra":
        """Inverse of :meth:`to_arrays`."""
        n = len(d["speeds"])
        return cls(d["seeds"], d["cases"], d["speeds"], d["classes"], d["levels"],
                   tuple(d[f"frequencies_{i}"] for i in range(n)), tuple(d[f"spectra_{i}"] for i in range(n)),
                   tuple(d[f"smooth_{i}"] for i in range(n)),
                   tuple(d[f"thesis_frequencies_{i}"] for i in range(n) if f"thesis_frequencies_{i}" in d),
                   tuple(d[f"thesis_spectra_{i}"] for i in range(n) if f"thesis_spectra_{i}" in d),
                   float(d["zeta"]) if "zeta" in d else 0.0)


def cached_roughness_monte_carlo(cache_dir, n_seeds: int = 50, speeds=(30.0, 40.0), dt: float = 1e-4,
                                 settlement: float = CH3_SETTLEMENT) -> RoughnessMonteCarlo:
    """:func:`roughness_monte_carlo` over seeds ``0 .. n_seeds-1``, stored in ``cache_dir`` and reused
    (:func:`bvi_lib.infra.cache.cached`: keyed on these parameters and the code, atomic, self-healing); an
    interrupted computation resumes from its finished chunks in ``cache_dir/sweeps``."""
    key = {"seeds": n_seeds, "speeds": list(speeds), "dt": dt, "settlement": settlement, "version": 2}
    return RoughnessMonteCarlo.from_arrays(cached(
        Path(cache_dir) / "ch3_roughness_mc.npz", key,
        lambda: roughness_monte_carlo(range(n_seeds), speeds=list(speeds), dt=dt, settlement=settlement,
                                      store=Path(cache_dir) / "sweeps").to_arrays()))


def cached_quarter_car_spectra(cache_dir, n_seeds: int = 30, speeds=(10.0, 30.0), levels=CH4_LEVELS,
                               dt: float = 1e-4, fmax: float = 20.0, zeta: float = 0.0) -> QuarterCarSpectra:
    """:func:`quarter_car_spectra` over seeds ``0 .. n_seeds-1``, stored in ``cache_dir`` and reused
    (:func:`bvi_lib.infra.cache.cached`)."""
    key = {"seeds": n_seeds, "speeds": list(speeds), "levels": list(levels), "dt": dt, "fmax": fmax, "version": 3}
    name = "ch4_quarter_car_mc.npz"                     # the chapter's sweep; variants get their own file
    if zeta:
        key["zeta"] = zeta
    if zeta or n_seeds != 30:
        name = f"ch4_quarter_car_mc_zeta{zeta:g}_{n_seeds}roads.npz"
    return QuarterCarSpectra.from_arrays(cached(
        Path(cache_dir) / name, key,
        lambda: quarter_car_spectra(range(n_seeds), speeds=list(speeds), levels=list(levels), dt=dt, fmax=fmax,
                                    store=Path(cache_dir) / "sweeps", zeta=zeta).to_arrays()))
