"""A truck and based drones in parallel: the parallel drone scheduling TSP (PDSTSP) and its generalisation.

Murray & Chu (2015) introduced the PDSTSP: the truck serves some customers
on a tour while drones based at the depot serve the others on round trips;
the makespan is when the last vehicle is back.  Here the truck may also carry
drones (its part is then an mFSTSP) and the based drones may fly multi-parcel
trips (their part is then a multi-trip drone routing problem).  A plan is a
*partition* of the customers between the two parts plus a plan of each part.

Heuristic (:func:`solve_heuristic`): start with every customer a based drone
can serve given to the based drones, then move one customer at a time from
the part that ends last to the other (the candidate with the best ratio of
saving to cost first), each partition judged by planning both parts
(:func:`truckdrone.routing.fstsp.solve` and the multi-trip heuristic, on short
budgets); a partition is kept when the makespan improves.  When no move
improves, two customers swap parts at random.  The best partition is
re-planned with the rest of the time.

Exact (:func:`solve_exact`, truck without carried drones): one CP-SAT model,
the multi-trip set partitioning over every non-dominated feasible trip
(:mod:`truckdrone.routing.multitrip.setpartition`) with the truck's tour as an
alternative way to serve each customer (:class:`TruckCircuit`).
"""

from __future__ import annotations

import math
import random
import time

import numpy as np
from ortools.sat.python import cp_model

from truckdrone.energy.errors import InputError
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp import solve as solve_truck
from truckdrone.routing.multitrip import servable_customers, solve as solve_trips
from truckdrone.routing.multitrip.pool import enumerate_trips
from truckdrone.routing.multitrip.setpartition import solve_pool
from truckdrone.routing.multitrip.trips import evaluate_trips
from truckdrone.routing.problem import Problem
from truckdrone.routing.result import Result, Statistics
from truckdrone.routing.solution import Solution
from truckdrone.routing.stop import MaxIterations, MaxRuntime, StoppingCriterion
from truckdrone.routing.views import based_part, lift_trips, lift_truck, local_trips, truck_part

POLISH_SHARE = 0.3
"""Share of the run spent re-planning the best partition (truck with carried drones)."""

JOINT_START = 0.4
"""Progress at which the search of a truck without carried drones hands over to the joint model
over the trips it can enumerate in the time left (seeded with the search's best plan)."""

TRIES_PER_STEP = 4
"""Candidate moves judged before a step gives up and swaps at random."""


def drone_customers(problem: Problem) -> list[int]:
    """Customers a based drone may serve: eligible, and on a feasible round trip of their own."""
    part = based_part(problem)
    served, _ = servable_customers(part.problem)
    return [int(part.node(c)) for c in served if problem.drone_eligible[part.node(c)]]


class _Judge:
    """Plans of both parts for a partition, cached by the based drones' customers."""

    def __init__(self, problem: Problem, seed: int, stop: StoppingCriterion | None = None):
        self.problem = problem
        self.seed = seed
        self.stop = stop
        self.cache: dict[frozenset, tuple] = {}
        self.plans = 0

    def truck(self, customers, budget_s: float, iterations: int):
        if not customers:
            return 0.0, Solution((0, self.problem.end_depot))
        part = truck_part(self.problem, customers)
        res = solve_truck(part.problem, stop=MaxIterations(iterations) | MaxRuntime(budget_s), seed=self.seed)
        return res.objective_s, lift_truck(part, res.solution)

    def trips(self, customers, budget_s: float):
        if not customers:
            return 0.0, ()
        part = based_part(self.problem, customers)
        res = solve_trips(part.problem, "heuristic", time_limit_s=max(budget_s, 0.05), seed=self.seed, stop=self.stop)
        if res.solution is None or res.solution.unserved or not res.evaluation.feasible:
            return math.inf, ()
        return res.objective_s, lift_trips(part, res.solution.trips)

    def __call__(self, based: frozenset, budget_s: float, iterations: int = 200):
        found = self.cache.get(based)
        if found is not None:
            return found
        rest = [c for c in self.problem.customers if c not in based]
        t_val, t_plan = self.truck(rest, budget_s, iterations)
        d_val, d_plan = self.trips(sorted(based), budget_s)
        self.plans += 1
        out = (max(t_val, d_val), t_val, d_val, t_plan, d_plan)
        self.cache[based] = out
        return out


def _removal_saving(problem: Problem, route: tuple[int, ...], j: int) -> float:
    """Truck time saved by leaving out customer ``j`` of ``route`` [s]."""
    tau = problem.truck_time_s
    p = route.index(j)
    a, b = route[p - 1], route[p + 1]
    return float(tau[a, j] + tau[j, b] - tau[a, b] + problem.truck_service_s[j])


def _insertion_cost(problem: Problem, route: tuple[int, ...], j: int) -> float:
    """Least truck time added by inserting customer ``j`` into ``route`` [s]."""
    tau = problem.truck_time_s
    r = np.asarray(route)
    return float(np.min(tau[r[:-1], j] + tau[j, r[1:]] - tau[r[:-1], r[1:]]) + problem.truck_service_s[j])


