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
"""
from .studies import *  # noqa: F401,F403  (the spectral estimator's studies keep their names)
from .studies import __all__ as _studies_all
from .passes import PassRecord, PassSetup
from .tables import VehiclePrior, profile_tables
from .posterior import BridgePriors, DriveByPosterior, FitWarning, SettlementPrior, drive_by_posterior

__all__ = list(_studies_all) + ["PassRecord", "PassSetup", "VehiclePrior", "profile_tables", "BridgePriors",
                                "DriveByPosterior", "FitWarning", "SettlementPrior", "drive_by_posterior"]
