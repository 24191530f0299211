"""Command-line plumbing shared by the benchmark modules (``python -m truckdrone.benchmarks.<name>``).

Every benchmark module has ``run(out_dir, quick=False, workers=1,
executor="local", scheduler=None, **kw) -> dict`` and ``main(argv) -> int``;
``main`` is :func:`benchmark_main` with the module's ``run``.  A benchmark
that reads peer data passes ``--data`` (:mod:`benchmarks.data`) to its
``run`` through ``extra``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Callable

from truckdrone.benchmarks.data import ENV_VAR, add_data_argument
from truckdrone.benchmarks.index import write_index
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import output_policy
from truckdrone.benchmarks.sweep import EXECUTORS, SweepError


def add_run_arguments(parser: argparse.ArgumentParser, default_out: str) -> None:
    """The options every benchmark takes: --quick, --out, --workers, --executor, --scheduler, --data, --json."""
    parser.add_argument("--quick", action="store_true", help="a representative subset (minutes, not hours)")
    parser.add_argument("--out", default=default_out, help=f"output folder (default {default_out})")
    parser.add_argument("--workers", type=int, default=1, help="worker processes (default 1: in this process)")
    parser.add_argument("--executor", choices=EXECUTORS, default="local",
                        help="local process pool or a Dask cluster (default local)")
    parser.add_argument("--scheduler", default=None,
                        help="Dask scheduler address (with --executor dask; default: a LocalCluster)")
    add_data_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run_kwargs(args) -> dict:
    """The keyword arguments of ``run`` taken from parsed options."""
    return {"quick": args.quick, "workers": args.workers, "executor": args.executor, "scheduler": args.scheduler}


def benchmark_main(run: Callable[..., dict], description: str, default_out: str, argv=None,
                   extend: Callable[[argparse.ArgumentParser], None] | None = None,
                   extra: Callable[[argparse.Namespace], dict] | None = None) -> int:
    """Parse ``argv``, call ``run(out_dir, ...)``, print its summary; exit status 2 on bad input."""
    parser = argparse.ArgumentParser(prog=f"python -m {sys.modules[run.__module__].__spec__.name}", description=description)
    add_run_arguments(parser, default_out)
    if extend is not None:
        extend(parser)
    args = parser.parse_args(argv)
    try:
        with output_policy(inputs=[args.data or os.environ.get(ENV_VAR)]):  # results never replace the data
            summary = run(args.out, **run_kwargs(args), **(extra(args) if extra else {}))
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except SweepError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    index = write_index(args.out, summary, description)
    if index is not None:
        summary["index"] = str(index)
    if args.json:
        print(json.dumps(summary, indent=2, default=str))
    else:
        for key, value in summary.items():
            print(f"{key}: {value}")
    return 0
