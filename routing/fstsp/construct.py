"""Initial plan: an OR-Tools truck tour through every customer, then customers moved to drones.

The tour (:func:`routing.fstsp.tsp.truck_tour`) is improved by taking each
customer out and re-inserting it at its best timed place, truck or sortie
(:func:`improve_each`), customers with the largest truck
detour first — the savings idea of Murray & Raj's Phase 1, with exact timing.
The moves stop when ``out()`` says the time is up; every step keeps a
complete plan, so what has been built so far is returned.
"""

from __future__ import annotations

import random
from typing import Callable

from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.destroy import remove_feasible
from truckdrone.routing.fstsp.insertion import Inserter
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.timing import Timing, compute
from truckdrone.routing.fstsp.tsp import truck_tour


def _never() -> bool:
    return False


def improve_each(data: Data, inserter: Inserter, plan: Plan, timing: Timing, passes: int = 1,
                 out: Callable[[], bool] = _never):
    """Take each customer out in turn and re-insert it at its best place; repeat while it helps (``passes`` times)."""
    for _ in range(passes):
        improved = False
        for j in [n for n in plan.route[1:-1]] + [s[2] for s in plan.sorties]:
            if out():
                return plan, timing
            partial, removed, t = remove_feasible(data, plan, [j])
            if len(removed) > 3:
                continue
            for r in removed:
                partial, t = inserter.insert(partial, t, r)
            if t.makespan < timing.makespan - 1e-6:
                plan, timing, improved = partial, t, True
        if not improved:
            break
    return plan, timing


def tsp_plan(data: Data, time_limit_s: float, solution_limit: int) -> tuple[Plan, Timing]:
    """All customers on the truck, in the order of an OR-Tools tour."""
    customers = list(range(1, data.c1))
    route = truck_tour(data.tau, customers, 0, data.c1, time_limit_s, solution_limit)
    plan = Plan(route, [])
    return plan, compute(data, plan.route, plan.sorties)


def savings_plan(data: Data, inserter: Inserter, plan: Plan, timing: Timing, rng: random.Random,
                 out: Callable[[], bool] = _never):
    """Move truck customers to drones (and back) while the makespan drops, largest detours first."""
    tau = data.tau
    r = plan.route
    detour = {r[p]: tau[r[p - 1], r[p]] + tau[r[p], r[p + 1]] - tau[r[p - 1], r[p + 1]]
              for p in range(1, len(r) - 1)}
    for j in sorted(detour, key=lambda n: -detour[n]):
        if out():
            return plan, timing
        if not data.drone_ok[j] or j not in plan.route or any(j in (s[1], s[3]) for s in plan.sorties):
            continue
        p = plan.route.index(j)
        partial = Plan(plan.route[:p] + plan.route[p + 1:], plan.sorties)
        t = compute(data, partial.route, partial.sorties, base=timing, start=p)
        new, t = inserter.insert(partial, t, j)
        if t.makespan < timing.makespan - 1e-6:
            plan, timing = new, t
    return improve_each(data, inserter, plan, timing, out=out)


def reroute(data: Data, inserter: Inserter, plan: Plan, time_limit_s: float, solution_limit: int,
            rng: random.Random) -> tuple[Plan, Timing]:
    """A new OR-Tools tour through the plan's truck customers; its drone customers inserted again."""
    trucks = plan.route[1:-1]
    route = truck_tour(data.tau, trucks, 0, data.c1, time_limit_s, solution_limit)
    new = Plan(route, [])
    timing = compute(data, new.route, new.sorties)
    drone = [s[2] for s in plan.sorties]
    rng.shuffle(drone)
    for j in drone:
        new, timing = inserter.insert(new, timing, j)
    return new, timing


def relaxed_plan(data: Data, inserter: Inserter, rng: random.Random, time_limit_s: float,
                 deterministic: bool = False, solution_limit: int = 100,
                 out: Callable[[], bool] = _never) -> tuple[Plan, Timing] | None:
    """A tour through the truck stops of the truck-work relaxation (:mod:`routing.fstsp.bound`), the others inserted.

    The relaxation chooses the stops that minimise the truck's own work when
    drones never keep it waiting; its customers off the truck are inserted at
    their best timed places (on the truck where no sortie fits), then each
    customer is moved once more (:func:`improve_each`).
    ``deterministic``: ``time_limit_s`` is CP-SAT's deterministic time, so
    that the plan does not depend on the machine's speed.  None when
    ``out()`` before every customer is placed.
    """
    from truckdrone.routing.fstsp.bound import truck_work_bound

    found = truck_work_bound(data.problem, time_limit_s, fleet=False, deterministic=deterministic)
    route = truck_tour(data.tau, list(found.truck_stops), 0, data.c1, max(time_limit_s, 1.0), solution_limit)
    plan = Plan(route, [])
    timing = compute(data, plan.route, plan.sorties)
    on_truck = set(found.truck_stops)
    rest = [j for j in range(1, data.c1) if j not in on_truck]
    rng.shuffle(rest)
    for j in rest:
        if out():
            return None
        plan, timing = inserter.insert(plan, timing, j)
    return improve_each(data, inserter, plan, timing, out=out)


def initial_plan(data: Data, inserter: Inserter, rng: random.Random, time_limit_s: float = 5.0,
                 solution_limit: int = 100, out: Callable[[], bool] = _never) -> tuple[Plan, Timing]:
    """OR-Tools tour, the savings moves, a new tour through the truck customers left, the savings moves again.

    ``solution_limit`` bounds the OR-Tools searches (so that the plan does not
    depend on the machine's speed); ``time_limit_s`` is a safety limit of each.
    Once ``out()`` the plan built so far is returned.
    """
    plan, timing = tsp_plan(data, time_limit_s, solution_limit)
    plan, timing = savings_plan(data, inserter, plan, timing, rng, out)
    if out():
        return plan, timing
    other, t2 = reroute(data, inserter, plan, time_limit_s, solution_limit, rng)
    other, t2 = savings_plan(data, inserter, other, t2, rng, out)
    return (other, t2) if t2.makespan < timing.makespan else (plan, timing)
