"""Exact FSTSP / mFSTSP solver with free solvers: a dynamic programme for one drone, CP-SAT otherwise.

:func:`solve_exact` starts from the best known plan (the warm start and the
optimal truck-only tour), then

* with one drone, ``require_driver`` and ``require_truck_at_depot`` (Murray &
  Chu's FSTSP, Murray & Raj with one UAV), runs the dynamic programme of
  :mod:`routing.fstsp.exact_dp`, exact in floating point;
* otherwise builds the integer-time relaxation of
  :mod:`routing.fstsp.exact_model`, solves it with OR-Tools CP-SAT within the
  time limit and reports the bound CP-SAT proved.  Because the model rounds
  durations down (and endurance windows up), that bound is a valid lower
  bound of the real makespan; ``"optimal"`` then means CP-SAT closed the
  integer model, and the remaining gap is the rounding of at most one time
  unit per operation on the truck's chain (with the default of a
  millisecond, a relative gap of the order of 1e-6).

Every plan is re-timed by :func:`routing.evaluate.evaluate`; the reported
objective and the returned evaluation are the evaluator's.
"""

from __future__ import annotations

import math
import os
import time
from typing import Callable

from ortools.sat.python import cp_model

from truckdrone.energy.errors import InputError
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp import exact_dp, exact_model
from truckdrone.routing.fstsp.bound import held_times
from truckdrone.routing.fstsp.exact_model import Model, drone_types, floor_units
from truckdrone.routing.fstsp.exact_tsp import chain_lower_bound, truck_only_tour
from truckdrone.routing.problem import Problem
from truckdrone.routing.result import Result, Statistics
from truckdrone.routing.solution import Evaluation, Solution, Sortie
from truckdrone.routing.stop import MaxRuntime, MultipleCriteria, StopSearchOn, StoppingCriterion
from truckdrone.routing.walks import revisited

METHODS = ("auto", "cp-sat", "dp")
"""Values of ``method``."""

PROOF_REL_GAP = 1e-4
"""A closed CP-SAT search is reported optimal if the re-timed plan is within this relative gap of the bound
(or within the rounding of the integer model)."""

DEFAULT_SCALE = 1000.0
"""Time units per second of the integer model (milliseconds)."""


DP_ALWAYS_CUSTOMERS = 12
"""Up to this many customers ``method="auto"`` takes the dynamic programme whatever the time limit
(it needs well under a second there); above, only when it is expected to end within half the limit."""


