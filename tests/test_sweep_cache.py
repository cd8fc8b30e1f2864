"""Sweep helper and disk cache (bvi_lib.infra.cache): reuse, invalidation by parameters and by
code, exact keys, atomic writes and healing from unreadable files; the sweep store's pickle-free
encoding, quarantine of planted files, full-disk and stale-temporary handling."""
import os
import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import cache


def test_sweep_is_the_cartesian_product_in_order():
    rows = bvi.sweep(lambda a, b: 10 * a + b, {"a": [1, 2], "b": [3, 4, 5]}, progress=False)
    assert [(r["a"], r["b"], r["result"]) for r in rows] == [(1, 3, 13), (1, 4, 14), (1, 5, 15),
                                                            (2, 3, 23), (2, 4, 24), (2, 5, 25)]


def test_sweep_result_lookup_values_and_frame():
    """Lookup by parameters, axis values in grid order, and a table with one row per combination."""
    rows = bvi.sweep(lambda a, b: {"sum": a + b, "prod": a * b}, {"a": [2, 1], "b": [3, 4, 5]}, progress=False)
    assert isinstance(rows, bvi.SweepResult) and len(rows) == 6
    assert rows.result(a=1, b=5) == {"sum": 6, "prod": 5}
    assert rows.values("a") == [2, 1] and rows.values("b") == [3, 4, 5]
    df = rows.frame(total="sum", half=lambda r: r["prod"] / 2)
    assert list(df.columns) == ["a", "b", "total", "half"]
    assert df["total"].tolist() == [5, 6, 7, 4, 5, 6] and df["half"].tolist() == [3.0, 4.0, 5.0, 1.5, 2.0, 2.5]
    pivot = df.pivot(index="a", columns="b", values="total")
    assert pivot.loc[2, 4] == 6
    with pytest.raises(KeyError, match="a in \\[2, 1\\]"):
        rows.result(a=3, b=3)
    with pytest.raises(TypeError, match="every parameter"):
        rows.result(a=1)
    with pytest.raises(KeyError, match="not a parameter"):
        rows.values("c")


def test_sweep_result_frame_reads_attributes():
    from types import SimpleNamespace
    rows = bvi.sweep(lambda v: SimpleNamespace(IF=10.0 * v), {"v": [1.0, 2.0]}, progress=False)
    assert rows.frame(IF="IF")["IF"].tolist() == [10.0, 20.0]


class Counter:
    def __init__(self):
        self.calls = 0

    def __call__(self):
        self.calls += 1
        return {"x": np.arange(3) * self.calls}


def test_cache_reuses_and_recomputes_on_other_parameters(tmp_path):
    compute, p = Counter(), tmp_path / "c.npz"
    a = bvi.cached(p, {"n": 3}, compute)
    b = bvi.cached(p, {"n": 3}, compute)
    assert compute.calls == 1 and np.array_equal(a["x"], b["x"])
    c = bvi.cached(p, {"n": 4}, compute)
    assert compute.calls == 2 and np.array_equal(c["x"], np.arange(3) * 2)


@pytest.mark.parametrize("content", [b"", b"not a zip", b"PK\x03\x04truncated"], ids=["zero-byte", "garbage", "truncated-header"])
def test_unreadable_file_is_discarded_with_a_warning(tmp_path, content):
    compute, p = Counter(), tmp_path / "c.npz"
    p.write_bytes(content)
    with pytest.warns(cache.CacheWarning, match="unreadable"):
        out = bvi.cached(p, {"n": 3}, compute)
    assert compute.calls == 1 and np.array_equal(out["x"], np.arange(3))
    with warnings.catch_warnings():
        warnings.simplefilter("error")                # healed: the next read is clean
        bvi.cached(p, {"n": 3}, compute)
    assert compute.calls == 1


