"""Truck-tour moves that keep the sorties: 2-opt, or-opt, a new OR-Tools tour (through the same stops or one changed).

A sortie (v, i, j, k) is tied to its launch and recovery stops, not to route
positions.  After the truck's stops are re-ordered, a sortie is kept when i
still comes before k, turned round to (v, k, j, i) when the order of its stops
was reversed and that sortie is allowed, and dropped otherwise; a drone's
kept sorties must still cover disjoint stretches of the route (later launches
dropped first), and sorties whose endurance the new order breaks are dropped
(:func:`routing.fstsp.destroy.remove_feasible`).  Dropped customers are inserted again at their best timed
place (:class:`routing.fstsp.insertion.Inserter`).

Candidate moves are ranked by the change of the truck's travel time
(vectorised over all moves), and only moves that shorten the tour are timed.
:func:`switch_and_retour` switches customers between truck and drone, each
time with a new tour through the truck stops.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.destroy import remove_feasible
from truckdrone.routing.fstsp.insertion import Inserter
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.sortie_moves import shift_meetings, split_insert
from truckdrone.routing.fstsp.timing import Timing
from truckdrone.routing.fstsp.tsp import truck_tour

EPS = 1e-6


def remap(data: Data, sorties, route) -> tuple[list, list[int]]:
    """The sorties that fit the new ``route`` (some turned round) and the customers of those that do not."""
    pos = {n: p for p, n in enumerate(route)}
    fitted, dropped = [], []
    for s in sorties:
        v, i, j, k = s
        if pos[i] < pos[k]:
            fitted.append(s)
        elif data.drone(v).candidate[k, j, i]:
            fitted.append((v, k, j, i))
        else:
            dropped.append(j)
    kept = []
    last_end: dict = {}
    for s in sorted(fitted, key=lambda s: (pos[s[1]], pos[s[3]])):
        if pos[s[1]] >= last_end.get(s[0], 0):
            kept.append(s)
            last_end[s[0]] = pos[s[3]]
        else:
            dropped.append(s[2])
    return kept, dropped


def rebuild(data: Data, inserter: Inserter, plan: Plan, route: list) -> tuple[Plan, Timing]:
    """``plan`` with its truck stops in the order of ``route``: sorties remapped, dropped customers re-inserted."""
    sorties, dropped = remap(data, plan.sorties, route)
    new, late, timing = remove_feasible(data, Plan(route, sorties), [])
    for j in dropped + late:
        new, timing = inserter.insert(new, timing, j)
    return new, timing


def two_opt_deltas(tau: np.ndarray, route) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Travel-time change of reversing route[a..b] for every 1 ≤ a < b ≤ len − 2, as (a, b, delta) arrays."""
    r = np.asarray(route)
    fwd = np.concatenate([[0.0], np.cumsum(tau[r[:-1], r[1:]])])
    bwd = np.concatenate([[0.0], np.cumsum(tau[r[1:], r[:-1]])])
    n = len(r)
    a, b = np.triu_indices(n - 1, 1)
    keep = a >= 1
    a, b = a[keep], b[keep]
    old = tau[r[a - 1], r[a]] + (fwd[b] - fwd[a]) + tau[r[b], r[b + 1]]
    new = tau[r[a - 1], r[b]] + (bwd[b] - bwd[a]) + tau[r[a], r[b + 1]]
    return a, b, new - old


