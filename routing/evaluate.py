"""The independent evaluator: least schedule and every rule check for given decisions.

Given a route, sorties and (optionally) the operation order at each stop,
every timing rule of ``docs/rules.md`` §"Timing at a stop" is a difference constraint
``t_b ≥ t_a + w``; endurance is a backward edge ``T ≥ D − End``.  The least
solution (all times as early as possible, a₀ = 0) is found by longest paths
(:func:`least_schedule`: forward sweeps in route order plus relaxation of the
backward edges, Bellman–Ford style; a positive cycle means the order cannot
meet the endurance).  Its makespan is the minimum for those decisions.

When a stop has no operation order, :func:`evaluate` searches for the best one
(:mod:`routing.operation_order`).
"""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np

from truckdrone.routing.multitrip.evaluate import evaluate as evaluate_trips
from truckdrone.routing.multitrip.solution import MultiTripSolution
from truckdrone.routing.problem import Problem
from truckdrone.routing.round_trips import round_trip_blocks, round_trip_s, round_trips
from truckdrone.routing.solution import Evaluation, Operation, Schedule, Solution, Sortie, SortieTiming
from truckdrone.routing.views import based_part, local_trips, truck_part
from truckdrone.routing.walks import expand, restore_schedule, revisited, visit_errors
from truckdrone.routing import sorties as sortie_energy
from truckdrone.routing.speeds import SortieSpeeds, policy_speeds

TOL_S = 1e-5
"""Tolerance for time comparisons [s] (the archive prints 6 decimals)."""


