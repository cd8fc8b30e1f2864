"""Load test of the dashboard served for a class: N simulated students moving controls (opt-in).

    python3 tools/loadtest.py                           # 20 students, 2 minutes, a move every ~3 s each
    python3 tools/loadtest.py --voila-json              # the same on voila.json's pool of 4 refilled at once
    python3 tools/loadtest.py --students 5 --duration 30 --json /tmp/load.json
    python3 tools/loadtest.py --students 0 --browser    # first renders only, and one Chromium page

What it does
------------
- copies ``notebooks/`` and ``voila.json`` to a temporary folder and serves
  the dashboard from there with the command of ``python3 -m bvi_lib serve
  --class-size N`` (:func:`bvi_lib.app.serve.voila_command`: Voilà, preheated
  kernels, a pool of the students plus the warm-up visits refilled after an
  hour; ``--voila-json``: that file's pool and refills) on
  127.0.0.1 and a free port, as its own process group; the students arrive
  once Voilà has logged the pool filled; the server (and its
  kernels) is stopped by its own pid whatever happens, and the report says
  whether it is gone;
- one warm-up visit (the server's first: it waits for the pool's first
  kernel), then a second visit after the pool refilled: the "cold" and
  "warm" first render; with ``--browser`` then a headless Chromium page;
- then N students arrive, spread over the first ``ramp`` seconds; each opens
  the page, connects to its kernel and, every ``interval`` seconds (+-50 %,
  seeded), sets a random slider of a random panel to a random value of its
  grid, for ``duration`` seconds from the moment its panels are shown.  Each
  student then closes its kernel (as a closed browser tab does);
- measures per move the *redraw time*: from sending the new value to
  receiving the panel's new image; per visit the *first render*: from the
  page request until every panel image is received; the server's memory
  (RSS of Voilà and every kernel, summed) every 2 s; and errors: HTTP
  failures, lost connections, redraws not arriving within 60 s, a
  "redraw failed" in a panel, error output of a kernel.

Why websocket clients rather than browsers
-------------------------------------------
A student is a Jupyter kernel-protocol client speaking to Voilà's websocket
exactly what the page's JupyterLab services and widget manager send: the v1
websocket framing (:data:`SUBPROTOCOL`; Voilà 0.5 freezes on the legacy one,
see there), the widget control comm's ``request_states`` (ipywidgets 8's
``_loadFromKernel``: every model's state in one message), an ``update`` of a
slider's ``value``; and it receives what the page receives (the ``Image``
model's new PNG).  Twenty headless Chromium pages would need several GB and
most of the 2 cores for layout and JavaScript, loading the machine with the
*clients* and measuring them; a protocol client costs a few ms of CPU per
move, so what is measured is the server.  What it leaves out -- the browser
decoding and showing a PNG (a few ms) -- is what ``--browser`` checks: one
headless Chromium page (``tools/browser_panels.py``) opens the served
dashboard after the warm-up, waits for its three panel images and moves two
controls, so a real page is the check that the students' protocol is the
page's.

Bounded: at most 60 students and 900 s of moves each; every wait has a
timeout (a page: ``startup_timeout``, a redraw: 60 s), and the whole run a
deadline (three or four page timeouts + the pool waits + ramp + duration +
180 s), after which it stops; the server is stopped by its pid on any exit
(Ctrl-C and SIGTERM included) and kernels it leaves are stopped by theirs.
Memory is reported, not capped: Voilà's RSS plus every kernel's (about 0.5 GB
each), sampled every 2 s; what bounds it is ``voila.json``
(:mod:`bvi_lib.app.serve`: the pool plus one kernel per open page).  Timings
are printed, never asserted here.
"""
from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import re
import shutil
import socket
import signal
import sys
import tempfile
import time
import uuid
from dataclasses import asdict, dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT))
import browser_panels  # noqa: E402  (free_port, server, copy_notebooks)

MAX_STUDENTS = 60
MAX_DURATION = 900.0
REDRAW_TIMEOUT = 60.0


