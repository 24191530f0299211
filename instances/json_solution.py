"""truckdrone's own JSON format for solutions (``truckdrone-solution``, version 1; ``docs/formats.md``).

A solution file holds the decisions (truck route, sorties, optionally the
operation order at some stops, and the based drones' trips) and, for information, the objective and
feasibility its writer found.  Reading it against a problem checks that every
node and drone it names exists and that no sortie is recovered before it is
launched; every other rule is the evaluator's business.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from truckdrone.energy.errors import SolutionError
from truckdrone.instances.jsoncheck import Checker, load_json, to_json_value, write_json
from truckdrone.routing.problem import Problem
from truckdrone.routing.solution import Evaluation, Solution, Sortie, Trip
from truckdrone.routing.walks import visit_positions

SOLUTION_FORMAT = "truckdrone-solution"
VERSION = 1
_OP = re.compile(r"S|[LR]\d+")


@dataclass(frozen=True)
class JsonSolution:
    """A parsed solution file.

    Attributes
    ----------
    path : Path
    problem_name : str or None
        The ``problem`` key (informative).
    solution : Solution
    objective_s : float or None
        The writer's objective [s] (informative; ``inf`` for none).
    feasible : bool or None
        The writer's verdict (informative).
    """

    path: Path
    problem_name: str | None
    solution: Solution
    objective_s: float | None
    feasible: bool | None


def read_solution(path, problem: Problem | None = None) -> JsonSolution:
    """Read a ``truckdrone-solution`` file; with ``problem``, check the nodes and drones it names."""
    doc = load_json(path)
    sol = solution_from_dict(doc, path)
    if problem is not None:
        check_against_problem(doc, sol.solution, problem, path)
    return sol


def solution_from_dict(doc, path="<memory>") -> JsonSolution:
    """The decisions of a parsed ``truckdrone-solution`` document."""
    ck = Checker(path)
    ck.header(doc, SOLUTION_FORMAT, VERSION)
    ck.object(doc, "", required=("format", "version"),
              optional=("problem", "truck_route", "sorties", "operation_order", "trips", "objective_s", "feasible"))
    name = None if doc.get("problem") is None else ck.string(doc["problem"], "problem")
    if "truck_route" not in doc and "trips" not in doc:
        ck.fail("truck_route", "missing: a solution has a truck_route, trips or both")
    route = [ck.integer(n, f"truck_route[{k}]", minimum=0)
             for k, n in enumerate(ck.list(doc.get("truck_route", []), "truck_route",
                                           min_len=2 if "truck_route" in doc and "trips" not in doc else 0))]
    trips = []
    for k, t in enumerate(ck.list(doc.get("trips", []), "trips")):
        key = f"trips[{k}]"
        ck.object(t, key, required=("drone", "customers", "start_s"))
        customers = [ck.integer(c, f"{key}.customers[{m}]", minimum=1)
                     for m, c in enumerate(ck.list(t["customers"], f"{key}.customers", min_len=1))]
        trips.append(Trip(ck.integer(t["drone"], f"{key}.drone", minimum=0), tuple(customers),
                          ck.number(t["start_s"], f"{key}.start_s", minimum=0.0)))
    sorties = []
    for k, s in enumerate(ck.list(doc.get("sorties", []), "sorties")):
        key = f"sorties[{k}]"
        ck.object(s, key, required=("drone", "launch", "customers", "recovery"),
                  optional=("speeds_m_s", "launch_visit", "recovery_visit"))
        customers = [ck.integer(c, f"{key}.customers[{m}]", minimum=0)
                     for m, c in enumerate(ck.list(s["customers"], f"{key}.customers", min_len=1))]
        speeds = None
        if "speeds_m_s" in s:
            legs = len(customers) + 1
            speeds = tuple(ck.number(v, f"{key}.speeds_m_s[{m}]", positive=True)
                           for m, v in enumerate(ck.list(s["speeds_m_s"], f"{key}.speeds_m_s", min_len=legs)))
            if len(speeds) != legs:
                ck.fail(f"{key}.speeds_m_s", f"needs one speed per leg ({legs}), got {len(speeds)}")
        sorties.append(Sortie(ck.integer(s["drone"], f"{key}.drone", minimum=0),
                              ck.integer(s["launch"], f"{key}.launch", minimum=0), tuple(customers),
                              ck.integer(s["recovery"], f"{key}.recovery", minimum=0), speeds,
                              ck.integer(s.get("launch_visit", 0), f"{key}.launch_visit", minimum=0),
                              ck.integer(s.get("recovery_visit", 0), f"{key}.recovery_visit", minimum=0)))
    orders = {}
    for node, ops in ck.object(doc.get("operation_order", {}), "operation_order",
                               optional=doc.get("operation_order", {}) or ()).items():
        key = f"operation_order.{node}"
        if not node.isdigit():
            ck.fail(key, f"keys must be node ids (non-negative integers), got {node!r}")
        for m, op in enumerate(ck.list(ops, key)):
            if not isinstance(op, str) or not _OP.fullmatch(op):
                ck.fail(f"{key}[{m}]", f"an operation is \"S\", \"L<drone>\" or \"R<drone>\", got {op!r}")
        orders[int(node)] = tuple(ops)
    objective = None
    if "objective_s" in doc:
        objective = ck.number(doc["objective_s"], "objective_s", null_is_inf=True)
    feasible = None if doc.get("feasible") is None else ck.boolean(doc["feasible"], "feasible")
    return JsonSolution(Path(str(path)), name, Solution(tuple(route), tuple(sorties), orders, tuple(trips)),
                        objective, feasible)


def check_against_problem(doc: dict, solution: Solution, problem: Problem, path) -> None:
    """:class:`SolutionError` (naming the key) for nodes or drones ``problem`` lacks, or a sortie
    recovered before it is launched along the route."""
    c1 = problem.end_depot

    def node_ok(n, key):
        if not 0 <= n <= c1:
            raise SolutionError(path, f"node {n} does not exist in problem {problem.name} (nodes 0..{c1})",
                                field=key)

    for k, n in enumerate(solution.truck_route):
        node_ok(n, f"truck_route[{k}]")
    position = visit_positions(solution.truck_route)
    ids = problem.drone_ids
    for k, s in enumerate(solution.sorties):
        key = f"sorties[{k}]"
        if s.drone not in ids:
            raise SolutionError(path, f"drone {s.drone} is not in problem {problem.name} (drones {ids})",
                                field=f"{key}.drone")
        node_ok(s.launch, f"{key}.launch")
        for m, c in enumerate(s.customers):
            node_ok(c, f"{key}.customers[{m}]")
        node_ok(s.recovery, f"{key}.recovery")
        a, b = position.get((s.launch, s.launch_visit)), position.get((s.recovery, s.recovery_visit))
        if a is not None and b is not None and b < a:
            raise SolutionError(path, f"drone {s.drone} is recovered at node {s.recovery} before it is launched "
                                      f"at node {s.launch} (truck route order)", field=f"{key}.recovery")
        if (s.launch, s.launch_visit) == (s.recovery, s.recovery_visit) and not problem.rules.allow_return_to_launch:
            raise SolutionError(path, f"drone {s.drone} is recovered at its launch node {s.launch}, which rules "
                                      f"{problem.rules.name} do not allow", field=f"{key}.recovery")
    for k, t in enumerate(solution.trips):
        key = f"trips[{k}]"
        if t.drone not in ids:
            raise SolutionError(path, f"drone {t.drone} is not in problem {problem.name} (drones {ids})",
                                field=f"{key}.drone")
        for m, c in enumerate(t.customers):
            node_ok(c, f"{key}.customers[{m}]")
    for node, ops in solution.operation_order.items():
        node_ok(node, f"operation_order.{node}")
        for m, op in enumerate(ops):
            if op != "S" and int(op[1:]) not in ids:
                raise SolutionError(path, f"drone {op[1:]} is not in problem {problem.name} (drones {ids})",
                                    field=f"operation_order.{node}[{m}]")


def solution_to_dict(solution: Solution, problem: Problem | None = None,
                     evaluation: Evaluation | None = None) -> dict:
    """The ``truckdrone-solution`` document of ``solution``."""
    doc = {"format": SOLUTION_FORMAT, "version": VERSION}
    if problem is not None:
        doc["problem"] = problem.name
    doc["truck_route"] = list(solution.truck_route)
    doc["sorties"] = [sortie_record(s) for s in solution.sorties]
    if solution.operation_order:
        doc["operation_order"] = {str(n): list(ops) for n, ops in solution.operation_order.items()}
    if solution.trips or not solution.truck_route:   # a plan without a truck says so by its (maybe empty) trips
        doc["trips"] = [{"drone": t.drone, "customers": list(t.customers), "start_s": t.start_s} for t in solution.trips]
    if evaluation is not None:
        doc["objective_s"] = to_json_value(evaluation.makespan_s if math.isfinite(evaluation.makespan_s)
                                           else math.inf)
        doc["feasible"] = bool(evaluation.feasible)
    return doc


def sortie_record(sortie: Sortie) -> dict:
    """A sortie as JSON writes it: drone, launch, customers, recovery; leg speeds [m/s] and the visits
    of its launch and recovery node where they are given."""
    out = {"drone": sortie.drone, "launch": sortie.launch, "customers": list(sortie.customers),
           "recovery": sortie.recovery}
    if sortie.speeds_m_s is not None:
        out["speeds_m_s"] = list(sortie.speeds_m_s)
    if sortie.launch_visit:
        out["launch_visit"] = sortie.launch_visit
    if sortie.recovery_visit:
        out["recovery_visit"] = sortie.recovery_visit
    return out


def write_solution(path, solution: Solution, problem: Problem | None = None,
                   evaluation: Evaluation | None = None) -> Path:
    """Write ``solution`` (with the problem's name and the evaluation's objective, if given), atomically."""
    return write_json(path, solution_to_dict(solution, problem, evaluation))
