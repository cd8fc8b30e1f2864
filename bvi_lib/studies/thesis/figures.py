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

# one module per chapter and one for the shared styles; every name stays importable from here
from .figure_style import (SPEED_STYLE, SPAN_STYLE, SPAN_MARK, LEVEL_STYLE, CH4_LEVEL_STYLE, CASE_STYLE, CASE_MARK, CLASS_STYLE, ACC, MAX_ACC, FRONT, SPECTRUM_BINS, class_name)
from .figures_ch2 import (fig_2_4, fig_2_6_2_8_2_9, fig_2_10, fig_2_11, fig_2_12, fig_2_13, fig_2_14)
from .figures_ch3 import (fig_3_5, fig_3_6, fig_3_7, fig_3_8, impact_factor_distribution, fig_3_10, fig_3_11, road_profiles, fig_3_13, fig_3_14, displacement_spectra, fig_3_17, fig_3_13_monte_carlo)
from .figures_ch4 import (fig_4_4, fig_4_5_4_6, fig_4_7_4_10, fig_4_11_4_13, fig_4_14_4_15, quarter_car_spectra_case, thesis_axis_figure, by_case, fig_4_26_4_27, detectability_figure)

__all__ = ["SPEED_STYLE", "SPAN_STYLE", "SPAN_MARK", "LEVEL_STYLE", "CH4_LEVEL_STYLE", "CASE_STYLE", "CASE_MARK", "CLASS_STYLE", "ACC", "MAX_ACC", "FRONT", "SPECTRUM_BINS", "class_name", "fig_2_4", "fig_2_6_2_8_2_9", "fig_2_10", "fig_2_11", "fig_2_12", "fig_2_13", "fig_2_14", "fig_3_5", "fig_3_6", "fig_3_7", "fig_3_8", "impact_factor_distribution", "fig_3_10", "fig_3_11", "road_profiles", "fig_3_13", "fig_3_14", "displacement_spectra", "fig_3_17", "fig_3_13_monte_carlo", "fig_4_4", "fig_4_5_4_6", "fig_4_7_4_10", "fig_4_11_4_13", "fig_4_14_4_15", "quarter_car_spectra_case", "thesis_axis_figure", "by_case", "fig_4_26_4_27", "detectability_figure"]
