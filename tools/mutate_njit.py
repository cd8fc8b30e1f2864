"""Mutation testing of the numba kernels (``@njit`` functions), which mutmut skips (issue 21.6).

mutmut 3 never mutates decorated functions (its trampolines would not compile), so
``tools/mutate.py newmark`` measures the Python wrappers only.  This script plants the mutants
itself, in the bodies of the ``@njit`` functions of one module, one at a time, in a temporary
copy of the project (never the repository), and runs a targeted test set against each with a
fresh numba cache (``NUMBA_CACHE_DIR`` per mutant: the kernels are recompiled, never loaded from
an earlier mutant's cache) and a timeout per mutant.

    python3 tools/mutate_njit.py --list                      # the kernels and their mutation sites
    python3 tools/mutate_njit.py --per-kernel 3 --seed 27    # a seeded sample, 3 sites per kernel
    python3 tools/mutate_njit.py --show run_convoy:12        # the diff of one site

Mutation kinds (the sites are every place in an ``@njit`` body where one applies):

- ``binop``: ``+`` <-> ``-``, ``*`` <-> ``/``, ``**`` -> ``*`` (also in ``+=`` and the like);
- ``compare``: ``<`` <-> ``<=``, ``>`` <-> ``>=``, ``==`` <-> ``!=``; ``boolop``: ``and`` <-> ``or``;
- ``constant``: an int ``c`` -> ``c + 1``, a float ``0.0`` -> ``1.0``, another float ``c`` -> ``2 c``;
- ``index``: one index of a subscript ``a[i]`` -> ``a[i + 1]`` (slices are left alone);
- ``unary``: ``-x`` -> ``x``, ``not x`` -> ``x``.

The sample is drawn per kernel with ``random.Random(seed)`` (``--per-kernel`` sites from each,
all of them when it has fewer) and recorded with the results in ``<out>/njit-mutants.json``.
The unmutated copy runs first: if its tests fail or time out, the run says so and stops (a
mutant "killed" by tests that fail anyway would count for nothing).

Outcomes: ``killed`` (a test failed, or the mutant did not compile), ``survived`` (every test
passed), ``timeout`` (the tests did not finish within ``--timeout`` s: counted apart, as mutmut
does).  CPU heavy: run it under ``nice -n 19``; one mutant at a time.
"""
from __future__ import annotations

import argparse
import ast
import copy
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutate import ROOT, copy_project, _stop_on_sigterm  # noqa: E402

#: The default module and the tests that exercise its kernels (the quick tier of each).
MODULE = "bvi_lib/solve/newmark.py"
TESTS = ["tests/test_newmark.py"]

_BINOP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult, ast.Pow: ast.Mult}
_CMP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt, ast.Eq: ast.NotEq, ast.NotEq: ast.Eq}
_SYMBOL = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**", ast.Lt: "<", ast.LtE: "<=",
           ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==", ast.NotEq: "!=", ast.And: "and", ast.Or: "or"}


@dataclass(frozen=True)
class Site:
    """One mutant: where (function, 1-based line, byte columns of the replaced node) and what."""

    kernel: str
    number: int          # the site's number within its kernel (stable for a given source)
    kind: str
    line: int
    col: int
    end_line: int
    end_col: int
    before: str          # the node's source
    after: str           # its replacement

    @property
    def name(self) -> str:
        return f"{self.kernel}:{self.number}"


def _is_njit(dec: ast.expr) -> bool:
    f = dec.func if isinstance(dec, ast.Call) else dec
    return (isinstance(f, ast.Name) and f.id == "njit") or (isinstance(f, ast.Attribute) and f.attr == "njit")


def njit_functions(source: str) -> list:
    """The top-level functions of `source` decorated with ``njit`` (``@njit`` or ``@njit(...)``)."""
    return [node for node in ast.parse(source).body
            if isinstance(node, ast.FunctionDef) and any(_is_njit(d) for d in node.decorator_list)]


