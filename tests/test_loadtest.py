"""The class load test (tools/loadtest.py) run small, and the serve command's Voila command line.

The load test starts the dashboard server itself (a temporary copy of notebooks/ and voila.json, 127.0.0.1),
drives it with websocket students and must stop it: checked here are that it reports numbers (first renders,
redraw times, memory samples), no errors, and that the server and its kernels are gone afterwards.  Timings
are printed, not asserted (a shared machine).
"""
import os
import sys
from pathlib import Path

import psutil
import pytest

from bvi_lib import serve

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import loadtest  # noqa: E402


def test_serve_command_binds_loopback_and_uses_the_preheat_config():
    """The default command binds 127.0.0.1, serves the dashboard, and the shipped voila.json preheats kernels."""
    import json

    cmd = serve.voila_command()
    assert "--Voila.ip=127.0.0.1" in cmd and serve.DASHBOARD in cmd and "--no-browser" in cmd
    cfg = json.loads(serve.CONFIG.read_text())
    assert cfg["VoilaConfiguration"]["preheat_kernel"] is True
    assert cfg["VoilaConfiguration"]["default_pool_size"] >= 1
    assert cfg["Voila"]["ip"] == "127.0.0.1"
    assert "--VoilaConfiguration.default_pool_size=3" in serve.voila_command(pool=3)
    assert not any("fill_delay" in a for a in cmd)                      # voila.json's refill delay by default
    assert "--VoilaKernelManager.fill_delay=3600" in serve.voila_command(pool=22, fill_delay=3600)


def test_server_kernels_get_one_blas_thread_unless_the_user_set_one():
    env = serve.server_environment({"PATH": "/bin", "OMP_NUM_THREADS": "4"})
    assert env["OPENBLAS_NUM_THREADS"] == "1" and env["MKL_NUM_THREADS"] == "1"
    assert env["OMP_NUM_THREADS"] == "4" and env["PATH"] == "/bin"


@pytest.mark.parametrize("kw, match", [({"port": 0}, "port"), ({"ip": "localhost:80"}, "ip"), ({"pool": 0}, "pool"),
                                       ({"fill_delay": -1.0}, "fill_delay"), ({"fill_delay": float("nan")}, "fill_delay"),
                                       ({"fill_delay": "soon"}, "fill_delay")])
def test_serve_command_rejects_bad_input(kw, match):
    with pytest.raises((ValueError, TypeError), match=match):
        serve.voila_command(**kw)


def test_loadtest_bounds_are_enforced():
    with pytest.raises(ValueError, match="students"):
        loadtest.run(students=loadtest.MAX_STUDENTS + 1)
    with pytest.raises(ValueError, match="duration"):
        loadtest.run(students=1, duration=loadtest.MAX_DURATION + 1)


@pytest.mark.slow
@pytest.mark.skipif(not Path(loadtest.browser_panels.CHROMIUM).exists(), reason="needs /usr/bin/chromium")
def test_loadtest_small_reports_numbers_and_stops_its_server(capsys, tmp_path):
    """Two students for 20 s on a pool of 2 refilled only after an hour, and one headless Chromium page: five
    visits on two heated kernels, so three take a refill slot still sleeping, which bvi_lib.app.voila_pool starts
    at once (plain Voila would keep them waiting the hour: the pages would time out).  Every page renders its three panel
    images (websocket students: the control comm's states; the browser: three <img> in the page), every move
    redraws, the tool reports first renders, redraw times and memory samples, and afterwards the server and all
    its kernels are gone.  No timing is asserted (a shared machine): the numbers are printed."""
    res = loadtest.run(students=2, duration=20.0, interval=3.0, pool=2, fill_delay=3600.0, pool_wait=10.0,
                       browser=True, log_dir=tmp_path)
    with capsys.disabled():
        print("\n" + res.summary())
    assert not res.errors, res.errors
    assert res.cold_first_render_s > 0 and res.warm_first_render_s > 0
    assert len(res.first_render_s) == 2
    assert len(res.redraw_s) >= 2 and all(t > 0 for t in res.redraw_s)
    assert res.browser_first_render_s > 0 and len(res.browser_redraw_s) == len(loadtest.BROWSER_PLAN)
    assert len(list(tmp_path.glob("voila_panel_*.png"))) == 3            # the browser's screenshot of each panel
    assert res.memory and all(rss > 50 for _, rss, _ in res.memory)
    assert max(k for *_, k in res.memory) >= 2                           # the pool's kernels were counted
    assert res.server_gone
    assert not psutil.pid_exists(res.server_pid) or psutil.Process(res.server_pid).status() == psutil.STATUS_ZOMBIE


