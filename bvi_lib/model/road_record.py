"""Measured road profiles: samples ``(x, r)`` of a profilometer record, and their CSV files.

A record is a longitudinal profile along one wheel track: positions ``x``
(m, increasing, no repeats) and elevations ``r`` (m, upward positive).  The
road coordinate is ``s = x - start`` (``start`` defaults to the first
sample), so a record starts at the beginning of the approach; it ends at
``length = x[-1] - start``.  Between samples the profile is interpolated
(a not-a-knot cubic spline by default, or linearly); beyond the record it
stays at its end levels.  A :class:`MeasuredRoad` is a
:class:`bvi_lib.model.road.Road`: :func:`bvi_lib.simulate` runs it on the
approach, the bridge and the exit, and refuses one shorter than those.

CSV format
----------
UTF-8 text, ``#`` lines first (free text: the provenance, kept in
``MeasuredRoad.source``), then a header row and one row per sample::

    # profilometer run 3, left wheel track, 2026-05-04
    x_m,r_m
    0.000,0.00012
    0.050,0.00015
    ...

Columns: ``x_m`` (position, m) and one elevation column, ``r_m`` (m) or
``r_mm`` (mm, converted to m on reading); the unit is in the column name,
and other names are refused.  Empty cells, ``nan`` and non-numbers are
refused with the row; so are unsorted or repeated positions.  No OpenCRG
reader is used: the one on PyPI (crgutils 0.1.1, April 2026) has a single
release and states no licence.

Units: metres (``r_mm`` read in millimetres), upward positive.
"""
from __future__ import annotations

import csv
import hashlib
import io
from pathlib import Path

import numpy as np

from ..infra.cache import write_atomic
from ..infra.checks import check_choice, check_real
from .road import Road, check_derivative

#: Elevation columns a CSV may hold, with their factor to metres.
ELEVATION_COLUMNS = {"r_m": 1.0, "r_mm": 1e-3}


class MeasuredRoad(Road):
    """A road from measured samples ``(x, r)``.

    Parameters
    ----------
    x : array_like, shape (n,)
        Positions (m), strictly increasing, finite; n >= 4.
    r : array_like, shape (n,)
        Elevations (m, up +), finite (a gap in the record must be filled or cut first).
    start : float, optional
        Position (m) taken as the start of the road (``s = 0``); default
        ``x[0]``; ``x[0] <= start < x[-1]``.
    interpolation : {"cubic", "linear"}
        Between samples: a not-a-knot cubic spline (error ~ h^4 on a smooth
        profile) or straight lines (no overshoot at a step in the record).
    source : str
        Provenance (instrument, date, track); written back to CSV.

    Attributes
    ----------
    length : float
        ``x[-1] - start`` (m).
    sampling : float
        Coarsest sampling interval ``max(diff(x))`` (m), compared with what
        the vehicle needs by :func:`bvi_lib.model.road.check_sampling`.
    spacing : float
        Finest interval ``min(diff(x))`` (m): the solver's grids use 1/20 of it.
    """

    def __init__(self, x, r, start: float | None = None, interpolation: str = "cubic", source: str = ""):
        x, r = _samples("x", x), _samples("r", r)
        if x.size != r.size:
            raise ValueError(f"x and r must have the same length, got {x.size} and {r.size}")
        if x.size < 4:
            raise ValueError(f"a measured road needs at least 4 samples, got {x.size}")
        dx = np.diff(x)
        if np.any(dx <= 0):
            i = int(np.flatnonzero(dx <= 0)[0])
            what = "repeated" if dx[i] == 0 else "unsorted"
            raise ValueError(f"x must be strictly increasing: {what} positions x[{i}] = {x[i]:g} m, "
                             f"x[{i + 1}] = {x[i + 1]:g} m (sort the record and drop repeats first)")
        self.x, self.r = x, r
        self.x.flags.writeable = self.r.flags.writeable = False
        self.start = float(x[0]) if start is None else check_real("start [m]", start, x[0], x[-1], hi_open=True)
        self.interpolation = check_choice("interpolation", interpolation, ("cubic", "linear"))
        if not isinstance(source, str):
            raise TypeError(f"source must be a str (the record's provenance), got {type(source).__name__}")
        self.source = source
        self.length = float(x[-1] - self.start)
        self.sampling = float(dx.max())
        self.spacing = float(dx.min())
        from scipy.interpolate import CubicSpline      # here: import bvi_lib does not need it
        self._spline = CubicSpline(x, r) if interpolation == "cubic" else None
        self.kinked = interpolation == "linear"
        h = hashlib.sha256(repr(("MeasuredRoad", self.start, self.interpolation)).encode())
        h.update(x.tobytes())
        h.update(r.tobytes())
        self._fingerprint = h.hexdigest()

    @property
    def fingerprint(self) -> str:
        """SHA-256 of the samples, the start and the interpolation (not the provenance text)."""
        return self._fingerprint

    def __repr__(self):
        return (f"MeasuredRoad({self.x.size} samples, length={self.length:g} m, sampling={self.sampling:g} m, "
                f"{self.interpolation})")

    def summary(self) -> dict:
        return {**super().summary(), "samples": int(self.x.size), "sampling": self.sampling,
                "interpolation": self.interpolation, "source": self.source}

    @classmethod
    def read_csv(cls, path, start: float | None = None, interpolation: str = "cubic") -> "MeasuredRoad":
        """:func:`read_csv`: a record from a CSV file (format in the module docstring)."""
        return read_csv(path, start=start, interpolation=interpolation)

    def to_csv(self, path) -> Path:
        """:func:`write_csv` of this record's samples and provenance."""
        return write_csv(path, self.x, self.r, self.source)

    def __call__(self, s, derivative: int = 0) -> np.ndarray:
        """Elevation (m) or slope at road coordinates `s`, shape (n_s,); end levels beyond the record."""
        derivative = check_derivative(derivative)
        s = np.atleast_1d(np.asarray(s, dtype=float))
        xs = s + self.start
        inside = (xs >= self.x[0]) & (xs <= self.x[-1])
        xc = np.clip(xs, self.x[0], self.x[-1])
        if self._spline is not None:
            out = self._spline(xc, derivative)
        elif derivative == 0:
            out = np.interp(xc, self.x, self.r)
        else:
            i = np.clip(np.searchsorted(self.x, xc, side="right") - 1, 0, self.x.size - 2)
            out = (self.r[i + 1] - self.r[i]) / (self.x[i + 1] - self.x[i])
        return out if derivative == 0 else np.where(inside, out, 0.0)


