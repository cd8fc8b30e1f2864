"""``python3 -m bvi_lib reproduce`` on small throw-away notebooks: items are
collected, a failing notebook gives a non-zero exit naming notebook and cell."""
import json

import nbformat
import pytest

from bvi_lib.app.reproduce import reproduce


def _write(path, sources):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(s) for s in sources]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, str(path))


@pytest.mark.slow
def test_reproduce_collects_items_and_reports_failure(tmp_path, capsys):
    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    _write(nb_dir / "01-ok.ipynb", ["import bvi_lib as bvi", "bvi.compare('Table 2.2', 'mode 1 [Hz]', 6.10, 6.0965, 0.001)"])
    _write(nb_dir / "02-bad.ipynb", ["x = 1", "raise RuntimeError('boom')"])
    code = reproduce(notebook_dir=nb_dir, out_dir=out)
    assert code == 1
    err = capsys.readouterr().err
    assert "02-bad.ipynb" in err and "cell [2]" in err and "boom" in err
    items = json.loads((out / "report.json").read_text())["items"]
    assert len(items) == 1 and items[0]["within"]
    assert (out / "notebooks" / "01-ok.ipynb").exists()
    assert "Table 2.2" in (out / "report.md").read_text()


@pytest.mark.slow
def test_stalled_cell_fails_with_the_cell_named(tmp_path, capsys):
    """A cell that runs past the per-cell timeout fails the run (never a hang) and is named."""
    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    _write(nb_dir / "01-stall.ipynb", ["x = 1", "import time; time.sleep(60)", "y = 2"])
    code = reproduce(notebook_dir=nb_dir, out_dir=out, timeout=3)
    assert code == 1
    err = capsys.readouterr().err
    assert "01-stall.ipynb" in err and "cell 2" in err and "time.sleep(60)" in err and "timeout of 3 s" in err


@pytest.mark.slow
def test_dead_kernel_is_reported_as_such(tmp_path, capsys):
    """A kernel that dies is reported as a dead kernel, with the cell it was executing."""
    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    _write(nb_dir / "01-die.ipynb", ["x = 1", "import os; os._exit(3)"])
    code = reproduce(notebook_dir=nb_dir, out_dir=out, timeout=60)
    assert code == 1
    err = capsys.readouterr().err
    assert "kernel died" in err and "cell 2" in err and "os._exit" in err


@pytest.mark.slow
def test_panel_error_fails_the_run_and_no_widget_state_is_stored(tmp_path, capsys):
    """A panel whose computation raises fails the notebook (it is drawn at top level, never
    only inside a widget callback); a working panel leaves no widget state in the stored copy."""
    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    view = ("from bvi_lib.infra.panels import Control, Panel, View\n"
            "class V(View):\n    def setup(self, fig):\n        self.ln = fig.subplots().plot([], [])[0]\n"
            "    def update(self, data, values, previous):\n        self.ln.set_data([0, 1], [0, data])\n")
    ok_panel = view + "Panel(lambda a: a, V(), [Control.slider('a', 'a', 1.0, 0.0, 2.0, 0.5)]).show()"
    bad_panel = (view + "def compute(a):\n    raise ZeroDivisionError('inside the panel')\n"
                 "Panel(compute, V(), [Control.slider('a', 'a', 1.0, 0.0, 2.0, 0.5)]).show()")
    _write(nb_dir / "01-ok.ipynb", [ok_panel])
    _write(nb_dir / "02-bad.ipynb", ["x = 1", bad_panel])
    code = reproduce(notebook_dir=nb_dir, out_dir=out, timeout=120)
    assert code == 1
    err = capsys.readouterr().err
    assert "02-bad.ipynb" in err and "ZeroDivisionError" in err and "inside the panel" in err
    assert "01-ok.ipynb" not in err
    stored = (out / "notebooks" / "01-ok.ipynb").read_text()
    assert "application/vnd.jupyter.widget" not in stored and "image/png" in stored


@pytest.mark.slow
def test_output_folder_governs_figures_and_cache(tmp_path):
    """--output points the notebooks' figure_dir and cache_dir parameters inside it."""
    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell("figure_dir = '../output/figures'\ncache_dir = '../output/cache'")
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(
        "from pathlib import Path\nfor d in (figure_dir, cache_dir):\n"
        "    Path(d).mkdir(parents=True, exist_ok=True); (Path(d) / 'x.txt').write_text('1')")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, str(nb_dir / "01-dirs.ipynb"))
    assert reproduce(notebook_dir=nb_dir, out_dir=out, timeout=120) == 0
    assert (out / "figures" / "x.txt").exists() and (out / "cache" / "x.txt").exists()
    assert not (tmp_path / "output").exists()


