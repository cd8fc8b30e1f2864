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

#: Old module name -> new module name (filled by tools/restructure.py; empty on the flat tree).
MOVED: dict = {}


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
