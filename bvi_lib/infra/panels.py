"""Interactive panels (controls + one figure) that stay live and cannot stall a headless run.

Why not ``ipywidgets.interact``
-------------------------------
``interact``/``interactive`` run their callback inside an ``Output`` widget
that *captures* the callback's display messages (the kernel sets the
widget's ``msg_id`` state and routes outputs to it).  Executed by nbclient
(papermill, nbval's sibling tools, Voilà) that capture traffic arrives while
the cell is still executing, and nbclient can then wait forever for the
cell's reply (nbclient #312, nbconvert #2029, papermill #723): the project's
``reproduce`` hung that way at the first live panel.

A :class:`Panel` avoids the mechanism instead of racing it:

- the numerics are a function ``compute(**values)`` (remembered per state),
  the drawing a :class:`View` that makes its axes and artists once and sets
  new data on them; the figure is rendered to PNG and shown in an
  ``ipywidgets.Image`` -- an update is one state change of that widget,
  never an output capture or a display message from a callback;
- the default figure is drawn at *build* time, at top level of the cell, so
  an exception fails the cell (papermill, nbval) instead of disappearing
  into a callback; an exception during a later move is shown in the panel
  in red and logged, and the controls stay usable;
- headless (environment variable ``BVI_PANELS=static``, which ``python3 -m
  bvi_lib reproduce`` and the test session set) :meth:`Panel.show` displays
  the default figure as a static PNG and creates no widget at all, so the
  stored notebooks hold no widget state and no comm traffic reaches nbclient.

What makes a move fast (measured in Chromium, tools/browser_panels.py):
the figure persists (layout computed once, artists updated with
``set_data``), the PNG is an Agg draw plus a level-1 zlib encode (~40 ms
instead of ~160 ms through ``savefig``), states are remembered, reference
curves are computed once, and y limits move only when the data leave them
or fill too little of them (:func:`steady_ylim`), so small moves leave the
axes still and the previous state, drawn faintly, compares by eye.
Controls without effect in a state are disabled (``inactive``).

Every panel is tested at its default and at the extremes of each control
(``Panel.cases``), and the live widget path by moving the controls
in-process (tests/test_panels.py) and in a real browser (tests/test_browser.py).
"""
from __future__ import annotations

import copy
import io
import os
import sys
import time
import traceback

import ipywidgets as w
import numpy as np
from IPython.display import Image, Markdown, display
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image as PILImage

from .checks import check_bool, check_callable, check_instance, check_int, check_keywords, check_real, check_text
# a panel's parts, one module each; their public names stay importable from here
from .controls import CONTROL_WIDTH, Control  # noqa: F401
from .panel_view import View, steady_ylim, tick_room  # noqa: F401

#: The status line's text before the first move: it holds the line's height from the start, so the
#: figure does not jump when the first "redrawn in ..." appears.
STATUS_IDLE = ("<span style='color:#888; font-size:85%'>move a control: the figure redraws when you "
               "release it, the previous state faint</span>")

#: Environment variable choosing how :meth:`Panel.show` renders: ``live``
#: (default: ipywidgets) or ``static`` (a PNG of the default state).
PANELS_ENV = "BVI_PANELS"


def live_default() -> bool:
    """True unless ``BVI_PANELS=static`` (headless runs)."""
    mode = os.environ.get(PANELS_ENV, "live").strip().lower()
    if mode not in ("live", "static"):
        raise ValueError(f"{PANELS_ENV} must be 'live' or 'static', got {mode!r}")
    return mode == "live"


