"""Comparison items: one thesis number against its reproduction.

A notebook emits each comparison with one call::

    bvi.compare("Table 2.2", "two-span, P = 3113 kN, mode 2, present study [Hz]",
                thesis=9.46, reproduced=f[1], tolerance=0.01)

The item is printed (fixed precision, so nbval can check it) and, when the
environment variable ``BVI_REPORT_FILE`` is set (``python3 -m bvi_lib
reproduce`` sets it per notebook), appended to that JSON-lines file.  The
reproduction command gathers those files into ``output/report.json`` and
``output/report.md``.

``tolerance`` is relative: ``within = |reproduced - thesis| <= tolerance |thesis|``.

The report's headline counts the items within and explains every remaining
miss in one sentence per group: an item's ``reason`` (one sentence shared
by the misses of one cause, given to :func:`compare`), or, without one, the
first clause of its ``note`` (:func:`miss_reason`).
"""
from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import numpy as np

from ..infra.cache import write_atomic
from ..infra.checks import check_int, check_number, check_real

#: Mode of report.json / report.md (readable by a server running as another user, as before).
REPORT_MODE = 0o644

REPORT_ENV = "BVI_REPORT_FILE"


def verdict(ok) -> str:
    """How the notebooks word a checked statement of the thesis: "holds" or "does NOT hold"."""
    if not isinstance(ok, (bool, np.bool_)):
        raise TypeError(f"ok must be a bool (the outcome of the check), got {type(ok).__name__}")
    return "holds" if ok else "does NOT hold"


def compare(source: str, item: str, thesis: float, reproduced: float,
            tolerance: float, note: str = "", quiet: bool = False, seeds=None, reason: str = "") -> dict:
    """Compare one thesis number with its reproduction and record it.

    Parameters
    ----------
    source : str
        Exactly the thesis label, e.g. ``"Table 2.2"``.
    item : str
        What the number is, with its unit.
    thesis, reproduced : float
    tolerance : float
        Relative tolerance (>= 0).
    note : str
        Why, where the item is not within tolerance (or any remark).
    quiet : bool
        Do not print.
    seeds : sequence of int, optional
        The random seeds behind a Monte Carlo number (recorded in the item).
    reason : str
        One sentence explaining why the item misses, shared by the misses of
        one cause: the report's headline groups the misses by it (recorded
        only when given).

    Returns
    -------
    dict with keys source, item, thesis, reproduced, tolerance, within,
    rel_error, note (and seeds, when given).
    """
    for name, v in (("source", source), ("item", item), ("note", note), ("reason", reason)):
        if not isinstance(v, str):
            raise TypeError(f"{name} must be a str, got {type(v).__name__} {v!r:.40}")
    thesis = check_real("thesis", thesis)
    tolerance = check_number("tolerance (relative)", tolerance, positive=False)
    try:
        reproduced = float(reproduced)
    except (TypeError, ValueError):
        raise TypeError(f"reproduced must be a number, got {type(reproduced).__name__} {reproduced!r:.40}") from None
    within, rel = _within(thesis, reproduced, tolerance)
    entry = {"source": source, "item": item, "thesis": thesis, "reproduced": reproduced,
             "tolerance": tolerance, "within": bool(within), "rel_error": rel, "note": note}
    if seeds is not None:
        entry["seeds"] = [check_int("seeds[]", s, 0) for s in seeds]
    if reason:
        entry["reason"] = reason
    _append_item(entry)
    if not quiet:
        flag = "ok " if within else "OFF"
        print(f"[{flag}] {source} | {item}: thesis {thesis:.6g}, reproduced {reproduced:.6g} "
              f"(tol {100 * tolerance:.3g} %)" + (f" -- {note}" if note and not within else ""))
    return entry


def _within(thesis: float, reproduced: float, tolerance: float) -> tuple:
    """(``|reproduced - thesis| <= tolerance |thesis|``, the relative error); a non-finite
    reproduction is never within (error inf); against a thesis 0 the error is 0 or inf."""
    if not math.isfinite(reproduced):
        return False, math.inf
    diff = abs(reproduced - thesis)
    rel = diff / abs(thesis) if thesis != 0 else (0.0 if diff == 0 else math.inf)
    return diff <= tolerance * abs(thesis), rel


