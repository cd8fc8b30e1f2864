"""Disk cache for expensive sweeps (Monte Carlo over roughness seeds).

``cached(path, key, compute)`` returns the arrays stored at `path` when the
file was made with the same `key` *and the same code*; otherwise it calls
``compute()`` (a dict of arrays), stores the result and returns it.  The
cache is never the only path: a fresh checkout recomputes.

What makes it trustworthy
-------------------------
- **Keyed on the code as well as the parameters**: the stored key holds
  :func:`code_fingerprint` -- the package version and a SHA-256 of every
  ``bvi_lib`` source file and every ``data/`` file -- so a change to the
  model (say the half-car geometry) invalidates every cached sweep.
- **Keys are exact**: arrays enter the key by a hash of their bytes, objects
  with a ``fingerprint`` (e.g. :class:`~bvi_lib.model.road.RoadProfile`) by it;
  anything else that is not plain JSON is refused (``TypeError``) rather
  than stringified (``str`` of a large array elides its middle).
- **Atomic writes**: a temporary file in the same folder, flushed and
  ``fsync``-ed, then ``os.replace`` -- a writer killed mid-way leaves the
  old file or none, never a partial one.
- **Self-healing**: an unreadable file (truncated, empty, not a zip, missing
  key) is discarded with a :class:`CacheWarning` and recomputed.
- ``path`` always ends in ``.npz`` (appended when missing), so the file
  read is the file written.
- **Nothing loaded can run code**: files are read with
  ``numpy.load(allow_pickle=False)``; :func:`to_storable` / :func:`from_storable`
  store the results of sweeps (numbers, strings, arrays, tuples, lists, dicts
  and ``bvi_lib`` dataclasses) as JSON plus arrays, with no pickle (see
  :mod:`bvi_lib.infra.sweep` for the trust model).
- **Errors name the file**: a failed write (a full disk, a read-only folder)
  raises ``OSError`` naming the path and what was kept; temporary files left
  by killed writers are removed by :func:`clean_stale_temporaries`.
"""
from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
import os
import tempfile
import time
import warnings
from functools import lru_cache
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np

_PACKAGE = Path(__file__).resolve().parents[1]
_DATA = _PACKAGE.parent / "data"


class CacheWarning(UserWarning):
    """A cache file could not be read and was recomputed."""


def tree_fingerprint(package_dir, data_dir, version: str) -> str:
    """SHA-256 over `version`, every ``*.py`` below `package_dir` and every file below `data_dir`."""
    package_dir, data_dir = Path(package_dir), Path(data_dir)
    h = hashlib.sha256(version.encode())
    files = sorted(package_dir.rglob("*.py"))
    if data_dir.is_dir():
        files += sorted(p for p in data_dir.rglob("*") if p.is_file())
    for f in files:
        h.update(f.name.encode() + b"\0" + str(f.stat().st_size).encode() + b"\0")
        h.update(f.read_bytes())
    return h.hexdigest()


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """:func:`tree_fingerprint` of the installed ``bvi_lib`` (version, sources) and ``data/``."""
    try:
        ver = version("bvi_lib")
    except PackageNotFoundError:
        ver = "unknown"
    return tree_fingerprint(_PACKAGE, _DATA, ver)


def _key_default(value):
    if isinstance(value, np.ndarray):
        a = np.ascontiguousarray(value)
        return {"sha256": hashlib.sha256(a.tobytes()).hexdigest(), "shape": a.shape, "dtype": str(a.dtype)}
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (Path, range)):
        return repr(value)
    if isinstance(value, (set, frozenset)):
        return sorted(value)
    fp = getattr(value, "fingerprint", None)
    if isinstance(fp, str):
        return {"type": type(value).__name__, "fingerprint": fp}
    raise TypeError(f"cache key: {type(value).__name__} {value!r:.80} has no exact JSON form; "
                    "pass numbers, strings, lists, dicts, arrays or objects with a fingerprint")


def key_string(key: dict) -> str:
    """The exact text stored with a cached result: parameters and code fingerprint."""
    if not isinstance(key, dict):
        raise TypeError(f"key must be a dict describing what the result depends on, got {type(key).__name__}")
    return json.dumps({"parameters": key, "code": code_fingerprint()}, sort_keys=True, default=_key_default)


def npz_path(path) -> Path:
    """`path` with the ``.npz`` suffix numpy writes (appended when missing)."""
    path = Path(path)
    return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")


def _load(path: Path, key_s: str):
    """The stored arrays if `path` holds a result for `key_s`; None if absent or stale."""
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as f:
            if str(f["__key__"]) != key_s:
                return None
            return {k: f[k] for k in f.files if k != "__key__"}
    except Exception as exc:                           # noqa: BLE001 - BadZipFile, EOFError, zlib, KeyError, ...
        warnings.warn(f"cache file {path} is unreadable ({type(exc).__name__}: {exc}); "
                      "discarded and recomputed", CacheWarning, stacklevel=3)
        path.unlink(missing_ok=True)
        return None