def _round_trip_s(problem: Problem, j: int) -> float:
    """Shortest round trip of any based drone type to ``j`` [s] (service included)."""
    service = problem.drone_service_s[j] if problem.drone_service_s is not None else 0.0
    return min(float(u.type.time_s[0, j] + u.type.time_s[j, 0]) + (service if problem.drone_service_s is not None
                                                                       else u.type.service_time_s)
               for u in problem.based)


def solve_heuristic(problem: Problem, stop: StoppingCriterion, seed: int = 0) -> Result:
    """Partition the customers between the truck and the based drones by local search (see the module)."""
    started = time.perf_counter()
    stop.start()
    rng = random.Random(seed)
    judge = _Judge(problem, seed, stop)
    movable = drone_customers(problem)
    budget = _budget(stop, len(movable))
    based = frozenset(movable)
    best = judge(based, budget)
    trace = [(time.perf_counter() - started, best[0])]
    tabu: set[tuple[int, bool]] = set()
    search_share = JOINT_START if not problem.carried else 1 - POLISH_SHARE
    while not stop(best[0]) and movable and stop.fraction_done() < search_share:
        _, t_val, d_val, t_plan, _ = best
        route = t_plan.truck_route
        if d_val > t_val:        # drones end last: give a drone customer to the truck
            cands = sorted(based, key=lambda j: -_round_trip_s(problem, j) / max(_insertion_cost(problem, route, j), 1e-9))
            to_drones = False
        else:                     # the truck ends last: give one of its customers to the drones
            cands = sorted((j for j in movable if j not in based and j in route),
                           key=lambda j: -_removal_saving(problem, route, j) / max(_round_trip_s(problem, j), 1e-9))
            to_drones = True
        improved = False
        for j in [j for j in cands if (j, to_drones) not in tabu][:TRIES_PER_STEP]:
            trial = based | {j} if to_drones else based - {j}
            got = judge(trial, budget)
            if got[0] < best[0] - 1e-9:
                based, best, improved = trial, got, True
                trace.append((time.perf_counter() - started, best[0]))
                tabu.clear()
                break
            tabu.add((j, to_drones))
        if not improved:
            inside, outside = sorted(based), [j for j in movable if j not in based]
            if not inside or not outside:
                break
            trial = (based - {rng.choice(inside)}) | {rng.choice(outside)}
            got = judge(trial, budget)
            if got[0] < best[0] - 1e-9:
                based, best = trial, got
                trace.append((time.perf_counter() - started, best[0]))
            tabu.clear()
    left = stop.remaining_s()
    polish = min(left, 10.0 * budget) if math.isfinite(left) else 10.0 * budget
    if problem.carried:
        judge.cache.pop(based, None)
        again = judge(based, max(polish / 2, budget), iterations=2000)
        if again[0] < best[0]:
            best = again
    solution = Solution(best[3].truck_route, best[3].sorties, best[3].operation_order, trips=best[4])
    ev = evaluate(problem, solution)
    if not problem.carried:
        joint_s = 0.95 * left if math.isfinite(left) else polish
        joint = _joint(problem, max(joint_s, 4 * budget), seed, enumeration_share=0.3,
                       hint=solution if ev.feasible else None, stop=stop)
        if joint.evaluation is not None and joint.evaluation.feasible and (
                not ev.feasible or joint.objective_s < ev.makespan_s - 1e-9):
            solution, ev = joint.solution, joint.evaluation
    runtime = time.perf_counter() - started
    if ev.feasible and ev.makespan_s < trace[-1][1] - 1e-9:
        trace.append((runtime, ev.makespan_s))
    stats = Statistics(iterations=judge.plans, time_to_best_s=trace[-1][0], objective_trace=tuple(trace))
    return Result(solution, ev, "feasible" if ev.feasible else "infeasible", ev.makespan_s, None, runtime, stats)


def _budget(stop: StoppingCriterion, n_movable: int) -> float:
    """Time of one part's plan while partitions are compared [s]."""
    left = stop.remaining_s()
    if not math.isfinite(left):
        return 0.2
    return float(np.clip(left / (8 * max(n_movable, 1)), 0.02, 1.0))


