"""bvi_lib: vehicle-bridge interaction with prestress loss and foundation
settlement, reproducing Zhong (2016, NDSU).

Units SI; vertical displacement upward positive; P compression positive;
settlement downward positive (see :mod:`bvi_lib.bridge`).  The thesis's own
parameter sets, tables and studies live in :mod:`bvi_lib.thesis`.
"""
from . import cache, plotting, thesis
from .bridge import Bridge, G, Prestress
from .cache import cached
from .metrics import (amplitude_spectrum, detectability, extremes, impact_factor, linear_r2, peak_error, peak_statistics, rms,
                      spectral_peak, traversed_spectrum)
from .modal import ModalBasis, modal_analysis
from .precompute import Precomputation, PrecomputationCache
from .report import compare, verdict
from .rigidity import effective_rigidity
from .road import ISO_CLASSES, FunctionRoad, Road, RoadProfile, RoadSum
from .road_features import Bump, Joint, Pothole, joints_at_supports
from .road_record import MeasuredRoad
from .simulate import ConvergenceError, SimulationResult, simulate
from .statics import (
                      beam_column_deflection,
                      gravity_deflection,
                      initial_deflection,
                      prestress_camber,
                      settlement_deflection,
                      settlement_membrane_tension,
                      static_deflection,
)
from .sweep import SweepError, SweepResult, sweep
from .tables import read_table
from .vehicles import HalfCar, MovingForce, QuarterCar, RigidBar

__all__ = [
    "G", "Bridge", "Prestress", "cached", "amplitude_spectrum", "detectability", "extremes", "impact_factor", "linear_r2", "peak_error", "peak_statistics",
    "rms", "spectral_peak", "traversed_spectrum", "ModalBasis", "modal_analysis", "Precomputation", "PrecomputationCache", "compare", "verdict", "effective_rigidity",
    "ISO_CLASSES", "RoadProfile", "Road", "RoadSum", "FunctionRoad", "MeasuredRoad", "Bump", "Pothole", "Joint",
    "joints_at_supports", "ConvergenceError", "SimulationResult", "simulate", "beam_column_deflection",
    "gravity_deflection", "initial_deflection", "prestress_camber", "settlement_deflection",
    "settlement_membrane_tension", "static_deflection", "SweepError", "SweepResult", "sweep", "read_table", "HalfCar", "MovingForce",
    "QuarterCar", "RigidBar", "cache", "plotting", "thesis",
]
