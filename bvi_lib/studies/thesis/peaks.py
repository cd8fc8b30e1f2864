"""Why does Table 4.3 put the spectral peaks of the stiff quarter cars above
their own frequency?  Candidate causes, each tested with the solver.

**Answer: the thesis's frequency axis.**  Its FFT pads each record with
zeros to ``NFFT = 2^nextpow2(N)`` samples but labels bin k as ``k/(N dt)``
(:func:`bvi_lib.solve.metrics.amplitude_spectrum` with ``convention="thesis"``):
every printed frequency is the true one x NFFT/N, x 1.092 at 10 m/s (N =
60 001, NFFT = 65 536) and x 1.638 at 30 m/s (20 001, 32 768).  The
``"thesis axis"`` variant of :func:`peak_causes` (the undamped cars of
Table 4.2, read on that axis) gives 11.0 Hz at 10 m/s and 16.5 Hz at
30 m/s for f_v = 10.07 Hz, where the thesis prints 11.17 and 15.5-16.5 Hz;
no physical cause below does.  The amplitudes are another matter
(:func:`amplitude_damping_sensitivity`).

For cases 5-8 of Table 4.2 (f_v = 3.18 and 10.07 Hz) the thesis reports the
peak of the body-acceleration amplitude spectrum at 3.33 / 5.5 Hz and
11.17 / 16.5 Hz (10 / 30 m/s), above f_v, while an undamped quarter car on
the chapter-4 bridge peaks at its own frequency (within one bin).
:func:`peak_causes` computes the most frequent peak over road realizations
for each candidate:

- ``"as Table 4.2"``: no damper (the thesis gives mass and stiffness only);
- ``"damping zeta=..."``: an unstated viscous damper, ``c = 2 zeta sqrt(k m)``;
- ``"Hann window"``: a window on the record instead of none;
- ``"record x2"``: the record continued for another L/v after the exit (finer bins);
- ``"displacement"``: the spectrum of the body displacement instead of acceleration;
- ``"thesis axis"``: no change to the model; the spectrum of the thesis's
  zero-padded FFT with its mislabelled axis (not in the default variants,
  which stay those of notebook 04's table);
- the bridge's own modes near the peaks (:func:`bridge_modes`, and how
  they move with the prestress).

Units: Hz, m/s; class-A roads with the thesis's amplitude convention, 100 %
prestress unless stated.
"""
from __future__ import annotations

from collections import Counter

import numpy as np
import pandas as pd

from ...solve.metrics import amplitude_spectrum
from ...model.modal import modal_analysis
from ...solve.precompute import Precomputation
from ...model.road import RoadProfile
from ...solve.simulate import simulate
from ...infra.sweep import sweep
from ...infra.data_tables import read_table
from ...model.vehicles import QuarterCar
from .params import RITZ_FUNCTIONS, chapter4_bridge, table_4_2_quarter_car
from .studies import cached_quarter_car_spectra
from .tables import table_4_3_cells



def thesis_peak(case: int, speed: float, level: float, road_class: str = "A") -> float:
    """Table 4.3's peak frequency (Hz) (``data/table_4_3_spectral_peaks.csv``)."""
    for r in read_table("table_4_3_spectral_peaks"):
        if (r["case"], float(r["speed_m_s"]), r["road_class"], float(r["prestress_pct"])) == \
                (case, float(speed), road_class, float(level)):
            return float(r["f_hz"])
    raise KeyError(f"Table 4.3 has no cell case {case}, {speed:g} m/s, class {road_class}, {level:g} %")

VARIANTS = ("as Table 4.2", "damping zeta=0.1", "damping zeta=0.3", "damping zeta=0.5", "damping zeta=0.7",
            "Hann window", "record x2", "displacement", "thesis axis")
#: The variants :func:`peak_causes` runs by default (the candidate physical causes).
DEFAULT_VARIANTS = VARIANTS[:-1]


def _peak(f, A, fmin=0.2, fmax=20.0) -> float:
    m = (f > fmin) & (f <= fmax)
    return float(f[m][np.argmax(A[m])])


