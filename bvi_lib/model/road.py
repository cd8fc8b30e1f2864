"""Road surface roughness (thesis Eqs. 3.21-3.22, 4.21-4.22; ISO 8608).

Displacement PSD ``G_d(n) = G_d(n0) (n/n0)^(-w)`` with ``n0 = 0.1`` cycle/m
and the waviness ``w = 2`` (ISO 8608's symbol; ``RoadProfile.waviness``); the profile is the random-phase sum of Eq. (3.22)::

    r(x) = sum_{i=1}^{N} sqrt(4 G_d(i dn) dn) cos(2 pi i dn x + phi_i),
    dn = 1/L_p,  N = L_p/B

on ``0 <= x <= L_p`` with phases ``phi_i`` uniform on [0, 2 pi) from `seed`.

Amplitude convention
--------------------
Eq. (3.22) uses ``sqrt(4 G_d dn)``.  A cosine of amplitude ``A`` carries a
variance ``A^2/2``, so the profile's one-sided PSD is ``2 G_d(n)``, twice the
ISO 8608 level (for which ``sqrt(2 G_d dn)`` would be needed).  The default
``amplitude="thesis"`` follows the thesis; ``amplitude="iso"`` gives a profile
whose one-sided PSD equals ``G_d``.  Both are tested with Welch's method.

Classes and scaling
-------------------
``G_d(n0)`` geometric means: A 16e-6, B 64e-6, C 256e-6, ... H 262144e-6 m^3
(x4 per class).  With the same seed the phases are identical across classes,
so ``r(C) = 2 r(B) = 4 r(A)`` exactly (thesis Section 3.4.3.3).

Ends
----
The thesis imposes "a nearly zero value at both ends of the bridge";
here the sum is multiplied by a raised-cosine taper over ``taper`` metres at
each end (exactly zero at x = 0 and x = L_p, 1 inside).

Seeds and identity
------------------
``seed`` may be an int >= 0, ``None`` (a fresh seed is drawn from the
operating system's entropy), a :class:`numpy.random.Generator` or a
:class:`numpy.random.SeedSequence` (an int seed is drawn from it).  Either
way the int actually used is recorded in ``seed`` (and how it was obtained
in ``seed_source``), so every realization can be made again with
``RoadProfile(..., seed=profile.seed)``.  Two profiles are equal when their
realizations are: equality and hashing use :attr:`RoadProfile.fingerprint`,
a SHA-256 of the phases and every parameter -- never the constructor
arguments alone (two seedless profiles, or two drawn from one shared
Generator, are different roads).

Roads a user brings
-------------------
:class:`Road` is the one road type :func:`bvi_lib.simulate`, the sweeps and
the panels accept, on the bridge and beyond it (``approach_length``,
``exit_length``).  Every road is a callable ``r(s, derivative=0)``
(vectorised, m, upward positive) of the road coordinate ``s`` (m), measured
from the start of the road: the start of the approach, or the left support
without one.  It has a ``length`` (where it is defined; ``inf`` for a local
feature), a ``spacing`` (its finest length scale: the solver's road grids
use ``spacing/20``) and a :attr:`Road.fingerprint` (SHA-256 of what it
samples) on which equality, hashing and cache keys rest.  Beyond its ends
a road stays at the level of its end.  The family:

- :class:`RoadProfile` -- an ISO 8608 realisation (:mod:`bvi_lib.model.road_profile`);
- :class:`FunctionRoad` -- a function ``r(s)`` (:mod:`bvi_lib.model.road_function`);
- :class:`~bvi_lib.model.road_record.MeasuredRoad` -- samples ``(x, r)`` of a
  profilometer record, read from CSV (:mod:`bvi_lib.model.road_record`);
- :class:`~bvi_lib.model.road_features.Bump`, ``Pothole``, ``Joint`` and
  :func:`~bvi_lib.model.road_features.joints_at_supports` -- local features
  (:mod:`bvi_lib.model.road_features`);
- sums of any of these: ``profile + Joint(...) + Bump(...)`` is a
  :class:`RoadSum`.

Units: metres, upward positive, x from the left support (``s`` from the
start of the road).

Modules
-------
This module gathers the road family's names (each importable from here): the base and sums
(:mod:`bvi_lib.model.road_base`), the ISO profile (:mod:`bvi_lib.model.road_profile`), roads from a
function (:mod:`bvi_lib.model.road_function`) and the ``road=`` argument of a crossing
(:mod:`bvi_lib.model.road_input`).
"""
from __future__ import annotations

from .road_base import Road, RoadSum, check_derivative
from .road_function import MAX_GRID_POINTS, FunctionRoad, hermite_grid, sample_function
from .road_input import ShiftedProfile, check_length, check_sampling, road_function
from .road_profile import ISO_CLASSES, MAX_FFT_SAMPLES, RoadProfile

__all__ = ["ISO_CLASSES", "MAX_FFT_SAMPLES", "MAX_GRID_POINTS", "FunctionRoad", "Road", "RoadProfile", "RoadSum",
           "ShiftedProfile", "check_derivative", "check_length", "check_sampling", "hermite_grid", "road_function",
           "sample_function"]
