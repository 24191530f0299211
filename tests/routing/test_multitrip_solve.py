"""Multi-trip solvers: proven optima against brute-force enumeration, evaluator on every solution."""

from __future__ import annotations

import dataclasses
import itertools
import math
import time

import numpy as np
import pytest

from truckdrone.routing.multitrip import only_customers, servable_customers, solve
from truckdrone.routing.multitrip.evaluate import trip_energy
from truckdrone.routing.multitrip.generate import generate
from truckdrone.routing.multitrip.solve_heuristic import Search


def _partitions(items):
    """Every set partition of ``items``."""
    if not items:
        yield []
        return
    first, rest = items[0], items[1:]
    for part in _partitions(rest):
        for i in range(len(part)):
            yield part[:i] + [[first] + part[i]] + part[i + 1:]
        yield [[first]] + part


def _best_trip(problem, block, key):
    """Best feasible order of a block by ``key`` (energy or duration), from the scalar evaluator."""
    best = None
    cls = problem.fleet[0]
    if sum(problem.parcel_kg[c] for c in block) > cls.capacity_kg + 1e-12 or len(block) > cls.max_parcels:
        return None
    for order in itertools.permutations(block):
        energy, ok, flight = trip_energy(problem, 0, order)
        if ok:
            value = energy if key == "energy" else flight
            best = value if best is None else min(best, value)
    return best


def brute_force(problem, objective):
    """Optimum over every partition into trips and every assignment of trips to drones (no time windows)."""
    cls = problem.fleet[0]
    best = math.inf
    for part in _partitions(list(range(1, problem.n_customers + 1))):
        values = [_best_trip(problem, block, objective) for block in part]
        if any(v is None for v in values):
            continue
        if objective == "energy":
            best = min(best, sum(values))
            continue
        for assign in itertools.product(range(cls.count), repeat=len(values)):
            loads = [0.0] * cls.count
            counts = [0] * cls.count
            for v, d in zip(values, assign):
                loads[d] += v
                counts[d] += 1
            span = max(load + cls.turnaround_s * max(c - 1, 0) for load, c in zip(loads, counts))
            best = min(best, span)
    return best


@pytest.mark.parametrize("energy, seed", [("rh", 1), ("linear", 2), ("mfstsp-nonlinear", 3), ("fixed-range", 4)])
def test_exact_makespan_matches_brute_force(energy, seed):
    params = {"range_m": 7000.0} if energy == "fixed-range" else None
    problem = generate(6, 2, seed=seed, energy=energy, side_m=2500.0, capacity_kg=1.6, model_params=params)
    result = solve(problem, method="exact", time_limit_s=20)
    assert result.status == "optimal"
    assert result.evaluation.feasible, result.evaluation.violations
    expected = brute_force(problem, "makespan")
    # the model rounds each trip duration up to 1 ms: at most 1 ms per trip of a drone's chain
    assert result.objective_s == pytest.approx(expected, abs=6e-3)
    assert result.bound_s <= result.objective_s + 1e-9


@pytest.mark.parametrize("energy", ["rh", "tseng"])
def test_exact_energy_matches_brute_force(energy):
    problem = dataclasses.replace(generate(6, 2, seed=7, energy=energy, side_m=2500.0, capacity_kg=1.6),
                                  objective=("energy", "makespan"))
    result = solve(problem, method="exact", time_limit_s=20)
    assert result.status == "optimal"
    assert result.evaluation.feasible
    # energies are rounded up to 0.1 J per trip in the model
    assert result.evaluation.energy_j == pytest.approx(brute_force(problem, "energy"), abs=0.1 * 6)


@pytest.mark.parametrize("energy", ["rh", "linear", "ld", "liu", "r2", "r3", "mfstsp-nonlinear", "tseng",
                                    "fixed-time", "fixed-range", "unlimited"])
def test_heuristic_solutions_pass_the_evaluator(energy):
    params = {"fixed-time": {"endurance_s": 900.0}, "fixed-range": {"range_m": 6000.0}}.get(energy)
    problem = generate(14, 3, seed=11, energy=energy, side_m=3000.0, capacity_kg=2.0, model_params=params)
    result = solve(problem, method="heuristic", time_limit_s=1.0, seed=1)
    assert result.solution is not None
    assert result.evaluation.feasible, result.evaluation.violations
    served = sorted(c for t in result.solution.trips for c in t.customers)
    assert served == list(range(1, 15)) and not result.solution.unserved