class TruckCircuit:
    """The truck's tour as an alternative in the joint CP-SAT model (truck without carried drones).

    A circuit over the depot and the customers (a customer's self-loop:
    the truck skips it); its completion time, travel plus service, rounded
    up to model units, is at most the makespan.
    """

    def __init__(self, problem: Problem, hint_route: tuple[int, ...] | None = None):
        c = problem.n_customers
        end = problem.end_depot
        self.hint_arcs = set() if hint_route is None else {
            (0 if a == end else a, 0 if b == end else b) for a, b in zip(hint_route, hint_route[1:])}
        idx = np.arange(c + 1)
        tau = problem.truck_time_s[np.ix_(idx, idx)].copy()
        tau[:, 0] = problem.truck_time_s[idx, problem.end_depot]
        self.tau_s = tau
        self.service_s = problem.truck_service_s[:c + 1]
        self.eligible = list(range(1, c + 1))
        self.route: tuple[int, ...] = ()
        self._arcs: list = []

    def upper_bound(self, time_scale: float) -> int:
        n = self.tau_s.shape[0]
        worst = float(np.max(self.tau_s, axis=1).sum() + self.service_s.sum())
        return int(math.ceil(worst * time_scale)) + 2 * n

    def build(self, model: cp_model.CpModel, makespan, time_scale: float) -> dict[int, object]:
        n = self.tau_s.shape[0]
        units = np.ceil(self.tau_s * time_scale - 1e-6).astype(int)
        service = np.ceil(self.service_s * time_scale - 1e-6).astype(int)
        arcs, terms, served = [], [], {}
        stay = model.new_bool_var("truck_stays")
        arcs.append((0, 0, stay))
        for i in range(n):
            for j in range(n):
                if i != j:
                    lit = model.new_bool_var(f"arc{i}_{j}")
                    if self.hint_arcs:
                        model.add_hint(lit, (i, j) in self.hint_arcs)
                    arcs.append((i, j, lit))
                    terms.append(int(units[i, j]) * lit)
                    self._arcs.append((i, j, lit))
        for j in range(1, n):
            skip = model.new_bool_var(f"skip{j}")
            arcs.append((j, j, skip))
            served[j] = skip.Not()
            model.add_implication(stay, skip)
            terms.append(int(service[j]) * skip.Not())
        model.add_circuit(arcs)
        model.add(makespan >= sum(terms))
        return served

    def capture(self, solver: cp_model.CpSolver) -> None:
        nxt = {i: j for i, j, lit in self._arcs if solver.boolean_value(lit)}
        route, here = [0], 0
        while here in nxt and nxt[here] != 0:
            here = nxt[here]
            route.append(here)
        self.route = tuple(route)


def solve_exact(problem: Problem, time_limit_s: float, seed: int = 0, stop: StoppingCriterion | None = None) -> Result:
    """A truck (no carried drones) and based drones, solved to optimality by one CP-SAT model.

    Raises
    ------
    InputError
        When the truck carries drones (plan those problems with the heuristic).
    """
    if problem.carried:
        raise InputError("method exact: a truck that carries drones together with based drones is planned by the "
                         "heuristic only (method heuristic)")
    return _joint(problem, time_limit_s, seed, enumeration_share=0.4, stop=stop)


def _joint(problem: Problem, time_limit_s: float, seed: int, enumeration_share: float,
           hint: Solution | None = None, stop: StoppingCriterion | None = None) -> Result:
    """The joint CP-SAT model over the trips enumerated in ``enumeration_share`` of the time (and ``hint``'s)."""
    started = time.perf_counter()
    part = based_part(problem)
    eligible = {int(k) for k, n in enumerate(part.nodes) if k and problem.drone_eligible[n]}
    pool = enumerate_trips(part.problem, time_limit_s=enumeration_share * time_limit_s, stop=stop)
    keep = [t for t, cust in enumerate(pool.customers) if all(c in eligible for c in cust)]
    pool = _subpool(pool, keep)
    local_hint = None
    if hint is not None:
        local_hint = local_trips(part, hint.trips)
        for trip in local_hint:
            k = int(part.problem.drone_class_index[trip.drone])
            data = evaluate_trips(part.problem, k, np.asarray([trip.customers]))
            if data.feasible[0]:
                pool.add(k, trip.customers, data, 0)
    truck = TruckCircuit(problem, hint.truck_route if hint is not None else None)
    left = max(0.5, time_limit_s - (time.perf_counter() - started))
    res = solve_pool(part.problem, pool, left, seed=seed, hint=local_hint, alternative=truck, stop=stop)
    runtime = time.perf_counter() - started
    if res.trips is None:
        return Result(None, None, "unknown", math.inf, None, runtime, Statistics(iterations=len(pool)))
    solution = Solution(truck.route + (problem.end_depot,), trips=lift_trips(part, res.trips))
    ev = evaluate(problem, solution)
    proven = res.optimal and pool.complete and pool.exact_pruning
    status = "optimal" if proven and ev.feasible else ("feasible" if ev.feasible else "infeasible")
    bound = res.bound if pool.complete and pool.exact_pruning else None
    stats = Statistics(iterations=len(pool), time_to_best_s=runtime, objective_trace=((runtime, ev.makespan_s),),
                       evaluations=pool.checks)
    return Result(solution, ev, status, ev.makespan_s, bound, runtime, stats)


def _subpool(pool, keep: list[int]):
    """The trips of ``pool`` at positions ``keep`` (the same completeness flags)."""
    if len(keep) == len(pool):
        return pool
    out = type(pool)(complete=pool.complete, exact_pruning=pool.exact_pruning, checks=pool.checks,
                     check_time_s=pool.check_time_s)
    for t in keep:
        out.add_values(pool.class_index[t], pool.customers[t], pool.energy_j[t], pool.duration_s[t],
                       pool.release_end_s[t], pool.latest_start_s[t])
    return out
