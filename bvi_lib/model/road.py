"""Road surface roughness (thesis Eqs. 3.21-3.22, 4.21-4.22; ISO 8608).

Displacement PSD ``G_d(n) = G_d(n0) (n/n0)^(-w)`` with ``n0 = 0.1`` cycle/m
and the waviness ``w = 2`` (ISO 8608's symbol; ``RoadProfile.waviness``); the profile is the random-phase sum of Eq. (3.22)::

    r(x) = sum_{i=1}^{N} sqrt(4 G_d(i dn) dn) cos(2 pi i dn x + phi_i),
    dn = 1/L_p,  N = L_p/B

on ``0 <= x <= L_p`` with phases ``phi_i`` uniform on [0, 2 pi) from `seed`.

Amplitude convention
--------------------
Eq. (3.22) uses ``sqrt(4 G_d dn)``.  A cosine of amplitude ``A`` carries a
variance ``A^2/2``, so the profile's one-sided PSD is ``2 G_d(n)``, twice the
ISO 8608 level (for which ``sqrt(2 G_d dn)`` would be needed).  The default
``amplitude="thesis"`` follows the thesis; ``amplitude="iso"`` gives a profile
whose one-sided PSD equals ``G_d``.  Both are tested with Welch's method.

Classes and scaling
-------------------
``G_d(n0)`` geometric means: A 16e-6, B 64e-6, C 256e-6, ... H 262144e-6 m^3
(x4 per class).  With the same seed the phases are identical across classes,
so ``r(C) = 2 r(B) = 4 r(A)`` exactly (thesis Section 3.4.3.3).

Ends
----
The thesis imposes "a nearly zero value at both ends of the bridge";
here the sum is multiplied by a raised-cosine taper over ``taper`` metres at
each end (exactly zero at x = 0 and x = L_p, 1 inside).

Seeds and identity
------------------
``seed`` may be an int >= 0, ``None`` (a fresh seed is drawn from the
operating system's entropy), a :class:`numpy.random.Generator` or a
:class:`numpy.random.SeedSequence` (an int seed is drawn from it).  Either
way the int actually used is recorded in ``seed`` (and how it was obtained
in ``seed_source``), so every realization can be made again with
``RoadProfile(..., seed=profile.seed)``.  Two profiles are equal when their
realizations are: equality and hashing use :attr:`RoadProfile.fingerprint`,
a SHA-256 of the phases and every parameter -- never the constructor
arguments alone (two seedless profiles, or two drawn from one shared
Generator, are different roads).

Roads a user brings
-------------------
:class:`Road` is the one road type :func:`bvi_lib.simulate`, the sweeps and
the panels accept, on the bridge and beyond it (``approach_length``,
``exit_length``).  Every road is a callable ``r(s, derivative=0)``
(vectorised, m, upward positive) of the road coordinate ``s`` (m), measured
from the start of the road: the start of the approach, or the left support
without one.  It has a ``length`` (where it is defined; ``inf`` for a local
feature), a ``spacing`` (its finest length scale: the solver's road grids
use ``spacing/20``) and a :attr:`Road.fingerprint` (SHA-256 of what it
samples) on which equality, hashing and cache keys rest.  Beyond its ends
a road stays at the level of its end.  The family:

- :class:`RoadProfile` -- an ISO 8608 realisation (this module);
- :class:`FunctionRoad` -- a function ``r(s)`` (this module);
- :class:`~bvi_lib.model.road_record.MeasuredRoad` -- samples ``(x, r)`` of a
  profilometer record, read from CSV (:mod:`bvi_lib.model.road_record`);
- :class:`~bvi_lib.model.road_features.Bump`, ``Pothole``, ``Joint`` and
  :func:`~bvi_lib.model.road_features.joints_at_supports` -- local features
  (:mod:`bvi_lib.model.road_features`);
- sums of any of these: ``profile + Joint(...) + Bump(...)`` is a
  :class:`RoadSum`.

Units: metres, upward positive, x from the left support (``s`` from the
start of the road).
"""
from __future__ import annotations

import hashlib
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..infra.checks import check_bool, check_choice, check_number, check_seed

#: ISO 8608 geometric-mean ``G_d(n0)`` (m^3) at n0 = 0.1 cycle/m.
ISO_CLASSES = {c: 16e-6 * 4**i for i, c in enumerate("ABCDEFGH")}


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


#: Largest number of FFT samples of the interpolant (:meth:`RoadProfile.fast`):
#: 2**24 complex samples are about 1 GiB of work arrays.
MAX_FFT_SAMPLES = 2**24