def solve_exact(problem: Problem, time_limit_s: float = 60.0, warm_start=None,
                log: Callable[[str], None] | None = None, *, scale: float = DEFAULT_SCALE,
                method: str = "auto", workers: int | None = None, seed: int = 0,
                stop: StoppingCriterion | None = None, relaxed_speeds: bool = False) -> Result:
    """Solve an FSTSP / mFSTSP to proven optimality, or as far as the time limit allows.

    Parameters
    ----------
    problem : Problem
        Any rules of :class:`routing.problem.Rules`, any drone energy model
        (sortie feasibility comes from :func:`routing.sortie_table.sortie_table`).
    time_limit_s : float
        Wall-time limit of the whole call [s].
    warm_start : Solution or Result, optional
        A plan to start from (e.g. the heuristic's); ignored if infeasible.
    log : callable, optional
        Receives one line of text per event (new incumbent, end of search).
    method : {"auto", "cp-sat", "dp"}
        ``"dp"``: the dynamic programme of :mod:`routing.fstsp.exact_dp` (one
        drone, ``require_driver`` and ``require_truck_at_depot``, at most
        :data:`~routing.fstsp.exact_dp.DP_MAX_CUSTOMERS` customers);
        ``"cp-sat"``: the CP-SAT model (any fleet and rules); ``"auto"``: the
        programme where it applies (above :data:`DP_ALWAYS_CUSTOMERS` customers
        only when :func:`~routing.fstsp.exact_dp.estimated_s` is at most half
        of ``time_limit_s``), else CP-SAT.
    scale : float
        Time units per second of the integer model.
    workers : int, optional
        CP-SAT search workers (default: the number of CPUs, at least 4, at most 8; a portfolio of 4
        outperforms one of 2 even on 2 cores).
    seed : int
        CP-SAT random seed.
    stop : StoppingCriterion, optional
        Also end the CP-SAT search once ``stop`` has no time left (e.g. a set
        :class:`~routing.stop.Interrupt`); checked ten times a second.
    relaxed_speeds : bool
        For drone types whose speeds are chosen (``docs/speeds.md``): let
        CP-SAT plan with the sortie windows of *continuous* speeds, bounded
        from the speed grid by its loss, so that ``bound_s`` bounds the
        makespan over all speeds while the plan stays one at grid speeds.
        The gap between the two is the most the 0.01-m/s speed grid can lose;
        ``"optimal"`` then says it loses nothing.  CP-SAT only.

    Returns
    -------
    Result
        ``status`` is ``"optimal"`` when the search closed, ``"feasible"``
        when it stopped at the time limit with a plan, ``"unknown"`` if it
        has none (cannot happen: the truck-only tour is always feasible);
        ``bound_s`` is the proven lower bound [s].
    """
    start = time.perf_counter()
    if method not in METHODS:
        raise InputError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if method == "dp" and not exact_dp.supports(problem):
        raise InputError("method 'dp' needs one drone, require_driver, require_truck_at_depot, no "
                         f"relaunch_overlaps_launch, at most {exact_dp.DP_MAX_CUSTOMERS} customers and, under "
                         f"allow_truck_revisits, round trips and truck times that obey the triangle inequality")
    if not (isinstance(time_limit_s, (int, float)) and time_limit_s >= 0):
        raise InputError(f"time_limit_s: expected a non-negative number of seconds, got {time_limit_s!r}")
    say = log or (lambda _msg: None)
    deadline = start + float(time_limit_s)
    types = drone_types(problem, relaxed_speeds)
    exact_model.check_rules(problem.rules, types)
    trace: list[tuple[float, float]] = []
    best_sol, best_eval = None, None

    def offer(solution: Solution | None, label: str) -> None:
        nonlocal best_sol, best_eval
        if solution is None:
            return
        ev = evaluate(problem, solution)
        if not ev.feasible:
            say(f"{label}: infeasible plan ignored ({ev.violations[0]})")
            return
        if best_eval is None or ev.makespan_s < best_eval.makespan_s - 1e-9:
            best_sol, best_eval = Solution(solution.truck_route, solution.sorties, ev.operation_order), ev
            trace.append((time.perf_counter() - start, ev.makespan_s))
            say(f"{label}: makespan {ev.makespan_s:.6f} s")

    offer(Solution(truck_only_tour(problem)), "truck-only tour")
    if warm_start is not None:
        offer(getattr(warm_start, "solution", warm_start), "warm start")
    bound = min(chain_lower_bound(problem, _chain_cost(problem)), best_eval.makespan_s)
    closed, branches = False, 0
    if relaxed_speeds and method == "dp":
        raise InputError("relaxed_speeds: the bound over continuous speeds needs method cp-sat")
    # auto: the programme when it is expected to finish in half the time (CP-SAT keeps the rest)
    use_dp = not relaxed_speeds and (method == "dp" or (
        method == "auto" and exact_dp.supports(problem)
        and (problem.n_customers <= DP_ALWAYS_CUSTOMERS or exact_dp.estimated_s(problem) <= 0.5 * time_limit_s)))
    if use_dp and deadline > time.perf_counter():
        found = exact_dp.solve_dp(problem, deadline)
        if found is None:
            say("dynamic programme: stopped at the time limit")
        else:
            offer(found[0], "dynamic programme")
            # the programme's value is the optimum; its plan, re-timed, must give it back
            closed = best_eval.makespan_s <= found[1] + 1e-6 * max(1.0, found[1])
            if closed:
                bound = found[1]
            say(f"dynamic programme: optimum {found[1]:.6f} s" if closed else
                f"dynamic programme: plan re-timed at {best_eval.makespan_s:.6f} s, not {found[1]:.6f} s")
    remaining = deadline - time.perf_counter()
    sorties = sum(len(t.candidates) for t in types)
    searching = remaining > 0 and not closed and not (use_dp and method == "dp")
    if searching and BUILD_S_PER_SORTIE * sorties > 0.5 * remaining:
        # the model would not be built in time: the truck-work relaxation bounds (a quarter of the time
        # left) and the heuristic plans (the rest)
        say(f"CP-SAT: {sorties} candidate sorties take about {BUILD_S_PER_SORTIE * sorties:.0f} s to model, "
            f"more than half of the {remaining:.1f} s left; the relaxation bounds and the heuristic plans instead")
        from truckdrone.routing.fstsp.bound import truck_work_bound
        from truckdrone.routing.fstsp.solver import solve as heuristic

        bound = max(bound, truck_work_bound(problem, 0.25 * remaining).bound_s)
        clock = MaxRuntime(max(deadline - time.perf_counter(), 0.05))
        found = heuristic(problem, stop=clock if stop is None else MultipleCriteria([clock, stop]), seed=seed,
                          initial=None if revisited(best_sol) else best_sol)
        offer(found.solution, "heuristic")
    elif searching:
        model = exact_model.build(problem, types, best_eval.makespan_s, scale)
        if not revisited(best_sol):
            _hint(model, best_sol, best_eval)
        solver = cp_model.CpSolver()
        solver.parameters.max_time_in_seconds = max(deadline - time.perf_counter(), 1e-3)
        solver.parameters.num_workers = workers or min(max(os.cpu_count() or 1, 4), 8)
        solver.parameters.random_seed = seed
        solver.parameters.linearization_level = 2
        # presolve probing costs more than it saves on these models (about twice as fast without it)
        solver.parameters.cp_model_probing_level = 0
        recorder = _Recorder(model, start, say)
        with StopSearchOn(stop, solver):
            status = solver.Solve(model.cp, recorder)
        branches = int(solver.NumBranches())
        if recorder.values is not None:
            offer(extract(model, problem, recorder.values), "CP-SAT")
        if problem.rules.allow_truck_revisits:
            pass    # CP-SAT's routes visit each node once: its bound does not hold for walks
        elif status == cp_model.INFEASIBLE:
            # not even the relaxation has a plan better than the incumbent: it is optimal
            bound = best_eval.makespan_s
        elif status != cp_model.UNKNOWN or solver.BestObjectiveBound() > 0:
            bound = max(bound, solver.BestObjectiveBound() / scale)
        # closed for the integer model; for the real problem only if the re-timed plan is within the
        # rounding (one unit per arc and operation of the truck's chain) or 0.01 % of the bound
        rounding = (3 * problem.n_customers + 2) / scale
        closed = not problem.rules.allow_truck_revisits and status in (cp_model.OPTIMAL, cp_model.INFEASIBLE) and \
            best_eval.makespan_s - bound <= max(rounding, PROOF_REL_GAP * best_eval.makespan_s)
        say(f"CP-SAT: {solver.StatusName(status)}, {branches} branches")
    bound = min(bound, best_eval.makespan_s)
    runtime = time.perf_counter() - start
    say(f"end: {'OPTIMAL' if closed else 'FEASIBLE'}, makespan {best_eval.makespan_s:.6f} s, "
        f"bound {bound:.6f} s, {runtime:.2f} s")
    stats = Statistics(iterations=branches, time_to_best_s=trace[-1][0], objective_trace=tuple(trace),
                       evaluations=len(trace))
    return Result(best_sol, best_eval, "optimal" if closed else "feasible", best_eval.makespan_s, bound,
                       runtime, stats)