def _variants(node: ast.AST):
    """``(kind, mutated copy of node)`` for every mutation of `node` itself (not of its children)."""
    if isinstance(node, (ast.BinOp, ast.AugAssign)) and type(node.op) in _BINOP:
        new = copy.deepcopy(node)
        new.op = _BINOP[type(node.op)]()
        yield "binop", new
    elif isinstance(node, ast.Compare):
        for i, op in enumerate(node.ops):
            if type(op) in _CMP:
                new = copy.deepcopy(node)
                new.ops[i] = _CMP[type(op)]()
                yield "compare", new
    elif isinstance(node, ast.BoolOp):
        new = copy.deepcopy(node)
        new.op = ast.Or() if isinstance(node.op, ast.And) else ast.And()
        yield "boolop", new
    elif isinstance(node, ast.Constant) and type(node.value) in (int, float):
        c = node.value
        yield "constant", ast.Constant(c + 1 if isinstance(c, int) else (1.0 if c == 0.0 else 2.0 * c))
    elif isinstance(node, ast.Subscript):
        parts = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
        for i, part in enumerate(parts):
            if isinstance(part, ast.Slice):
                continue
            new = copy.deepcopy(node)
            bumped = ast.BinOp(copy.deepcopy(part), ast.Add(), ast.Constant(1))
            if isinstance(new.slice, ast.Tuple):
                new.slice.elts[i] = bumped
            else:
                new.slice = bumped
            yield "index", new
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.Not)):
        yield "unary", copy.deepcopy(node.operand)


def sites(source: str) -> list:
    """Every mutation site inside the bodies of the ``@njit`` functions of `source`, in source order
    (numbered per kernel).  Docstrings and decorators are not mutated."""
    lines = source.encode("utf-8").splitlines(keepends=True)
    out = []
    for fn in njit_functions(source):
        body = fn.body[1:] if (fn.body and isinstance(fn.body[0], ast.Expr)
                               and isinstance(fn.body[0].value, ast.Constant)
                               and isinstance(fn.body[0].value.value, str)) else fn.body
        found = []
        for stmt in body:
            for node in ast.walk(stmt):
                for kind, new in _variants(node):
                    found.append((node.lineno, node.col_offset, node.end_lineno, node.end_col_offset, kind, node, new))
        found.sort(key=lambda t: t[:4])
        for number, (l0, c0, l1, c1, kind, node, new) in enumerate(found):
            before = _span(lines, l0, c0, l1, c1).decode("utf-8")
            after = ast.unparse(new)
            if not isinstance(node, ast.stmt):
                after = f"({after})"
            out.append(Site(fn.name, number, kind, l0, c0, l1, c1, before, after))
    return out


def _span(lines: list, l0: int, c0: int, l1: int, c1: int) -> bytes:
    if l0 == l1:
        return lines[l0 - 1][c0:c1]
    return lines[l0 - 1][c0:] + b"".join(lines[l0:l1 - 1]) + lines[l1 - 1][:c1]


def mutated_source(source: str, site: Site) -> str:
    """`source` with `site` planted (the node's span replaced by its mutated text); it must parse."""
    lines = source.encode("utf-8").splitlines(keepends=True)
    head = b"".join(lines[:site.line - 1]) + lines[site.line - 1][:site.col]
    tail = lines[site.end_line - 1][site.end_col:] + b"".join(lines[site.end_line:])
    text = (head + site.after.encode("utf-8") + tail).decode("utf-8")
    ast.parse(text)
    return text


def sample(all_sites: list, per_kernel: int, seed: int) -> list:
    """`per_kernel` sites of every kernel (all of them when it has fewer), drawn with
    ``random.Random(seed)``; kernels in source order, each one's sites in source order."""
    rng = random.Random(seed)
    kernels = list(dict.fromkeys(s.kernel for s in all_sites))
    picked = []
    for k in kernels:
        own = [s for s in all_sites if s.kernel == k]
        picked += sorted(rng.sample(own, min(per_kernel, len(own))), key=lambda s: s.number)
    return picked


def plant(copy_root: Path, module: str, source: str, site: Site | None) -> Path:
    """Write `source` (with `site` planted, if given) to ``copy_root/module``, which must be a copy
    outside the repository.  Returns the path written."""
    copy_root = Path(copy_root).resolve()
    if copy_root == ROOT or ROOT in copy_root.parents:
        raise ValueError(f"{copy_root} lies inside the repository {ROOT}: mutants are planted in copies only")
    path = copy_root / module
    path.write_text(source if site is None else mutated_source(source, site), encoding="utf-8")
    return path


def run_tests(work: Path, tests: list, timeout: float) -> dict:
    """The tests in the copy `work` with a fresh numba cache; ``{outcome, rc, seconds, tail}``."""
    cache = tempfile.mkdtemp(prefix="numba-", dir=work)
    env = dict(os.environ, BVI_QUIET="1", BVI_DASK_SCHEDULER="serial", PYTHONPATH=str(work),
               NUMBA_CACHE_DIR=cache, PYTHONDONTWRITEBYTECODE="1")
    env.pop("CI", None)
    env.pop("NUMBA_DISABLE_JIT", None)
    cmd = [sys.executable, "-m", "pytest", *tests, "-x", "-q", "-p", "no:randomly", "-m", "not slow"]
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        outcome = "survived" if proc.returncode == 0 else "killed"
    except subprocess.TimeoutExpired:
        outcome = "timeout"
        out = ""
    finally:                                   # also on Ctrl-C / SIGTERM: never leave pytest running
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate(timeout=30)
    lines = [ln for ln in (out or "").splitlines() if ln.strip()]
    return {"outcome": outcome, "rc": proc.returncode, "seconds": round(time.monotonic() - t0, 1),
            "tail": lines[-3:]}


