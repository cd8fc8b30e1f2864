"""One control of a live panel (:class:`Control`): a keyword of the panel's compute function, its
range or choices, its check, and the ipywidgets control that sets it.  Knows no physics; the panel
itself is :class:`bvi_lib.infra.panels.Panel`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import ipywidgets as w

from .checks import check_choice, check_int, check_real, check_text

#: Width of one control (label, slider track and readout).
CONTROL_WIDTH = "28em"

@dataclass(frozen=True)
class Control:
    """One control of a panel: a keyword of the draw function and its range.

    Build with :meth:`slider`, :meth:`log` or :meth:`choice`.

    Attributes
    ----------
    name : str
        Keyword passed to ``draw``.
    label : str
        Text beside the control (with its unit).
    default : int, float or str
    kind : {"slider", "log", "choice"}
    lo, hi, step : float
        Range and step (``log``: of the value itself, stepped in decades).
    options : tuple
        The choices (``choice``).
    fmt : str
        Readout format of a slider (e.g. ``".3f"``).
    help : str
        What the control sets, in words (shown as its tooltip and in the panel's table of controls).
    """

    name: str
    label: str
    default: object
    kind: str
    lo: float = 0.0
    hi: float = 0.0
    step: float = 0.0
    options: tuple = ()
    fmt: str = ""
    help: str = ""

    def __post_init__(self):
        check_text("name", self.name)
        if not self.name.isidentifier():
            raise ValueError(f"name must be a keyword of the compute function (an identifier), got {self.name!r}")
        check_text("label", self.label, allow_empty=True)
        check_text("fmt", self.fmt, allow_empty=True)
        if self.kind not in ("slider", "log", "choice"):
            raise ValueError(f"kind must be 'slider', 'log' or 'choice', got {self.kind!r}")
        if self.kind == "choice":
            if not self.options:
                raise ValueError(f"control {self.name!r}: options must hold at least one choice")
            if self.default not in self.options:
                raise ValueError(f"control {self.name!r}: default {self.default!r} not in {self.options}")
        else:
            for what in ("default", "lo", "hi", "step"):
                check_real(f"control {self.name!r}: {what}", getattr(self, what))
            if not (self.lo < self.hi and self.step > 0):
                raise ValueError(f"control {self.name!r}: need lo < hi and step > 0, "
                                 f"got lo={self.lo!r}, hi={self.hi!r}, step={self.step!r}")
            if not (self.lo <= self.default <= self.hi):
                raise ValueError(f"control {self.name!r}: default {self.default!r} outside [{self.lo}, {self.hi}]")
            if self.kind == "log" and self.lo <= 0:
                raise ValueError(f"control {self.name!r}: a log slider needs lo > 0, got {self.lo!r}")

    @classmethod
    def slider(cls, name, label, default, lo, hi, step, fmt="", help="") -> "Control":
        """Linear slider; integer-valued when default, lo, hi and step are ints."""
        return cls(name, label, default, "slider", lo, hi, step, fmt=fmt, help=help)

    @classmethod
    def log(cls, name, label, default, lo, hi, decades_step=0.05, fmt=".3g", help="") -> "Control":
        """Logarithmic slider from `lo` to `hi` (values, > 0), stepped in decades."""
        return cls(name, label, default, "log", lo, hi, decades_step, fmt=fmt, help=help)

    @classmethod
    def choice(cls, name, label, default, options, help="") -> "Control":
        """Drop-down list of `options`."""
        return cls(name, label, default, "choice", options=tuple(options), help=help)

    @property
    def is_int(self) -> bool:
        return self.kind == "slider" and all(isinstance(v, int) and not isinstance(v, bool)
                                            for v in (self.default, self.lo, self.hi, self.step))

    def describe(self) -> str:
        """One line for a user: label, default and range (or options)."""
        if self.kind == "choice":
            return f"{self.label} {self.default} (one of {', '.join(map(str, self.options))})"
        fmt = self.fmt or ("d" if self.is_int else "g")
        rng = f"{self.lo:{fmt}}-{self.hi:{fmt}}"
        step = f"{self.step:g} decades" if self.kind == "log" else f"{self.step:g}"
        return f"{self.label} {self.default:{fmt}} ({rng}, step {step})"

    def check(self, value):
        """`value` if this control can take it (a choice among the options; a number in [lo, hi])."""
        what = f"{self.name} ({self.label})" if self.label else self.name
        if self.kind == "choice":
            return check_choice(what, value, self.options)
        if self.is_int:
            return check_int(what, value, self.lo, self.hi)
        return check_real(what, value, self.lo, self.hi)

    def extremes(self) -> tuple:
        """The values a test must try besides the default: both ends, or every option."""
        return self.options if self.kind == "choice" else (self.lo, self.hi)

    def widget(self):
        """The ipywidgets control (``continuous_update=False``: redraw on release).

        :data:`CONTROL_WIDTH` wide (the slider track about 250 px, not ipywidgets' ~110 px in a
        two-column box), its :attr:`help` as tooltip.
        """
        style = {"description_width": "7em"}
        common = {"description": self.label, "style": style, "tooltip": self.help or None,
                  "layout": w.Layout(width=CONTROL_WIDTH)}
        if self.kind == "choice":
            return w.Dropdown(options=list(self.options), value=self.default, **common)
        if self.kind == "log":
            return w.FloatLogSlider(value=self.default, base=10, min=math.log10(self.lo), max=math.log10(self.hi),
                                    step=self.step, readout_format=self.fmt or ".3g",
                                    continuous_update=False, **common)
        cls = w.IntSlider if self.is_int else w.FloatSlider
        kw = {"readout_format": self.fmt} if self.fmt else {}
        return cls(value=self.default, min=self.lo, max=self.hi, step=self.step,
                   continuous_update=False, **common, **kw)