#: A temporary file of :func:`write_atomic` older than this (s) belongs to a killed writer.
STALE_SECONDS = 900.0


def clean_stale_temporaries(folder, age: float = STALE_SECONDS) -> list:
    """Remove the temporary files (``.<name>.*.tmp``) that :func:`write_atomic` left in `folder`
    more than `age` seconds ago (a writer killed between creating and renaming one); younger
    ones may belong to a writer at work.  Returns the paths removed."""
    folder = Path(folder)
    removed = []
    if not folder.is_dir():
        return removed
    now = time.time()
    for f in folder.glob(".*.tmp"):
        try:
            if f.is_file() and now - f.stat().st_mtime > age:
                f.unlink()
                removed.append(f)
        except OSError:                                 # gone meanwhile, or not ours to remove
            pass
    return removed


def write_failure(path, exc: OSError, kept: str) -> OSError:
    """An ``OSError`` of the same kind as `exc` whose one-line message names `path`, the cause
    (``No space left on device``, ``Permission denied``...) and `kept` (what is still there)."""
    reason = exc.strerror or str(exc) or type(exc).__name__
    return type(exc)(exc.errno, f"could not write {path}: {reason}; {kept}")


def write_atomic(path, write, kept: str = "the previous file, if any, is unchanged", mode: int | None = None) -> Path:
    """Create `path` atomically: ``write(fh)`` fills a temporary file in the same folder (binary),
    which is flushed, fsync-ed and renamed over `path`; on any failure the old file stays.

    The file has the temporary's mode 0600 (private caches) unless `mode` is given (e.g. 0o644 for
    web pages that a server running as another user must read), set before the rename.

    Raises
    ------
    OSError
        Of the original kind (``errno`` kept), naming `path`, the cause and `kept`.
    """
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, path)
    except OSError as exc:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise write_failure(path, exc, kept) from exc
    except BaseException:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise
    return path


def save_atomic(path, arrays: dict, kept: str = "the previous file, if any, is unchanged") -> Path:
    """Write `arrays` to `path` (.npz) atomically (:func:`write_atomic`; `kept` for its error)."""
    return write_atomic(npz_path(path), lambda fh: np.savez(fh, **arrays), kept)


def cached(path, key: dict, compute) -> dict:
    """Load or compute-and-store a dict of numpy arrays.

    Parameters
    ----------
    path : path-like
        ``.npz`` file (the suffix is appended when missing).
    key : dict
        Everything the result depends on besides the code: numbers,
        strings, lists, dicts, arrays (hashed), objects with a
        ``fingerprint``.  Include every seed.
    compute : callable () -> dict {name: array_like}
        Numeric or string arrays only (stored without pickle).

    Returns
    -------
    dict {name: ndarray}

    Warns
    -----
    CacheWarning
        If the file is unreadable (recomputed) or cannot be written (a full disk, a read-only
        folder: the message names the path; the result is returned, not stored).
    """
    path = npz_path(path)
    key_s = key_string(key)
    hit = _load(path, key_s)
    if hit is not None:
        return hit
    data = {k: np.asarray(v) for k, v in compute().items()}
    bad = [k for k, v in data.items() if v.dtype == object]
    if bad or "__key__" in data:
        raise TypeError(f"compute() must return numeric or string arrays (no objects, no '__key__'); "
                        f"offending entries: {bad or ['__key__']}")
    clean_stale_temporaries(path.parent)
    try:
        save_atomic(path, dict(data, __key__=np.array(key_s)),
                    kept="the result is returned but not stored (recomputed next time); free space or "
                         "choose another cache folder")
    except OSError as exc:                            # the result is right: say it was not kept, go on
        warnings.warn(str(exc), CacheWarning, stacklevel=2)
    return data


# --- results as JSON plus arrays: storage that never executes what it loads -------------------

def _hex(x: float) -> str:
    return float(x).hex()


