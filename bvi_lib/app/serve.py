"""Serve the dashboard for a class: Voilà with a pool of preheated kernels (``python3 -m bvi_lib serve``).

Why preheated kernels
---------------------
Plain Voilà starts a kernel and executes ``notebooks/dashboard.ipynb`` on every
visit (import, three panels, their first states: 5-7 s quiet, minutes on a
loaded machine).  With ``preheat_kernel`` Voilà keeps ``default_pool_size``
kernels that have *already executed* the notebook; a visit takes one and is
served its rendered page at once, and Voilà refills the pool behind it
(``fill_delay`` later).  Chosen over a separate web app because the dashboard
stays the notebook (the same panels, text and tests; nothing to keep in step)
and every student keeps a kernel of their own (no state shared between
students).  The price: one kernel process per student (memory, measured by
``tools/loadtest.py``) and a refill of ~one notebook execution per visit, so
a class arriving all at once faster than the pool refills waits for kernels.

For a class: a pool of the class size (plus the teacher's visits), started
before the class, and refills held back (``--fill-delay``, Voilà's
``VoilaKernelManager.fill_delay``: seconds between a kernel taken and its
replacement started).  With the default 1 s every arriving student starts a
notebook execution beside the others' redraws, which on 2 cores is what made
the redraws slow (``tools/loadtest.py``: p95 3.7 s for 20 students on a pool
of 4, 7.3 s on a pool of 20 refilling at once).  Held back past the lesson,
the kernels only redraw.  The initial fill is never delayed.  Voilà itself
would make a visitor who comes after the heated kernels are gone wait out
the whole delay; the server is therefore Voilà's command line run by
:mod:`bvi_lib.app.voila_pool`, where such a visitor's kernel starts at once.
``--class-size N`` is that recipe: a pool of ``N + 2`` (the teacher's pages)
and :data:`CLASS_FILL_DELAY`.

The settings are ``voila.json`` at the repository root (read by Voilà from its
working folder, so ``python3 -m voila notebooks/dashboard.ipynb`` run there uses
them too): preheating, the pool size, the interface bound to 127.0.0.1, and
what bounds the memory (one kernel is ~0.5 GB of RSS):

- a closed tab shuts its kernel: the page's ``beforeunload`` posts to
  ``/voila/api/shutdown/<kernel id>``.  In Voilà 0.5.13 with jupyter_server 2
  the page never receives an ``_xsrf`` cookie, so that post was refused (403)
  and every closed tab left its kernel running; ``voila.json`` therefore sets
  ``Voila.tornado_settings.disable_check_xsrf``.  What that opens: a page of
  another site could post that shutdown, but only with a kernel id, a random
  UUID it cannot know; the kernel websocket keeps its origin check;
- a kernel whose page is gone without that post (a laptop put to sleep, a
  crashed browser) is culled after 15 minutes idle and disconnected
  (``MappingKernelManager.cull_idle_timeout`` 900 s, checked every 60 s;
  connected kernels are never culled);
- so the server holds the pool plus one kernel per open page.

``serve`` runs Voilà from the repository root with that file and replaces its
own process by Voilà's (its pid is the server's; Ctrl-C stops it and its
kernels).  ``tools/loadtest.py`` measures it with simulated students.

    python3 -m bvi_lib serve                    # http://127.0.0.1:8866/, pool of 4
    python3 -m bvi_lib serve --pool 8 --port 8900
    python3 -m bvi_lib serve --class-size 20    # pool 22, refills after an hour: open it once Voila logs 'is filled'
    python3 -m bvi_lib serve --ip 0.0.0.0       # the class network: anyone who reaches it may use it
"""
from __future__ import annotations

import ipaddress
import os
import sys
from pathlib import Path

from ..infra.checks import check_int, check_real

ROOT = Path(__file__).resolve().parents[2]
DASHBOARD = "notebooks/dashboard.ipynb"
CONFIG = ROOT / "voila.json"
DEFAULT_PORT = 8866