@dataclass
class LoadResult:
    """What a run measured (times in s, memory in MB)."""

    students: int
    duration_s: float
    interval_s: float
    pool: int | None
    machine: str
    load_before: str
    load_after: str = ""
    cold_first_render_s: float = float("nan")
    warm_first_render_s: float = float("nan")
    first_render_s: list = field(default_factory=list)     # one per student
    redraw_s: list = field(default_factory=list)           # one per move
    errors: list = field(default_factory=list)
    memory: list = field(default_factory=list)             # (t_s, rss_MB, n_kernels)
    server_pid: int = 0
    server_gone: bool = False
    seed: int = 0                                  # of the students' choices and pauses
    students_start_s: float = float("nan")         # time of the first student, on the memory samples' clock
    browser_first_render_s: float = float("nan")   # headless Chromium on a pool kernel (browser=True)
    browser_redraw_s: list = field(default_factory=list)
    fill_delay_s: float | None = None              # Voila's refill delay (None: voila.json's)
    pool_filled_s: float = float("nan")            # when Voila logged the pool filled (fill_delay given)

    @staticmethod
    def quantile(values, q: float) -> float:
        v = sorted(values)
        if not v:
            return float("nan")
        i = min(len(v) - 1, max(0, int(round(q * (len(v) - 1)))))
        return v[i]

    def summary(self) -> str:
        rss = [m[1] for m in self.memory]
        kern = [m[2] for m in self.memory]
        at_start = [m for m in self.memory if m[0] >= self.students_start_s][:1]
        q = self.quantile
        lines = [
            f"machine: {self.machine}; load before: {self.load_before}; after: {self.load_after}",
            f"{self.students} students for {self.duration_s:g} s, a move every ~{self.interval_s:g} s each, "
            f"pool of {self.pool if self.pool is not None else 'voila.json'} preheated kernels, refill delay "
            f"{'voila.json' if self.fill_delay_s is None else f'{self.fill_delay_s:g} s'}, seed {self.seed}"
            + (f"; pool filled at {self.pool_filled_s:.0f} s, students from {self.students_start_s:.0f} s"
               if self.pool_filled_s == self.pool_filled_s else ""),
            f"first render: cold (server's first visit) {self.cold_first_render_s:.2f} s, after warm-up "
            f"{self.warm_first_render_s:.2f} s; students: p50 {q(self.first_render_s, .5):.2f} s, "
            f"p95 {q(self.first_render_s, .95):.2f} s, max {max(self.first_render_s, default=float('nan')):.2f} s",
            f"redraws: {len(self.redraw_s)}; p50 {q(self.redraw_s, .5):.3f} s, p95 {q(self.redraw_s, .95):.3f} s, "
            f"max {max(self.redraw_s, default=float('nan')):.3f} s",
            (f"browser (headless Chromium, one page on a pool kernel): first panels {self.browser_first_render_s:.2f} s, "
             f"redraws {', '.join(f'{t:.3f}' for t in self.browser_redraw_s) or 'none'} s"
             if self.browser_first_render_s == self.browser_first_render_s else "browser: not run"),
            f"errors: {len(self.errors)}" + ("" if not self.errors else " -- " + "; ".join(self.errors[:5])),
            f"server RSS (Voila + kernels): start {rss[0] if rss else float('nan'):.0f} MB, "
            + (f"students' arrival {at_start[0][1]:.0f} MB ({at_start[0][2]} kernels), " if at_start else "")
            + f"peak {max(rss, default=float('nan')):.0f} MB, end {rss[-1] if rss else float('nan'):.0f} MB "
            f"({kern[-1] if kern else 0} kernels); kernels peak {max(kern, default=0)}",
            f"server pid {self.server_pid} gone after the run: {self.server_gone}",
        ]
        return "\n".join(lines)


def machine() -> str:
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores"


def load() -> str:
    try:
        return "load average " + " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "load unknown"


