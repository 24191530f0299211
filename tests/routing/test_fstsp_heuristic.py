"""The FSTSP/mFSTSP heuristic: every returned plan passes the independent evaluator.

Small random problems (tests/fstsp_instances.py) under every energy model of
the registry and with 1–4 drones, under Murray & Raj's rule flags and Murray
& Chu's readings; iteration-based stops keep the runs short and deterministic.
"""

from __future__ import annotations

import math

import pytest

from truckdrone.energy import model_names
from truckdrone.energy.errors import InputError
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp import solve
from truckdrone.routing.problem import Rules
from truckdrone.routing.stop import MaxIterations, MaxRuntime, NoImprovement, StoppingCriterion
from tests.fstsp_instances import random_problem


def check(problem, result):
    """The result's plan is feasible for the evaluator, with the makespan the result reports."""
    assert result.status == "feasible"
    assert result.evaluation.feasible, result.evaluation.violations
    again = evaluate(problem, result.solution)
    assert again.feasible, again.violations
    assert again.makespan_s == pytest.approx(result.objective_s, abs=1e-6)
    assert set(result.solution.operation_order) == set(result.solution.truck_route)
    served = sorted(result.solution.truck_customers(problem.end_depot) + result.solution.drone_customers)
    assert served == list(problem.customers)


def build(n, k, energy, seed, **kw):
    try:
        return random_problem(n, k, energy=energy, seed=seed, **kw)
    except InputError as exc:
        pytest.skip(f"energy model {energy} cannot be built for the test drone: {exc}")


@pytest.mark.parametrize("energy", model_names())
@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_every_energy_model_and_fleet_size(energy, k):
    seed = sum(map(ord, energy)) + k
    problem = build(6 + seed % 4, k, energy, seed=seed)
    check(problem, solve(problem, stop=MaxIterations(25), seed=seed))


@pytest.mark.parametrize("rules", [Rules(require_driver=False), Rules(require_truck_at_depot=False),
                                   Rules(require_truck_at_depot=False, require_driver=False),
                                   Rules.murray_chu("mc"), Rules.murray_chu("fm"), Rules.murray_chu("po")],
                         ids=lambda r: f"{r.name}-depot{int(r.require_truck_at_depot)}-driver{int(r.require_driver)}")
@pytest.mark.parametrize("k", [1, 3])
def test_rule_variants(rules, k):
    problem = build(9, k, "mfstsp-nonlinear", seed=7 + k, rules=rules)
    check(problem, solve(problem, stop=MaxIterations(40), seed=1))


def test_drones_shorten_the_truck_only_tour():
    """With 3 drones and short hops, some customers go by drone and the makespan drops below the truck-only one."""
    problem = build(10, 3, "unlimited", seed=3, side_m=4000.0, heavy_share=0.0)
    result = solve(problem, stop=MaxIterations(60), seed=0)
    check(problem, result)
    truck_only = evaluate(problem.with_uavs(()), type(result.solution)(
        tuple([0] + sorted(problem.customers, key=lambda j: result.solution.truck_route.index(j)
                           if j in result.solution.truck_route else 0) + [problem.end_depot])))
    assert result.solution.sorties
    assert result.objective_s < truck_only.makespan_s


def test_deterministic_for_a_seed():
    problem = build(10, 2, "mfstsp-nonlinear", seed=11)
    a = solve(problem, stop=MaxIterations(50), seed=5)
    b = solve(problem, stop=MaxIterations(50), seed=5)
    assert a.solution == b.solution and a.objective_s == b.objective_s
    assert a.statistics.iterations == b.statistics.iterations == 50


def test_statistics_and_progress():
    problem = build(10, 2, "mfstsp-linear", seed=12)
    seen = []
    result = solve(problem, stop=MaxIterations(80) | NoImprovement(40), seed=0, progress=seen.append)
    stats = result.statistics
    assert 0 < stats.iterations <= 80
    assert stats.evaluations > stats.iterations
    trace = [obj for _, obj in stats.objective_trace]
    assert trace == sorted(trace, reverse=True)
    assert trace[-1] == pytest.approx(result.objective_s, abs=1e-6) or result.objective_s < trace[-1]
    assert [p.best_s for p in seen] == sorted((p.best_s for p in seen), reverse=True)
    assert 0 <= stats.time_to_best_s <= result.runtime_s


def test_initial_solution_is_never_made_worse():
    problem = build(9, 2, "mfstsp-nonlinear", seed=13)
    first = solve(problem, stop=MaxIterations(30), seed=0)
    again = solve(problem, stop=MaxIterations(10), seed=1, initial=first.solution)
    check(problem, again)
    assert again.objective_s <= first.objective_s + 1e-6


def test_initial_solution_with_missing_customers_is_completed():
    problem = build(8, 1, "mfstsp-nonlinear", seed=14)
    from truckdrone.routing.solution import Solution
    partial = Solution((0, 1, 2, 3, problem.end_depot))
    result = solve(problem, stop=MaxIterations(5), seed=0, initial=partial)
    check(problem, result)


def test_time_limit_is_respected():
    problem = build(12, 2, "mfstsp-nonlinear", seed=15)
    result = solve(problem, stop=MaxRuntime(0.5), seed=0)
    check(problem, result)
    assert result.runtime_s < 0.5 + 5.0       # construction and the final evaluation come on top


def test_bad_stop_is_an_input_error():
    problem = build(6, 1, "mfstsp-nonlinear", seed=16)
    with pytest.raises(InputError, match="stop"):
        solve(problem, stop=10)


class _ClockRunsOut(StoppingCriterion):
    """Time left for the first ``n`` questions, then none.  It never stops a search by itself before
    1 000 iterations, so a search that does not watch the clock ends there and fails the test."""

    def __init__(self, n: int):
        self.n, self.asked, self.iterations = n, 0, 0

    def __call__(self, best: float) -> bool:
        self.iterations += 1
        return self.iterations > 1000

    def remaining_s(self) -> float:
        self.asked += 1
        return 10.0 if self.asked <= self.n else 0.0


@pytest.mark.parametrize("n", [40, 200])
def test_a_repair_ends_when_the_clock_runs_out_and_keeps_the_best_plan(n):
    """The clock is asked before every reinsertion: a repair cut short is dropped, the best plan returned."""
    from truckdrone.routing.fstsp.search import SearchParameters

    problem = build(12, 2, "mfstsp-nonlinear", seed=15)
    stop = _ClockRunsOut(n)
    result = solve(problem, stop=stop, seed=0, params=SearchParameters(relaxation_time_s=0.0))
    check(problem, result)
    assert stop.asked > n and stop.iterations < 1000
