"""The sweep engine on a real Dask cluster (bvi_lib.sweep, bvi_lib.cluster): identical results serial,
parallel and with other chunkings; per-point SeedSequences; resume after a killed run with nothing
lost and no finished chunk recomputed; a failing point retried once and reported with its parameters;
the BVI_DASK_SCHEDULER path against a separately started scheduler on 127.0.0.1.

Independent check throughout: the serial path in this process (no Dask) on the same grid."""
import os
import signal
import subprocess
import sys
import textwrap
import time
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
import importlib

from bvi_lib import cache

sweep_module = importlib.import_module("bvi_lib.sweep")

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    """A 2-worker LocalCluster for this module only (closed by its own handles)."""
    cl = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None, silence_logs=40)
    c = distributed.Client(cl, timeout=60)
    yield c
    c.close()
    cl.close()


def noisy(a, b, seed_sequence):
    """A point whose value depends on its parameters and on its own random stream."""
    return a * 10 + b + np.random.default_rng(seed_sequence).normal()


def where(a):
    return os.getpid()


@pytest.mark.slow
def test_serial_parallel_and_chunkings_identical(client):
    grid = {"a": range(7), "b": [0.5, 1.5, 2.5]}
    serial = bvi.sweep(noisy, grid, seed=2026, serial=True)
    for chunk in (None, 1, 4, 21):
        par = bvi.sweep(noisy, grid, seed=2026, client=client, chunk_size=chunk)
        assert [r["result"] for r in par] == [r["result"] for r in serial]          # bitwise
        assert [(r["a"], r["b"]) for r in par] == [(r["a"], r["b"]) for r in serial]
    # the tasks really ran on the workers, not here
    pids = {r["result"] for r in bvi.sweep(where, {"a": range(8)}, client=client, chunk_size=1)}
    assert os.getpid() not in pids and len(pids) >= 1


def test_point_seeds_are_the_spawned_children_and_recorded():
    rows = bvi.sweep(noisy, {"a": [1, 2], "b": [0]}, seed=7, serial=True)
    children = np.random.SeedSequence(7).spawn(2)
    for row, child in zip(rows, children):
        assert row["seed_sequence"].spawn_key == child.spawn_key
        assert row["result"] == row["a"] * 10 + np.random.default_rng(child).normal()
    other = bvi.sweep(noisy, {"a": [1, 2], "b": [0]}, seed=8, serial=True)
    assert other[0]["result"] != rows[0]["result"]


