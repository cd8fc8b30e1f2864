"""Layer ``solve`` of :mod:`bvi_lib`.

Solving a crossing: Hermite tables, the Newmark kernels, precomputation, simulate and its
result, the metrics of a response, forced response, independent references, the kernels' warm-
up.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.forced`
- :mod:`.hermite`
- :mod:`.metrics`
- :mod:`.newmark`
- :mod:`.precompute`
- :mod:`.reference`
- :mod:`.simulate`
- :mod:`.warm`

Nothing is imported here: each module is imported on its own first use.
"""
