"""Loading problems and solutions for the command line (thin layer over :mod:`instances`)."""

from __future__ import annotations

from pathlib import Path

from truckdrone import instances
from truckdrone.energy.errors import InputError
from truckdrone.routing.problem import MAX_DRONES, SPEED_POLICIES

FORMATS = ("auto", *instances.PROBLEM_FORMATS)
MULTITRIP_FORMATS = ("multitrip-json", "cheng", "mfstsp-multitrip")


def vehicles_arg(value):
    """``--vehicles``: 101–104 or a path to a vehicle file."""
    if value is None:
        return None
    return int(value) if str(value).isdigit() else Path(value)


def add_speeds_arg(q) -> None:
    """``--speeds POLICY``: how the carried drones' leg speeds are set (``docs/speeds.md``)."""
    q.add_argument("--speeds", default=None, choices=SPEED_POLICIES,
                   help="leg speeds of drones whose speeds are decisions (e.g. --format mfstsp-vds): their maximum, "
                        "the maximum-range speed of the leg's payload, chosen by the planner (variable), or its "
                        "timing flown as slowly as the windows allow (endurance); default: the problem's")


def load_problem(path, fmt: str = "auto", vehicles=None, drones=None, energy=None, endurance_min=None,
                 rules=None, drones_only: bool = False, speeds: str | None = None):
    """Read a problem with the options the command line gives; ``fmt`` as ``--format``.

    ``drones_only`` (``--problem multitrip``) reads a Murray & Raj folder as a
    drone-only problem; Cheng and multi-trip JSON files are drone-only anyway.
    ``speeds`` (``--speeds``) sets the speed policy of every carried drone type.
    """
    problem = _read(path, fmt, vehicles, drones, energy, endurance_min, rules, drones_only)
    if speeds is None:
        return problem
    if not problem.carried or any(u.type.speeds is None for u in problem.carried):
        raise InputError(f"--speeds {speeds}: the problem's carried drones have no speed bounds (their legs take "
                         "tabulated times); read speed-bounded drones, e.g. --format mfstsp-vds")
    return problem.with_speed_policy(speeds)


def _read(path, fmt, vehicles, drones, energy, endurance_min, rules, drones_only):
    if fmt not in FORMATS:
        raise InputError(f"--format: unknown format {fmt!r}; use one of {', '.join(FORMATS)}")
    if drones is not None and not 1 <= drones <= MAX_DRONES:
        raise InputError(f"--drones must be 1..{MAX_DRONES}, got {drones} (a plan flies at most one drone per "
                         f"customer, the others stay idle)")
    fmt = instances.detect_format(path) if fmt == "auto" else fmt
    if drones_only and fmt == "mfstsp":
        fmt = "mfstsp-multitrip"
    if drones_only and fmt not in MULTITRIP_FORMATS:
        raise InputError(f"--problem multitrip: {path} is a {fmt} problem with a truck; drone-only formats are "
                         f"{', '.join(MULTITRIP_FORMATS)} (or a Murray & Raj folder)")
    if fmt in MULTITRIP_FORMATS:
        for flag, value in (("--endurance-min", endurance_min), ("--rules", rules)):
            if value is not None:
                raise InputError(f"{flag} applies to Murray & Chu folders only")
        if fmt == "multitrip-json":
            if energy is not None or drones is not None:
                raise InputError("--energy and --drones do not apply to JSON multi-trip problems: set them in the file")
            return instances.read_problem(path, fmt)
        if fmt == "cheng" and vehicles is not None:
            raise InputError("--vehicles applies to Murray & Raj problem folders only")
        options = {"n_drones": drones, "energy": energy}
        if fmt == "mfstsp-multitrip":
            options["vehicles"] = vehicles_arg(vehicles) or 101
        return instances.read_problem(path, fmt, **options)
    if fmt in ("mfstsp", "mfstsp-vds"):
        return instances.read_problem(path, fmt, vehicles=vehicles_arg(vehicles), n_uavs=drones, energy=energy)
    for flag, value in (("--vehicles", vehicles),):
        if value is not None:
            raise InputError(f"{flag} applies to Murray & Raj problem folders only")
    if fmt == "murray-chu":
        if drones not in (None, 1):
            raise InputError("--drones: Murray & Chu instances have one drone")
        return instances.read_problem(path, "murray-chu", endurance_min=endurance_min, rules=rules, energy=energy)
    if endurance_min is not None or rules is not None:
        raise InputError("--endurance-min and --rules apply to Murray & Chu folders only")
    problem = instances.read_problem(path, fmt, energy=energy)
    if drones is not None:
        from truckdrone.instances.json_format import override_fleet

        problem = override_fleet(problem, n_drones=drones)
    return problem


def solution_problem_options(path) -> dict:
    """Problem options a solution file implies (vehicle file, drones, rule flags of a tbl_solutions file)."""
    return instances.read_solution(path).problem_options


def load_solution(path, problem):
    """Read a solution file (our JSON, or Murray & Raj's tbl_solutions CSV) for ``problem``."""
    return instances.read_solution(path, problem).solution