def table(results: list) -> list:
    """Rows ``kernel, sites, sampled, killed, survived, timeout`` (the ``sites`` count comes with each result)."""
    rows = {}
    for r in results:
        row = rows.setdefault(r["kernel"], {"kernel": r["kernel"], "sites": r["kernel_sites"], "sampled": 0,
                                            "killed": 0, "survived": 0, "timeout": 0})
        row["sampled"] += 1
        row[r["outcome"]] += 1
    return list(rows.values())


def main(argv=None) -> int:
    signal.signal(signal.SIGTERM, _stop_on_sigterm)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--module", default=MODULE, help=f"source file below the repository (default {MODULE})")
    ap.add_argument("--tests", nargs="*", default=TESTS, help=f"tests run against each mutant (default {TESTS})")
    ap.add_argument("--per-kernel", type=int, default=3, help="sites sampled from every kernel (default 3)")
    ap.add_argument("--seed", type=int, default=27, help="seed of the sample (default 27; recorded)")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per mutant's tests (default 600)")
    ap.add_argument("--out", default=None, help="folder for njit-mutants.json (default: a temporary one)")
    ap.add_argument("--list", action="store_true", help="list the kernels and their number of sites, run nothing")
    ap.add_argument("--show", nargs="*", help="print the named sites (kernel:number), run nothing")
    args = ap.parse_args(argv)
    source = (ROOT / args.module).read_text(encoding="utf-8")
    every = sites(source)
    if args.list:
        for k in dict.fromkeys(s.kernel for s in every):
            kinds = [s.kind for s in every if s.kernel == k]
            print(f"{k:<16} {len(kinds):4d} sites  " + ", ".join(f"{n} {kinds.count(n)}" for n in sorted(set(kinds))))
        print(f"{len(every)} sites in {len(set(s.kernel for s in every))} @njit functions of {args.module}")
        return 0
    if args.show is not None:
        by_name = {s.name: s for s in every}
        for name in args.show:
            s = by_name[name]
            print(f"{s.name} ({s.kind}, line {s.line}): {s.before}  ->  {s.after}")
        return 0
    if args.per_kernel < 1 or not args.timeout > 0:
        ap.error("--per-kernel must be >= 1 and --timeout > 0 s")
    out = Path(args.out or tempfile.mkdtemp(prefix="bvi-njit-mut-")).resolve()
    if out == ROOT or ROOT in out.parents:
        ap.error(f"--out must lie outside the repository {ROOT}")
    out.mkdir(parents=True, exist_ok=True)
    picked = sample(every, args.per_kernel, args.seed)
    n_sites = {k: sum(s.kernel == k for s in every) for k in set(s.kernel for s in every)}
    record = {"module": args.module, "tests": args.tests, "seed": args.seed, "per_kernel": args.per_kernel,
              "timeout": args.timeout, "sites": len(every), "sample": [s.name for s in picked],
              "baseline": None, "results": []}
    report = out / "njit-mutants.json"

    def save():
        report.write_text(json.dumps(record, indent=1), encoding="utf-8")

    with tempfile.TemporaryDirectory(prefix="bvi-njit-copy-") as tmp:
        work = Path(tmp)
        (work / "pyproject.toml").write_text(copy_project(work), encoding="utf-8")
        record["baseline"] = run_tests(work, args.tests, args.timeout)
        save()
        print(f"baseline (unmutated copy): {record['baseline']['outcome']} in {record['baseline']['seconds']} s",
              flush=True)
        if record["baseline"]["outcome"] != "survived":
            print("the unmutated copy does not pass its tests (" + " / ".join(record["baseline"]["tail"])
                  + "): no mutant run", file=sys.stderr)
            return 2
        for i, s in enumerate(picked, 1):
            plant(work, args.module, source, s)
            r = dict(asdict(s), name=s.name, kernel_sites=n_sites[s.kernel], **run_tests(work, args.tests, args.timeout))
            record["results"].append(r)
            save()
            print(f"[{i}/{len(picked)}] {s.name:<20} {r['outcome']:<8} {r['seconds']:6.1f} s  "
                  f"{s.kind}: {s.before} -> {s.after}", flush=True)
        plant(work, args.module, source, None)
    for row in table(record["results"]):
        print("| " + " | ".join(str(v) for v in row.values()) + " |")
    print(f"results: {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
