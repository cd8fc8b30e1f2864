"""The base of every road (:class:`Road`: an elevation ``r(s)``, m, upward positive, of the road
coordinate ``s``, m) and the sum of roads (:class:`RoadSum`).  The family of roads and their
conventions are described in :mod:`bvi_lib.model.road`.

Units: metres, upward positive; ``s`` (m) from the start of the road.
"""
from __future__ import annotations

import hashlib

import numpy as np


class Road:
    """Base of every road: an elevation ``r(s)`` (m, up +) of the road coordinate ``s`` (m).

    Subclasses set ``length`` (m, ``inf`` for a local feature), ``spacing``
    (m, the finest length scale) and ``fingerprint`` and implement
    ``__call__(s, derivative=0)``; ``fast`` is what the solver calls (an
    interpolant where evaluating the road is costly).  ``sampling`` is the
    coarsest sampling interval of a measured record in the road (m; None
    for roads defined everywhere), which :func:`check_sampling` compares with
    what the vehicle needs.  Roads add: ``a + b`` is a :class:`RoadSum`.
    """

    # ``length`` and ``spacing`` are set by every subclass (no class defaults: a dataclass
    # subclass such as RoadProfile would take them as its fields' defaults).
    sampling = None
    #: True for a road with slope discontinuities (the solver then uses step-centred
    #: secant rates of the road, see :func:`bvi_lib.solve.simulate.axle_tables`).
    kinked = False
    units = "m (elevation, upward positive) of s in m from the start of the road"

    @property
    def fingerprint(self) -> str:             # pragma: no cover - every subclass sets it
        raise NotImplementedError

    def __call__(self, x, derivative: int = 0) -> np.ndarray:     # pragma: no cover - every subclass
        """Elevation ``r(s)`` (m, up +) or slope ``dr/ds`` at road coordinates `x` (m), shape (n_x,)."""
        raise NotImplementedError

    def fast(self, x, derivative: int = 0) -> np.ndarray:
        """Like :meth:`__call__` (subclasses may interpolate); used by the solver."""
        return self(x, derivative)

    def summary(self) -> dict:
        """What the road is (type, length, fingerprint): recorded in ``SimulationResult.inputs``."""
        return {"type": type(self).__name__, "length": self.length, "fingerprint": self.fingerprint}

    def __eq__(self, other):
        return isinstance(other, Road) and type(other) is type(self) and other.fingerprint == self.fingerprint

    def __hash__(self):
        return hash(self.fingerprint)

    def __add__(self, other):
        if isinstance(other, (int, float)) and other == 0:      # sum([...]) starts from 0
            return self
        if not isinstance(other, Road):
            return NotImplemented
        return RoadSum(self, other)

    __radd__ = __add__


def check_derivative(derivative) -> int:
    """0 (elevation) or 1 (slope): the `derivative` argument of every road."""
    if derivative not in (0, 1) or isinstance(derivative, bool):
        raise ValueError(f"derivative must be 0 (elevation) or 1 (slope dr/ds), got {derivative!r}")
    return int(derivative)


class RoadSum(Road):
    """The sum of roads (a measured or ISO profile with local features).

    ``length`` is the shortest of the parts' (a local feature is defined
    everywhere), ``spacing`` the finest, ``sampling`` the coarsest measured
    one; it is ``kinked`` if a part is; the fingerprint does not depend on the order of the parts.

    Parameters
    ----------
    *parts : Road
        Nested sums are flattened.
    """

    def __init__(self, *parts):
        flat = []
        for p in parts:
            if not isinstance(p, Road):
                raise TypeError(f"a road sum adds Roads, got {type(p).__name__}")
            flat.extend(p.parts if isinstance(p, RoadSum) else [p])
        if not flat:
            raise ValueError("a road sum needs at least one road")
        self.parts = tuple(flat)
        self.length = min(p.length for p in flat)
        self.spacing = min(p.spacing for p in flat)
        measured = [p.sampling for p in flat if p.sampling is not None]
        self.sampling = max(measured) if measured else None
        self.kinked = any(p.kinked for p in flat)
        h = hashlib.sha256(b"RoadSum")
        for fp in sorted(p.fingerprint for p in flat):
            h.update(fp.encode())
        self._fingerprint = h.hexdigest()

    @property
    def fingerprint(self) -> str:
        """SHA-256 of the parts' fingerprints (order-free)."""
        return self._fingerprint

    def __repr__(self):
        return " + ".join(repr(p) for p in self.parts)

    def summary(self) -> dict:
        return {**super().summary(), "parts": [p.summary() for p in self.parts]}

    def __call__(self, x, derivative: int = 0) -> np.ndarray:
        """Sum of the parts' elevations (m) or slopes, each (n_x,)."""
        return sum(p(x, derivative) for p in self.parts)

    def fast(self, x, derivative: int = 0) -> np.ndarray:
        return sum(p.fast(x, derivative) for p in self.parts)
