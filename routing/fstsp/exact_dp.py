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

Run time grows as 3^c · c²; :data:`DP_MAX_CUSTOMERS` bounds it.
"""

from __future__ import annotations

import time

import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.round_trips import round_trip_s
from truckdrone.routing.solution import Solution, Sortie
from truckdrone.routing.sortie_table import sortie_table

DP_MAX_CUSTOMERS = 12
"""Largest number of customers the dynamic programme takes on."""

_ENDURANCE_TOL_S = 1e-9


def supports(problem: Problem) -> bool:
    """Whether :func:`solve_dp` applies: one drone, the driver does all, the truck at the depots.

    Rules with ``relaunch_overlaps_launch`` are refused: there the start of a
    relaunch depends on when the recovery could have started without waiting,
    which the state's one time label does not keep.
    """
    r = problem.rules
    return (len(problem.uavs) == 1 and r.require_driver and r.require_truck_at_depot
            and not r.relaunch_overlaps_launch and 1 <= problem.n_customers <= DP_MAX_CUSTOMERS)


def _paths(tau: np.ndarray, c: int):
    """Shortest Hamiltonian paths from every start 0..c through every customer subset.

    Returns ``cost[i][mask, l]`` (path from i through ``mask`` ending at customer
    l + 1) and ``parent[i][mask, l]`` (customer index before l, -1 after i).
    """
    full = 1 << c
    inner = tau[1:c + 1, 1:c + 1]
    costs, parents = [], []
    for i in range(c + 1):
        cost = np.full((full, c), np.inf)
        parent = np.full((full, c), -1, dtype=np.int64)
        for b in range(c):
            if b != i - 1:
                cost[1 << b, b] = tau[i, b + 1]
        for mask in range(1, full):
            row = cost[mask]
            if not np.isfinite(row).any():
                continue
            cand = row[:, None] + inner
            last = np.argmin(cand, axis=0)
            best = cand[last, np.arange(c)]
            for b in range(c):
                if mask >> b & 1 or b == i - 1:
                    continue
                nxt = mask | (1 << b)
                if best[b] < cost[nxt, b]:
                    cost[nxt, b] = best[b]
                    parent[nxt, b] = last[b]
        costs.append(cost)
        parents.append(parent)
    return costs, parents


class _Combos:
    """Per set of unserved customers: every (j, k, W) of an operation, as arrays (cached)."""

    def __init__(self, c: int):
        self.c = c
        self.cache: dict[int, tuple] = {}

    def __call__(self, rem: int):
        out = self.cache.get(rem)
        if out is None:
            c = self.c
            members = [b for b in range(c) if rem >> b & 1]
            js, ks, ws = [], [], []
            for jb in members:
                for kb in members + [c]:              # c stands for the end depot
                    if kb == jb:
                        continue
                    free = rem & ~(1 << jb) & ~((1 << kb) if kb < c else 0)
                    if kb == c:
                        subsets = [free]              # the operation ends the tour: W is all the rest
                    else:
                        subsets, sub = [], free
                        while True:
                            subsets.append(sub)
                            if sub == 0:
                                break
                            sub = (sub - 1) & free
                    js += [jb] * len(subsets)
                    ks += [kb] * len(subsets)
                    ws += subsets
            out = (np.array(js, dtype=np.int64), np.array(ks, dtype=np.int64), np.array(ws, dtype=np.int64))
            self.cache[rem] = out
        return out


def solve_dp(problem: Problem, deadline: float) -> tuple[Solution, float] | None:
    """The optimal plan and its makespan [s]; None if the deadline (``time.perf_counter()``) passes first."""
    c = problem.n_customers
    c1 = problem.end_depot
    n = c + 2
    full = 1 << c
    uav = problem.uavs[0]
    dtype = uav.type
    table = sortie_table(problem, dtype)
    rules = problem.rules
    tau = np.asarray(problem.truck_time_s, dtype=float)
    sigma = np.asarray(problem.truck_service_s, dtype=float)
    launch = np.array([problem.launch_time_s(dtype, node) for node in range(n)])
    lag = launch if rules.drone_departs_at == "launch_end" else np.zeros(n)
    holds = launch.copy()                                       # launch time the truck waits for
    if not rules.depot_launch_holds_truck:
        holds[0] = 0.0
    rec = float(dtype.recovery_time_s)
    window = rules.endurance_window
    cand, flight, end = table.candidate, table.flight, table.end
    costs, parents = _paths(tau, c)
    # hp[i][W, kb]: shortest path i -> W -> k (kb = k - 1, kb = c for the end depot), services of W included
    masks = np.arange(full)
    bits = (masks[:, None] >> np.arange(c)[None, :]) & 1
    served_s = bits @ sigma[1:c + 1]
    node_of = np.r_[np.arange(1, c + 1), c1]                   # kb -> node
    targets = tau[1:c + 1][:, node_of]                          # (l, kb): last customer l + 1 -> node of kb
    hp, hp_last = [], []
    for i in range(c + 1):
        via = costs[i][:, :, None] + targets[None, :, :]          # (W, l, kb)
        last = np.argmin(via, axis=1)
        best = np.take_along_axis(via, last[:, None, :], axis=1)[:, 0, :]
        best[0] = tau[i, node_of]
        last[0] = -1
        hp.append(best + served_s[:, None])
        hp_last.append(last)
    combos = _Combos(c)
    block = _round_trip_blocks(problem, table, uav.id, bits)
    submasks: dict[int, np.ndarray] = {}
    # states: value[phase, U, node], phase 0 = P (delivery pending), 1 = D
    value = np.full((2, full, n), np.inf)
    value[1, 0, 0] = 0.0
    pred = np.full((2, full, n, 3), -1, dtype=np.int64)        # (kind, flat source, j)
    final = [np.inf, None]
    flat = lambda ph, u, node: (ph * full + u) * n + node  # noqa: E731

    def improve(ph, u, node, v, src, kind, j):
        if v < value[ph, u, node]:
            value[ph, u, node] = v
            pred[ph, u, node] = (kind, src, j)

    for u in range(full):
        if time.perf_counter() > deadline:
            return None
        row_p, row_d = value[0, u], value[1, u]
        # the delivery at the current node: P -> D
        for node in range(1, c + 1):
            if row_p[node] + sigma[node] < row_d[node]:
                improve(1, u, node, row_p[node] + sigma[node], flat(0, u, node), 0, -1)
        live_d = np.flatnonzero(np.isfinite(row_d))
        live_p = np.flatnonzero(np.isfinite(row_p))
        if live_d.size == 0 and live_p.size == 0:
            continue
        rem = (full - 1) & ~u
        if block is not None and rem:
            subs = submasks.get(rem)
            if subs is None:
                subs = submasks[rem] = _submasks(rem)
            for ph, live in ((0, live_p), (1, live_d)):
                for i in live:
                    dur = block[subs, i]
                    ok = np.isfinite(dur)
                    if not ok.any():
                        continue
                    js, dur = subs[ok], dur[ok]
                    t = value[ph, u, i]
                    steps = ((1, t + dur),) if ph == 1 else ((0, t + dur), (1, t + np.maximum(dur, sigma[i])))
                    for target_ph, vals in steps:
                        old = value[target_ph, u | js, i]
                        win = vals < old
                        if win.any():
                            value[target_ph, u | js[win], i] = vals[win]
                            pred[target_ph, u | js[win], i] = np.stack(
                                [np.full(int(win.sum()), 4), np.full(int(win.sum()), flat(ph, u, i)), js[win]], axis=1)
        # truck arcs from D
        if live_d.size:
            if rem == 0:
                arrive = row_d[live_d] + tau[live_d, c1]
                b = int(np.argmin(arrive))
                if arrive[b] < final[0]:
                    final[:] = [float(arrive[b]), (1, flat(1, u, int(live_d[b])), -1)]
            for mb in range(c):
                if rem >> mb & 1:
                    arrive = row_d[live_d] + tau[live_d, mb + 1]
                    b = int(np.argmin(arrive))
                    improve(0, u | (1 << mb), mb + 1, float(arrive[b]), flat(1, u, int(live_d[b])), 1, -1)
        if rem == 0:
            continue
        js, ks, ws = combos(rem)
        for ph, live in ((0, live_p), (1, live_d)):
            for i in live:
                t = value[ph, u, i]
                kn = node_of[ks]
                ok = cand[i, js + 1, kn]
                if not ok.any():
                    continue
                j, kb, w, k = js[ok] + 1, ks[ok], ws[ok], kn[ok]
                takeoff = t + lag[i]
                arrive = t + holds[i] + (sigma[i] if ph == 0 else 0.0) + hp[i][w, kb]
                ready = takeoff + flight[i, j, k]
                limit = end[i, j, k]
                depot = kb == c
                new_u = u | w | (1 << (j - 1)) | np.where(depot, 0, 1 << np.minimum(kb, c - 1))
                src = flat(ph, u, i)
                for target_ph, serve_first in ((1, True), (0, False)):
                    start = np.maximum(arrive + np.where(serve_first & ~depot, sigma[k], 0.0), ready)
                    if window == "takeoff_to_touchdown":
                        feasible = start - takeoff <= limit + _ENDURANCE_TOL_S
                    elif window == "launch_to_recovery_end" and i != 0:
                        feasible = start + rec - t <= limit + _ENDURANCE_TOL_S
                    else:
                        feasible = np.ones(start.shape, dtype=bool)
                    done = start + rec
                    at_end = feasible & depot
                    if serve_first and at_end.any():
                        b = int(np.argmin(np.where(at_end, done, np.inf)))
                        if done[b] < final[0]:
                            final[:] = [float(done[b]), (2, src, int(j[b]))]
                    go = feasible & ~depot
                    if not go.any():
                        continue
                    vals, us, kk, jj = done[go], new_u[go], k[go], j[go]
                    old = value[target_ph, us, kk]
                    if not (vals < old).any():
                        continue
                    np.minimum.at(value[target_ph], (us, kk), vals)
                    win = (vals < old) & (vals == value[target_ph, us, kk])
                    pred[target_ph, us[win], kk[win]] = np.stack(
                        [np.full(int(win.sum()), 2 + target_ph), np.full(int(win.sum()), src), jj[win]], axis=1)
    if final[1] is None:
        return None
    return _rebuild(problem, final, pred, parents, hp_last, uav.id, full, n), final[0]


def _round_trip_blocks(problem: Problem, table, drone: int, bits: np.ndarray) -> np.ndarray | None:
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
    finite = np.isfinite(dur)
    total = bits @ np.where(finite, dur, 0.0).T
    return np.where(bits @ (~finite).T.astype(np.int64) > 0, np.inf, total)


def _submasks(mask: int) -> np.ndarray:
    """Every non-empty subset of ``mask``."""
    out, sub = [], mask
    while sub:
        out.append(sub)
        sub = (sub - 1) & mask
    return np.array(out, dtype=np.int64)


def _path(parents, i: int, w: int, last: int) -> list[int]:
    """Customers of W in path order from i (``last`` = customer index of the final one)."""
    out = []
    while last >= 0:
        out.append(last + 1)
        prev = int(parents[i][w, last])
        w &= ~(1 << last)
        last = prev
    return out[::-1]


def _rebuild(problem, final, pred, parents, hp_last, drone: int, full: int, n: int) -> Solution:
    """Route, sortie list and operation orders of the optimal chain of transitions."""
    c1 = problem.end_depot
    steps = []
    kind, src, j = final[1]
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
