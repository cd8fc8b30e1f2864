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

Units: metres, upward positive, x from the left support.
"""
from __future__ import annotations

import hashlib
import warnings
from dataclasses import dataclass, field

import numpy as np

from .checks import check_choice, check_number, check_seed

#: ISO 8608 geometric-mean ``G_d(n0)`` (m^3) at n0 = 0.1 cycle/m.
ISO_CLASSES = {c: 16e-6 * 4**i for i, c in enumerate("ABCDEFGH")}


#: Largest number of FFT samples of the interpolant (:meth:`RoadProfile.fast`):
#: 2**24 complex samples are about 1 GiB of work arrays.
MAX_FFT_SAMPLES = 2**24


@dataclass(frozen=True, eq=False)
class RoadProfile:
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


class ShiftedProfile:
    """The part of a longer :class:`RoadProfile` that lies on the bridge, in bridge coordinates.

    A road with an approach of length ``a`` before the bridge: the profile's
    coordinate ``s`` starts at the beginning of the approach, the bridge
    occupies ``a <= s <= a + L``, and the bridge sees ``r(x + a)``.
    :func:`bvi_lib.simulate` builds one when ``approach_length > 0``.

    Parameters
    ----------
    profile : RoadProfile
    offset : float
        ``a`` (m), >= 0.
    """

    def __init__(self, profile: RoadProfile, offset: float):
        if not isinstance(profile, RoadProfile):
            raise TypeError(f"profile must be a RoadProfile, got {type(profile).__name__}")
        self.profile = profile
        self.offset = check_number("offset [m]", offset, positive=False)
        if self.offset > profile.length:
            raise ValueError(f"offset must satisfy 0 <= offset <= the profile length {profile.length:g} m, got {offset!r}")
        self.spacing = profile.spacing
        self.fingerprint = hashlib.sha256(f"{profile.fingerprint}+{self.offset!r}".encode()).hexdigest()

    def __call__(self, x, derivative: int = 0) -> np.ndarray:
        return self.profile(np.asarray(x, dtype=float) + self.offset, derivative)

    def fast(self, x, derivative: int = 0) -> np.ndarray:
        return self.profile.fast(np.asarray(x, dtype=float) + self.offset, derivative)


def road_function(road, length: float):
    """Normalise the ``road=`` argument of :func:`bvi_lib.simulate`.

    Returns a callable ``f(x, derivative)`` or None for a smooth road.
    Accepts None, a :class:`RoadProfile` (or the :class:`ShiftedProfile` part
    of one), a class letter ("A"-"H", seed 0),
    or any callable ``r(x)`` (m, upward positive).  A plain callable is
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
    raise TypeError(f"road must be None, a class letter 'A'-'H', a RoadProfile or a callable r(x); got {road!r:.80}")


def _sample(r, x):
    try:
        val = np.asarray(r(x), dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"the road callable failed on an array of positions 0 <= x <= L: {exc}") from exc
    try:
        val = np.broadcast_to(val, x.shape).astype(float)
    except ValueError:
        raise ValueError(f"the road callable must return one elevation per position (shape {x.shape}), "
                         f"got shape {val.shape}") from None
    if not np.all(np.isfinite(val)):
        raise ValueError("the road callable returned non-finite values on the bridge")
    if np.max(np.abs(val)) > 0.5:
        warnings.warn(f"the road callable reaches |r| = {np.max(np.abs(val)):.3g} m: far beyond any road "
                      "roughness (metres, not millimetres?)", UserWarning, stacklevel=4)
    return val
