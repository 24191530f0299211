"""Fast least schedule of a plan, for the search's move evaluations.

The same timing semantics as :func:`routing.evaluate.least_schedule`
(``docs/rules.md`` §"Timing at a stop" and §"Variants without the truck or the driver"):
a forward sweep in route order gives the
earliest times, operations at a stop run in their order; a sortie whose
endurance window would be exceeded puts a lower bound on the start of its
launch (the evaluator's backward edge) and the sweep is redone from that
launch, at most ``#sorties + 2`` rounds (more means no schedule exists for
these orders, as in the evaluator).

Operation orders are either given per stop or chosen during the sweep by a
non-delay dispatch rule (always start an operation when one is ready;
launches first, then recoveries of drones relaunched here, other recoveries
by readiness, the truck's delivery last): any non-delay order minimises the
stop's last end for its release times, launches first make drones take off
early, recoveries before the delivery cut hovering.

When launches are delayed for endurance, stops without a given order are
dispatched again with the delays as release times (the delivery can then fill
the wait), and the final orders are re-timed from scratch, so that the result
is always the least schedule of the orders it reports.

A :class:`Timing` can serve as a cache: a plan that agrees with it on the
first ``start`` stops (same nodes, same operations) is re-timed from there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from truckdrone.routing.fstsp.data import Data

S, L, R = 0, 1, 2
INF = math.inf
_SERVE_ONLY = ((S, None),)
_NOTHING = ()


@dataclass
class Timing:
    """Times of one plan.

    Attributes
    ----------
    makespan : float
        Objective [s]; ``inf`` when the orders admit no schedule.
    feasible : bool
    arrival, departure : list of float
        Truck arrival a_p and departure h_p per route position [s].
    takeoff : dict
        Sortie (v, i, j, k) -> take-off time [s].
    orders : list of tuple
        Per route position, the operations as (kind, sortie or None).
    delayed_from : int
        First route position with an endurance-delayed launch (len(route) if none).
    launch_start, touchdown : dict
        Sortie -> start of its launch and its touchdown [s].
    delayed : list
        Sorties whose launch endurance delayed (when infeasible: the sorties
        whose endurance could not be met).
    """

    makespan: float
    feasible: bool
    arrival: list
    departure: list
    takeoff: dict
    orders: list
    delayed_from: int
    launch_start: dict
    touchdown: dict
    delayed: list

    def order_strings(self, route) -> dict[int, tuple[str, ...]]:
        """Operation orders in the evaluator's notation (``"S"``, ``"L2"``, ``"R2"``)."""
        out = {}
        for node, ops in zip(route, self.orders):
            out[node] = tuple("S" if k == S else ("L" if k == L else "R") + str(s[0]) for k, s in ops)
        return out


def parse_orders(orders: dict, route, sorties) -> list:
    """Evaluator-style orders {node: ("L2", "S", …)} as per-position (kind, sortie) lists."""
    by_op = {}
    for s in sorties:
        by_op[(s[1], f"L{s[0]}")] = s
        by_op[(s[3], f"R{s[0]}")] = s
    out = []
    for node in route:
        ops = []
        for o in orders[node]:
            ops.append((S, None) if o == "S" else (L if o[0] == "L" else R, by_op[(node, o)]))
        out.append(ops)
    return out


