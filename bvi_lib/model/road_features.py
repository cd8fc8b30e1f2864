"""Local road features: a bump, a pothole, an expansion joint (and one at each support).

Each feature is a :class:`bvi_lib.model.road.Road` defined for every ``s`` (its
``length`` is infinite) and is added to a profile: ``measured + Joint(...)``
is a :class:`~bvi_lib.model.road.RoadSum`.  Positions ``at`` are road
coordinates ``s`` (m from the start of the road: with an approach of length
``a``, the left support is at ``s = a``).

Shapes
------
:class:`Bump` is smooth, a raised cosine of height ``H`` and base ``l``
centred at ``s_c``::

    r(s) = H/2 (1 + cos(2 pi (s - s_c)/l)),   |s - s_c| <= l/2   (0 elsewhere)

:class:`Pothole` (a flat-bottomed hole with vertical walls) and
:class:`Joint` (a gap between two edges at levels 0 and ``step``) have
corners a point contact would fall into.  A tyre does not: it bridges a gap
and climbs a step along a circular arc.  So both are given as the path of
the centre of a rigid wheel of radius ``R`` rolling on the surface (the
rolling-circle envelope), less ``R``.  The surface is a set of level
segments ``[a_i, b_i]`` at heights ``z_i``; each holds the wheel centre at::

    y_i(s) = z_i + R                          a_i <= s <= b_i
    y_i(s) = z_i + sqrt(R^2 - d_i(s)^2)       d_i = distance to [a_i, b_i] < R

and ``r(s) = max_i y_i(s) - R``: continuous, with slope
``-(s - e_i)/sqrt(R^2 - (s - e_i)^2)`` on the arc about the edge ``e_i``.
A joint with gap ``g`` and no step dips by ``R - sqrt(R^2 - g^2/4)`` at
its centre; a step ``h`` is climbed over ``sqrt(2 R h - h^2)``.  The
envelope is not additive: a feature added to a rough profile rides on it
(superposed), which is exact only for a profile that is flat across the
feature.

Units: metres, upward positive (a pothole's ``depth`` is positive down).
"""
from __future__ import annotations

import hashlib

import numpy as np

from ..infra.checks import check_number, check_real
from .road import Road, RoadSum, check_derivative

#: Default wheel radius (m): a truck tyre is about 0.5 m, a car's about 0.3 m.
WHEEL_RADIUS = 0.4

#: Finest length scale (m) of the enveloped features: the solver tabulates them every 1 mm.
ENVELOPE_SPACING = 0.02


class Feature(Road):
    """A local feature (see the module docstring); subclasses give their parameters."""

    length = np.inf
    sampling = None

    def _finish(self, params: tuple):
        self._params = params
        self._fingerprint = hashlib.sha256(repr((type(self).__name__,) + params).encode()).hexdigest()

    @property
    def fingerprint(self) -> str:
        """SHA-256 of the feature's type and parameters."""
        return self._fingerprint

    def summary(self) -> dict:
        return {**super().summary(), "parameters": dict(zip(self._names, self._params))}

    def __repr__(self):
        return f"{type(self).__name__}(" + ", ".join(f"{n}={v:g}" for n, v in zip(self._names, self._params)) + ")"


class Bump(Feature):
    """A raised-cosine bump of `height` (m; negative for a smooth dip) and base `length` (m) centred at `at`.

    Parameters
    ----------
    at : float
        Centre ``s_c`` (m, road coordinate), >= 0.
    height : float
        ``H`` (m), non-zero.
    length : float
        Base ``l`` (m), > 0.
    """

    _names = ("at", "height", "length")

    def __init__(self, at: float, height: float, length: float):
        self.at = check_number("at [m] (road coordinate of the centre)", at, positive=False)
        self.height = check_real("height [m]", height)
        if self.height == 0:
            raise ValueError("height must be non-zero (m, up +; a negative height is a smooth dip)")
        self.base = check_number("length [m] (base of the bump)", length)
        self.spacing = self.base / 2
        self._finish((self.at, self.height, self.base))

    def __call__(self, s, derivative: int = 0) -> np.ndarray:
        """Elevation (m) or slope, shape (n_s,)."""
        derivative = check_derivative(derivative)
        s = np.atleast_1d(np.asarray(s, dtype=float))
        u = s - self.at
        on = np.abs(u) <= self.base / 2
        k = 2 * np.pi / self.base
        if derivative == 0:
            return np.where(on, 0.5 * self.height * (1 + np.cos(k * u)), 0.0)
        return np.where(on, -0.5 * self.height * k * np.sin(k * u), 0.0)


class Enveloped(Feature):
    """A feature made of level segments, ridden by a rigid wheel (the rolling-circle envelope)."""

    spacing = ENVELOPE_SPACING
    kinked = True                      # where two arcs (or an arc and a level) meet

    def _segments(self):                      # pragma: no cover - every subclass gives its own
        raise NotImplementedError

    def __call__(self, s, derivative: int = 0) -> np.ndarray:
        """Elevation (m) or slope of the wheel centre's path less R, shape (n_s,)."""
        derivative = check_derivative(derivative)
        s = np.atleast_1d(np.asarray(s, dtype=float))
        R = self.wheel_radius
        best = np.full(s.shape, -np.inf)
        slope = np.zeros(s.shape)
        for a, b, z in self._segments():
            edge = np.clip(s, a, b)                       # nearest point of the segment
            d = s - edge
            reach = np.abs(d) < R
            y = np.where(reach, z + np.sqrt(np.clip(R * R - d * d, 0.0, None)), -np.inf)
            dy = np.where(reach, -d / np.sqrt(np.clip(R * R - d * d, 1e-300, None)), 0.0)
            higher = y > best
            best = np.where(higher, y, best)
            slope = np.where(higher, dy, slope)
        return best - R if derivative == 0 else slope


