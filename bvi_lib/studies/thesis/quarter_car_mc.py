"""The quarter-car spectra of Chapter 4 (Section 4.4.4) over road realizations (seeds recorded in
the result): acceleration amplitude spectra on the physical and the thesis's axis, resumable
and cached.

Units SI (accelerations m/s^2, frequencies Hz); displacement upward positive.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...infra.cache import cached
from ...infra.checks import check_real
from ...infra.sweep import sweep
from ...model.modal import modal_analysis
from ...model.road import ISO_CLASSES, RoadProfile
from ...solve.metrics import THESIS_DT, amplitude_spectrum, detectability, thesis_fft_length
from ...solve.precompute import Precomputation
from ...solve.simulate import simulate
from .params import CH4_LEVELS, RITZ_FUNCTIONS, chapter4_bridge, table_4_2_quarter_car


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
    bridges = {lv: chapter4_bridge(lv) for lv in levels}
    modes = {lv: Precomputation(modal_analysis(b, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 4.1"]))
             for lv, b in bridges.items()}
    zeta = check_real("zeta (vehicle damping ratio)", zeta, lo=0.0)
    cars = {c: _damped(table_4_2_quarter_car(c), zeta) for c in cases}
    per_speed = [_speed_spectra(v, seeds, cases, classes, levels, bridges, modes, cars, dt, fmax, progress, store, zeta)
                 for v in speeds]
    freqs, spectra, smooth_spectra, freqs_t, spectra_t = (tuple(s[j] for s in per_speed) for j in range(5))
    return QuarterCarSpectra(np.array(seeds), np.array(cases), np.array(speeds), np.array(classes),
                             np.array(levels), freqs, spectra, smooth_spectra, freqs_t, spectra_t, zeta)


def _speed_spectra(v, seeds, cases, classes, levels, bridges, modes, cars, dt, fmax, progress, store, zeta) -> tuple:
    """The spectra of :func:`quarter_car_spectra` at one speed `v`: (frequencies, spectra
    (case, class, level, seed, frequency), smooth-road spectra (case, level, frequency), and the
    frequencies and spectra on the thesis's axis), each up to `fmax`."""
    scale = [np.sqrt(ISO_CLASSES[c] / ISO_CLASSES["A"]) for c in classes]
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
    smooth_spectra = np.array([[amplitude_spectrum(smooth[(c, lv)], dt)[1][in_band] for lv in levels] for c in cases])
    return f[in_band], S, smooth_spectra, f_t[in_band_t], S_t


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
