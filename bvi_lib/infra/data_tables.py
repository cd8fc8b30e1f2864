"""Thesis tables shipped in ``data/`` as CSV (provenance in each file's
``#`` header lines and in data/README.md)."""
from __future__ import annotations

import csv
from pathlib import Path

DATA_DIR = Path(__file__).resolve().parents[2] / "data"


def _convert(v: str):
    try:
        f = float(v)
    except ValueError:
        return v
    return int(f) if f.is_integer() and "." not in v else f


def read_table(name: str) -> list:
    """Rows of ``data/<name>.csv`` as dicts (numbers converted).

    Parameters
    ----------
    name : str
        File stem, e.g. ``"table_2_2_frequencies"``.
    """
    if not isinstance(name, str) or "/" in name or "\\" in name:
        raise TypeError(f"name must be a table's file stem (a str without '/'), got {name!r}")
    path = DATA_DIR / f"{name}.csv"
    if not path.exists():
        known = sorted(p.stem for p in DATA_DIR.glob("*.csv"))
        raise ValueError(f"unknown table {name!r}; known: {known}")
    with open(path, encoding="utf-8") as fh:
        lines = [ln for ln in fh if not ln.startswith("#")]
    return [{k: _convert(v) for k, v in row.items()} for row in csv.DictReader(lines)]

