"""bvi_lib: vehicle-bridge interaction with prestress loss and foundation
settlement, reproducing Zhong (2016, NDSU).

Units SI; vertical displacement upward positive; P compression positive;
settlement downward positive (see :mod:`bvi_lib.model.bridge`).  The thesis's own
parameter sets, tables and studies live in :mod:`bvi_lib.studies.thesis`.

Importing the package loads only what a crossing needs (numpy, scipy,
numba); plotting (matplotlib), the thesis's studies and panels (pandas,
ipywidgets, IPython) and sweeps (pandas, tqdm, Dask) are imported on first
use of their names (:func:`__getattr__`): that halved the CPU time of a
process that imports the package (3.6 -> 1.7 s on a 2-core Xeon at 2.6 GHz,
load 15) and took its memory from 228 to 144 MiB.
"""
import importlib
import sys
import types

from . import moved

moved.install()                 # old module paths (before issue 23's layer folders) keep working

from .infra import cache             # noqa: E402
from .infra import lazy as _lazy
from .model.bridge import Bridge, G, Prestress
from .infra.cache import cached
from .solve.metrics import (amplitude_spectrum, detectability, extremes, impact_factor, linear_r2, peak_error, peak_statistics, rms,
                            spectral_peak, traversed_spectrum)
from .model.modal import ModalBasis, modal_analysis
from .solve.precompute import Precomputation, PrecomputationCache
from .app.report import compare, verdict
from .model.rigidity import effective_rigidity
from .model.road import ISO_CLASSES, FunctionRoad, Road, RoadProfile, RoadSum
from .model.road_features import Bump, Joint, Pothole, joints_at_supports
from .model.road_record import MeasuredRoad
from .solve.simulate import ConvergenceError, SimulationResult, simulate
from .solve.settings import Basis, Scenario, Solver
from .model.statics import (
                            beam_column_deflection,
                            gravity_deflection,
                            initial_deflection,
                            prestress_camber,
                            settlement_deflection,
                            settlement_membrane_tension,
                            static_deflection,
)
from .infra.data_tables import read_table
from .model.vehicles import HalfCar, MovingForce, QuarterCar, RigidBar
from .infra import cluster
from .solve import warm as _warm

# the Dask workers load the compiled kernels when a cluster starts (cluster.py itself knows no physics)
cluster.add_warm_up(_warm.warm_worker)

__all__ = [
    "G", "Bridge", "Prestress", "cached", "amplitude_spectrum", "detectability", "extremes", "impact_factor", "linear_r2", "peak_error", "peak_statistics",
    "rms", "spectral_peak", "traversed_spectrum", "ModalBasis", "modal_analysis", "Precomputation", "PrecomputationCache", "compare", "verdict", "effective_rigidity",
    "ISO_CLASSES", "RoadProfile", "Road", "RoadSum", "FunctionRoad", "MeasuredRoad", "Bump", "Pothole", "Joint",
    "joints_at_supports", "ConvergenceError", "SimulationResult", "simulate", "Basis", "Solver", "Scenario", "beam_column_deflection",
    "gravity_deflection", "initial_deflection", "prestress_camber", "settlement_deflection",
    "settlement_membrane_tension", "static_deflection", "SweepError", "SweepResult", "sweep", "read_table", "HalfCar", "MovingForce",
    "QuarterCar", "RigidBar", "cache", "plotting", "thesis",
]

#: Names imported on first use: name -> the submodule that defines it.
_LAZY = {"sweep": "infra.sweep", "SweepError": "infra.sweep", "SweepResult": "infra.sweep"}


#: ``bvi_lib.<name>`` for the names of :data:`_LAZY` and any public submodule (``thesis``, ``plotting``,
#: ``identify``...), imported on first access and then kept as ordinary attributes.
__getattr__ = _lazy.lazy_getattr(__name__, _LAZY, any_submodule=True)


def __dir__():
    return sorted(set(globals()) | set(__all__))


class _Package(types.ModuleType):
    """The package module: importing the submodule :mod:`bvi_lib.infra.sweep` (as :mod:`bvi_lib.studies.thesis`
    does) must not replace the function ``bvi_lib.sweep`` by the module of that name (the import
    system sets the parent's attribute); the function is then found by :func:`__getattr__`.  Nor
    does importing an old module path (:mod:`bvi_lib.moved`) replace a function of that name
    (``bvi_lib.simulate``)."""

    def __setattr__(self, name, value):
        if isinstance(value, types.ModuleType) and (
                name in _LAZY or not isinstance(self.__dict__.get(name, value), types.ModuleType)):
            return              # e.g. importing the old module path bvi_lib.simulate keeps the function
        super().__setattr__(name, value)

    def __reduce__(self):
        # pickled by name, as a plain module is: a closure that uses ``bvi`` can go to a Dask worker
        return importlib.import_module, (self.__name__,)


sys.modules[__name__].__class__ = _Package
