"""bvi_lib.infra.lock: one holder at a time, the holder named, a killed holder never blocks."""
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from bvi_lib.infra.lock import LockTimeout, folder_lock, read_holder

ROOT = Path(__file__).resolve().parent.parent


def test_one_holder_at_a_time(tmp_path):
    """Four threads increment a shared counter non-atomically (read, sleep, write) under the lock:
    without mutual exclusion updates are lost and the count is below 4 * 5."""
    counter = tmp_path / "n"
    counter.write_text("0")

    def work():
        for _ in range(5):
            with folder_lock(tmp_path / "f", timeout=60, poll=0.01, notify=lambda m: None):
                n = int(counter.read_text())
                time.sleep(0.005)
                counter.write_text(str(n + 1))

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert int(counter.read_text()) == 20


def test_holder_recorded_and_timeout_names_it(tmp_path):
    msgs = []
    with folder_lock(tmp_path, what="output folder") as path:
        info = read_holder(path)
        assert info["pid"] == os.getpid() and info["host"] == socket.gethostname()
        t0 = time.monotonic()
        with pytest.raises(LockTimeout, match=f"locked by pid {os.getpid()} on host .*still held after 0.2 s"):
            with folder_lock(tmp_path, timeout=0.2, poll=0.05, what="output folder", notify=msgs.append):
                pass
        assert time.monotonic() - t0 < 10
    assert len(msgs) == 1 and "in use by pid" in msgs[0] and "waiting up to 0.2 s" in msgs[0]
    assert not (tmp_path / ".lock").exists()
    with folder_lock(tmp_path, timeout=0):                      # released: free at once
        pass
    with pytest.raises(ValueError, match="timeout"):
        with folder_lock(tmp_path, timeout=-1):
            pass


@pytest.mark.slow
def test_a_sigkilled_holder_never_blocks(tmp_path):
    """The kernel drops a killed holder's flock: the next process takes the folder at once and
    says that the lock it replaced was stale (its pid is gone)."""
    code = ("import sys, time; from bvi_lib.infra.lock import folder_lock\n"
            f"with folder_lock({str(tmp_path)!r}):\n    print('held', flush=True); time.sleep(600)")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    holder = subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(LockTimeout):
            with folder_lock(tmp_path, timeout=0):
                pass
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait(timeout=30)
    assert read_holder(tmp_path / ".lock")["pid"] == holder.pid        # left behind by the killed holder
    msgs = []
    with folder_lock(tmp_path, timeout=0, notify=msgs.append):
        pass
    assert msgs == [f"replaced a stale lock of the folder {tmp_path} left by pid {holder.pid} on host "
                    f"{socket.gethostname()}, started {msgs[0].split('started ')[1].split(' ')[0]} "
                    f"(-c) (that process is gone)"]