def check_structure(problem: Problem, solution: Solution, elsewhere: dict[int, int] | None = None) -> tuple[list[str], list[str]]:
    """Rule checks that need no times.

    ``elsewhere`` counts the visits of based drones' trips to each customer,
    which the coverage check adds to the truck's and the sorties'.

    Returns
    -------
    fatal : list of str
        Violations that make a schedule meaningless (bad route, sortie not on it …).
    other : list of str
        Violations that still allow a schedule (capacity, eligibility, coverage).
    """
    fatal: list[str] = []
    other: list[str] = []
    c1 = problem.end_depot
    route = solution.truck_route
    if len(route) < 2 or route[0] != 0 or route[-1] != c1:
        fatal.append(f"truck route must start at depot 0 and end at end depot {c1}, got {list(route)[:3]}…{list(route)[-2:]}")
    for n in route:
        if not 0 <= n <= c1:
            fatal.append(f"truck route: node {n} does not exist (nodes are 0..{c1})")
    inner = [n for n in route[1:-1]]
    if 0 in inner or c1 in inner:
        fatal.append("truck route: a depot appears inside the route")
    seen = set()
    for n in route:
        if n in seen:
            fatal.append(f"truck route: node {n} is visited twice")
        seen.add(n)
    position = {n: p for p, n in enumerate(route)}
    ids = set(problem.drone_ids)
    served: dict[int, int] = {}
    for n in inner:
        served[n] = served.get(n, 0) + 1
    per_drone: dict[int, list[Sortie]] = {}
    trips: list[Sortie] = []
    for s in solution.sorties:
        label = f"sortie (drone {s.drone}, {s.launch}→{'→'.join(map(str, s.customers))}→{s.recovery})"
        if s.drone not in ids:
            fatal.append(f"{label}: no drone {s.drone} (drones are {sorted(ids)})")
            continue
        if not s.customers:
            fatal.append(f"{label}: serves no customer")
            continue
        bad = [n for n in s.stops if not 0 <= n <= c1]
        if bad:
            fatal.append(f"{label}: node {bad[0]} does not exist (nodes are 0..{c1})")
            continue
        round_trip = s.launch == s.recovery
        if round_trip and not problem.rules.allow_return_to_launch:
            fatal.append(f"{label}: returns to its launch node {s.launch}, which rules {problem.rules.name} "
                         f"do not allow")
        elif round_trip and s.launch in (0, c1) and not problem.rules.require_truck_at_depot:
            fatal.append(f"{label}: a round trip from a depot needs the truck there (require_truck_at_depot)")
        if s.launch == c1 and not round_trip:
            fatal.append(f"{label}: cannot launch at the end depot")
        if s.recovery == 0 and not round_trip:
            fatal.append(f"{label}: cannot be recovered at the start depot")
        if s.launch not in position:
            fatal.append(f"{label}: launch node {s.launch} is not on the truck route")
        if s.recovery not in position and not round_trip:
            fatal.append(f"{label}: recovery node {s.recovery} is not on the truck route")
        if s.launch in position and s.recovery in position and position[s.launch] >= position[s.recovery] \
                and not round_trip:
            fatal.append(f"{label}: recovered at or before its launch along the route")
        dtype = problem.uav(s.drone).type
        for j in s.customers:
            if j in (0, c1):
                fatal.append(f"{label}: a depot is not a customer")
                continue
            if j == s.launch or j == s.recovery:
                fatal.append(f"{label}: customer {j} is also its launch or recovery node")
            served[j] = served.get(j, 0) + 1
            if not problem.drone_eligible[j]:
                other.append(f"{label}: customer {j} may not be served by a drone")
        load = float(sum(problem.parcel_kg[j] for j in s.customers if 0 < j < c1))
        if load > dtype.capacity_kg + 1e-9:
            other.append(f"{label}: parcels of {load:.4g} kg exceed the drone's capacity {dtype.capacity_kg:.4g} kg")
        if s.launch == 0 and s.recovery == c1 and not problem.rules.allow_depot_round_trip:
            other.append(f"{label}: a depot round trip is not allowed under rules {problem.rules.name}")
        msg = check_speeds(problem, s)
        if msg:
            (other if msg.startswith("speeds:") else fatal).append(f"{label}: {msg}")
        (trips if round_trip else per_drone.setdefault(s.drone, [])).append(s)
    for j in problem.customers:
        k = served.get(j, 0) + (elsewhere or {}).get(j, 0)
        if k == 0:
            other.append(f"customer {j} is never served")
        elif k > 1:
            other.append(f"customer {j} is served {k} times")
    if fatal:
        return fatal, other
    for v, lst in per_drone.items():
        lst.sort(key=lambda s: position[s.launch])
        for a, b in zip(lst, lst[1:]):
            if position[b.launch] < position[a.recovery]:
                fatal.append(f"drone {v}: sortie launched at {b.launch} overlaps the sortie recovered at {a.recovery}")
        launches = [s.launch for s in lst]
        recoveries = [s.recovery for s in lst]
        for name, nodes in (("launched", launches), ("recovered", recoveries)):
            dup = {n for n in nodes if nodes.count(n) > 1}
            if dup:
                fatal.append(f"drone {v}: {name} more than once at node {min(dup)}")
    for t in trips:
        for s in per_drone.get(t.drone, ()):
            if position[s.launch] < position[t.launch] < position[s.recovery]:
                fatal.append(f"drone {t.drone}: round trip from node {t.launch} while it is on the sortie "
                             f"launched at {s.launch} and recovered at {s.recovery}")
    return fatal, other


SPEED_TOL_M_S = 0.005
"""How far a leg's speed may lie from its fixed policy's speed [m/s] (files round speeds to 0.01 m/s).
A speed may exceed its bounds by 1e-6 of them (leg speeds recovered from times printed to 12 digits)."""