def test_cell_timeout_is_validated(monkeypatch):
    from bvi_lib.app.reproduce import cell_timeout, start_timeout

    assert cell_timeout(0) is None and cell_timeout("12") == 12.0
    monkeypatch.setenv("BVI_CELL_TIMEOUT", "5")
    assert cell_timeout() == 5.0
    for bad in (-1, "soon", float("nan"), float("inf")):
        with pytest.raises(ValueError, match="timeout"):
            cell_timeout(bad)
    for bad in ("-1", "inf", "0", "soon"):
        monkeypatch.setenv("BVI_KERNEL_START_TIMEOUT", bad)
        with pytest.raises(ValueError, match="BVI_KERNEL_START_TIMEOUT"):
            start_timeout()
    monkeypatch.setenv("BVI_KERNEL_START_TIMEOUT", "30")
    assert start_timeout() == 30.0


@pytest.mark.slow
def test_reproduce_writes_web_pages_with_an_index(tmp_path, monkeypatch):
    """Each executed notebook becomes output/html/<stem>.html; the index links them, the report (report.html) and
    the API reference, which the first run writes (BVI_API=1)."""
    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell("# A chapter $E = m c^2$"),
                nbformat.v4.new_code_cell("import bvi_lib as bvi\nbvi.compare('Table 2.2', 'mode 1 [Hz]', 6.10, 6.0965, 0.001)")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, str(nb_dir / "01-ch.ipynb"))
    monkeypatch.setenv("BVI_API", "1")                                                # the API reference too
    assert reproduce(notebook_dir=nb_dir, out_dir=out) == 0
    assert "href='api/index.html'" in (out / "html" / "index.html").read_text()
    assert (out / "html" / "api" / "bvi_lib" / "solve" / "simulate.html").is_file()
    assert "href='report.html'" in (out / "html" / "index.html").read_text() and (out / "html" / "report.html").is_file()
    monkeypatch.setenv("BVI_API", "0")
    page = (out / "html" / "01-ch.html").read_text()
    assert "E = m c^2" in page and "6.0965" in page
    index = (out / "html" / "index.html").read_text()
    assert "href='01-ch.html'" in index and "A chapter" in index and "../report.md" in index
    assert "<td>Table 2.2</td><td>1</td><td>1</td>" in index
    assert not [p for p in (out / "html").iterdir() if p.name.startswith(".")]      # no temporary files left
    nbformat.write(nb, str(nb_dir / "02-other.ipynb"))
    assert reproduce(notebook_dir=nb_dir, out_dir=out, only=["02-"]) == 0             # 01 not run this time
    index = (out / "html" / "index.html").read_text()
    assert "href='02-other.html'" in index and "page from an earlier run" in index


@pytest.mark.slow
def test_concurrent_notebooks_give_the_serial_report(tmp_path, capsys, monkeypatch):
    """-j 2: notebooks at once, each in its own process with its own environment (its report file;
    sweeps serial, so that two notebooks do not each start a cluster); the report equals the one of
    a -j 1 run, and a failure is still named."""
    monkeypatch.delenv("BVI_DASK_SCHEDULER", raising=False)          # "auto", as for a user
    nb_dir = tmp_path / "nb"
    nb_dir.mkdir()
    probe = "import os, time; time.sleep(1.0); sched = os.environ.get('BVI_DASK_SCHEDULER')"
    _write(nb_dir / "01-a.ipynb", ["import bvi_lib as bvi", probe,
                                   "bvi.compare('Table 2.2', 'mode 1 [Hz]', 6.10, 6.0965, 0.001)",
                                   "assert sched == ('serial' if os.environ['JOBS'] == '2' else None), sched"])
    _write(nb_dir / "02-b.ipynb", ["import bvi_lib as bvi", probe,
                                   "bvi.compare('Table 3.1', 'mode 2 [Hz]', 9.0, 9.5, 0.01)"])
    _write(nb_dir / "03-bad.ipynb", ["raise RuntimeError('boom')"])
    monkeypatch.setenv("JOBS", "2")
    assert reproduce(notebook_dir=nb_dir, out_dir=tmp_path / "j2", n_jobs=2) == 1
    err = capsys.readouterr().err
    assert "03-bad.ipynb, cell [1]" in err and "boom" in err and "01-a" not in err
    monkeypatch.setenv("JOBS", "1")
    assert reproduce(notebook_dir=nb_dir, out_dir=tmp_path / "j1", n_jobs=1) == 1
    reports = [json.loads((tmp_path / d / "report.json").read_text())["items"] for d in ("j1", "j2")]
    assert reports[0] == reports[1]
    assert [(i["source"], i["within"]) for i in reports[0]] == [("Table 2.2", True), ("Table 3.1", False)]
    with pytest.raises(ValueError, match="n_jobs"):
        reproduce(notebook_dir=nb_dir, n_jobs=0)


