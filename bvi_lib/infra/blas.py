"""Small dense linear algebra on one BLAS thread (:func:`single_threaded`).  Knows no physics.

numpy and scipy call a multi-threaded OpenBLAS (here scipy-openblas 0.3.31, as many threads as
cores).  For the matrices of this package (a few hundred rows at most: Ritz and FE modal problems,
the FE buckling problem) the threads buy nothing, and on a busy machine they cost a great deal:
OpenBLAS's threads wait for each other by spinning, so when another process holds a core a
159 x 159 generalised ``scipy.linalg.eigh`` took 2.4 s of wall time and 0.8 s of CPU instead of
2 ms (Intel Xeon @ 2.60 GHz, 2 cores, load 8: the chapter-4 buckling problem; the same call with
``OPENBLAS_NUM_THREADS=1`` 0.002 s).  The calls that solve such problems run inside
:func:`single_threaded`, which limits the BLAS libraries loaded in this process to one thread for
its duration (threadpoolctl, pinned: it finds and sets OpenBLAS, MKL and BLIS alike) and restores
the user's setting after it.  Large problems a user solves outside this package are untouched.
"""
from __future__ import annotations

import contextlib
import functools
import threading

_controller = None
_lock = threading.Lock()


def controller():
    """The process's :class:`threadpoolctl.ThreadpoolController` (found once: scanning the loaded
    libraries costs about a millisecond; libraries loaded later are picked up by :func:`refresh`)."""
    global _controller
    with _lock:
        if _controller is None:
            from threadpoolctl import ThreadpoolController
            _controller = ThreadpoolController()
        return _controller


def refresh() -> None:
    """Forget the libraries found (the next :func:`single_threaded` scans again)."""
    global _controller
    with _lock:
        _controller = None


_depth = 0
_limiter = None


@contextlib.contextmanager
def single_threaded():
    """Run the block with every BLAS library of this process on one thread (module docstring).

    Nested and concurrent blocks (threads) share one limit: the first to enter sets it, the last to
    leave restores the setting found before it."""
    global _depth, _limiter
    ctl = controller()
    with _lock:
        if _depth == 0:
            _limiter = ctl.limit(limits=1, user_api="blas")
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                _limiter.restore_original_limits()
                _limiter = None


def one_thread(func):
    """Decorator: `func` runs inside :func:`single_threaded` (about 30 us per call once the libraries are found)."""
    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with single_threaded():
            return func(*args, **kwargs)
    return wrapper
