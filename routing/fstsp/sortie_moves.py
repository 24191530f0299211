"""Moves of the sorties on a fixed truck tour: where a drone meets the truck between two of its sorties.

Re-inserting one customer (:class:`routing.fstsp.insertion.Inserter`) moves
one sortie's launch or recovery stop while the other sorties stay.  When a
drone is recovered at a stop and launched again from it, the best meeting
stop depends on both sorties: recovering the first drone customer one stop
later pays off only if the next sortie leaves from that later stop too, so
no single re-insertion finds it.  :func:`shift_meetings` moves the meeting
stop of every two consecutive sorties of a drone, (v, i, j, k) and
(v, k', j', m), to each stop q strictly between i and m, giving (v, i, j, q)
and (v, q, j', m); each allowed pair is timed exactly
(:func:`routing.fstsp.timing.compute`).
"""

from __future__ import annotations

from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.insertion import MAX_ROUNDS
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.timing import Timing, compute

EPS = 1e-6


def meeting_moves(data: Data, plan: Plan) -> list[tuple[int, tuple, tuple, tuple, tuple]]:
    """Every allowed shift of a meeting stop: (first changed route position, old pair, new pair).

    Returned as ``(position, a, b, a_new, b_new)`` with ``a``, ``b`` two
    consecutive sorties of one drone (by launch position) and ``a_new``,
    ``b_new`` the same customers meeting the truck at another stop.
    """
    pos = {n: p for p, n in enumerate(plan.route)}
    out = []
    for dd in data.drones:
        chain = sorted((s for s in plan.sorties if s[0] == dd.id), key=lambda s: pos[s[1]])
        for a, b in zip(chain, chain[1:]):
            lo, hi = pos[a[1]], pos[b[3]]
            for q in range(lo + 1, hi):
                node = plan.route[q]
                if node == a[3] and node == b[1]:
                    continue
                a_new, b_new = (a[0], a[1], a[2], node), (b[0], node, b[2], b[3])
                if dd.candidate[a_new[1], a_new[2], a_new[3]] and dd.candidate[b_new[1], b_new[2], b_new[3]]:
                    out.append((lo, a, b, a_new, b_new))
    return out


def shift_meetings(data: Data, plan: Plan, timing: Timing) -> tuple[Plan, Timing]:
    """Shift drones' meeting stops between consecutive sorties while the makespan drops (first improvement).

    Returns the improved plan and its timing (``plan`` and ``timing``
    themselves when no shift helps).
    """
    while True:
        for lo, a, b, a_new, b_new in meeting_moves(data, plan):
            sorties = [s for s in plan.sorties if s != a and s != b] + [a_new, b_new]
            t = compute(data, plan.route, sorties, base=timing, start=lo, max_rounds=MAX_ROUNDS)
            if t.feasible and t.makespan < timing.makespan - EPS:
                plan, timing = Plan(plan.route, sorties), t
                break
        else:
            return plan, timing


def split_insert(data: Data, plan: Plan, timing: Timing, j: int) -> tuple[Plan, Timing] | None:
    """Customer ``j`` on a drone that is busy: one of its sorties gives up the head or the tail of its stretch.

    A sortie (v, i, j0, k) and a stop q strictly between i and k become
    (v, i, j0, q), (v, q, j, m) with m at or after k, or (v, m, j, q),
    (v, q, j0, k) with m at or before i (m within the stretch where drone v
    is free otherwise): the drone meets the truck at q in between.  The
    insertion of :class:`routing.fstsp.insertion.Inserter` only offers a
    drone where it is free over the whole stretch, so a drone kept busy by
    one long sortie never gets a second customer there.  Every allowed split
    is timed exactly; returns the best plan and its timing, or None if none
    is feasible.
    """
    pos = {n: p for p, n in enumerate(plan.route)}
    route = plan.route
    best = None
    for a in plan.sorties:
        v, i, j0, k = a
        dd = data.drone(v)
        others = [s for s in plan.sorties if s != a]
        mine = [s for s in others if s[0] == v]
        free_from = max([pos[s[3]] for s in mine if pos[s[3]] <= pos[i]], default=0)
        free_to = min([pos[s[1]] for s in mine if pos[s[1]] >= pos[k]], default=len(route) - 1)
        for q in range(pos[i] + 1, pos[k]):
            node = route[q]
            pairs = []
            if dd.candidate[i, j0, node]:
                pairs += [((v, i, j0, node), (v, node, j, route[m])) for m in range(pos[k], free_to + 1)]
            if dd.candidate[node, j0, k]:
                pairs += [((v, route[m], j, node), (v, node, j0, k)) for m in range(free_from, pos[i] + 1)]
            for pair in pairs:
                if not all(dd.candidate[s[1], s[2], s[3]] for s in pair):
                    continue
                sorties = others + list(pair)
                first = min(pos[pair[0][1]], pos[i])
                t = compute(data, route, sorties, base=timing, start=first, max_rounds=MAX_ROUNDS)
                if t.feasible and (best is None or t.makespan < best[1].makespan - EPS):
                    best = (Plan(route, sorties), t)
    return best