class Pothole(Enveloped):
    """A flat-bottomed pothole of `depth` (m, down) and `length` (m) centred at `at`, ridden by a wheel.

    Parameters
    ----------
    at : float
        Centre (m, road coordinate), >= 0.
    depth : float
        m, > 0 (the bottom is at ``-depth``).
    length : float
        Length along the road (m), > 0.
    wheel_radius : float
        ``R`` (m), > depth.
    """

    _names = ("at", "depth", "length", "wheel_radius")

    def __init__(self, at: float, depth: float, length: float, wheel_radius: float = WHEEL_RADIUS):
        self.at = check_number("at [m] (road coordinate of the centre)", at, positive=False)
        self.depth = check_number("depth [m] (down +)", depth)
        self.hole = check_number("length [m] (of the pothole)", length)
        self.wheel_radius = check_number("wheel_radius [m]", wheel_radius)
        if self.depth >= self.wheel_radius:
            raise ValueError(f"depth must be smaller than wheel_radius = {self.wheel_radius:g} m, got {depth!r}")
        self._finish((self.at, self.depth, self.hole, self.wheel_radius))

    def _segments(self):
        a, b = self.at - self.hole / 2, self.at + self.hole / 2
        return ((-np.inf, a, 0.0), (a, b, -self.depth), (b, np.inf, 0.0))


class Joint(Enveloped):
    """An expansion joint centred at `at`: a gap of width `gap` between edges at levels 0 and `step`.

    Parameters
    ----------
    at : float
        Centre of the gap (m, road coordinate), >= 0.
    step : float
        Level of the far edge against the near one (m, up +; 0 for none).
        The road beyond the joint stays ``step`` higher.
    gap : float
        Open width (m), >= 0, < 2 R (the wheel spans it).
    wheel_radius : float
        ``R`` (m), > |step|.
    """

    _names = ("at", "step", "gap", "wheel_radius")

    def __init__(self, at: float, step: float = 0.0, gap: float = 0.05, wheel_radius: float = WHEEL_RADIUS):
        self.at = check_number("at [m] (road coordinate of the joint)", at, positive=False)
        self.step = check_real("step [m] (far edge against near edge, up +)", step)
        self.gap = check_number("gap [m]", gap, positive=False)
        self.wheel_radius = check_number("wheel_radius [m]", wheel_radius)
        if abs(self.step) >= self.wheel_radius:
            raise ValueError(f"|step| must be smaller than wheel_radius = {self.wheel_radius:g} m, got {step!r}")
        if self.gap >= 2 * self.wheel_radius:
            raise ValueError(f"gap must be smaller than 2 wheel_radius = {2 * self.wheel_radius:g} m, got {gap!r}")
        if self.step == 0 and self.gap == 0:
            raise ValueError("a joint needs a step or a gap (both are 0)")
        self._finish((self.at, self.step, self.gap, self.wheel_radius))

    def _segments(self):
        return ((-np.inf, self.at - self.gap / 2, 0.0), (self.at + self.gap / 2, np.inf, self.step))

    @property
    def dip(self) -> float:
        """Depth (m) of the wheel's dip into the gap without a step: ``R - sqrt(R^2 - g^2/4)``."""
        R = self.wheel_radius
        return R - np.sqrt(R * R - self.gap**2 / 4)


def joints_at_supports(bridge, approach_length: float = 0.0, step=0.0, gap: float = 0.05,
                       wheel_radius: float = WHEEL_RADIUS, supports=None) -> Road:
    """An expansion joint centred over each support of `bridge` (road coordinates ``approach_length + x_j``).

    Parameters
    ----------
    bridge : Bridge
    approach_length : float
        m, >= 0: the road coordinate of the left support.
    step : float or sequence of float
        Step of each joint (m, up +), one value for all or one per joint.
    gap, wheel_radius
        As :class:`Joint`.
    supports : sequence of int, optional
        Support numbers 0..n_spans (default all; ``[0, n_spans]`` for the bridge ends only).

    Returns
    -------
    Road
        A :class:`Joint`, or the :class:`~bvi_lib.model.road.RoadSum` of several.
    """
    xs = np.asarray(bridge.supports, dtype=float)
    idx = list(range(xs.size)) if supports is None else [int(i) for i in supports]
    if not idx or any(i < 0 or i >= xs.size for i in idx) or len(set(idx)) != len(idx):
        raise ValueError(f"supports must be distinct support numbers 0..{xs.size - 1}, got {supports!r}")
    a = check_number("approach_length [m]", approach_length, positive=False)
    steps = np.asarray(step, dtype=float)
    steps = np.full(len(idx), float(steps)) if steps.ndim == 0 else steps.ravel()
    if steps.shape != (len(idx),):
        raise ValueError(f"step must be one value or one per joint ({len(idx)}), got {len(steps)}")
    joints = [Joint(a + xs[i], float(h), gap, wheel_radius) for i, h in zip(idx, steps)]
    return joints[0] if len(joints) == 1 else RoadSum(*joints)
