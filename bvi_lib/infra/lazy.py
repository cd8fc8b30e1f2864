"""Names of a package imported on first use: the module ``__getattr__`` (PEP 562) that the facade
:mod:`bvi_lib` and :mod:`bvi_lib.studies.thesis` share.

A package lists the names it exports lazily (name -> the submodule that defines it) and the
submodules it imports on first access; :func:`lazy_getattr` makes its ``__getattr__``.  The value
found is then stored in the package's namespace (its ``__dict__``, not through ``setattr``: the
facade's module class refuses to replace a function by a module of the same name), so each name
is looked up once.  Knows no physics.
"""
from __future__ import annotations

import importlib
import importlib.util
import sys


def lazy_getattr(package: str, names: dict, modules=(), any_submodule: bool = False):
    """The module ``__getattr__`` of `package`.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    names : dict {str: str}
        Exported name -> the submodule (relative to `package`, dotted) that defines it.
    modules : collection of str
        Submodules imported on first access of ``package.<name>``.
    any_submodule : bool
        Also import any other submodule whose name does not start with ``_`` (the facade:
        ``bvi_lib.identify``, ``bvi_lib.plotting`` through the old paths).

    Returns
    -------
    callable (name) -> object
        Raises AttributeError naming `package` for anything else.
    """
    def __getattr__(name):
        if name in names:
            value = getattr(importlib.import_module(f".{names[name]}", package), name)
        elif name in modules or (any_submodule and not name.startswith("_")
                                 and importlib.util.find_spec(f"{package}.{name}") is not None):
            value = importlib.import_module(f".{name}", package)
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        vars(sys.modules[package])[name] = value
        return value

    __getattr__.__doc__ = (f"``{package}.<name>`` for the lazily imported names ({', '.join(sorted(names))}) "
                           f"and submodules, imported on first access and then kept as ordinary attributes.")
    return __getattr__
