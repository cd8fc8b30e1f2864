"""Command line: ``python3 -m bvi_lib reproduce`` | ``api`` | ``bench`` | ``warm`` | ``serve`` (the dashboard for a class)."""
from __future__ import annotations

import argparse
import sys


def _parser() -> tuple:
    """The argument parser and its ``reproduce`` and ``api`` sub-parsers (whose errors the commands report)."""
    parser = argparse.ArgumentParser(prog="python3 -m bvi_lib", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    rep = sub.add_parser("reproduce", help="execute every notebook and write output/report.{json,md}")
    rep.add_argument("--only", nargs="*", help="run only notebooks whose name contains one of these")
    rep.add_argument("--output", help="output folder for notebooks, report, figures and caches (default: output/)")
    rep.add_argument("--cell-timeout", type=float, default=None,
                     help="per-cell execution timeout in s, 0 for none (default: $BVI_CELL_TIMEOUT or 900)")
    rep.add_argument("--in-place", action="store_true",
                     help="also write each executed notebook back over its source (refresh stored outputs)")
    rep.add_argument("-j", "--jobs", type=int, default=1,
                     help="notebooks run at once, each in its own process (default 1; sweeps inside then "
                          "run serially unless BVI_DASK_SCHEDULER names a cluster)")
    rep.add_argument("--lock-timeout", type=float, default=None,
                     help="seconds to wait while another run uses the same --output (default: $BVI_LOCK_TIMEOUT "
                          "or 3600; 0: fail at once, exit code 3)")
    api = sub.add_parser("api", help="write the API reference (output/html/api/) from the docstrings (bvi_lib.present.api)")
    api.add_argument("--output", help="output folder (default: output/); the pages go to OUTPUT/html/api/")
    api.add_argument("--force", action="store_true", help="rebuild even if the sources did not change")
    rep.add_argument("--no-api", action="store_true",
                     help="do not write the API reference output/html/api/ (default: $BVI_API, 0 or 1, or write it)")
    sub.add_parser("bench", help="print timing figures of the core computations and of sweeps")
    sub.add_parser("warm", help="compile the time-stepping kernels once into numba's disk cache (bvi_lib.solve.warm)")
    srv = sub.add_parser("serve", help="serve the dashboard with Voila and preheated kernels (bvi_lib.app.serve)")
    srv.add_argument("--port", type=int, default=8866, help="port (default 8866)")
    srv.add_argument("--ip", default="127.0.0.1", help="address to bind (default 127.0.0.1, this machine only)")
    srv.add_argument("--pool", type=int, default=None, help="preheated kernels kept ready (default: voila.json, 4)")
    srv.add_argument("--class-size", type=int, default=None,
                     help="a class: pool of this many + 2 kernels, refilled after an hour (--pool/--fill-delay override)")
    srv.add_argument("--fill-delay", type=float, default=None,
                     help="seconds before a taken kernel is replaced (default: voila.json, 1; a class: past the lesson)")
    return parser, rep, api


def main(argv=None) -> int:
    parser, rep, api = _parser()
    args = parser.parse_args(argv)
    # each command imports only what it runs (bench and warm need no papermill)
    if args.command == "reproduce":
        return _reproduce(args, rep)
    if args.command == "api":
        return _api(args, api)
    if args.command == "warm":
        from .solve.warm import warm

        warm()
        return 0
    if args.command == "serve":
        from .app.serve import serve

        serve(args.port, args.ip, args.pool, args.fill_delay, args.class_size)
        return 0
    from .app.bench import main as bench

    return bench()


def _reproduce(args, rep) -> int:
    """``reproduce``: a bad option value or an unwritable output folder is reported as argparse does."""
    from .app.reproduce import reproduce

    try:
        return reproduce(out_dir=args.output, only=args.only, timeout=args.cell_timeout, in_place=args.in_place,
                         n_jobs=args.jobs, wait_for_lock=args.lock_timeout, api=False if args.no_api else None)
    except (TypeError, ValueError) as exc:    # a bad option value (unknown --only name, -j 0): as argparse's
        rep.error(str(exc))
    except OSError as exc:                    # a read-only or full output folder: one line, as argparse's
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        rep.exit(1, f"{rep.prog}: error: cannot write{where}: {exc.strerror or exc}; choose a writable "
                    f"folder with --output (default: output/)\n")


def _api(args, api) -> int:
    """``api``: write the API reference; an unwritable output folder is reported as argparse does."""
    from .app.reproduce import ROOT
    from .present.api import write_api

    try:
        print(f"API reference: {write_api(args.output or ROOT / 'output', force=args.force)}")
    except OSError as exc:
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        api.exit(1, f"{api.prog}: error: cannot write{where}: {exc.strerror or exc}; choose a writable "
                    f"folder with --output (default: output/)\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