# --- one student: the widget protocol over Voila's kernel websocket ------------------------------------------
#: The kernel websocket protocol the page's JupyterLab services speak (jupyter_server's "v1" binary framing).
#: It is not optional: Voila 0.5's kernel websocket handler reads the header of every *binary* frame it sends as
#: a v1 frame; a client on the legacy protocol (no subprotocol) receives its first binary message -- a widget
#: state with a PNG buffer -- in the legacy layout, whose first 8 bytes read as little-endian give an offset
#: count of 8.6e17 (one PNG buffer), and the server's event loop never leaves that loop (every page and kernel of the server
#: frozen; its RSS grew from 0.38 to 1.5 GB in 5 minutes).  That was why the earlier load test never completed.
SUBPROTOCOL = "v1.kernel.websocket.jupyter.org"
#: ipywidgets' widget control comm (ipywidgets >= 8): one ``request_states`` returns every model's state at once,
#: as the page's widget manager asks for it (``_loadFromKernel`` of @jupyter-widgets/base-manager).
CONTROL_TARGET, CONTROL_VERSION = "jupyter.widget.control", "1.0.0"


def encode(msg_type: str, content: dict, session: str, username: str, metadata: dict | None = None,
           channel: str = "shell") -> bytes:
    """A kernel message as a v1 websocket frame (jupyter_server's own serializer)."""
    from jupyter_client.session import utcnow
    from jupyter_server.services.kernels.connection.base import serialize_msg_to_ws_v1

    msg = {"header": {"msg_id": uuid.uuid4().hex, "username": username, "session": session, "msg_type": msg_type,
                      "version": "5.3", "date": utcnow().isoformat()},
           "parent_header": {}, "metadata": metadata or {}, "content": content}
    return serialize_msg_to_ws_v1(msg, channel, pack=lambda part: json.dumps(part).encode())


def decode(raw) -> tuple:
    """(channel, header, content, buffers) of a frame the server sent (v1 binary; JSON text tolerated)."""
    from jupyter_server.services.kernels.connection.base import deserialize_msg_from_ws_v1

    if isinstance(raw, str):
        msg = json.loads(raw)
        return msg.get("channel"), msg.get("header", {}), msg.get("content", {}), msg.get("buffers", [])
    channel, parts = deserialize_msg_from_ws_v1(raw)
    return channel, json.loads(parts[0]), json.loads(parts[3]), list(parts[4:])


