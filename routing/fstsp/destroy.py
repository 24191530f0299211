"""Destroy operators of the large-neighbourhood search: which customers to take out of a plan.

Removing a truck customer also removes the sorties launched or recovered at
it; their customers join the removed ones.
"""

from __future__ import annotations

import random

import numpy as np

from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.timing import Timing, compute


def remove(plan: Plan, customers, c1: int) -> tuple[Plan, list[int]]:
    """Plan without ``customers``; returns it and every customer taken out."""
    out = set(customers)
    changed = True
    sorties = list(plan.sorties)
    while changed:
        changed = False
        keep = []
        for s in sorties:
            if s[2] in out or s[1] in out or s[3] in out:
                if s[2] not in out:
                    out.add(s[2])
                    changed = True
            else:
                keep.append(s)
        sorties = keep
    route = [n for n in plan.route if n not in out]
    return Plan(route, sorties), sorted(out)


def remove_feasible(data: Data, plan: Plan, customers) -> tuple[Plan, list[int], Timing]:
    """:func:`remove`, then drop sorties until the rest has a schedule.

    Taking operations out can make the endurance of a remaining sortie
    impossible to meet (an earlier launch, the truck held by the same driver);
    the sorties whose endurance fails are dropped, latest launch first.
    """
    partial, removed = remove(plan, customers, data.c1)
    timing = compute(data, partial.route, partial.sorties)
    while not timing.feasible:
        pos = {n: p for p, n in enumerate(partial.route)}
        culprits = timing.delayed or partial.sorties
        drop = max(culprits, key=lambda s: (pos[s[1]], s))
        partial = Plan(partial.route, [s for s in partial.sorties if s != drop])
        removed.append(drop[2])
        timing = compute(data, partial.route, partial.sorties)
    return partial, removed, timing


def served(plan: Plan, c1: int) -> list[int]:
    """Customers of the plan (truck and drone)."""
    return [n for n in plan.route if 0 < n < c1] + [s[2] for s in plan.sorties]


def random_removal(data: Data, plan: Plan, q: int, rng: random.Random) -> list[int]:
    """``q`` customers chosen uniformly."""
    cs = served(plan, data.c1)
    return rng.sample(cs, min(q, len(cs)))


def related_removal(data: Data, plan: Plan, q: int, rng: random.Random) -> list[int]:
    """A random customer and its ``q − 1`` nearest (truck time both ways)."""
    cs = served(plan, data.c1)
    seed = rng.choice(cs)
    arr = np.asarray(cs)
    dist = data.tau[seed, arr] + data.tau[arr, seed]
    order = np.argsort(dist, kind="stable")
    return [int(arr[x]) for x in order[: min(q, len(cs))]]


def segment_removal(data: Data, plan: Plan, q: int, rng: random.Random) -> list[int]:
    """A run of consecutive truck stops and the drone customers launched within it."""
    inner = plan.route[1:-1]
    if not inner:
        return random_removal(data, plan, q, rng)
    length = max(1, min(len(inner), (q + 1) // 2))
    first = rng.randrange(0, len(inner) - length + 1)
    seg = set(inner[first:first + length])
    drone = [s[2] for s in plan.sorties if s[1] in seg or s[3] in seg]
    return sorted(seg) + drone


def drone_removal(data: Data, plan: Plan, q: int, rng: random.Random) -> list[int]:
    """``q`` drone customers (their sorties are re-planned), or random ones if there are none."""
    cs = [s[2] for s in plan.sorties]
    if not cs:
        return random_removal(data, plan, q, rng)
    return rng.sample(cs, min(q, len(cs)))


def reverse_segment(data: Data, plan: Plan, q: int, rng: random.Random) -> tuple[Plan, list[int]]:
    """Reverse a stretch of the truck route (2-opt); sorties launched or recovered in it are re-planned.

    Returns the reversed plan (without those sorties) and their customers plus
    ``q // 3`` random others.
    """
    n = len(plan.route)
    if n < 4:
        return plan, random_removal(data, plan, q, rng)
    a = rng.randrange(1, n - 2)
    b = rng.randrange(a + 1, n - 1)
    route = plan.route[:a] + plan.route[a:b + 1][::-1] + plan.route[b + 1:]
    seg = set(plan.route[a:b + 1])
    out = [s[2] for s in plan.sorties if s[1] in seg or s[3] in seg]
    keep = [s for s in plan.sorties if s[2] not in out]
    new = Plan(route, keep)
    extra = random_removal(data, new, q // 3, rng) if q >= 3 else []
    return new, out + [j for j in extra if j not in out]


def _plain(op):
    def run(data, plan, q, rng):
        return plan, op(data, plan, q, rng)
    run.__doc__ = op.__doc__
    return run


OPERATORS = {
    "random": _plain(random_removal),
    "related": _plain(related_removal),
    "segment": _plain(segment_removal),
    "drone": _plain(drone_removal),
    "reverse": reverse_segment,
}
"""Name -> operator(data, plan, q, rng) returning (plan, customers to take out)."""
