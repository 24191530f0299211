"""The exact FSTSP / mFSTSP solver against brute force, the evaluator and its own bound.

Brute force: every truck route (every subset of customers in every order),
every assignment of the other customers to a drone and a candidate
(launch, recovery) pair along the route, every operation order at every
stop, each plan timed by :func:`routing.evaluate.evaluate` with the orders
fixed (under rules with round trips, every round trip from every stop too).  A plan is skipped only when its truck chain alone (travel, deliveries
and, with the driver doing every launch and recovery, their durations) cannot
beat the best makespan found, which never skips an optimum.
"""

from __future__ import annotations

import math
from dataclasses import replace
from itertools import combinations, permutations, product

import pytest

from truckdrone.energy.errors import InputError
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp.exact import solve_exact
from truckdrone.routing.fstsp.exact_tsp import chain_lower_bound, truck_only_tour
from truckdrone.routing.problem import Problem, Rules
from truckdrone.routing.solution import Solution, Sortie
from truckdrone.routing.sortie_table import sortie_table
from tests.fstsp_instances import random_problem

RULES = {
    "mfstsp": Rules(),
    "no-driver": Rules(require_driver=False),
    "no-truck-at-depot": Rules(require_truck_at_depot=False),
    "mc": Rules.murray_chu("mc"),
    "fm": Rules.murray_chu("fm"),
    "po": Rules.murray_chu("po"),
    "tspd": replace(Rules.tspd(), allow_truck_revisits=False),   # the brute force enumerates routes, not walks
}

REL_TOL = 1e-5
"""CP-SAT works in milliseconds: its plan is within one unit per operation on the truck's chain (≤ ~20 ms
on these instances) of the optimum, i.e. ≤ 1e-5 of makespans of several hundred seconds; the dynamic
programme is exact to rounding."""


def _orders(ops: list[str]) -> list[tuple[str, ...]]:
    """Every order of ``ops`` in which a drone relaunched at the stop is recovered first."""
    out = []
    for p in permutations(ops):
        if all(not (o[0] == "L" and f"R{o[1:]}" in p and p.index(f"R{o[1:]}") > p.index(o)) for o in p):
            out.append(p)
    return out


def brute_force(problem: Problem) -> float:
    """Smallest feasible makespan over all routes, sorties and operation orders [s]."""
    c1 = problem.end_depot
    customers = list(problem.customers)
    rules = problem.rules
    cand = {u.id: sortie_table(problem, u.type).candidate for u in problem.uavs}
    loops = {u.id: sortie_table(problem, u.type).loop_candidate for u in problem.uavs}
    able = [j for j in customers if any(c[:, j, :].any() for c in cand.values())
            or any(lp[:, j].any() for lp in loops.values())]
    must = [j for j in customers if j not in able]
    best = math.inf
    for r in range(len(able) + 1):
        for extra in combinations(able, r):
            on_truck = must + list(extra)
            by_drone = [j for j in customers if j not in on_truck]
            for perm in permutations(on_truck):
                route = (0, *perm, c1)
                pos = {n: p for p, n in enumerate(route)}
                options = [[(u.id, i, j, k) for u in problem.uavs for i in route[:-1] for k in route[1:]
                            if pos[i] < pos[k] and cand[u.id][i, j, k]]
                           + [(u.id, i, j, i) for u in problem.uavs for i in route[:-1] if loops[u.id][i, j]]
                           for j in by_drone]
                travel = sum(problem.truck_time_s[a, b] for a, b in zip(route, route[1:]))
                travel += sum(problem.truck_service_s[n] for n in perm)
                for combo in product(*options):
                    chain = travel
                    if rules.require_driver and rules.require_truck_at_depot:
                        for v, i, _, k in combo:
                            if i == k:
                                continue  # a round trip runs beside the delivery there
                            dtype = problem.uav(v).type
                            chain += dtype.recovery_time_s
                            if i != 0 or rules.depot_launch_holds_truck:
                                chain += problem.launch_time_s(dtype, i)
                    if chain >= best:
                        continue
                    sorties = tuple(Sortie(v, i, (j,), k) for v, i, j, k in combo)
                    ops = {n: ["S"] if n in perm else [] for n in route}
                    for s in sorties:
                        if s.launch != s.recovery:
                            ops[s.launch].append(f"L{s.drone}")
                            ops[s.recovery].append(f"R{s.drone}")
                    per_stop = [[(n, o) for o in _orders(ops[n])] for n in route]
                    for choice in product(*per_stop):
                        ev = evaluate(problem, Solution(route, sorties, dict(choice)))
                        if ev.feasible and ev.makespan_s < best:
                            best = ev.makespan_s
    return best


CASES = [
    # (rules, customers, drones, energy, seed)
    ("mfstsp", 5, 1, "mfstsp-nonlinear", 1),
    ("mfstsp", 4, 2, "mfstsp-nonlinear", 2),
    ("no-driver", 4, 2, "mfstsp-nonlinear", 3),
    ("no-truck-at-depot", 4, 2, "mfstsp-nonlinear", 4),
    ("mc", 5, 1, "fixed-time", 5),
    ("fm", 4, 1, "fixed-time", 6),
    ("po", 4, 1, "fixed-time", 7),
    ("tspd", 4, 1, "fixed-time", 16),   # its optimum has a round trip from a customer's stop
    ("tspd", 5, 1, "fixed-time", 12),   # two round trips from the depot
]


def tiny(rules: str, c: int, k: int, energy: str, seed: int) -> Problem:
    """A small random problem; 4 km square so that most sorties are feasible but not all."""
    return random_problem(c, k, energy=energy, seed=seed, side_m=4000.0, rules=RULES[rules], heavy_share=0.2)