def test_time_windows_exact_and_heuristic_agree_with_the_bound():
    problem = generate(8, 2, seed=5, side_m=2500.0, capacity_kg=1.6, time_windows=True, window_s=900.0)
    exact = solve(problem, method="exact", time_limit_s=20)
    heur = solve(problem, method="heuristic", time_limit_s=3.0)
    assert exact.status == "optimal" and exact.evaluation.feasible
    assert heur.evaluation.feasible, heur.evaluation.violations
    assert heur.objective_s >= exact.bound_s - 1e-9
    for trip in exact.evaluation.trips:
        for c in trip.customers:
            assert problem.ready_s[c] <= problem.due_s[c]


@pytest.mark.parametrize("seed", [3, 4])
def test_heuristic_never_beats_the_proven_bound(seed):
    problem = generate(7, 2, seed=9, side_m=2500.0, capacity_kg=1.6)
    exact = solve(problem, method="exact", time_limit_s=20)
    r = solve(problem, method="heuristic", time_limit_s=1.0, seed=seed)
    assert r.evaluation.feasible
    assert r.objective_s >= exact.bound_s - 1e-9


def test_mixed_fleet_and_drone_objective():
    base = generate(8, 2, seed=2, side_m=2000.0, capacity_kg=1.6, objective=("drones", "makespan"))
    cls = base.fleet[0]
    slow = dataclasses.replace(cls, name="slow", count=1, cruise_s=cls.cruise_s * 1.5, turnaround_s=0.0)
    problem = dataclasses.replace(base, fleet=(cls, slow))
    result = solve(problem, method="exact", time_limit_s=20)
    assert result.evaluation.feasible
    assert result.status in ("optimal", "feasible")
    assert result.evaluation.drones_used == 1


def test_unservable_customers_are_reported():
    problem = generate(6, 2, seed=4, side_m=2000.0, capacity_kg=1.0, parcel_kg=(0.5, 1.5))
    heavy = {int(c) for c in problem.customers if problem.parcel_kg[c] > 1.0}
    assert heavy
    result = solve(problem, method="exact", time_limit_s=10)
    assert set(result.solution.unserved) == heavy
    assert result.status == "infeasible" and not result.evaluation.feasible
    assert sorted(v for v in result.evaluation.violations) == sorted(
        f"customer {c} is not served: no drone class can serve it, even alone (parcel {problem.parcel_kg[c]:.3f} kg)"
        for c in heavy)
    servable, unservable = servable_customers(problem)
    assert set(unservable) == heavy
    rest = only_customers(problem, servable)
    assert rest.node_ids[1:] == tuple(servable) and rest.n_customers == len(servable)
    part = solve(rest, method="exact", time_limit_s=10)
    assert part.status == "optimal" and part.evaluation.feasible
    assert sorted(rest.node_ids[c] for t in part.solution.trips for c in t.customers) == servable
    assert part.objective_s == pytest.approx(result.objective_s, rel=1e-9)


def test_evaluator_flags_broken_solutions():
    from truckdrone.routing.multitrip.evaluate import evaluate
    from truckdrone.routing.multitrip.solution import MultiTripSolution, Trip

    problem = generate(4, 1, seed=1, side_m=2000.0, capacity_kg=1.0, turnaround_s=60.0)
    good = solve(problem, method="exact", time_limit_s=10).solution
    trips = list(good.trips)
    overlap = [dataclasses.replace(t, drone=0, start_s=0.0) for t in trips]
    ev = evaluate(problem, MultiTripSolution(tuple(overlap), good.unserved))
    assert not ev.feasible and any("turnaround" in v for v in ev.violations) == (len(trips) > 1)
    ev = evaluate(problem, MultiTripSolution(tuple(trips[1:]), good.unserved))
    assert any("not served" in v for v in ev.violations)
    heavy = Trip(0, tuple(range(1, 5)), 0.0)
    ev = evaluate(problem, MultiTripSolution((heavy,), ()))
    assert any("capacity" in v for v in ev.violations)
    far = generate(2, 1, seed=1, side_m=60_000.0, capacity_kg=1.0)
    ev = evaluate(far, MultiTripSolution((Trip(0, (1, 2), 0.0),), ()))
    assert any("battery" in v for v in ev.violations)


