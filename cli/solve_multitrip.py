"""``truckdrone solve --problem multitrip``: read a multi-trip instance, solve, report.

:func:`run` takes the parsed ``solve`` arguments (``problem_path``,
``format``, ``energy``, ``drones``, ``method``, ``time_limit``, ``seed``,
``out``, ``json``) and returns the JSON-ready report of ``docs/cli.md`` §"solve".
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from truckdrone.energy.errors import InputError
from truckdrone.instances.cheng import read_cheng
from truckdrone.instances.mfstsp import is_problem_folder
from truckdrone.instances.mfstsp_multitrip import read_mfstsp_multitrip
from truckdrone.instances.multitrip_json import read_multitrip_json
from truckdrone.routing.multitrip import solve

FORMATS = ("auto", "json", "cheng", "mfstsp")


def detect_format(path: Path) -> str:
    """``json``, ``cheng`` or ``mfstsp`` from the path and the first bytes."""
    if is_problem_folder(path):
        return "mfstsp"
    if path.is_file():
        head = path.read_text(errors="replace")[:200].lstrip()
        if head.startswith("{"):
            return "json"
        if head.startswith("CustNum"):
            return "cheng"
    raise InputError(f"{path}: not a multi-trip problem (JSON file, Cheng Set A file or Murray & Raj folder)")


def load_problem(args):
    """The problem named by ``args`` (format, energy, drones and vehicles applied)."""
    path = Path(args.problem_path)
    if not path.exists():
        raise InputError(f"{path}: no such file or directory")
    fmt = getattr(args, "format", "auto") or "auto"
    if fmt not in FORMATS:
        raise InputError(f"--format must be one of {', '.join(FORMATS)} for multi-trip problems, got {fmt!r}")
    if fmt == "auto":
        fmt = detect_format(path)
    drones = getattr(args, "drones", None)
    energy = getattr(args, "energy", None)
    if drones is not None and (not isinstance(drones, int) or drones < 1):
        raise InputError(f"--drones must be a positive integer, got {drones!r}")
    if fmt == "mfstsp":
        return read_mfstsp_multitrip(path, getattr(args, "vehicles", None) or 101, n_drones=drones,
                                     energy=energy or "mfstsp-nonlinear")
    if fmt == "cheng":
        return read_cheng(path, n_drones=drones, energy=energy or "rh")
    if energy is not None or drones is not None:
        raise InputError("--energy and --drones do not apply to JSON multi-trip problems: set them in the file")
    return read_multitrip_json(path)


def _num(x):
    return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else x


def run(args) -> dict:
    """Solve the multi-trip problem of ``args`` and return the report."""
    problem = load_problem(args)
    limit = getattr(args, "time_limit", None) or 30.0
    result = solve(problem, method=getattr(args, "method", None) or "heuristic", time_limit_s=float(limit),
                   seed=int(getattr(args, "seed", None) or 0))
    ids = problem.node_ids
    sol, ev = result.solution, result.evaluation
    sorties, trips = [], []
    if sol is not None:
        for rep in ev.trips:
            customers = [ids[c] for c in rep.customers]
            sorties.append({"drone": rep.drone, "launch": 0, "customers": customers, "recovery": 0})
            trips.append({"drone": rep.drone, "customers": customers, "start_s": rep.start_s, "end_s": rep.end_s,
                          "energy_j": _num(rep.energy_j), "payload_kg": rep.payload_kg, "flight_s": rep.flight_s})
    per_drone = {}
    for t in trips:
        per_drone[t["drone"]] = per_drone.get(t["drone"], 0) + 1
    report = {
        "problem": problem.name, "problem_class": "multitrip", "objective": list(problem.objective),
        "objective_s": _num(result.objective_s), "feasible": bool(ev.feasible) if ev else False,
        "status": result.status, "bound_s": _num(result.bound_s), "runtime_s": result.runtime_s,
        "truck_route": [], "sorties": sorties,
        "n_drone_customers": sum(len(t["customers"]) for t in trips), "n_truck_customers": 0,
        "unserved": [ids[c] for c in sol.unserved] if sol else [],
        "makespan_s": ev.makespan_s if ev else None, "energy_j": _num(ev.energy_j) if ev else None,
        "flight_time_s": ev.flight_time_s if ev else None, "drones_used": ev.drones_used if ev else 0,
        "n_trips": len(trips), "trips_per_drone": per_drone,
        "parcels_per_trip": (sum(len(t["customers"]) for t in trips) / len(trips)) if trips else 0.0,
        "violations": list(ev.violations) if ev else [], "trips": trips,
        "energy_checks": result.statistics.evaluations,
    }
    out = getattr(args, "out", None)
    if out:
        Path(out).write_text(json.dumps(report, indent=1))
    return report