def check_speeds(problem: Problem, sortie: Sortie) -> str | None:
    """What is wrong with the leg speeds a sortie names, or None.

    A message starting ``"speeds:"`` still allows a schedule; others do not.
    """
    if sortie.speeds_m_s is None:
        return None
    sp = problem.uav(sortie.drone).type.speeds
    legs = len(sortie.stops) - 1
    if sp is None:
        return "names leg speeds, but its drone type's legs take their tabulated times (no speed bounds)"
    if len(sortie.speeds_m_s) != legs:
        return f"names {len(sortie.speeds_m_s)} leg speeds for {legs} legs"
    if not all(math.isfinite(v) and v > 0 for v in sortie.speeds_m_s):
        return f"leg speeds must be positive and finite, got {list(sortie.speeds_m_s)}"
    for leg, v in enumerate(sortie.speeds_m_s):
        if not sp.min_m_s * (1 - 1e-6) <= v <= sp.max_m_s * (1 + 1e-6):
            return f"speeds: leg {leg + 1} at {v:.6g} m/s is outside [{sp.min_m_s:g}, {sp.max_m_s:g}] m/s"
    dtype = problem.uav(sortie.drone).type
    fixed = policy_speeds(problem, dtype, [np.array([n]) for n in sortie.stops])
    if fixed is not None:
        for leg, (v, want) in enumerate(zip(sortie.speeds_m_s, fixed[0])):
            if abs(v - want) > SPEED_TOL_M_S + 1e-9 * want:
                return (f"speeds: leg {leg + 1} at {v:.6g} m/s, but the policy {sp.policy} flies it at "
                        f"{want:.6g} m/s")
    return None


def required_operations(problem: Problem, solution: Solution) -> dict[int, list[str]]:
    """The operations each stop of the route needs, in a canonical order (R…, S, L…)."""
    c1 = problem.end_depot
    ops: dict[int, list[str]] = {n: [] for n in solution.truck_route}
    for s in solution.sorties:
        if s.launch == s.recovery:
            continue
        ops[s.recovery].append(f"R{s.drone}")
        ops[s.launch].append(f"L{s.drone}")
    for n in solution.truck_route:
        if n not in (0, c1):
            ops[n].append("S")
    for n, lst in ops.items():
        lst.sort(key=lambda o: ("RSL".index(o[0]), o))
    return ops


def check_order(node: int, order, required) -> str | None:
    """A message if ``order`` is not a valid ordering of ``required`` at ``node``."""
    if sorted(order) != sorted(required):
        return f"operation order at node {node}: {list(order)} does not match the operations there {sorted(required)}"
    for o in order:
        if o[0] == "L" and f"R{o[1:]}" in order and order.index(f"R{o[1:]}") > order.index(o):
            return f"operation order at node {node}: drone {o[1:]} is launched before it is recovered there"
    return None


def _prepare(problem: Problem, solution: Solution) -> tuple[dict, dict, dict, dict]:
    """Endurance window and flight time of every sortie, the sortie per (node, op), chosen-speed frontiers.

    A sortie that names no speeds under a chosen speed policy gets the
    shortest flight and the longest window the battery allows at any speeds
    (:class:`routing.speeds.SortieSpeeds`); its speeds are chosen for the
    window of the schedule (:func:`_flown`).
    """
    end, flight, by_op, frontier = {}, {}, {}, {}
    groups: dict[tuple, list[Sortie]] = {}
    for s in solution.sorties:
        dtype = problem.uav(s.drone).type
        chosen = s.speeds_m_s is None and dtype.speeds is not None and dtype.speeds.policy in ("variable", "endurance")
        groups.setdefault((dtype, len(s.customers), s.speeds_m_s is not None, chosen), []).append(s)
    for (dtype, _, named, chosen), lst in groups.items():
        stops = [np.array([s.stops[a] for s in lst]) for a in range(len(lst[0].stops))]
        if chosen:
            speeds = np.full((len(lst), len(stops) - 1), dtype.speeds.max_m_s)
            frontiers = SortieSpeeds(problem, dtype, stops)
            for k, s in enumerate(lst):
                frontier[s] = (frontiers, k)
        elif named:
            speeds = np.array([s.speeds_m_s for s in lst])
        else:
            speeds = policy_speeds(problem, dtype, stops)
        ends = sortie_energy.endurance_s(problem, dtype, stops, speeds)
        flights = sortie_energy.flight_time_s(problem, dtype, stops, speeds)
        for k, (s, e, f) in enumerate(zip(lst, ends, flights)):
            end[s], flight[s] = float(e), float(f)
            if chosen and math.isfinite(frontiers.flight_s[k]):
                end[s], flight[s] = float(frontiers.window_s[k]), float(frontiers.flight_s[k])
    for s in solution.sorties:
        if s.launch != s.recovery:
            by_op[(s.launch, f"L{s.drone}")] = s
            by_op[(s.recovery, f"R{s.drone}")] = s
    return end, flight, by_op, frontier