def test_soc_aware_battery_is_used_for_feasibility():
    lipo = pytest.importorskip("truckdrone.energy.lipo.battery")
    problem = generate(4, 2, seed=6, side_m=1500.0, capacity_kg=1.0)
    battery = lipo.LipoBattery()
    cls = dataclasses.replace(problem.fleet[0], battery=battery)
    problem = dataclasses.replace(problem, fleet=(cls,))
    result = solve(problem, method="exact", time_limit_s=10)
    assert result.evaluation.feasible, result.evaluation.violations
    # pruning on a non-ideal battery is not proven exact: no optimality claim
    assert result.status == "feasible"
    assert np.all([t.energy_ok for t in result.evaluation.trips])


def test_drones_beyond_one_per_customer_stay_idle_and_keep_their_ids():
    from truckdrone.energy.errors import SpecError
    from truckdrone.routing.multitrip.problem import MAX_DRONES

    base = generate(3, 1, seed=4)
    small = dataclasses.replace(base.fleet[0], name="small", count=2)
    many = dataclasses.replace(base.fleet[0], name="many", count=MAX_DRONES)
    problem = dataclasses.replace(base, fleet=(many, small))
    result = solve(problem, method="exact", time_limit_s=10.0)
    assert result.evaluation.feasible and result.status == "optimal"
    # ids are those of the full fleet: class "many" is 0..9999, class "small" 10000..10001
    assert {t.drone for t in result.solution.trips} <= set(range(MAX_DRONES + 2))
    reference = solve(dataclasses.replace(base, fleet=(dataclasses.replace(many, count=3), small)), method="exact",
                      time_limit_s=10.0)
    assert result.objective_s == pytest.approx(reference.objective_s, rel=1e-9)
    with pytest.raises(SpecError, match="at most 10000 per class"):
        dataclasses.replace(base, fleet=(dataclasses.replace(many, count=MAX_DRONES + 1),))


def test_pool_solve_starts_no_stage_that_would_end_after_the_limit(monkeypatch):
    """CP-SAT's own limit excludes copying and presolving the model (seconds on 10⁵ trips): a solve
    whose expected overrun leaves no time is not started, and the pool is reported unsolved."""
    from ortools.sat.python import cp_model

    from truckdrone.routing.multitrip import setpartition
    from truckdrone.routing.multitrip.pool import enumerate_trips

    problem = generate(6, 2, seed=3, side_m=2500.0, capacity_kg=1.6)
    pool = enumerate_trips(problem)
    calls = []
    original = cp_model.CpSolver.solve
    monkeypatch.setattr(cp_model.CpSolver, "solve", lambda self, model, *a: calls.append(1) or original(self, model, *a))
    solved = setpartition.solve_pool(problem, pool, time_limit_s=5.0)
    assert solved.trips is not None and solved.optimal and calls
    calls.clear()
    monkeypatch.setattr(setpartition, "SOLVE_OVERHEAD_S_PER_TRIP", 10.0 / len(pool))   # 10 s expected overrun
    unsolved = setpartition.solve_pool(problem, pool, time_limit_s=5.0)
    assert unsolved.trips is None and not unsolved.optimal and not calls


def _cheng_sample(n_drones, objective):
    from importlib.resources import files

    from truckdrone.instances.cheng import read_cheng

    path = files("truckdrone.benchmarks") / "samples" / "cheng_drp_a" / "Set_A1_Cust_10_1.txt"
    return read_cheng(path, n_drones=n_drones, objective=objective)