class Student:
    """A page of the dashboard as its widget manager sees it (module docstring)."""

    def __init__(self, base: str, name: str, result: LoadResult, rng: random.Random):
        self.base, self.name, self.result, self.rng = base, name, result, rng
        self.session = uuid.uuid4().hex
        self.states = {}                   # model id -> state (plus has_value once a value buffer arrived)
        self.loaded = None                 # asyncio.Event: the control comm's update_states arrived
        self.image_of = {}                 # panel name -> Image model id
        self.sliders_of = {}               # panel name -> [slider model ids]
        self.image_events = {}             # image model id -> asyncio.Event set by a new value
        self.ws = self.kernel_id = None
        self.reader = None
        self.cookies = {}

    def error(self, text: str) -> None:
        self.result.errors.append(f"{self.name}: {text}")

    def message(self, msg_type: str, content: dict, metadata: dict | None = None) -> bytes:
        return encode(msg_type, content, self.session, self.name, metadata)

    async def open(self, timeout: float) -> float:
        """Request the page, connect to its kernel, receive every widget's state; returns the seconds taken."""
        from tornado.httpclient import AsyncHTTPClient
        from tornado.websocket import websocket_connect

        t0 = time.monotonic()
        resp = await AsyncHTTPClient().fetch(self.base + "/", request_timeout=timeout, raise_error=False)
        if resp.code != 200:
            raise RuntimeError(f"GET / answered HTTP {resp.code}" + (f" ({resp.error})" if resp.error else ""))
        page = resp.body.decode()
        for cookie in resp.headers.get_list("Set-Cookie"):   # the page's cookies: its user and _xsrf (to close)
            name, _, value = cookie.split(";", 1)[0].partition("=")
            self.cookies[name.strip()] = value.strip()
        found = re.search(r'"kernelId":\s*"([0-9a-f-]+)"', page)
        if not found:
            raise RuntimeError("no kernelId in the page")
        self.kernel_id = found.group(1)
        ws_url = self.base.replace("http", "ws", 1) + f"/api/kernels/{self.kernel_id}/channels?session_id={self.session}"
        left = max(1.0, timeout - (time.monotonic() - t0))
        self.ws = await asyncio.wait_for(websocket_connect(ws_url, max_message_size=64 << 20,
                                                          subprotocols=[SUBPROTOCOL]), left)
        if self.ws.selected_subprotocol != SUBPROTOCOL:
            raise RuntimeError(f"the server did not accept the websocket protocol {SUBPROTOCOL}")
        self.loaded = asyncio.Event()
        self.reader = asyncio.ensure_future(self.read())
        control = uuid.uuid4().hex
        await self.ws.write_message(self.message("comm_open", {"comm_id": control, "target_name": CONTROL_TARGET,
                                                               "data": {}}, {"version": CONTROL_VERSION}), binary=True)
        await self.ws.write_message(self.message("comm_msg", {"comm_id": control,
                                                              "data": {"method": "request_states"}}), binary=True)
        left = max(1.0, timeout - (time.monotonic() - t0))
        try:
            await asyncio.wait_for(self.loaded.wait(), left)
        except asyncio.TimeoutError:
            raise TimeoutError(f"no widget states from the kernel within {timeout:.0f} s of the request") from None
        await self.ws.write_message(self.message("comm_close", {"comm_id": control, "data": {}}), binary=True)
        if not self.find_panels():
            raise RuntimeError(f"the widget states ({len(self.states)} models) hold no 3 panels with images")
        return time.monotonic() - t0

    def find_panels(self) -> bool:
        """Map each panel box (CSS class bvi-panel-<name>) to its Image and sliders; True once all images have PNGs."""
        def children(mid):
            out = []
            for ref in self.states.get(mid, {}).get("children", []):
                cid = ref.replace("IPY_MODEL_", "")
                out += [cid] + children(cid)
            return out
        panels = {}
        for mid, st in self.states.items():
            names = [c for c in st.get("_dom_classes", []) if c.startswith("bvi-panel-")]
            if names:
                panels[names[0]] = children(mid)
        if len(panels) < 3:
            return False
        for pname, kids in panels.items():
            imgs = [k for k in kids if self.states.get(k, {}).get("_model_name") == "ImageModel"]
            if not imgs or not self.states[imgs[0]].get("has_value"):
                return False
            self.image_of[pname] = imgs[0]
            self.image_events.setdefault(imgs[0], asyncio.Event())
            self.sliders_of[pname] = [k for k in kids if self.states.get(k, {}).get("_model_name", "").endswith("SliderModel")]
        return True

    async def read(self):
        """Receive every message of the kernel's channels; a failure is recorded, never silent."""
        try:
            while True:
                raw = await self.ws.read_message()
                if raw is None:
                    return
                try:
                    self.handle(raw)
                except Exception as exc:             # noqa: BLE001 - a message we cannot read is an error
                    self.error(f"unreadable message ({type(exc).__name__}: {exc})")
        except Exception as exc:                     # noqa: BLE001 - the connection failed
            self.error(f"websocket: {type(exc).__name__}: {exc}")

    def update(self, cid: str, state: dict, buffer_paths: list) -> None:
        """Merge a model's new state; a buffer at ``value`` (an Image's PNG) marks ``has_value``."""
        state = dict(state)
        if any((p[0] if isinstance(p, list) else p) == "value" for p in buffer_paths) or "value" in state:
            state["has_value"] = True
        self.states.setdefault(cid, {}).update(state)
        text = state.get("value") if isinstance(state.get("value"), str) else ""
        if "redraw failed" in text:
            self.error("a panel says 'redraw failed': " + re.sub("<[^>]+>", "", text)[:300])

    def handle(self, raw) -> None:
        channel, header, content, buffers = decode(raw)
        kind = header.get("msg_type")
        if kind == "comm_msg":
            data, cid = content.get("data", {}), content.get("comm_id")
            method = data.get("method")
            if method == "update_states":                    # the control comm's answer: every model at once
                paths = {}                                   # [model id, "state", key, ...] per buffer
                for path in data.get("buffer_paths", []):
                    if len(path) >= 3 and path[1] == "state":
                        paths.setdefault(path[0], []).append(path[2:])
                for mid, model in data.get("states", {}).items():
                    self.update(mid, dict(model.get("state", {}), _model_name=model.get("model_name")),
                                paths.get(mid, []))
                if self.loaded is not None:
                    self.loaded.set()
            elif method in ("update", "echo_update"):
                paths = data.get("buffer_paths", [])
                self.update(cid, data.get("state", {}), paths)
                if cid in self.image_events and method == "update" and \
                        any((p[0] if isinstance(p, list) else p) == "value" for p in paths):
                    self.image_events[cid].set()
        elif kind == "comm_open":
            data = content.get("data", {})
            self.update(content.get("comm_id"), data.get("state", {}), data.get("buffer_paths", []))
        elif kind == "error":
            self.error(f"kernel error {content.get('ename')}: {content.get('evalue')}")
        elif kind == "stream" and content.get("name") == "stderr" and "Traceback" in content.get("text", ""):
            self.error("kernel stderr: " + content.get("text", "")[-300:])

    def grid_value(self, st: dict):
        """A random value of a slider's grid, other than its current one."""
        lo, hi, step = float(st["min"]), float(st["max"]), float(st["step"])
        n = int(round((hi - lo) / step))
        for _ in range(10):
            k = self.rng.randint(0, n)
            x = lo + k * step
            if st["_model_name"] == "FloatLogSliderModel":
                x = float(st.get("base", 10.0)) ** x
            if st["_model_name"] == "IntSliderModel":
                x = int(round(x))
            if x != st.get("value"):
                return x
        return x

    async def move(self) -> float:
        """Set a random enabled slider of a random panel; the seconds until that panel's new image arrives."""
        pname = self.rng.choice(sorted(self.image_of))
        sliders = [s for s in self.sliders_of[pname] if not self.states[s].get("disabled")]
        sid = self.rng.choice(sliders)
        value = self.grid_value(self.states[sid])
        event = self.image_events[self.image_of[pname]]
        event.clear()
        t0 = time.monotonic()
        await self.ws.write_message(self.message(
            "comm_msg", {"comm_id": sid, "data": {"method": "update", "state": {"value": value}, "buffer_paths": []}}),
            binary=True)
        self.states[sid]["value"] = value
        try:
            await asyncio.wait_for(event.wait(), REDRAW_TIMEOUT)
        except asyncio.TimeoutError:
            self.error(f"no redraw of {pname} within {REDRAW_TIMEOUT:.0f} s after {self.states[sid].get('description')} = {value}")
            return float("nan")
        return time.monotonic() - t0

    async def close(self):
        from tornado.httpclient import AsyncHTTPClient

        if self.reader is not None:
            self.reader.cancel()
        if self.ws is not None:
            self.ws.close()
        if self.kernel_id:       # what the page does on 'beforeunload': a form POST with its cookies and _xsrf
            from urllib.parse import urlencode

            resp = await AsyncHTTPClient().fetch(
                self.base + f"/voila/api/shutdown/{self.kernel_id}", method="POST",
                body=urlencode({"_xsrf": self.cookies.get("_xsrf", "")}),
                headers={"Cookie": "; ".join(f"{k}={v}" for k, v in self.cookies.items()),
                         "Content-Type": "application/x-www-form-urlencoded"},
                request_timeout=30, raise_error=False)
            if resp.code not in (200, 204):
                self.error(f"closing its kernel: HTTP {resp.code} from /voila/api/shutdown")