def _flown(problem: Problem, sortie: Sortie, window_s: float, frontier: dict) -> tuple[float, ...] | None:
    """The leg speeds a sortie flies for its take-off-to-touchdown window (None: tabulated legs)."""
    dtype = problem.uav(sortie.drone).type
    if sortie.speeds_m_s is not None:
        return sortie.speeds_m_s
    if sortie in frontier:
        table, k = frontier[sortie]
        return table.choose(k, window_s, dtype.speeds.policy)
    fixed = policy_speeds(problem, dtype, [np.array([n]) for n in sortie.stops])
    return None if fixed is None else tuple(float(v) for v in fixed[0])


def least_schedule(problem: Problem, solution: Solution, orders: dict[int, tuple[str, ...]],
                   end: dict, flight: dict, by_op: dict, with_endurance: bool = True):
    """Earliest times for the given decisions and operation orders.

    Returns
    -------
    times : dict or None
        ``("a", p)``, ``("h", p)`` for arrival/departure at route position p and
        ``("s", node, op)`` for operation starts [s]; None if a positive cycle
        (endurance that cannot be met with these orders) exists.
    """
    rules = problem.rules
    route = solution.truck_route
    c1 = problem.end_depot
    tau = problem.truck_time_s
    # variables in topological order; forward edges as (src, dst, weight) lists per dst
    order_vars: list = []
    incoming: dict = {}
    backward: list = []

    def edge(a, b, w):
        incoming.setdefault(b, []).append((a, w))

    def duration(node, op):
        kind = op[0]
        if kind == "S":
            return float(problem.truck_service_s[node])
        dtype = problem.uav(int(op[1:])).type
        return problem.launch_time_s(dtype, node) if kind == "L" else float(dtype.recovery_time_s)

    blocks = round_trip_blocks(problem, solution, flight)
    for p, node in enumerate(route):
        a = ("a", p)
        order_vars.append(a)
        if p > 0:
            edge(("h", p - 1), a, float(tau[route[p - 1], node]))
        ops = orders[node]
        block = blocks.get(node, {})
        for v in block:  # round trips of drone v at this stop start ("w", node, v) after its recovery here
            if f"R{v}" not in ops:
                order_vars.append(("w", node, v))
                edge(a, ("w", node, v), 0.0)
        truck_free = not (node == 0 and not rules.require_truck_at_depot)
        prev_driver = None
        prev_handling = None
        ready = {}  # op -> edges that bound its start other than the drone's arrival
        for op in ops:
            var = ("s", node, op)
            order_vars.append(var)
            kind = op[0]
            ready[op] = []
            at_end_without_truck = node == c1 and not rules.require_truck_at_depot
            if not at_end_without_truck:
                edge(a, var, 0.0)
                ready[op].append((a, 0.0))
            if rules.require_driver or kind == "S":
                chain = prev_driver if rules.require_driver else None
            else:
                chain = prev_handling
            if chain is not None:
                d_chain = duration(node, chain[2])
                if rules.relaunch_overlaps_launch and kind == "L" and chain[2] == f"R{op[1:]}":
                    # Murray & Chu: s_L may overlap the wait for the drone recovered just before
                    edge(chain, var, d_chain - duration(node, op))
                    for src, w in ready[chain[2]]:
                        edge(src, var, w + d_chain)
                else:
                    edge(chain, var, d_chain)
                ready[op].append((chain, d_chain))
            if rules.require_driver:
                prev_driver = var
            elif kind != "S":
                prev_handling = var
            if kind != "S" and int(op[1:]) in block:
                w = ("w", node, int(op[1:]))
                if kind == "R":
                    order_vars.append(w)
                    edge(a, w, 0.0)
                    edge(var, w, duration(node, op))
                else:
                    edge(w, var, block[int(op[1:])])
            if kind == "R":
                s = by_op[(node, op)]
                takeoff_src = ("s", s.launch, f"L{s.drone}")
                lag = duration(s.launch, f"L{s.drone}") if rules.drone_departs_at == "launch_end" else 0.0
                edge(takeoff_src, var, lag + flight[s])
                if with_endurance and math.isfinite(end[s]):
                    if rules.endurance_window == "takeoff_to_touchdown":
                        backward.append((var, takeoff_src, -lag - end[s]))
                    elif rules.endurance_window == "launch_to_recovery_end" and s.launch != 0:
                        backward.append((var, takeoff_src, duration(node, op) - end[s]))
        h = ("h", p)
        order_vars.append(h)
        edge(a, h, 0.0)
        if truck_free and not (node == c1 and not rules.require_truck_at_depot):
            for op in ops:
                if node == 0 and op[0] == "L" and not rules.depot_launch_holds_truck:
                    continue
                edge(("s", node, op), h, duration(node, op))
            for v, d in block.items():
                edge(("w", node, v), h, d)
    times = {v: 0.0 for v in order_vars}
    for _ in range(len(backward) + 2):
        for v in order_vars:
            best = times[v]
            for src, w in incoming.get(v, ()):
                t = times[src] + w
                if t > best:
                    best = t
            times[v] = best
        changed = False
        for src, dst, w in backward:
            t = times[src] + w
            if t > times[dst] + 1e-9:
                times[dst] = t
                changed = True
        if not changed:
            return times
    return None


