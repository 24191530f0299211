"""A lower bound on the mFSTSP makespan: the truck's own work, every synchronisation relaxed.

The truck's makespan is at least

    travel(T) + Σ_{j ∈ T} s_j + Σ_{j ∉ T} h_j

for its set of stops T: the truck's tour through T, its deliveries, and for
each drone customer j the least time the truck is held by j's launch and
recovery (:func:`held_times`; zero unless the driver does them,
``require_driver``).
Waiting for drones, endurance timing, the fleet size and the order of launch
and recovery stops are all relaxed; only two facts about T are kept: a
customer no drone can serve is a truck stop, and a drone customer needs some
allowed launch stop and some allowed recovery stop in T (or a depot).

The fleet adds one more fact: each drone serves its customers one after the
other, busy at least launch + flight + recovery for each (:func:`busy_times`),
so the makespan is at least the drone customers' busy time over the number of
drones.  The minimum over T of the larger of the two is a prize-collecting
shortest Hamiltonian path with one side constraint, solved
by CP-SAT (``AddCircuit`` with optional stops); whatever CP-SAT proves within
its time limit (its best bound, times rounded down to ms) is a valid lower
bound on every plan's makespan.  It tells how far any heuristic result can be
from the optimum, and whether a target such as "3 % below a published
heuristic" is attainable at all.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from ortools.sat.python import cp_model

from truckdrone.routing.problem import Problem
from truckdrone.routing.sortie_table import sortie_table
from truckdrone.routing.stop import StopSearchOn

SCALE = 1000
"""Times enter CP-SAT in ms, rounded down."""


@dataclass(frozen=True)
class Bound:
    """Result of :func:`truck_work_bound`.

    Attributes
    ----------
    bound_s : float
        Valid lower bound on the makespan of every plan [s].
    relaxed_s : float
        Best value of the relaxation found (equals ``bound_s`` when ``optimal``) [s].
    optimal : bool
        Whether CP-SAT solved the relaxation to optimality (the second stage
        when it ran, otherwise the first).
    truck_stops : tuple of int
        Customers on the truck in the relaxation's best solution.
    runtime_s : float
    """

    bound_s: float
    relaxed_s: float
    optimal: bool
    truck_stops: tuple
    runtime_s: float


def held_times(problem: Problem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per customer: least time the truck's chain spends on a sortie serving it h_j [s], and where it can fly from.

    With ``require_driver`` the driver does the launch and the recovery (those
    at the depots only when the truck is there, depot launches only when they
    hold it); otherwise the delivery runs beside them and nothing is counted.

    Returns
    -------
    h : ndarray (n,)
        ``inf`` for customers no drone can serve.
    launch_ok, recovery_ok : ndarray of bool (n, n)
        ``launch_ok[i, j]`` / ``recovery_ok[k, j]``: some drone can serve j in a
        sortie launched at i / recovered at k.
    """
    rules = problem.rules
    n = problem.truck_time_s.shape[0]
    c1 = problem.end_depot
    h = np.full(n, np.inf)
    launch_ok = np.zeros((n, n), dtype=bool)
    recovery_ok = np.zeros((n, n), dtype=bool)
    for dtype in {id(u.type): u.type for u in problem.uavs}.values():
        cand = sortie_table(problem, dtype).candidate
        hold_l = np.array([problem.launch_time_s(dtype, i) for i in range(n)])
        hold_r = np.full(n, float(dtype.recovery_time_s))
        if not (rules.require_truck_at_depot and rules.depot_launch_holds_truck):
            hold_l[0] = 0.0
        if not rules.require_truck_at_depot:
            hold_r[c1] = 0.0
        if not rules.require_driver:
            hold_l[:], hold_r[:] = 0.0, 0.0
        cost = np.where(cand, hold_l[:, None, None] + hold_r[None, None, :], np.inf)
        h = np.minimum(h, cost.min(axis=(0, 2)))
        launch_ok |= cand.any(axis=2)
        recovery_ok |= cand.any(axis=0).T
    return h, launch_ok, recovery_ok


def busy_times(problem: Problem) -> np.ndarray:
    """Per customer: least time a drone is busy serving it (launch, flight, recovery) [s]; ``inf`` if none can."""
    n = problem.truck_time_s.shape[0]
    out = np.full(n, np.inf)
    for dtype in {id(u.type): u.type for u in problem.uavs}.values():
        table = sortie_table(problem, dtype)
        launch = np.array([problem.launch_time_s(dtype, i) for i in range(n)])
        busy = launch[:, None, None] + table.flight + float(dtype.recovery_time_s)
        out = np.minimum(out, np.where(table.candidate, busy, np.inf).min(axis=(0, 2)))
    return out