def _samples(name, value) -> np.ndarray:
    try:
        a = np.array(value, dtype=float).ravel() if np.ndim(value) <= 1 else None
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a 1-D array of numbers, got {type(value).__name__}") from None
    if a is None:
        raise ValueError(f"{name} must be 1-D, got shape {np.shape(value)}")
    bad = ~np.isfinite(a)
    if np.any(bad):
        idx = np.flatnonzero(bad)
        raise ValueError(f"{name} has {idx.size} non-finite (NaN or inf) samples, first at index {idx[0]}: "
                         "a gap in a record must be filled or cut before it is used")
    return a


def read_csv(path, start: float | None = None, interpolation: str = "cubic") -> MeasuredRoad:
    """Read a measured road from CSV (format in the module docstring).

    Parameters
    ----------
    path : str or Path
    start, interpolation
        As :class:`MeasuredRoad`.

    Returns
    -------
    MeasuredRoad
        ``source`` holds the file's ``#`` lines and its name.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    comments, rows = [], []
    for line in text.splitlines():
        (comments if line.startswith("#") else rows).append(line)
    rows = [r for r in rows if r.strip()]
    if not rows:
        raise ValueError(f"{path}: no header row (expected 'x_m,r_m' or 'x_m,r_mm')")
    reader = csv.reader(rows)
    header = [h.strip() for h in next(reader)]
    elevation = [h for h in header if h in ELEVATION_COLUMNS]
    if "x_m" not in header or len(elevation) != 1 or len(header) != 2:
        raise ValueError(f"{path}: columns must be 'x_m' and one of {sorted(ELEVATION_COLUMNS)} (the unit is in "
                         f"the name), got {header}")
    ix, ir = header.index("x_m"), header.index(elevation[0])
    x, r = [], []
    for n, row in enumerate(reader, start=2 + len(comments)):
        if len(row) != 2:
            raise ValueError(f"{path}, line {n}: expected 2 cells, got {len(row)}: {row}")
        try:
            x.append(float(row[ix]))
            r.append(float(row[ir]))
        except ValueError:
            raise ValueError(f"{path}, line {n}: not a number in {row} (a gap in the record must be filled "
                             "or cut before it is used)") from None
    try:
        x_a, r_a = np.asarray(x), np.asarray(r) * ELEVATION_COLUMNS[elevation[0]]
        source = "\n".join(c[1:].strip() for c in comments)
        return MeasuredRoad(x_a, r_a, start=start, interpolation=interpolation,
                            source=(source + "\n" if source else "") + f"read from {path.name}")
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None


def write_csv(path, x, r, source: str = "") -> Path:
    """Write samples ``(x, r)`` (m) as a measured-road CSV (atomically, every digit kept).

    Parameters
    ----------
    path : str or Path
    x, r : array_like, shape (n,)
        Positions and elevations (m); checked as :class:`MeasuredRoad` does.
    source : str
        Provenance, written as ``#`` lines.

    Returns
    -------
    Path
    """
    road = MeasuredRoad(x, r, source=source)
    buf = io.StringIO()
    for line in source.splitlines():
        buf.write(f"# {line}\n")
    buf.write("x_m,r_m\n")
    for xi, ri in zip(road.x, road.r):
        buf.write(f"{float(xi)!r},{float(ri)!r}\n")
    data = buf.getvalue().encode("utf-8")
    return write_atomic(path, lambda fh: fh.write(data))