@pytest.mark.parametrize("n_drones", [1, 2, 3])
@pytest.mark.parametrize("objective", [("travel",), ("energy-cost",), ("travel+energy-cost",), ("travel", "energy")])
def test_decomposed_pool_solve_equals_the_joint_model(n_drones, objective):
    """Sums over trips are solved by decomposition (trips chosen, then scheduled, unschedulable choices
    cut off); on Cheng et al.'s Set_A1_Cust_10_1 with one drone (no plan), two (the schedule binds:
    choices are cut off) and three it proves what the joint model proves, stage by stage."""
    from truckdrone.routing.multitrip import setpartition
    from truckdrone.routing.multitrip.evaluate import evaluate
    from truckdrone.routing.multitrip.pool import enumerate_trips
    from truckdrone.routing.multitrip.solution import MultiTripSolution

    problem = _cheng_sample(n_drones, objective)
    pool = enumerate_trips(problem)
    cut = []
    original = setpartition._Incumbents.on_solution_callback

    def counting(self):
        original(self)
        cut.append(not self.last_schedulable)

    setpartition._Incumbents.on_solution_callback = counting
    try:
        split = setpartition.solve_pool(problem, pool, time_limit_s=30)
    finally:
        setpartition._Incumbents.on_solution_callback = original
    joint = setpartition.solve_pool(problem, pool, time_limit_s=30, decompose=False)
    assert (split.trips is None) == (joint.trips is None)
    assert split.infeasible == joint.infeasible
    if joint.trips is None:
        assert joint.infeasible and n_drones == 1
        return
    assert split.optimal and joint.optimal
    assert split.bound == pytest.approx(joint.bound, abs=1e-6)
    if n_drones == 2:
        assert any(cut)             # the first choices could not be scheduled
    a = evaluate(problem, MultiTripSolution(split.trips))
    b = evaluate(problem, MultiTripSolution(joint.trips))
    assert a.feasible and b.feasible
    for name in objective:           # equal in model units; the real values differ by the rounding only
        assert a.objective(name) == pytest.approx(b.objective(name), abs=0.01 * problem.n_customers)


def test_a_conflict_cannot_be_scheduled_and_needs_each_of_its_trips():
    """The subproblem's conflict (shrunk by deletion) cannot be scheduled, and without any one of its
    trips it can; its cut excludes it and no schedulable choice; the schedule of a schedulable choice
    meets every trip's window and the horizon."""
    from truckdrone.routing.multitrip import setpartition
    from truckdrone.routing.multitrip.pool import enumerate_trips

    problem = _cheng_sample(2, ("travel",))
    pool = enumerate_trips(problem)
    dur, rel, lst, turn, ub = setpartition._scaled_times(problem, pool)
    clock = setpartition._SolveClock(float("inf"), 0.0)
    schedule = setpartition._Scheduler(problem, dur, rel, lst, turn, ub, np.asarray(pool.class_index), True, clock)
    cut_of = setpartition._ConflictCuts(problem, pool, dur, rel, lst, turn)
    rng = np.random.default_rng(0)
    by_customer = {}
    for t, trip in enumerate(pool.customers):
        for c in trip:
            by_customer.setdefault(c, []).append(t)
    conflicts, schedulable, cuts = 0, [], []
    for _ in range(200):              # random partitions: a random trip for the first customer left, …
        left, chosen = set(by_customer), []
        while left:
            c = min(left)
            options = [t for t in by_customer[c] if set(pool.customers[t]) <= left]
            t = int(rng.choice(options))
            chosen.append(t)
            left -= set(pool.customers[t])
        starts = schedule(chosen)
        if starts is not None:
            schedulable.append(set(chosen))
            free = sorted((starts[t], max(starts[t] + dur[t], rel[t]) + turn[0]) for t in chosen)
            assert all(0 <= starts[t] <= lst[t] and max(starts[t] + dur[t], rel[t]) <= ub for t in chosen)
            assert max(sum(1 for s, e in free if s <= a < e) for a, _ in free) <= problem.fleet[0].count
            continue
        core = schedule.conflict(chosen)
        assert core is not None and set(core) <= set(chosen)
        assert schedule(core) is None
        assert all(schedule([u for u in core if u != t]) is not None for t in core)
        trips, most = cut_of(core)
        assert len(set(core) & set(trips)) > most
        cuts.append((set(trips), most))
        conflicts += 1
    assert conflicts and schedulable
    assert all(len(chosen & trips) <= most for chosen in schedulable for trips, most in cuts)


