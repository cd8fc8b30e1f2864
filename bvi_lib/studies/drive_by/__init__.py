"""Drive-by identification, one job per module:

- :mod:`~bvi_lib.studies.drive_by.passes`: the forward model of a pass (a car arriving from the road,
  recorded on the approach and on the bridge) and the superposition of its static profile;
- :mod:`~bvi_lib.studies.drive_by.features`: the features of a pass (linear profile cosines, approach band powers);
- :mod:`~bvi_lib.studies.drive_by.tables`: the simulated tables behind the posterior (cached, through the sweeps);
- :mod:`~bvi_lib.studies.drive_by.posterior`: the posterior of the ridden profile (camber level, settlement),
  the vehicle, the prestress level under priors, and the fit check;
- :mod:`~bvi_lib.studies.drive_by.studies`: the spectral estimator's studies (calibration, budget, demos);
- :mod:`~bvi_lib.studies.drive_by.robustness`: coverage of the profile posterior under perturbations;
- :mod:`~bvi_lib.studies.drive_by.figures`, :mod:`~bvi_lib.studies.drive_by.panel`: figures and the live panel.

Nothing is imported here until a name is asked for (``drive_by.base_model`` imports
:mod:`.studies`, ``drive_by.profile_tables`` :mod:`.tables`, ...): the live panel needs neither
pandas nor scipy.stats, which the studies and the profile posterior import.
"""
import importlib

#: The spectral estimator's studies keep their names here (``drive_by.calibrate``, ...).
_STUDIES = ("HYPOTHESES", "LEVELS", "BUDGET_FACTORS", "Calibration", "base_model", "bridge_map", "road_map",
            "calibrate", "cached_calibration", "budget", "hypothesis_frequencies", "frequency_table",
            "line_frequencies", "information", "information_share", "yang_demo", "approach_demo")
#: Where every public name of the package lives.
_WHERE = {**{name: "studies" for name in _STUDIES}, "PassRecord": "passes", "PassSetup": "passes",
          "VehiclePrior": "tables", "profile_tables": "tables", "BridgePriors": "posterior",
          "DriveByPosterior": "posterior", "FitWarning": "posterior", "SettlementPrior": "posterior",
          "drive_by_posterior": "posterior"}

__all__ = list(_WHERE)


def __getattr__(name):
    if name in _WHERE:
        value = getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
        globals()[name] = value
        return value
    try:
        return importlib.import_module(f"{__name__}.{name}")          # a submodule: drive_by.panel
    except ModuleNotFoundError as exc:
        if exc.name != f"{__name__}.{name}":
            raise
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_WHERE))
