"""``truckdrone benchmark NAME``: run one of the benchmarks of the ``benchmarks`` package.

``truckdrone benchmark NAME [--quick] [--out DIR] [--workers N] [--executor local|dask]
[--scheduler ADDRESS]`` imports ``benchmarks.<module>`` by the name table
:data:`BENCHMARKS` and calls its ``run(out_dir, quick=…, workers=…,
executor=…, scheduler=…)``; the summary it returns is printed.  A module
whose ``run`` has another signature is run through its own ``main(argv)``
with ``--quick``, ``--out`` and ``--workers`` (local executor only).
"""

from __future__ import annotations

import importlib
import inspect

from truckdrone.energy.errors import InputError

BENCHMARKS = {
    "energy-atlas": "truckdrone.benchmarks.energy_atlas",
    "model-routes": "truckdrone.benchmarks.model_routes",
    "mfstsp-archive": "truckdrone.benchmarks.mfstsp_archive",
    "exact": "truckdrone.benchmarks.exact",
    "multitrip": "truckdrone.benchmarks.multitrip",
    "sustainability": "truckdrone.benchmarks.sustainability",
    "energy-checks": "truckdrone.benchmarks.energy_checks",
}
"""Benchmark name → module."""


def add_parser(sub) -> None:
    p = sub.add_parser("benchmark", help="run a benchmark (energy-atlas, model-routes, …)",
                       description="Run a benchmark; results go to --out (CSV, markdown, PNG).")
    p.add_argument("name", help="one of: " + ", ".join(BENCHMARKS))
    p.add_argument("--quick", action="store_true", help="a representative subset (minutes)")
    p.add_argument("--out", default=None, help="output folder (default benchmarks/out/NAME)")
    p.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--executor", choices=("local", "dask"), default="local")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (default: a LocalCluster)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_benchmark)


def load(name: str):
    """The module of benchmark ``name``; :class:`InputError` when unknown or not available."""
    try:
        module_name = BENCHMARKS[name]
    except KeyError:
        raise InputError(f"unknown benchmark {name!r}; choose one of {', '.join(BENCHMARKS)}") from None
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name == module_name:
            raise InputError(f"benchmark {name} is not available (no module {module_name})") from None
        raise


def follows_convention(run) -> bool:
    """Whether ``run`` is ``run(out_dir, quick=, workers=, executor=, scheduler=, ...)``."""
    params = inspect.signature(run).parameters
    return list(params)[:1] == ["out_dir"] and all(p in params for p in ("quick", "workers", "executor", "scheduler"))


def _through_main(name: str, module, args) -> dict:
    if args.executor != "local":
        raise InputError(f"benchmark {name} runs on the local executor only")
    argv = ["--quick"] if args.quick else []
    if args.out:
        argv += ["--out", args.out]
    if args.workers != 1:
        argv += ["--workers", str(args.workers)]
    try:
        status = module.main(argv)
    except SystemExit as exc:
        if exc.code not in (0, None):
            raise InputError(f"benchmark {name} does not take the options {' '.join(argv)}") from None
        status = 0
    if status not in (0, None):
        raise InputError(f"benchmark {name} failed with status {status}")
    return {"benchmark": name, "status": "done"}


def cmd_benchmark(args):
    if args.workers < 1:
        raise InputError(f"--workers: expected a positive integer, got {args.workers}")
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    module = load(args.name)
    if not follows_convention(module.run):
        return _through_main(args.name, module, args)
    out = args.out or f"benchmarks/out/{args.name}"
    return module.run(out, quick=args.quick, workers=args.workers, executor=args.executor, scheduler=args.scheduler)
