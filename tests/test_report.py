"""Comparison items and the report files."""
import json

import numpy as np

import pytest

import bvi_lib as bvi
from bvi_lib.app.report import REPORT_ENV, write_report


def test_within_is_relative(capsys):
    assert bvi.compare("Table 2.2", "x [Hz]", 10.0, 10.09, 0.01)["within"]
    assert not bvi.compare("Table 2.2", "x [Hz]", 10.0, 10.11, 0.01)["within"]
    assert not bvi.compare("Table 2.2", "x [Hz]", 10.0, float("nan"), 0.01)["within"]
    assert "[OFF]" in capsys.readouterr().out


def test_rejects_bad_tolerance():
    with pytest.raises(ValueError, match="tolerance"):
        bvi.compare("T", "x", 1.0, 1.0, -0.1)


def test_items_written_to_env_file(tmp_path, monkeypatch):
    f = tmp_path / "items.jsonl"
    monkeypatch.setenv(REPORT_ENV, str(f))
    bvi.compare("Table 4.1", "a", 1.0, 1.0, 0.0, quiet=True)
    bvi.compare("Table 4.1", "b", 1.0, 2.0, 0.1, note="why", quiet=True)
    items = [json.loads(line) for line in f.read_text().splitlines()]
    assert [i["item"] for i in items] == ["a", "b"]
    assert set(items[0]) >= {"source", "item", "thesis", "reproduced", "tolerance", "within", "note"}
    j, m = write_report(items, tmp_path / "out")
    assert json.loads(j.read_text())["items"][1]["note"] == "why"
    assert "1 of 2" in m.read_text()


def test_verdict_words_and_refuses_non_bools():
    assert bvi.verdict(True) == "holds" and bvi.verdict(np.bool_(False)) == "does NOT hold"
    with pytest.raises(TypeError, match="bool"):
        bvi.verdict(1)


def test_headline_explains_every_miss_once_per_reason(tmp_path):
    """Misses are grouped by source and reason: an explicit reason, else the note's
    first clause outside brackets, else 'no reason recorded'."""
    items = [bvi.compare("Table 4.3", "a", 1.0, 1.0, 0.0, quiet=True),
             bvi.compare("Table 4.3", "b", 1.0, 2.0, 0.1, quiet=True, note="cell note b", reason="the road moves it"),
             bvi.compare("Table 4.3", "c", 1.0, 2.0, 0.1, quiet=True, note="cell note c", reason="the road moves it"),
             bvi.compare("Table 2.2", "d", 1.0, 2.0, 0.1, quiet=True, note="another beam (EI 2.7 %; m); more detail"),
             bvi.compare("Table 2.2", "e", 1.0, 2.0, 0.1, quiet=True),
             bvi.compare("Table 2.2", "f", 1.0, 2.0, 0.1, quiet=True, note="Ref. [19]'s beam. Other detail"),
             bvi.compare("Identification", "g", 1.0, 1.0, 0.1, quiet=True)]
    assert "reason" not in items[0] and items[1]["reason"] == "the road moves it"
    from bvi_lib.app.report import headline, miss_reason
    assert miss_reason(items[3]) == "another beam (EI 2.7 %; m)"
    assert miss_reason(items[4]) == "no reason recorded"
    assert miss_reason(items[5]) == "Ref. [19]'s beam"               # "Ref." does not end the sentence
    lines = headline(items)
    assert lines[0].startswith("**1/6 within**")                      # thesis numbers only
    assert "Checks beyond the thesis (Identification): 1/1 within." in lines[0]
    assert "- Table 4.3, 2 cells: the road moves it." in lines
    assert "- Table 2.2, 1 cell: another beam (EI 2.7 %; m)." in lines
    _, m = write_report(items, tmp_path)
    assert "1 of 6" in m.read_text() and "5 misses, each explained" in m.read_text()
    with pytest.raises(TypeError, match="reason"):
        bvi.compare("T", "x", 1.0, 1.0, 0.1, reason=3)
