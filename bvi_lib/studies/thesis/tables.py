"""The thesis's tables reproduced cell by cell: frequencies (Tables 2.2, 3.1,
4.1), the Chapter 2 accelerations (Table 2.4), the Chapter 3 extremes
(Table 3.2) and the Chapter 4 spectral peaks (Table 4.3); :func:`comparison_frame` shows any of them as a table of thesis
value, reproduced value, error and verdict.

Tolerances (relative) used by :func:`frequency_table`
-----------------------------------------------------
- exact / Abaqus columns against ``method="fe"``: 0.1 % (the printed digits
  of the thesis carry 0.05 % at 6.10 Hz);
- the thesis's own Ritz columns against ``method="ritz"``: 1 % for modes
  1-6 and 3 % for modes 7-10 (the Ritz frequencies of the symmetric modes
  depend strongly on the unstated basis size; see the admissible module).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ...model.bridge import Prestress
from ...solve.metrics import peak_statistics, rms
from ...model.modal import modal_analysis
from ...solve.precompute import Precomputation
from ...solve.simulate import simulate
from ...infra.checks import check_real
from ...model.statics import settlement_membrane_tension
from ...infra.data_tables import read_table
from .params import (
    A_T21,
    CH2_DT,
    CH2_ZETA,
    E_T21,
    RITZ_FUNCTIONS,
    THESIS_NLGEOM_FACTOR,
    chapter3_bridge,
    chapter4_bridge,
    half_car,
    table_2_1_bridge,
)

TOL_EXACT = 1e-3


def tol_ritz(mode: int) -> float:
    """1 % for modes 1-6, 3 % for modes 7-10 (the issue's acceptance)."""
    return 0.01 if mode <= 6 else 0.03



_REF19_NOTE = ("Ref. [19]'s frequencies are a uniform 1.0132 x the exact ones on every mode "
               "(EI/m 2.7 % above Table 2.1's; m = 2000 kg/m instead of 2052 would give 1.0129): "
               "a different beam, not reproducible from Table 2.1")


def _nlgeom_note(T, T_abaqus):
    return (f"FIT: an axial tension T = {T / 1e3:.0f} kN, {THESIS_NLGEOM_FACTOR:g} x the membrane tension of the "
            f"settled shape (EA = 32 GPa x 0.76 m^2, ends restrained), the factor fitted to the 20 Nlgeom-on "
            f"cells (the Abaqus model's axial restraint and EA are not stated); this cell's shift alone "
            f"gives T = 4 pi sqrt(m EI) df = {T_abaqus / 1e3:.0f} kN")


def nlgeom_bridge(settlement_pct: float, factor: float = None):
    """The Chapter 3 bridge settled by `settlement_pct` % of L at the centre
    support, with the axial tension of Abaqus's "Nlgeom on" (Table 3.1):
    ``T = factor x`` the membrane tension of the settled shape
    (:func:`bvi_lib.settlement_membrane_tension`, EA = 32 GPa x 0.76 m^2,
    ends restrained axially), applied as ``Prestress(P=-T)``.

    ``factor`` defaults to :data:`~bvi_lib.studies.thesis.params.THESIS_NLGEOM_FACTOR`,
    a fit (:func:`~bvi_lib.studies.thesis.calibration.fit_nlgeom_restraint`).
    Returns ``(bridge, T)``.
    """
    factor = THESIS_NLGEOM_FACTOR if factor is None else check_real("factor (axial restraint)", factor, lo=0.0)
    bridge = chapter3_bridge(settlement={1: settlement_pct / 100.0 * 36.0})
    T = factor * settlement_membrane_tension(bridge, E_T21 * A_T21)
    return bridge.with_(prestress=Prestress(P=-T)), T


def _column_spec(name: str, row: dict):
    """(bridge, method, n_functions, tolerance, note) reproducing one table cell."""
    mode = row["mode"]
    if name == "Table 2.2":
        n_sp = 1 if row["beam"] == "single-span" else 2
        bridge = table_2_1_bridge(n_sp, prestress_pct=100 * row["P_kN"] / 3113.0)
        if row["column"] == "present study":
            return bridge, "ritz", RITZ_FUNCTIONS[name], tol_ritz(mode), ""
        note = _REF19_NOTE if row["column"] == "Ref. [19]" else ""
        return bridge, "fe", None, TOL_EXACT, note
    if name == "Table 3.1":
        if row["column"] == "proposed method":
            return chapter3_bridge(), "ritz", RITZ_FUNCTIONS[name], tol_ritz(mode), ""
        pct = float(row["settlement_pct_L"])
        bridge = chapter3_bridge(settlement={1: pct / 100.0 * 36.0} if pct else None)
        if row["nlgeom"] == "on" and pct > 0:
            bridge, T = nlgeom_bridge(pct)
            return bridge, "fe", None, TOL_EXACT, ("nlgeom", T)
        return bridge, "fe", None, TOL_EXACT, ""
    if name == "Table 4.1":
        bridge = chapter4_bridge(row["prestress_pct"], effective=row["rigidity"] == "EI_e")
        return bridge, "ritz", RITZ_FUNCTIONS[name], tol_ritz(mode), ""
    raise ValueError(f"unknown frequency table {name!r}; known: Table 2.2, Table 3.1, Table 4.1")


_FILES = {"Table 2.2": "table_2_2_frequencies", "Table 3.1": "table_3_1_frequencies",
          "Table 4.1": "table_4_1_frequencies"}


def frequency_table(name: str) -> list:
    """Every cell of a thesis frequency table with its reproduction.

    Parameters
    ----------
    name : {"Table 2.2", "Table 3.1", "Table 4.1"}

    Returns
    -------
    list of dict
        The CSV row plus ``reproduced`` (Hz), ``method``, ``n_functions``,
        ``tolerance`` (relative), ``within`` and ``note``.
    """
    if name not in _FILES:
        raise ValueError(f"unknown frequency table {name!r}; known: {sorted(_FILES)}")
    rows = read_table(_FILES[name])
    cache, out = {}, []
    for row in rows:
        bridge, method, nf, tol, note = _column_spec(name, row)
        key = (repr(bridge), method, nf)
        if key not in cache:
            cache[key] = modal_analysis(bridge, 10, method, n_functions=nf).frequencies_hz
        f = cache[key][row["mode"] - 1]
        within = abs(f - row["f_hz"]) <= tol * abs(row["f_hz"])
        fitted = isinstance(note, tuple)         # Table 3.1, Nlgeom on: always labelled as a fit
        if fitted:
            df = row["f_hz"] - _abaqus_off(rows, row)
            T_ab = 4 * np.pi * np.sqrt(bridge.m * bridge.EI) * df
            note = _nlgeom_note(note[1], T_ab)
        out.append(dict(row, reproduced=float(f), method=method, n_functions=nf,
                        tolerance=tol, within=bool(within), note=note if fitted or not within else ""))
    return out


def comparison_frame(rows, by, thesis_key: str = "f_hz", index: str = "mode", wide: bool = True) -> pd.DataFrame:
    """Thesis beside reproduced: a readable table of reproduced cells.

    Parameters
    ----------
    rows : list of dict
        Cells with the thesis value under `thesis_key`, ``"reproduced"`` and,
        optionally, ``"within"`` (e.g. :func:`frequency_table` rows).
    by : list of str
        The keys that name a column of the thesis's table (e.g. ``["beam",
        "column", "P_kN"]`` for Table 2.2).
    thesis_key : str
        Key of the thesis value.
    index : str
        Key of the table's rows (the mode number for the frequency tables).
    wide : bool
        True: one row per `index` value and a column group per thesis column,
        each with ``thesis``, ``reproduced`` and ``error %`` (the thesis's
        layout).  False: one row per cell with ``within``.

    Returns
    -------
    pandas.DataFrame
        ``error %`` is ``100 (reproduced / thesis - 1)``, rounded to 0.001.
    """
    df = pd.DataFrame(rows)
    missing = [k for k in [*by, thesis_key, "reproduced", index] if k not in df.columns]
    if missing:
        raise ValueError(f"rows lack the keys {missing}; they have {list(df.columns)}")
    df = df.rename(columns={thesis_key: "thesis"})
    df["error %"] = (100 * (df["reproduced"] / df["thesis"] - 1)).round(3)
    if not wide:
        return df[[*by, index, "thesis", "reproduced", "error %"] + (["within"] if "within" in df else [])]
    df["column"] = df[by].astype(str).agg(", ".join, axis=1)
    order = list(dict.fromkeys(df["column"]))
    table = df.pivot(index=index, columns="column", values=["thesis", "reproduced", "error %"]).swaplevel(axis=1)
    return table[[(c, q) for c in order for q in ("thesis", "reproduced", "error %")]]


def _abaqus_off(rows, row):
    """The Nlgeom-off Abaqus value of the same mode (Table 3.1)."""
    for r in rows:
        if r["column"] == "Abaqus" and r["nlgeom"] == "off" and r["mode"] == row["mode"] \
                and r["settlement_pct_L"] == row["settlement_pct_L"]:
            return r["f_hz"]
    raise KeyError(row)


def describe(row: dict, name: str) -> str:
    """A readable ``item`` label for a frequency-table row."""
    if name == "Table 2.2":
        return f"{row['beam']}, P = {row['P_kN']} kN, mode {row['mode']}, {row['column']} [Hz]"
    if name == "Table 3.1":
        if row["column"] == "proposed method":
            return f"mode {row['mode']}, proposed method [Hz]"
        return (f"mode {row['mode']}, Abaqus, settlement {row['settlement_pct_L']} % of L, "
                f"Nlgeom {row['nlgeom']} [Hz]")
    return f"mode {row['mode']}, {row['rigidity']}, {row['prestress_pct']} % prestress [Hz]"


#: Table 3.2 (p. 64): vehicle acceleration (m/s^2) min/max/RMS and tire forces
#: (1e4 N) front min/max, rear min/max, as printed ("min" is the smaller
#: magnitude of a negative force).
TABLE_3_2 = {"No": (-0.294, 0.316, 0.179, -2.956, -3.144, -5.841, -6.307),
             "Left": (-0.787, 0.660, 0.409, -2.789, -3.343, -5.494, -6.551),
             "Center": (-1.103, 1.102, 0.573, -2.549, -3.340, -5.243, -6.929)}
TABLE_3_2_COLUMNS = ("acceleration min [m/s^2]", "acceleration max [m/s^2]", "acceleration RMS [m/s^2]",
                     "front tire force min [1e4 N]", "front tire force max [1e4 N]",
                     "rear tire force min [1e4 N]", "rear tire force max [1e4 N]")
_SETTLEMENT_MODES = {"No": None, "Left": {0: 0.072}, "Center": {1: 0.072}}


def table_3_2_cells(car=None, speed: float = 30.0, dt: float = 1e-4, tables_cache=None) -> dict:
    """Reproduce the 7 cells of each Table 3.2 row with `car` (default thesis half-car).

    Returns {settlement mode: tuple of 7 floats in the units of TABLE_3_2}.
    """
    car = car or half_car()
    cache = {} if tables_cache is None else tables_cache
    out = {}
    for name, settle in _SETTLEMENT_MODES.items():
        bridge = chapter3_bridge(settlement=settle)
        key = repr(bridge)
        if key not in cache:
            cache[key] = Precomputation(modal_analysis(bridge, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 3.1"]))
        r = simulate(bridge, car, speed, dt=dt, modes=cache[key])
        a, F = r.vehicle_acceleration, r.contact_forces / 1e4
        out[name] = (float(a.min()), float(a.max()), rms(a), float(F[:, 0].max()), float(F[:, 0].min()),
                     float(F[:, 1].max()), float(F[:, 1].min()))
    return out


def table_2_4_cells(zeta: float = CH2_ZETA, initial: str = "modal", dt: float = CH2_DT,
                    n_modes: int = 10) -> list:
    """Every cell of Table 2.4 with its reproduction (max |body acceleration|).

    Table 2.1 bridge, thesis half-car, convoys of 1-3 vehicles 10 m apart.
    Returns the CSV rows plus ``reproduced`` (m/s^2).
    """
    bridge = table_2_1_bridge(2, zeta=zeta)
    modes = Precomputation(modal_analysis(bridge, n_modes, "ritz", n_functions=RITZ_FUNCTIONS["Table 2.2"]))
    car = half_car()
    rows = read_table("table_2_4_max_acceleration")
    runs = {}
    for r in rows:
        key = (r["speed_m_s"], r["n_vehicles"])
        if key not in runs:
            res = simulate(bridge, [car] * r["n_vehicles"], float(r["speed_m_s"]), dt=dt, modes=modes,
                           gap=10.0, initial=initial)
            runs[key] = [float(np.abs(res.acceleration_of(i)).max()) for i in range(r["n_vehicles"])]
        r["reproduced"] = runs[key][r["vehicle"] - 1]
    return rows


#: Table 4.3 prints its frequencies to two decimals (Hz).
TABLE_4_3_ROUNDING = 0.005


def table_4_3_bin(f_hz: float, df: float) -> int:
    """The bin index ``round(f / df)`` of a frequency on a line grid of spacing `df`."""
    return int(round(f_hz / df))


def table_4_3_cells(qc) -> list:
    """Every cell of Table 4.3 (spectral peak of the quarter-car acceleration)
    against the peaks of many road realizations.

    The thesis shows one unstated road per cell; here each cell is compared
    with the distribution of peaks over the realizations of `qc`
    (:func:`bvi_lib.solve.metrics.peak_statistics`).

    **The rule.** The thesis's peaks are read on its own frequency axis (the
    zero-padded FFT with bins labelled ``k / (N dt)``,
    :func:`bvi_lib.solve.metrics.amplitude_spectrum` with ``convention="thesis"``).
    A cell's peak frequency is within when the bin index of the most
    frequent peak over the roads, ``round(f T)`` on that axis (``T = N dt``,
    the record length), is at most one bin from the thesis's
    ``round(f_thesis T)``: one bin for the thesis's single unknown road.
    Comparing indices, not ``|df|``, keeps the thesis's two-decimal rounding
    of ``k/6`` Hz (11.17 - 11.00 = 0.17 > 1/6) from failing a one-bin
    difference.  In Hz: ``|f - f_thesis| <= df + 0.005`` Hz is the same rule.

    Parameters
    ----------
    qc : QuarterCarSpectra
        From :func:`~bvi_lib.studies.thesis.studies.quarter_car_spectra`, covering the
        table's cases, speeds, classes and levels.

    Returns
    -------
    list of dict
        The CSV row (``case``, ``speed_m_s``, ``road_class``,
        ``prestress_pct``, thesis ``f_hz`` and ``amp``) plus ``f_mode`` (Hz,
        the most frequent peak line), ``share`` (fraction of roads peaking
        there), ``within_bin`` (fraction of roads whose peak is within one
        line of the thesis's), ``df`` (line spacing, Hz), ``amp_median``,
        ``amp_p5``, ``amp_p95`` (peak amplitude, m/s^2), ``amp_rank`` (the
        percentile of the thesis amplitude among them) and ``n`` (roads), all
        on the physical axis; on the thesis's axis: ``f_thesis_axis`` (the
        most frequent peak's label, Hz), ``f_true`` (that bin's true
        frequency, Hz), ``df_thesis_axis`` (label spacing ``1/T``),
        ``bin_thesis``, ``bin_reproduced`` (bin indices), ``share_thesis_axis``,
        ``roads_within`` (fraction of roads whose peak is within one bin of
        the thesis's), ``within`` (the rule above) and ``tolerance`` (the
        same rule as a relative tolerance on ``f_hz``).
    """
    return [_table_4_3_row(r, qc) for r in read_table("table_4_3_spectral_peaks")]


def _table_4_3_row(r: dict, qc) -> dict:
    """One row of :func:`table_4_3_cells`: the CSV row `r` with the statistics of its cell in `qc`."""
    key = (r["case"], float(r["speed_m_s"]), r["road_class"], r["prestress_pct"])
    f, S = qc.of(*key)                                                       # S: (n_seeds, n_f)
    ps = peak_statistics(f, S)
    ft, St = qc.thesis_of(*key)
    pt = peak_statistics(ft, St)
    k_th, k_rep = table_4_3_bin(r["f_hz"], pt.df), table_4_3_bin(pt.f_mode, pt.df)
    k_roads = np.round(pt.frequencies / pt.df).astype(int)
    return dict(r, f_mode=ps.f_mode, share=ps.share, within_bin=ps.within_bin(r["f_hz"]), df=ps.df,
                amp_median=ps.median(), amp_p5=ps.percentile(5), amp_p95=ps.percentile(95),
                amp_rank=ps.rank_of(r["amp"]), n=ps.n,
                f_thesis_axis=pt.f_mode, f_true=pt.f_mode / qc.thesis_axis_factor(key[1]), df_thesis_axis=pt.df,
                bin_thesis=k_th, bin_reproduced=k_rep, share_thesis_axis=pt.share,
                roads_within=float(np.mean(np.abs(k_roads - k_th) <= 1)),
                within=abs(k_rep - k_th) <= 1,
                tolerance=(pt.df + TABLE_4_3_ROUNDING) / r["f_hz"])


def table_4_3_frame(cells) -> pd.DataFrame:
    """:func:`table_4_3_cells` as a table: one row per cell, thesis beside the realizations.

    Returns
    -------
    pandas.DataFrame
        Index (case, speed [m/s], class, P [%]); columns ``f thesis``, ``f
        thesis axis`` (the most frequent peak on the thesis's axis), ``bin
        offset`` (its bin index minus the thesis's), ``f true`` (that bin's
        true frequency), ``f physical`` (the most frequent peak of the
        unpadded spectrum) (Hz), ``share of roads`` (peaking on ``f thesis
        axis``), ``f in bin`` (the rule of :func:`table_4_3_cells`), ``amp thesis``, ``amp median``, ``amp 5 %``, ``amp 95
        %`` (m/s^2), ``amp in band`` (thesis inside the 5-95 % band) and
        ``thesis percentile``.
    """
    df = pd.DataFrame(cells)
    out = pd.DataFrame({
        "f thesis": df.f_hz, "f thesis axis": df.f_thesis_axis, "bin offset": df.bin_reproduced - df.bin_thesis,
        "f true": df.f_true, "f physical": df.f_mode, "share of roads": df.share_thesis_axis,
        "f in bin": df.within,
        "amp thesis": df.amp, "amp median": df.amp_median, "amp 5 %": df.amp_p5, "amp 95 %": df.amp_p95,
        "amp in band": (df.amp_p5 <= df.amp) & (df.amp <= df.amp_p95), "thesis percentile": df.amp_rank})
    out.index = pd.MultiIndex.from_frame(df[["case", "speed_m_s", "road_class", "prestress_pct"]],
                                         names=["case", "speed [m/s]", "class", "P [%]"])
    return out