def test_near_misses_are_cheaper_partitions_that_cannot_be_scheduled():
    """The choices the decomposition returns as near misses serve every customer once, cost less than
    its optimum, and the joint model finds no schedule for them; the heuristic repairs them."""
    from truckdrone.routing.multitrip import setpartition
    from truckdrone.routing.multitrip.pool import TripPool, enumerate_trips
    from truckdrone.routing.multitrip.trips import evaluate_trips

    problem = _cheng_sample(2, ("travel",))
    pool = enumerate_trips(problem)
    result = setpartition.solve_pool(problem, pool, time_limit_s=30)
    assert result.optimal and result.near_misses
    best = setpartition.additive_values(problem, pool, [result.trips])[0]
    coeffs = setpartition._additive(problem, pool, setpartition._scaled_times(problem, pool)[0])["travel"]
    customers = sorted(c for t in result.trips for c in t.customers)
    for miss in result.near_misses:
        assert sorted(c for _, seq in miss for c in seq) == customers
        assert sum(coeffs[pool.index_of(k, seq)] for k, seq in miss) < best[0]
        alone = TripPool()
        for k, seq in miss:
            alone.add(k, seq, evaluate_trips(problem, k, np.asarray([seq])), 0)
        assert setpartition.solve_pool(problem, alone, time_limit_s=10, decompose=False).infeasible
    search = Search(problem, customers, seed=0)
    search.set_state([r.trip for r in search.checker.check(list(result.near_misses[0]))])
    assert search.plan.penalty_s > 0
    search.local_search(deadline=time.perf_counter() + 10)
    assert search.plan.penalty_s == 0


def test_master_lp_reduced_costs_bound_every_choice():
    """Three customers, trips {1}, {2}, {3}, {1, 2}, {2, 3}: the LP optimum, and every partition costs at
    least the bound plus the reduced cost of each trip it uses."""
    from truckdrone.routing.multitrip.master_lp import master_lp

    trips = [(1,), (2,), (3,), (1, 2), (2, 3)]
    costs = [4.0, 4.0, 4.0, 5.0, 7.0]
    lp = master_lp(trips, costs)
    assert lp.bound == pytest.approx(9.0)                       # {1, 2} + {3}
    partitions = [(0, 1, 2), (3, 2), (0, 4)]
    for chosen in partitions:
        cost = sum(costs[t] for t in chosen)
        assert all(cost >= lp.bound + lp.reduced_cost[t] - 1e-9 for t in chosen)
    assert lp.reduced_cost[3] == pytest.approx(0.0)                # in the optimum
    capped = master_lp(trips, costs, [(range(5), [1.0] * 5, 1.0)])   # at most one trip: nothing covers all
    assert capped is None


@pytest.mark.parametrize("objective", [("travel",), ("travel", "energy")])
def test_reduced_cost_rounds_prove_the_optimum_of_the_whole_pool(monkeypatch, objective):
    """On Set_A1_Cust_10_1 the rounds over trips of small reduced cost end with the optimum the
    decomposition of every trip proves, and start from far fewer trips: from those of (almost) zero
    reduced cost, whose best choice is not the optimum, so that later rounds must find it."""
    from importlib.resources import files

    from truckdrone.instances.cheng import read_cheng
    from truckdrone.routing.multitrip import setpartition
    from truckdrone.routing.multitrip.evaluate import evaluate
    from truckdrone.routing.multitrip.pool import enumerate_trips
    from truckdrone.routing.multitrip.solution import MultiTripSolution

    problem = read_cheng(files("truckdrone.benchmarks") / "samples" / "cheng_drp_a" / "Set_A1_Cust_10_1.txt",
                         objective=objective)
    pool = enumerate_trips(problem)
    whole = setpartition._solve_decomposed(problem, pool, 60.0, time.perf_counter(), 0, None, False, None)
    sizes = []
    original = setpartition._solve_decomposed

    def counting(problem, sub, *args):
        sizes.append(len(sub))
        return original(problem, sub, *args)

    monkeypatch.setattr(setpartition, "REDUCED_COST_MIN_TRIPS", 0)
    monkeypatch.setattr(setpartition, "REDUCED_COST_FIRST_GAP", 1e-9)
    monkeypatch.setattr(setpartition, "REDUCED_COST_JOINT_TRIPS", 0)      # every round by the decomposition
    monkeypatch.setattr(setpartition, "_solve_decomposed", counting)
    rounds = setpartition.solve_pool(problem, pool, time_limit_s=60)
    assert whole.optimal and rounds.optimal
    assert len(sizes) >= 2 and sizes[0] < len(pool) / 4
    a = evaluate(problem, MultiTripSolution(whole.trips))
    b = evaluate(problem, MultiTripSolution(rounds.trips))
    for name in objective:
        assert a.objective(name) == pytest.approx(b.objective(name), abs=0.01 * problem.n_customers)


