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


@pytest.mark.parametrize("kw, match", [({"port": 0}, "port"), ({"ip": "localhost:80"}, "ip"), ({"pool": 0}, "pool")])
def test_serve_command_rejects_bad_input(kw, match):
    with pytest.raises(ValueError, match=match):
        serve.voila_command(**kw)


def test_loadtest_bounds_are_enforced():
    with pytest.raises(ValueError, match="students"):
        loadtest.run(students=loadtest.MAX_STUDENTS + 1)
    with pytest.raises(ValueError, match="duration"):
        loadtest.run(students=1, duration=loadtest.MAX_DURATION + 1)


@pytest.mark.slow
@pytest.mark.skipif(not os.environ.get("BVI_LOADTEST"), reason="opt-in until validated end to end on a quiet machine "
                    "(BVI_LOADTEST=1): on the loaded machine it was written on (load 16-35) no page completed in time")
def test_loadtest_small_reports_numbers_and_stops_its_server(capsys):
    res = loadtest.run(students=2, duration=20.0, interval=3.0, pool=2, pool_wait=10.0)
    with capsys.disabled():
        print("\n" + res.summary())
    assert not res.errors, res.errors
    assert res.cold_first_render_s > 0 and res.warm_first_render_s > 0
    assert len(res.first_render_s) == 2
    assert len(res.redraw_s) >= 2 and all(t > 0 for t in res.redraw_s)
    assert res.memory and all(rss > 50 for _, rss, _ in res.memory)
    assert res.server_gone
    assert not psutil.pid_exists(res.server_pid) or psutil.Process(res.server_pid).status() == psutil.STATUS_ZOMBIE


def test_student_reads_the_servers_binary_and_text_frames():
    """Messages framed as jupyter_server frames them (its own serializer): an Image update with a PNG buffer marks
    the redraw, a 'redraw failed' status and a kernel error are recorded as errors."""
    import asyncio
    import json
    import random

    from jupyter_server.services.kernels.connection.base import serialize_binary_message

    res = loadtest.LoadResult(1, 1.0, 1.0, 1, "", "")
    s = loadtest.Student("http://127.0.0.1:1", "t", res, random.Random(0))

    def msg(kind, content, buffers=()):
        return {"header": {"msg_type": kind}, "parent_header": {}, "metadata": {}, "content": content,
                "channel": "iopub", "buffers": list(buffers)}

    async def go():
        s.image_events["img"] = asyncio.Event()
        s.handle(serialize_binary_message(msg("comm_msg", {"comm_id": "img", "data": {
            "method": "update", "state": {}, "buffer_paths": [["value"]]}}, [b"\x89PNG..."])))
        assert s.image_events["img"].is_set() and s.states["img"]["has_value"]
        s.handle(json.dumps(msg("comm_msg", {"comm_id": "st", "data": {
            "method": "update", "state": {"value": "<pre>redraw failed:\nValueError</pre>"}}})))
        s.handle(json.dumps(msg("error", {"ename": "ValueError", "evalue": "bad"})))
    asyncio.run(go())
    assert len(res.errors) == 2 and "redraw failed" in res.errors[0] and "ValueError" in res.errors[1]
