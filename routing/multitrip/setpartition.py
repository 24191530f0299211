"""CP-SAT model: choose trips from a pool (set partitioning) and schedule them on the fleet.

Every customer covered by the pool is served by exactly one chosen trip.  A
chosen trip t of class c occupies one drone of class c over the interval
``[s_t, e_t + turnaround_c)`` with ``e_t ≥ s_t + D_t``, ``e_t ≥ M_t`` and
``s_t ≤ latest_start_t`` (:mod:`routing.multitrip.trips`).  A cumulative
constraint of capacity ``count_c`` (or the number of class-c drones used, a
variable) per class replaces the assignment of trips to drones: intervals
whose overlap never exceeds K can be split into K chains (interval graphs are
perfect), and the chains are recovered greedily afterwards.  The redundant
load constraint Σ (D_t + turnaround) ≤ count_c (C_max + turnaround) tightens the bound.

Times are scaled to integer milliseconds, rounded so that every schedule of
the model is feasible in real time (durations and release ends up, latest
starts down); energies to 0.1 J, rounded up.  A lexicographic objective is
solved stage by stage, each stage fixing the previous objectives at their
best value.
"""

from __future__ import annotations

import itertools
import math
import os
import time
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from ortools.sat.python import cp_model

from truckdrone.routing.multitrip.master_lp import master_lp
from truckdrone.routing.multitrip.pool import TripPool
from truckdrone.routing.multitrip.problem import MultiTripProblem
from truckdrone.routing.multitrip.solution import Trip
from truckdrone.routing.problem import J_PER_KWH
from truckdrone.routing.stop import StoppingCriterion, StopSearchOn, stopped

TIME_SCALE = 1000.0
"""Model time units per second (1 ms)."""

ENERGY_SCALE = 10.0
"""Model energy units per joule (0.1 J)."""

COST_SCALE = 1000.0
"""Model units per second of travel and per $ of energy cost (objectives ``travel``, ``travel+energy-cost``)."""


@dataclass(frozen=True)
class PoolSolution:
    """Result of :func:`solve_pool`.

    Attributes
    ----------
    trips : tuple of Trip or None
        Chosen trips on drones (None if no solution).
    optimal : bool
        Every stage was proven optimal over the pool.
    infeasible : bool
        The pool admits no solution.
    bound : float or None
        Proven lower bound of the first objective over the pool, in its own
        unit (s, J, drones or $), corrected for the rounding of the model.
    stages : tuple of str
        CP-SAT status name of each stage.
    near_misses : tuple of tuple of (int, tuple of int)
        Choices the decomposition found better in its first objective than
        ``trips`` but could not schedule, best first, each as (class index,
        customers in order) per trip: starts for a search that repairs them.
    """

    trips: tuple[Trip, ...] | None
    optimal: bool
    infeasible: bool
    bound: float | None
    stages: tuple[str, ...]
    near_misses: tuple[tuple[tuple[int, tuple[int, ...]], ...], ...] = ()


def _workers() -> int:
    return max(4, min(8, os.cpu_count() or 1))


class Alternative(Protocol):
    """Another way of serving customers, modelled beside the trips (e.g. a truck's tour).

    ``build(model, makespan, time_scale)`` adds its variables and constraints
    (its completion time at most ``makespan``) and returns, per customer it
    can serve, the literal "served this way"; every customer is then served
    by exactly one chosen trip or this way.  ``upper_bound(time_scale)`` bounds
    its completion time in model units; ``capture(solver)`` reads its decisions
    from a solution.
    """

    def build(self, model: cp_model.CpModel, makespan, time_scale: float) -> dict[int, object]: ...

    def upper_bound(self, time_scale: float) -> int: ...

    def capture(self, solver: cp_model.CpSolver) -> None: ...


