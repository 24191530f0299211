"""Truck routes that reach a node more than once (walks), as plans on an expanded problem.

Under :attr:`routing.problem.Rules.allow_truck_revisits` the truck's route
may list a node again (the start depot 0 included, never the end depot
inside): the truck serves a customer at its first visit and comes back only
to launch or recover a drone.  A sortie names the visit of its launch and
recovery node (:attr:`routing.solution.Sortie.launch_visit`,
``recovery_visit``).

:func:`expand` gives the same plan on a problem with one node per visit:
every later visit becomes a *copy* of its node (same place, travel times and
drone data, no parcel, no service, served by the truck only), numbered after
the customers.  The evaluator schedules that plan, whose rules are then the
usual ones, and maps the schedule back (:func:`restore_schedule`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.solution import Operation, Schedule, Solution, Sortie
from truckdrone.routing.views import take


def revisited(solution: Solution) -> list[int]:
    """Nodes the route reaches more than once before its end (the start depot counts), sorted."""
    seen: set[int] = set()
    again: set[int] = set()
    for n in solution.truck_route[:-1]:
        (again if n in seen else seen).add(n)
    return sorted(again)


def visit_positions(route) -> dict[tuple[int, int], int]:
    """(node, visit) -> its position in ``route`` (visit 0 = the first)."""
    out: dict[tuple[int, int], int] = {}
    seen: dict[int, int] = {}
    for p, n in enumerate(route):
        out[(n, seen.get(n, 0))] = p
        seen[n] = seen.get(n, 0) + 1
    return out


def visit_counts(solution: Solution) -> dict[int, int]:
    """How often the route reaches each node."""
    out: dict[int, int] = {}
    for n in solution.truck_route:
        out[n] = out.get(n, 0) + 1
    return out


@dataclass(frozen=True)
class Expansion:
    """A walk's plan on the problem with one node per visit.

    Attributes
    ----------
    problem : Problem
        Nodes 0..c as before, the copies c + 1 … c + m, the end depot c + m + 1.
    solution : Solution
        The plan in those nodes (operation orders of first visits kept).
    original : ndarray of int
        The node of the given problem every node stands for.
    sorties : dict
        The given sortie of every expanded one.
    """

    problem: Problem
    solution: Solution
    original: np.ndarray
    sorties: dict

    def node(self, expanded: int) -> int:
        """The given problem's node of an expanded node."""
        return int(self.original[expanded])

    def is_copy(self, expanded: int) -> bool:
        """Whether an expanded node is a later visit."""
        return int(self.original[-1]) - 1 < expanded < len(self.original) - 1     # original[-1]: the end depot c + 1


def expand(problem: Problem, solution: Solution) -> Expansion:
    """The plan of a walk on the problem with one node per visit (see the module's description).

    Every sortie's visits must exist on the route (:func:`visit_errors`).
    """
    c = problem.n_customers
    route = solution.truck_route
    copies: list[int] = []
    ids: dict[tuple[int, int], int] = {}
    seen: dict[int, int] = {}
    steps = []
    for n in route[:-1]:
        k = seen.get(n, 0)
        seen[n] = k + 1
        if k == 0:
            ids[(n, 0)] = n
        else:
            copies.append(n)
            ids[(n, k)] = c + len(copies)
        steps.append(ids[(n, k)])
    end = c + 1 + len(copies)
    ids[(route[-1], 0)] = end
    steps.append(end)
    idx = np.array([*range(c + 1), *copies, problem.end_depot], dtype=int)
    copy = np.zeros(len(idx), dtype=bool)
    copy[c + 1:end] = True
    big = take(problem, idx, problem.uavs)
    service = np.where(copy, 0.0, big.truck_service_s)
    changes = dict(truck_service_s=service, parcel_kg=np.where(copy, 0.0, big.parcel_kg),
                   drone_eligible=np.where(copy, False, big.drone_eligible))
    for name, free in (("drone_service_s", 0.0), ("ready_s", 0.0), ("due_s", np.inf)):
        value = getattr(big, name)
        if value is not None:
            changes[name] = np.where(copy, free, value)
    expanded = replace(big, **changes)
    node = (lambda n, k: ids.get((n, k), end if n == problem.end_depot else n))
    sorties = [Sortie(s.drone, node(s.launch, s.launch_visit), s.customers, node(s.recovery, s.recovery_visit),
                      s.speeds_m_s) for s in solution.sorties]
    orders = {node(n, 0): o for n, o in solution.operation_order.items() if (n, 0) in ids}
    walk = Solution(tuple(steps), tuple(sorties), orders, solution.trips)
    return Expansion(expanded, walk, idx, dict(zip(sorties, solution.sorties)))


def visit_errors(problem: Problem, solution: Solution) -> list[str]:
    """What keeps a plan from being expanded: a walk the rules do not allow, a node that does not
    exist, a sortie naming a visit the route does not make."""
    out = []
    c1 = problem.end_depot
    again = revisited(solution)
    if again and not problem.rules.allow_truck_revisits:
        out.append(f"truck route: node {again[0]} is visited twice, which rules {problem.rules.name} do not allow "
                   f"(allow_truck_revisits)")
    route = solution.truck_route
    for n in route:
        if not 0 <= n <= c1:
            out.append(f"truck route: node {n} does not exist (nodes are 0..{c1})")
    if again and (route[0] != 0 or route[-1] != c1 or c1 in route[:-1]):
        out.append(f"truck route must start at depot 0 and end at end depot {c1}, which it reaches once")
    counts = visit_counts(solution)
    for s in solution.sorties:
        label = f"sortie (drone {s.drone}, {s.launch}→{'→'.join(map(str, s.customers))}→{s.recovery})"
        bad = [n for n in s.stops if not 0 <= n <= c1]
        if bad:
            out.append(f"{label}: node {bad[0]} does not exist (nodes are 0..{c1})")
        for what, n, k in (("launch", s.launch, s.launch_visit), ("recovery", s.recovery, s.recovery_visit)):
            if k < 0 or (k > 0 and k >= counts.get(n, 0)):
                out.append(f"{label}: {what}_visit {k}, but the route reaches node {n} {counts.get(n, 0)} time(s)")
    return out


def restore_schedule(expansion: Expansion, schedule: Schedule) -> Schedule:
    """A schedule of the expanded plan in the given problem's nodes and sorties."""
    node = expansion.node
    arrival: dict[int, float] = {}
    departure: dict[int, float] = {}
    visits = tuple((node(n), a, d) for n, a, d in schedule.visits)
    for n, a, d in visits:
        arrival.setdefault(n, a)
        departure[n] = d
    ops = tuple(Operation(node(o.node), o.op, o.start_s, o.end_s) for o in schedule.operations
                if not (o.op == "S" and expansion.is_copy(o.node)))          # a later visit serves no one
    timings = tuple(replace(t, sortie=expansion.sorties[t.sortie]) for t in schedule.sorties)
    return Schedule(arrival, departure, ops, timings, schedule.makespan_s, visits)
