"""Recovering what the thesis does not print: the half car's wheelbase and
centre-of-gravity position, fitted to the 21 cells of Table 3.2 (see
:data:`bvi_lib.studies.thesis.params.THESIS_S1` for the result and its evidence),
and the axial restraint of Table 3.1's Nlgeom-on Abaqus runs, fitted to
its 20 cells (:data:`bvi_lib.studies.thesis.params.THESIS_NLGEOM_FACTOR`)."""
from __future__ import annotations

import numpy as np

from scipy.optimize import minimize_scalar

from ...model.modal import modal_analysis
from ...infra.data_tables import read_table
from .params import half_car
from .tables import TABLE_3_2, nlgeom_bridge, table_3_2_cells


def fit_half_car_geometry(wheelbases, ratios, dt: float = 1e-4) -> list:
    """Mean and largest relative error against Table 3.2 for each geometry.

    Returns a list of (mean_error, max_error, wheelbase, s1/(s1+s2)), best first.
    """
    cache, rows = {}, []
    for wb in wheelbases:
        for ratio in ratios:
            car = half_car(s1=ratio * wb, s2=(1 - ratio) * wb)
            cells = table_3_2_cells(car, dt=dt, tables_cache=cache)
            e = [abs(cells[k][i] / TABLE_3_2[k][i] - 1) for k in TABLE_3_2 for i in range(7)]
            rows.append((float(np.mean(e)), float(np.max(e)), float(wb), float(ratio)))
    return sorted(rows)


def nlgeom_errors(factor: float) -> np.ndarray:
    """Relative errors (reproduced / thesis - 1) of Table 3.1's 20 Nlgeom-on
    cells (settlement 0.1 and 0.2 % of L, modes 1-10) with the axial tension
    ``factor x`` the membrane tension (:func:`~bvi_lib.studies.thesis.tables.nlgeom_bridge`,
    FE modes)."""
    rows = [r for r in read_table("table_3_1_frequencies") if r["nlgeom"] == "on"]
    f = {}
    for pct in sorted({float(r["settlement_pct_L"]) for r in rows}):
        f[pct] = modal_analysis(nlgeom_bridge(pct, factor)[0], 10, "fe").frequencies_hz
    return np.array([f[float(r["settlement_pct_L"])][r["mode"] - 1] / r["f_hz"] - 1 for r in rows])


def fit_nlgeom_restraint(bounds=(0.5, 6.0)) -> dict:
    """Least-squares axial-restraint factor for Table 3.1's Nlgeom-on cells.

    Minimises ``sum (reproduced / thesis - 1)^2`` over the 20 cells
    (:func:`nlgeom_errors`) for a factor in `bounds`.

    Returns
    -------
    dict with ``factor``, ``rms_error``, ``max_error`` (relative) and
    ``max_error_unit`` (the largest error with factor 1, the plain membrane tension).
    """
    res = minimize_scalar(lambda k: float(np.sum(nlgeom_errors(k) ** 2)), bounds=bounds, method="bounded",
                          options={"xatol": 1e-3})
    e, e1 = nlgeom_errors(res.x), nlgeom_errors(1.0)
    return {"factor": float(res.x), "rms_error": float(np.sqrt(np.mean(e ** 2))),
            "max_error": float(np.abs(e).max()), "max_error_unit": float(np.abs(e1).max())}
