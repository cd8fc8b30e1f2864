"""The drive-by panel's shipped likelihood tables (data/drive_by/panel_likelihoods.npz, bvi_lib.studies.drive_by.panel_tables).

Checked against an independent fresh computation: the slow test recomputes one shipped table with
``identify.synthetic_likelihood`` (the panel's seeds and n_sims, an empty cache) and compares the fitted mean and
covariance.  The staleness check must refuse a table whose numbers the current code does not reproduce (a
tampered copy of the file in tmp_path stands in for a changed model) -- loudly, with a StaleTableWarning -- and the
panel must then build the table itself and say so.
"""
import json
import shutil
import warnings

import numpy as np
import pytest

from bvi_lib.studies.drive_by import panel, panel_tables
from bvi_lib.studies.drive_by.studies import HYPOTHESES, base_model
from bvi_lib.analysis.identify import synthetic_likelihood

NAMES = [panel_tables.table_name(h, v, c) for h in HYPOTHESES for v in panel.SPEEDS for c in panel.CLASSES]


def test_shipped_file_is_small_complete_and_has_provenance():
    path = panel_tables.TABLES_PATH
    assert path.is_file(), f"{path} missing: python3 tools/make_drive_by_tables.py"
    assert path.stat().st_size < 2e6, "shipped tables must stay small (a few MB at most)"
    store = panel_tables.ShippedTables()
    assert all(n in store for n in NAMES), [n for n in NAMES if n not in store]
    prov = store.provenance
    assert (prov["n_sims"], prov["seed"]) == (panel.N_SIMS, panel.SEED)
    for key in ("git_commit", "code_fingerprint", "numpy", "numba", "machine", "date_utc", "made_by", "seed_scheme"):
        assert prov.get(key), key


def test_shipped_table_passes_its_check_and_is_refused_when_the_numbers_change(tmp_path):
    """The check simulates the table's first pass with the current code: the shipped file passes; a copy whose
    check row is changed by 1e-4 (relative) -- what a changed model looks like -- is refused with a warning."""
    name, level = panel_tables.table_name("effective", 30.0, "A"), 70.0
    model = base_model("effective", speed=30.0, road_class="A")
    tables = model.tables(level)
    lik = panel_tables.ShippedTables().get(model, name, panel.N_SIMS, panel.SEED, level, tables)
    assert lik is not None and lik.coef.shape[1] == lik.cov.shape[0]
    with np.load(panel_tables.TABLES_PATH) as z:
        arrays = {k: z[k] for k in z.files}
    arrays[f"{name}.check"] = arrays[f"{name}.check"] * (1 + 1e-4)
    bad = tmp_path / "stale.npz"
    np.savez(bad, **arrays)
    with pytest.warns(panel_tables.StaleTableWarning, match="no longer matches"):
        assert panel_tables.ShippedTables(bad).get(model, name, panel.N_SIMS, panel.SEED, level, tables) is None
    # other settings than the shipped ones: not used, silently (the caller builds its own)
    assert panel_tables.ShippedTables().get(model, name, 16, panel.SEED, level, tables) is None
    with pytest.warns(panel_tables.StaleTableWarning, match="no shipped"):
        panel_tables.ShippedTables(tmp_path / "absent.npz")


@pytest.mark.slow
def test_a_shipped_table_equals_a_fresh_computation(tmp_path):
    """Independent recomputation: synthetic_likelihood with the panel's seed and n_sims in an empty cache gives the
    shipped mean polynomial and covariance (same seeds, same code: equal to rounding)."""
    name = panel_tables.table_name("geometric", 30.0, "B")
    store = panel_tables.ShippedTables()
    fresh = synthetic_likelihood(base_model("geometric", speed=30.0, road_class="B"), n_sims=panel.N_SIMS,
                                 seed=panel.SEED, cache_dir=tmp_path)
    np.testing.assert_allclose(store.arrays[f"{name}.coef"], fresh.coef, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(store.arrays[f"{name}.cov"], fresh.cov, rtol=1e-8, atol=1e-14)
    np.testing.assert_allclose(store.arrays[f"{name}.check"], fresh.samples[:, 0, :], rtol=1e-9)


def test_panel_builds_and_announces_a_table_it_cannot_take_from_the_file(tmp_path, capsys):
    """n_sims other than the shipped: the panel builds its tables and says which, with the pass count."""
    p = panel.identification_panel(tmp_path, n_sims=16)
    p.data(speed=30.0, passes=1)
    err = capsys.readouterr().err
    assert "likelihood table of the effective hypothesis at 30 m/s, class A" in err and "240 passes" in err
    assert "ready in" in err


def test_panel_without_prefetch_opens_with_its_default_state_only():
    """Panel(prefetch=False) (the drive-by panel: seconds per state) computes one state at its first render;
    the default prefetch computes the default and both ends of every control."""
    from bvi_lib.infra.panels import Control, Panel, View

    class Lines(View):
        def setup(self, fig):
            self.ax = fig.subplots()
            self.line, = self.ax.plot([], [])

        def update(self, data, values, previous):
            self.line.set_data([0, 1], [0, data])

    for prefetch, expected in ((False, 1), (True, 3)):
        calls = []
        p = Panel(lambda a: calls.append(a) or float(a), Lines(), [Control.slider("a", "a", 1, 0, 2, 1)],
                  prefetch=prefetch)
        p.render()
        assert len(calls) == expected, (prefetch, calls)