def test_heuristic_hands_a_complete_pool_to_the_exact_method(monkeypatch):
    """With every non-dominated trip in its pool, the heuristic runs the exact method on that pool: on
    Set_A1_Cust_10_1 it stops early with status optimal, at the exact method's optimum."""
    from truckdrone.routing.multitrip import solve_exact as exact_module

    problem = _cheng_sample(None, ("travel",))
    exact = solve(problem, method="exact", time_limit_s=30)
    pools = []
    original = exact_module.solve_exact

    def spy(*args, pool=None, **kwargs):
        pools.append(pool)
        return original(*args, pool=pool, **kwargs)

    monkeypatch.setattr(exact_module, "solve_exact", spy)
    heuristic = solve(problem, method="heuristic", time_limit_s=30)
    assert len(pools) == 1 and pools[0] is not None and pools[0].complete
    assert exact.status == heuristic.status == "optimal"
    assert heuristic.evaluation.objectives["travel"] == pytest.approx(exact.evaluation.objectives["travel"], abs=0.01)


@pytest.mark.parametrize("threshold, ignored", [(0, True), (10**9, False)])
def test_large_joint_models_run_without_the_fixed_worker(monkeypatch, threshold, ignored):
    """CP-SAT's ``fixed`` worker ignores the time limit on joint models of many trips; above
    ``FIXED_SEARCH_MAX_TRIPS`` trips it is left out, below it kept; the joint model still proves its optimum."""
    from ortools.sat.python import cp_model

    from truckdrone.routing.multitrip import setpartition
    from truckdrone.routing.multitrip.pool import enumerate_trips

    seen = []

    class Recording(cp_model.CpSolver):
        def solve(self, model, callback=None):
            seen.append(list(self.parameters.ignore_subsolvers))
            return super().solve(model, callback)

    problem = _cheng_sample(2, ("travel",))
    pool = enumerate_trips(problem)
    monkeypatch.setattr(setpartition, "FIXED_SEARCH_MAX_TRIPS", threshold)
    monkeypatch.setattr(setpartition.cp_model, "CpSolver", Recording)
    result = setpartition.solve_pool(problem, pool, time_limit_s=20, decompose=False)
    assert result.optimal and seen
    assert all(("fixed" in s) == ignored for s in seen)


def test_the_relaxed_start_ends_at_the_solution_after_a_stop():
    """OR-Tools' guided search of the energy-relaxed start ends at the first solution found once
    ``stop`` has no time left, not at its time limit (60 s here)."""
    from truckdrone.routing.multitrip.relaxed import relaxed_routes
    from truckdrone.routing.stop import StoppingCriterion

    class AfterCalls(StoppingCriterion):
        def __init__(self, calls: int):
            self.left, self.calls = calls, 0

        def remaining_s(self) -> float:
            self.calls += 1
            return math.inf if self.calls <= self.left else 0.0

    problem = _cheng_sample(2, ("travel",))
    stop = AfterCalls(3)
    routes = relaxed_routes(problem, list(problem.customers), time_limit_s=60, guided=True, stop=stop)
    assert stop.calls == 4                 # one call per solution: the fourth ended the search
    served = [c for _, _, seq in routes for c in seq]         # an early solution may leave customers out
    assert served and len(served) == len(set(served)) <= problem.n_customers
