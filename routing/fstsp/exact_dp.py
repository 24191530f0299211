"""Exact dynamic programme for one drone (FSTSP) when the driver does every operation.

With one drone, ``require_driver`` and ``require_truck_at_depot``, a plan
splits at the moments the drone is back on the truck: in between, the truck
either drives one arc alone or carries out one *operation* — launch at i, the
drone serves j while the truck drives a path i → W → k serving every
customer of W, recovery at k.  Nothing else happens during an operation
(there is one drone), and a state is described by

* U, the customers served so far (truck or drone), n, the truck's node, and
  whether the truck's delivery at n is still to do (``P``) or done (``D``);
* its value, the earliest time the driver is free there with the drone on
  board.  The rest of the plan only depends on the state, and every later
  time moves with that one (all rules are differences of times), so the
  earliest time is the only label to keep.

Transitions: the delivery at n (P → D, +σ_n); a truck arc n → m (from D);
an operation from P (launch, then the delivery at i) or D (launch only),
with the path through W the shortest Hamiltonian path (Held–Karp from every
start; a shorter path never hurts: it advances the recovery and shortens
any hover), ending at k either with the delivery before the recovery (→ D)
or the recovery first (→ P, the delivery or a relaunch comes next) — the
three orders of R, S and L a relaunch stop can have.  Under rules with round
trips (:attr:`routing.problem.Rules.allow_return_to_launch`) a *block* of
round trips J ⊆ unserved from the truck's node takes Σ_J of their durations
(:func:`routing.round_trips.round_trip_s`): D → D, P → P (the block, then the
launch and the delivery) or P → D (the delivery alongside the block, which
ends after the longer of the two) — the evaluator's block, which starts when
the drone is on the truck there and ends before its next launch.  A block at
the end depot is never needed: one at the start depot takes as long.
Under :attr:`routing.problem.Rules.allow_truck_revisits` (walks) an operation
may also end at a node visited before (i → W → i included: the drone flies the
round trip i → j → i while the truck tours W), or at the depot before the
last one (the state's node is then 0), and a D state moves along truck arcs
between visited nodes (a shortest-path closure over the nodes of U); at a
node visited before the operation ends with the recovery alone, in D.
Under Murray & Chu's ``relaunch_overlaps_launch`` a relaunch may overlap the
wait for the drone recovered just before it, so an operation that ends with
the recovery first also leads to a state Q labelled with the earliest start
of that relaunch (max(end of recovery − s_L, arrival + s_R)), from which only
the relaunch (then the delivery) may follow.  The endurance test
of the rules is exact per transition: delaying a launch to meet it (the
evaluator's backward edge) would delay the truck by as much, so it never
helps.  The objective is the truck's arrival at c + 1 (after its last arc)
or the end of the last recovery there.

An operation's duration does not depend on when it starts (every rule is a
difference of times), so the best operation of every (start i, served set
S = W + j, end k) is tabulated once (:func:`routing.fstsp.exact_dp_loops.tables`, the least over j), and
a state's operations are one look-up per (k, S).  The loops are compiled
(numba) and run a few hundred sets U per call between checks of the
deadline.  Run time grows as 3^c · c² (:func:`estimated_s`; about 10 s at 16
customers on one core), memory as 2^c · c² (:func:`memory_bytes`).
"""

from __future__ import annotations

import time

import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.round_trips import round_trip_s
from truckdrone.routing.solution import Solution, Sortie
from truckdrone.routing.sortie_table import sortie_table

DP_MAX_CUSTOMERS = 19
"""Largest number of customers the dynamic programme takes on (see :data:`DP_MEMORY_BYTES`)."""

DP_MEMORY_BYTES = 3.5 * 2 ** 30
"""Most memory the programme's tables may take [bytes] (:func:`memory_bytes`): 19 customers without
truck service times, 17 with them."""

_ENDURANCE_TOL_S = 1e-9
_CHUNK = 256
"""Sets U per compiled call between checks of the deadline."""

_WINDOWS = {"takeoff_to_touchdown": 0, "flight_plus_recovery": 1, "launch_to_recovery_end": 2}


def estimated_s(problem: Problem) -> float:
    """Rough run time of :func:`solve_dp` on one core [s]: 1e-9 · 3^c · c², four times that with
    truck service times."""
    c = problem.n_customers
    served = bool(np.any(np.asarray(problem.truck_service_s)[1:c + 1] > 0))
    return (4e-9 if served else 1e-9) * 3.0 ** c * c ** 2


def memory_bytes(problem: Problem) -> float:
    """Memory of the programme's tables [bytes]: states and their predecessors, the operation
    table (one variant per start and end phase), the paths."""
    c = problem.n_customers
    served = bool(np.any(np.asarray(problem.truck_service_s)[1:c + 1] > 0))
    overlap = problem.rules.relaunch_overlaps_launch
    full = 2.0 ** c
    variants = (2 if served else 1) * (1 + served + overlap)
    return (2 + overlap) * (c + 2) * full * 21 + variants * (c + 1) ** 2 * full * 9 + (c + 1) * full * (2 * c + 1)