def _one(case, speed, variant, seed, level, dt, tables):
    car = table_4_2_quarter_car(case)
    if variant.startswith("damping"):
        zeta = float(variant.split("=")[1])
        car = QuarterCar(mv=car.mv, kv=car.kv, cv=2 * zeta * np.sqrt(car.kv * car.mv))
    L = tables[level].bridge.length
    r = simulate(tables[level].bridge, car, speed, dt=dt, modes=tables[level],
                 road=RoadProfile("A", L, seed=seed), t_extra=L / speed if variant == "record x2" else 0.0)
    if variant == "displacement":
        return _peak(*amplitude_spectrum(r.Z[:, 0], r.dt))
    if variant == "thesis axis":
        return _peak(*amplitude_spectrum(r.vehicle_acceleration, r.dt, convention="thesis"))
    a = r.vehicle_acceleration * (np.hanning(r.n_steps) if variant == "Hann window" else 1.0)
    return _peak(*amplitude_spectrum(a, r.dt))


def peak_causes(cases=(3, 5, 7, 8), speeds=(10.0, 30.0), variants=DEFAULT_VARIANTS, seeds=range(8), level: float = 100.0,
                dt: float = 1e-4, progress=None) -> pd.DataFrame:
    """Most frequent spectral peak (Hz) over `seeds` for every case, speed and candidate cause.

    Returns
    -------
    pandas.DataFrame
        Index (case, speed [m/s]); columns: ``f_v [Hz]``, ``thesis [Hz]``, one
        per variant (the most frequent peak over the roads, Hz), and the ratio
        ``thesis / as Table 4.2``.
    """
    unknown = [v for v in variants if v not in VARIANTS]
    if unknown:
        raise ValueError(f"unknown variant(s) {unknown}; known: {list(VARIANTS)}")
    tables = {level: Precomputation(modal_analysis(chapter4_bridge(level), 10,
                                                   n_functions=RITZ_FUNCTIONS["Table 4.1"]))}
    rows = sweep(lambda case, speed, variant, seed: _one(case, speed, variant, seed, level, dt, tables),
                 {"case": list(cases), "speed": list(speeds), "variant": list(variants), "seed": list(seeds)},
                 desc="Table 4.3 peak causes", progress=progress)
    out = []
    for case in cases:
        for v in speeds:
            rec = {"case": case, "speed [m/s]": v, "f_v [Hz]": round(table_4_2_quarter_car(case).frequency_hz, 2),
                   "thesis [Hz]": thesis_peak(case, v, level)}
            for var in variants:
                peaks = [r["result"] for r in rows if r["case"] == case and r["speed"] == v and r["variant"] == var]
                rec[var] = round(Counter(round(p, 2) for p in peaks).most_common(1)[0][0], 2)
            if variants and variants[0] == "as Table 4.2":
                rec["thesis / as Table 4.2"] = round(rec["thesis [Hz]"] / rec["as Table 4.2"], 3)
            out.append(rec)
    return pd.DataFrame(out).set_index(["case", "speed [m/s]"])


def bridge_modes(levels=(60.0, 80.0, 100.0), n_modes: int = 6) -> pd.DataFrame:
    """Natural frequencies (Hz) of the chapter-4 bridge at the Table 4.3 prestress levels."""
    rows = {f"{lv:g} %": modal_analysis(chapter4_bridge(lv), n_modes, n_functions=RITZ_FUNCTIONS["Table 4.1"]
                                        ).frequencies_hz for lv in levels}
    return pd.DataFrame(rows, index=pd.Index(range(1, n_modes + 1), name="mode")).round(2)


