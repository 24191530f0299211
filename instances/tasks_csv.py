"""Delivery task sets in CSV: one task per row with columns ``task, payload_g, distance_m``.

The format of ``truckdrone energy tasks --tasks FILE.csv`` (``docs/cli.md`` §"energy").  A
header row names the columns (any order; further columns are ignored), lines
starting with ``#`` are comments.  Payloads are in grams (as in Baek et al.
2018, Tables 2–3), distances in metres (one way, depot to customer).

>>> from instances.tasks_csv import read_tasks_csv
>>> tasks = read_tasks_csv("instances/examples/baek_set_a.csv")
"""

from __future__ import annotations

import math
from pathlib import Path

from truckdrone.energy.tasks import DeliveryTask
from truckdrone.instances.csvrows import rows
from truckdrone.energy.errors import FormatError
from truckdrone.instances.fields import parse_number

COLUMNS = ("task", "payload_g", "distance_m")

EXAMPLES = Path(__file__).resolve().parent / "examples"
"""Folder of the bundled task sets: ``baek_set_a.csv``, ``baek_set_b.csv``, ``baek_table3.csv``."""


def read_tasks_csv(path) -> list[DeliveryTask]:
    """Read a task set; any defect raises :class:`FormatError` naming file, line and column.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    list of DeliveryTask
        In file order; payloads converted to kg.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(2, "no such file", str(path))
    lines = rows(path, comment="#")
    try:
        header_line, header = next(lines)
    except StopIteration:
        raise FormatError(path, "empty file; expected a header 'task,payload_g,distance_m'") from None
    names = [h.lower() for h in header]
    for column in COLUMNS:
        if column not in names:
            raise FormatError(path, f"missing column {column!r} in the header", header_line, column)
    where = {c: names.index(c) for c in COLUMNS}
    tasks: list[DeliveryTask] = []
    seen: dict[str, int] = {}
    for line, fields in lines:
        if len(fields) < len(names):
            missing = names[len(fields)]
            raise FormatError(path, f"{len(fields)} fields, the header has {len(names)}", line, missing)
        name = fields[where["task"]]
        if not name:
            raise FormatError(path, "empty task name", line, "task")
        if name in seen:
            raise FormatError(path, f"task {name!r} already defined on line {seen[name]}", line, "task")
        payload = parse_number(path, line, "payload_g", fields[where["payload_g"]])
        distance = parse_number(path, line, "distance_m", fields[where["distance_m"]])
        if not (math.isfinite(payload) and payload >= 0):
            raise FormatError(path, f"payload must be a non-negative number of grams, got {payload:g}", line, "payload_g")
        if not (math.isfinite(distance) and distance > 0):
            raise FormatError(path, f"distance must be a positive number of metres, got {distance:g}", line, "distance_m")
        seen[name] = line
        tasks.append(DeliveryTask(name, payload / 1000.0, distance))
    if not tasks:
        raise FormatError(path, "no tasks after the header")
    return tasks