def solve_pool(problem: MultiTripProblem, pool: TripPool, time_limit_s: float, seed: int = 0,
               hint: tuple[Trip, ...] | None = None, log: bool = False,
               alternative: Alternative | None = None, stop: StoppingCriterion | None = None,
               decompose: bool = True) -> PoolSolution:
    """Best choice and schedule of trips from ``pool`` within ``time_limit_s``.

    Objectives that are sums over trips (:data:`ADDITIVE`) are solved by
    decomposition (:func:`_solve_decomposed`) unless ``decompose`` is False;
    the makespan, the drones used and ``alternative`` by the joint model.

    With ``alternative`` every customer is served by a trip or by it, and the
    makespan covers both (the parallel drone scheduling TSP's joint model).
    ``stop`` also ends the build and every CP-SAT stage (within 0.1 s) once
    it has no time left; the best solution found so far is kept.
    """
    t_start = time.perf_counter()
    if decompose and alternative is None and set(problem.objective) <= ADDITIVE:
        return _solve_by_reduced_costs(problem, pool, time_limit_s, t_start, seed, hint, log, stop)
    model = cp_model.CpModel()
    n = len(pool)
    covered = pool.covered()
    cls_of = np.asarray(pool.class_index, dtype=int)
    dur, rel, lst, turn, ub = _scaled_times(problem, pool, alternative.upper_bound(TIME_SCALE) if alternative else 0)
    x = [model.new_bool_var(f"x{t}") for t in range(n)]
    starts, ends, intervals = [], [], []
    building = t_start + BUILD_SHARE * time_limit_s
    unbuilt = PoolSolution(None, False, False, None, ())      # no time left to solve what is built

    def late() -> bool:
        return time.perf_counter() > building or stopped(stop)

    for t in range(n):
        if t % 1000 == 999 and late():
            return unbuilt
        s = model.new_int_var(0, max(lst[t], 0), f"s{t}")
        tk = turn[cls_of[t]]
        if rel[t] > dur[t]:                 # the release end can bind: variable length
            e = model.new_int_var(0, ub, f"e{t}")
            model.add(e >= s + dur[t]).only_enforce_if(x[t])
            model.add(e >= rel[t]).only_enforce_if(x[t])
            size = model.new_int_var(dur[t] + tk, ub + tk, f"d{t}")
            model.add(size == e + tk - s)
            iv = model.new_optional_interval_var(s, size, e + tk, x[t], f"i{t}")
        else:
            e = s + dur[t]
            iv = model.new_optional_fixed_size_interval_var(s, dur[t] + tk, x[t], f"i{t}")
        starts.append(s)
        ends.append(e)
        intervals.append(iv)
    by_customer: dict[int, list[int]] = {}
    for t, trip in enumerate(pool.customers):
        for c in trip:
            by_customer.setdefault(c, []).append(t)
    cmax = model.new_int_var(0, ub, "makespan")
    other = alternative.build(model, cmax, TIME_SCALE) if alternative is not None else {}
    for c in sorted(set(covered) | set(other)):
        model.add_exactly_one([x[t] for t in by_customer.get(c, [])] + ([other[c]] if c in other else []))
    if late():
        return unbuilt
    timed = any(rel[t] > dur[t] for t in range(n)) or any(lst[t] < ub for t in range(n))
    y_vars: dict = {}
    used = [_drone_load(model, problem, k, [t for t in range(n) if cls_of[t] == k], x, dur, turn, cmax, ub, y_vars)
            if not timed else None for k in range(len(problem.fleet))]
    for t in range(n):
        model.add(cmax >= ends[t]).only_enforce_if(x[t])
    if late():
        return unbuilt
    # every customer's trip ends no earlier than max(D, M) of the best trip serving it
    earliest_end = [min(max(dur[t], rel[t]) for t in by_customer[c]) for c in covered if c not in other]
    model.add(cmax >= max(earliest_end, default=0))
    for k, cls in enumerate(problem.fleet):
        if used[k] is not None:
            continue
        members = [t for t in range(n) if cls_of[t] == k]
        u = model.new_int_var(0, cls.count, f"used{k}")
        used[k] = u
        if members:
            model.add_cumulative([intervals[t] for t in members], [1] * len(members), u)
            _mandatory_cuts(model, members, x, lst, [max(dur[t], rel[t]) + turn[k] for t in members], cls.count,
                            t_start + CUT_SHARE * time_limit_s)
            model.add(_weighted(x, dur, members, turn[k]) <= cls.count * (cmax + turn[k]))
            for t in members:
                model.add(u >= 1).only_enforce_if(x[t])
        else:
            model.add(u == 0)
    if late():
        return unbuilt
    exprs = _objectives(problem, pool, x, dur, cmax, used)
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = _workers()
    solver.parameters.random_seed = int(seed)
    solver.parameters.log_search_progress = log
    solver.parameters.linearization_level = 2
    solver.parameters.cp_model_probing_level = 0   # probing the big load constraints cost seconds per presolve
    if n > FIXED_SEARCH_MAX_TRIPS:
        solver.parameters.ignore_subsolvers.append("fixed")
    if hint:
        chosen = {pool.index_of(int(problem.drone_class_index[tr.drone]), tr.customers): tr for tr in hint}
        for t in range(n):
            model.add_hint(x[t], t in chosen)
            if t in chosen:
                model.add_hint(starts[t], min(max(int(round(chosen[t].start_s * TIME_SCALE)), 0), max(lst[t], 0)))
    stages, optimal, bound, values = [], True, None, None
    n_obj = len(problem.objective)
    clock = _SolveClock(t_start + time_limit_s, SOLVE_OVERHEAD_S_PER_TRIP * n, stop)
    if problem.objective[0] == "makespan" and n and alternative is None and clock.left() > 0.5 * time_limit_s:
        _work_cut(model, solver, x, dur, turn, cls_of, problem, clock, min(0.3 * time_limit_s, 0.3 * clock.left()))
    for k, name in enumerate(problem.objective):
        left = clock.left()
        if left < 0.1 or stopped(stop):     # a stage that would end after the limit is not started
            optimal = False
            break
        model.minimize(exprs[name])
        status = clock.solve(solver, model, left / (n_obj - k) if k < n_obj - 1 else left)
        stages.append(solver.status_name(status))
        if status == cp_model.INFEASIBLE:
            return PoolSolution(None, False, k == 0, None, tuple(stages))
        if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            optimal = False
            break
        if k == 0:
            bound = _unscale(name, solver.best_objective_bound, problem, n)
        optimal &= status == cp_model.OPTIMAL
        values = ([solver.boolean_value(v) for v in x], _starts(solver, y_vars, starts, timed, cls_of, dur, turn))
        if alternative is not None:
            alternative.capture(solver)
        model.add(exprs[name] <= int(round(solver.objective_value)))
        model.clear_hints()
        for t in range(n):
            model.add_hint(x[t], values[0][t])
            model.add_hint(starts[t], values[1][t])
    if values is None:
        return PoolSolution(None, False, False, None, tuple(stages))
    return PoolSolution(_assign(problem, pool, values, dur, rel, turn, cls_of), optimal, False, bound, tuple(stages))


NEAR_MISSES = 3
"""Unschedulable choices :func:`_solve_decomposed` returns (:attr:`PoolSolution.near_misses`)."""

CONFLICTS_PER_ROUND = 10
"""Unschedulable choices after which a master solve of :func:`_solve_decomposed` stops, to be solved
again with their cuts."""

SCHEDULE_LIMIT_S = 5.0
"""Longest CP-SAT solve of one subproblem of :func:`_solve_decomposed` (a few trips on a few drones)."""

