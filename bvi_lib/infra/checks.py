"""Input checks shared by the public API.

Every check names the parameter and the valid range in its message:
``TypeError`` for a value of the wrong kind (a string, ``None``, a list
where a number is needed, a class where an instance is needed, a non-bool
flag), ``ValueError`` for a value of the right kind outside its range
(non-finite, negative, beyond a physical limit).  Booleans are never taken
as numbers and numbers never as booleans.
"""
from __future__ import annotations

import numbers
import operator

import numpy as np


def _kind(value) -> str:
    return f"{type(value).__name__} {value!r:.60}"


def check_real(name: str, value, lo=None, hi=None, lo_open: bool = False, hi_open: bool = False) -> float:
    """``float(value)`` for a finite real number within the given bounds.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    lo, hi : float, optional
        Bounds; ``lo_open``/``hi_open`` make them strict.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
            value = value.item()
        else:
            raise TypeError(f"{name} must be a real number{_range(lo, hi, lo_open, hi_open)}, got {_kind(value)}")
    v = float(value)
    bad = not np.isfinite(v)
    bad |= lo is not None and (v <= lo if lo_open else v < lo)
    bad |= hi is not None and (v >= hi if hi_open else v > hi)
    if bad:
        raise ValueError(f"{name} must be a finite number{_range(lo, hi, lo_open, hi_open)}, got {value!r}")
    return v


def _range(lo, hi, lo_open, hi_open) -> str:
    if lo is None and hi is None:
        return ""
    if hi is None:
        return f" {'>' if lo_open else '>='} {lo:g}"
    if lo is None:
        return f" {'<' if hi_open else '<='} {hi:g}"
    return f" in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


def check_number(name: str, value, positive: bool = True) -> float:
    """A finite number > 0 (or >= 0 with ``positive=False``)."""
    return check_real(name, value, lo=0.0, lo_open=positive)


def check_int(name: str, value, lo=None, hi=None) -> int:
    """An integer (Python or numpy; not a bool, not a float) within [lo, hi]."""
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be an integer{_range(lo, hi, False, False)}, got {_kind(value)}")
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer{_range(lo, hi, False, False)}, got {_kind(value)}") from None
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise ValueError(f"{name} must be an integer{_range(lo, hi, False, False)}, got {value!r}")
    return int(v)


def check_bool(name: str, value) -> bool:
    """A real boolean (``"no"``, ``"False"``, 0 or None are refused: they would read as True/False silently)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {_kind(value)}")
    return bool(value)


def check_choice(name: str, value, options):
    """`value` if it is one of `options` (compared by equality, type-checked)."""
    opts = tuple(options)
    try:
        ok = any(type(value) is type(o) and value == o for o in opts)
    except Exception:                                  # noqa: BLE001 - an uncomparable value is not a choice
        ok = False
    if not ok:
        raise ValueError(f"{name} must be one of {', '.join(repr(o) for o in opts)}; got {value!r}")
    return value


def check_seed(name: str, value) -> tuple:
    """The int seed to use and how it was obtained.

    Accepts an int >= 0 (``"given"``), None (a fresh seed from the operating
    system's entropy, ``"drawn from entropy"``), a
    :class:`numpy.random.Generator` (an int drawn from it, ``"drawn from a
    Generator"``) or a :class:`numpy.random.SeedSequence`.

    Returns
    -------
    (int, str)
    """
    if value is None:
        return int(np.random.SeedSequence().entropy), "drawn from entropy"
    if isinstance(value, np.random.Generator):
        return int(value.integers(0, 2**63 - 1)), "drawn from a Generator"
    if isinstance(value, np.random.SeedSequence):
        return int(value.generate_state(2, np.uint64).astype(object)[0]), "drawn from a SeedSequence"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be an int >= 0, None, a numpy Generator or SeedSequence; got {_kind(value)}")
    if value < 0:
        raise ValueError(f"{name} must be an int >= 0, got {value!r}")
    return int(value), "given"


