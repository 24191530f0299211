"""One entry point for every problem: :func:`solve` picks the solver the fleet needs.

=====================  ==========================================  ===============================================
fleet                  heuristic                                   exact
=====================  ==========================================  ===============================================
truck (+ carried)      ALNS (:func:`truckdrone.routing.fstsp.solve`)  DP / CP-SAT (:mod:`truckdrone.routing.fstsp.exact`)
based drones only      multi-trip local search                     trip enumeration + CP-SAT set partitioning
truck + based drones   partition search (:mod:`~.pdstsp`)           joint CP-SAT (truck without carried drones)
=====================  ==========================================  ===============================================

With one carried drone and no launch, recovery or service times at the truck (the TSP-D), the
heuristic is the giant-tour search :func:`truckdrone.routing.fstsp.tspd_search.solve_tspd`.
Every returned plan is re-checked by :func:`truckdrone.routing.evaluate.evaluate`.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from truckdrone.energy.errors import InputError
from truckdrone.routing import pdstsp
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp import solve as solve_truck
from truckdrone.routing.fstsp.exact import solve_exact as solve_truck_exact
from truckdrone.routing.fstsp.split import split_applies
from truckdrone.routing.fstsp.tspd_search import solve_tspd
from truckdrone.routing.multitrip import solve as solve_trips
from truckdrone.routing.problem import Problem
from truckdrone.routing.result import Result
from truckdrone.routing.solution import Solution
from truckdrone.routing.sortie_table import sortie_table
from truckdrone.routing.speeds import leg_speeds
from truckdrone.routing.stop import MaxRuntime, Phase, StoppingCriterion
from truckdrone.routing.views import based_part, lift_trips
from truckdrone.routing.walks import revisited

METHODS = ("heuristic", "exact")


def solve(problem: Problem, stop: StoppingCriterion | None = None, method: str = "heuristic", seed: int = 0,
          initial: Solution | None = None, progress=None) -> Result:
    """Plan ``problem`` and return the best plan found with its evaluation.

    Parameters
    ----------
    problem : Problem
        Any fleet: a truck with or without carried drones, based drones, or both.
    stop : StoppingCriterion, optional
        When to stop (default ``MaxRuntime(10)``).  It bounds every method; the
        exact methods and the multi-trip heuristic need one with a clock
        (:class:`~truckdrone.routing.stop.MaxRuntime`), the truck heuristic
        is deterministic under :class:`~truckdrone.routing.stop.MaxIterations`.
    method : {"heuristic", "exact"}
        ``"exact"`` proves optimality where the time allows (status ``"optimal"``).
    seed : int
        Seed of the random choices.
    initial : Solution, optional
        A plan of the truck and its carried drones to start from (truck problems only).
    progress : callable, optional
        Called with a :class:`truckdrone.routing.fstsp.Progress` each time the
        truck heuristic's best plan improves.

    Returns
    -------
    Result
    """
    stop = MaxRuntime(10) if stop is None else stop
    if not isinstance(stop, StoppingCriterion):
        raise InputError(f"stop: expected a stopping criterion such as MaxRuntime(10), got {stop!r}")
    if method not in METHODS:
        raise InputError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if initial is not None and problem.based:
        raise InputError("initial: a starting plan is taken for problems without based drones only")
    if initial is not None and method != "exact" and revisited(initial):
        raise InputError(f"initial: the truck reaches node {revisited(initial)[0]} twice; the heuristic starts from "
                         f"routes that visit each node once (method exact takes walks)")
    clock = stop.remaining_s()
    needs_clock = method == "exact" or not problem.has_truck
    if needs_clock and not math.isfinite(clock):
        raise InputError(f"stop: method {method} on this problem needs a time limit, e.g. MaxRuntime(30)")
    active = without_idle_drones(problem)
    result = _dispatch(active, stop, method, seed, initial, progress, clock)
    if any(u.type.speeds is not None for u in problem.carried):
        result = _name_speeds(active, result)
    if active is not problem and result.solution is not None:   # the plan judged on the whole fleet
        ev = evaluate(problem, result.solution)
        status = result.status if ev.feasible else "infeasible"
        result = replace(result, evaluation=ev, status=status, objective_s=ev.makespan_s)
    return result


def without_idle_drones(problem: Problem) -> Problem:
    """``problem`` with at most one carried drone per customer of each type (the first ones by id).

    Every sortie serves at least one customer, so drones beyond the number of
    customers stay idle in every plan; the search's work grows with the
    fleet (``--drones 100000`` on 100 customers ran 43 s at a 5-s limit).
    Based drones are capped the same way by the multi-trip solvers.
    """
    cap = max(problem.n_customers, 1)
    counts: dict[int, int] = {}
    keep = []
    for u in problem.uavs:
        if u.type.mode == "carried":
            counts[id(u.type)] = counts.get(id(u.type), 0) + 1
            if counts[id(u.type)] > cap:
                continue
        keep.append(u)
    return problem if len(keep) == len(problem.uavs) else problem.with_uavs(keep)


def _dispatch(problem, stop, method, seed, initial, progress, clock) -> Result:
    kind = problem.kind
    if kind == "multitrip":
        return _solve_based(problem, method, clock, seed, stop)
    if kind == "pdstsp":
        if method == "exact":
            return pdstsp.solve_exact(problem, clock, seed, stop)
        return pdstsp.solve_heuristic(problem, stop, seed)
    if method == "exact":
        return solve_truck_exact(problem, time_limit_s=clock, warm_start=initial, seed=seed, stop=stop)
    if giant_tour_fits(problem):
        return solve_tspd(problem, stop=stop, seed=seed, initial=initial, progress=progress)
    if all(u.type.speeds is not None and u.type.speeds.policy in CHOSEN for u in problem.carried):
        return _chosen_speeds(problem, stop, seed, initial, progress)
    return solve_truck(problem, stop=stop, seed=seed, initial=initial, progress=progress)


CHOSEN = ("variable", "endurance")
"""Speed policies under which the planner chooses the speeds."""

SPEED_STARTS = ("maximum-range", "maximum")
"""Fixed speed policies searched first under a chosen one."""

START_SHARE = 0.25
"""Share of the run each fixed-speed start gets."""


def _chosen_speeds(problem: Problem, stop: StoppingCriterion, seed: int, initial: Solution | None,
                   progress) -> Result:
    """The truck heuristic when the speeds are chosen: fixed-speed starts, then the chosen-speed search.

    The search first plans at the maximum-range speeds and, where flying at
    the maximum speed keeps at least half of the sorties the chosen speeds
    allow, at the maximum speeds (a quarter of the run each; Raj & Murray's two
    initial speed sets play the same part).  It keeps the better of these
    plans under the chosen policy and searches on from it for the rest of the
    run.  A plan at fixed speeds is a plan at chosen ones, so the result is
    never worse than its starts.  When every leg's maximum-range speed is the
    maximum (a slow type), the two starts are one problem, searched once.
    """
    started = time.perf_counter()
    stop.start()
    starts, runs = [], []      # (makespan under the chosen policy, plan)
    if initial is not None:
        starts.append((evaluate(problem, initial).makespan_s, initial))
    chosen = sum(int(sortie_table(problem, t).candidate.sum()) for t in _carried_types(problem))
    begin = 0.0
    for policy in SPEED_STARTS:
        fixed = problem.with_speed_policy(policy)
        kept = sum(int(sortie_table(fixed, t).candidate.sum()) for t in _carried_types(fixed))
        if policy == "maximum" and (kept < 0.5 * chosen or _range_is_maximum(problem)):
            continue
        phase = Phase(stop, begin, begin + START_SHARE)
        begin += START_SHARE
        res = solve_truck(fixed, stop=phase, seed=seed, initial=initial)
        runs.append(res)
        if res.solution is None:
            continue
        free = replace(res.solution, sorties=tuple(s.with_speeds(None) for s in res.solution.sorties))
        ev = evaluate(problem, free)
        if ev.feasible:
            starts.append((ev.makespan_s, free))
    final = None
    # the search's own timing may still fail to order a start's operations under the chosen
    # speeds (the evaluator searches orders more widely): then the next start, or none
    for _, plan in sorted(starts, key=lambda x: x[0]) + [(math.inf, None)]:
        try:
            final = solve_truck(problem, stop=Phase(stop, begin, 1.0), seed=seed, initial=plan, progress=progress)
            break
        except InputError:
            continue
    iterations = sum(r.statistics.iterations for r in runs) + final.statistics.iterations
    return replace(final, runtime_s=time.perf_counter() - started,
                   statistics=replace(final.statistics, iterations=iterations))


def _range_is_maximum(problem: Problem) -> bool:
    """Whether every carried type's maximum-range speed is its maximum speed (to 1 ppm, the tolerance of
    the speed search), empty and with any parcel."""
    payloads = np.unique(np.concatenate([[0.0], np.asarray(problem.parcel_kg, dtype=float)]))
    for dtype in _carried_types(problem.with_speed_policy("maximum-range")):
        if not np.all(leg_speeds(dtype, payloads) >= dtype.speeds.max_m_s * (1 - 1e-6)):
            return False
    return True


def _carried_types(problem: Problem) -> list:
    """The distinct carried drone types, in fleet order."""
    out: dict[int, object] = {}
    for u in problem.carried:
        out.setdefault(id(u.type), u.type)
    return list(out.values())


def _name_speeds(problem: Problem, result: Result) -> Result:
    """The plan with every sortie's leg speeds written out as its evaluation flew them, re-evaluated.

    Under a chosen speed policy the evaluator picks the speeds of a sortie
    that names none (:class:`routing.speeds.SortieSpeeds`); the returned plan
    names them, so that it is re-checked at fixed speeds.
    """
    ev = result.evaluation
    if result.solution is None or ev is None or ev.schedule is None:
        return result
    flown = {t.sortie: t.speeds_m_s for t in ev.schedule.sorties}
    sorties = tuple(s if s.speeds_m_s is not None else s.with_speeds(flown[s]) for s in result.solution.sorties)
    solution = replace(result.solution, sorties=sorties, operation_order=dict(ev.operation_order))
    named = evaluate(problem, solution)
    status = result.status if named.feasible else "infeasible"
    return replace(result, solution=solution, evaluation=named, status=status, objective_s=named.makespan_s)


def giant_tour_fits(problem: Problem) -> bool:
    """Whether the heuristic is the giant-tour search (:mod:`~.fstsp.tspd_search`) rather than the ALNS.

    It is for one carried drone without launch, recovery or service times at
    the truck (the TSP-D of Agatz et al.), where the exact split of a tour
    times every operation as the evaluator does.
    """
    if problem.kind != "fstsp" or split_applies(problem) is not None:
        return False
    dtype = problem.carried[0].type
    handling = dtype.launch_time_s + dtype.recovery_time_s + (problem.rules.depot_launch_time_s or 0.0)
    return handling == 0 and not problem.truck_service_s.any()


def _solve_based(problem: Problem, method: str, time_limit_s: float, seed: int, stop: StoppingCriterion) -> Result:
    """Based drones only: the multi-trip solvers on the drones' view, the plan lifted back and re-evaluated."""
    eligible = [c for c in problem.customers if problem.drone_eligible[c]]
    part = based_part(problem, eligible)
    res = solve_trips(part.problem, method, time_limit_s=time_limit_s, seed=seed, stop=stop)
    if res.solution is None:
        return Result(None, None, res.status, math.inf, res.bound_s, res.runtime_s, res.statistics)
    solution = Solution(trips=lift_trips(part, res.solution.trips))
    ev = evaluate(problem, solution)
    status = res.status if ev.feasible else "infeasible"
    return Result(solution, ev, status, ev.makespan_s, res.bound_s, res.runtime_s, res.statistics)
