"""Old module paths keep working: ``import bvi_lib.vehicles`` is ``bvi_lib.model.vehicles``.

Issue 23 put the modules of :mod:`bvi_lib` into layer folders (``infra/``, ``model/``,
``solve/``, ``analysis/``, ``studies/``, ``present/``, ``app/``; ``tools/restructure.py`` did the
move).  Every path a user, a notebook or a stored cache may name from before the move is listed
in :data:`MOVED` (old name -> new name; a package entry covers its submodules, so
``bvi_lib.thesis.params`` is ``bvi_lib.studies.thesis.params``).

How: :class:`MovedFinder`, first on ``sys.meta_path``, answers only for the old names.  Its
loader imports the new module and hands the import system *that module object* (and gives it
back its own ``__spec__``), so

- ``import bvi_lib.vehicles as v`` and ``from bvi_lib.thesis.params import half_car`` work, and
  ``v is bvi_lib.model.vehicles`` (one module: a monkeypatch through either name is seen by all);
- the new module is imported lazily, on first use of the old name (``import bvi_lib`` does not
  load matplotlib or pandas because of an alias);
- functions and classes keep their new ``__module__``: pickle, cloudpickle (Dask) and
  :func:`bvi_lib.cache.from_storable` store the new name and still read an old one;
- numba's disk cache is keyed on the source file, which did not change by being aliased.

``bvi_lib.simulate`` and ``bvi_lib.sweep`` stay the functions when an old module of that name is
imported (see ``_Package.__setattr__`` in :mod:`bvi_lib`).
"""
from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys

#: Old module name -> new module name (written by tools/restructure.py).
MOVED: dict = {
    "bvi_lib.checks": "bvi_lib.infra.checks",
    "bvi_lib.cache": "bvi_lib.infra.cache",
    "bvi_lib.lock": "bvi_lib.infra.lock",
    "bvi_lib.cluster": "bvi_lib.infra.cluster",
    "bvi_lib.sweep": "bvi_lib.infra.sweep",
    "bvi_lib.plotting": "bvi_lib.infra.plotting",
    "bvi_lib.panels": "bvi_lib.infra.panels",
    "bvi_lib.tables": "bvi_lib.infra.data_tables",
    "bvi_lib.bridge": "bvi_lib.model.bridge",
    "bvi_lib.fe": "bvi_lib.model.fe",
    "bvi_lib.admissible": "bvi_lib.model.admissible",
    "bvi_lib.modal": "bvi_lib.model.modal",
    "bvi_lib.statics": "bvi_lib.model.statics",
    "bvi_lib.rigidity": "bvi_lib.model.rigidity",
    "bvi_lib.vehicles": "bvi_lib.model.vehicles",
    "bvi_lib.road": "bvi_lib.model.road",
    "bvi_lib.road_features": "bvi_lib.model.road_features",
    "bvi_lib.road_record": "bvi_lib.model.road_record",
    "bvi_lib.hermite": "bvi_lib.solve.hermite",
    "bvi_lib.newmark": "bvi_lib.solve.newmark",
    "bvi_lib.precompute": "bvi_lib.solve.precompute",
    "bvi_lib.simulate": "bvi_lib.solve.simulate",
    "bvi_lib.metrics": "bvi_lib.solve.metrics",
    "bvi_lib.forced": "bvi_lib.solve.forced",
    "bvi_lib.reference": "bvi_lib.solve.reference",
    "bvi_lib.warm": "bvi_lib.solve.warm",
    "bvi_lib.contact": "bvi_lib.analysis.contact",
    "bvi_lib.identify": "bvi_lib.analysis.identify",
    "bvi_lib.thesis": "bvi_lib.studies.thesis",
    "bvi_lib.drive_by": "bvi_lib.studies.drive_by",
    "bvi_lib.exercises": "bvi_lib.present.exercises",
    "bvi_lib.webpages": "bvi_lib.present.webpages",
    "bvi_lib.api": "bvi_lib.present.api",
    "bvi_lib.reproduce": "bvi_lib.app.reproduce",
    "bvi_lib.report": "bvi_lib.app.report",
    "bvi_lib.bench": "bvi_lib.app.bench",
    "bvi_lib.serve": "bvi_lib.app.serve",
}


def new_name(name: str, moved: dict | None = None) -> str | None:
    """The module that old name `name` now is (``None`` if `name` is not an old name): the longest
    entry of `moved` (default :data:`MOVED`) that is `name` or a package above it."""
    moved = MOVED if moved is None else moved
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        head = ".".join(parts[:i])
        if head in moved:
            return ".".join([moved[head]] + parts[i:])
    return None


class MovedFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds the old names of :data:`MOVED` (or of the mapping given) and loads them as the
    module of the new name (the same object)."""

    def __init__(self, moved: dict | None = None):
        self.moved = moved

    def find_spec(self, fullname, path=None, target=None):
        new = new_name(fullname, self.moved)
        if new is None or new == fullname:
            return None
        return importlib.util.spec_from_loader(fullname, self, is_package=False)

    def create_module(self, spec):
        module = importlib.import_module(new_name(spec.name, self.moved))
        # the import system sets __spec__ to the alias spec; exec_module gives the module its own back
        spec.loader_state = module.__spec__
        return module

    def exec_module(self, module):
        real = module.__spec__.loader_state if module.__spec__ is not None else None
        if real is not None:
            module.__spec__ = real


def install(finder: MovedFinder | None = None) -> MovedFinder:
    """Put `finder` (default: one for :data:`MOVED`) first on ``sys.meta_path``, once."""
    finder = finder or MovedFinder()
    for f in sys.meta_path:
        if type(f) is type(finder) and f.moved is finder.moved:
            return f
    sys.meta_path.insert(0, finder)
    return finder
