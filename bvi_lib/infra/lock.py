"""An exclusive lock on a folder, held by one process at a time, that names its holder.

``reproduce`` takes it on its ``--output`` folder, so that two runs on one
folder serialise instead of both appending to its report items (which gave
a report holding every item twice).

How it works
------------
- The lock is an advisory ``flock`` on ``<folder>/.lock`` (Linux, macOS;
  on NFS the kernel maps it to a POSIX lock).  The kernel releases it when
  the holder exits, however it exits (SIGKILL included), so a dead holder
  can never keep the folder locked.
- The holder writes who it is into the file (pid, host, start time in UTC,
  command line); a waiting process prints that once, and a process that
  times out names it in its error.
- On release the file is removed.  A file found at acquisition that is
  not locked was left by a holder that died; it is replaced, and when its
  pid is dead on this host that is said (``stale``).
- After taking the ``flock`` the holder checks that the path still names
  the file it locked (another process may have removed it in between) and
  otherwise starts over, so two processes never both believe they hold it.

Every wait has a timeout (s) and a message; ``timeout=0`` means "try once".
"""
from __future__ import annotations

import errno
import fcntl
import json
import os
import socket
import sys
import time
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path

from .checks import check_real

LOCK_NAME = ".lock"


class LockTimeout(TimeoutError):
    """The folder stayed locked by another process for longer than the timeout."""


def holder_text(info: dict | None) -> str:
    """'pid 123 on host h, started 2026-12-17T07:40:00Z (python3 -m bvi_lib reproduce)' or 'an unknown process'."""
    if not info:
        return "an unknown process (its lock file names nobody)"
    cmd = f" ({info['command']})" if info.get("command") else ""
    return f"pid {info.get('pid')} on host {info.get('host')}, started {info.get('started')}{cmd}"


def read_holder(path) -> dict | None:
    """The holder recorded in lock file `path` (None if absent, empty or unreadable)."""
    try:
        info = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return info if isinstance(info, dict) else None


def pid_alive(pid) -> bool:
    """Whether process `pid` exists on this host (a zombie counts as alive)."""
    if not isinstance(pid, int) or isinstance(pid, bool) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:                       # exists, owned by someone else
        return True
    return True


def _me() -> dict:
    return {"pid": os.getpid(), "host": socket.gethostname(),
            "started": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "command": " ".join(Path(sys.argv[0]).name if i == 0 else a for i, a in enumerate(sys.argv))[:200]}


def _try_lock(path: Path):
    """An open fd holding the flock on the file that `path` names now, or None if another process holds it."""
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
            return None
        raise
    try:
        same = os.fstat(fd).st_ino == os.stat(path).st_ino
    except FileNotFoundError:
        same = False
    if not same:                                  # removed (released) between our open and our flock: retry
        os.close(fd)
        return _try_lock(path)
    return fd


@contextmanager
def folder_lock(folder, timeout: float = 3600.0, poll: float = 0.5, what: str = "folder", notify=None):
    """Hold the exclusive lock of `folder` for the ``with`` block.

    Parameters
    ----------
    folder : path-like
        Created if missing; the lock file is ``folder/.lock``.
    timeout : float
        Seconds to wait for another holder (>= 0; 0 tries once).
    poll : float
        Seconds between attempts (> 0).
    what : str
        How the folder is named in messages (e.g. "output folder").
    notify : callable, optional
        Receives the one-line messages (waiting, stale lock replaced); default: print to stderr.

    Raises
    ------
    LockTimeout
        When another process still holds the lock after `timeout` s; the message names it.
    """
    timeout = check_real("timeout", timeout, lo=0.0)
    poll = check_real("poll", poll, lo=0.0, lo_open=True)
    notify = notify or (lambda msg: print(msg, file=sys.stderr, flush=True))
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK_NAME
    deadline = time.monotonic() + timeout
    waited = False
    while True:
        fd = _try_lock(path)
        if fd is not None:
            break
        holder = read_holder(path)
        if time.monotonic() >= deadline:
            raise LockTimeout(f"the {what} {folder} is locked by {holder_text(holder)}; still held after "
                              f"{timeout:g} s. Wait for that run to end, or use another folder")
        if not waited:
            notify(f"the {what} {folder} is in use by {holder_text(holder)}; waiting up to {timeout:g} s")
            waited = True
        time.sleep(min(poll, max(deadline - time.monotonic(), 0.0)))
    try:
        previous = read_holder(path)
        if previous:
            dead = previous.get("host") == socket.gethostname() and not pid_alive(previous.get("pid"))
            notify(f"replaced a {'stale ' if dead else ''}lock of the {what} {folder} left by "
                   f"{holder_text(previous)}{' (that process is gone)' if dead else ''}")
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps(_me()).encode(), 0)
        os.fsync(fd)
        if waited:
            notify(f"the {what} {folder} is free: running")
        yield path
    finally:
        try:
            os.unlink(path)                        # while still locked: a waiter then retries on a new file
        except FileNotFoundError:
            pass
        os.close(fd)
