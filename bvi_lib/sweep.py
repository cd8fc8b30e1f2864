"""Parameter sweeps: call a function over the Cartesian product of a grid.

A text progress bar (tqdm, on stderr) is shown in interactive use; it is
suppressed when the environment variable ``BVI_QUIET`` is set (``python3 -m
bvi_lib reproduce`` and the test session set it), so papermill and nbval
runs stay quiet.  It is never a widget: a widget progress bar would leave
widget views in a saved notebook ("model not found" when reopened).
"""
from __future__ import annotations

import itertools
import os


def _quiet() -> bool:
    return bool(os.environ.get("BVI_QUIET"))


def sweep(func, grid: dict, progress: bool | None = None, desc: str = "") -> list:
    """Evaluate ``func(**params)`` for every combination of `grid`.

    Parameters
    ----------
    func : callable
        Called with one keyword per grid entry; returns anything.
    grid : dict {name: sequence}
        Values of each parameter; the product is taken in insertion order.
    progress : bool, optional
        Show a progress bar (default: unless ``BVI_QUIET`` is set).

    Returns
    -------
    list of dict
        One per combination: the parameters plus ``"result"``.
    """
    if not callable(func):
        raise TypeError(f"func must be callable, got {type(func).__name__}")
    if not isinstance(grid, dict):
        raise TypeError(f"grid must be a dict {{name: sequence of values}}, got {type(grid).__name__}")
    for k, v in grid.items():
        if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
            raise TypeError(f"grid[{k!r}] must be a sequence of values, got {v!r:.40}")
    if progress is not None and not isinstance(progress, bool):
        raise TypeError(f"progress must be True, False or None, got {progress!r}")
    names = list(grid)
    combos = list(itertools.product(*(list(grid[n]) for n in names)))
    show = (not _quiet()) if progress is None else progress
    it = combos
    if show:
        import sys

        from tqdm.std import tqdm

        it = tqdm(combos, desc=desc or "sweep", leave=False, file=sys.stderr)
    out = []
    for values in it:
        params = dict(zip(names, values))
        out.append(dict(params, result=func(**params)))
    return out

