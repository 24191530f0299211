"""Choosing the order of launches, recoveries and the truck's delivery at each stop.

The order at a stop is a decision (``docs/rules.md`` §"Operation order").  This module
searches for the orders that minimise the makespan of a fixed route and fixed
sorties: a forward dynamic programme over the route whose state after a stop
is the truck's departure time and the take-off times of the drones in the air.
States that are no later in every component than another are dominated and
dropped; at most ``beam_width`` states survive per stop.  Without endurance
constraints (which only delay launches) and with an unbounded beam the search
is exact; the evaluator then checks endurance on each candidate, best first.
"""

from __future__ import annotations

from itertools import permutations

from truckdrone.routing.problem import Problem
from truckdrone.routing.round_trips import round_trip_blocks
from truckdrone.routing.solution import Solution

MAX_FULL_PERMUTATION = 6
"""Stops with at most this many operations try every valid order."""


def valid_orders(ops: list[str], ready: dict[str, float] | None = None) -> list[tuple[str, ...]]:
    """Orders of ``ops`` in which a drone relaunched at the stop is recovered first.

    With more than :data:`MAX_FULL_PERMUTATION` operations, recoveries come in
    order of readiness (``ready``: op -> earliest start) and launches follow,
    in every permutation, with the delivery at every possible position.
    """
    def ok(order):
        for o in order:
            if o[0] == "L" and f"R{o[1:]}" in order and order.index(f"R{o[1:]}") > order.index(o):
                return False
        return True

    if len(ops) <= MAX_FULL_PERMUTATION:
        return sorted({p for p in permutations(ops) if ok(p)})
    rec = sorted((o for o in ops if o[0] == "R"), key=lambda o: ((ready or {}).get(o, 0.0), o))
    lau = [o for o in ops if o[0] == "L"]
    serve = [o for o in ops if o[0] == "S"]
    out = set()
    for perm in permutations(lau):
        base = rec + list(perm)
        if serve:
            for pos in range(len(base) + 1):
                cand = tuple(base[:pos] + serve + base[pos:])
                if ok(cand):
                    out.add(cand)
        elif ok(tuple(base)):
            out.add(tuple(base))
    return sorted(out)


def best_orders(problem: Problem, solution: Solution, required: dict[int, list[str]],
                fixed: dict[int, tuple[str, ...]], flight: dict, by_op: dict,
                beam_width: int = 64, n_best: int = 16, end: dict | None = None) -> list[dict[int, tuple[str, ...]]]:
    """Operation orders for every stop, best (smallest makespan) first.

    With ``end`` (sortie -> endurance window [s]) an order whose earliest
    times break a sortie's endurance is dropped; without it endurance is
    ignored (the evaluator's least schedule may then delay launches).

    Parameters
    ----------
    required : dict
        Operations needed at each stop.
    fixed : dict
        Stops whose order is given.
    flight : dict
        Sortie -> take-off-to-touchdown flight time without waiting [s].
    by_op : dict
        (node, op) -> sortie.
    """
    rules = problem.rules
    route = solution.truck_route
    c1 = problem.end_depot
    tau = problem.truck_time_s
    blocks = round_trip_blocks(problem, solution, flight)

    def dur(node, op):
        if op == "S":
            return float(problem.truck_service_s[node])
        dtype = problem.uav(int(op[1:])).type
        return problem.launch_time_s(dtype, node) if op[0] == "L" else float(dtype.recovery_time_s)

    # a state: (h, takeoffs {drone: takeoff time}, orders tuple)
    states = [(0.0, {}, ())]
    prev = None
    for node in route:
        ops = required[node]
        new = []
        for h_prev, takeoff, chosen in states:
            a = 0.0 if prev is None else h_prev + float(tau[prev, node])
            ready = {}
            for op in ops:
                if op[0] == "R":
                    s = by_op[(node, op)]
                    ready[op] = takeoff[s.drone] + flight[s]
            orders = [fixed[node]] if node in fixed else valid_orders(ops, ready)
            for order in orders:
                h, new_takeoff, touchdown = _simulate(node, order, a, ready, takeoff, dur, rules, c1,
                                                      blocks.get(node, {}))
                if end is not None and not _endurance_ok(node, touchdown, takeoff, by_op, end, dur, rules):
                    continue
                new.append((h, new_takeoff, chosen + ((node, order),)))
        states = _prune(new, beam_width)
        prev = node
    states.sort(key=lambda st: st[0])
    return [dict(st[2]) for st in states[:n_best]]


