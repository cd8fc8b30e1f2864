"""tools/mutate_njit.py, the mutation tool for the @njit kernels that mutmut skips: it finds the compiled
functions, its mutants are the documented ones and parse, a mutant is written only to a copy, the sample
is reproducible from its seed, and a failing unmutated copy stops the run.  No real mutation run here."""
import hashlib
import json
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import mutate_njit  # noqa: E402

NEWMARK = ROOT / mutate_njit.MODULE
TOY = '''
import numpy as np
from numba import njit


def plain(a, i):
    return a[i] + 1


@njit(cache=True)
def kernel(a, i, x):
    """a[i] + 1 here is a docstring, never mutated"""
    if x < 3 and not x == 0:
        a[i, 0] += 2.5 * -x
    return a[i, 1:]
'''


def test_it_finds_exactly_the_functions_numba_compiles():
    """Independent check: the module's attributes that are numba dispatchers (they carry ``py_func``)."""
    from bvi_lib.solve import newmark

    compiled = {name for name, obj in vars(newmark).items() if hasattr(obj, "py_func")}
    found = {fn.name for fn in mutate_njit.njit_functions(NEWMARK.read_text(encoding="utf-8"))}
    assert found == compiled and {"run_convoy", "run_iterative", "solve_in_place"} <= found
    assert "integrate_linear" not in found and "one_vehicle" not in found


def test_the_mutants_of_a_toy_kernel_are_the_documented_ones():
    """Every kind once, written out by hand; the plain function and the docstring are left alone."""
    got = [(s.kind, s.before, s.after) for s in mutate_njit.sites(TOY)]
    assert {s.kernel for s in mutate_njit.sites(TOY)} == {"kernel"}
    assert got == [                                   # source order; at one start, the shorter node first
        ("compare", "x < 3", "(x <= 3)"),
        ("boolop", "x < 3 and not x == 0", "(x < 3 or not x == 0)"),
        ("constant", "3", "(4)"),
        ("unary", "not x == 0", "(x == 0)"),
        ("compare", "x == 0", "(x != 0)"),
        ("constant", "0", "(1)"),
        ("index", "a[i, 0]", "(a[i + 1, 0])"),
        ("index", "a[i, 0]", "(a[i, 0 + 1])"),
        ("binop", "a[i, 0] += 2.5 * -x", "a[i, 0] -= 2.5 * -x"),
        ("constant", "0", "(1)"),
        ("constant", "2.5", "(5.0)"),
        ("binop", "2.5 * -x", "(2.5 / -x)"),
        ("unary", "-x", "(x)"),
        ("index", "a[i, 1:]", "(a[i + 1, 1:])"),         # the slice itself is not offset, its bound is a constant
        ("constant", "1", "(2)"),
    ]


def test_every_newmark_mutant_parses_and_changes_only_its_own_lines():
    src = NEWMARK.read_text(encoding="utf-8")
    lines = src.splitlines()
    spans = {fn.name: (fn.lineno, fn.end_lineno) for fn in mutate_njit.njit_functions(src)}
    every = mutate_njit.sites(src)
    assert len(every) > 500
    for s in every:
        new = mutate_njit.mutated_source(src, s).splitlines()      # parses (ast.parse inside)
        assert spans[s.kernel][0] < s.line <= s.end_line <= spans[s.kernel][1], s
        assert new[:s.line - 1] == lines[:s.line - 1], s
        assert new[len(new) - (len(lines) - s.end_line):] == lines[s.end_line:], s
        assert new != lines, s


def test_the_sample_is_reproducible_from_its_seed():
    every = mutate_njit.sites(NEWMARK.read_text(encoding="utf-8"))
    a, b = mutate_njit.sample(every, 2, 27), mutate_njit.sample(every, 2, 27)
    assert [s.name for s in a] == [s.name for s in b]
    assert [s.name for s in mutate_njit.sample(every, 2, 28)] != [s.name for s in a]
    per = {k: sum(s.kernel == k for s in every) for k in {s.kernel for s in every}}
    assert {k: sum(s.kernel == k for s in a) for k in per} == {k: min(2, n) for k, n in per.items()}


def test_a_planted_mutant_is_written_to_the_copy_only(tmp_path):
    digest = hashlib.sha256(NEWMARK.read_bytes()).hexdigest()
    (tmp_path / "bvi_lib" / "solve").mkdir(parents=True)
    shutil.copy2(NEWMARK, tmp_path / mutate_njit.MODULE)
    src = NEWMARK.read_text(encoding="utf-8")
    site = mutate_njit.sites(src)[0]
    written = mutate_njit.plant(tmp_path, mutate_njit.MODULE, src, site)
    assert written == tmp_path / mutate_njit.MODULE
    assert written.read_text(encoding="utf-8") == mutate_njit.mutated_source(src, site) != src
    with pytest.raises(ValueError, match="inside the repository"):
        mutate_njit.plant(ROOT, mutate_njit.MODULE, src, site)
    assert hashlib.sha256(NEWMARK.read_bytes()).hexdigest() == digest
    mutate_njit.plant(tmp_path, mutate_njit.MODULE, src, None)
    assert written.read_text(encoding="utf-8") == src


def test_a_failing_unmutated_copy_stops_the_run(tmp_path, monkeypatch, capsys):
    """The baseline runs first; when it fails, no mutant is planted and the exit status is 2."""
    calls = []

    def fake_run(work, tests, timeout):
        calls.append((work / mutate_njit.MODULE).read_text(encoding="utf-8"))
        return {"outcome": "killed", "rc": 1, "seconds": 0.0, "tail": ["1 failed"]}

    monkeypatch.setattr(mutate_njit, "run_tests", fake_run)
    assert mutate_njit.main(["--out", str(tmp_path), "--per-kernel", "1"]) == 2
    assert calls == [NEWMARK.read_text(encoding="utf-8")]
    record = json.loads((tmp_path / "njit-mutants.json").read_text(encoding="utf-8"))
    assert record["baseline"]["outcome"] == "killed" and record["results"] == [] and record["seed"] == 27
    assert "does not pass its tests" in capsys.readouterr().err


def test_the_table_counts_outcomes_per_kernel():
    rows = mutate_njit.table([{"kernel": "k", "kernel_sites": 9, "outcome": o} for o in ("killed", "survived", "killed")]
                             + [{"kernel": "j", "kernel_sites": 2, "outcome": "timeout"}])
    assert rows == [{"kernel": "k", "sites": 9, "sampled": 3, "killed": 2, "survived": 1, "timeout": 0},
                    {"kernel": "j", "sites": 2, "sampled": 1, "killed": 0, "survived": 0, "timeout": 1}]