@dataclass(frozen=True, eq=False)
class RoadProfile(Road):
    """A random ISO 8608 road profile over a bridge of length `length`.

    Parameters
    ----------
    road_class : str
        "A" ... "H".
    length : float
        Profile length ``L_p`` (m), normally the bridge length.
    seed : int >= 0, None, numpy Generator or SeedSequence
        Source of the random phases; the int used is recorded in ``seed``
        (see the module docstring).
    spacing : float
        Sampling interval ``B`` (m); the shortest wavelength is ``B``
        (default 0.1 m, i.e. n up to 10 cycle/m).
    taper : float
        Length (m) of the raised-cosine end taper (0 for none).
    amplitude : {"thesis", "iso"}
        See the module docstring.
    n0 : float
        Reference spatial frequency (cycle/m).
    waviness : float
        The PSD exponent, ISO 8608's ``w`` (named in full here because ``w``
        is the bridge displacement everywhere else): 2 in the standard;
        0 < waviness <= 5 accepted, a warning outside 1.5-3.5.
    """

    road_class: str
    length: float
    seed: int = 0
    spacing: float = 0.1
    taper: float = 1.0
    amplitude: str = "thesis"
    n0: float = 0.1
    waviness: float = 2.0
    seed_source: str = field(default="given", init=False)
    _coef: tuple = field(default=None, init=False, repr=False)
    _interp: object = field(default=None, init=False, repr=False)
    _fingerprint: str = field(default="", init=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.road_class, str) or self.road_class.upper() not in ISO_CLASSES:
            raise ValueError(f"road_class must be one of the ISO 8608 classes 'A'-'H', got {self.road_class!r}")
        object.__setattr__(self, "road_class", self.road_class.upper())
        for name in ("length", "spacing", "n0"):
            object.__setattr__(self, name, check_number(name, getattr(self, name)))
        w = check_number("waviness", self.waviness)
        if w > 5:
            raise ValueError(f"waviness (PSD exponent w) must satisfy 0 < waviness <= 5 (ISO 8608: 2), got {w!r}")
        if not 1.5 <= w <= 3.5:
            warnings.warn(f"waviness = {w:g} is far from ISO 8608's w = 2 (measured roads: about 1.5-3.5)",
                          UserWarning, stacklevel=3)
        object.__setattr__(self, "waviness", w)
        taper = check_number("taper", self.taper, positive=False)
        if taper > self.length / 2:
            raise ValueError(f"taper must satisfy 0 <= taper <= length/2 = {self.length / 2:g} m, got {taper!r}")
        object.__setattr__(self, "taper", taper)
        check_choice("amplitude", self.amplitude, ("thesis", "iso"))
        if self.spacing >= self.length:
            raise ValueError(f"spacing must be smaller than length ({self.length:g} m), got {self.spacing!r}")
        N = int(round(self.length / self.spacing))
        if 40 * N > MAX_FFT_SAMPLES:
            raise ValueError(f"length/spacing = {N} components: the interpolant would need about "
                             f"{40 * N * 16 * 4 / 2**30:.1f} GiB; raise spacing or shorten length "
                             f"(length/spacing <= {MAX_FFT_SAMPLES // 40})")
        seed, source = check_seed("seed", self.seed)
        object.__setattr__(self, "seed", seed)
        object.__setattr__(self, "seed_source", source)
        dn = 1.0 / self.length
        n = dn * np.arange(1, N + 1)
        factor = 4.0 if self.amplitude == "thesis" else 2.0
        amp = np.sqrt(factor * self.psd(n) * dn)
        phase = np.random.default_rng(self.seed).uniform(0.0, 2 * np.pi, N)
        object.__setattr__(self, "_coef", (n, amp, phase))
        h = hashlib.sha256(repr((self.road_class, self.length, self.spacing, self.taper, self.amplitude,
                                 self.n0, self.waviness)).encode())
        for a in (n, amp, phase):
            h.update(a.tobytes())
        object.__setattr__(self, "_fingerprint", h.hexdigest())

    @property
    def fingerprint(self) -> str:
        """SHA-256 of this realization (phases, amplitudes and every parameter)."""
        return self._fingerprint

    def __eq__(self, other):
        return isinstance(other, RoadProfile) and other.fingerprint == self.fingerprint

    def __hash__(self):
        return hash(self._fingerprint)

    def summary(self) -> dict:
        return {"road_class": self.road_class, "length": self.length, "seed": self.seed,
                "seed_source": self.seed_source, "fingerprint": self.fingerprint}

    @property
    def components(self) -> tuple:
        """``(n, amplitude, phase)``, each (N,): the cosines of Eq. (3.22) before the taper
        (spatial frequency in cycle/m, amplitude in m, phase in rad)."""
        n, amp, phase = self._coef
        return n.copy(), amp.copy(), phase.copy()

    @property
    def Gd_n0(self) -> float:
        """``G_d(n0)`` of the class (m^3)."""
        return ISO_CLASSES[self.road_class]

    def psd(self, n) -> np.ndarray:
        """Target one-sided displacement PSD ``G_d(n)`` (m^3), Eq. (3.21)."""
        return self.Gd_n0 * (np.asarray(n, dtype=float) / self.n0) ** (-self.waviness)

    def window(self, x, derivative: int = 0) -> np.ndarray:
        """The raised-cosine end taper over ``taper`` m at each end (1 inside), or its slope (1/m),
        at positions x (m), shape of x: the profile is the cosine sum times this."""
        return self._window(np.asarray(x, dtype=float), derivative)

    def _window(self, x, derivative=0):
        T, L = float(self.taper), self.length
        if T == 0:
            return np.ones_like(x) if derivative == 0 else np.zeros_like(x)
        out = np.ones_like(x) if derivative == 0 else np.zeros_like(x)
        for edge in (x, L - x):
            s = -1.0 if edge is not x else 1.0
            m = edge < T
            e = edge[m]
            if derivative == 0:
                out[m] *= 0.5 * (1 - np.cos(np.pi * e / T))
            else:
                out[m] = s * 0.5 * np.pi / T * np.sin(np.pi * e / T)
        return out

    def _sum(self, x, derivative):
        n, amp, phase = self._coef
        out = np.zeros_like(x)
        for i0 in range(0, n.size, 256):                 # chunks bound the memory
            sl = slice(i0, i0 + 256)
            arg = 2 * np.pi * n[sl, None] * x[None, :] + phase[sl, None]
            if derivative == 0:
                out += amp[sl] @ np.cos(arg)
            else:
                out -= (2 * np.pi * n[sl] * amp[sl]) @ np.sin(arg)
        return out

    def fast(self, x, derivative: int = 0) -> np.ndarray:
        """Like :meth:`__call__`, through a cubic-Hermite interpolant of the
        profile sampled by FFT on a grid of ``spacing/40`` (relative error
        ~ (pi/20)^4 / 384 < 2e-6 on the shortest wavelength).  Used by the
        solver: O(M log M) instead of O(N n_x)."""
        if self._interp is None:
            n, amp, phase = self._coef
            dn = 1.0 / self.length
            M = int(2 ** np.ceil(np.log2(max(40 * n.size, 2 * n.size + 2))))
            c = np.zeros(M, dtype=complex)
            idx = np.rint(n / dn).astype(int)
            c[idx] = amp * np.exp(1j * phase)
            xg = np.arange(M) * self.length / M
            r = (M * np.fft.ifft(c)).real
            dr = (M * np.fft.ifft(c * 2j * np.pi * np.arange(M) * dn)).real
            xg, r, dr = np.append(xg, self.length), np.append(r, r[0]), np.append(dr, dr[0])
            win, dwin = self._window(xg), self._window(xg, 1)
            from scipy.interpolate import CubicHermiteSpline      # here: import bvi_lib does not need it

            object.__setattr__(self, "_interp", CubicHermiteSpline(xg, r * win, dr * win + r * dwin))
        x = np.atleast_1d(np.asarray(x, dtype=float))
        inside = (x >= 0) & (x <= self.length)
        out = np.zeros_like(x)
        if np.any(inside):
            out[inside] = self._interp(x[inside], derivative)
        return out

    def __call__(self, x, derivative: int = 0) -> np.ndarray:
        """Profile ``r(x)`` (m) or its slope ``dr/dx``; zero outside [0, L_p]."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        inside = (x >= 0) & (x <= self.length)
        out = np.zeros_like(x)
        xi = x[inside]
        if xi.size:
            if derivative == 0:
                out[inside] = self._sum(xi, 0) * self._window(xi)
            elif derivative == 1:
                out[inside] = self._sum(xi, 1) * self._window(xi) + self._sum(xi, 0) * self._window(xi, 1)
            else:
                raise ValueError("derivative must be 0 or 1")
        return out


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
        r = _sample(function, grid, "the road function")
        if slope is None:
            dr = self._slope(grid, grid[1] - grid[0])
        else:
            dr = _sample(slope, grid, "the road's slope function", 1)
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
        return (_sample(self.function, hi, what) - _sample(self.function, lo, what)) / (hi - lo)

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
            return _sample(self.function, s, "the road function")
        d = self._slope(s, self._grid[1] - self._grid[0]) if self.slope is None else \
            _sample(self.slope, s, "the road's slope function", 1)
        return np.where((x >= 0) & (x <= self.length), d, 0.0)

    def fast(self, x, derivative: int = 0) -> np.ndarray:
        """The Hermite interpolant of the table (what the solver reads), shape (n_x,)."""
        derivative = check_derivative(derivative)
        x = np.atleast_1d(np.asarray(x, dtype=float))
        out = self._interp(np.clip(x, 0.0, self.length), derivative)
        return out if derivative == 0 else np.where((x >= 0) & (x <= self.length), out, 0.0)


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
                val = _sample(r, x)
            else:
                h = 1e-3
                lo, hi = np.clip(x - h, 0.0, length), np.clip(x + h, 0.0, length)
                val = (_sample(r, hi) - _sample(r, lo)) / (hi - lo)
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


def _sample(r, x, what: str = "the road callable", derivative: int = 0):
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