ADDITIVE = frozenset({"energy", "flight_time", "travel", "energy-cost", "travel+energy-cost"})
"""Objectives that are sums over the chosen trips: :func:`solve_pool` decomposes them (:func:`_solve_decomposed`)."""

BUILD_SHARE = 0.6
"""Share of the time limit by which the trips' variables must be built, else the pool is not solved."""

CUT_SHARE = 0.2
"""Share of the time limit by which the mandatory-trip cuts must be built (they only strengthen the model)."""

FIXED_SEARCH_MAX_TRIPS = 5_000
"""Larger joint models run without CP-SAT's ``fixed`` worker, which does not watch the time limit on them:
on Set_A1_Cust_45_3 (27 255 trips, ``travel``, started from a plan) one of its tasks ran 35 s and the
solve took 44.7 s of a 24.8-s limit (without it 22.3 s, and the same plan)."""

MAX_CUT_TERMS = 1_000_000
"""Most terms of all mandatory-trip cuts of one class (45 customers: 24 million)."""


def _mandatory_cuts(model, members, x, lst, earliest_end, count, deadline: float) -> None:
    """At the latest start τ of each trip: Σ x_t ≤ count over the trips surely flying at τ.

    A trip that may leave no later than its latest start and cannot end
    (turnaround included) before its earliest end occupies a drone over
    [latest start, earliest end) whenever it is chosen.  These linear cuts
    give the relaxation the time windows the cumulative constraint alone
    does not (Cheng et al.'s Set_A1_Cust_15_3, objective ``travel``: root
    bound 4338 → 5040 s of the optimum 5575 s, proof 121 s → 12 s).
    The cuts only strengthen the model, so they stop at ``deadline``
    (``time.perf_counter()``) or after :data:`MAX_CUT_TERMS` terms.
    """
    busy = sorted((lst[t], ee, t) for t, ee in zip(members, earliest_end) if ee > lst[t])
    seen = set()
    terms = 0
    active: dict[int, int] = {}     # trip -> earliest end, of the trips started by τ
    nxt = 0
    for tau in sorted({b[0] for b in busy}):
        if time.perf_counter() > deadline or terms > MAX_CUT_TERMS:
            return
        while nxt < len(busy) and busy[nxt][0] <= tau:
            active[busy[nxt][2]] = busy[nxt][1]
            nxt += 1
        for t in [t for t, b in active.items() if b <= tau]:
            del active[t]
        group = tuple(sorted(active))
        if len(group) > count and group not in seen:
            seen.add(group)
            model.add(cp_model.LinearExpr.sum([x[t] for t in group]) <= count)
            terms += len(group)


def _work_cut(model, solver, x, dur, turn, cls_of, problem, clock: "_SolveClock", time_limit_s: float) -> None:
    """Add Σ (D_t + turnaround) x_t ≥ W*, W* the least total work of any partition (a short solve).

    With the load constraint Σ (D + turnaround) ≤ K (C_max + turnaround)
    this bounds the makespan by W*/K − turnaround, a bound CP-SAT's own
    relaxation does not find on set partitioning.  One class only (the
    work of a mixed fleet is not comparable across classes).
    """
    if len(problem.fleet) != 1:
        return
    work = _weighted(x, dur, range(len(x)), turn[cls_of[0]])
    model.minimize(work)
    status = clock.solve(solver, model, time_limit_s)
    if status == cp_model.OPTIMAL:
        model.add(work >= int(round(solver.objective_value)))
    elif status == cp_model.FEASIBLE:
        model.add(work >= int(math.floor(solver.best_objective_bound)))


def _drone_load(model, problem, k, members, x, dur, turn, cmax, ub, y_vars: dict):
    """Without time windows: trips assigned to drones, each drone's load bounds the makespan.

    A drone flying trips back to back from time 0 ends its last trip at
    Σ (D_t + turnaround) − turnaround.  Drones of a class are symmetric, so
    their loads are ordered.  Adds the assignment variables to ``y_vars``;
    returns the number of class-k drones used.
    """
    drones = list(problem.drones_of(k))
    y = {(t, d): model.new_bool_var(f"y{t}_{d}") for t in members for d in drones}
    for t in members:
        model.add(sum(y[t, d] for d in drones) == x[t])
    loads, flags = [], []
    for d in drones:
        load = model.new_int_var(0, ub + turn[k], f"load{d}")
        model.add(load == cp_model.LinearExpr.weighted_sum([y[t, d] for t in members], [dur[t] + turn[k] for t in members]))
        model.add(cmax >= load - turn[k])
        z = model.new_bool_var(f"z{d}")
        for t in members:
            model.add_implication(y[t, d], z)
        model.add(load >= 1).only_enforce_if(z)
        model.add(load == 0).only_enforce_if(~z)
        loads.append(load)
        flags.append(z)
    for a, b in zip(loads, loads[1:]):
        model.add(a >= b)
    model.add(_weighted(x, dur, members, turn[k]) <= len(drones) * (cmax + turn[k]))
    y_vars.update(y)
    return sum(flags)


SOLVE_OVERHEAD_S_PER_TRIP = 1.5e-5
"""First estimate of the time CP-SAT spends beyond its limit per trip variable (copying and presolving
the model: 2.2 s on 177 000 trips with a 0.1-s limit); a larger measured overrun replaces it."""


