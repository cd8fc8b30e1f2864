"""Layer ``infra`` of :mod:`bvi_lib`.

Infrastructure that knows no physics: input checks, the disk cache, locks, sweeps and the Dask
cluster, the plot style, the live-panel toolkit, reading data/.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.cache`
- :mod:`.checks`
- :mod:`.chunking` (the points of a sweep: chunks, seeds, one task)
- :mod:`.cluster`
- :mod:`.controls` (a live panel's control)
- :mod:`.data_tables`
- :mod:`.lazy` (names of a package imported on first use)
- :mod:`.local_workers` (the local Dask cluster's worker programs)
- :mod:`.lock`
- :mod:`.panel_view` (how a live panel draws)
- :mod:`.panels`
- :mod:`.plotting`
- :mod:`.sweep`
- :mod:`.sweep_dask` (a sweep's chunks on a Dask cluster)
- :mod:`.sweep_result` (what a sweep returns)
- :mod:`.sweep_store` (a sweep's resumable store)

Nothing is imported here: each module is imported on its own first use.
"""