def _endurance_ok(node, touchdown, takeoff, by_op, end, dur, rules) -> bool:
    """Whether every recovery at ``node`` (touchdown times) meets its sortie's endurance window."""
    window = rules.endurance_window
    if window == "flight_plus_recovery":
        return True
    for drone, t_down in touchdown.items():
        s = by_op[(node, f"R{drone}")]
        if window == "takeoff_to_touchdown":
            used = t_down - takeoff[drone]
        elif s.launch == 0:
            continue
        else:
            lag = dur(s.launch, f"L{drone}") if rules.drone_departs_at == "launch_end" else 0.0
            used = t_down + dur(node, f"R{drone}") - (takeoff[drone] - lag)
        if used > end[s] + 1e-6:
            return False
    return True


def _simulate(node, order, a, ready, takeoff, dur, rules, c1, block=None):
    """Times at one stop for one order → (departure, take-offs of drones in the air, touchdowns here).

    ``block`` (drone -> [s]) holds the duration of the drone's round trips at
    the stop: after its recovery there (or the truck's arrival), before its launch.
    """
    block = block or {}
    free = {v: a + d for v, d in block.items() if f"R{v}" not in order}  # drone -> end of its round trips
    new_takeoff = dict(takeoff)
    touchdown = {}
    truck_at_end = not (node == c1 and not rules.require_truck_at_depot)
    truck_waits = not (node == 0 and not rules.require_truck_at_depot)
    chain = a if truck_at_end else 0.0
    serve_end = a
    last = a
    prev = None  # (op, its start without waiting for the drone, its duration) of the chain's last operation
    for op in order:
        d = dur(node, op)
        if op == "S" and not rules.require_driver:
            serve_end = a + d
            continue
        unforced = max(chain, a if truck_at_end else 0.0)
        start = max(unforced, ready.get(op, 0.0))
        if rules.relaunch_overlaps_launch and op[0] == "L" and prev is not None and prev[0] == f"R{op[1:]}":
            start = max(chain - d, prev[1] + prev[2], a if truck_at_end else 0.0)
        if op[0] == "L" and int(op[1:]) in free:
            start = max(start, free[int(op[1:])])
        end = start + d
        chain = end
        prev = (op, unforced, d)
        if op[0] == "L":
            new_takeoff[int(op[1:])] = end if rules.drone_departs_at == "launch_end" else start
            if node == 0 and not rules.depot_launch_holds_truck:
                continue
        elif op[0] == "R":
            new_takeoff.pop(int(op[1:]), None)
            touchdown[int(op[1:])] = start
            if int(op[1:]) in block:
                free[int(op[1:])] = end + block[int(op[1:])]
        last = max(last, end)
    last = max([last, *free.values()])
    if not truck_waits or not truck_at_end:
        return a, new_takeoff, touchdown
    return max(a, last, serve_end), new_takeoff, touchdown


def _prune(states, width):
    """Drop dominated states; keep the ``width`` best by departure time."""
    keyed = {}
    for st in states:
        key = (st[0],) + tuple(sorted(st[1].items()))
        if key not in keyed:
            keyed[key] = st
    items = sorted(keyed.values(), key=lambda st: (st[0], sum(st[1].values())))
    kept = []
    for st in items:
        h, tk = st[0], st[1]
        dominated = False
        for other in kept:
            if other[0] <= h + 1e-12 and all(other[1].get(v, 0.0) <= t + 1e-12 for v, t in tk.items()):
                dominated = True
                break
        if not dominated:
            kept.append(st)
            if len(kept) >= width:
                break
    return kept