def _makespan(problem: Problem, solution: Solution, times, orders) -> float:
    p = len(solution.truck_route) - 1
    if problem.rules.require_truck_at_depot:
        return times[("h", p)]
    return times[("a", p)]


def evaluate(problem: Problem, solution: Solution, beam_width: int = 64) -> Evaluation:
    """Least schedule of ``solution`` and every rule check, for any fleet.

    The truck and its carried drones get their least schedule
    (:func:`evaluate_truck`); every trip of a based drone is re-flown by the
    multi-trip evaluator (:func:`truckdrone.routing.multitrip.evaluate.evaluate`);
    every customer must be served exactly once by one of them.  The makespan
    is when the last vehicle is back.

    Parameters
    ----------
    problem : Problem
    solution : Solution
        Stops without an operation order get the best one found (see
        :func:`routing.operation_order.best_orders`).
    beam_width : int
        States kept per stop in that search.

    Returns
    -------
    Evaluation
    """
    if not problem.based and not solution.trips:
        return evaluate_truck(problem, solution, beam_width)
    violations: list[str] = []
    based = {u.id for u in problem.based}
    trips = [t for t in solution.trips if t.drone in based]
    for t in solution.trips:
        if t.drone not in based:
            violations.append(f"trip {list(t.customers)}: no based drone {t.drone} (based drones are {sorted(based)})")
    visits: dict[int, int] = {}
    for t in trips:
        for c in t.customers:
            visits[c] = visits.get(c, 0) + 1
    reports: tuple = ()
    trips_end = 0.0
    if problem.based:
        part = based_part(problem)
        known = set(range(1, problem.n_customers + 1))
        bad = [t for t in trips if not t.customers or any(c not in known for c in t.customers)]
        for t in bad:
            violations.append(f"drone {t.drone}: trip {list(t.customers)} names no customer or a node that is not one")
        good = [t for t in trips if t not in bad]
        elsewhere = frozenset(known - set(visits)) if problem.has_truck else frozenset()
        mt = evaluate_trips(part.problem, MultiTripSolution(local_trips(part, good)), elsewhere)
        violations.extend(_relabel(mt.violations, part.drone_ids))
        reports = tuple(replace(r, drone=part.drone_ids[r.drone]) for r in mt.trips)
        trips_end = mt.makespan_s
    if problem.has_truck:
        truck = evaluate_truck(truck_part(problem).problem, solution, beam_width, elsewhere=visits)
        violations = list(truck.violations) + violations
        makespan = max(truck.makespan_s, trips_end)
        return Evaluation(makespan, not violations, tuple(violations), truck.schedule, truck.operation_order, reports)
    if solution.truck_route or solution.sorties:
        violations.insert(0, "the problem has no truck: the plan may hold trips only")
    schedule = Schedule({}, {}, (), (), trips_end)
    return Evaluation(trips_end, not violations, tuple(violations), schedule, {}, reports)