_BRUTE: dict = {}


def brute_force_of(case) -> tuple[Problem, float]:
    if case not in _BRUTE:
        problem = tiny(*case)
        _BRUTE[case] = (problem, brute_force(problem))
    return _BRUTE[case]


RUNS = ([(case, "cp-sat") for case in CASES if not RULES[case[0]].allow_return_to_launch]
        + [(case, "dp") for case in CASES if case[2] == 1])


@pytest.mark.parametrize("case,method", RUNS, ids=[f"{m}-{r}-c{c}-k{k}" for (r, c, k, _, _), m in RUNS])
def test_optimum_equals_brute_force(case, method):
    problem, expected = brute_force_of(case)
    result = solve_exact(problem, time_limit_s=60.0, method=method)
    assert result.status == "optimal"
    assert result.objective_s == pytest.approx(expected, rel=REL_TOL)
    # the model is a relaxation: its bound never exceeds the true optimum
    assert result.bound_s <= expected + 1e-9
    # the plan returned is the evaluator's, and the evaluator accepts it as it stands
    again = evaluate(problem, result.solution)
    assert again.feasible, again.violations
    assert again.makespan_s == pytest.approx(result.objective_s, abs=1e-9)
    assert result.evaluation.feasible and result.evaluation.makespan_s == result.objective_s
    assert 0.0 <= result.gap <= REL_TOL


def test_auto_uses_the_dynamic_programme_for_one_drone():
    lines = []
    solve_exact(tiny(*CASES[0]), time_limit_s=30.0, log=lines.append)
    assert any(line.startswith("dynamic programme: optimum") for line in lines)
    with pytest.raises(InputError):
        solve_exact(tiny(*CASES[1]), method="dp")
    # Murray & Chu's overlapping relaunch: the programme's state Q (earliest start of the relaunch)
    mc = tiny(*CASES[4])
    lines = []
    assert solve_exact(mc, time_limit_s=30.0, log=lines.append).status == "optimal"
    assert any(line.startswith("dynamic programme: optimum") for line in lines)
    # the CP-SAT model pairs a relaunch with its recovery through one drone's busy intervals
    with pytest.raises(InputError, match="relaunch_overlaps_launch"):
        solve_exact(tiny("mc", 4, 2, "fixed-time", 5), time_limit_s=5.0)


def test_uses_drones_when_they_help():
    """On the first case the optimum is below the truck-only tour (else the brute-force test proves little)."""
    problem = tiny(*CASES[1])
    result = solve_exact(problem, time_limit_s=60.0)
    assert result.solution.sorties
    truck_only = solve_exact(problem.with_uavs(()), time_limit_s=60.0)
    assert result.objective_s < truck_only.objective_s - 1.0


def test_warm_start_is_kept_when_the_search_has_no_time():
    problem, _ = brute_force_of(CASES[1])
    good = solve_exact(problem, time_limit_s=60.0)
    result = solve_exact(problem, time_limit_s=0.0, warm_start=good)
    assert result.status == "feasible"
    assert result.objective_s == pytest.approx(good.objective_s, abs=1e-9)
    # without search the bound is the truck-chain bound: positive, and below the optimum
    assert 0.0 < result.bound_s <= good.objective_s


def test_tiny_time_limit_still_returns_a_feasible_plan():
    problem = random_problem(10, 3, seed=12, side_m=8000.0)
    result = solve_exact(problem, time_limit_s=0.05)
    assert result.status in ("feasible", "optimal")
    assert evaluate(problem, result.solution).feasible
    assert result.bound_s <= result.objective_s
    if result.status == "feasible":
        assert result.gap is not None and result.gap >= 0.0


def test_log_receives_progress():
    lines = []
    solve_exact(tiny(*CASES[1]), time_limit_s=30.0, log=lines.append)
    assert any(line.startswith("end: OPTIMAL") for line in lines)


def test_truck_only_tour_is_the_shortest_and_the_chain_bound_is_below_the_optimum():
    problem, optimum = brute_force_of(CASES[0])
    tau = problem.truck_time_s
    c1 = problem.end_depot
    length = lambda route: sum(tau[a, b] for a, b in zip(route, route[1:]))  # noqa: E731
    best = min(length((0, *p, c1)) for p in permutations(problem.customers))
    assert length(truck_only_tour(problem)) == pytest.approx(best, abs=1e-9)
    cost = {j: 90.0 for j in problem.customers}  # s_L + s_R = 60 + 30 s, what the driver spends per sortie
    assert 0.0 < chain_lower_bound(problem, cost) <= optimum


def test_a_model_too_large_for_the_time_left_is_not_built(monkeypatch):
    """Building the CP-SAT model of 100 customers took 16 s at a 5-s limit: when the estimate says it
    would take over half the time left, the heuristic plans in that time instead."""
    from truckdrone.routing.fstsp import exact, exact_model

    problem = random_problem(8, seed=3, n_drones=2)
    built, said = [], []
    monkeypatch.setattr(exact_model, "build", lambda *a, **k: built.append(1))
    monkeypatch.setattr(exact, "BUILD_S_PER_SORTIE", 1e3)
    result = solve_exact(problem, time_limit_s=2.0, log=said.append)
    assert not built and any("the heuristic plans instead" in line for line in said)
    assert 0 < result.bound_s <= result.objective_s
    assert result.status == "feasible" and evaluate(problem, result.solution).feasible
    assert result.objective_s <= evaluate(problem, Solution(truck_only_tour(problem))).makespan_s + 1e-9