def or_opt_deltas(tau: np.ndarray, route, max_len: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Travel-time change of moving route[a..a+L−1] (L ≤ ``max_len``) between route[c] and route[c+1].

    Returns (a, L, c, delta) arrays over every move that changes the route.
    """
    r = np.asarray(route)
    n = len(r)
    out_a, out_l, out_c, out_d = [], [], [], []
    c = np.arange(n - 1)
    for length in range(1, max_len + 1):
        a = np.arange(1, n - length)
        if not len(a):
            break
        e = a + length - 1
        removal = tau[r[a - 1], r[e + 1]] - tau[r[a - 1], r[a]] - tau[r[e], r[e + 1]]
        aa, cc = np.meshgrid(a, c, indexing="ij")
        ee = aa + length - 1
        outside = (cc < aa - 1) | (cc > ee)
        gain = tau[r[cc], r[aa]] + tau[r[ee], r[cc + 1]] - tau[r[cc], r[cc + 1]]
        d = removal[:, None] + gain
        out_a.append(aa[outside])
        out_l.append(np.full(int(outside.sum()), length))
        out_c.append(cc[outside])
        out_d.append(d[outside])
    if not out_a:
        empty = np.zeros(0, dtype=int)
        return empty, empty, empty, np.zeros(0)
    return np.concatenate(out_a), np.concatenate(out_l), np.concatenate(out_c), np.concatenate(out_d)


def _moved(route: list, a: int, length: int, c: int) -> list:
    seg = route[a:a + length]
    rest = route[:a] + route[a + length:]
    at = c + 1 if c < a else c + 1 - length
    return rest[:at] + seg + rest[at:]


def improve_route(data: Data, inserter: Inserter, plan: Plan, timing: Timing, max_tries: int = 60,
                  out: Callable[[], bool] | None = None):
    """2-opt and or-opt on the truck tour, sorties kept; first improvement, repeated until no timed move helps.

    At most ``max_tries`` moves (those shortening the tour most) are timed per round; the rounds stop
    once ``out()`` (a round costs 60 ms at 500 customers, and a tour far from 2-opt needs hundreds).
    """
    tau = data.tau
    while out is None or not out():
        route = plan.route
        a, b, d2 = two_opt_deltas(tau, route)
        oa, ol, oc, do = or_opt_deltas(tau, route)
        kinds = np.concatenate([np.zeros(len(d2), dtype=int), np.ones(len(do), dtype=int)])
        deltas = np.concatenate([d2, do])
        idx = np.concatenate([np.arange(len(d2)), np.arange(len(do))])
        better = np.nonzero(deltas < -EPS)[0]
        better = better[np.argsort(deltas[better], kind="stable")][:max_tries]
        improved = False
        for x in better.tolist():
            q = int(idx[x])
            if kinds[x] == 0:
                new_route = route[:a[q]] + route[a[q]:b[q] + 1][::-1] + route[b[q] + 1:]
            else:
                new_route = _moved(route, int(oa[q]), int(ol[q]), int(oc[q]))
            new, t = rebuild(data, inserter, plan, new_route)
            if t.feasible and t.makespan < timing.makespan - EPS:
                plan, timing, improved = new, t, True
                break
        if not improved:
            return plan, timing
    return plan, timing


def retour(data: Data, inserter: Inserter, plan: Plan, time_limit_s: float = 2.0,
           solution_limit: int = 100) -> tuple[Plan, Timing]:
    """A new OR-Tools tour through the plan's truck stops, its sorties kept where they fit."""
    route = truck_tour(data.tau, plan.route[1:-1], 0, data.c1, time_limit_s, solution_limit)
    return rebuild(data, inserter, plan, route)


def switch_and_retour(data: Data, inserter: Inserter, plan: Plan, timing: Timing, customers,
                      time_limit_s: float = 1.0, solution_limit: int = 20,
                      out: Callable[[], bool] | None = None) -> tuple[Plan, Timing]:
    """Each of ``customers`` in turn switched between truck and drone, with a new tour through the truck stops.

    A drone customer becomes a truck stop, or a truck stop that some drone
    can serve leaves the truck (the sorties launched or recovered there are
    taken out too); an OR-Tools tour through the new set of truck stops is
    tried in both directions (the same length when travel times are
    symmetric, not the same waits), the sorties are kept where they fit
    (:func:`rebuild`; in the reverse direction also the whole plan
    driven backwards, :func:`mirror`), the
    customers off the truck are inserted again (at their best timed place,
    or splitting the stretch of a busy drone's sortie,
    :func:`routing.fstsp.sortie_moves.split_insert`) and the drones' meeting
    stops shifted (:func:`routing.fstsp.sortie_moves.shift_meetings`).
    Switching one customer changes the best tour, and the best tour decides
    where the sorties fit, so neither a re-insertion nor a tour move alone
    finds such a plan.  A switch that shortens the makespan is kept and the
    next customer is switched in the new plan.  Each switch costs one
    OR-Tools search (``time_limit_s``, ``solution_limit``) and its insertions;
    ``out()`` true ends the switches (at 100 customers with chosen speeds a
    switch takes about half a second).

    Returns the best plan found and its timing (``plan`` and ``timing`` when
    no switch helps).
    """
    for j in customers:
        if out is not None and out():
            break
        on_drone = any(s[2] == j for s in plan.sorties)
        if not on_drone and not data.drone_ok[j]:
            continue
        partial, removed, _ = remove_feasible(data, plan, [j])
        stops = partial.route[1:-1] + ([j] if on_drone else [])
        route = truck_tour(data.tau, stops, 0, data.c1, time_limit_s, solution_limit)
        ahead = rebuild(data, inserter, partial, route)
        back = rebuild(data, inserter, partial, [0, *route[-2:0:-1], data.c1])
        for new, t in (ahead, back, mirror(data, inserter, ahead[0])):
            for x in removed:
                if x not in route:
                    greedy = inserter.insert(new, t, x)
                    split = split_insert(data, new, t, x)
                    new, t = greedy if split is None or greedy[1].makespan <= split[1].makespan else split
            new, t = shift_meetings(data, new, t)
            if t.feasible and t.makespan < timing.makespan - EPS:
                plan, timing = new, t
                break
    return plan, timing


def mirror(data: Data, inserter: Inserter, plan: Plan) -> tuple[Plan, Timing]:
    """The plan driven backwards: the truck stops in reverse order, each sortie (v, i, j, k) flown as (v, k, j, i).

    The depots swap roles (a sortie launched at the start depot is recovered
    at the end depot and the other way round).  With symmetric travel times
    the truck drives as far and the drones fly as far, but the waits fall
    elsewhere: launches and recoveries swap stops.  Mirrored sorties that
    are not allowed, or that break their endurance, are dropped and their
    customers inserted again.
    """
    c1 = data.c1

    def back(n: int) -> int:
        return c1 if n == 0 else (0 if n == c1 else n)

    route = [0, *plan.route[-2:0:-1], c1]
    sorties, dropped = [], []
    for v, i, j, k in plan.sorties:
        s = (v, back(k), j, back(i))
        if data.drone(v).candidate[s[1], s[2], s[3]]:
            sorties.append(s)
        else:
            dropped.append(j)
    new, late, timing = remove_feasible(data, Plan(route, sorties), [])
    for j in dropped + late:
        new, timing = inserter.insert(new, timing, j)
    return new, timing


def reshape_sorties(data: Data, inserter: Inserter, plan: Plan, timing: Timing) -> tuple[Plan, Timing]:
    """The drones' meeting stops shifted, then the plan driven backwards if that is shorter.

    :func:`routing.fstsp.sortie_moves.shift_meetings`, then :func:`mirror`
    with its meeting stops shifted too.

    Both cost a few hundred exact timings on a 100-customer plan, so the
    search runs them when it stagnates rather than on every new best.
    """
    plan, timing = shift_meetings(data, plan, timing)
    back, t_back = shift_meetings(data, *mirror(data, inserter, plan))
    if t_back.feasible and t_back.makespan < timing.makespan - EPS:
        return back, t_back
    return plan, timing
