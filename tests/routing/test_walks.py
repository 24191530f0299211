"""Truck routes that reach a node twice: expansion, the evaluator, and what refuses them."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from tests.conftest import shared_path
from truckdrone.energy.errors import InputError
from truckdrone.instances import agatz, mfstsp_solution
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp.exact import solve_exact
from truckdrone.routing.solve import solve
from truckdrone.routing.stop import MaxRuntime
from truckdrone.routing.walks import expand, revisited

NAME = "doublecenter-35-n8"   # published optimum 0 → 5 → 6 → 5 → 0, then a round trip from the depot


@pytest.fixture(scope="module")
def walk():
    folder = shared_path("data", "agatz_tspd", "doublecenter")
    inst = agatz.read_instance(folder / f"{NAME}.txt")
    record = agatz.read_solution(folder / "solutions" / f"{NAME}-DP.txt", inst.n_nodes)
    return agatz.to_problem(inst), record.solution, record.total_cost_s


def test_expansion_copies_each_later_visit(walk):
    problem, plan, _ = walk
    ex = expand(problem, plan)
    c = problem.n_customers
    assert ex.solution.truck_route == (0, 5, 6, c + 1, c + 2)        # the second visit of 5 is copy c + 1
    assert [ex.node(n) for n in ex.solution.truck_route] == [0, 5, 6, 5, problem.end_depot]
    assert ex.is_copy(c + 1) and not ex.is_copy(c) and not ex.is_copy(c + 2)
    copy = c + 1
    assert ex.problem.parcel_kg[copy] == 0 and not ex.problem.drone_eligible[copy]
    assert ex.problem.truck_service_s[copy] == 0
    assert np.array_equal(ex.problem.truck_time_s[copy], ex.problem.truck_time_s[5])
    assert sorted(ex.sorties.values(), key=plan.sorties.index) == list(plan.sorties)


def test_the_schedule_names_the_given_nodes(walk):
    problem, plan, published = walk
    ev = evaluate(problem, plan)
    assert ev.feasible and ev.makespan_s == pytest.approx(published, rel=1e-12)
    assert [n for n, _, _ in ev.schedule.visits] == list(plan.truck_route)
    served = [o.node for o in ev.schedule.operations if o.op == "S"]
    assert sorted(served) == sorted(set(plan.truck_customers(problem.end_depot)))   # once each
    assert {t.sortie for t in ev.schedule.sorties} == set(plan.sorties)
    rows = ev.schedule.to_dataframe()
    travel = rows[rows["activity"] == "travel"]
    assert list(zip(travel["from_node"], travel["to_node"])) == list(zip(plan.truck_route, plan.truck_route[1:]))


def test_a_walk_is_no_warm_start_for_the_heuristic_but_is_for_the_exact_solver(walk):
    problem, plan, published = walk
    with pytest.raises(InputError, match="reaches node 5 twice"):
        solve(problem, stop=MaxRuntime(1), initial=plan)
    result = solve_exact(problem, time_limit_s=10, warm_start=plan)
    assert result.status == "optimal" and result.objective_s == pytest.approx(published, rel=1e-9)
    assert revisited(result.solution)


def test_murray_and_raj_files_cannot_hold_a_walk(walk, tmp_path):
    problem, plan, _ = walk
    with pytest.raises(InputError, match="reaches node 5 twice"):
        mfstsp_solution.write_solution(tmp_path / "plan.csv", problem, plan, evaluate(problem, plan))
    assert not (tmp_path / "plan.csv").exists()


@pytest.mark.parametrize("change, message", [
    (lambda p, c1: replace(p, truck_route=p.truck_route[:-1]), "must start at depot 0 and end at end depot"),
    (lambda p, c1: replace(p, truck_route=(0, 5, c1, 6, 5, 0, c1)), "must start at depot 0 and end at end depot"),
    (lambda p, c1: replace(p, sorties=p.sorties + p.sorties[-1:]), "customer 7 is served 2 times"),
    (lambda p, c1: replace(p, sorties=(replace(p.sorties[0], recovery_visit=-1), *p.sorties[1:])),
     "recovery_visit -1"),
])
def test_broken_walks_are_violations(walk, change, message):
    problem, plan, _ = walk
    ev = evaluate(problem, change(plan, problem.end_depot))
    assert not ev.feasible and any(message in v for v in ev.violations), ev.violations