async def visit(base: str, name: str, result: LoadResult, rng, timeout: float, duration: float | None,
                interval: float) -> float:
    """One student's session: open the page, then move controls for `duration` s from the moment its panels are
    shown (None: no moves), then close; returns the first-render time (nan on failure)."""
    s = Student(base, name, result, rng)
    try:
        first = await s.open(timeout)
        stop_at = None if duration is None else time.monotonic() + duration
        while stop_at is not None and time.monotonic() < stop_at:
            await asyncio.sleep(min(max(0.0, stop_at - time.monotonic()), interval * rng.uniform(0.5, 1.5)))
            if time.monotonic() >= stop_at:
                break
            dt = await s.move()
            if dt == dt:
                result.redraw_s.append(dt)
        return first
    except Exception as exc:                     # noqa: BLE001 - counted and reported
        s.error(f"{type(exc).__name__}: {exc}")
        return float("nan")
    finally:
        try:
            await s.close()
        except Exception as exc:                 # noqa: BLE001
            s.error(f"close: {exc}")


#: What the browser visit moves: one control of the first two panels, one grid step from the default.
BROWSER_PLAN = [(0, "prestress %", [90]), (1, "settl. m", [0.066])]


def browser_visit(port: int, result: LoadResult, out: Path | None = None, timeout_s: float = 300.0) -> None:
    """Open the served dashboard in headless Chromium (``tools/browser_panels.py``), wait for the three panel
    images, move :data:`BROWSER_PLAN`; the page's first render, redraws and errors go into `result`.

    The truth the websocket students stand in for: a real page, its own widget manager and JavaScript.  The
    page is closed without ``beforeunload`` (its kernel stays until the server stops or culls it)."""
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="bvi-loadtest-browser-") as tmp:
        out = Path(out or tmp)
        out.mkdir(parents=True, exist_ok=True)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=browser_panels.CHROMIUM,
                                        args=["--no-sandbox", "--disable-dev-shm-usage"])
            try:
                m = browser_panels.measure_voila(browser, port, out, plan=BROWSER_PLAN, timeout_s=timeout_s)
            except Exception as exc:                       # noqa: BLE001 - counted and reported
                result.errors.append(f"browser: {type(exc).__name__}: {str(exc)[:300]}")
                return
            finally:
                browser.close()
    result.browser_first_render_s = m.first_render_s
    result.browser_redraw_s = [ms / 1e3 for *_, ms, changed in m.rows if changed]
    result.errors += [f"browser: {e}" for e in m.errors]
    result.errors += [f"browser: no redraw of panel {p} after {label} = {v}" for p, label, v, _, ok in m.rows if not ok]


