"""``truckdrone benchmark NAME [OPTIONS]``: run one of the benchmarks of ``truckdrone.benchmarks``.

The command imports the module of ``NAME`` (:data:`BENCHMARKS`) and hands
every option after ``NAME`` to that module's ``main(argv)``, so
``truckdrone benchmark NAME OPTIONS`` is ``python -m
truckdrone.benchmarks.<module> OPTIONS``; ``truckdrone benchmark NAME --help``
lists the options of one benchmark.  Every benchmark takes ``--quick`` and
``--data DIR`` (the folder holding the peer data sets, default
``$TRUCKDRONE_DATA``; :mod:`truckdrone.benchmarks.data`).  The module prints
its summary, or one ``error:`` line; a non-zero status ends the command
with that exit status.
"""

from __future__ import annotations

import argparse
import importlib

from truckdrone.energy.errors import InputError

BENCHMARKS = {
    "energy-atlas": "truckdrone.benchmarks.energy_atlas",
    "model-routes": "truckdrone.benchmarks.model_routes",
    "mfstsp-archive": "truckdrone.benchmarks.mfstsp_archive",
    "exact": "truckdrone.benchmarks.exact",
    "multitrip": "truckdrone.benchmarks.multitrip",
    "multitrip-cheng": "truckdrone.benchmarks.multitrip_cheng",
    "sustainability": "truckdrone.benchmarks.sustainability",
    "energy-checks": "truckdrone.benchmarks.energy_checks",
    "tspd-agatz": "truckdrone.benchmarks.tspd_agatz",
    "tspd-exact": "truckdrone.benchmarks.tspd_exact",
    "report-render": "truckdrone.benchmarks.report_render",
    "mfstsp-vds": "truckdrone.benchmarks.mfstsp_vds",
    "speed-models": "truckdrone.benchmarks.speed_models",
    "random-plans": "truckdrone.benchmarks.random_plans",
    "battery-speed": "truckdrone.benchmarks.battery_speed",
    "limits": "truckdrone.benchmarks.limits",
}
"""Benchmark name → module."""


def add_parser(sub) -> None:
    p = sub.add_parser("benchmark", help="run a benchmark (energy-atlas, model-routes, …)",
                       description="Run a benchmark; results go to --out (CSV, markdown, PNG).  Options after NAME "
                                   "go to the benchmark: truckdrone benchmark NAME --help lists them.  Peer data: "
                                   "--data DIR or TRUCKDRONE_DATA (the folder holding mfstsp/, murray_chu_fstsp/, "
                                   "cheng_drp_a/, …); --quick without it runs on a sample that ships with truckdrone.")
    p.add_argument("name", help="one of: " + ", ".join(BENCHMARKS))
    p.add_argument("options", nargs=argparse.REMAINDER,
                   help="the benchmark's options, e.g. --quick --data DIR --out DIR --workers N")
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


def cmd_benchmark(args) -> None:
    """Run the benchmark's ``main`` on the options; a non-zero status ends the process with it."""
    module = load(args.name)
    try:
        status = module.main(args.options)
    except SystemExit as exc:  # argparse of the benchmark: --help (0) or a usage error (2), already printed
        status = exc.code
    if status not in (0, None):
        raise SystemExit(status)
