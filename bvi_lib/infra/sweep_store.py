"""The resumable store of a sweep: fingerprints of the function and the grid, and the folder of
finished chunks (:class:`ChunkStore`), read without unpickling anything.

Knows no physics; the trust model of a store is in :mod:`bvi_lib.infra.sweep`'s docstring.
"""
from __future__ import annotations

import hashlib
import json
import os
import warnings
from pathlib import Path

import numpy as np

from .cache import CacheWarning, clean_stale_temporaries, from_storable, key_string, packed, to_storable, write_atomic


def _code_hash(code, h) -> None:
    h.update(code.co_code)
    h.update(repr(code.co_names).encode())
    for c in code.co_consts:
        if hasattr(c, "co_code"):
            _code_hash(c, h)
        else:
            h.update(repr(c).encode())


def function_fingerprint(func) -> str:
    """SHA-256 of a callable's qualified name, byte code (not its file name or line numbers, so a
    notebook cell keeps its fingerprint across kernels), default arguments and, for a
    ``functools.partial``, its bound arguments (all as exact JSON: :func:`bvi_lib.infra.cache.key_string`
    raises TypeError otherwise).  Values a closure captures are not included: pass them in the
    sweep's ``key``."""
    h = hashlib.sha256()
    bound = []
    target = func
    while hasattr(target, "func") and hasattr(target, "keywords"):          # functools.partial, nested
        bound.append({"args": list(target.args), "keywords": dict(target.keywords)})
        target = target.func
    h.update(f"{getattr(target, '__module__', '')}.{getattr(target, '__qualname__', type(target).__qualname__)}".encode())
    code = getattr(target, "__code__", None) or getattr(getattr(target, "__call__", None), "__code__", None)
    if code is not None:
        _code_hash(code, h)
    defaults = {"defaults": list(getattr(target, "__defaults__", None) or ()),
                "kwdefaults": dict(getattr(target, "__kwdefaults__", None) or {}), "bound": bound}
    try:
        h.update(key_string(defaults).encode())
    except TypeError as exc:
        raise TypeError(f"sweep(store=...): the function's default or bound arguments have no exact "
                        f"JSON form ({exc}); bind them in a closure and describe them in key=") from None
    return h.hexdigest()


def sweep_fingerprint(func, names, combos, seed, key) -> str:
    """SHA-256 of what a sweep's results depend on: the function (:func:`function_fingerprint`),
    the parameter `names`, the grid `combos` (list of tuples), the root `seed` (dict or None) and
    the caller's `key` (exact JSON, :func:`bvi_lib.infra.cache.key_string`)."""
    text = key_string({"function": function_fingerprint(func), "names": list(names),
                       "grid": [list(c) for c in combos], "seed": seed, "key": key})
    return hashlib.sha256(text.encode()).hexdigest()


class ChunkStore:
    """Finished chunks of one sweep in ``folder/<fingerprint>/``: one ``chunk-<lo>-<hi>.npz`` each.

    A chunk file holds its results as JSON plus arrays (:func:`bvi_lib.infra.cache.to_storable`) and
    is read with ``numpy.load(allow_pickle=False)``: loading a store never runs code, whoever
    wrote into it (module docstring, "Trust model").  A file that is not a readable chunk of this
    sweep (truncated, foreign, a planted pickle) is never executed and never deleted: it is moved
    to ``quarantine/`` with a :class:`~bvi_lib.infra.cache.CacheWarning` naming both paths.  Results
    that have no such form (an object of another package) are not stored: one warning, and the
    sweep goes on (not resumable); so is a failed write (a full disk), the warning naming the path.
    """

    FORMAT = 1

    def __init__(self, folder, fingerprint: str):
        self.dir = Path(folder) / fingerprint[:24]
        self.fingerprint = fingerprint
        self.stored = 0                   # points stored or found
        self.off = None                   # why this store stopped storing (warned once)

    def quarantine(self, f: Path, why: str) -> None:
        """Move `f` to ``quarantine/`` (never read again, kept for inspection) and warn."""
        dest = self.dir / "quarantine" / f.name
        try:
            dest.parent.mkdir(exist_ok=True)
            k = 1
            while dest.exists():
                dest, k = dest.with_name(f"{f.name}.{k}"), k + 1
            os.replace(f, dest)
            where = f"moved to {dest}"
        except OSError as exc:
            where = f"left in place (could not move it: {exc.strerror or exc})"
        warnings.warn(f"sweep store: {f} is not a readable chunk of this sweep ({why}); nothing in it was "
                      f"executed (the store reads no pickle); {where}; its points are recomputed -- inspect "
                      f"it, then delete it", CacheWarning, stacklevel=4)

    def read(self, f: Path) -> dict:
        """{index: result} of one chunk file (ValueError/OSError/... if it is not one of this sweep)."""
        with np.load(f, allow_pickle=False) as z:
            meta = json.loads(str(z["__meta__"][()]))
            if meta.get("format") != self.FORMAT or meta.get("fingerprint") != self.fingerprint:
                raise ValueError("written for another sweep or by another version")
            indices, trees = meta["indices"], meta["results"]
            if len(indices) != len(trees) or not all(isinstance(i, int) for i in indices):
                raise ValueError("inconsistent index list")
            arrays = {k: z[k] for k in z.files if k != "__meta__"}     # each group read once
        return {i: from_storable(t, arrays) for i, t in zip(indices, trees)}

    def load(self) -> dict:
        """{index: result} of every readable chunk file; anything else is quarantined (class docstring)."""
        done = {}
        if not self.dir.is_dir():
            return done
        clean_stale_temporaries(self.dir)
        for f in sorted(self.dir.iterdir()):
            if f.name == "quarantine" or (f.name.startswith(".") and f.name.endswith(".tmp")):
                continue
            if not (f.is_file() and f.name.startswith("chunk-") and f.suffix == ".npz"):
                self.quarantine(f, "not a chunk-*.npz file")
                continue
            try:
                done.update(self.read(f))
            except Exception as exc:                     # noqa: BLE001 - truncated, foreign, planted, ...
                self.quarantine(f, f"{type(exc).__name__}: {exc}")
        self.stored = len(done)
        return done

    def stop(self, why: str) -> None:
        if self.off is None:
            self.off = why
            warnings.warn(f"sweep store: {why}; {self.stored} points are stored in {self.dir}; the sweep goes on "
                          "without storing (a rerun recomputes the others)", CacheWarning, stacklevel=4)

    def save(self, results: dict) -> None:
        """Store one chunk's results atomically (temporary file, fsync, ``os.replace``)."""
        if not results or self.off is not None:
            return
        order = sorted(results)
        arrays = {}
        try:
            trees = [to_storable(results[i], arrays) for i in order]
        except TypeError as exc:
            self.stop(f"results not stored ({exc})")
            return
        meta = json.dumps({"format": self.FORMAT, "fingerprint": self.fingerprint, "indices": order,
                           "results": trees})
        try:
            write_atomic(self.dir / f"chunk-{order[0]:07d}-{order[-1]:07d}.npz",
                         lambda fh: np.savez(fh, __meta__=np.array(meta), **packed(arrays)),
                         kept="no partial chunk is left")
        except OSError as exc:
            self.stop(str(exc))
            return
        self.stored += len(order)
