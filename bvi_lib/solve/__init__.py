"""Layer ``solve`` of :mod:`bvi_lib`.

Solving a crossing: Hermite tables, the Newmark kernels, precomputation, simulate (its settings,
convoy, stages, time stepping and result), the metrics of a response, forced response, independent
references, the kernels' warm-up.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.convoy`
- :mod:`.forced`
- :mod:`.hermite`
- :mod:`.metrics`
- :mod:`.newmark`
- :mod:`.precompute`
- :mod:`.reference`
- :mod:`.result`
- :mod:`.settings`
- :mod:`.simulate`
- :mod:`.stages`
- :mod:`.stepping`
- :mod:`.warm`

Nothing is imported here: each module is imported on its own first use.
"""
