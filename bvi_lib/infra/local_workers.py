"""The local Dask cluster's workers: one program per worker (``python -m dask spec``, a nanny
inside) with this process's ``sys.path`` and malloc settings, each exiting when this process is
gone.  Knows no physics; :mod:`bvi_lib.infra.cluster` (its module docstring explains why workers are
programs, not multiprocessing children) starts the cluster and warms it.
"""
from __future__ import annotations

import os
import sys

#: Environment of the local workers.  Dask's nanny sets ``MALLOC_TRIM_THRESHOLD_=65536``
#: (return freed memory to the OS at once), which also switches off glibc's adaptive
#: mmap threshold: every crossing's output arrays (about 18 MB for a 60 m bridge at
#: dt = 1e-4) were then mapped and page-faulted afresh, and a worker spent a third of
#: its time in the kernel (18 ms per crossing against 13 ms in this process).  Heap
#: allocations up to 32 MiB and a 256 MiB trim threshold restore the speed.
WORKER_ENVIRON = {"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": 2**28,
                  "distributed.nanny.pre-spawn-environ.MALLOC_MMAP_THRESHOLD_": 2**25}

#: Run by each local worker's nanny (``preload_nanny``): exit when the process that started the
#: worker is gone (a killed sweep, a closed kernel), so no worker outlives its run.  The nanny's
#: own worker process exits with it (Dask's parent-alive pipe).
WATCH_PARENT = """
import os, threading, time
def dask_setup(nanny):
    parent = os.getppid()
    def watch():
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(0)
    threading.Thread(target=watch, name="bvi-lib watch parent", daemon=True).start()
"""


def worker_environment() -> dict:
    """Environment of a local worker program: this process's, plus

    - ``PYTHONPATH``: this process's ``sys.path`` (absolute, in order), as a
      multiprocessing *spawn* would give it, so modules found here import there;
    - the nanny's ``pre-spawn-environ`` of :data:`WORKER_ENVIRON` (as Dask
      configuration in ``DASK_DISTRIBUTED__NANNY__PRE_SPAWN_ENVIRON``), so the
      worker process starts with those malloc settings;
    - Dask's log level ``error`` for ``distributed`` (``DASK_LOGGING__DISTRIBUTED``,
      unless set): the workers' start-up chatter stays out of a script's output.
    """
    env = dict(os.environ)
    env.setdefault("DASK_LOGGING__DISTRIBUTED", "error")
    paths = [os.path.abspath(p) if p else os.getcwd() for p in sys.path]
    env["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
    pre = {k.rsplit(".", 1)[1]: v for k, v in WORKER_ENVIRON.items()}
    env["DASK_DISTRIBUTED__NANNY__PRE_SPAWN_ENVIRON"] = repr(pre)
    return env


def subprocess_workers() -> bool:
    """Whether local workers are separate programs (not Windows: Dask's ``SubprocessWorker``
    does not run there)."""
    return os.name == "posix"


def worker_class():
    """:class:`distributed.deploy.subprocess.SubprocessWorker` started with
    :func:`worker_environment` (the base class passes none) and no stdin."""
    import asyncio
    import json
    import subprocess

    from distributed.deploy.subprocess import SubprocessWorker

    class ScriptSafeWorker(SubprocessWorker):
        async def _start(self) -> None:
            cmd = [sys.executable, "-m", "dask", "spec", self.scheduler, "--spec",
                   json.dumps({"cls": self.worker_class, "opts": self.worker_kwargs})]
            self.process = await asyncio.create_subprocess_exec(*cmd, env=worker_environment(),
                                                                stdin=subprocess.DEVNULL)

    return ScriptSafeWorker


def local_cluster(n: int, timeout: float):
    """A cluster (no client yet) of `n` single-threaded local workers: on POSIX a
    :class:`distributed.SpecCluster` whose scheduler runs in this process and whose workers are
    :func:`worker_class` programs (watching this process: :data:`WATCH_PARENT`); elsewhere a
    :class:`distributed.LocalCluster` (with :data:`WORKER_ENVIRON`; `timeout` s to start)."""
    import dask
    from distributed import LocalCluster, Scheduler, SpecCluster
    if subprocess_workers():
        worker = {"cls": worker_class(),
                  "options": {"worker_class": "distributed.Nanny",
                              "worker_kwargs": {"nthreads": 1, "host": "127.0.0.1", "silence_logs": 40,
                                                "dashboard": False, "preload_nanny": [WATCH_PARENT]}}}
        return SpecCluster(scheduler={"cls": Scheduler,
                                      "options": {"host": "127.0.0.1", "port": 0,
                                                  "dashboard_address": "127.0.0.1:0"}},
                           workers={i: worker for i in range(n)}, worker=worker,
                           silence_logs=40, name="bvi_lib local cluster")
    with dask.config.set(WORKER_ENVIRON):
        return LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                            dashboard_address="127.0.0.1:0", timeout=timeout, silence_logs=40)
