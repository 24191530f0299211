"""The ``truckdrone`` command line: parse, call the library, print.

Each sub-command lives in its own module with ``add_parser(subparsers)``
registering an argparse parser whose ``func(args)`` returns the object to
print (JSON with ``--json``) or ``None``.  Input errors (:class:`InputError`,
missing, unreadable or undecodable files, too deep a nesting, numbers out of
range) print one ``error:`` line on stderr and exit with status 2.
Every file a command writes goes through :mod:`truckdrone.instances.atomic`
under a policy that refuses the command's own inputs (and, with
``--no-clobber``, any existing file).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import time

import truckdrone
from truckdrone.energy.errors import InputError
from truckdrone.cli.output import emit
from truckdrone.cli.started import process_started
from truckdrone.instances.atomic import output_policy

COMMAND_MODULES = [
    "truckdrone.cli.benchmark_cmd",
    "truckdrone.cli.compare_cmd",
    "truckdrone.cli.energy_cmd",
    "truckdrone.cli.evaluate_cmd",
    "truckdrone.cli.solve_cmd",
    "truckdrone.cli.sustainability_cmd",
]


SHARED_HELP = {
    "--json": "print one JSON document instead of text",
    "--format": "problem file format; auto detects it from the file or folder",
    "--method": "heuristic search, or exact (proves optimality where the time allows)",
    "--seed": "seed of the search's random choices",
}
"""Help of options several commands share, for those that give none of their own."""


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Adds ``(default: X)`` to an option's help unless the default is None or False or the help names it."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if any(action.default is v for v in (None, False, argparse.SUPPRESS)) or "default" in text \
                or not action.option_strings:
            return text
        return super()._get_help_string(action)


def _parsers(parser: argparse.ArgumentParser):
    """``parser`` and every sub-command's parser, depth first."""
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in action.choices.values():
                yield from _parsers(child)


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser with every sub-command; every option's help shows its default."""
    parser = argparse.ArgumentParser(prog="truckdrone",
                                     description="Truck-and-drone delivery planning under a chosen drone energy model.")
    parser.add_argument("--version", action="version", version=f"truckdrone {truckdrone.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(name).add_parser(sub)
    for p in _parsers(parser):
        p.formatter_class = HelpFormatter
        for action in p._actions:
            if not action.help:
                action.help = next((SHARED_HELP[o] for o in action.option_strings if o in SHARED_HELP), None)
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


_OS_ERRORS = [
    (FileNotFoundError, "no such file or directory"),
    (IsADirectoryError, "is a folder, not a file"),
    (NotADirectoryError, "a part of the path is not a folder"),
    (FileExistsError, "exists and is not a folder"),
    (PermissionError, "permission denied"),
]


def error_message(exc: BaseException, args: argparse.Namespace) -> str:
    """The text of the one ``error:`` line for an exception a command raised because of its input.

    Errors that do not carry a file name (a decoding error, too deep a
    nesting, a number out of range, memory) name the command's inputs.
    """
    if isinstance(exc, InputError):
        return str(exc)
    inputs = ", ".join(run_inputs(args)) or "the input"
    if isinstance(exc, OSError):
        what = next((text for kind, text in _OS_ERRORS if isinstance(exc, kind)), exc.strerror or str(exc))
        return f"{exc.filename}: {what}" if exc.filename else f"{inputs}: {what}"
    if isinstance(exc, UnicodeDecodeError):
        return f"{inputs}: not UTF-8 text ({exc.reason} at byte {exc.start})"
    if isinstance(exc, RecursionError):
        return f"{inputs}: nested too deeply to read"
    if isinstance(exc, OverflowError):
        return f"{inputs}: a number is out of range ({exc})"
    if isinstance(exc, MemoryError):
        return f"{inputs}: not enough memory for this problem"
    return f"{inputs}: {exc}"


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status.

    Run as the program (``argv`` None) the command began when the process
    did, so that ``--time-limit`` covers loading the package
    (:func:`cli.started.process_started`); called with ``argv``, when called.
    """
    began = process_started() if argv is None else time.perf_counter()
    try:
        parser = build_parser()  # imports every command: the longest wait before a command starts
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse already printed its message
        return int(exc.code or 0) and 2
    args.began = began
    try:
        with output_policy(inputs=run_inputs(args), no_clobber=getattr(args, "no_clobber", False)):
            result = args.func(args)
    except (InputError, OSError, UnicodeError, RecursionError, OverflowError, MemoryError) as exc:
        print(f"error: {error_message(exc, args)}", file=sys.stderr)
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