class _SolveClock:
    """The wall-clock end of :func:`solve_pool` and the overrun of a CP-SAT call beyond its own limit.

    ``max_time_in_seconds`` does not cover the copy of the model into the
    solver nor an unfinished presolve, which on a large pool take seconds; a
    solve is given its share minus the largest overrun seen so far (first
    :data:`SOLVE_OVERHEAD_S_PER_TRIP` per trip).
    """

    def __init__(self, end: float, overrun_s: float, stop: StoppingCriterion | None = None) -> None:
        self.end = end
        self.overrun_s = overrun_s
        self.stop = stop

    def left(self) -> float:
        """Seconds left for solving: to the end, less the expected overrun of one call."""
        return self.end - time.perf_counter() - self.overrun_s

    def solve(self, solver: cp_model.CpSolver, model: cp_model.CpModel, limit_s: float, callback=None):
        """``solver.solve(model, callback)`` within ``limit_s`` (at least 0.05 s); records its overrun."""
        solver.parameters.max_time_in_seconds = max(0.05, limit_s)
        t = time.perf_counter()
        with StopSearchOn(self.stop, solver):
            status = solver.solve(model, callback)
        self.overrun_s = max(time.perf_counter() - t - solver.parameters.max_time_in_seconds, self.overrun_s)
        return status


def _weighted(x, dur, members, extra: int):
    """Σ (D_t + extra) x_t over ``members``, built in one call (a Python sum of 10⁵ terms takes seconds)."""
    members = list(members)
    return cp_model.LinearExpr.weighted_sum([x[t] for t in members], [dur[t] + extra for t in members])


def _objectives(problem: MultiTripProblem, pool: TripPool, x, dur, cmax, used) -> dict:
    """Every objective's expression in model units."""
    sums = {name: cp_model.LinearExpr.weighted_sum(x, c) for name, c in _additive(problem, pool, dur).items()}
    return {"makespan": cmax, "drones": sum(used), **sums}


def _additive(problem: MultiTripProblem, pool: TripPool, dur: list[int]) -> dict[str, list[int]]:
    """Per :data:`ADDITIVE` objective, every trip's term in model units."""
    joules = np.asarray(pool.energy_j, dtype=float)
    finite = np.isfinite(joules)
    energy = np.where(finite, np.ceil(np.where(finite, joules, 0.0) * ENERGY_SCALE), 0).astype(np.int64).tolist()
    travel, cost = _costs(problem, pool)
    return {"energy": energy, "energy-cost": energy, "flight_time": list(dur), "travel": travel,
            "travel+energy-cost": cost}


def _costs(problem: MultiTripProblem, pool: TripPool) -> tuple[list[int], list[int]]:
    """Per trip, in units of 1/:data:`COST_SCALE`: travel R (leg flight time [s]) and R + E (E = δ × energy [$]).

    Rounded to the nearest unit; :func:`_unscale` subtracts the rounding from bounds.
    """
    price = problem.energy_cost_per_kwh / J_PER_KWH
    if not len(pool):
        return [], []
    sizes = np.fromiter(map(len, pool.customers), dtype=np.int64, count=len(pool))
    flat = np.fromiter(itertools.chain.from_iterable(pool.customers), dtype=np.int64, count=int(sizes.sum()))
    service = np.add.reduceat(np.asarray(problem.service_s, dtype=float)[flat], np.cumsum(sizes) - sizes)
    legs = np.asarray(pool.duration_s, dtype=float) - service
    energy = np.asarray(pool.energy_j, dtype=float)
    priced = legs + np.where(np.isfinite(energy), price * np.where(np.isfinite(energy), energy, 0.0), 0.0)
    return np.rint(legs * COST_SCALE).astype(np.int64).tolist(), np.rint(priced * COST_SCALE).astype(np.int64).tolist()


def _unscale(name: str, value: float, problem: MultiTripProblem, n_trips: int) -> float:
    """A bound of the scaled model as a bound of the real problem (rounding subtracted)."""
    slack = 2 * (problem.n_customers + 1)          # at most 2 rounded terms per trip of a chain, 1 unit each
    if name in ("makespan", "flight_time"):
        return max(0.0, (value - slack) / TIME_SCALE)
    if name == "energy":
        return max(0.0, (value - problem.n_customers) / ENERGY_SCALE)
    if name == "energy-cost":           # energy rounded up by < 1 unit per trip, at most n trips
        return max(0.0, (value - problem.n_customers) / ENERGY_SCALE * problem.energy_cost_per_kwh / J_PER_KWH)
    if name in ("travel", "travel+energy-cost"):     # < 0.5 unit of rounding per trip
        return max(0.0, (value - 0.5 * problem.n_customers) / COST_SCALE)
    return float(value)


def _starts(solver, y_vars, starts, timed, cls_of, dur, turn) -> list[int]:
    """Start of every trip: the solver's (time windows) or back to back on its drone."""
    if timed:
        return [solver.value(s) for s in starts]
    out = [0] * len(starts)
    clock: dict[int, int] = {}
    for (t, d), var in sorted(y_vars.items()):
        if solver.boolean_value(var):
            out[t] = clock.get(d, 0)
            clock[d] = out[t] + dur[t] + turn[cls_of[t]]
    return out


def _assign(problem, pool, values, dur, rel, turn, cls_of) -> tuple[Trip, ...]:
    """Chains of the chosen intervals: each trip, by start, on a free drone of its class."""
    chosen, starts = values
    out = []
    free = {d: -1 for d in range(problem.n_drones)}
    for t in sorted((t for t in range(len(chosen)) if chosen[t]), key=lambda t: starts[t]):
        k = int(cls_of[t])
        s = starts[t]
        end = max(s + dur[t], rel[t]) + turn[k]
        cands = [d for d in problem.drones_of(k) if free[d] <= s]
        d = max(cands, key=lambda d: free[d])    # the cumulative guarantees one exists
        free[d] = end
        out.append(Trip(d, pool.customers[t], s / TIME_SCALE))
    return tuple(out)


