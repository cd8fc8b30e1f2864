"""Likelihood tables of the drive-by panel shipped as data, so the panel opens in seconds on a fresh clone.

The panel of notebook 04 (:mod:`bvi_lib.studies.drive_by.panel`) needs a synthetic
likelihood (:func:`bvi_lib.analysis.identify.synthetic_likelihood`) for each hypothesis,
speed and road class it offers: 2 x 3 x 3 = 18 tables of 15 levels x 100
simulated passes, 27 000 crossings, about 10 minutes of one core.  Built on
demand on a fresh clone that was the panel's first 10 minutes.

What is shipped (``data/drive_by/panel_likelihoods.npz``, ~0.3 MB)
--------------------------------------------------------------------
For each table only what the posterior uses -- the fitted mean polynomial
``coef`` (MU_DEGREE + 1, n_bands) and the covariance ``cov`` (n_bands,
n_bands) -- plus ``check``: the features of the *first* simulation at every
table level (n_levels, n_bands), and the provenance (seeds, ``n_sims``, git
commit, code fingerprint, library versions, machine, date) as JSON.  It is
written by ``python3 tools/make_drive_by_tables.py`` through the ordinary
:func:`~bvi_lib.analysis.identify.synthetic_likelihood` (same seeds as the panel), so a
fresh computation gives the same numbers (tests/test_drive_by_tables.py, slow,
recomputes one table and compares).

When the model changes: invalidated loudly
------------------------------------------
A table is used only after a check against the *current* code: the panel
simulates the first pass of the table at the level it shows (the bridge tables
of that level are needed for the panel's passes anyway, so this costs one
crossing per table) and compares its features with ``check`` (relative
difference <= :data:`CHECK_RTOL`).  Any change of the model -- bridge,
vehicle, road, solver, features, the panel's settings or seeds -- changes those
numbers; the table is then refused with a :class:`StaleTableWarning` that
names it and the regeneration command, and the panel builds that table itself,
saying so and how long it takes.  A refactoring that keeps the numbers keeps the
tables valid (a hash of the source text would throw them away on every edit).

Convention: levels in % of the practical prestress; features as
:func:`bvi_lib.analysis.identify.features` (SI units).
"""
from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np

from ...analysis.identify import SyntheticLikelihood
from ...infra.sweep import point_seed

#: The shipped file.
TABLES_PATH = Path(__file__).resolve().parents[3] / "data" / "drive_by" / "panel_likelihoods.npz"
#: Relative difference allowed between a shipped check row and the current code's simulation
#: (the same seeds and code give identical numbers; 1e-6 leaves room for another CPU's rounding).
CHECK_RTOL = 1e-6


class StaleTableWarning(UserWarning):
    """A shipped likelihood table does not match the current model and is not used."""


def table_name(hypothesis: str, speed: float, road_class: str) -> str:
    """Name of a table in the file, e.g. ``effective_v10_A``."""
    return f"{hypothesis}_v{float(speed):g}_{road_class}"


def table_arrays(name: str, lik: SyntheticLikelihood) -> dict:
    """The arrays stored for one fitted table `lik` (module docstring): coef, cov, levels, check."""
    return {f"{name}.coef": lik.coef, f"{name}.cov": lik.cov, f"{name}.levels": lik.table_levels,
            f"{name}.check": lik.samples[:, 0, :]}


def first_pass_seed(seed: int, n_sims: int, level_index: int) -> np.random.SeedSequence:
    """Seed of simulation 0 at table level `level_index` in :func:`~bvi_lib.analysis.identify.synthetic_likelihood`
    (its sweep grid is levels x simulations, point ``level_index * n_sims + k``)."""
    return point_seed(np.random.SeedSequence(int(seed)), int(level_index) * int(n_sims))


class ShippedTables:
    """The shipped tables (module docstring), read once; :meth:`get` checks a table before handing it out.

    Parameters
    ----------
    path : path-like
        The ``.npz`` file (default :data:`TABLES_PATH`).  A missing file means no shipped tables (a warning).
    """

    def __init__(self, path=TABLES_PATH):
        self.path = Path(path)
        self.arrays, self.provenance = {}, {}
        if not self.path.is_file():
            warnings.warn(f"no shipped drive-by panel tables at {self.path}: the panel builds its tables itself "
                          f"(minutes); regenerate with python3 tools/make_drive_by_tables.py", StaleTableWarning,
                          stacklevel=2)
            return
        with np.load(self.path, allow_pickle=False) as z:
            self.arrays = {k: z[k] for k in z.files}
        self.provenance = json.loads(str(self.arrays.pop("provenance")))
        self.checked = {}

    def __contains__(self, name) -> bool:
        return f"{name}.coef" in self.arrays

    def get(self, model, name: str, n_sims: int, seed: int, level: float, tables):
        """The shipped table `name` as a :class:`~bvi_lib.analysis.identify.SyntheticLikelihood`, or None.

        Parameters
        ----------
        model : PassModel
            The model the table is for (the panel's, :func:`~bvi_lib.studies.drive_by.studies.base_model`).
        name : str
            :func:`table_name`.
        n_sims, seed : int
            What the caller would pass to ``synthetic_likelihood``; a table made with others is not used.
        level : float
            A table level (%) at which `tables` (``model.tables(level)``) were built: the check simulates there.

        Returns None (with a :class:`StaleTableWarning`) when the table is absent, made with other settings,
        or fails the check against the current code (module docstring).
        """
        if name not in self:
            return None
        prov = self.provenance
        if (int(n_sims), int(seed)) != (int(prov["n_sims"]), int(prov["seed"])):
            return None                                         # another table than the shipped one was asked for
        levels = self.arrays[f"{name}.levels"]
        if name not in self.checked:
            hit = np.flatnonzero(np.isclose(levels, float(level)))
            if hit.size == 0:
                raise ValueError(f"level must be one of the table levels {levels.tolist()} %, got {level!r}")
            li = int(hit[0])
            fresh = model.features(model.record(tables, first_pass_seed(seed, n_sims, li)))
            stored = self.arrays[f"{name}.check"][li]
            diff = float(np.max(np.abs(fresh - stored) / np.maximum(np.abs(stored), 1e-300))) \
                if fresh.shape == stored.shape else float("inf")
            self.checked[name] = diff <= CHECK_RTOL
            if not self.checked[name]:
                warnings.warn(f"the shipped drive-by likelihood table {name} ({self.path.name}, made at commit "
                              f"{prov.get('git_commit', '?')[:12]}) no longer matches the current model: its first "
                              f"pass at {levels[li]:g} % differs by {diff:.2g} (relative; allowed {CHECK_RTOL:g}). "
                              f"Not used: the panel computes it. Regenerate the shipped tables with "
                              f"python3 tools/make_drive_by_tables.py", StaleTableWarning, stacklevel=2)
        if not self.checked[name]:
            return None
        check = self.arrays[f"{name}.check"]
        settings = {**{k: v for k, v in prov.items() if k != "tables"}, "table": name,
                    "source": f"shipped ({self.path.name}); samples hold only the first simulation per level"}
        return SyntheticLikelihood(levels, check[:, None, :], self.arrays[f"{name}.coef"], self.arrays[f"{name}.cov"],
                                   int(n_sims), settings)
