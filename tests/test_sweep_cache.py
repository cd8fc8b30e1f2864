"""Sweep helper and disk cache (bvi_lib.cache): reuse, invalidation by parameters and by
code, exact keys, atomic writes and healing from unreadable files."""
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

    spec = importlib.util.spec_from_file_location("bvi_cache_copy", root / "bvi_lib" / "cache.py")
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

    src = Path(cache.__file__).resolve().parent.parent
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
    source = tmp_path / "bvi_lib" / "vehicles.py"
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