def _scaled_times(problem: MultiTripProblem, pool: TripPool, at_least: int = 0):
    """Per trip in model units (1/:data:`TIME_SCALE` s): duration and release end rounded up, latest
    start down (capped at ``ub``); per class the turnaround; and ``ub``, the horizon (or a bound no
    schedule needs to pass), raised to ``at_least``."""
    dur = np.ceil(np.asarray(pool.duration_s, dtype=float) * TIME_SCALE - 1e-6).astype(np.int64)
    release = np.asarray(pool.release_end_s, dtype=float)
    finite = np.isfinite(release)
    rel = np.where(finite, np.ceil(np.where(finite, release, 0.0) * TIME_SCALE - 1e-6), 0).astype(np.int64)
    turn = [int(math.ceil(c.turnaround_s * TIME_SCALE - 1e-6)) for c in problem.fleet]
    if np.isfinite(problem.horizon_s):
        ub = int(math.floor(problem.horizon_s * TIME_SCALE + 1e-6))
    else:
        ub = int(dur.sum() + rel.max(initial=0) + (max(turn, default=0) + 1) * (len(pool) + 1)) + 1
    ub = max(ub, at_least)
    latest = np.asarray(pool.latest_start_s, dtype=float) * TIME_SCALE
    lst = np.where(latest < ub, np.floor(np.minimum(latest, ub) + 1e-6), ub).astype(np.int64)
    return dur.tolist(), rel.tolist(), lst.tolist(), turn, ub


REDUCED_COST_MIN_TRIPS = 500
"""Smaller pools are decomposed whole: on Cheng et al.'s 10- and 15-customer instances (87–420 trips)
the rounds take twice as long (0.2–0.5 s); on 20_5 (969 trips, ``travel``) they prove the optimum in
4.7 s, the whole decomposition not in 30 s."""

LP_S_PER_TRIP = 3e-5
"""Time the master's LP takes per trip, model built in Python (4.8 s on 180 467 trips); the rounds are
left out when the LP would take more than a quarter of the time limit."""

REDUCED_COST_FIRST_GAP = 0.005
"""Δ of the first reduced-cost round, as a share of the master's LP bound; each next round doubles it."""

REDUCED_COST_JOINT_TRIPS = 2_000
"""A round of at most this many trips is solved by the joint model (choice and schedule in one CP-SAT
model), which on a few hundred trips proves in seconds what the decomposition's conflict cuts do not."""

REDUCED_COST_ROUND_SHARE = 0.5
"""Most of the time left that a round short of every trip that could improve the incumbent may take."""


def _solve_by_reduced_costs(problem: MultiTripProblem, pool: TripPool, time_limit_s: float, t_start: float,
                            seed: int, hint, log: bool, stop) -> PoolSolution:
    """:func:`_solve_decomposed` on the trips of small reduced cost first (reduced-cost rounds).

    The LP relaxation of the master (:func:`routing.multitrip.master_lp.master_lp`) gives a bound
    z_LP and every trip's reduced cost r_t: a choice that uses trip t costs at least z_LP + r_t.
    Round Δ decomposes the pool of the trips with r_t ≤ Δ (and the hint's).  If it proves its best
    choice optimal there and that choice costs at most z_LP + Δ, no choice with any other trip can
    do better: it is optimal over the whole pool, and so are the later lexicographic stages (every
    choice as good in the first objective lies in the round's pool).  Otherwise Δ doubles (at least
    to the next reduced cost), but never beyond the best cost found less z_LP, since no trip above
    that can be in a better choice; the round that holds all of those is the decomposition of every
    trip that matters, and its proof is a proof over the pool.  A round short of that gets at most
    :data:`REDUCED_COST_ROUND_SHARE` of the time left; every round also holds the trips of the hint
    and of the best choice so far, its start.  When a round runs out of its time, the rest goes to
    the decomposition of the whole pool from the best choice (Set_A1_Cust_25_2 ``travel``: a round
    of 1 556 trips stays open for 14 s, the whole 6 642 are proven in 5 s).  Unless a round proves
    the optimum, the bound returned is z_LP.  On Cheng et al.'s Set_A1_Cust_30_1 (``travel``:
    11 870 trips) the LP bound is 0.95 % below the optimum, and 224 trips have a reduced cost
    within that gap.
    """
    n = len(pool)
    if n < REDUCED_COST_MIN_TRIPS or LP_S_PER_TRIP * n > 0.25 * time_limit_s:
        return _solve_decomposed(problem, pool, time_limit_s, t_start, seed, hint, log, stop)
    dur, rel, lst, turn, ub = _scaled_times(problem, pool)
    timed = bool(np.any(np.asarray(rel) > np.asarray(dur)) or np.any(np.asarray(lst) < ub))
    cls_of = np.asarray(pool.class_index, dtype=int)
    first = problem.objective[0]
    terms = np.asarray(_additive(problem, pool, dur)[first], dtype=float)
    durations = np.asarray(dur, dtype=float)
    rows = [(np.flatnonzero(cls_of == k), durations[cls_of == k] + turn[k], cls.count * (ub + turn[k]))
            for k, cls in enumerate(problem.fleet) if timed and np.any(cls_of == k)]
    lp = master_lp(pool.customers, terms, rows)
    if lp is None or stopped(stop):
        return _solve_decomposed(problem, pool, time_limit_s - (time.perf_counter() - t_start),
                                 time.perf_counter(), seed, hint, log, stop)
    rc = lp.reduced_cost
    tol = 1e-6 * max(1.0, abs(lp.bound))

    def indices(trips) -> list[int]:
        found = [pool.index_of(int(problem.drone_class_index[tr.drone]), tr.customers) for tr in trips or ()]
        return [t for t in found if t is not None]

    end = t_start + time_limit_s
    delta = REDUCED_COST_FIRST_GAP * max(abs(lp.bound), 1.0)
    best_cost = math.inf                      # first objective of the best schedulable choice, model units
    result, stages = None, []
    while True:
        cap = best_cost - lp.bound
        if delta >= cap:
            delta = cap
        keep = np.flatnonzero(rc <= delta + tol)
        whole = delta >= cap or len(keep) == n
        start = hint if result is None or result.trips is None else result.trips
        sub = pool.subset(np.union1d(keep, indices(hint) + indices(start)).astype(int))
        left = end - time.perf_counter()
        round_s = left if whole else REDUCED_COST_ROUND_SHARE * left
        if round_s < 0.1 or stopped(stop):
            break
        if len(sub) <= REDUCED_COST_JOINT_TRIPS:
            got = solve_pool(problem, sub, round_s, seed=seed, hint=start, log=log, stop=stop, decompose=False)
        else:
            got = _solve_decomposed(problem, sub, round_s, time.perf_counter(), seed, start, log, stop)
        stages += list(got.stages)
        if got.trips is not None:
            cost = float(terms[indices(got.trips)].sum())
            if cost < best_cost or result is None or result.trips is None:
                best_cost, result = cost, got
            if got.optimal and cost <= lp.bound + delta + tol:
                return PoolSolution(got.trips, True, False, got.bound, tuple(stages), got.near_misses)
        elif result is None:
            result = got
        if whole and not got.trips and got.infeasible:
            return PoolSolution(None, False, True, None, tuple(stages))
        if whole:
            break
        if not got.optimal and not got.infeasible:     # the round ran out of its time: decompose every trip
            left = end - time.perf_counter()
            if left >= 0.5 and not stopped(stop):
                start = hint if result is None or result.trips is None else result.trips
                got = _solve_decomposed(problem, pool, left, time.perf_counter(), seed, start, log, stop)
                stages += list(got.stages)
                if got.optimal or got.infeasible:
                    return PoolSolution(got.trips, got.optimal, got.infeasible, got.bound, tuple(stages),
                                        got.near_misses)
                if got.trips is not None and float(terms[indices(got.trips)].sum()) < best_cost:
                    result = got
            break
        delta = max(2.0 * delta, float(rc[rc > delta + tol].min()))      # at least one more trip
    bound = _unscale(first, lp.bound, problem, n)
    if result is None:
        return PoolSolution(None, False, False, bound, tuple(stages))
    return PoolSolution(result.trips, False, False, bound, tuple(stages), result.near_misses)