def check_entropy(name: str, value):
    """The root of a :class:`numpy.random.SeedSequence`: None, an int >= 0, a non-empty sequence of them
    (e.g. ``[seed, 7]``, a child stream of `seed`) or a SeedSequence; never a bool.  Returned unchanged."""
    if value is None or isinstance(value, np.random.SeedSequence):
        return value
    items = list(value) if isinstance(value, (list, tuple, np.ndarray)) else [value]
    if not items:
        raise ValueError(f"{name} must be an int >= 0, a non-empty sequence of them or a SeedSequence, got []")
    for v in items:
        check_int(name, v, 0)
    return value


def check_array(name: str, value, ndim: int | None = 1, finite: bool = True) -> np.ndarray:
    """A float array of `ndim` dimensions (scalars promoted for ndim=1), finite if asked."""
    if value is None or isinstance(value, (str, bytes, dict)):
        raise TypeError(f"{name} must be an array of numbers, got {_kind(value)}")
    try:
        raw = np.asarray(value)
        if raw.dtype.kind == "c":
            raise TypeError(f"{name} must hold real numbers, got complex values")
        if raw.dtype.kind not in "biuf":
            raise ValueError
        a = raw.astype(float)
    except (TypeError, ValueError) as exc:
        if "complex" in str(exc):
            raise
        raise TypeError(f"{name} must be an array of numbers, got {_kind(value)}") from None
    if ndim == 1:
        a = np.atleast_1d(a)
    if ndim is not None and a.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {a.shape}")
    if finite and not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must hold finite numbers only (found NaN or inf)")
    return a


def check_positions(name: str, value, lo: float, hi: float) -> np.ndarray:
    """1-D finite positions within [lo, hi] (m)."""
    x = check_array(name, value)
    if np.any((x < lo) | (x > hi)):
        raise ValueError(f"{name} must lie on the bridge, {lo:g} <= {name} <= {hi:g} m; "
                         f"got values in [{x.min():g}, {x.max():g}]")
    return x


def check_instance(name: str, value, types, hint: str = ""):
    """`value` if it is an instance of `types`; a class passed instead of an instance is named as such."""
    if isinstance(value, type):
        raise TypeError(f"{name}: got the class {value.__name__}, not an instance; create one, "
                        f"e.g. {value.__name__}(...){' ' + hint if hint else ''}")
    if not isinstance(value, types):
        names = " or ".join(t.__name__ for t in (types if isinstance(types, tuple) else (types,)))
        raise TypeError(f"{name} must be a {names}{' ' + hint if hint else ''}, got {_kind(value)}")
    return value


def check_callable(name: str, value, hint: str = ""):
    """`value` if it can be called (a class is refused: an instance, a function or a lambda is meant)."""
    if not callable(value) or isinstance(value, type):
        raise TypeError(f"{name} must be a callable{' ' + hint if hint else ''}, got {_kind(value)}")
    return value


