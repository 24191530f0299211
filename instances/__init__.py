"""Readers, writers and generators of truck-and-drone instances.

:func:`read_problem` and :func:`read_solution` recognise the formats:

* ``mfstsp`` — a Murray & Raj (2020) problem folder (:mod:`instances.mfstsp`)
  and their ``tbl_solutions_*.csv`` files (:mod:`instances.mfstsp_solution`);
* ``murray-chu`` — a Murray & Chu (2015) FSTSP folder (:mod:`instances.murray_chu`);
* ``agatz`` — an Agatz, Bouman & Schmidt (2018) TSP-D ``.txt`` instance and
  their solution files (:mod:`instances.agatz`);
* ``json`` — truckdrone's own files (:mod:`instances.json_format`,
  :mod:`instances.json_solution`; schema in ``docs/formats.md``);
* ``multitrip-json`` — truckdrone's drone-only JSON (:mod:`instances.multitrip_json`);
* ``cheng`` — a Cheng, Adulyasak & Rousseau (2020) Set A file (:mod:`instances.cheng`);
* ``mfstsp-multitrip`` — a Murray & Raj folder read as a drone-only problem
  (:mod:`instances.mfstsp_multitrip`; never detected, always asked for);
* ``mfstsp-vds`` — a Raj & Murray (2020) folder whose UAV speeds are decisions
  (:mod:`instances.mfstsp_vds`; never detected, always asked for), and their
  ``tbl_solutions_<type>_<n>_<policy>.csv`` files (:mod:`instances.mfstsp_solution`).

Every reader returns a :class:`~truckdrone.routing.problem.Problem`.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from pathlib import Path

from truckdrone.energy.errors import InputError
from truckdrone.energy.errors import FormatError
from truckdrone.routing.problem import Problem
from truckdrone.routing.solution import Solution

PROBLEM_FORMATS = ("mfstsp", "murray-chu", "json", "agatz", "multitrip-json", "cheng", "mfstsp-multitrip",
                   "mfstsp-vds")
EXAMPLES = Path(__file__).resolve().parent / "examples"


def _readers():
    from truckdrone.instances import (agatz, cheng, json_format, mfstsp, mfstsp_multitrip, mfstsp_vds, multitrip_json,
                                      murray_chu)
    return {"mfstsp": mfstsp.read_problem, "murray-chu": murray_chu.read_problem, "json": json_format.read_problem,
            "agatz": agatz.read_problem, "multitrip-json": multitrip_json.read_problem, "cheng": cheng.read_problem,
            "mfstsp-multitrip": mfstsp_multitrip.read_problem, "mfstsp-vds": mfstsp_vds.read_problem}


def detect_format(path) -> str:
    """The format of a problem folder or file (one of :data:`PROBLEM_FORMATS`); :class:`FormatError` otherwise.

    A folder is ``mfstsp`` or ``murray-chu``; a JSON file ``multitrip-json``
    when its ``format`` is ``truckdrone-multitrip``, else ``json``; a text
    file ``cheng`` when it starts with ``CustNum``, else ``agatz`` when it
    reads as one.
    """
    from truckdrone.instances import agatz, mfstsp, murray_chu
    path = Path(path)
    if not path.exists():
        raise FormatError(path, "no such file or folder")
    if path.is_dir():
        if mfstsp.is_problem_folder(path):
            return "mfstsp"
        if murray_chu.is_problem_folder(path):
            return "murray-chu"
        raise FormatError(path, "unknown problem format: a folder with neither tbl_locations.csv (mfstsp) "
                                "nor nodes.csv, tau.csv and tauprime.csv (murray-chu)")
    if path.suffix.lower() == ".json" or _first_char(path) == "{":
        return "multitrip-json" if '"truckdrone-multitrip"' in _head(path, 4096) else "json"
    if _head(path, 64).lstrip().startswith("CustNum"):
        return "cheng"
    if agatz.is_instance_file(path):
        return "agatz"
    raise FormatError(path, "unknown problem format: expected a problem folder, a .json file or an Agatz TSP-D "
                            ".txt instance")


def _head(path: Path, size: int) -> str:
    """The first ``size`` bytes of a file as text (BOM dropped)."""
    try:
        with open(path, "rb") as fh:
            return fh.read(size).decode("utf-8", "replace").lstrip("\ufeff")
    except OSError as exc:
        raise FormatError(path, f"cannot be read ({exc.strerror})") from None


def _first_char(path: Path) -> str:
    try:
        with open(path, "rb") as fh:
            return fh.read(64).decode("utf-8", "replace").lstrip("\ufeff \t\r\n")[:1]
    except OSError as exc:
        raise FormatError(path, f"cannot be read ({exc.strerror})") from None


def read_problem(path, format: str = "auto", **options) -> Problem:
    """Read a problem in any known format.

    Parameters
    ----------
    path : str or Path
        A problem folder or file.
    format : {"auto", "mfstsp", "murray-chu", "json"}
    **options
        Passed to the format's reader (options set to None are dropped):
        ``mfstsp`` — ``vehicles``, ``n_uavs``, ``energy``, ``require_truck_at_depot``,
        ``require_driver``, ``battery``; ``mfstsp-vds`` — ``vehicles``, ``n_uavs``,
        ``speeds``, ``min_speed_m_s``, ``energy``, ``battery``; ``murray-chu`` — ``endurance_min``,
        ``rules``, ``energy``, ``energy_params``, ``launch_time_s``,
        ``recovery_time_s``; ``json`` — ``energy``, ``energy_params``; ``agatz`` —
        ``n_drones``, ``energy``, ``energy_params``.
    """
    fmt = detect_format(path) if format == "auto" else format
    readers = _readers()
    if fmt not in readers:
        raise InputError(f"format: unknown problem format {format!r}; use auto, {', '.join(PROBLEM_FORMATS)}")
    reader = readers[fmt]
    accepted = list(inspect.signature(reader).parameters)[1:]
    given = {k: v for k, v in options.items() if v is not None}
    for k in given:
        if k not in accepted:
            raise InputError(f"option {k!r} does not apply to {fmt} problems (options: {', '.join(accepted)})")
    return reader(path, **given)


@dataclass(frozen=True)
class SolutionRecord:
    """A solution file read by :func:`read_solution`.

    Attributes
    ----------
    path : Path
    format : {"json", "mfstsp", "mfstsp-vds", "agatz"}
    problem_name : str or None
        The problem the file says it solves.
    solution : Solution
        The decisions.
    objective_s : float or None
        The objective the file states [s] (None if it states none).
    feasible : bool or None
        The verdict the file states, if any.
    problem_options : dict
        Options of :func:`read_problem` the file implies: for a Murray & Raj
        file ``vehicles``, ``n_uavs``, ``energy``, ``require_truck_at_depot``
        and ``require_driver`` from its header; for an mFSTSP-VDS file
        (problem format ``mfstsp-vds``) ``vehicles``, ``n_uavs`` and ``speeds``
        (its ``UAVSpeedType``); empty for JSON.
    """

    path: Path
    format: str
    problem_name: str | None
    solution: Solution
    objective_s: float | None
    feasible: bool | None
    problem_options: dict = field(default_factory=dict)


def detect_solution_format(path) -> str:
    """``"json"``, ``"mfstsp"`` or ``"agatz"`` for a solution file; :class:`FormatError` otherwise."""
    from truckdrone.instances import agatz
    path = Path(path)
    if not path.is_file():
        raise FormatError(path, "no such file")
    first = _first_char(path)
    if path.suffix.lower() == ".json" or first == "{":
        return "json"
    with open(path, "rb") as fh:
        head = fh.read(64).decode("utf-8", "replace").lstrip("\ufeff")
    if head.startswith("problemName"):
        return "mfstsp"
    if agatz.is_solution_file(path):
        return "agatz"
    raise FormatError(path, "unknown solution format: expected a truckdrone JSON file, a Murray & Raj "
                            "tbl_solutions file (first line 'problemName, …') or an Agatz TSP-D solution file")


def read_solution(path, problem: Problem | None = None) -> SolutionRecord:
    """Read a solution file (ours, Murray & Raj's or Agatz's); with ``problem``, check the nodes and drones it names.

    The leg speeds of an mFSTSP-VDS file are computed against ``problem``
    (leg length over cruise time); without a problem its sorties name none.
    """
    fmt = detect_solution_format(path)
    if fmt == "agatz":
        from truckdrone.instances import agatz
        s = agatz.read_solution(path, None if problem is None else problem.end_depot)
        return SolutionRecord(Path(path), "agatz", s.instance_name, s.solution, s.total_cost_s, None)
    if fmt == "json":
        from truckdrone.instances.json_solution import read_solution as read_json
        s = read_json(path, problem)
        return SolutionRecord(Path(path), "json", s.problem_name, s.solution, s.objective_s, s.feasible)
    from truckdrone.instances.mfstsp_solution import (check_against_problem, read_solution as read_mfstsp,
                                                      solution_with_speeds)
    s = read_mfstsp(path)
    solution = s.solution
    if problem is not None:
        check_against_problem(s, problem)
        solution = solution_with_speeds(s, problem)
    if s.speed_policy is not None:
        options = {"vehicles": s.vehicle_file, "n_uavs": s.n_uavs, "speeds": s.speed_policy}
        return SolutionRecord(Path(path), "mfstsp-vds", s.problem_name, solution, s.objective_s, None, options)
    options = {"vehicles": s.vehicle_file, "n_uavs": s.n_uavs, "energy": s.energy_model,
               "require_truck_at_depot": s.require_truck_at_depot, "require_driver": s.require_driver}
    return SolutionRecord(Path(path), "mfstsp", s.problem_name, solution, s.objective_s, None, options)


def example_names() -> list[str]:
    """Names of the bundled example problems."""
    return sorted(p.stem for p in EXAMPLES.glob("*.json"))


def examples_path(name: str) -> Path:
    """Path of the bundled example ``name`` (with or without ``.json``), also after a non-editable install."""
    stem = name[:-5] if name.endswith(".json") else name
    path = EXAMPLES / f"{stem}.json"
    if not path.is_file():
        raise InputError(f"no bundled example {name!r}; examples: {', '.join(example_names())}")
    return path


SOLUTION_WRITERS = ("json", "mfstsp")


def write_solution(path, problem: Problem, solution: Solution, evaluation=None, format: str = "auto") -> Path:
    """Write ``solution`` of ``problem`` atomically; returns the path written.

    Parameters
    ----------
    format : {"auto", "json", "mfstsp"}
        ``"auto"``: Murray & Raj's ``tbl_solutions`` CSV for a ``.csv`` path,
        truckdrone's JSON otherwise.  The CSV needs a problem with a truck and
        an ``evaluation`` (it lists every timed activity).
    """
    fmt = ("mfstsp" if Path(path).suffix.lower() == ".csv" else "json") if format == "auto" else format
    if fmt == "json":
        from truckdrone.instances.json_solution import write_solution as write_json
        return write_json(path, solution, problem, evaluation)
    if fmt == "mfstsp":
        from truckdrone.instances.mfstsp_solution import write_solution as write_mfstsp
        if evaluation is None:
            from truckdrone.routing.evaluate import evaluate
            evaluation = evaluate(problem, solution)
        return write_mfstsp(path, problem, solution, evaluation)
    raise InputError(f"format: unknown solution format {format!r}; use auto, {', '.join(SOLUTION_WRITERS)}")