def supports(problem: Problem) -> bool:
    """Whether :func:`solve_dp` applies: one drone, the driver does all, the truck at the depots, and
    tables within :data:`DP_MEMORY_BYTES`; under rules with walks also round trips, no overlapping
    relaunch and truck times that obey the triangle inequality."""
    r = problem.rules
    return (len(problem.uavs) == 1 and r.require_driver and r.require_truck_at_depot
            and 1 <= problem.n_customers <= DP_MAX_CUSTOMERS and memory_bytes(problem) <= DP_MEMORY_BYTES
            and (not r.allow_truck_revisits or (r.allow_return_to_launch and not r.relaunch_overlaps_launch
                                                and _metric(problem.truck_time_s))))


def _metric(tau: np.ndarray) -> bool:
    """Whether no truck time is longer than a path through a third node (then a walk's operations
    need only new nodes inside and direct arcs between visited ones)."""
    tau = np.asarray(tau, dtype=float)
    via = np.min(tau[:, :, None] + tau[None, :, :], axis=1)
    return bool(np.all(tau <= via + 1e-9 * np.maximum(tau, 1.0)))


def walk_kind(problem: Problem) -> int:
    """0: the route visits each node once; 1: the truck may reach a customer again; 2: the depot too
    (when the start and end depot are one place for the truck and the drone)."""
    if not problem.rules.allow_truck_revisits:
        return 0
    c1 = problem.end_depot
    same = [problem.truck_time_s] + [a for u in problem.uavs for a in (u.type.takeoff_s, u.type.cruise_s,
                                                                        u.type.landing_s, u.type.distance_m)]
    one_place = all(np.array_equal(a[0, :c1], a[c1, :c1]) and np.array_equal(a[1:c1, 0], a[1:c1, c1])
                    for a in map(np.asarray, same) if a.ndim == 2)
    return 2 if one_place else 1


def solve_dp(problem: Problem, deadline: float) -> tuple[Solution, float] | None:
    """The optimal plan and its makespan [s]; None if the deadline (``time.perf_counter()``) passes first."""
    c = problem.n_customers
    n = c + 2
    full = 1 << c
    uav = problem.uavs[0]
    dtype = uav.type
    table = sortie_table(problem, dtype)
    rules = problem.rules
    tau = np.ascontiguousarray(problem.truck_time_s, dtype=float)
    sigma = np.ascontiguousarray(problem.truck_service_s, dtype=float)
    launch = np.array([problem.launch_time_s(dtype, node) for node in range(n)])
    lag = launch if rules.drone_departs_at == "launch_end" else np.zeros(n)
    holds = launch.copy()                                       # launch time the truck waits for
    if not rules.depot_launch_holds_truck:
        holds[0] = 0.0
    from truckdrone.routing.fstsp.exact_dp_loops import sweep, tables   # compiled: numba loads on first use

    served = bool(np.any(sigma[1:c + 1] > 0))
    overlap = rules.relaunch_overlaps_launch
    pairs = [(start, ending) for start in ((0, 1) if served else (0,))
             for ending in (0, *((1,) if served else ()), *((2,) if overlap else ()))]
    vidx = np.full((2, 3), -1, dtype=np.int64)
    for v, (start, ending) in enumerate(pairs):
        vidx[start, ending] = v
    var_start = np.array([a for a, _ in pairs], dtype=np.int64)
    var_end = np.array([b for _, b in pairs], dtype=np.int64)
    walks = walk_kind(problem)
    cand, flight, end = table.candidate, table.flight, table.end
    if walks:                   # an operation i -> W -> i flies the round trip i -> j -> i
        cand, flight, end = cand.copy(), flight.copy(), end.copy()
        for i in range(c + 1):
            cand[i, :, i], flight[i, :, i], end[i, :, i] = table.loop_candidate[i], table.loop_flight[i], table.loop_end[i]
    op, opj, hp_last, parents = tables(tau, sigma, c, var_start, var_end, holds, lag, float(dtype.recovery_time_s),
                                        _WINDOWS[rules.endurance_window], cand,
                                        np.ascontiguousarray(flight), np.ascontiguousarray(end))
    block = _round_trip_blocks(problem, table, uav.id)
    # states: value[phase, node, U], phase 0 = P (delivery pending), 1 = D; a source is (phase · 2^c + U) · n + node
    phases = 3 if overlap else 2
    value = np.full((phases, n, full), np.inf)
    value[1, 0, 0] = 0.0
    pred = (np.full((phases, n, full), -1, dtype=np.int8), np.full((phases, n, full), -1, dtype=np.int64),
            np.full((phases, n, full), -1, dtype=np.int32))    # kind, flat source, j (a set J for a block)
    final = np.array([np.inf, -1.0, -1.0, -1.0])
    for u0 in range(0, full, _CHUNK):
        if time.perf_counter() > deadline:
            return None
        sweep(u0, min(u0 + _CHUNK, full), c, value, pred, final, tau, sigma, op, opj, vidx,
               np.zeros((1, 1)) if block is None else block, block is not None, served, walks)
    if final[1] < 0:
        return None
    chain = (int(final[1]), int(final[2]), int(final[3]))
    return _rebuild(problem, chain, pred, parents, hp_last, uav.id, full, n), float(final[0])


