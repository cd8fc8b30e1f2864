"""Layer ``present`` of :mod:`bvi_lib`.

Presenting: the notebooks' exercises, the web pages, the API reference.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.api`
- :mod:`.exercises`
- :mod:`.webpages`

Nothing is imported here: each module is imported on its own first use.
"""
