"""Layer ``model`` of :mod:`bvi_lib`.

The physical model: bridge, finite elements, admissible functions, modes, statics, effective
rigidity, vehicles, roads.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.admissible`
- :mod:`.bridge`
- :mod:`.fe`
- :mod:`.modal`
- :mod:`.rigidity`
- :mod:`.road`
- :mod:`.road_features`
- :mod:`.road_record`
- :mod:`.statics`
- :mod:`.vehicles`

Nothing is imported here: each module is imported on its own first use.
"""
