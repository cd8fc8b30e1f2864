"""The project's figure and table style, saving a figure, and the plots of
the core result types (:meth:`ModalBasis.plot_modes`,
:meth:`SimulationResult.plot` call :func:`plot_modes`, :func:`plot_crossing`).

Every notebook starts with :func:`notebook_style` and ends a figure cell
with :func:`save`, so that the figures of all chapters look alike (grid,
font size, resolution) and land in one directory with predictable names.
Tables are ``pandas.DataFrame`` objects; :func:`notebook_style` sets the
display options under which they render in full (no "..." rows) as HTML.

Units follow :mod:`bvi_lib`: axis labels carry the unit in brackets, the
vertical displacement is upward positive.

matplotlib and pandas are imported by the functions that use them, so that
importing :mod:`bvi_lib` (whose result types link their plots here) does not
load them (0.6 of the former 2.0 s import, by ``python3 -X importtime``).
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

#: The figure style of every notebook (matplotlib rcParams).
STYLE = {"figure.dpi": 110, "axes.grid": True, "font.size": 10, "legend.fontsize": 8}

#: Table display options: long thesis tables shown whole, four significant decimals.
TABLE_OPTIONS = {"display.max_rows": 500, "display.max_columns": 50, "display.width": 250,
                 "display.precision": 4}


def notebook_style() -> None:
    """Apply :data:`STYLE` to matplotlib and :data:`TABLE_OPTIONS` to pandas."""
    import matplotlib as mpl
    import pandas as pd

    mpl.rcParams.update(STYLE)
    for key, value in TABLE_OPTIONS.items():
        pd.set_option(key, value)


def save(fig, name: str, figure_dir, close: bool = False) -> None:
    """Lay out `fig` tightly (unless it has a layout engine) and write it to ``figure_dir / name``.

    The file is written through :func:`bvi_lib.infra.cache.write_atomic` (a temporary
    name in the same directory, then renamed), so a figure is either the old one
    or the new one, never half written; temporaries left there by a killed run
    (older than :data:`bvi_lib.infra.cache.STALE_SECONDS`) are removed first.  Nothing is returned, so a notebook cell ending in ``save(...)``
    shows the figure and no value.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    name : str
        File name with its extension (``.png``, ``.pdf``, ``.svg``), no directory.
    figure_dir : str or pathlib.Path
        Created if missing.
    close : bool
        Close the figure after saving (not shown inline; for figure series).
    """
    if not hasattr(fig, "savefig"):
        raise TypeError(f"fig must be a matplotlib Figure, got {type(fig).__name__}")
    if not isinstance(name, str) or not name or Path(name).name != name:
        raise ValueError(f"name must be a bare file name such as 'fig.png', got {name!r}")
    suffix = Path(name).suffix.lower()
    if suffix not in (".png", ".pdf", ".svg"):
        raise ValueError(f"name must end in .png, .pdf or .svg, got {name!r}")
    out_dir = Path(figure_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if fig.get_layout_engine() is None:            # a figure with its own layout (constrained) keeps it
        fig.tight_layout()
    from .cache import STALE_SECONDS, clean_stale_temporaries, write_atomic

    clean_stale_temporaries(out_dir)                # left by a killed run (``.<name>.*.tmp``)
    now = time.time()
    for old in out_dir.glob(f".{name}.*{suffix}"):   # the same, named as before write_atomic wrote figures
        try:
            if old.is_file() and now - old.stat().st_mtime > STALE_SECONDS:
                old.unlink()
        except OSError:
            pass
    write_atomic(out_dir / name, lambda fh: fig.savefig(fh, format=suffix[1:]), kept="the previous figure, if any, "
                 "is unchanged")
    if close:
        import matplotlib.pyplot as plt

        plt.close(fig)


def legends(axes, **kw) -> None:
    """Draw a legend on every axes of `axes` that has labelled artists.

    Parameters
    ----------
    axes : matplotlib Axes or array of Axes
    **kw
        Passed to ``Axes.legend`` (e.g. ``loc``, ``ncol``).
    """
    for ax in getattr(axes, "flat", [axes] if hasattr(axes, "legend") else axes):
        if ax.get_legend_handles_labels()[1]:
            ax.legend(**kw)


def _axes(axes, n: int, figsize, **subplot_kw):
    """`axes` flattened, or n new axes in one row-major figure."""
    if axes is None:
        import matplotlib.pyplot as plt

        rows = 1 if n <= 3 else 2
        _, axes = plt.subplots(rows, -(-n // rows), figsize=figsize, squeeze=False, **subplot_kw)
    flat = list(getattr(axes, "flat", axes))
    if len(flat) < n:
        raise ValueError(f"axes must hold at least {n} axes, got {len(flat)}")
    return flat[:n]


def plot_modes(modes, n: int = 4, x=None, axes=None, **line_kw):
    """Draw the first `n` mass-normalised mode shapes of a modal basis, one per axes.

    Parameters
    ----------
    modes : ModalBasis
    n : int
        Number of modes (1 .. modes.n_modes).
    x : array_like, optional
        Positions (m); default 721 points over the bridge.
    axes : sequence of Axes, optional
        Draw into these (e.g. the axes returned by a previous call, to
        compare two bases); default a new figure.
    **line_kw
        Passed to ``Axes.plot`` (``label``, ``ls``, ``color`` ...).

    Returns
    -------
    list of Axes
    """
    if not 1 <= int(n) <= modes.n_modes:
        raise ValueError(f"n must be within 1..{modes.n_modes} (the basis's modes), got {n!r}")
    x = np.linspace(0.0, modes.bridge.length, 721) if x is None else np.asarray(x, dtype=float)
    new = axes is None
    axes = _axes(axes, int(n), (9, 5), sharex=True)
    W = modes.shapes(x)
    for i, ax in enumerate(axes):
        ax.plot(x, W[i], **line_kw)
        if new:
            ax.set(title=f"mode {i + 1}: {modes.frequencies_hz[i]:.2f} Hz", ylabel=r"$W_i$ [m/$\sqrt{\mathrm{kg}}$]",
                   xlabel="x [m]" if ax.get_subplotspec().is_last_row() else "")
    return axes


def plot_crossing(res, x: float, axes=None, absolute: bool = False, **line_kw):
    """Draw a crossing: bridge displacement at `x`, body acceleration, contact forces against time.

    Parameters
    ----------
    res : SimulationResult
    x : float
        Where the bridge displacement is taken (m).
    axes : sequence of 3 Axes, optional
        Draw into these (to overlay runs); default a new figure.
    absolute : bool
        Displacement with the initial deflection (else from static equilibrium).
    **line_kw
        Passed to ``Axes.plot``; a ``label`` is suffixed per tire in the force panel.

    Returns
    -------
    list of Axes
    """
    new = axes is None
    axes = _axes(axes, 3, (12, 3.4))
    label = line_kw.pop("label", None)
    axes[0].plot(res.time, 1e3 * res.bridge_displacement(x, absolute=absolute), label=label, **line_kw)
    axes[1].plot(res.time, res.vehicle_acceleration, label=label, **line_kw)
    names = ["front", "rear"] if res.contact_forces.shape[1] == 2 else [f"axle {k + 1}" for k in range(res.contact_forces.shape[1])]
    for k, name in enumerate(names):
        axes[2].plot(res.time, res.contact_forces[:, k] / 1e3, label=f"{label}, {name}" if label else name, **line_kw)
    if new:
        axes[0].set(xlabel="t [s]", ylabel=f"w({x:g} m, t) [mm] (up +)", title="bridge")
        axes[1].set(xlabel="t [s]", ylabel="body acceleration [m/s$^2$]", title="vehicle (first)")
        axes[2].set(xlabel="t [s]", ylabel="force on the bridge [kN] (up +)", title="contact forces")
    return axes
