"""The ``road=`` argument of :func:`bvi_lib.simulate`: normalised to what the solver samples
(:func:`road_function`), the part of a longer road that lies on the bridge (:class:`ShiftedProfile`),
and the checks that the road is long enough (:func:`check_length`) and sampled finely enough for the
vehicle (:func:`check_sampling`).

Units: metres, upward positive; ``s`` (m) from the start of the road.
"""
from __future__ import annotations

import hashlib
import warnings

import numpy as np

from ..infra.checks import check_number
from .road_base import Road
from .road_function import sample_function
from .road_profile import RoadProfile


class ShiftedProfile:
    """The part of a longer :class:`Road` that lies on the bridge, in bridge coordinates.

    A road with an approach of length ``a`` before the bridge: the profile's
    coordinate ``s`` starts at the beginning of the approach, the bridge
    occupies ``a <= s <= a + L``, and the bridge sees ``r(x + a)``.
    :func:`bvi_lib.simulate` builds one when ``approach_length > 0``.

    Parameters
    ----------
    profile : Road
        Any road (:class:`RoadProfile`, :class:`FunctionRoad`, a measured
        record, a sum with features).
    offset : float
        ``a`` (m), >= 0.
    """

    def __init__(self, profile: Road, offset: float):
        if not isinstance(profile, Road):
            raise TypeError(f"profile must be a Road (e.g. a RoadProfile), got {type(profile).__name__}")
        self.profile = profile
        self.offset = check_number("offset [m]", offset, positive=False)
        if self.offset > profile.length:
            raise ValueError(f"offset must satisfy 0 <= offset <= the profile length {profile.length:g} m, got {offset!r}")
        self.spacing = profile.spacing
        self.sampling = profile.sampling
        self.kinked = profile.kinked
        self.fingerprint = hashlib.sha256(f"{profile.fingerprint}+{self.offset!r}".encode()).hexdigest()

    def __call__(self, x, derivative: int = 0) -> np.ndarray:
        return self.profile(np.asarray(x, dtype=float) + self.offset, derivative)

    def fast(self, x, derivative: int = 0) -> np.ndarray:
        return self.profile.fast(np.asarray(x, dtype=float) + self.offset, derivative)


def road_function(road, length: float):
    """Normalise the ``road=`` argument of :func:`bvi_lib.simulate`.

    Returns a callable ``f(x, derivative)`` or None for a smooth road.
    Accepts None, a :class:`RoadProfile` (or the :class:`ShiftedProfile` part
    of one), a class letter ("A"-"H", seed 0), any other :class:`Road`
    (returned as its ``ShiftedProfile`` at offset 0, so that the solver's
    tables are kept by its fingerprint; a road shorter than the bridge is
    refused), or any callable ``r(x)`` (m, upward positive).  A plain callable is
    sampled on ``0 <= x <= length`` only; its slope is taken by central
    differences (h = 1 mm), one-sided at the bridge ends, so a road defined
    only on the bridge (``sqrt(x)``) is accepted.
    """
    if road is None:
        return None
    if isinstance(road, str):
        return RoadProfile(road, length)
    if isinstance(road, ShiftedProfile):
        return road
    if isinstance(road, RoadProfile):
        if road.length + 1e-9 < length:
            warnings.warn(f"the road profile is {road.length:g} m long, shorter than the bridge "
                          f"({length:g} m): the road is flat beyond it", UserWarning, stacklevel=3)
        return road
    if isinstance(road, Road):
        check_length(road, 0.0, length, 0.0)
        return ShiftedProfile(road, 0.0)
    if isinstance(road, type):
        raise TypeError(f"road: got the class {road.__name__}, not an instance")
    if callable(road):
        def f(x, derivative=0, r=road):
            x = np.clip(np.asarray(x, dtype=float), 0.0, length)
            if derivative == 0:
                val = sample_function(r, x)
            else:
                h = 1e-3
                lo, hi = np.clip(x - h, 0.0, length), np.clip(x + h, 0.0, length)
                val = (sample_function(r, hi) - sample_function(r, lo)) / (hi - lo)
            return val
        return f
    raise TypeError(f"road must be None, a class letter 'A'-'H', a Road (RoadProfile, FunctionRoad, MeasuredRoad, "
                    f"features and their sums) or a callable r(x); got {road!r:.80}")


def check_length(road: Road, approach: float, bridge_length: float, exit_length: float) -> Road:
    """`road` if it covers approach + bridge + exit; ValueError giving the lengths otherwise."""
    total = approach + bridge_length + exit_length
    if road.length + 1e-9 * max(1.0, total) < total:
        raise ValueError(f"road: the {type(road).__name__} is {road.length:g} m long; approach + bridge + exit "
                         f"needs {approach:g} + {bridge_length:g} + {exit_length:g} = {total:g} m")
    return road


def check_sampling(road, speed: float, f_max_hz: float, samples_per_wavelength: float = 10.0):
    """Warn when a measured record is sampled too coarsely for the vehicle.

    A point contact at ``speed`` v (m/s) turns a road wavelength lambda into
    the frequency v/lambda; the vehicle responds up to its highest natural
    frequency ``f_max_hz`` (contact springs included), so the road must
    resolve ``lambda_min = v / f_max`` with `samples_per_wavelength` samples
    (10, as :func:`bvi_lib.solve.simulate.check_time_step` asks of dt).  Between
    samples a record is only interpolated: the wavelengths it missed are
    missing from the run.  Roads without a record (``sampling`` None) pass.
    """
    dx = getattr(road, "sampling", None)
    if dx is None or not f_max_hz > 0:
        return
    need = speed / f_max_hz / samples_per_wavelength
    if dx > need:
        warnings.warn(f"the road record is sampled every {dx:g} m, coarser than the vehicle needs: at {speed:g} m/s "
                      f"its highest frequency {f_max_hz:.3g} Hz rides wavelengths of {speed / f_max_hz:.3g} m, "
                      f"{samples_per_wavelength:g} samples each need a sampling of <= {need:.3g} m",
                      UserWarning, stacklevel=3)