def _solve_decomposed(problem: MultiTripProblem, pool: TripPool, time_limit_s: float, t_start: float, seed: int,
                      hint, log: bool, stop) -> PoolSolution:
    """:func:`solve_pool` for objectives that are sums over trips (:data:`ADDITIVE`): a logic-based
    Benders decomposition.

    The master problem chooses the trips (set partitioning with the joint model's load cut, valid
    for every schedule; its mandatory-trip cuts are not added up front: on Set_A1_Cust_35_3 they
    kept CP-SAT from any useful bound for 30 s, against the optimum in 7 s without them).  Each
    choice the master finds is scheduled, class by class, on its drones (the joint model's
    intervals and cumulative constraint, with a handful of trips).  A choice that cannot be
    scheduled yields a conflict, shrunk by deletion until every trip in it matters, and its cut
    (:class:`_ConflictCuts`): the mandatory-trip cut of the time at which all of it flies, else a
    lifted no-good.  A cut removes only unschedulable choices, so the master stays a
    relaxation: a master optimum that can be scheduled is optimal over the pool, and the master's
    bound is a bound.  A lexicographic objective is solved stage by stage as in the joint model.
    On Cheng et al.'s Set_A1_Cust_35_3 (15 003 trips, objective ``travel``) this proves the optimum
    in seconds, where the joint model (15 003 optional intervals in one cumulative constraint)
    did not reach it in a minute.
    """
    n = len(pool)
    cls_of = np.asarray(pool.class_index, dtype=int)
    dur, rel, lst, turn, ub = _scaled_times(problem, pool)
    timed = bool(np.any(np.asarray(rel) > np.asarray(dur)) or np.any(np.asarray(lst) < ub))
    building = t_start + BUILD_SHARE * time_limit_s
    unbuilt = PoolSolution(None, False, False, None, ())      # no time left to solve what is built
    model = cp_model.CpModel()
    x = []
    for lo in range(0, n, 10_000):
        if time.perf_counter() > building or stopped(stop):
            return unbuilt
        x += [model.new_bool_var(f"x{t}") for t in range(lo, min(n, lo + 10_000))]
    by_customer: dict[int, list[int]] = {}
    for t, trip in enumerate(pool.customers):
        for c in trip:
            by_customer.setdefault(c, []).append(t)
    for c in sorted(by_customer):
        model.add_exactly_one([x[t] for t in by_customer[c]])
    members = [[t for t in range(n) if cls_of[t] == k] for k in range(len(problem.fleet))]
    for k, cls in enumerate(problem.fleet):
        if members[k] and timed:
            model.add(_weighted(x, dur, members[k], turn[k]) <= cls.count * (ub + turn[k]))
    cut_of = _ConflictCuts(problem, pool, dur, rel, lst, turn)
    coeffs = _additive(problem, pool, dur)
    if time.perf_counter() > building or stopped(stop):
        return unbuilt
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = _workers()
    solver.parameters.random_seed = int(seed)
    solver.parameters.log_search_progress = log
    solver.parameters.linearization_level = 2
    solver.parameters.cp_model_probing_level = 0
    clock = _SolveClock(t_start + time_limit_s, SOLVE_OVERHEAD_S_PER_TRIP * n, stop)
    schedule = _Scheduler(problem, dur, rel, lst, turn, ub, cls_of, timed, clock)
    best = None                          # (chosen flags, starts) of the best schedulable choice
    if hint:
        chosen = [pool.index_of(int(problem.drone_class_index[tr.drone]), tr.customers) for tr in hint]
        if None not in chosen and len(set(chosen)) == len(chosen):
            starts = schedule(chosen)
            if starts is not None:
                flags = [False] * n
                for t in chosen:
                    flags[t] = True
                best = (flags, starts)
    stages, optimal, bound = [], True, None
    misses: list[tuple[int, tuple[int, ...]]] = []     # (first objective, chosen trips) of unschedulable choices
    n_obj = len(problem.objective)
    for k, name in enumerate(problem.objective):
        terms = coeffs[name]
        expr = cp_model.LinearExpr.weighted_sum(x, terms)
        model.minimize(expr)
        stage_end = time.perf_counter() + (clock.left() / (n_obj - k) if k < n_obj - 1 else clock.left())
        stage_done = False
        while not stage_done:
            left = min(stage_end - time.perf_counter(), clock.left())
            if left < 0.1 or stopped(stop):
                break
            model.clear_hints()
            if best is not None:
                for t in range(n):
                    model.add_hint(x[t], best[0][t])
            seen = _Incumbents(x, schedule)
            status = clock.solve(solver, model, left, seen)
            for flags, starts in seen.schedulable:
                if best is None or _value(terms, best[0]) > _value(terms, flags):
                    best = (flags, starts)
            if k == 0:
                misses += [(sum(terms[t] for t in chosen), tuple(chosen)) for chosen in seen.unschedulable]
                misses = sorted(set(misses))[:NEAR_MISSES]
            for conflict in seen.conflicts:
                trips, most = cut_of(conflict)
                model.add(cp_model.LinearExpr.sum([x[t] for t in trips]) <= most)
            if status == cp_model.INFEASIBLE:
                stages.append(solver.status_name(status))
                if best is None:                      # no partition at all, or every one unschedulable
                    return PoolSolution(None, False, k == 0, None, tuple(stages))
                break
            if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
                stages.append(solver.status_name(status))
                break
            if k == 0:
                b = _unscale(name, solver.best_objective_bound, problem, n)
                bound = b if bound is None else max(bound, b)
            if seen.cut_short:
                continue
            if not seen.last_schedulable:            # the master's last choice cannot be scheduled
                if seen.unknown:                      # a subproblem ran out of time: nothing proven
                    stages.append("UNKNOWN")
                    break
                continue                              # its conflict is cut off: solve again
            stages.append(solver.status_name(status))
            stage_done = status == cp_model.OPTIMAL
        if not stage_done:
            optimal = False
            break
        model.add(expr <= _value(terms, best[0]))
    first = coeffs[problem.objective[0]]
    reached = None if best is None else _value(first, best[0])
    near = tuple(tuple((int(cls_of[t]), pool.customers[t]) for t in chosen)
                 for value, chosen in misses if reached is None or value < reached)
    if best is None:
        return PoolSolution(None, False, False, bound, tuple(stages), near)
    return PoolSolution(_assign(problem, pool, best, dur, rel, turn, cls_of), optimal, False, bound, tuple(stages),
                        near)


