"""The thesis (Zhong 2016): its parameter sets, tables, studies and panels.

One job per module:

- :mod:`.params` -- every parameter set: bridges (Tables 2.1, 2.3; Sections
  3.4.2, 4.4.2), the half car with its recovered geometry, the Table 4.2
  quarter cars, the chapters' settings;
- :mod:`.tables` -- the thesis's tables reproduced cell by cell;
- :mod:`.studies` -- the chapter studies (a Chapter 2 and a Chapter 3
  crossing, :mod:`.crossings`; the roughness and quarter-car Monte Carlo sweeps,
  :mod:`.roughness_mc`, :mod:`.quarter_car_mc`);
- :mod:`.figures` -- the thesis's figures drawn from those results (one module per
  chapter, :mod:`.figures_ch2` ... :mod:`.figures_ch4`, and the shared :mod:`.figure_style`);
- :mod:`.calibration` -- recovering the unprinted half-car geometry;
- :mod:`.panels` -- the chapter notebooks' live panels.

The modelling modules of :mod:`bvi_lib` hold no thesis data; everything
here is re-exported, so ``from bvi_lib import thesis; thesis.chapter3_bridge()``
reads as before.

Only :mod:`.params` is imported with the package; the other modules (and
the names they export) are imported on first use (:func:`__getattr__`):
the studies, tables and panels bring pandas, ipywidgets and IPython, which
a crossing does not need.
"""
from ...infra.lazy import lazy_getattr as _lazy_getattr
from .params import (
                     A_T21,
                     CH2_DT,
                     CH2_ZETA,
                     CH3_POINT_A,
                     CH3_POINT_B,
                     CH3_SETTLEMENT,
                     CH4_HALF_CAR_SPEED,
                     CH4_LEVELS,
                     E_T21,
                     EI_CH3,
                     EI_G_CH4,
                     FC_CH4,
                     I_T21,
                     M_CH3,
                     M_CH4,
                     MO_CH4,
                     MO_T21,
                     P_CH4,
                     P_T21,
                     RHO_T21,
                     RITZ_FUNCTIONS,
                     SETTLEMENT_SUPPORT,
                     THESIS_S1,
                     THESIS_HOURS,
                     THESIS_NLGEOM_FACTOR,
                     THESIS_S2,
                     chapter3_bridge,
                     chapter4_bridge,
                     half_car,
                     table_2_1_bridge,
                     table_2_3_bridge,
                     table_4_2_quarter_car,
)

__all__ = [
    "figures", "panels", "fit_half_car_geometry", "fit_nlgeom_restraint", "nlgeom_errors", "THESIS_NLGEOM_FACTOR", "A_T21", "CH2_DT", "CH2_ZETA", "CH3_POINT_A", "CH3_POINT_B",
    "CH3_SETTLEMENT", "CH4_HALF_CAR_SPEED", "CH4_LEVELS", "E_T21", "EI_CH3", "EI_G_CH4", "FC_CH4", "I_T21",
    "M_CH3", "M_CH4", "MO_CH4", "MO_T21", "P_CH4", "P_T21", "RHO_T21", "RITZ_FUNCTIONS", "SETTLEMENT_SUPPORT",
    "THESIS_S1", "THESIS_HOURS", "THESIS_S2", "chapter3_bridge", "chapter4_bridge", "half_car",
    "table_2_1_bridge", "table_2_3_bridge", "table_4_2_quarter_car", "Chapter2Crossing", "Chapter3Crossing",
    "QuarterCarSpectra", "RoughnessMonteCarlo", "cached_quarter_car_spectra", "cached_roughness_monte_carlo", "chapter2_crossing", "chapter3_crossing",
    "quarter_car_spectra", "roughness_monte_carlo", "TABLE_3_2", "TABLE_3_2_COLUMNS", "TOL_EXACT",
    "comparison_frame", "describe", "frequency_table", "table_2_4_cells", "table_3_2_cells",
    "table_4_3_cells", "table_4_3_frame", "tol_ritz",
]

#: Names imported on first use: name -> the module of this package that defines it.
_LAZY = {
    "fit_half_car_geometry": "calibration", "fit_nlgeom_restraint": "calibration", "nlgeom_errors": "calibration",
    "Chapter2Crossing": "studies", "Chapter3Crossing": "studies",
    "QuarterCarSpectra": "studies", "RoughnessMonteCarlo": "studies",
    "cached_quarter_car_spectra": "studies", "cached_roughness_monte_carlo": "studies",
    "chapter2_crossing": "studies", "chapter3_crossing": "studies", "quarter_car_spectra": "studies",
    "roughness_monte_carlo": "studies", "TABLE_3_2": "tables", "TABLE_3_2_COLUMNS": "tables",
    "TOL_EXACT": "tables", "comparison_frame": "tables", "describe": "tables", "frequency_table": "tables",
    "table_2_4_cells": "tables", "table_3_2_cells": "tables", "table_4_3_cells": "tables",
    "table_4_3_frame": "tables", "tol_ritz": "tables",
}

#: Modules of this package imported on first use.
_MODULES = ("calibration", "figures", "panels", "peaks", "studies", "tables")


#: The modules of :data:`_MODULES` and the names of :data:`_LAZY`, imported on first access.
__getattr__ = _lazy_getattr(__name__, _LAZY, _MODULES)


def __dir__():
    return sorted(set(globals()) | set(__all__))