BUILD_S_PER_SORTIE = 4e-5
"""Time to build and hint the CP-SAT model per candidate sortie (18 s for 440 000 at 100 customers); a
model that would take over half the time left is not built."""


def _chain_cost(problem: Problem) -> dict[int, float]:
    """Least time the truck's chain spends on a sortie serving each customer [s] (see :func:`chain_lower_bound`)."""
    h = held_times(problem)[0]
    return {j: float(h[j]) for j in range(1, problem.end_depot) if math.isfinite(h[j])}


class _Recorder(cp_model.CpSolverSolutionCallback):
    """Keeps the values of the model's last (best) solution."""

    def __init__(self, model: Model, start: float, say):
        super().__init__()
        self._model = model
        self._start = start
        self._say = say
        self._vars = _decision_vars(model)
        self.values = None

    def on_solution_callback(self):
        self.values = {v.Index(): self.Value(v) for v in self._vars}
        self._say(f"CP-SAT incumbent {self.ObjectiveValue() / self._model.scale:.3f} s (model time) "
                  f"at {time.perf_counter() - self._start:.2f} s")


def _decision_vars(model: Model) -> list:
    out = list(model.arcs.values()) + list(model.x.values())
    for table in (model.launch_start, model.launch_end, model.recovery_start, model.recovery_end, model.serve_start,
                  model.takeoff):
        out += list(table.values())
    return out