def to_storable(value, arrays: dict):
    """A JSON tree for `value`, its arrays added to `arrays`; no pickle.

    `arrays` collects the arrays by dtype and shape (``{"a<k>": [ndarray, ...]}``), so that
    :func:`packed` stores each group as one stacked array: a chunk of 25 feature vectors is one
    member of the ``.npz``, not 25 (each member costs a zip entry to write and to read).

    Exact for: None, bool, int, float (hexadecimal, so every bit and nan/inf survive), complex,
    str, bytes, numpy scalars and arrays of any non-object dtype, tuple, list, dict (keys of these
    types too) and dataclasses defined in ``bvi_lib`` (their fields, recursively).

    Raises
    ------
    TypeError
        Naming the type of the first value that has no such form (say, an object array or a class
        of another package): loading it would need pickle, which can run code.
    """
    if isinstance(value, (np.ndarray, np.generic)):              # first: np.float64 is also a float
        a = np.asarray(value)
        if a.dtype.hasobject:
            raise TypeError(f"an array of dtype {a.dtype} (Python objects) cannot be stored without pickle")
        group = (a.dtype.str, a.shape)
        name = next((k for k, v in arrays.items() if (v[0].dtype.str, v[0].shape) == group), f"a{len(arrays)}")
        arrays.setdefault(name, []).append(a)
        return {"t": "array" if isinstance(value, np.ndarray) else "scalar", "v": [name, len(arrays[name]) - 1]}
    if value is None or isinstance(value, (bool, str)):
        return {"t": "atom", "v": str(value) if isinstance(value, str) else value}
    if isinstance(value, int):
        return {"t": "int", "v": str(value)}
    if isinstance(value, float):
        return {"t": "float", "v": _hex(value)}
    if isinstance(value, complex):
        return {"t": "complex", "v": [_hex(value.real), _hex(value.imag)]}
    if isinstance(value, bytes):
        return {"t": "bytes", "v": value.hex()}
    if isinstance(value, (tuple, list)):
        return {"t": type(value).__name__, "v": [to_storable(v, arrays) for v in value]}
    if isinstance(value, dict):
        return {"t": "dict", "v": [[to_storable(k, arrays), to_storable(v, arrays)] for k, v in value.items()]}
    cls = type(value)
    if dataclasses.is_dataclass(value) and cls.__module__.split(".")[0] == "bvi_lib":
        return {"t": "dataclass", "cls": [cls.__module__, cls.__qualname__],
                "v": {f.name: to_storable(getattr(value, f.name), arrays) for f in dataclasses.fields(value)}}
    raise TypeError(f"a {cls.__module__}.{cls.__qualname__} cannot be stored without pickle (storable: "
                    "numbers, strings, arrays, tuples, lists, dicts and bvi_lib dataclasses)")


def packed(arrays: dict) -> dict:
    """The groups :func:`to_storable` collected, each stacked into one array (``{"a<k>": ndarray}``,
    first axis: the group's arrays in order), ready for ``numpy.savez``."""
    return {name: np.stack(group) for name, group in arrays.items()}


def _dataclass(module: str, qualname: str):
    if not (module == "bvi_lib" or module.startswith("bvi_lib.")) or not all(
            part.isidentifier() for part in module.split(".") + qualname.split(".")):
        raise ValueError(f"stored class {module}.{qualname} is not a bvi_lib dataclass")
    obj = importlib.import_module(module)
    for part in qualname.split("."):
        obj = getattr(obj, part)
    if not (isinstance(obj, type) and dataclasses.is_dataclass(obj)):
        raise ValueError(f"stored class {module}.{qualname} is not a bvi_lib dataclass")
    return obj


def from_storable(tree, arrays):
    """The value :func:`to_storable` stored (`arrays`: :func:`packed` of its arrays, e.g. the loaded
    npz, read without pickle).

    A ``bvi_lib`` dataclass is rebuilt field by field (``object.__new__`` and its fields set), so
    no constructor runs; only classes of the ``bvi_lib`` package are looked up.

    Raises
    ------
    ValueError
        For a tree this function did not write (an unknown tag, a foreign class).
    """
    if not isinstance(tree, dict) or "t" not in tree:
        raise ValueError(f"not a stored value: {tree!r:.60}")
    t, v = tree["t"], tree.get("v")
    if t == "atom":
        if v is not None and not isinstance(v, (bool, str)):
            raise ValueError(f"not a stored atom: {v!r:.60}")
        return v
    if t == "int":
        return int(v)
    if t == "float":
        return float.fromhex(v)
    if t == "complex":
        return complex(float.fromhex(v[0]), float.fromhex(v[1]))
    if t == "bytes":
        return bytes.fromhex(v)
    if t in ("array", "scalar"):
        name, i = v
        a = np.array(arrays[name][int(i)])
        return a if t == "array" else a[()]
    if t in ("tuple", "list"):
        items = [from_storable(x, arrays) for x in v]
        return tuple(items) if t == "tuple" else items
    if t == "dict":
        return {from_storable(k, arrays): from_storable(x, arrays) for k, x in v}
    if t == "dataclass":
        cls = _dataclass(*tree["cls"])
        obj = object.__new__(cls)
        names = {f.name for f in dataclasses.fields(cls)}
        if set(v) != names:
            raise ValueError(f"stored {cls.__qualname__} has fields {sorted(v)}, the class {sorted(names)}")
        for name, x in v.items():
            object.__setattr__(obj, name, from_storable(x, arrays))
        return obj
    raise ValueError(f"unknown stored tag {t!r}")
