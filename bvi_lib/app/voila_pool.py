"""Voilà with refills that wait, but never keep a visitor waiting (``python -m bvi_lib.app.voila_pool``).

With preheated kernels Voilà refills its pool ``fill_delay`` seconds after a
kernel is taken (:mod:`bvi_lib.app.serve`).  In Voilà 0.5.13 the refill is a
pool slot at once: a task that first sleeps ``fill_delay`` and then starts a
kernel and executes the notebook.  A visitor who comes after the heated
kernels are gone takes such a slot and waits out the whole delay before its
kernel even starts -- with the class recipe (a delay past the lesson) an
hour.  This launcher runs Voilà's own command line with one change: a
visitor who takes a slot still sleeping ends its sleep, so its kernel starts
at once (one notebook execution, as plain Voilà), while slots nobody takes
keep waiting and stay out of the students' way.

The change touches two names of ``voila.voila_kernel_manager`` (pinned
0.5.13): its ``wait_before`` (the sleeping slot, replaced by one that an
event ends early) and the ``get_rendered_notebook`` of the class its
factory makes (which sets that event for the slot it hands out).  If either
name is missing, the launcher says so and stops rather than run a Voilà it
does not know.  Convention: times in s.
"""
from __future__ import annotations

import asyncio
import sys

#: The event of each sleeping slot, by its task.
_WAKE: dict = {}

#: The attribute of Voilà's preheating kernel manager that holds its pools (``{notebook: [slot task, ...]}``;
#: Voilà 0.5.13's own name).
POOLS_ATTRIBUTE = "_pools"


async def wait_before(delay: float, aw):
    """Voilà's ``wait_before`` (sleep `delay`, then await `aw`), ended early by :func:`wake`."""
    task = asyncio.current_task()
    event = asyncio.Event()
    _WAKE[task] = event
    try:
        try:
            await asyncio.wait_for(event.wait(), delay)
        except asyncio.TimeoutError:
            pass
        except asyncio.CancelledError:            # the server stops: the kernel was never started
            if asyncio.iscoroutine(aw):
                aw.close()
            raise
    finally:
        _WAKE.pop(task, None)
    return await aw


def wake(slot) -> bool:
    """End the sleep of pool `slot` (a task of :func:`wait_before`); False when it is not sleeping."""
    event = _WAKE.get(slot)
    if event is None:
        return False
    event.set()
    return True


def patched_factory(factory):
    """Voilà's kernel-manager factory whose classes wake the slot they hand out (module docstring)."""
    def make(*args, **kwargs):
        cls = factory(*args, **kwargs)
        original = getattr(cls, "get_rendered_notebook", None)
        if original is None:                          # preheating off: nothing to wake
            return cls

        async def get_rendered_notebook(self, notebook_name, *a, **k):
            pool = getattr(self, POOLS_ATTRIBUTE, {}).get(notebook_name) if notebook_name is not None else None
            if pool:
                wake(pool[0])                         # the slot this call pops
            return await original(self, notebook_name, *a, **k)

        get_rendered_notebook.__doc__ = original.__doc__
        cls.get_rendered_notebook = get_rendered_notebook
        return cls
    return make


def install() -> None:
    """Apply the change to the imported Voilà (module docstring); RuntimeError if Voilà is not the one known."""
    import voila.app as app
    import voila.voila_kernel_manager as vkm

    missing = [name for mod, name in ((vkm, "wait_before"), (vkm, "voila_kernel_manager_factory"),
                                      (app, "voila_kernel_manager_factory")) if not hasattr(mod, name)]
    import inspect

    if POOLS_ATTRIBUTE not in inspect.getsource(vkm.voila_kernel_manager_factory):
        missing.append(f"the manager's {POOLS_ATTRIBUTE}")
    if missing:
        raise RuntimeError(f"this Voila ({getattr(app, '__version__', '?')}) lacks {missing}: bvi_lib.app.voila_pool "
                           f"knows Voila 0.5.13 (environment.txt); run 'python3 -m voila' instead")
    vkm.wait_before = wait_before
    app.voila_kernel_manager_factory = patched_factory(vkm.voila_kernel_manager_factory)


def main(argv=None) -> None:
    """``python -m voila`` with :func:`install` applied (same arguments)."""
    install()
    from voila.app import main as voila_main

    sys.argv = [sys.argv[0]] + list(sys.argv[1:] if argv is None else argv)
    voila_main()


if __name__ == "__main__":
    main()