def test_truncated_real_file_heals(tmp_path):
    compute, p = Counter(), tmp_path / "c.npz"
    bvi.cached(p, {"n": 3}, lambda: {"x": np.random.default_rng(0).normal(size=20000)})
    p.write_bytes(p.read_bytes()[: p.stat().st_size // 2])
    with pytest.warns(cache.CacheWarning):
        bvi.cached(p, {"n": 3}, compute)
    assert compute.calls == 1


@pytest.mark.slow
def test_killed_writer_leaves_no_partial_file(tmp_path):
    """A process killed while writing a large cache entry leaves the previous file intact."""
    p = tmp_path / "c.npz"
    bvi.cached(p, {"n": 1}, lambda: {"x": np.arange(5)})
    script = textwrap.dedent(f"""
        import os, signal, numpy as np
        from bvi_lib import cache
        real = np.savez
        def savez_then_die(fh, **arrays):
            real(fh, **arrays)          # bytes written to the temporary file ...
            fh.flush()
            os.kill(os.getpid(), signal.SIGKILL)   # ... and killed before the rename
        np.savez = savez_then_die
        cache.cached({str(p)!r}, {{"n": 2}}, lambda: {{"x": np.zeros(10**6)}})
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True)
    assert proc.returncode == -9, proc.stderr.decode()[-500:]          # killed, not an import error
    assert list(tmp_path.glob(".c.npz.*.tmp")), "the writer died before writing its temporary file"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        old = bvi.cached(p, {"n": 1}, lambda: pytest.fail("the old entry must still be readable"))
    assert np.array_equal(old["x"], np.arange(5))


def test_code_change_invalidates(tmp_path, monkeypatch):
    compute, p = Counter(), tmp_path / "c.npz"
    bvi.cached(p, {"n": 3}, compute)
    monkeypatch.setattr(cache, "code_fingerprint", lambda: "another version of the code")
    bvi.cached(p, {"n": 3}, compute)
    assert compute.calls == 2


def test_tree_fingerprint_follows_sources_and_data(tmp_path):
    pkg, data = tmp_path / "pkg", tmp_path / "data"
    pkg.mkdir(), data.mkdir()
    (pkg / "a.py").write_text("S1 = 3.2\n")
    (data / "t.csv").write_text("a\n1\n")
    f0 = cache.tree_fingerprint(pkg, data, "0.1")
    (pkg / "a.py").write_text("S1 = 3.3\n")            # the half-car geometry changed in code
    f1 = cache.tree_fingerprint(pkg, data, "0.1")
    (data / "t.csv").write_text("a\n2\n")
    f2 = cache.tree_fingerprint(pkg, data, "0.1")
    assert len({f0, f1, f2, cache.tree_fingerprint(pkg, data, "0.2")}) == 4
    fp = cache.code_fingerprint()                     # the installed package's own tree
    assert len(fp) == 64 and int(fp, 16) >= 0


def _fingerprint_of_copy(root):
    """``code_fingerprint()`` of the cache module in the copy `root` (its own bvi_lib/ and data/): the
    module is loaded from the copy's file, so it hashes the folders it finds next to itself."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("bvi_cache_copy", root / "bvi_lib" / "infra" / "cache.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.code_fingerprint()


def test_code_fingerprint_follows_the_real_data_and_sources(tmp_path):
    """Issue 21.6 (a planted bug escaped: a code fingerprint that ignores data/): on a copy of this
    tree's bvi_lib/ and data/, the fingerprint the cache actually keys on changes when a thesis
    table in data/ changes by one digit, when a bvi_lib source changes, and when a data file is
    added; restoring the files restores it (it is a function of the content, not of the time)."""
    import shutil
    from pathlib import Path

    src = Path(cache.__file__).resolve().parents[2]
    shutil.copytree(src / "bvi_lib", tmp_path / "bvi_lib", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(src / "data", tmp_path / "data")
    base = _fingerprint_of_copy(tmp_path)
    assert base == cache.code_fingerprint()            # the copy is the tree under test
    table = tmp_path / "data" / "table_2_2_frequencies.csv"
    text = table.read_text()
    digit = next(i for i, ch in enumerate(text) if ch.isdigit() and i > text.index("\n"))
    table.write_text(text[:digit] + str((int(text[digit]) + 1) % 10) + text[digit + 1:])
    data_changed = _fingerprint_of_copy(tmp_path)
    table.write_text(text)
    source = tmp_path / "bvi_lib" / "model" / "vehicles.py"
    code = source.read_text()
    source.write_text(code + "\n# a comment is a change too\n")
    source_changed = _fingerprint_of_copy(tmp_path)
    source.write_text(code)
    (tmp_path / "data" / "new_table.csv").write_text("a\n1\n")
    data_added = _fingerprint_of_copy(tmp_path)
    (tmp_path / "data" / "new_table.csv").unlink()
    assert len({base, data_changed, source_changed, data_added}) == 4
    assert _fingerprint_of_copy(tmp_path) == base


def test_path_without_suffix_hits(tmp_path):
    compute = Counter()
    bvi.cached(tmp_path / "sweep", {"n": 3}, compute)
    bvi.cached(tmp_path / "sweep", {"n": 3}, compute)
    assert compute.calls == 1 and (tmp_path / "sweep.npz").exists()


def test_keys_are_exact_for_arrays_and_refuse_inexact_objects(tmp_path):
    compute, p = Counter(), tmp_path / "c.npz"
    a = np.zeros(5000)
    b = a.copy()
    b[2500] = 1.0                                       # str(a) == str(b): both elide the middle
    assert str(a) == str(b)
    bvi.cached(p, {"w": a}, compute)
    bvi.cached(p, {"w": b}, compute)
    assert compute.calls == 2
    with pytest.raises(TypeError, match="no exact JSON form"):
        bvi.cached(p, {"g": np.random.default_rng(0)}, compute)
    with pytest.raises(TypeError, match="key must be a dict"):
        bvi.cached(p, ["n", 3], compute)
    with pytest.raises(TypeError, match="numeric or string"):
        bvi.cached(p, {"n": 9}, lambda: {"x": np.array([object()])})


# --- issue 21, item 2: a store that never executes what it loads --------------------------------------------

STORABLE = [None, True, 7, 2**80, -0.0, float("nan"), float("-inf"), 1 / 3, 1 + 2j, "Zhong", b"\x00\xff",
            np.float64(0.1), np.float32(1.5), np.int64(-4), np.bool_(True), np.arange(6.0).reshape(2, 3),
            np.array(["a", "bc"]), np.zeros(0), np.array([1 + 1j]),
            (1.5, np.arange(3)), [2.0, {"k": np.ones((2, 2))}], {(1, 2): "tuple key", 3: None}]


def same(a, b):
    """Exact equality with types (bitwise for floats and arrays, nan == nan)."""
    assert type(a) is type(b), (a, b)
    if isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            same(x, y)
    elif isinstance(a, dict):
        assert list(a) == list(b)
        for k in a:
            same(a[k], b[k])
    elif isinstance(a, (float, complex, np.generic)):
        assert np.asarray(a).tobytes() == np.asarray(b).tobytes()
    else:
        assert a == b


@pytest.mark.parametrize("value", STORABLE, ids=lambda v: type(v).__name__)
def test_storable_values_round_trip_exactly(tmp_path, value):
    """to_storable/from_storable through an npz written and read with allow_pickle=False: the value
    comes back with its type and every bit (independent check: the original object)."""
    import json
    arrays = {}
    tree = cache.to_storable(value, arrays)
    np.savez(tmp_path / "v.npz", __meta__=np.array(json.dumps(tree)), **cache.packed(arrays))
    with np.load(tmp_path / "v.npz", allow_pickle=False) as z:
        same(cache.from_storable(json.loads(str(z["__meta__"][()])), z), value)


def test_a_bvi_lib_dataclass_round_trips_and_foreign_classes_are_refused():
    from types import SimpleNamespace
    from bvi_lib.studies.thesis.studies import chapter3_crossing
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = chapter3_crossing("Left", 30.0, None, dt=1e-3, x_if=[9.0])
    arrays = {}
    back = cache.from_storable(cache.to_storable(res, arrays), cache.packed(arrays))
    assert type(back) is type(res)
    for name in ("IF_A", "IF_B", "IF_x", "x_if", "a_max"):
        same(getattr(back, name), getattr(res, name))
    with pytest.raises(TypeError, match="types.SimpleNamespace cannot be stored without pickle"):
        cache.to_storable({"x": SimpleNamespace(a=1)}, {})
    with pytest.raises(TypeError, match="dtype object"):
        cache.to_storable(np.array([None, 1]), {})
    with pytest.raises(ValueError, match="not a bvi_lib dataclass"):
        cache.from_storable({"t": "dataclass", "cls": ["os", "system"], "v": {}}, {})
    with pytest.raises(ValueError, match="not a bvi_lib dataclass"):
        cache.from_storable({"t": "dataclass", "cls": ["bvi_lib.infra.cache", "write_atomic"], "v": {}}, {})


def crafted_pickle(marker) -> bytes:
    """A pickle whose loading runs ``os.system('touch <marker>')`` (the attack of issue 21 item 2)."""
    import pickle

    class Boom:
        def __reduce__(self):
            return (os.system, (f"touch '{marker}'",))

    return pickle.dumps({"fingerprint": "x", "results": {0: Boom()}})


def test_planted_pickle_never_runs_and_is_kept(tmp_path):
    """Issue 21 item 2: a crafted pickle whose unpickling runs os.system('touch <marker>'), planted in
    a store folder as a chunk (both the old .pkl name and a .npz name), is never executed when the
    sweep resumes (the marker does not appear; independent check: unpickling the same bytes directly
    does create it), and it is moved to quarantine/ with a warning, not deleted."""
    import pickle
    store = tmp_path / "store"
    f = lambda i: float(i) ** 2                                          # noqa: E731
    first = bvi.sweep(f, {"i": range(4)}, store=store, chunk_size=2, serial=True, key={"t": 1})
    folder = next(store.iterdir())
    marker = tmp_path / "pwned"
    payload = crafted_pickle(marker)
    for name in ("chunk-0000000-0000001.pkl", "chunk-0000002-0000003.npz"):
        (folder / name).write_bytes(payload)
    with pytest.warns(cache.CacheWarning, match="nothing in it was executed") as rec:
        again = bvi.sweep(f, {"i": range(4)}, store=store, chunk_size=2, serial=True, key={"t": 1})
    assert not marker.exists()
    assert [r["result"] for r in again] == [r["result"] for r in first]
    assert len(rec) == 2
    kept = sorted(p.name for p in (folder / "quarantine").iterdir())
    assert kept == ["chunk-0000000-0000001.pkl", "chunk-0000002-0000003.npz"]
    assert all((folder / "quarantine" / k).read_bytes() == payload for k in kept)
    pickle.loads(payload)                                                # the independent check: it does run
    assert marker.exists()


def test_unstorable_results_warn_once_and_the_sweep_still_returns(tmp_path):
    from types import SimpleNamespace
    with pytest.warns(cache.CacheWarning, match="results not stored.*SimpleNamespace") as rec:
        rows = bvi.sweep(lambda i: SimpleNamespace(v=i), {"i": range(6)}, store=tmp_path / "s", chunk_size=2,
                         serial=True)
    assert len(rec) == 1 and [r["result"].v for r in rows] == list(range(6))
    assert not list((tmp_path / "s").rglob("chunk-*"))


def test_full_disk_names_the_path_warns_and_keeps_stored_chunks(tmp_path, monkeypatch):
    """A write that fails with ENOSPC after two chunks: one warning naming the chunk path and the points
    stored; the sweep returns every result; a rerun finds the two stored chunks."""
    import errno
    real, calls = np.savez, []

    def savez(fh, **kw):
        calls.append(1)
        if len(calls) > 2:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(fh, **kw)

    monkeypatch.setattr(np, "savez", savez)
    with pytest.warns(cache.CacheWarning, match=r"could not write .*chunk-0000004-0000005\.npz: No space left on "
                                                r"device.*4 points are stored in") as rec:
        rows = bvi.sweep(lambda i: i + 0.5, {"i": range(8)}, store=tmp_path / "s", chunk_size=2, serial=True)
    assert len(rec) == 1 and [r["result"] for r in rows] == [i + 0.5 for i in range(8)]
    monkeypatch.setattr(np, "savez", real)
    assert len(list((tmp_path / "s").rglob("chunk-*.npz"))) == 2
    assert not list((tmp_path / "s").rglob(".*.tmp"))


def test_cached_full_disk_warns_with_the_path_and_returns(tmp_path, monkeypatch):
    import errno

    def full(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savez", full)
    with pytest.warns(cache.CacheWarning, match=r"could not write .*c\.npz: No space left on device; the result is "
                                                r"returned but not stored"):
        out = bvi.cached(tmp_path / "c.npz", {"n": 1}, lambda: {"x": np.arange(3)})
    assert np.array_equal(out["x"], np.arange(3)) and not list(tmp_path.iterdir())


def test_stale_temporaries_are_cleaned_young_ones_kept(tmp_path):
    import os
    import time
    old, young = tmp_path / ".c.npz.abc.tmp", tmp_path / ".c.npz.def.tmp"
    old.write_bytes(b"x")
    young.write_bytes(b"y")
    t = time.time() - 2 * cache.STALE_SECONDS
    os.utime(old, (t, t))
    bvi.cached(tmp_path / "c.npz", {"n": 1}, lambda: {"x": np.arange(3)})
    assert not old.exists() and young.exists()


def test_a_closure_over_the_package_pickles_for_the_workers():
    """The package module (a ModuleType subclass since the lazy imports) pickles by name, so a sweep's
    lambda that uses ``bvi`` can be sent to Dask workers (cloudpickle) -- the README's sweep example."""
    import pickle

    import cloudpickle

    f = lambda: bvi.simulate  # noqa: E731
    assert pickle.loads(cloudpickle.dumps(f))() is bvi.simulate
    assert pickle.loads(pickle.dumps(bvi)) is bvi


def test_progress_goes_to_stdout_in_a_jupyter_kernel(monkeypatch):
    """Inside a Jupyter kernel (ipykernel imported) progress bars and cluster notes go to stdout, whose
    output is not drawn as a pink error box; elsewhere to stderr (a terminal, a log)."""
    import sys

    from bvi_lib import cluster
    monkeypatch.delitem(sys.modules, "ipykernel", raising=False)
    assert cluster.notice_stream() is sys.stderr
    monkeypatch.setitem(sys.modules, "ipykernel", object())
    assert cluster.notice_stream() is sys.stdout