def _append_item(entry: dict) -> None:
    """Append `entry` as one JSON line to the file ``BVI_REPORT_FILE`` names (if set)."""
    path = os.environ.get(REPORT_ENV)
    if not path:
        return
    try:
        # Not write_atomic: several notebook kernels append to one items file, and one
        # O_APPEND write of one line is atomic, a rewrite-and-rename would lose items.
        with open(path, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(entry) + "\n")
    except OSError as exc:
        raise type(exc)(exc.errno, f"{REPORT_ENV}={path!r}: cannot append the report item "
                                   f"({exc.strerror}); unset it or name a writable file") from exc


#: Sources that name a thesis number ("Table 2.2", "Fig. 3.6", "Eq. (2.21)", "Section 2.5"); other
#: sources (e.g. "Identification") are checks beyond the thesis, counted apart in the headline.
THESIS_SOURCE = re.compile(r"^(Table|Fig\.|Eq\.|Section) ")


def miss_reason(item: dict) -> str:
    """The one-sentence explanation of a missed item: its ``reason``, else the
    first clause of its ``note`` (up to the first ``;``, or ``. `` before a
    capital letter, outside brackets), else ``"no reason recorded"``."""
    if item.get("reason"):
        return item["reason"]
    note, depth = item.get("note", ""), 0
    for i, ch in enumerate(note):
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        end = ch == "." and note[i + 1:i + 2] == " " and note[i + 2:i + 3].isupper()
        if depth == 0 and (ch == ";" or end):
            return note[:i].strip()
    return note.strip().rstrip(".") or "no reason recorded"


def headline(items: list) -> list:
    """The report's first lines: ``x/N within`` over the thesis's numbers
    (:data:`THESIS_SOURCE`; other checks counted apart) and each remaining
    miss's reason, grouped by source and reason (markdown lines)."""
    thesis = [it for it in items if THESIS_SOURCE.match(it["source"])]
    other = [it for it in items if not THESIS_SOURCE.match(it["source"])]
    n_in = sum(it["within"] for it in thesis)
    lines = [f"**{n_in}/{len(thesis)} within** ({n_in} of {len(thesis)} thesis numbers reproduced within tolerance)."]
    if other:
        k = sum(it["within"] for it in other)
        lines[0] += (f" Checks beyond the thesis ({', '.join(dict.fromkeys(it['source'] for it in other))}): "
                     f"{k}/{len(other)} within.")
    lines.append("")
    groups = {}
    for it in items:
        if not it["within"]:
            groups.setdefault((it["source"], miss_reason(it)), []).append(it)
    if groups:
        n_miss = sum(len(g) for g in groups.values())
        lines += [f"The {n_miss} misses, each explained:", ""]
        for (source, why), its in groups.items():
            lines.append(f"- {source}, {len(its)} {'cell' if len(its) == 1 else 'cells'}: {why}.")
        lines.append("")
    return lines


def write_report(items: list, out_dir) -> tuple:
    """Write ``report.json`` and ``report.md`` into `out_dir`; return the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    jpath, mpath = out / "report.json", out / "report.md"
    kept = "the previous report, if any, is unchanged; free space or choose another --output"
    write_atomic(jpath, lambda fh: fh.write(json.dumps({"items": items}, indent=1).encode("utf-8")),
                 kept=kept, mode=REPORT_MODE)
    lines = ["# Reproduction report", "", *headline(items)]
    by_source = {}
    for it in items:
        by_source.setdefault(it["source"], []).append(it)
    for source, its in by_source.items():
        k = sum(i["within"] for i in its)
        lines += [f"## {source} ({k}/{len(its)} within)", "",
                  "| item | thesis | reproduced | rel. error | tol. | within | note |",
                  "|---|---:|---:|---:|---:|:---:|---|"]
        for i in its:
            lines.append(f"| {i['item']} | {i['thesis']:.6g} | {i['reproduced']:.6g} | "
                         f"{100 * i.get('rel_error', float('nan')):.3g} % | {100 * i['tolerance']:.3g} % | "
                         f"{'yes' if i['within'] else '**no**'} | {i['note']} |")
        lines.append("")
    write_atomic(mpath, lambda fh: fh.write("\n".join(lines).encode("utf-8")), kept=kept, mode=REPORT_MODE)
    return jpath, mpath
