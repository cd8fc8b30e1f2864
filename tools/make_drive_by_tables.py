"""Regenerate the drive-by panel's shipped likelihood tables (data/drive_by/panel_likelihoods.npz).

    python3 tools/make_drive_by_tables.py                  # all 18 tables, ~10 min of one core
    python3 tools/make_drive_by_tables.py --out /tmp/x.npz  # elsewhere

Each table is made by the ordinary ``bvi_lib.analysis.identify.synthetic_likelihood`` with the panel's settings
(``bvi_lib.studies.drive_by.panel``: n_sims, seed, speeds, road classes, both hypotheses), so the file holds what the
panel would compute itself; what is stored and how a stale file is detected: ``bvi_lib.studies.drive_by.panel_tables``.
The provenance (seeds, n_sims, git commit, code fingerprint, versions, machine, date, command) is stored in
the file and printed.  Deterministic: the same code gives the same numbers.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _git(*args) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main(argv=None) -> int:
    import numba
    import numpy as np

    from bvi_lib.infra.cache import code_fingerprint, save_atomic
    from bvi_lib.studies.drive_by import panel, panel_tables
    from bvi_lib.studies.drive_by.studies import HYPOTHESES, base_model
    from bvi_lib.analysis.identify import synthetic_likelihood

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(panel_tables.TABLES_PATH), help="the .npz to write")
    args = ap.parse_args(argv)
    arrays, names = {}, []
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="bvi-drive-by-tables-") as cache:     # resumable within this run only
        for h in HYPOTHESES:
            for v in panel.SPEEDS:
                for c in panel.CLASSES:
                    name = panel_tables.table_name(h, v, c)
                    t = time.monotonic()
                    lik = synthetic_likelihood(base_model(h, speed=v, road_class=c), n_sims=panel.N_SIMS,
                                               seed=panel.SEED, cache_dir=cache)
                    arrays.update(panel_tables.table_arrays(name, lik))
                    names.append(name)
                    print(f"{name}: {lik.coef.shape[1]} bands, {time.monotonic() - t:.0f} s", flush=True)
    dirty = bool(_git("status", "--porcelain", "--", "bvi_lib"))
    prov = {"what": "synthetic likelihood tables of the drive-by panel (bvi_lib.studies.drive_by.panel)",
            "made_by": "python3 tools/make_drive_by_tables.py", "n_sims": panel.N_SIMS, "seed": panel.SEED,
            "seed_scheme": "synthetic_likelihood: sweep grid levels x sims, point i = level_index * n_sims + k "
                           "gets SeedSequence(seed).spawn()[i]",
            "tables": names, "git_commit": _git("rev-parse", "HEAD") + (" (bvi_lib modified)" if dirty else ""),
            "code_fingerprint": code_fingerprint(), "numpy": np.__version__, "numba": numba.__version__,
            "python": platform.python_version(), "machine": f"{_cpu()}, {os.cpu_count()} cores",
            "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "seconds": round(time.monotonic() - t0, 1)}
    arrays["provenance"] = np.array(json.dumps(prov))
    out = save_atomic(args.out, arrays)
    print(json.dumps(prov, indent=1))
    print(f"wrote {out} ({out.stat().st_size / 1e6:.2f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
