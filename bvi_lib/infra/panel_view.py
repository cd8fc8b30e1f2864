"""How a live panel draws (:class:`View`: axes and artists made once, data set on them per move),
y limits that move as little as possible (:func:`steady_ylim`) and the tick-label room a layout
leaves (:func:`tick_room`).  Knows no physics; the panel
itself is :class:`bvi_lib.infra.panels.Panel`.
"""
from __future__ import annotations

import numpy as np

from .checks import check_array, check_real


class View:
    """How a panel draws: axes and artists made once, data set on them per move.

    Subclasses implement :meth:`setup` (create axes, empty lines, labels,
    fixed x limits) and :meth:`update` (``set_data`` on the artists of
    :meth:`setup`).  Updating artists of a persistent figure is several
    times cheaper than drawing a new figure per move, and fixed limits let
    two states be compared by eye.
    """

    figsize = (11.0, 3.4)

    def setup(self, fig) -> None:                      # pragma: no cover - interface
        raise NotImplementedError

    def update(self, data, values: dict, previous) -> None:   # pragma: no cover - interface
        """Show `data` for `values`; `previous` is ``(data, values)`` of the last state drawn, or None."""
        raise NotImplementedError


def steady_ylim(ax, *arrays, margin: float = 0.08, fill: float = 0.4) -> None:
    """Set the y limits of `ax` for `arrays` (finite values), moving them as little as possible.

    The limits stay as they are while the data fit inside and fill at least
    `fill` of the height; otherwise they are fitted to the data (with a
    `margin`).  Small moves of a control thus leave the axes still, so the
    previous state and the new one compare by eye, while a large change
    (another speed, another vehicle) never leaves the curves squashed flat.
    """
    check_real("margin", margin, 0.0)
    check_real("fill", fill, 0.0, 1.0)
    vals = [check_array(f"arrays[{i}]", a, ndim=None, finite=False).ravel() for i, a in enumerate(arrays)]
    vals = [v[np.isfinite(v)] for v in vals]
    vals = [v for v in vals if v.size]
    if not vals:
        return
    lo, hi = min(v.min() for v in vals), max(v.max() for v in vals)
    span = max(hi - lo, 1e-12 + 1e-3 * max(abs(lo), abs(hi)))
    if getattr(ax, "_bvi_steady", False):
        cur_lo, cur_hi = ax.get_ylim()
        if cur_lo <= lo and hi <= cur_hi and span >= fill * (cur_hi - cur_lo):
            return
    ax.set_ylim(lo - margin * span, hi + margin * span)
    ax._bvi_steady = True


def tick_room(fig) -> tuple:
    """The longest tick label (with its offset text) of each axis of `fig`, in characters, for its
    current limits: the room the layout must leave.  A move whose new limits need no longer labels keeps
    the last layout (a redraw of the static part without the layout engine: ~2x cheaper), so the
    axes do not jump either."""
    out = []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            fmt = axis.get_major_formatter()
            labels = fmt.format_ticks(list(axis.get_major_locator()()))
            offset = fmt.get_offset() if hasattr(fmt, "get_offset") else ""
            out.append(max((len(t) for t in labels), default=0) + len(offset))
    return tuple(out)