def check_text(name: str, value, allow_empty: bool = False) -> str:
    """A ``str`` (non-empty unless `allow_empty`)."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a str, got {_kind(value)}")
    if not allow_empty and not value.strip():
        raise ValueError(f"{name} must be a non-empty str, got {value!r}")
    return value


def check_path(name: str, value, must_exist: bool = False, folder: bool = True):
    """A :class:`pathlib.Path` from a non-empty str or path-like (``''`` would mean the working folder);
    with `must_exist` the folder must exist; a folder argument that names an existing file is refused."""
    import os
    from pathlib import Path

    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{name} must be a folder path (str or pathlib.Path), got {_kind(value)}")
    if isinstance(value, str) and not value.strip():
        raise ValueError(f"{name} must be a folder path, got the empty string (give '.' for the working folder)")
    p = Path(value)
    if must_exist and not p.exists():
        raise ValueError(f"{name} {str(p)!r} does not exist")
    if folder and p.exists() and not p.is_dir():
        raise ValueError(f"{name} {str(p)!r} is a file, not a folder")
    return p


def check_band(name: str, value, hi: float) -> tuple:
    """``(f_lo, f_hi)``: two finite frequencies with ``0 <= f_lo < f_hi < hi`` (Hz; `hi` the Nyquist frequency)."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        raise TypeError(f"{name} must be a pair (f_lo, f_hi) of frequencies in Hz, got {_kind(value)}")
    if len(value) != 2:
        raise ValueError(f"{name} must be a pair (f_lo, f_hi) of frequencies in Hz, got {len(value)} values")
    lo = check_real(f"{name}[0] (f_lo [Hz])", value[0], 0.0)
    f_hi = check_real(f"{name}[1] (f_hi [Hz])", value[1], 0.0)
    if not lo < f_hi < hi:
        raise ValueError(f"{name} must satisfy 0 <= f_lo < f_hi < Nyquist = {hi:g} Hz, got {tuple(value)}")
    return lo, f_hi


def check_ints(name: str, value, lo=None, hi=None, min_size: int = 1) -> list:
    """A list of integers in [lo, hi] from a sequence (not a str, not a single number), at least `min_size` long."""
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__iter__"):
        raise TypeError(f"{name} must be a sequence of integers{_range(lo, hi, False, False)}, got {_kind(value)}")
    out = [check_int(f"{name}[{i}]", v, lo, hi) for i, v in enumerate(value)]
    if len(out) < min_size:
        raise ValueError(f"{name} must hold at least {min_size} integer{'s' if min_size > 1 else ''}, got none")
    return out


def check_reals(name: str, value, lo=None, hi=None, min_size: int = 1, lo_open: bool = False) -> list:
    """A list of finite reals in [lo, hi] from a sequence (not a str, not a single number)."""
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__iter__"):
        raise TypeError(f"{name} must be a sequence of numbers{_range(lo, hi, lo_open, False)}, got {_kind(value)}")
    out = [check_real(f"{name}[{i}]", v, lo, hi, lo_open=lo_open) for i, v in enumerate(value)]
    if len(out) < min_size:
        raise ValueError(f"{name} must hold at least {min_size} number{'s' if min_size > 1 else ''}, got none")
    return out


def check_keywords(name: str, func, names) -> None:
    """Refuse, before anything runs, a callable `func` that cannot be called with the keywords `names`
    (an unknown one, or a required parameter missing).  Callables without a signature pass."""
    import inspect

    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):
        return
    try:
        sig.bind(**dict.fromkeys(names))
    except TypeError as exc:
        raise TypeError(f"{name}{sig} cannot be called with the keywords {list(names)}: {exc}") from None


def check_mapping(name: str, value, keys=(), min_size: int = 1):
    """`value` if it is a mapping (dict) holding `keys` and at least `min_size` entries."""
    from collections.abc import Mapping

    if not isinstance(value, Mapping):
        raise TypeError(f"{name} must be a dict, got {_kind(value)}")
    missing = [k for k in keys if k not in value]
    if missing:
        raise ValueError(f"{name} lacks the entries {missing} (it has {list(value)[:10]})")
    if len(value) < min_size:
        raise ValueError(f"{name} must hold at least {min_size} entr{'y' if min_size == 1 else 'ies'}, got none")
    return value


def env_seconds(name: str, default: float) -> float:
    """The environment variable `name` as a finite number of seconds > 0 (`default` when unset);
    ValueError naming the variable and what it got otherwise."""
    import os

    raw = os.environ.get(name, str(default))
    try:
        t = float(raw)
    except ValueError:
        raise ValueError(f"{name} must be a number of seconds > 0, got {raw!r}") from None
    if not 0 < t < float("inf"):
        raise ValueError(f"{name} must be a finite number of seconds > 0, got {raw!r}")
    return t
