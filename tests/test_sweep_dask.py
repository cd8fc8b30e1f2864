"""The sweep engine on a real Dask cluster (bvi_lib.sweep, bvi_lib.infra.cluster): identical results serial,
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

sweep_module = importlib.import_module("bvi_lib.infra.sweep")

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


def test_corrupt_chunk_is_quarantined_and_recomputed(tmp_path):
    store = tmp_path / "s"
    rows = bvi.sweep(lambda i: i * 2, {"i": range(4)}, store=store, chunk_size=2, serial=True)
    files = sorted(store.rglob("chunk-*.npz"))
    assert len(files) == 2
    files[0].write_bytes(b"not a zip")
    with pytest.warns(cache.CacheWarning, match="not a readable chunk.*moved to .*quarantine"):
        again = bvi.sweep(lambda i: i * 2, {"i": range(4)}, store=store, chunk_size=2, serial=True)
    assert [r["result"] for r in again] == [r["result"] for r in rows]
    assert (files[0].parent / "quarantine" / files[0].name).read_bytes() == b"not a zip"     # kept as evidence
    assert files[0].exists()                                                                 # recomputed, stored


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
    with pytest.raises(TimeoutError, match=r"no chunk finished within 0.5 s \(2 points left; 0 of 2 points were done"):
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


def start_scheduler_and_worker(tmp_path, procs):
    """`dask scheduler` and one `dask worker` on 127.0.0.1 (appended to `procs`); returns the address."""
    import json
    sched_file = tmp_path / "scheduler.json"
    dask_cli = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    procs.append(subprocess.Popen(dask_cli + ["--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                              "--scheduler-file", str(sched_file)],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    t0 = time.time()
    while not sched_file.exists() and time.time() - t0 < 120:
        time.sleep(0.2)
    assert sched_file.exists(), "the scheduler did not start within 120 s"
    time.sleep(0.5)
    address = json.loads(sched_file.read_text())["address"]
    procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address,
                                   "--nthreads", "1", "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    return address


def stop(procs):
    for p in procs:
        if p.poll() is None:
            p.terminate()
    for p in procs:
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=30)


@pytest.mark.slow
def test_env_variable_points_sweeps_at_a_separate_scheduler(tmp_path):
    """dask scheduler + dask worker started here on 127.0.0.1; BVI_DASK_SCHEDULER=tcp://... makes an
    unchanged sweep call run there."""
    procs = []
    try:
        address = start_scheduler_and_worker(tmp_path, procs)
        script = tmp_path / "run.py"
        script.write_text(ENV_SCRIPT)
        out = subprocess.run([sys.executable, str(script)], env=dict(os.environ, BVI_DASK_SCHEDULER=address,
                                                                     BVI_QUIET="1", BVI_DASK_TIMEOUT="60"),
                             capture_output=True, text=True, timeout=240)
        assert out.returncode == 0, out.stderr[-2000:]
        workers = eval(out.stdout.strip().splitlines()[-1])
        assert len(workers) == 1 and workers[0].startswith("tcp://127.0.0.1:")
    finally:
        stop(procs)


LOSE_SCRIPT = textwrap.dedent("""
    import sys, time
    import bvi_lib as bvi
    def f(i):
        time.sleep(0.3)
        return float(i)
    bvi.sweep(f, {"i": range(40)}, store=sys.argv[1], chunk_size=2)