def compute(data: Data, route, sorties, orders=None, base: Timing | None = None, start: int = 0,
            max_rounds: int | None = None, same_from: tuple[int, int] | None = None) -> Timing:
    """Least schedule of ``route`` (list of nodes) and ``sorties`` (list of (v, i, j, k)).

    Parameters
    ----------
    orders : list, optional
        Per route position, a list of (kind, sortie) in order (see :func:`parse_orders`);
        positions not given (None) get the dispatch rule's order.
    base, start : Timing, int
        A timing of a plan whose first ``start`` positions (nodes, operations,
        hence times) are those of this plan; the sweep starts at ``start``.
    max_rounds : int, optional
        Give up (report no schedule) after this many endurance rounds instead
        of the evaluator's ``#sorties + 2``: a search may reject the rare plans
        that need more, never accept a wrong one.
    same_from : (int, int), optional
        ``(q, offset)``: from position q on, the stops and their operations are
        those of ``base`` at position q + offset (the plan differs from
        ``base`` only before q).  Once the truck arrives at such a stop with
        its time and every airborne drone's take-off shifted by one same Δ
        from ``base``, the rest is ``base`` shifted by Δ and is not swept.
    """
    rules = data.rules
    c1 = data.c1
    tau = data.tau_list
    serv = data.service_list
    window = data.window
    at_depot = rules.require_truck_at_depot
    driver = rules.require_driver
    n_r = len(route)
    launches = {}
    recoveries = {}
    for s in sorties:
        launches.setdefault(s[1], []).append(s)
        recoveries.setdefault(s[3], []).append(s)
    fixed = orders
    lower = {}
    info = data.sortie_info
    dur_cache = {}
    backward = []
    for s in sorties:
        d = info.get(s)
        if d is None:
            d = info[s] = _sortie_info(data, s)
        dur_cache[s] = d
        if d[5]:
            backward.append(s)
    pos_of = {node: p for p, node in enumerate(route)}
    if base is not None and start > 0 and base.delayed_from >= start:
        arrival = base.arrival[:start] + [0.0] * (n_r - start)
        departure = base.departure[:start] + [0.0] * (n_r - start)
        chosen = base.orders[:start] + [None] * (n_r - start)
        takeoff, lstart, touchdown = {}, {}, {}
        for node in route[:start]:
            for s in launches.get(node, ()):
                takeoff[s] = base.takeoff[s]
                lstart[s] = base.launch_start[s]
            for s in recoveries.get(node, ()):
                touchdown[s] = base.touchdown[s]
    else:
        start = 0
        arrival = [0.0] * n_r
        departure = [0.0] * n_r
        chosen = [None] * n_r
        takeoff, lstart, touchdown = {}, {}, {}
    first = start
    delayed_from = n_r
    rounds = len(backward) + 2 if max_rounds is None else min(max_rounds, len(backward) + 2)
    redispatched = False
    shift = None
    if same_from is not None and base is not None and base.feasible and at_depot and fixed is None:
        shift = (same_from[0], same_from[1], base, pos_of)
    for _round in range(rounds):
        redispatched |= _sweep(route, first, arrival, departure, chosen, fixed, takeoff, lstart, touchdown, lower,
                               launches, recoveries, dur_cache, tau, serv, c1, at_depot, driver, _round > 0,
                               shift if _round == 0 else None, rules.relaunch_overlaps_launch,
                               rules.depot_launch_holds_truck)
        first = n_r
        for s in backward:
            sl, sr, fl, e, lag, _ = dur_cache[s]
            if window == "takeoff_to_touchdown":
                need = touchdown[s] - lag - e
            else:
                need = touchdown[s] + sr - e
            if need > lstart[s] + 1e-9:
                lower[s] = max(lower.get(s, 0.0), need)
                p = pos_of[s[1]]
                if p < first:
                    first = p
        if first == n_r:
            if redispatched:
                # orders changed around delayed launches: the least schedule of the final orders
                return compute(data, route, sorties, list(chosen), max_rounds=max_rounds)
            p_end = n_r - 1
            makespan = departure[p_end] if at_depot else arrival[p_end]
            if lower:
                delayed_from = min(pos_of[s[1]] for s in lower)
            return Timing(makespan, True, arrival, departure, takeoff, chosen, delayed_from, lstart, touchdown,
                          list(lower))
        # positions from `first` on are swept again; stops without a given order are re-dispatched
        # with the delayed launches' lower bounds as release times
    return Timing(INF, False, arrival, departure, takeoff, chosen, 0, lstart, touchdown, list(lower))


def _sortie_info(data: Data, s) -> tuple:
    """(launch duration, recovery duration, flight time, End, take-off lag, has an endurance edge) of sortie s."""
    d = data.drones[data.drone_index[s[0]]]
    sl = float(d.launch_s[s[1]])
    e = float(d.end[s[1], s[2], s[3]])
    window = data.window
    edge = math.isfinite(e) and (window == "takeoff_to_touchdown" or (window == "launch_to_recovery_end" and s[1] != 0))
    return sl, d.recovery_s, float(d.flight[s[1], s[2], s[3]]), e, sl if data.lag_at_end else 0.0, edge


