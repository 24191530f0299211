"""The ``truckdrone`` command line: parse, call the library, print.

Each sub-command lives in its own module with ``add_parser(subparsers)``
registering an argparse parser whose ``func(args)`` returns the object to
print (JSON with ``--json``) or ``None``.  Input errors (:class:`InputError`,
missing files) print one ``error:`` line on stderr and exit with status 2.
Every file a command writes goes through :mod:`truckdrone.instances.atomic`
under a policy that refuses the command's own inputs (and, with
``--no-clobber``, any existing file).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

import truckdrone
from truckdrone.energy.errors import InputError
from truckdrone.cli.output import emit
from truckdrone.instances.atomic import output_policy

COMMAND_MODULES = [
    "truckdrone.cli.benchmark_cmd",
    "truckdrone.cli.compare_cmd",
    "truckdrone.cli.energy_cmd",
    "truckdrone.cli.evaluate_cmd",
    "truckdrone.cli.solve_cmd",
    "truckdrone.cli.sustainability_cmd",
]


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser with every sub-command."""
    parser = argparse.ArgumentParser(prog="truckdrone",
                                     description="Truck-and-drone delivery planning under a chosen drone energy model.")
    parser.add_argument("--version", action="version", version=f"truckdrone {truckdrone.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(name).add_parser(sub)
    return parser




INPUT_ARGUMENTS = ("problem", "vehicles", "solution", "tasks")
"""Arguments of the sub-commands that name files or folders the command reads."""


def run_inputs(args: argparse.Namespace) -> list[str]:
    """The existing files and folders named by ``args`` (:data:`INPUT_ARGUMENTS`): no output may replace them."""
    paths = []
    for name in INPUT_ARGUMENTS:
        value = getattr(args, name, None)
        for item in value if isinstance(value, list) else [value]:
            if isinstance(item, str) and item and os.path.exists(item):
                paths.append(item)
    return paths


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse already printed its message
        return int(exc.code or 0) and 2
    try:
        with output_policy(inputs=run_inputs(args), no_clobber=getattr(args, "no_clobber", False)):
            result = args.func(args)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except FileNotFoundError as exc:
        print(f"error: {exc.filename or exc}: no such file or directory", file=sys.stderr)
        return 2
    except IsADirectoryError as exc:
        print(f"error: {exc.filename or exc}: is a directory", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    if result is not None:
        try:
            emit(result, getattr(args, "json", False))
        except BrokenPipeError:  # the reader (e.g. head) closed the pipe
            sys.stderr.close()
            return 0
    return getattr(args, "exit_status", 0)


if __name__ == "__main__":
    sys.exit(main())
