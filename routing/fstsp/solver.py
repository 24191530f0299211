"""Public entry point: :func:`solve` one truck with k ≥ 1 drones (FSTSP / mFSTSP)."""

from __future__ import annotations

import math
import random
import time

from truckdrone.energy.errors import InputError
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp import destroy
from truckdrone.routing.fstsp.construct import initial_plan, relaxed_plan
from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.insertion import Inserter
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.search import SearchParameters, SearchState, alns
from truckdrone.routing.fstsp.timing import compute
from truckdrone.routing.problem import Problem
from truckdrone.routing.result import Result, Statistics
from truckdrone.routing.solution import Solution
from truckdrone.routing.stop import MaxRuntime, Phase, StoppingCriterion


def _from_initial(data: Data, inserter: Inserter, solution: Solution):
    """A plan from a given solution; customers it does not serve are inserted."""
    try:
        plan = Plan.from_solution(solution)
    except ValueError as exc:
        raise InputError(f"initial solution: {exc}") from None
    ev = evaluate(data.problem, solution)
    if ev.schedule is None:
        raise InputError("initial solution: " + "; ".join(ev.violations))
    missing = sorted(set(range(1, data.c1)) - set(destroy.served(plan, data.c1)))
    timing = compute(data, plan.route, plan.sorties)
    if not timing.feasible:
        raise InputError("initial solution: no schedule meets every sortie's endurance")
    for j in missing:
        plan, timing = inserter.insert(plan, timing, j)
    return plan, timing


def _two_starts(data: Data, inserter: Inserter, stop: StoppingCriterion, rng: random.Random,
                params: SearchParameters, started: float, progress) -> SearchState:
    """The search from the savings construction, then (second half) from the truck-work relaxation; the best of both."""
    first = Phase(stop, 0.0, 0.5) if params.relaxation_time_s > 0 else stop
    plan, timing = initial_plan(data, inserter, rng, _tour_budget_s(first), out=_time_up(first))
    if params.relaxation_time_s <= 0:
        return alns(data, plan, timing, stop, rng, inserter, params, started, progress)
    best = alns(data, plan, timing, Phase(stop, 0.0, 0.5), rng, inserter, params, started, progress)
    if stop.fraction_done() >= 1.0:  # the run ended during the first start (an Interrupt, or no time left)
        return best
    second = Phase(stop, 0.5, 1.0)
    left = second.remaining_s()
    start = None
    if not math.isfinite(left):
        start = relaxed_plan(data, inserter, rng, params.relaxation_time_s, deterministic=True)
    elif RELAXATION_S_PER_ARC * data.c1 ** 2 <= 0.5 * left:
        start = relaxed_plan(data, inserter, rng, min(params.relaxation_time_s, 0.5 * left), out=_time_up(second))
    plan, timing = start if start is not None else (best.best, best.best_timing)   # no time for it: search on
    state = alns(data, plan, timing, second, rng, inserter, params, started,
                 _better_than(progress, best.best_timing.makespan))
    best.iterations += state.iterations
    if state.best_timing.makespan < best.best_timing.makespan - 1e-9:
        best.best, best.best_timing, best.time_to_best_s = state.best, state.best_timing, state.time_to_best_s
        best.trace += [(t, v) for t, v in state.trace if v < best.trace[-1][1] - 1e-9]
    return best


RELAXATION_S_PER_ARC = 5e-5
"""Time the truck-work relaxation start takes per truck arc (model, solve, tour and insertions: 12 s at 500
customers); the second start is left out when it would take more than half of its phase."""


def _tour_budget_s(stop: StoppingCriterion) -> float:
    """Safety limit of each OR-Tools tour of the construction: 5 s, at most a fifth of the time left."""
    left = stop.remaining_s()
    return 5.0 if not math.isfinite(left) else max(min(5.0, 0.2 * left), 0.05)


def _time_up(stop: StoppingCriterion):
    """``out()`` for the construction: the criterion's clock has run out (never without a clock)."""
    return lambda: stop.remaining_s() <= 0.0


def _better_than(progress, level: float):
    """``progress`` called only for plans better than ``level``."""
    if progress is None:
        return None

    def report(p):
        if p.best_s < level - 1e-9:
            progress(p)
    return report


def solve(problem: Problem, stop: StoppingCriterion | None = None, seed: int = 0, initial: Solution | None = None,
          progress=None, params: SearchParameters | None = None) -> Result:
    """Plan one truck and its drones: adaptive large-neighbourhood search from two starts.

    The first half of the run (by the stopping criterion's progress) starts
    from an OR-Tools tour improved by savings moves, the second from the truck
    stops of the truck-work relaxation (:mod:`routing.fstsp.bound`); the
    better plan is returned.

    Parameters
    ----------
    problem : Problem
        Any rules (:class:`routing.problem.Rules`), any energy models of the drones.
    stop : StoppingCriterion, optional
        When to stop (default ``MaxRuntime(10)``); iteration-based criteria give
        a result that depends only on ``seed``.
    seed : int
        Seed of the search's random choices.
    initial : Solution, optional
        A plan to start from (single-customer sorties); unserved customers are inserted.
    progress : callable, optional
        Called with a :class:`routing.fstsp.search.Progress` each time the best plan improves.
    params : SearchParameters, optional

    Returns
    -------
    Result
        The best plan with its operation orders, its evaluation by
        :func:`routing.evaluate.evaluate`, and the run's statistics.
    """
    started = time.perf_counter()
    stop = stop if stop is not None else MaxRuntime(10)
    if not isinstance(stop, StoppingCriterion):
        raise InputError(f"stop: expected a stopping criterion such as MaxRuntime(10), got {stop!r}")
    rng = random.Random(seed)
    params = params or SearchParameters()
    stop.start()   # the clock covers the sortie table and the construction too
    data = Data(problem)
    inserter = Inserter(data, params.n_exact, params.n_sure)
    if initial is not None:
        plan, timing = _from_initial(data, inserter, initial)
        state = alns(data, plan, timing, stop, rng, inserter, params, started, progress)
    else:
        state = _two_starts(data, inserter, stop, rng, params, started, progress)
    best = state.best
    ev = evaluate(problem, best.to_solution(state.best_timing.order_strings(best.route)))
    searched = evaluate(problem, best.to_solution())
    if searched.feasible and (not ev.feasible or searched.makespan_s < ev.makespan_s - 1e-9):
        ev = searched
    solution = best.to_solution(dict(ev.operation_order))
    runtime = time.perf_counter() - started
    trace = list(state.trace)
    if ev.feasible and ev.makespan_s < trace[-1][1] - 1e-9:
        trace.append((runtime, ev.makespan_s))
    stats = Statistics(iterations=state.iterations, time_to_best_s=state.time_to_best_s,
                       objective_trace=tuple(trace), evaluations=inserter.evaluations)
    return Result(solution=solution, evaluation=ev, status="feasible" if ev.feasible else "infeasible",
                       objective_s=ev.makespan_s, bound_s=None, runtime_s=runtime, statistics=stats)
