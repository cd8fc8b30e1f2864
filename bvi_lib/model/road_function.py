"""A road given as a function ``r(s)`` (:class:`FunctionRoad`, tabulated once and read through a
cubic Hermite interpolant), and the checked evaluation of a user's road function
(:func:`sample_function`: finite, one value per position, a warning for metres-vs-millimetres).

Units: metres, upward positive; ``s`` (m) from the start of the road.
"""
from __future__ import annotations

import hashlib
import warnings

import numpy as np

from ..infra.checks import check_bool, check_number
from .road_base import Road, check_derivative

#: Largest number of grid points of a :class:`FunctionRoad`'s interpolant (about 64 MB of tables).
MAX_GRID_POINTS = 4_000_000


def hermite_grid(length: float, spacing: float) -> np.ndarray:
    """Grid ``0, h, ..., length`` with ``h <= spacing/20`` on which a road is tabulated (m)."""
    n = int(np.ceil(20 * length / spacing)) + 1
    if n > MAX_GRID_POINTS:
        raise ValueError(f"length/spacing = {length / spacing:.3g}: the road's table would need {n} points "
                         f"(at most {MAX_GRID_POINTS}); raise spacing or shorten length")
    return np.linspace(0.0, length, n)


class FunctionRoad(Road):
    """A road given as a function ``r(s)`` (m, up +) of the road coordinate ``s`` over ``[0, length]``.

    The function is evaluated once, on a grid of step ``h <= spacing/20``
    with its slope (given, or by central differences of step ``1e-3 h``,
    one-sided at the ends), and the solver reads a cubic Hermite interpolant
    of those samples (:meth:`fast`; error ~ (2 pi h/lambda)^4/384 of the
    amplitude on a wavelength lambda >= spacing, below 2e-6).  The
    fingerprint is a SHA-256 of those samples: two functions that agree
    there are the same road, and a function whose values change later is
    not silently reused.  Beyond ``[0, length]`` the road stays at its end
    levels (slope 0).

    Parameters
    ----------
    function : callable
        ``r(s)`` vectorised: an array of positions (m) -> an array of
        elevations (m) of the same shape; finite on ``[0, length]``.
    length : float
        m, > 0: normally approach + bridge + exit.
    spacing : float
        Shortest wavelength or feature length the function holds (m),
        default 0.1 m (as :class:`RoadProfile`).
    slope : callable, optional
        ``dr/ds`` (vectorised); central differences otherwise.
    name : str, optional
        Shown in ``repr`` (default: the function's name).
    kinked : bool
        The function has slope discontinuities (a ramp, a step smoothed by
        a corner): the solver then integrates it with secant rates
        (:func:`bvi_lib.solve.simulate.axle_tables`).  Default False.
    """

    def __init__(self, function, length: float, spacing: float = 0.1, slope=None, name: str | None = None,
                 kinked: bool = False):
        if not callable(function) or isinstance(function, type):
            raise TypeError(f"function must be a callable r(s) (an instance, not a class), got {function!r:.80}")
        if slope is not None and not callable(slope):
            raise TypeError(f"slope must be None or a callable dr/ds, got {type(slope).__name__}")
        self.function, self.slope = function, slope
        self.length = check_number("length [m]", length)
        self.spacing = check_number("spacing [m]", spacing)
        if self.spacing > self.length:
            raise ValueError(f"spacing must be at most length = {self.length:g} m, got {spacing!r}")
        self.name = name or getattr(function, "__name__", type(function).__name__)
        self.kinked = check_bool("kinked", kinked)
        grid = hermite_grid(self.length, self.spacing)
        r = sample_function(function, grid, "the road function")
        if slope is None:
            dr = self._slope(grid, grid[1] - grid[0])
        else:
            dr = sample_function(slope, grid, "the road's slope function", 1)
        self._grid, self._r, self._dr = grid, r, dr
        from scipy.interpolate import CubicHermiteSpline      # here: import bvi_lib does not need it
        self._interp = CubicHermiteSpline(grid, r, dr)
        h = hashlib.sha256(repr(("FunctionRoad", self.length, self.spacing, self.kinked)).encode())
        for a in (grid, r, dr):
            h.update(np.ascontiguousarray(a).tobytes())
        self._fingerprint = h.hexdigest()

    def _slope(self, s, h):
        d = 1e-3 * h
        lo, hi = np.clip(s - d, 0.0, self.length), np.clip(s + d, 0.0, self.length)
        what = "the road function"
        return (sample_function(self.function, hi, what) - sample_function(self.function, lo, what)) / (hi - lo)

    @property
    def fingerprint(self) -> str:
        """SHA-256 of the tabulated samples and slopes (and length, spacing)."""
        return self._fingerprint

    def __repr__(self):
        return f"FunctionRoad({self.name}, length={self.length:g}, spacing={self.spacing:g})"

    def samples(self) -> tuple:
        """``(s, r, dr/ds)`` of the table, each (n_grid,)."""
        return self._grid.copy(), self._r.copy(), self._dr.copy()

    def __call__(self, x, derivative: int = 0) -> np.ndarray:
        """``r(s)`` (m) or ``dr/ds`` from the function itself, shape (n_x,); end levels beyond ``[0, length]``."""
        derivative = check_derivative(derivative)
        x = np.atleast_1d(np.asarray(x, dtype=float))
        s = np.clip(x, 0.0, self.length)
        if derivative == 0:
            return sample_function(self.function, s, "the road function")
        d = self._slope(s, self._grid[1] - self._grid[0]) if self.slope is None else \
            sample_function(self.slope, s, "the road's slope function", 1)
        return np.where((x >= 0) & (x <= self.length), d, 0.0)

    def fast(self, x, derivative: int = 0) -> np.ndarray:
        """The Hermite interpolant of the table (what the solver reads), shape (n_x,)."""
        derivative = check_derivative(derivative)
        x = np.atleast_1d(np.asarray(x, dtype=float))
        out = self._interp(np.clip(x, 0.0, self.length), derivative)
        return out if derivative == 0 else np.where((x >= 0) & (x <= self.length), out, 0.0)


def sample_function(r, x, what: str = "the road callable", derivative: int = 0):
    """``r(x)`` as a finite float array of x's shape; ValueError naming `what` otherwise,
    a warning for elevations beyond 0.5 m (or slopes beyond 1) -- metres, not millimetres?"""
    try:
        val = np.asarray(r(x), dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} failed on an array of positions {x.min():g} <= x <= {x.max():g} m: {exc}") from exc
    try:
        val = np.broadcast_to(val, x.shape).astype(float)
    except ValueError:
        raise ValueError(f"{what} must return one elevation per position (shape {x.shape}), "
                         f"got shape {val.shape}") from None
    bad = ~np.isfinite(val)
    if np.any(bad):
        raise ValueError(f"{what} returned non-finite values on {x.min():g} <= x <= {x.max():g} m "
                         f"(first at x = {x[bad][0]:g} m)")
    limit, unit = (0.5, "m") if derivative == 0 else (1.0, "")
    if val.size and np.max(np.abs(val)) > limit:
        warnings.warn(f"{what} reaches |{'r' if derivative == 0 else 'dr/ds'}| = {np.max(np.abs(val)):.3g} {unit}: "
                      "far beyond any road roughness (metres, not millimetres?)", UserWarning, stacklevel=4)
    return val
