"""Multi-trip drone delivery: drones based at a depot, several parcels per trip, several trips per drone.

>>> from routing.multitrip import solve
>>> from routing.multitrip.generate import generate
>>> result = solve(generate(8, 2, seed=1), method="exact", time_limit_s=10)
>>> result.status
'optimal'

:func:`solve` returns a :class:`routing.result.Result` whose
``solution`` is a :class:`MultiTripSolution` and ``evaluation`` its
:class:`MultiTripEvaluation` by the independent evaluator
(:func:`routing.multitrip.evaluate.evaluate`), run on every returned
solution.  ``objective_s`` is the makespan; ``bound_s`` a proven lower
bound of the first objective when it is the makespan (exact method).
Customers no drone class can serve on a trip of its own are left out of
the plan (``solution.unserved``); the plan is then infeasible and the
status ``"infeasible"``.  :func:`only_customers` with
:func:`servable_customers` gives the problem of the others.
"""

from __future__ import annotations

import time
from dataclasses import replace

from truckdrone.energy.errors import InputError
from truckdrone.routing.multitrip.evaluate import evaluate
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem, only_customers
from truckdrone.routing.multitrip.solution import MultiTripEvaluation, MultiTripSolution, Trip
from truckdrone.routing.multitrip.trips import evaluate_trips
from truckdrone.routing.result import Result, Statistics
from truckdrone.routing.stop import StoppingCriterion

__all__ = ["DroneClass", "MultiTripEvaluation", "MultiTripProblem", "MultiTripSolution", "Trip",
           "evaluate", "only_customers", "servable_customers", "solve"]

HEURISTIC_POOL_SHARE = 0.25
"""Share of the heuristic's time limit spent enumerating trips (by size: one customer, two, …; all of
them where the time allows) for recombination.  A tenth left Set_A1_Cust_45_1 (180 467 trips, 13.6 s
to enumerate on a loaded machine) incomplete at 60 s; a complete pool is what lets the heuristic hand
over to the exact method."""

WARM_START_MAX_S = 3.0
"""Most time the exact method spends on a heuristic plan that starts CP-SAT (instances of more than
:data:`WARM_START_MIN_CUSTOMERS` customers), at most half the time limit.  The plan is also what the
method returns when the pool cannot be solved in time (Set_A1_Cust_45_1 at 5 s: 177 000 trips)."""

WARM_START_MIN_CUSTOMERS = 10

WARM_START_DESCENTS = 1
"""The warm start stops after this many local searches once its plan is schedulable, from the
relaxed model's first local optimum: a longer search rarely changes the hint CP-SAT needs, and on
15–20 customers the full 3 s it used to take were most of the exact method's time
(Set_A1_Cust_15_1 ``travel``: 3.6 s in all with the 3-s start, CP-SAT's part 0.4–0.7 s; the start now
takes 0.17–0.21 s)."""


def servable_customers(problem: MultiTripProblem) -> tuple[list[int], list[int]]:
    """(customers some class can serve on a round trip of their own, the others)."""
    ok = set()
    for k, cls in enumerate(problem.fleet):
        cand = problem.customers[problem.parcel_kg[1:] <= cls.capacity_kg + 1e-12]
        if cand.size:
            data = evaluate_trips(problem, k, cand[:, None])
            ok.update(int(c) for c in cand[data.feasible])
    served = sorted(ok)
    return served, sorted(set(int(c) for c in problem.customers) - ok)


def _without_idle_drones(problem: MultiTripProblem) -> tuple[MultiTripProblem, list[int]]:
    """``problem`` with at most one drone per customer in each class, and each of its drones' id in ``problem``.

    A plan flies at most one drone per customer and drones of a class are alike, so the
    others would stay idle; the solvers' work and memory grow with the fleet.
    """
    cap = max(problem.n_customers, 1)
    if all(cls.count <= cap for cls in problem.fleet):
        return problem, list(range(problem.n_drones))
    ids = [problem.drones_of(k)[i] for k, cls in enumerate(problem.fleet) for i in range(min(cls.count, cap))]
    fleet = tuple(replace(cls, count=min(cls.count, cap)) for cls in problem.fleet)
    return replace(problem, fleet=fleet), ids


