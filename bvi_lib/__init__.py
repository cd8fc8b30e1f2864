"""bvi_lib: vehicle-bridge interaction with prestress loss and foundation
settlement, reproducing Zhong (2016, NDSU).

Units SI; vertical displacement upward positive; P compression positive;
settlement downward positive (see :mod:`bvi_lib.bridge`).
"""
from .bridge import G, Bridge, Prestress
from .modal import ModalBasis, modal_analysis
from .report import compare
from .rigidity import effective_rigidity
from .statics import (gravity_deflection, initial_deflection, prestress_camber,
                      settlement_deflection, settlement_membrane_tension,
                      static_deflection)
from .tables import read_table
from . import thesis

__all__ = [
    "G", "Bridge", "Prestress", "ModalBasis", "modal_analysis", "compare",
    "effective_rigidity", "gravity_deflection", "initial_deflection",
    "prestress_camber", "settlement_deflection", "settlement_membrane_tension",
    "static_deflection", "read_table",
]

from .metrics import amplitude_spectrum, detectability, extremes, impact_factor, rms, spectral_peak
from .road import ISO_CLASSES, RoadProfile
from .simulate import ConvergenceError, SimulationResult, simulate
from .vehicles import HalfCar, MovingForce, QuarterCar, RigidBar

__all__ += ["amplitude_spectrum", "detectability", "extremes", "impact_factor", "rms", "spectral_peak",
            "ISO_CLASSES", "RoadProfile", "ConvergenceError", "SimulationResult", "simulate",
            "HalfCar", "MovingForce", "QuarterCar", "RigidBar"]
from .sweep import sweep

__all__ += ["sweep"]
from . import cache
from .cache import cached

__all__ += ["cached"]