def additive_values(problem: MultiTripProblem, pool: TripPool, plans) -> list[tuple[int, ...]]:
    """Each plan's objectives (all :data:`ADDITIVE`) in model units, in lexicographic order; the
    plans' trips must be in ``pool``."""
    coeffs = _additive(problem, pool, _scaled_times(problem, pool)[0])
    out = []
    for trips in plans:
        chosen = [pool.index_of(int(problem.drone_class_index[t.drone]), t.customers) for t in trips]
        out.append(tuple(sum(coeffs[name][t] for t in chosen) for name in problem.objective))
    return out


def _value(terms: list[int], flags) -> int:
    """An additive objective at the choice ``flags`` (model units)."""
    return sum(c for c, f in zip(terms, flags) if f)


class _ConflictCuts:
    """The cut of :func:`_solve_decomposed` that a conflict (trips of one class that cannot be
    scheduled together) yields: ``(trips, most)`` for Σ x_t ≤ most over ``trips``."""

    def __init__(self, problem: MultiTripProblem, pool: TripPool, dur, rel, lst, turn):
        self.count = [cls.count for cls in problem.fleet]
        self.cls_of = np.asarray(pool.class_index, dtype=int)
        self.dur, self.rel, self.lst = dur, rel, lst
        self.lst_a = np.asarray(lst)
        # earliest end, turnaround included: a chosen trip occupies a drone over [latest start, this)
        self.ends_a = np.maximum(np.asarray(dur), np.asarray(rel)) + np.asarray(turn)[self.cls_of]
        self.customers = pool.customers
        self._same_set: dict[tuple, list[int]] | None = None

    @property
    def same_set(self) -> dict[tuple, list[int]]:
        """The trips of each (class, customer set), built on first use (no-goods are rare)."""
        if self._same_set is None:
            self._same_set = {}
            for t, trip in enumerate(self.customers):
                self._same_set.setdefault((int(self.cls_of[t]), frozenset(trip)), []).append(t)
        return self._same_set

    def __call__(self, conflict: list[int]) -> tuple[list[int], int]:
        k = int(self.cls_of[conflict[0]])
        tau = max(self.lst[t] for t in conflict)
        if len(conflict) > self.count[k] and tau < min(self.ends_a[t] for t in conflict):
            # all of them fly at tau: at most count of the trips that surely fly then
            group = np.flatnonzero((self.lst_a <= tau) & (self.ends_a > tau) & (self.cls_of == k))
            return [int(t) for t in group], self.count[k]
        # not all of the conflict, nor of it with a trip replaced by one of the same customers and no
        # looser interval (the sets are disjoint: the conflict's trips serve different customers)
        return [u for t in conflict for u in self.same_set[(k, frozenset(self.customers[t]))]
                if self.dur[u] >= self.dur[t] and self.rel[u] >= self.rel[t] and self.lst[u] <= self.lst[t]], \
            len(conflict) - 1