def test_student_reads_the_servers_v1_frames():
    """Messages framed as jupyter_server frames them for the page (its own v1 serializer): the control comm's
    update_states gives every model (a PNG buffer at an Image's value marks it drawn), an Image update with a
    PNG buffer marks the redraw, a 'redraw failed' status and a kernel error are recorded as errors."""
    import asyncio
    import json
    import random

    from jupyter_server.services.kernels.connection.base import serialize_msg_to_ws_v1

    res = loadtest.LoadResult(1, 1.0, 1.0, 1, "", "")
    s = loadtest.Student("http://127.0.0.1:1", "t", res, random.Random(0))

    def frame(kind, content, buffers=()):
        msg = {"header": {"msg_type": kind}, "parent_header": {}, "metadata": {}, "content": content}
        parts = [json.dumps(msg[k]).encode() for k in ("header", "parent_header", "metadata", "content")]
        return serialize_msg_to_ws_v1(parts + list(buffers), "iopub")

    async def go():
        s.loaded = asyncio.Event()
        s.handle(frame("comm_msg", {"comm_id": "ctl", "data": {
            "method": "update_states", "buffer_paths": [["img", "state", "value"]],
            "states": {"img": {"model_name": "ImageModel", "state": {"format": "png"}},
                       "sl": {"model_name": "FloatSliderModel", "state": {"value": 1.0, "min": 0.0}}}}}, [b"\x89PNG"]))
        assert s.loaded.is_set() and s.states["img"]["has_value"] and s.states["img"]["_model_name"] == "ImageModel"
        assert s.states["sl"]["value"] == 1.0
        s.image_events["img"] = asyncio.Event()
        s.handle(frame("comm_msg", {"comm_id": "img", "data": {
            "method": "update", "state": {}, "buffer_paths": [["value"]]}}, [b"\x89PNG..."]))
        assert s.image_events["img"].is_set()
        s.handle(frame("comm_msg", {"comm_id": "st", "data": {
            "method": "update", "state": {"value": "<pre>redraw failed:\nValueError</pre>"}}}))
        s.handle(frame("error", {"ename": "ValueError", "evalue": "bad"}))
    asyncio.run(go())
    assert len(res.errors) == 2 and "redraw failed" in res.errors[0] and "ValueError" in res.errors[1]


def test_student_frames_are_what_the_server_reads():
    """A student's message, read back by jupyter_server's own v1 deserializer, is a shell message whose header
    names its type and session (the legacy framing froze Voila 0.5's websocket handler: tools/loadtest.py)."""
    import json
    import random

    from jupyter_server.services.kernels.connection.base import deserialize_msg_from_ws_v1

    s = loadtest.Student("http://127.0.0.1:1", "t", loadtest.LoadResult(1, 1.0, 1.0, 1, "", ""), random.Random(0))
    channel, parts = deserialize_msg_from_ws_v1(s.message("comm_msg", {"comm_id": "c", "data": {"method": "update"}}))
    header, content = json.loads(parts[0]), json.loads(parts[3])
    assert channel == "shell" and header["msg_type"] == "comm_msg" and header["session"] == s.session
    assert content["data"]["method"] == "update"


def test_bench_loads_the_tool_as_a_module():
    """bench's dashboard section imports tools/loadtest.py by path: its dataclasses need the module registered
    (an unregistered module failed with AttributeError before the section printed a number)."""
    from bvi_lib.app import bench

    tool = bench.load_tool()
    assert tool is not None and tool.LoadResult(0, 1.0, 1.0, 2, "m", "l").summary().startswith("machine: m")