def _relabel(messages, drone_ids) -> list[str]:
    """Messages of the multi-trip evaluator with its drone numbers 0..K-1 replaced by the problem's ids."""
    def swap(m):
        return f"drone {drone_ids[int(m.group(1))]}"
    return [re.sub(r"drone (\d+)", swap, msg) for msg in messages]


def evaluate_truck(problem: Problem, solution: Solution, beam_width: int = 64,
                   elsewhere: dict[int, int] | None = None) -> Evaluation:
    """Least schedule and rule checks of the truck and its carried drones.

    ``elsewhere`` counts the customers' visits by based drones (see :func:`check_structure`).
    """
    from truckdrone.routing.operation_order import best_orders

    if revisited(solution) or any(s.launch_visit or s.recovery_visit for s in solution.sorties):
        fatal = visit_errors(problem, solution)
        if fatal:
            return Evaluation(math.inf, False, tuple(fatal), None, {})
        if revisited(solution):
            return _evaluate_walk(problem, solution, beam_width, elsewhere)
    fatal, other = check_structure(problem, solution, elsewhere)
    if fatal:
        return Evaluation(math.inf, False, tuple(fatal + other), None, {})
    required = required_operations(problem, solution)
    orders: dict[int, tuple[str, ...]] = {}
    violations = list(other)
    for node, order in solution.operation_order.items():
        if node not in required:
            violations.append(f"operation order given for node {node}, which is not on the truck route")
            continue
        msg = check_order(node, order, required[node])
        if msg:
            return Evaluation(math.inf, False, tuple(violations + [msg]), None, {})
        orders[node] = tuple(order)
    end, flight, by_op, frontier = _prepare(problem, solution)
    missing = [n for n in solution.truck_route if n not in orders]
    if missing:
        candidates = best_orders(problem, solution, required, orders, flight, by_op, beam_width, end=end)
        candidates += best_orders(problem, solution, required, orders, flight, by_op, beam_width)
    else:
        candidates = [orders]
    best = None
    for cand in candidates:
        times = least_schedule(problem, solution, cand, end, flight, by_op)
        if times is not None:
            span = _makespan(problem, solution, times, cand)
            if best is None or span < best[0] - 1e-9:
                best = (span, cand, times)
    if best is not None:
        _, orders, times = best
    else:
        orders = candidates[0]
        times = least_schedule(problem, solution, orders, end, flight, by_op, with_endurance=False)
        violations.append("endurance: no schedule meets every sortie's endurance with these operation orders")
    schedule, energy_violations = _build_schedule(problem, solution, orders, times, end, flight, frontier)
    violations.extend(energy_violations)
    return Evaluation(schedule.makespan_s, not violations, tuple(violations), schedule, orders)


def _evaluate_walk(problem: Problem, solution: Solution, beam_width: int, elsewhere) -> Evaluation:
    """A route that reaches a node twice, evaluated as its plan on the problem with one node per visit
    (:func:`routing.walks.expand`); messages and the schedule name the given nodes."""
    ex = expand(problem, solution)
    ev = evaluate_truck(ex.problem, ex.solution, beam_width, elsewhere)
    name = (lambda m: str(ex.node(int(m.group(0)))))
    violations = tuple(re.sub(r"(?<=node )\d+|\d+(?=→)|(?<=→)\d+|(?<=at )\d+", name, v) for v in ev.violations)
    schedule = None if ev.schedule is None else restore_schedule(ex, ev.schedule)
    last = len(ex.original) - 1
    orders = {ex.node(n): o for n, o in ev.operation_order.items() if n <= problem.n_customers or n == last}
    return Evaluation(ev.makespan_s, ev.feasible, violations, schedule, orders, ev.trips)


