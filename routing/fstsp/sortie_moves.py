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
