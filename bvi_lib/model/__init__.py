"""Layer ``model`` of :mod:`bvi_lib`.

The physical model: bridge, finite elements, admissible functions, modes, statics, effective
rigidity, vehicles, roads.

Its modules may import this layer and the layers below it only (tests/test_layers.py):

- :mod:`.admissible`
- :mod:`.beam_column` (the exact beam-column static solution)
- :mod:`.bridge`
- :mod:`.fe`
- :mod:`.modal`
- :mod:`.rigidity`
- :mod:`.road`
- :mod:`.road_base` (the base of every road, sums)
- :mod:`.road_features`
- :mod:`.road_function` (a road from a function)
- :mod:`.road_input` (the ``road=`` argument of a crossing)
- :mod:`.road_profile` (the ISO 8608 profile)
- :mod:`.road_record`
- :mod:`.statics`
- :mod:`.vehicles`

Nothing is imported here: each module is imported on its own first use.
"""