def _reproduce_process(nb_dir, out, stderr_path, *args):
    """``reproduce(nb_dir, out)`` in a process of its own (the tree under test on its PYTHONPATH)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = str(Path(__file__).resolve().parent.parent)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([root] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
    code = ("import sys; from bvi_lib.app.reproduce import reproduce; "
            f"sys.exit(reproduce(notebook_dir={str(nb_dir)!r}, out_dir={str(out)!r}, timeout=300{''.join(args)}))")
    return subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.DEVNULL,
                            stderr=open(stderr_path, "w"))


def _wait_for(predicate, what, timeout=120.0):
    import time

    t0 = time.monotonic()
    while not predicate():
        assert time.monotonic() - t0 < timeout, f"timed out after {timeout:g} s waiting for {what}"
        time.sleep(0.1)


@pytest.mark.slow
def test_two_runs_on_one_output_serialise_and_report_each_item_once(tmp_path):
    """Issue 21.1: two ``reproduce`` processes on one --output.  Before the lock both exited 0 and
    report.json held every item twice.  Now the second waits for the first (it says who holds the
    folder), the notebooks' executions do not overlap, and the report holds the item once.
    Deterministic: the first run's notebook blocks until the test has seen the second one waiting."""
    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    release, spans = tmp_path / "release", tmp_path / "spans.txt"
    _write(nb_dir / "01-ok.ipynb", [
        "import time, pathlib\nt0 = time.time()\n"
        f"while not pathlib.Path({str(release)!r}).exists():\n"
        "    assert time.time() - t0 < 120, 'never released'\n    time.sleep(0.05)",
        "import bvi_lib as bvi\nbvi.compare('Table 2.2', 'mode 1 [Hz]', 6.10, 6.0965, 0.001)",
        f"with open({str(spans)!r}, 'a') as f:\n    f.write(f'{{t0}} {{time.time()}}\\n')"])
    first = _reproduce_process(nb_dir, out, tmp_path / "first.err")
    try:
        _wait_for(lambda: f'"pid": {first.pid}' in ((out / ".lock").read_text() if (out / ".lock").exists() else ""),
                  "the first run to take the lock")
        second = _reproduce_process(nb_dir, out, tmp_path / "second.err")
        try:
            _wait_for(lambda: "in use by" in (tmp_path / "second.err").read_text(), "the second run to wait")
            release.write_text("go")
            assert first.wait(timeout=300) == 0, (tmp_path / "first.err").read_text()
            assert second.wait(timeout=300) == 0, (tmp_path / "second.err").read_text()
        finally:
            second.kill()
            second.wait(timeout=30)
    finally:
        first.kill()
        first.wait(timeout=30)
    err = (tmp_path / "second.err").read_text()
    assert f"pid {first.pid} on host" in err and "started 20" in err and "is free: running" in err
    (a0, a1), (b0, b1) = sorted(tuple(map(float, ln.split())) for ln in spans.read_text().splitlines())
    assert a1 <= b0, "the two runs executed their notebooks at the same time"
    items = json.loads((out / "report.json").read_text())["items"]
    assert [(i["source"], i["item"]) for i in items] == [("Table 2.2", "mode 1 [Hz]")]
    assert not (out / ".lock").exists()


def test_a_held_output_times_out_naming_its_holder(tmp_path, capsys):
    """A run that cannot get the folder within --lock-timeout exits 3, names the holder (pid, host,
    start time) and touches nothing; the timeout is validated."""
    import os
    import socket

    from bvi_lib.infra.lock import folder_lock

    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    _write(nb_dir / "01-ok.ipynb", ["x = 1"])
    with folder_lock(out):
        assert reproduce(notebook_dir=nb_dir, out_dir=out, wait_for_lock=0.3) == 3
    err = capsys.readouterr().err
    assert f"pid {os.getpid()} on host {socket.gethostname()}, started 20" in err
    assert "still held after 0.3 s" in err and "--lock-timeout" in err
    assert not (out / "notebooks").exists() and not (out / "report.json").exists()
    for bad in (-1, "soon", float("nan")):
        with pytest.raises(ValueError, match="lock timeout"):
            reproduce(notebook_dir=nb_dir, out_dir=out, wait_for_lock=bad)


@pytest.mark.slow
def test_a_stale_lock_of_a_dead_run_is_replaced(tmp_path, capsys):
    """A lock file left by a run that died (its pid is gone) does not block: it is replaced, said so,
    and removed at the end."""
    import socket
    import subprocess
    import sys

    nb_dir, out = tmp_path / "nb", tmp_path / "out"
    nb_dir.mkdir()
    out.mkdir()
    _write(nb_dir / "01-ok.ipynb", ["x = 1"])
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait(timeout=60)
    (out / ".lock").write_text(json.dumps({"pid": dead.pid, "host": socket.gethostname(),
                                           "started": "2026-01-01T00:00:00Z", "command": "reproduce"}))
    assert reproduce(notebook_dir=nb_dir, out_dir=out, wait_for_lock=0) == 0
    err = capsys.readouterr().err
    assert f"replaced a stale lock of the output folder {out} left by pid {dead.pid}" in err
    assert "that process is gone" in err
    assert not (out / ".lock").exists()