def _round_trip_blocks(problem: Problem, table, drone: int) -> np.ndarray | None:
    """Duration [s] of the block of round trips J from node i, ``block[J, i]`` (``inf`` if one is not
    allowed), or None under rules without round trips."""
    if not problem.rules.allow_return_to_launch:
        return None
    c = problem.n_customers
    window = problem.rules.endurance_window
    rec = float(problem.uav(drone).type.recovery_time_s)
    dur = np.full((c + 1, c), np.inf)
    for i, j in zip(*np.nonzero(table.loop_candidate[: c + 1, 1:c + 1])):
        s = Sortie(drone, int(i), (int(j) + 1,), int(i))
        f = float(table.loop_flight[i, j + 1])
        takeoff, touchdown, done = round_trip_s(problem, s, f)
        used = {"takeoff_to_touchdown": touchdown - takeoff, "flight_plus_recovery": f + rec}.get(window, done)
        if used <= table.loop_end[i, j + 1] + _ENDURANCE_TOL_S:
            dur[i, j] = done
    out = np.zeros((1 << c, c + 1))
    for b in range(c):                       # block[J] = block[J without its lowest bit] + that round trip
        step = 1 << b
        out[step:2 * step] = out[:step] + dur[:, b][None, :]
    return out


def _path(parents, i: int, w: int, last: int) -> list[int]:
    """Customers of W in path order from i (``last`` = customer index of the final one)."""
    out = []
    while last >= 0:
        out.append(last + 1)
        prev = int(parents[i][w, last])
        w &= ~(1 << last)
        last = prev
    return out[::-1]


def _rebuild(problem, chain, pred, parents, hp_last, drone: int, full: int, n: int) -> Solution:
    """Route, sortie list and operation orders of the optimal chain of transitions (``chain``: its last)."""
    c1 = problem.end_depot
    steps = []
    kind, src, j = chain
    target = ("final", None, None)
    while True:
        steps.append((kind, src, j, target))
        ph, rest = divmod(src, full * n)
        u, node = divmod(rest, n)
        if u == 0 and node == 0 and ph == 1:
            break
        target = (ph, u, node)
        kind, src, j = (int(a[ph, node, u]) for a in pred)
    steps.reverse()
    route, sorties = [0], []
    orders: dict[int, list[str]] = {0: []}
    visit = (lambda m: route.count(m) - 1)          # the truck's current visit of m (just appended)
    for kind, src, j, target in steps:
        ph, rest = divmod(src, full * n)
        u, node = divmod(rest, n)
        k = c1 if target[0] == "final" else target[2]
        if kind == 0:
            orders[node].append("S")
        elif kind == 4:
            sorties += [Sortie(drone, int(node), (jb + 1,), int(node), launch_visit=visit(node),
                               recovery_visit=visit(node))
                        for jb in range(problem.n_customers) if j >> jb & 1]
            if ph == 0 and target[0] == 1:
                orders[node].append("S")
        elif kind == 1:
            route.append(k)
            orders.setdefault(k, [])
        else:
            new_u = (full - 1) if target[0] == "final" else target[1]
            again = k in route                        # the operation ends where the truck has been
            w = new_u & ~u & ~(1 << (j - 1)) & ~((1 << (k - 1)) if not again and k != c1 else 0)
            kb = k - 1 if k not in (0, c1) else problem.n_customers
            orders[node] += [f"L{drone}"] + (["S"] if ph in (0, 2) else [])
            launched = visit(node)
            for m in _path(parents, node, w, int(hp_last[node][w, kb])) if w else []:
                route.append(m)
                orders[m] = ["S"]
            route.append(k)
            serve_first = not again and (target[0] == "final" or target[0] == 1)
            orders.setdefault(k, [])
            orders[k] += (["S"] if serve_first and k != c1 else []) + [f"R{drone}"]
            sorties.append(Sortie(drone, int(node), (int(j),), int(k), launch_visit=launched, recovery_visit=visit(k)))
    if len(set(route)) < len(route):               # a walk: the evaluator orders the operations of each visit
        return Solution(tuple(int(m) for m in route), tuple(sorties))
    return Solution(tuple(int(m) for m in route), tuple(sorties), {int(m): tuple(o) for m, o in orders.items()})