@pytest.mark.slow
def test_real_study_serial_equals_parallel(client):
    """A chapter-3 roughness Monte Carlo (closures over bridges and tables go to the workers)."""
    from bvi_lib import thesis
    grid = dict(seeds=[0, 1], classes=("A",), settlement_cases=("No", "Left"), speeds=(30.0,), dt=5e-4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        s = thesis.roughness_monte_carlo(**grid)
        rows = bvi.sweep(lambda seed: thesis.chapter3_crossing("Left", 30.0, bvi.RoadProfile("A", 36.0, seed=seed),
                                                               dt=5e-4, x_if=[]).IF_A, {"seed": [0, 1]}, client=client)
    assert np.array_equal(s.IF_A[0, 1, 0], [r["result"] for r in rows])


FAIL_SCRIPT = textwrap.dedent("""
    import os, sys, time
    import bvi_lib as bvi
    log, store, kill_at = sys.argv[1], sys.argv[2], int(sys.argv[3])
    def f(i):
        with open(log, "a") as fh:
            fh.write(f"{i}\\n")
        if i == kill_at:
            os.kill(os.getpid(), 9)
        return i * i
    if __name__ == "__main__":
        rows = bvi.sweep(f, {"i": range(12)}, store=store, key={"test": 1}, chunk_size=2, serial=True)
        print(sum(r["result"] for r in rows))
""")


@pytest.mark.slow
def test_resume_after_a_killed_run(tmp_path):
    """The process is killed (SIGKILL) while computing point 6: chunks [0,1] [2,3] [4,5] are stored;
    the rerun computes 6..11 only and returns every result."""
    script, log, store = tmp_path / "run.py", tmp_path / "calls.log", tmp_path / "store"
    script.write_text(FAIL_SCRIPT)
    env = dict(os.environ, BVI_QUIET="1")
    first = subprocess.run([sys.executable, str(script), str(log), str(store), "6"], env=env,
                           capture_output=True, text=True, timeout=300)
    assert first.returncode == -signal.SIGKILL
    assert log.read_text().split() == [str(i) for i in range(7)]
    log.write_text("")
    second = subprocess.run([sys.executable, str(script), str(log), str(store), "-1"], env=env,
                            capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr
    assert second.stdout.split() == [str(sum(i * i for i in range(12)))]
    assert log.read_text().split() == [str(i) for i in range(6, 12)]


@pytest.mark.slow
def test_resume_in_parallel_recomputes_nothing(tmp_path, client):
    calls = tmp_path / "calls.log"

    def f(i):
        with open(calls, "a") as fh:
            fh.write(f"{i}\n")
        return i + 0.5

    store = tmp_path / "store"
    bvi.sweep(f, {"i": range(10)}, store=store, client=client, chunk_size=3)
    assert sorted(map(int, calls.read_text().split())) == list(range(10))
    rows = bvi.sweep(f, {"i": range(10)}, store=store, client=client, chunk_size=4)
    assert sorted(map(int, calls.read_text().split())) == list(range(10))            # nothing recomputed
    assert [r["result"] for r in rows] == [i + 0.5 for i in range(10)]
    # a changed key (what the function closes over) is another sweep
    bvi.sweep(f, {"i": range(10)}, store=store, key={"x": 1}, client=client)
    assert len(calls.read_text().split()) == 20


def test_corrupt_chunk_is_discarded_and_recomputed(tmp_path):
    store = tmp_path / "s"
    rows = bvi.sweep(lambda i: i * 2, {"i": range(4)}, store=store, chunk_size=2, serial=True)
    files = sorted(store.rglob("chunk-*.pkl"))
    assert len(files) == 2
    files[0].write_bytes(b"not a pickle")
    with pytest.warns(cache.CacheWarning, match="unreadable"):
        again = bvi.sweep(lambda i: i * 2, {"i": range(4)}, store=store, chunk_size=2, serial=True)
    assert [r["result"] for r in again] == [r["result"] for r in rows]


def flaky_log(path):
    def f(a, b):
        with open(path, "a") as fh:
            fh.write(f"{a},{b}\n")
        if (a, b) == (1, "y"):
            raise ValueError("bad point")
        return f"{a}{b}"
    return f


@pytest.mark.parametrize("parallel", [False, True])
@pytest.mark.slow
def test_failing_point_retried_once_and_reported(tmp_path, client, parallel):
    log, store = tmp_path / "calls.log", tmp_path / "store"
    f = flaky_log(log)
    with pytest.raises(bvi.SweepError, match=r"(?s)1 of 6 sweep points failed.*\{'a': 1, 'b': 'y'\}: ValueError: bad point") as err:
        bvi.sweep(f, {"a": [0, 1, 2], "b": ["x", "y"]}, store=store, chunk_size=2,
                  client=client if parallel else None)
    assert err.value.failures[0][0] == {"a": 1, "b": "y"}
    assert log.read_text().split().count("1,y") == 2                                   # retried once
    # the others were stored: a rerun computes only the failed point (and reports it again)
    log.write_text("")
    with pytest.raises(bvi.SweepError):
        bvi.sweep(f, {"a": [0, 1, 2], "b": ["x", "y"]}, store=store, chunk_size=2, serial=True)
    assert log.read_text().split() == ["1,y", "1,y"]


@pytest.mark.slow
def test_timeout_says_what_is_left(client):
    with pytest.raises(TimeoutError, match=r"no chunk finished within 0.5 s \(2 points left\)"):
        bvi.sweep(lambda i: time.sleep(30), {"i": [0, 1]}, client=client, chunk_size=1, timeout=0.5)


def test_chunk_size_rule():
    assert sweep_module.chunk_size(400, 2) == 25
    assert sweep_module.chunk_size(3, 2) == 1
    assert sweep_module.chunk_size(1000, 1) == 125


def test_bad_arguments():
    with pytest.raises(ValueError, match="retries"):
        bvi.sweep(lambda a: a, {"a": [1]}, retries=-1)
    with pytest.raises(ValueError, match="chunk_size"):
        bvi.sweep(lambda a: a, {"a": [1]}, chunk_size=0)
    with pytest.raises(ValueError, match="timeout"):
        bvi.sweep(lambda a: a, {"a": [1]}, timeout=-2)
    with pytest.raises(ValueError, match="seed_sequence"):
        bvi.sweep(lambda seed_sequence: 1, {"seed_sequence": [1]})
    with pytest.raises(TypeError, match="client"):
        bvi.sweep(lambda a: a, {"a": [1]}, client="tcp://nowhere")


ENV_SCRIPT = textwrap.dedent("""
    import os
    import bvi_lib as bvi
    def f(i):
        from distributed import get_worker
        return get_worker().address
    if __name__ == "__main__":
        rows = bvi.sweep(f, {"i": range(4)})
        print(sorted({r["result"] for r in rows}))
""")


@pytest.mark.slow
def test_env_variable_points_sweeps_at_a_separate_scheduler(tmp_path):
    """dask scheduler + dask worker started here on 127.0.0.1; BVI_DASK_SCHEDULER=tcp://... makes an
    unchanged sweep call run there."""
    sched_file = tmp_path / "scheduler.json"
    dask_cli = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    procs = []
    try:
        procs.append(subprocess.Popen(dask_cli + ["--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                                  "--scheduler-file", str(sched_file)],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        t0 = time.time()
        while not sched_file.exists() and time.time() - t0 < 60:
            time.sleep(0.2)
        assert sched_file.exists(), "the scheduler did not start within 60 s"
        import json
        address = json.loads(sched_file.read_text())["address"]
        procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address,
                                       "--nthreads", "1", "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        script = tmp_path / "run.py"
        script.write_text(ENV_SCRIPT)
        out = subprocess.run([sys.executable, str(script)], env=dict(os.environ, BVI_DASK_SCHEDULER=address,
                                                                     BVI_QUIET="1", BVI_DASK_TIMEOUT="60"),
                             capture_output=True, text=True, timeout=240)
        assert out.returncode == 0, out.stderr[-2000:]
        workers = eval(out.stdout.strip().splitlines()[-1])
        assert len(workers) == 1 and workers[0].startswith("tcp://127.0.0.1:")
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()


@pytest.mark.slow
def test_unreachable_scheduler_is_a_clear_error(tmp_path):
    script = tmp_path / "run.py"
    script.write_text(ENV_SCRIPT)
    out = subprocess.run([sys.executable, str(script)], env=dict(os.environ, BVI_DASK_SCHEDULER="tcp://127.0.0.1:9",
                                                                 BVI_QUIET="1", BVI_DASK_TIMEOUT="3"),
                         capture_output=True, text=True, timeout=120)
    assert out.returncode != 0
    assert "could not connect to the Dask scheduler 'tcp://127.0.0.1:9'" in out.stderr


@pytest.mark.slow
def test_killed_worker_is_replaced_and_its_chunk_rerun(tmp_path, client):
    """A worker process dies in the middle of a task (os._exit): Dask's nanny restarts it, the chunk
    runs again, and the sweep returns every result once."""
    marker = tmp_path / "killed"

    def f(i):
        if i == 3 and not marker.exists():
            marker.write_text("x")
            os._exit(1)
        return i * 10

    rows = bvi.sweep(f, {"i": range(6)}, client=client, chunk_size=2, store=tmp_path / "store")
    assert marker.exists()
    assert [r["result"] for r in rows] == [0, 10, 20, 30, 40, 50]


def test_fingerprint_sees_bound_and_default_arguments():
    from functools import partial

    def g(i, k=1):
        return i * k

    fp = sweep_module.function_fingerprint
    assert fp(partial(g, k=1)) != fp(partial(g, k=2))
    assert fp(g) != fp(partial(g, k=1))

    def h(i, k=2):
        return i * k
    h.__qualname__ = g.__qualname__
    h.__code__ = g.__code__
    assert fp(h) != fp(g)                                            # same code, other default
    with pytest.raises(TypeError, match="exact"):
        fp(partial(g, k=object()))