def extract(model: Model, problem: Problem, values: dict) -> Solution:
    """The plan of a model solution: route, named sorties, operation order at each stop."""
    c1 = problem.end_depot
    val = lambda v: values[v.Index()]  # noqa: E731
    succ = {a: b for (a, b), lit in model.arcs.items() if val(lit)}
    route = [0]
    while route[-1] != c1:
        route.append(succ[route[-1]])
    chosen = [(ti, s) for (ti, s), lit in model.x.items() if val(lit)]
    names = _name_drones(model, chosen, val)
    sorties, ops = [], {n: [] for n in route}
    for (ti, (i, j, k)), drone in zip(chosen, names):
        sorties.append(Sortie(drone, i, (j,), k))
        ops[i].append((val(model.launch_start[j]), val(model.launch_end[j]), 2, f"L{drone}"))
        ops[k].append((val(model.recovery_start[j]), val(model.recovery_end[j]), 0, f"R{drone}"))
    for n in route[1:-1]:
        start = val(model.serve_start[n])
        ops[n].append((start, start, 1, "S"))
    orders = {n: _relaunch_after_recovery([op for *_, op in sorted(lst)]) for n, lst in ops.items()}
    return Solution(tuple(route), tuple(sorties), orders)


def _relaunch_after_recovery(order: list[str]) -> tuple[str, ...]:
    """``order`` with each launch placed right after the recovery of the same drone, when it came before.

    Under ``relaunch_overlaps_launch`` the model may put a relaunch's interval
    before the recovery (its s_L overlapping the wait); the evaluator's order
    has it directly after.
    """
    for op in [o for o in order if o[0] == "L"]:
        rec = f"R{op[1:]}"
        if rec in order and order.index(op) < order.index(rec):
            order.remove(op)
            order.insert(order.index(rec) + 1, op)
    return tuple(order)


def _name_drones(model: Model, chosen, val) -> list[int]:
    """Drone ids for the chosen sorties: a drone is free again once its recovery has ended."""
    events = []
    for idx, (ti, (_, j, _)) in enumerate(chosen):
        events.append((val(model.takeoff[j]) if j in model.takeoff else val(model.launch_start[j]), 1, idx, ti))
        events.append((val(model.recovery_end[j]), 0, idx, ti))
    pools = {ti: sorted(t.drone_ids, reverse=True) for ti, t in enumerate(model.types)}
    names = [0] * len(chosen)
    for _, take, idx, ti in sorted(events):
        if take:
            names[idx] = pools[ti].pop()
        else:
            pools[ti].append(names[idx])
            pools[ti].sort(reverse=True)
    return names


def _hint(model: Model, solution: Solution, evaluation: Evaluation) -> None:
    """Give CP-SAT the incumbent as its first solution to try."""
    cp = model.cp
    route = solution.truck_route
    on = set(zip(route, route[1:]))
    for key, lit in model.arcs.items():
        cp.AddHint(lit, key in on)
    type_of = {}
    for ti, t in enumerate(model.types):
        for d in t.drone_ids:
            type_of[d] = ti
    used = {(type_of[s.drone], (s.launch, s.customers[0], s.recovery)) for s in solution.sorties}
    for key, lit in model.x.items():
        cp.AddHint(lit, key in used)
    for j, lit in model.visit.items():
        cp.AddHint(lit, j in route)
    sched = evaluation.schedule
    fl = lambda s: floor_units(s, model.scale)  # noqa: E731
    for node in route:
        cp.AddHint(model.arrival[node], fl(sched.arrival_s[node]))
        cp.AddHint(model.depart[node], fl(sched.departure_s[node]))
    for o in sched.operations:
        if o.op == "S":
            cp.AddHint(model.serve_start[o.node], fl(o.start_s))
            continue
        sortie = next(s for s in solution.sorties
                      if (o.op[0] == "L" and s.launch == o.node or o.op[0] == "R" and s.recovery == o.node)
                      and str(s.drone) == o.op[1:])
        j = sortie.customers[0]
        if o.op[0] == "L":
            cp.AddHint(model.launch_start[j], fl(o.start_s))
        else:
            cp.AddHint(model.recovery_start[j], fl(o.start_s))
