"""Plant surviving mutants one at a time in a temporary copy and run chosen tests against each.

After a mutation run (``tools/mutate.py``) new tests are written for its survivors; this checks
each new test on the mutants it should kill, without another mutmut run: every survivor's diff
(from ``<out>/<module>.survivors.txt``) is applied to the module in a fresh copy of the project
(never the repository), and the tests run there with a timeout.

    python3 tools/plant_survivors.py likelihood /tmp/out/likelihood.survivors.txt tests/test_likelihood.py
    python3 tools/plant_survivors.py modal FILE tests/test_modal.py --only _sign_fix__mutmut_11

A survivor whose removed lines no longer occur exactly once in the module (the code changed since
the run) is reported as ``not planted``.  Output: one line per mutant, ``caught`` (the tests failed),
``NOT caught`` or ``timeout``.
"""
from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutate import PATH, ROOT, copy_project, _stop_on_sigterm  # noqa: E402


def parse_survivors(text: str) -> list:
    """``[(name, removed text, added text)]`` from a survivors file (``# name`` then a unified diff)."""
    out = []
    for block in re.split(r"^# ", text, flags=re.M)[1:]:
        name, _, body = block.partition("\n")
        minus, plus = [], []
        for line in body.splitlines():
            if line.startswith(("---", "+++")):
                continue
            if line.startswith("-"):
                minus.append(line[1:])
            elif line.startswith("+"):
                plus.append(line[1:])
        if minus or plus:
            out.append((name.strip(), "\n".join(minus), "\n".join(plus)))
    return out


def plant(source: str, removed: str, added: str) -> str | None:
    """`source` with the mutant's lines swapped in, or None when the removed lines are not found exactly
    once.  The diff's lines are dedented to the function; they are matched with any indentation."""
    lines = removed.splitlines()
    pattern = r"\n".join(r"([ \t]*)" + re.escape(ln.strip()) for ln in lines)
    hits = list(re.finditer(r"(?m)^" + pattern + r"[ \t]*$", source))
    if len(hits) != 1:
        return None
    m = hits[0]
    indent = m.group(1)
    base = len(lines[0]) - len(lines[0].lstrip())
    new = "\n".join(indent + ln[base:] if ln.strip() else ln for ln in added.splitlines())
    return source[:m.start()] + new + source[m.end():]


def run(work: Path, tests: list, timeout: float) -> str:
    env = dict(os.environ, BVI_QUIET="1", BVI_DASK_SCHEDULER="serial", PYTHONPATH=str(work),
               PYTHONDONTWRITEBYTECODE="1")
    env.pop("CI", None)
    proc = subprocess.Popen([sys.executable, "-m", "pytest", *tests, "-x", "-q", "-p", "no:randomly"], cwd=work,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        rc = proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
    return "NOT caught" if rc == 0 else "caught"


def main(argv=None) -> int:
    signal.signal(signal.SIGTERM, _stop_on_sigterm)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("module", choices=sorted(PATH))
    ap.add_argument("survivors", help="a <module>.survivors.txt written by tools/mutate.py")
    ap.add_argument("tests", nargs="+")
    ap.add_argument("--only", nargs="*", help="names (or name endings) of the mutants to plant")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per mutant (default 600)")
    args = ap.parse_args(argv)
    rel = Path("bvi_lib") / f"{PATH[args.module]}.py"
    mutants = parse_survivors(Path(args.survivors).read_text(encoding="utf-8"))
    if args.only:
        mutants = [m for m in mutants if any(m[0].endswith(o) for o in args.only)]
    with tempfile.TemporaryDirectory(prefix="bvi-plant-") as tmp:
        work = Path(tmp)
        (work / "pyproject.toml").write_text(copy_project(work), encoding="utf-8")
        source = (ROOT / rel).read_text(encoding="utf-8")
        if run(work, args.tests, args.timeout) != "NOT caught":
            print("the unmutated copy does not pass these tests: nothing planted", file=sys.stderr)
            return 2
        counts = {}
        for name, removed, added in mutants:
            text = plant(source, removed, added)
            if text is None:
                outcome = "not planted"
            else:
                (work / rel).write_text(text, encoding="utf-8")
                outcome = run(work, args.tests, args.timeout)
                (work / rel).write_text(source, encoding="utf-8")
            counts[outcome] = counts.get(outcome, 0) + 1
            print(f"{name}: {outcome}", flush=True)
    print(", ".join(f"{v} {k}" for k, v in sorted(counts.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