def amplitude_damping_sensitivity(cache_dir, zetas=(0.0, 0.01, 0.03, 0.1), n_seeds: int = 5,
                                  dt: float = 1e-4) -> pd.DataFrame:
    """How an unstated vehicle damping would change the comparison with Table 4.3.

    For each damping ratio (``c = 2 zeta sqrt(k m)`` on every Table 4.2 car)
    the quarter-car spectra are recomputed over roads ``0 .. n_seeds-1``
    (:func:`~bvi_lib.studies.thesis.studies.cached_quarter_car_spectra`, cached in
    `cache_dir`) and every cell compared (:func:`~bvi_lib.studies.thesis.tables.table_4_3_cells`).

    Returns
    -------
    pandas.DataFrame
        Index (case, speed [m/s]) and a last row ``("all", "peaks within")``;
        one column per zeta (``"zeta=0.03"``): the geometric mean over the
        group's 9 cells (3 classes x 3 levels) of thesis amplitude / median
        amplitude over the roads, and in the last row the number of the 144
        peak frequencies within one bin on the thesis's axis.
    """
    out = {}
    for z in zetas:
        cells = pd.DataFrame(table_4_3_cells(cached_quarter_car_spectra(cache_dir, n_seeds, dt=dt, zeta=z)))
        ratio = np.exp(np.log(cells.amp / cells.amp_median).groupby([cells.case, cells.speed_m_s]).mean())
        ratio.loc[("all", "peaks within")] = int(cells.within.sum())
        out[f"zeta={z:g}"] = ratio
    df = pd.DataFrame(out)
    df.index.names = ["case", "speed [m/s]"]
    return df


def true_axis_table(qc) -> pd.DataFrame:
    """Table 4.3's peak frequencies moved back to their true frequencies.

    For every case and speed: the median over the 9 cells (classes x levels)
    of the thesis's printed peak, the same divided by the thesis's axis
    factor NFFT/N (:meth:`~bvi_lib.studies.thesis.studies.QuarterCarSpectra.thesis_axis_factor`),
    both over f_v, and how many true bins (``1/(NFFT dt)``) the true one lies
    from f_v.

    Returns
    -------
    pandas.DataFrame
        Index (case, speed [m/s]); columns ``f_v [Hz]``, ``thesis [Hz]``,
        ``thesis, true axis [Hz]``, ``thesis / f_v``, ``true / f_v``,
        ``true bins from f_v``.
    """
    rows = read_table("table_4_3_spectral_peaks")
    out = []
    for case in sorted({r["case"] for r in rows}):
        fv = table_4_2_quarter_car(case).frequency_hz
        for v in sorted({float(r["speed_m_s"]) for r in rows}):
            f = float(np.median([r["f_hz"] for r in rows if r["case"] == case and float(r["speed_m_s"]) == v]))
            k = qc.thesis_axis_factor(v)
            bin_true = v / 60.0 / k                     # 1 / (NFFT dt) = (1/T) (N/NFFT)
            out.append({"case": case, "speed [m/s]": v, "f_v [Hz]": round(fv, 2), "thesis [Hz]": f,
                        "thesis, true axis [Hz]": round(f / k, 2), "thesis / f_v": round(f / fv, 2),
                        "true / f_v": round(f / k / fv, 2), "true bins from f_v": round((f / k - fv) / bin_true, 1)})
    return pd.DataFrame(out).set_index(["case", "speed [m/s]"])


#: The one-sentence reasons of Table 4.3's peak-frequency misses (report headline).
COUPLED_REASON = ("case 6 (10 t at f_v = 3.18 Hz) couples with the bridge's first mode (3.16-3.28 Hz): its peak "
                  "moves with the road, so the thesis's single unknown road decides the cell")
RARE_ROAD_REASON = ("the thesis's peak lies two or more bins from the most frequent one, where a minority of the "
                    "roads put it: the thesis's single road is not a typical one")


def peak_miss_reason(cell: dict) -> str:
    """Why a Table 4.3 peak-frequency cell (:func:`~bvi_lib.studies.thesis.tables.table_4_3_cells`)
    misses: :data:`COUPLED_REASON` when the car's f_v is within 5 % of the bridge's
    first frequency at the cell's prestress, else :data:`RARE_ROAD_REASON`."""
    f1 = modal_analysis(chapter4_bridge(cell["prestress_pct"]), 1,
                        n_functions=RITZ_FUNCTIONS["Table 4.1"]).frequencies_hz[0]
    fv = table_4_2_quarter_car(cell["case"]).frequency_hz
    return COUPLED_REASON if abs(fv / f1 - 1) < 0.05 else RARE_ROAD_REASON


#: The one-sentence reason of Table 4.3's amplitude misses (report headline).
AMPLITUDE_REASON = ("not reproducible from what the thesis states: the amplitudes of the resonant cars depend on "
                    "an unstated vehicle damping or road content, and no single damping fits every case "
                    "(notebook 03, amplitude sensitivity)")
