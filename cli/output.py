"""Printing results (JSON documents or readable text) and checking output paths before work starts."""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

import numpy as np

from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import OutputError, check_output
from truckdrone.instances.jsoncheck import to_json_value


def emit(result, as_json: bool) -> None:
    """Print ``result``: one JSON document with ``as_json``, else readable text.

    ``result`` may carry a ``"_text"`` key (the readable form); it is never
    part of the JSON document.
    """
    if isinstance(result, dict) and "_text" in result:
        text = result["_text"]
        result = {k: v for k, v in result.items() if k != "_text"}
    else:
        text = None
    if as_json:
        json.dump(to_json_value(result, all_non_finite_null=True), sys.stdout, indent=2)
        sys.stdout.write("\n")
        return
    if text is not None:
        print(text)
    elif isinstance(result, list):
        for row in result:
            print(_line(row))
    elif isinstance(result, dict):
        width = max((len(str(k)) for k in result), default=0)
        for k, v in result.items():
            print(f"{str(k):<{width}}  {_fmt(v)}")
    else:
        print(result)


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _line(row):
    if isinstance(row, dict):
        return "  ".join(f"{k}={_fmt(v)}" for k, v in row.items())
    return str(row)


def check_outputs(outputs: dict) -> None:
    """Refuse, before any work, outputs that could not be written or that name one file twice.

    Parameters
    ----------
    outputs : dict
        Option name (``"--out"``) → path given, or None when the option is absent.

    Raises
    ------
    OutputError
        A path is an input of the run, a folder, a block device, an existing
        file under ``--no-clobber``, or the same file as another output.
    """
    seen: dict[str, str] = {}
    for option, path in outputs.items():
        if path is None:
            continue
        check_output(path)
        real = os.path.realpath(path)
        if os.path.exists(real) and not os.path.isfile(real):
            continue  # a device or FIFO may take several outputs
        if real in seen:
            raise OutputError(path, f"given to both {seen[real]} and {option}; give each output its own file")
        seen[real] = option


def add_no_clobber(parser) -> None:
    """The ``--no-clobber`` option of a command that writes files."""
    parser.add_argument("--no-clobber", action="store_true",
                        help="refuse to replace an existing output file (devices and FIFOs are still written to)")


def add_map_tiles(parser) -> None:
    """The ``--map-tiles`` option of a command that writes an ``--html`` report."""
    parser.add_argument("--map-tiles", action="store_true",
                        help="draw the --html report's map over OpenStreetMap tiles, fetched when the page opens "
                             "(without a network the map shows no tiles); latitude/longitude problems only: "
                             "problems in metres keep the plain coordinate map")


def map_tiles_note(args, problem) -> None:
    """On stderr, why ``--map-tiles`` draws no tiles for this run (no ``--html``, or a problem in metres)."""
    if not getattr(args, "map_tiles", False):
        return
    from truckdrone.routing.html_report import draws_tiles

    if not getattr(args, "html", None):
        print("note: --map-tiles has no effect without --html", file=sys.stderr)
    elif not draws_tiles(problem):
        print(f"note: --map-tiles: problem {problem.name} has no latitude/longitude coordinates; "
              "its map is drawn without tiles", file=sys.stderr)


def check_png(path, option: str = "--plot") -> None:
    """Refuse an image path whose suffix names another format than PNG (before any work)."""
    if path is not None and Path(path).suffix and Path(path).suffix.lower() != ".png":
        raise InputError(f"{option} {path}: maps are written as PNG; give a .png file name")


def write_figures(args, problem, plan, doc: dict, title: str | None = None) -> None:
    """The ``--plot`` PNG map and the ``--html`` report of ``plan`` (a Solution or a Result), named in ``doc``."""
    from truckdrone.instances.atomic import open_output

    if getattr(args, "plot", None):
        from truckdrone.routing.plotting import plot_solution

        solution = getattr(plan, "solution", plan)
        with open_output(args.plot, binary=True) as fh:
            plot_solution(problem, solution, fh, title=title)
        doc["plot"] = args.plot
    map_tiles_note(args, problem)
    if getattr(args, "html", None):
        from truckdrone.routing.html_report import report

        with open_output(args.html) as fh:
            report(problem, plan, tiles=getattr(args, "map_tiles", False)).write_html(fh)
        doc["html"] = args.html