def solve(problem: MultiTripProblem, method: str = "heuristic", time_limit_s: float = 30.0, seed: int = 0,
          stop: StoppingCriterion | None = None) -> Result:
    """Plan the trips of every drone.

    Parameters
    ----------
    problem : MultiTripProblem
    method : {"heuristic", "exact"}
        ``"exact"``: every non-dominated feasible trip, CP-SAT set
        partitioning and scheduling; status ``"optimal"`` with a proof.
        ``"heuristic"``: energy-relaxed OR-Tools routing start, local search
        with exact energy checks, CP-SAT recombination; when the trips enumerated in
        :data:`HEURISTIC_POOL_SHARE` of the time are every non-dominated trip, the
        exact method on them from the first local optimum (status ``"optimal"`` when
        it proves its plan).
    time_limit_s : float
        Wall-time limit [s].
    seed : int
        Random seed.
    stop : StoppingCriterion, optional
        Also stop once it has no time left (e.g. a set
        :class:`~truckdrone.routing.stop.Interrupt`): the search ends at its
        next check, a CP-SAT solve within 0.1 s, and the best plan so far is returned.
    """
    if method not in ("heuristic", "exact"):
        raise InputError(f"method must be 'heuristic' or 'exact', got {method!r}")
    if not (isinstance(time_limit_s, (int, float)) and time_limit_s > 0):
        raise InputError(f"time_limit_s must be positive, got {time_limit_s!r}")
    t0 = time.perf_counter()
    original, (problem, drone_ids) = problem, _without_idle_drones(problem)
    servable, unserved = servable_customers(problem)
    bound = None
    trace: tuple = ()
    if method == "exact":
        from truckdrone.routing.multitrip.solve_exact import solve_exact
        from truckdrone.routing.multitrip.solve_heuristic import solve_heuristic
        hint = None
        if problem.n_customers > WARM_START_MIN_CUSTOMERS and servable:
            warm_s = min(0.5 * time_limit_s, WARM_START_MAX_S)
            warm, _, _ = solve_heuristic(problem, servable, time_limit_s=warm_s, seed=seed, stop=stop,
                                         descents=WARM_START_DESCENTS)
            hint = warm.trips if warm.penalty_s == 0 else None
        left = max(0.5, time_limit_s - (time.perf_counter() - t0))
        result, pool, status = solve_exact(problem, time_limit_s=left, seed=seed, hint=hint, stop=stop)
        trips = result.trips
        if trips is None and hint is not None:
            trips, status = hint, "feasible"
        if result.bound is not None and problem.objective[0] == "makespan":
            bound = result.bound
        evaluations = pool.checks
        iterations = len(pool)
    else:
        from truckdrone.routing.multitrip.solve_heuristic import solve_heuristic
        plan, search, trace = solve_heuristic(problem, servable, time_limit_s=time_limit_s * (1 - HEURISTIC_POOL_SHARE),
                                              seed=seed, pool_time_s=time_limit_s * HEURISTIC_POOL_SHARE, stop=stop)
        trips = plan.trips
        status = "optimal" if search.proven else "feasible"
        evaluations = search.checker.checks
        iterations = len(search.pool)
    runtime = time.perf_counter() - t0
    if trips is None:
        return Result(None, None, status, float("inf"), bound, runtime,
                           Statistics(iterations=iterations, evaluations=evaluations))
    trips = [replace(t, drone=drone_ids[t.drone]) for t in trips]
    solution = MultiTripSolution(tuple(sorted(trips, key=lambda t: (t.drone, t.start_s))), tuple(unserved))
    evaluation = evaluate(original, solution)
    if unserved:              # no trip can serve them: the plan serves the others, the problem is infeasible
        status = "infeasible"
    elif not evaluation.feasible:
        status = "unknown"
    statistics = Statistics(iterations=iterations, time_to_best_s=trace[-1][0] if trace else runtime,
                            objective_trace=tuple((t, k[1]) for t, k in trace), evaluations=evaluations)
    return Result(solution, evaluation, status, evaluation.makespan_s, bound, runtime, statistics)
