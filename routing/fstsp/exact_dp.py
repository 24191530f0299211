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
the end depot is never needed: one at the start depot takes as long.  The endurance test
of the rules is exact per transition: delaying a launch to meet it (the
evaluator's backward edge) would delay the truck by as much, so it never
helps.  The objective is the truck's arrival at c + 1 (after its last arc)
or the end of the last recovery there.

The transitions run in compiled loops (numba), a few hundred sets U at a
time between checks of the deadline.  Run time grows as 3^c · c³ (about
0.1 s at 10 customers, 20 s at 15 on one core); memory as 2^c · c², about
0.6 GB at :data:`DP_MAX_CUSTOMERS` = 16.
"""

from __future__ import annotations

import time

import numba
import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.round_trips import round_trip_s
from truckdrone.routing.solution import Solution, Sortie
from truckdrone.routing.sortie_table import sortie_table

DP_MAX_CUSTOMERS = 16
"""Largest number of customers the dynamic programme takes on (memory: about 0.6 GB at 16)."""

_ENDURANCE_TOL_S = 1e-9
_CHUNK = 256
"""Sets U per compiled call between checks of the deadline."""

_WINDOWS = {"takeoff_to_touchdown": 0, "flight_plus_recovery": 1, "launch_to_recovery_end": 2}


def estimated_s(problem: Problem) -> float:
    """Rough run time of :func:`solve_dp` on one core [s]: 1.5e-10 · 3^c · c³, four times that with
    truck service times (about 7 s and 20 s at 15 customers)."""
    c = problem.n_customers
    served = bool(np.any(np.asarray(problem.truck_service_s)[1:c + 1] > 0))
    return (6e-10 if served else 1.5e-10) * 3.0 ** c * c ** 3


def supports(problem: Problem) -> bool:
    """Whether :func:`solve_dp` applies: one drone, the driver does all, the truck at the depots.

    Rules with ``relaunch_overlaps_launch`` are refused: there the start of a
    relaunch depends on when the recovery could have started without waiting,
    which the state's one time label does not keep.
    """
    r = problem.rules
    return (len(problem.uavs) == 1 and r.require_driver and r.require_truck_at_depot
            and not r.relaunch_overlaps_launch and 1 <= problem.n_customers <= DP_MAX_CUSTOMERS)


@numba.njit(cache=True)
def _paths(tau: np.ndarray, sigma: np.ndarray, c: int):
    """Shortest truck paths from every start i = 0..c through every customer set W to every end.

    Returns ``hp[i, W, kb]`` (i → all of W → node kb + 1, kb = c the end depot
    c + 1; services of W included), ``last[i, W, kb]`` (the customer index of
    W's last node, -1 for W empty) and ``parent[i, W, l]`` (customer index
    before l + 1 on the best path from i through W ending at l + 1, -1 after i).
    """
    full = 1 << c
    cost = np.full((c + 1, full, c), np.inf)
    parent = np.full((c + 1, full, c), -1, dtype=np.int8)
    hp = np.full((c + 1, full, c + 1), np.inf)
    last = np.full((c + 1, full, c + 1), -1, dtype=np.int8)
    served = np.zeros(full)
    for mask in range(1, full):
        low = mask & -mask
        b = 0
        while (1 << b) != low:
            b += 1
        served[mask] = served[mask ^ low] + sigma[b + 1]
    for i in range(c + 1):
        for b in range(c):
            if b != i - 1:
                cost[i, 1 << b, b] = tau[i, b + 1]
        for mask in range(1, full):
            for l in range(c):
                v = cost[i, mask, l]
                if not (mask >> l) & 1 or v == np.inf:
                    continue
                for b in range(c):
                    if (mask >> b) & 1 or b == i - 1:
                        continue
                    w = v + tau[l + 1, b + 1]
                    nxt = mask | (1 << b)
                    if w < cost[i, nxt, b]:
                        cost[i, nxt, b] = w
                        parent[i, nxt, b] = l
        for kb in range(c + 1):
            k = kb + 1
            hp[i, 0, kb] = tau[i, k]
            for mask in range(1, full):
                best, arg = np.inf, -1
                for l in range(c):
                    if (mask >> l) & 1:
                        w = cost[i, mask, l] + tau[l + 1, k]
                        if w < best:
                            best, arg = w, l
                hp[i, mask, kb] = best + served[mask]
                last[i, mask, kb] = arg
    return hp, last, parent


@numba.njit(cache=True)
def _improve(value, pred, ph, u, node, v, kind, src, j):
    if v < value[ph, u, node]:
        value[ph, u, node] = v
        pred[ph, u, node, 0] = kind
        pred[ph, u, node, 1] = src
        pred[ph, u, node, 2] = j


@numba.njit(cache=True)
def _sweep(u0, u1, c, value, pred, final, tau, sigma, lag, holds, rec, window, cand, flight, end, hp,
           block, has_block, served):
    """The transitions out of every state with U in u0 … u1 − 1 (see the module's description).

    ``final`` = [makespan, kind, source, j] of the best complete plan so far.  Without truck
    service times (``served`` False) a state P equals its state D, so only D states launch
    and an operation ends in D.
    """
    c1 = c + 1
    n = c + 2
    full = 1 << c
    for u in range(u0, u1):
        for node in range(1, c + 1):                                    # the delivery: P -> D
            _improve(value, pred, 1, u, node, value[0, u, node] + sigma[node], 0, (0 * full + u) * n + node, -1)
        rem = (full - 1) & ~u
        for i in range(n):                                              # truck arcs from D
            t = value[1, u, i]
            if t == np.inf:
                continue
            src = (full + u) * n + i
            if rem == 0:
                arr = t + tau[i, c1]
                if arr < final[0]:
                    final[0], final[1], final[2], final[3] = arr, 1, src, -1
            for mb in range(c):
                if (rem >> mb) & 1:
                    _improve(value, pred, 0, u | (1 << mb), mb + 1, t + tau[i, mb + 1], 1, src, -1)
        if rem == 0:
            continue
        for ph in range(0 if served else 1, 2):
            for i in range(c + 1):
                t = value[ph, u, i]
                if t == np.inf:
                    continue
                src = (ph * full + u) * n + i
                if has_block:                                           # a block of round trips J at i
                    sub = rem
                    while sub:
                        dur = block[sub, i]
                        if dur < np.inf:
                            if ph == 1:
                                _improve(value, pred, 1, u | sub, i, t + dur, 4, src, sub)
                            else:
                                _improve(value, pred, 0, u | sub, i, t + dur, 4, src, sub)
                                _improve(value, pred, 1, u | sub, i, t + max(dur, sigma[i]), 4, src, sub)
                        sub = (sub - 1) & rem
                base = t + holds[i] + (sigma[i] if ph == 0 else 0.0)
                takeoff = t + lag[i]
                for jb in range(c):
                    if not (rem >> jb) & 1:
                        continue
                    j = jb + 1
                    for kb in range(c + 1):
                        if kb == jb or (kb < c and not (rem >> kb) & 1):
                            continue
                        k = kb + 1
                        if not cand[i, j, k]:
                            continue
                        ready = takeoff + flight[i, j, k]
                        limit = end[i, j, k]
                        free = rem & ~(1 << jb)
                        if kb < c:
                            free &= ~(1 << kb)
                        w = free
                        while True:
                            arrive = base + hp[i, w, kb]
                            for serve_first in range(1, -1, -1):
                                if serve_first == 0 and (kb == c or not served):
                                    continue
                                start = arrive + (sigma[k] if serve_first == 1 and kb < c else 0.0)
                                if ready > start:
                                    start = ready
                                if window == 0 and start - takeoff > limit + 1e-9:
                                    continue
                                if window == 2 and i != 0 and start + rec - t > limit + 1e-9:
                                    continue
                                done = start + rec
                                if kb == c:
                                    if done < final[0]:
                                        final[0], final[1], final[2], final[3] = done, 2, src, j
                                else:
                                    _improve(value, pred, serve_first, u | w | (1 << jb) | (1 << kb), k, done,
                                             2 + serve_first, src, j)
                            if kb == c or w == 0:
                                break                                   # ending at the depot: W is all the rest
                            w = (w - 1) & free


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
    hp, hp_last, parents = _paths(tau, sigma, c)
    block = _round_trip_blocks(problem, table, uav.id)
    # states: value[phase, U, node], phase 0 = P (delivery pending), 1 = D
    value = np.full((2, full, n), np.inf)
    value[1, 0, 0] = 0.0
    pred = np.full((2, full, n, 3), -1, dtype=np.int64)        # (kind, flat source, j)
    final = np.array([np.inf, -1.0, -1.0, -1.0])
    for u0 in range(0, full, _CHUNK):
        if time.perf_counter() > deadline:
            return None
        _sweep(u0, min(u0 + _CHUNK, full), c, value, pred, final, tau, sigma, lag, holds,
               float(dtype.recovery_time_s), _WINDOWS[rules.endurance_window], table.candidate,
               np.ascontiguousarray(table.flight), np.ascontiguousarray(table.end), hp,
               np.zeros((1, 1)) if block is None else block, block is not None, bool(np.any(sigma[1:c + 1] > 0)))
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
        kind, src, j = (int(x) for x in pred[ph, u, node])
    steps.reverse()
    route, sorties = [0], []
    orders: dict[int, list[str]] = {0: []}
    for kind, src, j, target in steps:
        ph, rest = divmod(src, full * n)
        u, node = divmod(rest, n)
        k = c1 if target[0] == "final" else target[2]
        if kind == 0:
            orders[node].append("S")
        elif kind == 4:
            sorties += [Sortie(drone, int(node), (jb + 1,), int(node))
                        for jb in range(problem.n_customers) if j >> jb & 1]
            if ph == 0 and target[0] == 1:
                orders[node].append("S")
        elif kind == 1:
            route.append(k)
            orders.setdefault(k, [])
        else:
            new_u = (full - 1) if target[0] == "final" else target[1]
            w = new_u & ~u & ~(1 << (j - 1)) & ~((1 << (k - 1)) if k != c1 else 0)
            kb = k - 1 if k != c1 else problem.n_customers
            orders[node] += [f"L{drone}"] + (["S"] if ph == 0 else [])
            for m in _path(parents, node, w, int(hp_last[node][w, kb])) if w else []:
                route.append(m)
                orders[m] = ["S"]
            route.append(k)
            serve_first = target[0] == "final" or target[0] == 1
            orders[k] = (["S"] if serve_first and k != c1 else []) + [f"R{drone}"]
            sorties.append(Sortie(drone, int(node), (int(j),), int(k)))
    return Solution(tuple(int(m) for m in route), tuple(sorties), {int(m): tuple(o) for m, o in orders.items()})