def truck_work_bound(problem: Problem, time_limit_s: float = 60.0, workers: int = 1, fleet: bool = True,
                     deterministic: bool = False) -> Bound:
    """Lower bound on the makespan of ``problem`` (see the module docstring).

    Parameters
    ----------
    problem : Problem
        Any rules; without ``require_driver`` the drone customers cost the truck nothing.
    time_limit_s : float
        Time limit of both CP-SAT stages together [s]; the bound is valid
        whenever CP-SAT stops.  The first stage (truck work only) usually
        closes in seconds; the second (with the fleet's busy time) runs only
        after it and often uses the rest of the time.
    workers : int
        CP-SAT search workers.  One worker (CP-SAT's LP-based search with
        ``linearization_level = 2``, i.e. circuit cuts) proves the relaxation of
        Murray & Raj's 100-customer problems in seconds; with two workers
        the LP worker is not among them and the bound stays weak.
    fleet : bool
        Run the second stage (the fleet's busy time); without it the bound is
        the truck's work alone.
    deterministic : bool
        ``time_limit_s`` is CP-SAT's deterministic time (a result that does
        not depend on the machine's speed) rather than wall time.
    """
    started = time.perf_counter()
    n = problem.truck_time_s.shape[0]
    c1 = problem.end_depot
    tau = np.floor(np.asarray(problem.truck_time_s, dtype=float) * SCALE).astype(np.int64)
    serv = np.floor(np.asarray(problem.truck_service_s, dtype=float) * SCALE).astype(np.int64)
    h, launch_ok, recovery_ok = held_times(problem)
    m = cp_model.CpModel()
    arcs = []
    lit = {}
    for u in range(n):
        for v in range(n):
            if u == v or u == c1 or v == 0:
                continue
            x = m.NewBoolVar(f"x{u}_{v}")
            lit[u, v] = x
            arcs.append((u, v, x))
    arcs.append((c1, 0, m.NewConstant(1)))
    loop = {j: m.NewBoolVar(f"drone{j}") for j in range(1, c1)}   # j is not a truck stop
    arcs += [(j, j, y) for j, y in loop.items()]
    for j, y in loop.items():
        if not np.isfinite(h[j]):
            m.Add(y == 0)
            continue
        for ok in (launch_ok[:, j], recovery_ok[:, j]):
            if ok[0] or ok[c1]:
                continue
            stops = [i for i in np.nonzero(ok)[0].tolist() if 0 < i < c1]
            m.Add(y <= sum(1 - loop[i] for i in stops))   # some allowed stop is a truck stop
    m.AddCircuit(arcs)
    travel = sum(int(tau[u, v]) * x for (u, v), x in lit.items())
    served = sum(int(serv[j]) * (1 - y) for j, y in loop.items())
    held = sum(int(np.floor(h[j] * SCALE)) * y for j, y in loop.items() if np.isfinite(h[j]))
    work = travel + served + held
    m.Minimize(work)
    first = _solve(m, loop, time_limit_s, workers, deterministic)
    if first.status != cp_model.OPTIMAL or not problem.uavs or not fleet:
        return _result(first, loop, first.bound, time.perf_counter() - started)
    # second stage: the fleet's busy time, started from the first stage's plan
    busy = busy_times(problem)
    flown = sum(int(np.floor(busy[j] * SCALE)) * y for j, y in loop.items() if np.isfinite(busy[j]))
    horizon = int(tau.sum() + serv.sum() + np.where(np.isfinite(busy), busy, 0.0).sum() * SCALE) + 1
    makespan = m.NewIntVar(0, horizon, "makespan")
    m.Add(work <= makespan)
    m.Add(flown <= len(problem.uavs) * makespan)
    m.Minimize(makespan)
    for j, y in loop.items():
        m.AddHint(y, first.values[j])
    remaining = time_limit_s - (time.perf_counter() - started)
    second = _solve(m, loop, remaining, workers, deterministic) if remaining > 0 else first
    best = second if second.status in (cp_model.OPTIMAL, cp_model.FEASIBLE) else first
    return _result(best, loop, max(first.bound, second.bound), time.perf_counter() - started)


@dataclass
class _Stage:
    status: int
    bound: float
    value: float
    values: dict


def _solve(m: cp_model.CpModel, loop: dict, time_limit_s: float, workers: int, deterministic: bool) -> _Stage:
    solver = cp_model.CpSolver()
    if deterministic:
        solver.parameters.max_deterministic_time = float(time_limit_s)
    else:
        solver.parameters.max_time_in_seconds = float(time_limit_s)
    solver.parameters.num_search_workers = int(workers)
    solver.parameters.linearization_level = 2
    with StopSearchOn(None, solver):
        status = solver.Solve(m)
    found = status in (cp_model.OPTIMAL, cp_model.FEASIBLE)
    values = {j: int(solver.Value(y)) for j, y in loop.items()} if found else {}
    return _Stage(status, solver.BestObjectiveBound() / SCALE,
                  solver.ObjectiveValue() / SCALE if found else float("inf"), values)


def _result(stage: _Stage, loop: dict, bound: float, runtime: float) -> Bound:
    stops = tuple(j for j in loop if stage.values.get(j) == 0)
    return Bound(bound, stage.value, stage.status == cp_model.OPTIMAL, stops, runtime)