async def sample_memory(pid: int, result: LoadResult, t0: float, stop: asyncio.Event, seen: set,
                        every: float = 2.0):
    """Every `every` s, and once more when `stop` is set: RSS of the server and its descendants (kernels),
    summed; each process seen is added to `seen`.  A kernel that exits meanwhile is skipped, not fatal."""
    import psutil

    try:
        root = psutil.Process(pid)
    except psutil.NoSuchProcess:
        return
    while True:
        try:
            procs = [root] + root.children(recursive=True)
        except psutil.NoSuchProcess:                 # the server is gone
            return
        seen.update(procs[1:])
        rss = kernels = 0
        for k, p in enumerate(procs):
            try:
                rss += p.memory_info().rss
                kernels += k > 0 and "ipykernel" in " ".join(p.cmdline())
            except psutil.NoSuchProcess:
                pass
        result.memory.append((round(time.monotonic() - t0, 1), rss / 2**20, int(kernels)))
        if stop.is_set():
            return
        try:
            await asyncio.wait_for(stop.wait(), every)
        except asyncio.TimeoutError:
            pass


async def pool_filled(log: Path, timeout: float) -> None:
    """Wait until Voila logs its kernel pool filled (at most `timeout` s, then TimeoutError with the log's path)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if log.exists() and "is filled with" in log.read_text(errors="replace"):
            return
        await asyncio.sleep(1.0)
    raise TimeoutError(f"Voila did not log its kernel pool filled within {timeout:.0f} s (log: {log})")


async def drive(base: str, pid: int, result: LoadResult, ramp: float, seed: int, startup_timeout: float,
                pool_wait: float, seen: set, browser: bool = False, browser_out=None, log: Path | None = None):
    from tornado.httpclient import AsyncHTTPClient

    AsyncHTTPClient.configure(None, max_clients=MAX_STUDENTS + 4)
    stop = asyncio.Event()
    t0 = time.monotonic()
    sampler = asyncio.ensure_future(sample_memory(pid, result, t0, stop, seen))
    rng = random.Random(seed)
    try:
        result.cold_first_render_s = await visit(base, "warm-up", result, random.Random(seed - 1), startup_timeout,
                                                 None, 1.0)
        await asyncio.sleep(pool_wait)           # the pool refills behind the warm-up visit
        result.warm_first_render_s = await visit(base, "second visit", result, random.Random(seed - 2),
                                                 startup_timeout, None, 1.0)
        if browser:
            await asyncio.sleep(pool_wait)
            port = int(base.rsplit(":", 1)[1])
            await asyncio.to_thread(browser_visit, port, result, browser_out, startup_timeout)
        if not result.students:
            return
        await asyncio.sleep(pool_wait)
        if result.fill_delay_s is not None and log is not None:     # a class: start once the whole pool is heated
            await pool_filled(log, startup_timeout)
            result.pool_filled_s = round(time.monotonic() - t0, 1)
        result.students_start_s = round(time.monotonic() - t0, 1)
        tasks = []
        for k in range(result.students):
            delay = ramp * k / max(1, result.students)
            tasks.append(asyncio.ensure_future(_later(delay, visit(base, f"student {k + 1}", result,
                                                                   random.Random(rng.random()), startup_timeout,
                                                                   result.duration_s, result.interval_s))))
        firsts = await asyncio.gather(*tasks)
        result.first_render_s = [f for f in firsts if f == f]
    finally:
        stop.set()
        await sampler


async def _later(delay: float, coro):
    await asyncio.sleep(delay)
    return await coro


def run(students: int = 20, duration: float = 120.0, interval: float = 3.0, ramp: float | None = None,
        pool: int | None = None, seed: int = 2026, startup_timeout: float = 600.0, pool_wait: float = 20.0,
        log_dir=None, browser: bool = False, fill_delay: float | None = None, recipe: str = "class") -> LoadResult:
    """Serve the dashboard, drive it with `students` protocol clients, stop the server (module docstring).

    Parameters
    ----------
    students : int
        0-60 simulated students (0: only the two first renders, cold and after the warm-up).
    duration : float
        Seconds each student moves controls (1-900), counted from its panels shown.
    interval : float
        Mean seconds between two moves of one student (+-50 %, seeded by `seed`).
    ramp : float, optional
        Students arrive evenly over this many seconds (default: a quarter of `duration`).
    pool : int, optional
        Preheated kernels (default: `recipe`'s).
    startup_timeout : float
        Longest wait for a page (the cold start included).
    pool_wait : float
        Pause after each warm-up visit, for the pool to refill.
    log_dir : path, optional
        Keep Voila's log (``voila.log``) and the browser's screenshots there (default: discarded).
    browser : bool
        After the two warm-up visits, also open the dashboard in headless Chromium (:func:`browser_visit`).
    fill_delay : float, optional
        Voila's refill delay (:func:`bvi_lib.app.serve.voila_command`; default: `recipe`'s); given, the
        students arrive only once Voila has logged the pool filled.
    recipe : {"class", "voila.json"}
        ``"class"`` (default): the server as ``serve --class-size`` runs it for these students
        (:func:`bvi_lib.app.serve.class_settings`: a kernel each plus two, the warm-up visits' and the
        browser's, refilled after an hour); ``"voila.json"``: that file's pool and 1 s refills.
    """
    from bvi_lib.infra.checks import check_int, check_real
    from bvi_lib.app.serve import class_settings, voila_command

    students = check_int("students", students, 0, MAX_STUDENTS)
    if recipe not in ("class", "voila.json"):
        raise ValueError(f"recipe must be 'class' or 'voila.json', got {recipe!r}")
    if recipe == "class":
        class_pool, class_delay = class_settings(max(1, students) + browser)
        pool = class_pool if pool is None else pool
        fill_delay = class_delay if fill_delay is None else fill_delay
    duration = check_real("duration", duration, 1.0, MAX_DURATION)
    interval = check_real("interval", interval, 0.2, 600.0)
    ramp = duration / 4 if ramp is None else check_real("ramp", ramp, 0.0, MAX_DURATION)
    result = LoadResult(students, duration, interval, pool, machine(), load(), seed=seed, fill_delay_s=fill_delay)
    port = browser_panels.free_port()
    from bvi_lib.app.serve import server_environment

    env = dict(server_environment(), BVI_QUIET="1", PYTHONUNBUFFERED="1",
               PYTHONPATH=os.pathsep.join([str(ROOT)] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
    env.pop("BVI_PANELS", None)                                   # live panels
    with tempfile.TemporaryDirectory(prefix="bvi-loadtest-") as work:
        work = Path(work)
        browser_panels.copy_notebooks(work)
        shutil.copy(ROOT / "voila.json", work / "voila.json")
        log = Path(log_dir or work) / "voila.log"
        proc, seen = None, set()
        try:
            with browser_panels.server(voila_command(port, pool=pool, fill_delay=fill_delay), port, env, log,
                                       cwd=work) as proc:
                result.server_pid = proc.pid
                deadline = (startup_timeout * ((4 if browser else 3) + (fill_delay is not None)) + 3 * pool_wait + duration + ramp
                            + 180.0)
                try:
                    asyncio.run(asyncio.wait_for(drive(f"http://127.0.0.1:{port}", proc.pid, result, ramp, seed,
                                                       startup_timeout, pool_wait, seen, browser, log_dir, log),
                                                 deadline))
                except asyncio.TimeoutError:
                    result.errors.append(f"the run passed its deadline of {deadline:.0f} s and was stopped")
                except KeyboardInterrupt as exc:         # Ctrl-C, or SIGTERM (main): report what was measured
                    result.errors.append(f"interrupted ({exc or 'Ctrl-C'}); the server was stopped")
                finally:
                    seen.update(_descendants(proc.pid))      # kernels started since the last memory sample
        finally:
            if proc is not None:
                result.server_gone = _gone(proc.pid, seen, result.errors)
            result.load_after = load()
    return result


def _descendants(pid: int) -> list:
    """The psutil processes below `pid` (Voila's kernels), [] once it is gone."""
    import psutil

    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def _gone(pid: int, kernels: set, errors: list, wait: float = 20.0) -> bool:
    """True once the server's process group and every kernel it started (`kernels`, psutil processes: their
    own sessions) have exited.  Kernels left behind are reported and stopped by their pid (SIGTERM, then SIGKILL)."""
    import psutil

    t0 = time.monotonic()
    while time.monotonic() - t0 < wait:
        try:
            os.killpg(pid, 0)
            group_alive = True
        except ProcessLookupError:
            group_alive = False
        left = [p for p in kernels if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
        if not group_alive and not left:
            return True
        time.sleep(0.5)
    for p in left:
        errors.append(f"kernel pid {p.pid} outlived the server; stopped")
        try:
            p.terminate()
            p.wait(10)
        except psutil.TimeoutExpired:
            p.kill()
        except psutil.NoSuchProcess:
            pass
    return False


def _interrupt(signum, frame):
    """SIGTERM handled as SIGINT: the server's context and the kernel check run before the tool exits."""
    raise KeyboardInterrupt(f"signal {signum}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--students", type=int, default=20, help=f"simulated students (1-{MAX_STUDENTS}, default 20)")
    ap.add_argument("--duration", type=float, default=120.0, help="seconds each student moves controls, from its panels shown (default 120)")
    ap.add_argument("--interval", type=float, default=3.0, help="mean seconds between moves of a student (default 3)")
    ap.add_argument("--ramp", type=float, default=None, help="students arrive over this many s (default duration/4)")
    ap.add_argument("--pool", type=int, default=None,
                    help="preheated kernels (default: the class recipe, students + 2; --voila-json: voila.json's)")
    ap.add_argument("--voila-json", action="store_true",
                    help="serve with voila.json's pool and refill delay instead of the class recipe (serve --class-size)")
    ap.add_argument("--fill-delay", type=float, default=None,
                    help="Voila's refill delay in s (default: the class recipe, 3600; --voila-json: voila.json's); "
                         "given, students arrive once the pool is filled")
    ap.add_argument("--seed", type=int, default=2026, help="seed of the students' choices and pauses")
    ap.add_argument("--json", default=None, help="also write the measurements to this file")
    ap.add_argument("--browser", action="store_true",
                    help="also open the dashboard in headless Chromium after the warm-up (the page's own widget manager)")
    ap.add_argument("--log-dir", default=None, help="keep Voila's log and the browser's screenshots here")
    args = ap.parse_args(argv)
    signal.signal(signal.SIGTERM, _interrupt)     # `timeout`, `kill`: stop the server and kernels as Ctrl-C does
    res = run(args.students, args.duration, args.interval, args.ramp, args.pool, args.seed, log_dir=args.log_dir,
              browser=args.browser, fill_delay=args.fill_delay, recipe="voila.json" if args.voila_json else "class")
    print(res.summary())
    if args.json:
        Path(args.json).write_text(json.dumps(asdict(res), indent=1))
    return 1 if res.errors or not res.server_gone else 0


if __name__ == "__main__":
    sys.exit(main())