""")


@pytest.mark.slow
def test_scheduler_killed_mid_sweep_says_what_was_kept(tmp_path):
    """Issue 21 item 4: the scheduler is killed (SIGKILL) once some chunks are stored; the sweep ends
    with one ConnectionError line naming BVI_DASK_TIMEOUT, BVI_SWEEP_TIMEOUT, the points done and the
    store folder (independent check: the chunk files on disk), not a raw 'OSError: Timed out'."""
    procs = []
    try:
        address = start_scheduler_and_worker(tmp_path, procs)
        script, store = tmp_path / "run.py", tmp_path / "store"
        script.write_text(LOSE_SCRIPT)
        run = subprocess.Popen([sys.executable, str(script), str(store)], stderr=subprocess.PIPE, text=True,
                               env=dict(os.environ, BVI_DASK_SCHEDULER=address, BVI_QUIET="1",
                                        BVI_DASK_TIMEOUT="90"))
        t0 = time.time()
        while len(list(store.rglob("chunk-*.npz"))) < 2 and time.time() - t0 < 240 and run.poll() is None:
            time.sleep(0.1)
        procs[0].kill()
        _, err = run.communicate(timeout=240)
        assert run.returncode != 0
        lines = [ln for ln in err.splitlines() if ln.startswith("ConnectionError: ")]
        assert len(lines) == 1, err[-3000:]
        last = lines[0]
        assert last.startswith("ConnectionError: sweep : lost the Dask scheduler tcp://127.0.0.1:")
        assert len(last) < 700
        for text in ("BVI_DASK_TIMEOUT=90 s", "BVI_SWEEP_TIMEOUT=1800 s", "points were done, stored in", str(store)):
            assert text in last
        n_done = int(last.split(" of 40 points were done")[0].rsplit(";", 1)[1].split()[-1])
        assert n_done == 2 * len(list(store.rglob("chunk-*.npz"))) and 4 <= n_done < 40
    finally:
        stop(procs)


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


# --- issue 25: a plain script needs no main guard ------------------------------------------------------------

#: A user's script: a sweep long enough (16 points of 0.5 s: 7.5 s serially, estimated from its first
#: point) for "auto" to start the local cluster, then the README's posterior example with a small
#: likelihood table (5 levels x 16 passes; the README uses the default 15 x 100).
PLAIN_SCRIPT = '''
import json, os, sys, time
import numpy as np
import bvi_lib as bvi
from bvi_lib import identify, drive_by

def slow(i, seed_sequence):
    time.sleep(0.5)
    return os.getpid(), float(np.random.default_rng(seed_sequence).normal())

rows = bvi.sweep(slow, {"i": range(16)}, seed=25)
model = drive_by.base_model()
passes = model.passes(70.0, 2, seed=1)
post = identify.prestress_posterior(passes, vehicle=bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0),
                                    speed=10.0, dt=1e-3, bridge_of=drive_by.bridge_map("effective"),
                                    road_of=drive_by.road_map("A"), levels=np.arange(0.0, 141.0, 2.0),
                                    noise_std=0.0, cache_dir=sys.argv[1], n_sims=16,
                                    table_levels=[0.0, 35.0, 70.0, 105.0, 140.0])
print(json.dumps({"sweep": [r["result"][1] for r in rows],
                  "elsewhere": sorted({r["result"][0] for r in rows} - {os.getpid()}) != [],
                  "posterior": [post.mean, post.map, *post.interval(0.95)],
                  "density": post.density.tolist()}))
'''


def run_script(tmp_path, name, guarded, scheduler):
    """Run PLAIN_SCRIPT (as written, or under a main guard) in a fresh folder with a fresh cache;
    `scheduler` None = BVI_DASK_SCHEDULER unset ("auto", as for a user)."""
    folder = tmp_path / name
    folder.mkdir()
    text = PLAIN_SCRIPT
    if guarded:
        head, body = text.split("def slow", 1)
        text = head + 'if __name__ == "__main__":\n' + textwrap.indent("def slow" + body, "    ")
    (folder / "check.py").write_text(text)
    env = {k: v for k, v in os.environ.items() if k != "BVI_DASK_SCHEDULER"}
    env.update(BVI_QUIET="1", BVI_DASK_TIMEOUT="300")          # a loaded 2-core machine starts workers slowly
    if scheduler:
        env["BVI_DASK_SCHEDULER"] = scheduler
    out = subprocess.run([sys.executable, "check.py", str(folder / "cache")], cwd=folder, env=env,
                         capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    import json
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def guarded_result(tmp_path_factory):
    return run_script(tmp_path_factory.mktemp("guarded"), "guarded", True, None)


@pytest.mark.slow
@pytest.mark.parametrize("scheduler", [None, "local"])
def test_plain_script_without_main_guard(tmp_path, guarded_result, scheduler):
    """Issue 25: an unguarded script whose sweep takes over 5 s, and the README's posterior example,
    exit 0 with the results of the guarded script (independent check: the guarded run, which also
    worked before the local workers became separate programs), under "auto" and under
    BVI_DASK_SCHEDULER=local; and the sweep really ran on other processes (the local cluster)."""
    got = run_script(tmp_path, "plain", False, scheduler)
    assert got["elsewhere"] and guarded_result["elsewhere"]
    assert got["sweep"] == guarded_result["sweep"]                                   # bitwise
    np.testing.assert_allclose(got["posterior"], guarded_result["posterior"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(got["density"], guarded_result["density"], rtol=1e-12, atol=1e-300)
    assert 0.0 < got["posterior"][0] < 140.0


def test_slow_workers_give_the_warm_up_message(client, monkeypatch):
    """Issue 21 item 4: distributed.wait(timeout=) raises TimeoutError; the message that names the
    workers left and BVI_DASK_TIMEOUT is the one raised (it used to be an empty 'TimeoutError: ')."""
    from bvi_lib import cluster
    monkeypatch.setenv("BVI_DASK_TIMEOUT", "1")
    monkeypatch.setattr(cluster, "warm_worker", lambda: time.sleep(4) or True)
    with pytest.raises(TimeoutError, match=r"^(\d) of \1 Dask workers did not load bvi_lib within 1 s \(BVI_DASK_TIMEOUT\)"):
        cluster.warm_all(client)


@pytest.mark.parametrize("value", ["garbage", "tcp://", "8786", "local host:1"])
def test_bad_scheduler_setting_names_the_variable(monkeypatch, value):
    monkeypatch.setenv("BVI_DASK_SCHEDULER", value)
    with pytest.raises(ValueError, match=f"BVI_DASK_SCHEDULER must be .*got {value!r}"):
        bvi.sweep(lambda x: x, {"x": [1, 2]})


@pytest.mark.parametrize("value, quiet", [("", False), ("0", False), ("false", False), ("No", False),
                                          ("off", False), ("1", True), ("true", True), ("YES", True)])
def test_quiet_setting(monkeypatch, value, quiet):
    from bvi_lib import cluster
    monkeypatch.setenv("BVI_QUIET", value)
    assert cluster.quiet() is quiet


def test_bad_quiet_setting_names_the_variable(monkeypatch):
    from bvi_lib import cluster
    monkeypatch.setenv("BVI_QUIET", "maybe")
    with pytest.raises(ValueError, match="BVI_QUIET must be .*got 'maybe'"):
        cluster.quiet()


def test_chunk_plan_is_guided_and_covers_every_point_once():
    """sweep.chunk_plan: equal chunks of an explicit size; otherwise chunk_size() while plenty are
    left, then smaller chunks (never below a quarter of the first) so the workers finish together --
    hand-computed for 400 points on 2 workers (chunk_size 25; the tail 19, 14, 11, 8, 7, 7 and the
    last 9 = 7 + the remainder 2, which alone would be a chunk below a quarter of the first)."""
    from bvi_lib.infra.sweep import chunk_plan, chunk_size
    assert chunk_plan(10, 2, 4) == [4, 4, 2]
    assert chunk_plan(400, 2) == [25] * 13 + [19, 14, 11, 8, 7, 7, 9]
    for n, w in ((1, 1), (7, 3), (1500, 2), (401, 4)):
        plan = chunk_plan(n, w)
        first = min(chunk_size(n, w), n)
        assert sum(plan) == n and plan[0] == first and min(plan) >= -(-first // 4)
        assert all(a >= b for a, b in zip(plan[:-2], plan[1:-1]))
