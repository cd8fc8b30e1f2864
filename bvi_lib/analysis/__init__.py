"""Layer ``analysis`` of :mod:`bvi_lib`.

Reading responses: the contact point, the spectral identification.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.contact`
- :mod:`.identify`

Nothing is imported here: each module is imported on its own first use.
"""