def _build_schedule(problem, solution, orders, times, end, flight, frontier):
    rules = problem.rules
    route = solution.truck_route
    violations = []
    ops = []
    for node in route:
        for op in orders[node]:
            start = times[("s", node, op)]
            kind = op[0]
            if kind == "S":
                dur = float(problem.truck_service_s[node])
            else:
                dtype = problem.uav(int(op[1:])).type
                dur = problem.launch_time_s(dtype, node) if kind == "L" else float(dtype.recovery_time_s)
            ops.append(Operation(node, op, start, start + dur))
    op_end = {(o.node, o.op): o.end_s for o in ops}
    op_start = {(o.node, o.op): o.start_s for o in ops}
    trip_times = {}  # round trip -> (start, take-off, touchdown, end) [s]
    for node, by_drone in round_trips(solution).items():
        for v, lst in by_drone.items():
            start = times[("w", node, v)]
            for s in lst:
                takeoff, touchdown, done = (start + t for t in round_trip_s(problem, s, flight[s]))
                trip_times[s] = (start, takeoff, touchdown, done)
                ops.append(Operation(node, f"W{v}", start, done))
                start = done
    timings = []
    for s in solution.sorties:
        dtype = problem.uav(s.drone).type
        l_key = (s.launch, f"L{s.drone}")
        if s in trip_times:
            takeoff, touchdown = trip_times[s][1:3]
        else:
            takeoff = op_end[l_key] if rules.drone_departs_at == "launch_end" else op_start[l_key]
            touchdown = op_start[(s.recovery, f"R{s.drone}")]
        stops = s.stops
        speeds = _flown(problem, s, touchdown - takeoff, frontier)
        one = [np.array([n]) for n in stops]
        flown = None if speeds is None else np.array([speeds])
        if s in frontier:
            e = float(sortie_energy.endurance_s(problem, dtype, one, flown)[0])
            f = float(sortie_energy.flight_time_s(problem, dtype, one, flown)[0])
        else:
            e, f = end[s], flight[s]
        profile = sortie_energy.route_flight_profile(problem, dtype, one, flown)
        arrivals, departures = [], []
        t = takeoff
        segment = 0
        for a in range(len(s.customers)):
            t += float(profile.duration_s[0, segment:segment + 3].sum())
            arrivals.append(t)
            t += dtype.service_time_s
            departures.append(t)
            segment += 4
        hover = max(touchdown - takeoff - f, 0.0)
        if rules.endurance_window == "takeoff_to_touchdown":
            used = touchdown - takeoff
        elif rules.endurance_window == "flight_plus_recovery":
            used = f + dtype.recovery_time_s
        elif s in trip_times:
            used = trip_times[s][3] - trip_times[s][0]
        elif s.launch != 0:
            used = op_end[(s.recovery, f"R{s.drone}")] - op_start[l_key]
        else:
            used = f + problem.launch_time_s(dtype, 0) + dtype.recovery_time_s
        slack = e - used
        label = f"sortie (drone {s.drone}, {s.launch}→{'→'.join(map(str, s.customers))}→{s.recovery})"
        if e == -math.inf:
            what = "endurance" if dtype.model.kind == "limit" else "energy"
            violations.append(f"{label}: {what}: the flight alone ({f:.3f} s) exceeds what the drone's "
                              f"{dtype.model.name} model and battery allow" + (" at any speed" if s in frontier else ""))
        elif slack < -TOL_S:
            violations.append(f"{label}: endurance: needs {used:.3f} s but the window is {e:.3f} s "
                              f"(hover {hover:.3f} s counted)" if rules.endurance_window == "takeoff_to_touchdown"
                              else f"{label}: endurance: needs {used:.3f} s but the limit is {e:.3f} s")
        energy = float(sortie_energy.profile_energy_j(dtype, profile, hover)[0])
        cruise = profile.ground_speed_m_s[0, 1::4]
        timings.append(SortieTiming(s, takeoff, touchdown, tuple(arrivals), tuple(departures), hover, e, slack, energy,
                                    tuple(float(v) for v in cruise)))
    arrival = {n: times[("a", p)] for p, n in enumerate(route)}
    departure = {n: times[("h", p)] for p, n in enumerate(route)}
    visits = tuple((n, times[("a", p)], times[("h", p)]) for p, n in enumerate(route))
    makespan = _makespan(problem, solution, times, orders)
    return Schedule(arrival, departure, tuple(ops), tuple(timings), makespan, visits), violations
