"""Exact method: enumerate every non-dominated feasible trip, then set partitioning + scheduling in CP-SAT.

The result is *optimal* when the enumeration was complete, its pruning proven
exact (:mod:`routing.multitrip.monotone`) and every lexicographic stage of
CP-SAT closed; the bound is then a bound of the real problem.
"""

from __future__ import annotations

import time

import numpy as np

from truckdrone.routing.multitrip.pool import TripPool, enumerate_trips
from truckdrone.routing.multitrip.problem import MultiTripProblem
from truckdrone.routing.multitrip.setpartition import ADDITIVE, PoolSolution, additive_values, solve_pool
from truckdrone.routing.multitrip.trips import evaluate_trips
from truckdrone.routing.stop import StoppingCriterion, stopped

ENUMERATION_SHARE = 0.4
"""Largest share of the time limit spent enumerating trips."""

DECOMPOSED_SHARE = 0.5
"""Share of the solving time given to the decomposition (objectives that are sums over trips) before
the joint model, started from its best plan, takes the rest.  Each proves optima the other does not
within a minute: Set_A1_Cust_35_3 (``travel``) the decomposition in 8 s, Set_A1_Cust_20_5 the joint
model in 28 s; together both within 60 s (12 s and 50 s)."""


def solve_exact(problem: MultiTripProblem, time_limit_s: float = 60.0, seed: int = 0, max_trips: int = 2_000_000,
                hint=None, stop: StoppingCriterion | None = None,
                pool: TripPool | None = None) -> tuple[PoolSolution, TripPool, str]:
    """Enumerate and solve; returns (pool solution, pool, status).  ``stop``: see :func:`routing.multitrip.solve`.

    ``pool``: trips enumerated already (:func:`enumerate_trips`), e.g. by the heuristic; the
    result is then proven only if that enumeration was complete.
    """
    t0 = time.perf_counter()
    if pool is None:
        pool = enumerate_trips(problem, max_trips=max_trips, time_limit_s=ENUMERATION_SHARE * time_limit_s, stop=stop)
    for trip in hint or ():          # a hinted order may be one the dominance filter left out
        k = int(problem.drone_class_index[trip.drone])
        data = evaluate_trips(problem, k, np.asarray([trip.customers]))
        if data.feasible[0]:
            pool.add(k, trip.customers, data, 0)
    left = max(0.5, time_limit_s - (time.perf_counter() - t0))
    if set(problem.objective) <= ADDITIVE:
        result = solve_pool(problem, pool, DECOMPOSED_SHARE * left, seed=seed, hint=hint, stop=stop)
        rest = time_limit_s - (time.perf_counter() - t0)
        if not (result.optimal or result.infeasible) and rest > 0.5 and not stopped(stop):
            joint = solve_pool(problem, pool, rest, seed=seed, hint=result.trips or hint, stop=stop, decompose=False)
            if joint.trips is None or result.trips is None:
                keep = result if joint.trips is None else joint
            else:
                ours, theirs = additive_values(problem, pool, [joint.trips, result.trips])
                keep = joint if ours <= theirs else result
            bounds = [b for b in (result.bound, joint.bound) if b is not None]
            result = PoolSolution(keep.trips, joint.optimal, joint.infeasible, max(bounds, default=None),
                                  result.stages + joint.stages)
    else:
        result = solve_pool(problem, pool, left, seed=seed, hint=hint, stop=stop)
    proven = pool.complete and pool.exact_pruning
    if result.trips is None:
        status = "infeasible" if (result.infeasible and proven) else "unknown"
    else:
        status = "optimal" if (result.optimal and proven) else "feasible"
    if not proven:
        result = PoolSolution(result.trips, False, False, None, result.stages)
    return result, pool, status