class Panel:
    """Controls and a figure: ``compute(**values)`` gives the data, a :class:`View` shows it.

    Parameters
    ----------
    compute : callable (**values) -> data
        The numerics (simulations), one keyword per control.  Results are
        kept for the last `memory` states, so returning to a state is
        immediate.
    view : View
        Draws `data` on a persistent figure (see :class:`View`).
    controls : sequence of Control
    inactive : callable (values) -> set of str, optional
        Controls that have no effect in a state (e.g. the road seed on a
        smooth road): shown disabled, and left out of the memory key.
    dpi : float
        Resolution of the image shown.
    name : str
        CSS class ``bvi-panel-<name>`` of the live panel (for browser tests).
    memory : int
        States remembered.
    fixed : dict, optional
        Values of compute/view keywords that have no control (a smaller
        panel of a larger one).
    prefetch : bool
        Whether the first :meth:`render` also computes the state at both
        ends of every control (:meth:`cases`; default True).  False for a
        panel whose states cost seconds (the drive-by panel): it opens with
        its default state only.

    Notes
    -----
    Redraw path of a move: ``compute`` (memoised), ``view.update`` on the
    persistent figure (layout computed once, at the first draw) and a PNG
    written with fast compression; the status line says "computing..."
    meanwhile and the time taken afterwards.
    """

    def __init__(self, compute, view, controls, inactive=None, dpi=90, name="panel", memory=64, fixed=None,
                 prefetch=True):
        check_callable("compute", compute, "(keyword per control -> data)")
        check_instance("view", view, View, "(a subclass of bvi_lib.infra.panels.View)")
        if isinstance(controls, (str, bytes, dict)) or not hasattr(controls, "__iter__"):
            raise TypeError(f"controls must be a list of Control, got {type(controls).__name__}")
        controls = tuple(controls)
        for i, c in enumerate(controls):
            check_instance(f"controls[{i}]", c, Control, "(Control.slider, .log or .choice)")
        if not controls:
            raise ValueError("controls must hold at least one Control")
        if fixed is not None and not isinstance(fixed, dict):
            raise TypeError(f"fixed must be a dict {{keyword: value}} or None, got {type(fixed).__name__}")
        if inactive is not None:
            check_callable("inactive", inactive, "(values -> set of control names)")
        self.compute, self.view = compute, view
        self.prefetch = check_bool("prefetch", prefetch)
        self.fixed = dict(fixed or {})
        self.controls = controls
        names = [c.name for c in self.controls]
        if len(set(names)) != len(names):
            raise ValueError(f"control names must be unique, got {names}")
        check_keywords("compute", compute, names + [k for k in self.fixed if k not in names])
        self.inactive = inactive or (lambda values: set())
        self.dpi = check_real("dpi", dpi, 0.0, 1000.0, lo_open=True)
        self.name = check_text("name", name)
        self.memory = check_int("memory (states remembered)", memory, 1)
        self._memo = {}
        self._fig = None
        self._background = None
        self._room = ()                                 # tick label lengths the layout was made for
        self._previous = None
        self._box = None
        self._image = self._status = None
        self._widgets = {}
        self._error = ""
        self.last_redraw_s = float("nan")

    # --- computing and drawing (used by the notebooks, the tests and the widgets) -----
    @property
    def defaults(self) -> dict:
        return {c.name: c.default for c in self.controls}

    def _values(self, values) -> dict:
        unknown = set(values) - set(self.defaults) - set(self.fixed)
        if unknown:
            raise TypeError(f"unknown panel control(s) {sorted(unknown)}; controls: {sorted(self.defaults)}")
        controls = {c.name: c for c in self.controls}
        values = {k: controls[k].check(v) if k in controls else v for k, v in values.items()}
        return {**self.fixed, **self.defaults, **values}

    def data(self, **values):
        """``compute`` for `values` (missing controls at their defaults), remembered."""
        values = self._values(values)
        off = self.inactive(values)
        key = tuple((k, v) for k, v in sorted(values.items()) if k not in off)
        if key not in self._memo:
            if len(self._memo) >= self.memory:
                self._memo.pop(next(iter(self._memo)))
            self._memo[key] = self.compute(**values)
        return self._memo[key]

    def figure(self, **values):
        """A new figure of the state `values` (no previous state drawn)."""
        values = self._values(values)
        fig = Figure(figsize=self.view.figsize, dpi=self.dpi, layout="constrained")
        view = copy.copy(self.view)                    # its own artists: a live panel on screen is not touched
        view.setup(fig)
        view.update(self.data(**values), values, None)
        return fig

    def png(self, **values) -> bytes:
        """PNG bytes of :meth:`figure`."""
        return _png(self.figure(**values), self.dpi)

    def cases(self) -> list:
        """The default state and every control at each of its extremes (test matrix)."""
        out = [{}]
        for c in self.controls:
            out += [{c.name: v} for v in c.extremes() if v != c.default]
        return out

    def render(self, **values) -> bytes:
        """PNG of `values` on the persistent figure, with the previous state faint.

        The first call also computes the state at both ends of every control
        (:meth:`cases`, remembered; unless ``prefetch=False``), so moving to an end is immediate.  Blitted: the static part of the
        figure (axes, ticks, labels, grid) is drawn once and kept as a bitmap; a move redraws only the data lines,
        legends and titles over it.  The static part is drawn again when the
        view changed the axes limits (then with a fresh layout, for wider tick
        labels).
        """
        values = self._values(values)
        data = self.data(**values)
        if self._fig is None:
            self._fig = Figure(figsize=self.view.figsize, dpi=self.dpi, layout="constrained")
            FigureCanvasAgg(self._fig)
            self.view.setup(self._fig)
            for case in self.cases() if self.prefetch else ():   # the ends of every control: instant later
                self.data(**case)
            self.view.update(data, values, None)
            self._previous = (data, values)
            return self._blit(relayout=True)
        limits = self._limits()
        self.view.update(data, values, self._previous)
        self._previous = (data, values)
        return self._blit(relayout=limits != self._limits())

    def _limits(self):
        return [(ax.get_xlim(), ax.get_ylim()) for ax in self._fig.axes]

    @property
    def live_figure(self):
        """The persistent matplotlib ``Figure`` the view draws on (None before the first :meth:`render`)."""
        return self._fig

    def dynamic_artists(self) -> list:
        """What changes from move to move and is redrawn over the static bitmap (blitting): the
        lines, collections and titles of every axes of :attr:`live_figure`, and the legends."""
        out = []
        for ax in self._fig.axes:
            out += list(ax.lines) + list(ax.collections) + [ax.title]
            if ax.get_legend() is not None:
                out.append(ax.get_legend())
        return out + list(self._fig.legends)

    def _blit(self, relayout: bool) -> bytes:
        fig, canvas = self._fig, self._fig.canvas
        dynamic = self.dynamic_artists()
        for a in dynamic:
            a.set_animated(True)
        if relayout or self._background is None:
            room = tick_room(fig)
            if self._background is None or any(n > o for n, o in zip(room, self._room)):
                fig.set_layout_engine("constrained")   # wider tick labels: lay the figure out again
                self._room = room
            canvas.draw()                              # static part only (dynamic artists are animated)
            fig.set_layout_engine("none")
            self._background = canvas.copy_from_bbox(fig.bbox)
        else:
            canvas.restore_region(self._background)
        for a in dynamic:
            fig.draw_artist(a)
        return encode_png(canvas)

    # --- widgets ---------------------------------------------------------------
    def widget(self):
        """The live panel (built once): controls, status line and image."""
        if self._box is None:
            png = self.render()                       # at top level: an error fails the cell
            width = int(round(self.view.figsize[0] * self.dpi))            # shown at its own size, never upscaled
            self._image = w.Image(value=png, format="png", width=str(width), layout=w.Layout(max_width="100%"))
            self._status = w.HTML(value=STATUS_IDLE, layout=w.Layout(min_height="1.8em"))
            self._widgets = {c.name: c.widget() for c in self.controls}
            for wid in self._widgets.values():
                wid.observe(self._on_change, names="value")
            self._apply_inactive({**self.fixed, **self.defaults})
            ctl = list(self._widgets.values())
            half = (len(ctl) + 1) // 2
            self._box = w.VBox([w.HBox([w.VBox(ctl[:half]), w.VBox(ctl[half:])]), self._status, self._image])
            self._box.add_class("bvi-panel")
            self._box.add_class(f"bvi-panel-{self.name}")
        return self._box

    @property
    def widgets(self) -> dict:
        """The live panel's control widgets, ``{control name: ipywidget}`` (empty before :meth:`widget`);
        setting a widget's ``value`` is a move of the user (redraws the image, updates the status)."""
        return self._widgets

    @property
    def image(self):
        """The live panel's ``ipywidgets.Image`` (its ``value`` is the PNG shown; None before :meth:`widget`)."""
        return self._image

    @property
    def status(self):
        """The live panel's status line, an ``ipywidgets.HTML`` ("computing...", "redrawn in ... ms",
        "redraw failed: ..."; None before :meth:`widget`)."""
        return self._status

    @property
    def values(self) -> dict:
        """Current control values (defaults before the widget is built)."""
        if self._box is None:
            return {**self.fixed, **self.defaults}
        return {**self.fixed, **{n: wid.value for n, wid in self._widgets.items()}}

    @property
    def error(self) -> str:
        """Text of the last redraw error shown in the panel ('' if none)."""
        return self._error

    def say(self, text: str) -> None:
        """Tell the user what a long computation is doing: the live panel's status line, and stderr
        (seen in the notebook while the panel is being built, and in the server's log)."""
        print(text, file=sys.stderr, flush=True)
        if self._status is not None:
            self._status.value = f"<span style='color:#555'><i>{_escape(text)}</i></span>"

    def _apply_inactive(self, values):
        off = self.inactive(values)
        for n, wid in self._widgets.items():
            wid.disabled = n in off

    def _on_change(self, change=None):
        self._status.value = "<span style='color:#555'><i>computing&hellip;</i></span>"
        t0 = time.perf_counter()
        values = self.values
        try:
            self._apply_inactive(values)
            self._image.value = self.render(**values)
        except Exception:                              # noqa: BLE001 - shown, logged, panel stays usable
            self._error = traceback.format_exc()
            self._status.value = ("<pre style='color:#b00020; white-space:pre-wrap'>redraw failed:\n"
                                  + _escape(self._error) + "</pre>")
            print(self._error, file=sys.stderr)
        else:
            self._error = ""
            self.last_redraw_s = time.perf_counter() - t0
            self._status.value = (f"<span style='color:#888; font-size:85%'>redrawn in "
                                  f"{1e3 * self.last_redraw_s:.0f} ms (previous state faint where it compares)</span>")

    def show(self, live: bool | None = None):
        """Display the panel: live widgets, or (headless) a static PNG of the default state.

        Parameters
        ----------
        live : bool, optional
            Default from the environment (:func:`live_default`).
        """
        if live is None:
            live = live_default()
        check_bool("live", live)
        if live:
            display(self.widget())
            display(Markdown(self.controls_table()))
        else:
            display(Image(data=self.png()))
            display(Markdown("*Static view of the default state; open the notebook in "
                             "JupyterLab or Voilà to move the controls.*\n\n" + self.controls_table()))

    def controls_table(self) -> str:
        """A Markdown table of the controls: label, what it sets, range."""
        rows = ["| control | what it sets | default (range) |", "|---|---|---|"]
        for c in self.controls:
            rng = c.describe()[len(c.label):].strip()
            rows.append(f"| {c.label} | {c.help or '-'} | {rng} |")
        return "\n".join(rows)


def _png(fig, dpi) -> bytes:
    """PNG of `fig` at its own dpi: Agg draw of the figure as laid out, fast zlib level.

    About 4x faster than ``savefig`` (which re-creates the canvas and
    recomputes the bounding boxes on every call): ~35 ms draw + ~6 ms encode
    for a two-axes panel.
    """
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    return encode_png(fig.canvas)


def encode_png(canvas) -> bytes:
    """PNG bytes (fast zlib level 1, RGB) of what an Agg `canvas` holds now, without drawing it."""
    rgb = np.asarray(canvas.buffer_rgba())[..., :3]
    buf = io.BytesIO()
    PILImage.fromarray(rgb).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
