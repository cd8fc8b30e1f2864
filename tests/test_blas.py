"""bvi_lib.infra.blas: the package's small dense problems run on one BLAS thread, and the user's setting
comes back afterwards (threadpoolctl's own report of the loaded libraries is the independent check)."""
import threading

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

import bvi_lib as bvi
from bvi_lib.infra import blas


def blas_threads() -> list:
    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


def test_single_threaded_limits_and_restores_even_nested_and_after_an_error():
    with threadpool_limits(limits=2, user_api="blas"):
        before = blas_threads()
        assert before                                            # numpy's and scipy's OpenBLAS
        with blas.single_threaded():
            assert all(n == 1 for n in blas_threads())
            with blas.single_threaded():
                assert all(n == 1 for n in blas_threads())
            assert all(n == 1 for n in blas_threads())          # the outer block still holds the limit
        assert blas_threads() == before
        with pytest.raises(ZeroDivisionError):
            with blas.single_threaded():
                1 / 0
        assert blas_threads() == before


def test_concurrent_blocks_restore_only_when_the_last_leaves():
    with threadpool_limits(limits=2, user_api="blas"):
        before = blas_threads()
        inside, leave = threading.Event(), threading.Event()

        def other():
            with blas.single_threaded():
                inside.set()
                leave.wait(10)

        t = threading.Thread(target=other)
        t.start()
        assert inside.wait(10)
        with blas.single_threaded():
            pass
        assert all(n == 1 for n in blas_threads())              # the other thread is still inside
        leave.set()
        t.join(10)
        assert blas_threads() == before


def test_modal_analysis_and_buckling_run_on_one_thread(monkeypatch):
    """The eigenproblems of modal_analysis (Ritz and FE) and of the FE buckling load are solved inside the limit."""
    import scipy.linalg as sla
    import scipy.sparse.linalg as spla
    from bvi_lib.model import modal

    seen = []
    real_eigh, real_eigsh = sla.eigh, spla.eigsh

    def eigh(*a, **k):
        seen.append(("buckling" if k.get("eigvals_only") else "eigh", blas_threads()))
        return real_eigh(*a, **k)

    def eigsh(*a, **k):
        seen.append(("eigsh", blas_threads()))
        return real_eigsh(*a, **k)

    monkeypatch.setattr(sla, "eigh", eigh)
    monkeypatch.setattr(spla, "eigsh", eigsh)
    bridge = bvi.Bridge(spans=[17.3, 21.1], EI=2.1e9, m=1900.0)     # a geometry no other test memoises
    modal.clear_memory()
    _ = bridge.buckling_load
    bvi.modal_analysis(bridge, 4, "ritz", n_functions=12)
    bvi.modal_analysis(bridge, 4, "fe", n_elements=20)
    kinds = {k for k, _ in seen}
    assert kinds == {"buckling", "eigh", "eigsh"}, seen
    assert all(all(n == 1 for n in threads) for _, threads in seen), seen
    np.testing.assert_allclose(bvi.modal_analysis(bridge, 2, "ritz", n_functions=12).omega,
                               bvi.modal_analysis(bridge, 2, "fe", n_elements=40).omega, rtol=1e-3)