def test_bench_dashboard_section_prints_every_figure(monkeypatch, capsys):
    """The section prints the cold, warm and browser first renders, memory, errors and the loads of the run
    (the tool's run replaced by one returning known numbers: the printing is checked, not the server)."""
    from bvi_lib.app import bench, bench_app

    tool = bench.load_tool()
    res = tool.LoadResult(0, 1.0, 1.0, 2, "cpu", "load average 1.00 2.00 3.00", load_after="load average 4.00 5.00 6.00",
                          cold_first_render_s=12.34, warm_first_render_s=0.56, memory=[(0.0, 90.0, 0), (2.0, 1234.0, 2)],
                          browser_first_render_s=1.78, browser_redraw_s=[0.25], server_gone=True)
    seen = {}
    monkeypatch.setattr(tool, "run", lambda **kw: seen.update(kw) or res)
    monkeypatch.setattr(bench_app, "load_tool", lambda: tool)        # where dashboard_section looks it up
    bench.dashboard_section(browser=True)
    out = capsys.readouterr().out
    assert seen["students"] == 0 and seen["browser"] is True
    for text in ("12.34 s", "0.56 s", "1.78 s", "0.25", "90 / 1234 MB", "errors: none", "load average 1.00 2.00 3.00",
                 "load average 4.00 5.00 6.00", "--students 20", "cores"):
        assert text in out, (text, out)


def test_voila_pool_wakes_the_slot_a_visitor_takes_and_leaves_the_others_asleep():
    """bvi_lib.app.voila_pool on a stand-in of Voila's preheating manager (its pool of slots that sleep
    fill_delay before starting a kernel): the slot handed out starts at once, the next one keeps sleeping;
    with preheating off the factory's class is returned untouched."""
    import asyncio
    import time

    from bvi_lib.app import voila_pool

    started = []

    async def kernel(name):
        started.append(name)
        return name

    def factory(preheat):
        class Manager:
            def __init__(self):                         # Voila keeps its pools under this attribute
                setattr(self, voila_pool.POOLS_ATTRIBUTE,
                        {"nb": [asyncio.ensure_future(voila_pool.wait_before(3600.0, kernel(f"k{i}")))
                                for i in range(2)]})

            def pool(self, name):
                return getattr(self, voila_pool.POOLS_ATTRIBUTE)[name]

            async def get_rendered_notebook(self, notebook_name):
                """Voila's docstring."""
                return await self.pool(notebook_name).pop(0)

        if not preheat:
            del Manager.get_rendered_notebook
        return Manager

    async def go():
        manager = voila_pool.patched_factory(factory)(True)()
        await asyncio.sleep(0.05)                               # both slots asleep
        t0 = time.monotonic()
        got = await asyncio.wait_for(manager.get_rendered_notebook("nb"), 5.0)
        waited = time.monotonic() - t0
        await asyncio.sleep(0.05)
        left = manager.pool("nb")[0]
        asleep = not left.done() and started == ["k0"]
        left.cancel()
        with pytest.raises(asyncio.CancelledError):
            await left
        return got, waited, asleep

    got, waited, asleep = asyncio.run(go())
    assert got == "k0" and waited < 5.0 and asleep
    plain = factory(False)
    assert voila_pool.patched_factory(lambda preheat: plain)(False) is plain
    assert voila_pool.wake(object()) is False


def test_voila_pool_installs_on_the_pinned_voila_and_serve_uses_it(monkeypatch):
    import voila.app as app
    import voila.voila_kernel_manager as vkm

    from bvi_lib.app import voila_pool

    monkeypatch.setattr(vkm, "wait_before", vkm.wait_before)
    monkeypatch.setattr(app, "voila_kernel_manager_factory", app.voila_kernel_manager_factory)
    voila_pool.install()
    assert vkm.wait_before is voila_pool.wait_before
    assert "bvi_lib.app.voila_pool" in serve.voila_command()
    monkeypatch.delattr(vkm, "wait_before")
    with pytest.raises(RuntimeError, match="wait_before"):
        voila_pool.install()


def test_class_recipe_pool_and_delay():
    assert serve.class_settings(20) == (22, serve.CLASS_FILL_DELAY) and serve.CLASS_FILL_DELAY >= 3600
    with pytest.raises(ValueError, match="class_size"):
        serve.class_settings(0)
    with pytest.raises(ValueError, match="recipe"):
        loadtest.run(students=1, recipe="plain")