class _Incumbents(cp_model.CpSolverSolutionCallback):
    """Every choice the master finds, as it finds it: the schedulable ones (with their starts), the
    others' trips and their conflicts (:meth:`_Scheduler.conflict`)."""

    def __init__(self, x, schedule: "_Scheduler"):
        super().__init__()
        self.x, self.schedule = x, schedule
        self.schedulable: list[tuple[list[bool], list[int]]] = []
        self.unschedulable: list[list[int]] = []
        self.conflicts: list[list[int]] = []
        self.last_schedulable = False
        self.unknown = False
        self.cut_short = False

    def on_solution_callback(self) -> None:
        flags = [self.boolean_value(v) for v in self.x]
        chosen = [t for t, f in enumerate(flags) if f]
        starts = self.schedule(chosen)
        self.last_schedulable = starts is not None
        if starts is not None:
            self.schedulable.append((flags, starts))
            return
        self.unschedulable.append(chosen)
        conflict = self.schedule.conflict(chosen)
        self.unknown = conflict is None
        if conflict is not None:
            self.conflicts.append(conflict)
            if len(self.conflicts) >= CONFLICTS_PER_ROUND:     # cut them off and solve again
                self.cut_short = True
                self.stop_search()


class _Scheduler:
    """The subproblem of :func:`_solve_decomposed`: the chosen trips of each class on its drones."""

    def __init__(self, problem, dur, rel, lst, turn, ub, cls_of, timed: bool, clock: _SolveClock):
        self.problem, self.dur, self.rel, self.lst, self.turn, self.ub = problem, dur, rel, lst, turn, ub
        self.cls_of, self.timed, self.clock = cls_of, timed, clock
        self.unknown = False

    def __call__(self, chosen: list[int]) -> list[int] | None:
        """Start of every trip (zero for those not chosen), or None if the chosen ones cannot be scheduled."""
        starts = [0] * len(self.cls_of)
        for k in range(len(self.problem.fleet)):
            got = self._class(k, [t for t in chosen if self.cls_of[t] == k])
            if got is None:
                return None
            for t, s in got.items():
                starts[t] = s
        return starts

    def conflict(self, chosen: list[int]) -> list[int] | None:
        """A subset of ``chosen`` of one class that cannot be scheduled, each of its trips needed; None
        if a subproblem ended without an answer."""
        self.unknown = False
        for k in range(len(self.problem.fleet)):
            core = [t for t in chosen if self.cls_of[t] == k]
            if self._class(k, core) is not None:
                continue
            if self.unknown:
                return None
            for t in list(core):
                trial = [u for u in core if u != t]
                if self._class(k, trial) is None and not self.unknown:
                    core = trial
                self.unknown = False
            return core
        return None

    def _class(self, k: int, trips: list[int]) -> dict[int, int] | None:
        """Starts of the class-k trips ``trips`` on its drones, or None (``unknown`` set when the solve
        ended without proving infeasibility)."""
        count, tk = self.problem.fleet[k].count, self.turn[k]
        if not self.timed:                  # no windows, no horizon: back to back on the least loaded drone
            loads = [0] * count
            out = {}
            for t in trips:
                d = loads.index(min(loads))
                out[t] = loads[d]
                loads[d] += self.dur[t] + tk
            return out
        if len(trips) <= count:             # a drone each, leaving at once (a later start ends no earlier)
            ok = all(self.lst[t] >= 0 and max(self.dur[t], self.rel[t]) <= self.ub for t in trips)
            return {t: 0 for t in trips} if ok else None
        # each trip on one drone (the i-th on one of the first i + 1: the drones are alike), no overlap
        # per drone; with one cumulative constraint instead, 7 trips on 2 drones of Set_A1_Cust_10_3
        # (objective travel, energy, linear) stayed unproven after 5 s, this proves them in 1 ms
        model = cp_model.CpModel()
        starts, per_drone = {}, [[] for _ in range(count)]
        for i, t in enumerate(trips):
            s = model.new_int_var(0, max(self.lst[t], 0), "")
            e = model.new_int_var(0, self.ub, "")
            model.add_max_equality(e, [s + self.dur[t], self.rel[t]])
            size = model.new_int_var(self.dur[t] + tk, self.ub + tk, "")
            on = [model.new_bool_var("") for _ in range(min(i + 1, count))]
            model.add_exactly_one(on)
            for d, x in enumerate(on):
                per_drone[d].append(model.new_optional_interval_var(s, size, e + tk, x, ""))
            starts[t] = s
        for intervals in per_drone:
            model.add_no_overlap(intervals)
        solver = cp_model.CpSolver()
        solver.parameters.num_workers = 1
        solver.parameters.catch_sigint_signal = False   # may run in the master's callback thread
        solver.parameters.max_time_in_seconds = min(SCHEDULE_LIMIT_S, max(0.05, self.clock.left()))
        status = solver.solve(model)
        if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            return {t: solver.value(s) for t, s in starts.items()}
        self.unknown = status != cp_model.INFEASIBLE
        return None