#: Set for the server and so for every kernel (unless already set): one BLAS/OpenMP thread per kernel, as
#: Dask gives its workers.  A class server runs a kernel per student on a few cores; OpenBLAS's threads
#: spin while they wait for a core (:mod:`bvi_lib.infra.blas`), which made 22 kernels executing the
#: dashboard at once fight for the 2 cores.
KERNEL_ENVIRON = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


#: Refill delay of the class recipe (s): past a lesson, so the kernels only redraw while it lasts.
CLASS_FILL_DELAY = 3600.0

#: Pool beyond the class size in the class recipe: the teacher's pages.
CLASS_EXTRA = 2


def class_settings(students: int) -> tuple:
    """``(pool, fill_delay)`` of the class recipe for `students` (1-62): a kernel each plus
    :data:`CLASS_EXTRA`, refilled after :data:`CLASS_FILL_DELAY` (module docstring)."""
    students = check_int("class_size", students, 1, 64 - CLASS_EXTRA)
    return students + CLASS_EXTRA, CLASS_FILL_DELAY


def server_environment(base=None) -> dict:
    """`base` (default ``os.environ``) with :data:`KERNEL_ENVIRON` for the names it does not set."""
    env = dict(os.environ if base is None else base)
    for k, v in KERNEL_ENVIRON.items():
        env.setdefault(k, v)
    return env


def voila_command(port: int = DEFAULT_PORT, ip: str = "127.0.0.1", pool: int | None = None,
                  notebook: str = DASHBOARD, python: str = sys.executable, fill_delay: float | None = None) -> list:
    """The Voilà command line run from a folder holding ``voila.json`` (module docstring).

    Parameters
    ----------
    port : int
        1-65535.
    ip : str
        Address to bind (default the loopback interface).
    pool : int, optional
        Preheated kernels kept ready (default: ``voila.json``'s).
    notebook : str
        Path of the dashboard, relative to the working folder.
    fill_delay : float, optional
        Seconds from a kernel taken from the pool to its replacement started, 0-86400 (default: ``voila.json``'s,
        1 s).  A class: longer than the lesson (module docstring).
    """
    port = check_int("port", port, 1, 65535)
    try:
        ipaddress.ip_address(ip)
    except ValueError:
        raise ValueError(f"ip must be an IP address such as 127.0.0.1, got {ip!r}") from None
    cmd = [python, "-m", "bvi_lib.app.voila_pool", notebook, "--no-browser", f"--port={port}", f"--Voila.ip={ip}"]
    if pool is not None:
        cmd.append(f"--VoilaConfiguration.default_pool_size={check_int('pool', pool, 1, 64)}")
    if fill_delay is not None:
        cmd.append(f"--VoilaKernelManager.fill_delay={check_real('fill_delay', fill_delay, 0.0, 86400.0):g}")
    return cmd


def serve(port: int = DEFAULT_PORT, ip: str = "127.0.0.1", pool: int | None = None,
          fill_delay: float | None = None, class_size: int | None = None) -> None:
    """Replace this process by Voilà serving the dashboard from the repository root (never returns);
    `class_size` gives the class recipe's pool and delay (:func:`class_settings`) where `pool` or
    `fill_delay` are not given."""
    if class_size is not None:
        class_pool, class_delay = class_settings(class_size)
        pool = class_pool if pool is None else pool
        fill_delay = class_delay if fill_delay is None else fill_delay
    cmd = voila_command(port, ip, pool, fill_delay=fill_delay)
    if not ipaddress.ip_address(ip).is_loopback:
        print(f"warning: serving on {ip}: without a token anyone who reaches this address can use the "
              f"dashboard's kernels", file=sys.stderr)
    print(f"serving {DASHBOARD} at http://{ip}:{port}/ (preheated kernels, {CONFIG.name}); the first visit is "
          f"fast once Voila logs 'Kernel pool ... is filled'. Ctrl-C stops it.", file=sys.stderr, flush=True)
    os.chdir(ROOT)
    os.execve(cmd[0], cmd, server_environment())
