"""Thesis frequency tables reproduced cell by cell (Tables 2.2, 3.1, 4.1).

Tolerances (bvi_lib.studies.thesis): exact/Abaqus columns against the converged FE
reference within 0.1 %; the thesis's Ritz columns against the thesis's Ritz
basis within 1 % (modes 1-6) / 3 % (modes 7-10).  Cells that cannot be
matched are listed explicitly, each with the evidence in its note, so a
regression anywhere else fails.
"""
import pytest

from bvi_lib import thesis

EXPECTED_OFF = {
    "Table 2.2": {("Ref. [19]", m) for m in range(1, 11)},
    "Table 3.1": set(),          # Nlgeom on: matched with the fitted axial restraint (THESIS_NLGEOM_FACTOR, a fit)
    "Table 4.1": set(),
}


def _key(name, r):
    if name == "Table 3.1" and r["column"] == "Abaqus":
        return (f"Abaqus {r['settlement_pct_L']} {r['nlgeom']}", r["mode"])
    return (r["column"] if "column" in r else r["rigidity"], r["mode"])


@pytest.mark.parametrize("name, n_cells", [("Table 2.2", 90), ("Table 3.1", 60), ("Table 4.1", 80)])
@pytest.mark.slow
def test_frequency_table_cell_by_cell(name, n_cells):
    rows = thesis.frequency_table(name)
    assert len(rows) == n_cells
    off = {_key(name, r) for r in rows if not r["within"]}
    assert off == EXPECTED_OFF[name]
    for r in rows:
        assert r["within"] or r["note"], "every cell outside tolerance must carry its evidence"


@pytest.mark.slow
def test_ritz_basis_reproduces_thesis_columns_closely():
    """Stronger than the acceptance tolerance: with the recorded basis sizes
    the thesis's Ritz columns are matched within 0.1 % (evidence that the
    basis is the thesis's)."""
    for name in ("Table 2.2", "Table 3.1", "Table 4.1"):
        for r in thesis.frequency_table(name):
            if r["method"] == "ritz":
                assert r["reproduced"] == pytest.approx(r["f_hz"], rel=1e-3), thesis.describe(r, name)


def test_nlgeom_columns_follow_membrane_tension_trend():
    """Nlgeom on: the reproduced (membrane-tension) frequencies rise with the
    settlement like Abaqus's, quadratically (0.1 % -> 0.2 % of L: 4x shift)."""
    rows = [r for r in thesis.frequency_table("Table 3.1") if r["column"] == "Abaqus" and r["mode"] == 1]
    f = {(r["settlement_pct_L"], r["nlgeom"]): r["reproduced"] for r in rows}
    d1, d2 = f[(0.1, "on")] - f[(0.1, "off")], f[(0.2, "on")] - f[(0.2, "off")]
    assert d1 > 0 and d2 / d1 == pytest.approx(4.0, rel=0.01)


def test_unknown_table():
    with pytest.raises(ValueError, match="unknown frequency table"):
        thesis.frequency_table("Table 9.9")
