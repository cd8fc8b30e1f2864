"""Layer ``studies`` of :mod:`bvi_lib`.

The studies: the thesis (thesis/) and drive-by identification (drive_by/).

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.drive_by`
- :mod:`.thesis`

Nothing is imported here: each module is imported on its own first use.
"""