def _sweep(route, first, arrival, departure, chosen, fixed, takeoff, lstart, touchdown, lower, launches,
           recoveries, dur_cache, tau, serv, c1, at_depot, driver, again, shift, overlap, depot_holds):
    """Forward pass from route position ``first``; fills the lists and dicts in place.

    Returns whether a dispatched order differs from the one of the previous
    round (``again``: this is not the first round).  ``shift``: see
    ``same_from`` of :func:`compute`.  ``overlap``, ``depot_holds``: the
    rules' ``relaunch_overlaps_launch`` and ``depot_launch_holds_truck``.
    """
    n_r = len(route)
    changed = False
    if shift is not None:
        q0, off, base, pos_of = shift
        air = {x for x in takeoff if pos_of[x[1]] < first <= pos_of[x[3]]}
        b_arr, b_take = base.arrival, base.takeoff
    for p in range(first, n_r):
        node = route[p]
        a = 0.0 if p == 0 else departure[p - 1] + tau[route[p - 1]][node]
        arrival[p] = a
        if shift is not None and p >= q0:
            delta = a - b_arr[p + off]
            if all(abs(takeoff[x] - b_take[x] - delta) < 1e-9 for x in air):
                _copy_shifted(route, p, off, delta, base, arrival, departure, chosen, takeoff, lstart, touchdown,
                              launches, recoveries)
                return changed
        without_truck = node == c1 and not at_depot
        t0 = 0.0 if without_truck else a
        order = fixed[p] if fixed is not None else None
        if order is None:
            lau = launches.get(node)
            rec = recoveries.get(node)
            if lau is None and rec is None:
                order = _SERVE_ONLY if node != 0 and node != c1 else _NOTHING
            else:
                order = _dispatch(node, a, t0, lau or (), rec or (), takeoff, lower, dur_cache, serv, c1, driver)
                if again and order != chosen[p]:
                    changed = True
        chosen[p] = order
        chain = t0
        last = a
        prev_r = None  # (sortie, chain before it) when the chain's last operation is a recovery
        for kind, s in order:
            if kind == S:
                if driver:
                    st = chain if chain > a else a
                    chain = st + serv[node]
                    if chain > last:
                        last = chain
                    prev_r = None
                else:
                    e = a + serv[node]
                    if e > last:
                        last = e
                continue
            sl, sr, fl, e, lag, _ = dur_cache[s]
            if kind == L:
                st = chain
                if overlap and prev_r is not None and prev_r[0][0] == s[0]:
                    # Murray & Chu: s_L may overlap the wait for the drone just recovered
                    st = max(chain - sl, prev_r[1] + dur_cache[prev_r[0]][1])
                prev_r = None
                lb = lower.get(s)
                if lb is not None and lb > st:
                    st = lb
                lstart[s] = st
                takeoff[s] = st + lag
                chain = st + sl
                if shift is not None:
                    air.add(s)
            else:
                ready = takeoff[s] + fl
                prev_r = (s, chain)
                st = chain if chain > ready else ready
                touchdown[s] = st
                chain = st + sr
                if shift is not None:
                    air.discard(s)
            if chain > last and not (kind == L and node == 0 and not depot_holds):
                last = chain
        if without_truck or (node == 0 and not at_depot):
            departure[p] = a
        else:
            departure[p] = last
    return changed


def _copy_shifted(route, p, off, delta, base, arrival, departure, chosen, takeoff, lstart, touchdown, launches,
                  recoveries):
    """Positions p … of ``base`` (at p + off …) shifted by ``delta``."""
    n_r = len(route)
    b_arr, b_dep, b_ord = base.arrival, base.departure, base.orders
    for q in range(p, n_r):
        arrival[q] = b_arr[q + off] + delta
        departure[q] = b_dep[q + off] + delta
        chosen[q] = b_ord[q + off]
        node = route[q]
        for x in launches.get(node, ()):
            takeoff[x] = base.takeoff[x] + delta
            lstart[x] = base.launch_start[x] + delta
        for x in recoveries.get(node, ()):
            touchdown[x] = base.touchdown[x] + delta


def _dispatch(node, a, t0, launch_list, recovery_list, takeoff, lower, dur_cache, serv, c1, driver):
    """Operation order at one stop by the non-delay rule (see the module docstring)."""
    if not recovery_list:
        ops = [(L, s) for s in launch_list]
        if node != 0 and node != c1:
            if driver and serv[node] > 0 and any(lower.get(s, 0.0) > a for s in launch_list):
                ops.insert(0, (S, None))
            else:
                ops.append((S, None))
        return ops
    serve = node != 0 and node != c1
    if not launch_list and len(recovery_list) == 1:
        s = recovery_list[0]
        rec = ((R, s),)
        if not serve:
            return rec
        if driver and takeoff[s] + dur_cache[s][2] > t0:
            return ((S, None), (R, s))
        return ((R, s), (S, None))
    relaunch = {s[0] for s in launch_list} & {s[0] for s in recovery_list}
    pend = []
    for s in launch_list:
        lb = lower.get(s, 0.0)
        pend.append((L, s, lb if lb > t0 else t0, 0 if s[0] not in relaunch else 9))
    for s in recovery_list:
        r = takeoff[s] + dur_cache[s][2]
        pend.append((R, s, r if r > t0 else t0, 1 if s[0] in relaunch else 2))
    if serve and driver:
        pend.append((S, None, a, 3))
    order = []
    t = t0
    while pend:
        best = None
        for x, item in enumerate(pend):
            kind, s, rel, prio = item
            if prio == 9:
                continue
            key = (0 if rel <= t + 1e-12 else 1, rel if rel > t else t, prio)
            if best is None or key < best[0]:
                best = (key, x)
        kind, s, rel, prio = pend.pop(best[1])
        order.append((kind, s))
        st = rel if rel > t else t
        if kind == S:
            t = st + serv[node]
        elif kind == L:
            t = st + dur_cache[s][0]
        else:
            t = st + dur_cache[s][1]
            if prio == 1:
                for x, item in enumerate(pend):
                    if item[0] == L and item[1][0] == s[0]:
                        pend[x] = (L, item[1], item[2], 0)
    if serve and not driver:
        order.append((S, None))
    return order
