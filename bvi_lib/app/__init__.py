"""Layer ``app`` of :mod:`bvi_lib`.

The application: reproduce (the runner), the report, the bench, serving the dashboard.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.bench`
- :mod:`.notebook_run` (running one notebook with papermill)
- :mod:`.report`
- :mod:`.reproduce`
- :mod:`.serve`

Nothing is imported here: each module is imported on its own first use.
"""
