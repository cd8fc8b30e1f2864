"""Layer ``infra`` of :mod:`bvi_lib`.

Infrastructure that knows no physics: input checks, the disk cache, locks, sweeps and the Dask
cluster, the plot style, the live-panel toolkit, reading data/.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.cache`
- :mod:`.checks`
- :mod:`.cluster`
- :mod:`.data_tables`
- :mod:`.lock`
- :mod:`.panels`
- :mod:`.plotting`
- :mod:`.sweep`

Nothing is imported here: each module is imported on its own first use.
"""
