"""An ISO 8608 road realisation (thesis Eqs. 3.21-3.22, 4.21-4.22): :class:`RoadProfile`, the
random-phase sum of Eq. (3.22) tapered at both ends, and the class levels :data:`ISO_CLASSES`.
The PSD, the amplitude convention (``amplitude="thesis"`` vs ``"iso"``), the class scaling, the
taper and the seeds are described in :mod:`bvi_lib.model.road`.

Units: metres, upward positive; ``s`` (m) from the start of the road.
"""
from __future__ import annotations

import hashlib
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..infra.checks import check_choice, check_number, check_seed
from .road_base import Road

#: ISO 8608 geometric-mean ``G_d(n0)`` (m^3) at n0 = 0.1 cycle/m.
ISO_CLASSES = {c: 16e-6 * 4**i for i, c in enumerate("ABCDEFGH")}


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
