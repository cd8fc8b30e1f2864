"""Recovering what the thesis does not print: the half car's wheelbase and
centre-of-gravity position, fitted to the 21 cells of Table 3.2 (see
:data:`bvi_lib.thesis.params.THESIS_S1` for the result and its evidence)."""
from __future__ import annotations

import numpy as np

from .params import half_car
from .tables import TABLE_3_2, table_3_2_cells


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
