"""On small problems the FSTSP/mFSTSP heuristic reaches the exact optimum.

The optimum of each problem is proved here by :func:`routing.fstsp.exact.solve_exact`;
the heuristic runs for a fixed number of iterations (:class:`routing.stop.MaxIterations`)
with seed 0, so that its result does not depend on the machine's speed.  Also
tested: the pieces of the search that the Murray & Chu instances showed to
be needed: sortie options with long waits where the rules do not charge
waiting, shifting a drone's meeting stop, the plan driven backwards, a busy
drone's sortie split for a second customer, and switching a customer between
truck and drone with a new tour.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

from tests.conftest import DATA, shared_path
from truckdrone.instances import murray_chu
from truckdrone.instances.generate import generate
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp import solve
from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.exact import solve_exact
from truckdrone.routing.fstsp.insertion import Inserter
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.route_moves import mirror, switch_and_retour
from truckdrone.routing.fstsp.sortie_moves import meeting_moves, shift_meetings, split_insert
from truckdrone.routing.fstsp.timing import compute
from truckdrone.routing.problem import Rules
from truckdrone.routing.stop import MaxIterations

ITERATIONS = 400
TOL_S = 1e-6
MC_INSTANCE = "20140810T123437v1"


def _rules(name: str) -> Rules:
    return Rules() if name == "mfstsp" else Rules.murray_chu(name)


def _optimum(problem) -> float:
    # one CP-SAT worker: a deterministic proof (a portfolio may end on a model optimum whose re-timed
    # plan is not within the rounding of the bound, and then reports "feasible")
    exact = solve_exact(problem, 120.0, workers=1)
    assert exact.status == "optimal"
    return exact.objective_s


def _reaches_optimum(problem, iterations: int = ITERATIONS) -> None:
    optimum = _optimum(problem)
    result = solve(problem, MaxIterations(iterations), seed=0)
    assert result.evaluation.feasible, result.evaluation.violations
    assert evaluate(problem, result.solution).makespan_s == pytest.approx(result.objective_s, abs=TOL_S)
    assert result.objective_s <= optimum + TOL_S, (result.objective_s, optimum)


@pytest.mark.parametrize("n, drones, rules, seed, layout", [
    (6, 1, "mfstsp", 0, "uniform"),
    (7, 1, "mfstsp", 5, "clustered"),
    (6, 2, "mfstsp", 3, "uniform"),
    (7, 2, "mfstsp", 4, "clustered"),
    (6, 3, "mfstsp", 7, "clustered"),
    (7, 1, "fm", 6, "uniform"),
    (6, 2, "po", 3, "clustered"),
])
def test_generated_problem(n, drones, rules, seed, layout):
    _reaches_optimum(generate(n, seed=seed, layout=layout, n_drones=drones, rules=_rules(rules)))


@pytest.mark.parametrize("reading", ["mc", "fm", "po"])
@pytest.mark.parametrize("endurance_min", [20, 40])
def test_bundled_murray_chu_tiny(reading, endurance_min):
    _reaches_optimum(murray_chu.read_problem(DATA / "murray_chu_tiny", endurance_min, reading))


@pytest.mark.parametrize("reading", ["mc", "fm", "po"])
def test_shared_murray_chu_instance(reading):
    """Murray & Chu's 37v1, 20 min: the optimum of reference_optima.csv (56.468259 min under every reading)."""
    root = shared_path("data", "murray_chu_fstsp")
    with open(root / "reference_optima.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh)
                if r["instance"] == MC_INSTANCE and r["endurance_min"] == "20" and r["rules"] == reading.upper()]
    assert len(rows) == 1
    optimum = 60.0 * float(rows[0]["objective_min"])
    problem = murray_chu.read_problem(root / MC_INSTANCE, 20, reading)
    result = solve(problem, MaxIterations(ITERATIONS), seed=0)
    assert result.evaluation.feasible, result.evaluation.violations
    assert result.objective_s <= optimum + 1e-3, (result.objective_s, optimum)


@pytest.mark.parametrize("reading", ["mc", "fm", "po"])
def test_long_waits_are_options_where_the_rules_do_not_charge_them(reading):
    """Murray & Chu's window charges flight and recovery only; Ponza's charges no waiting after a depot launch."""
    problem = generate(7, seed=2, n_drones=1, rules=Rules.murray_chu(reading))
    data = Data(problem)
    inserter = Inserter(data)
    dd = data.drones[0]
    j = int(np.nonzero(data.drone_ok)[0][0])
    route = [0] + [n for n in range(1, data.c1) if n != j] + [data.c1]
    plan = Plan(route, [])
    timing = compute(data, plan.route, plan.sorties)
    offered = {p for _, kind, p in inserter.options(plan, timing, j) if kind == "drone"}
    pos = {n: x for x, n in enumerate(route)}
    allowed = {(dd.id, i, j, k) for i in route for k in route
               if pos[i] < pos[k] and dd.candidate[i, j, k]
               and (reading != "po" or i == 0)}
    assert allowed, "the test problem should allow some sortie"
    assert allowed <= offered
    # the waits are real: some offered sortie recovers long after its endurance window has passed
    assert any(timing.arrival[pos[k]] - timing.departure[pos[i]] > dd.end[i, j, k] for _, i, _, k in allowed)


def test_shift_meetings_moves_two_sorties_at_once():
    """On Murray & Chu's 37v6 (Ponza's rules, 40 min), meeting at 8 instead of 6 gives the optimum 45.601525 min."""
    folder = shared_path("data", "murray_chu_fstsp", "20140810T123437v6")
    problem = murray_chu.read_problem(folder, 40, "po")
    data = Data(problem)
    plan = Plan([0, 10, 9, 2, 4, 8, 6, 5, 7, 11], [(1, 0, 3, 6), (1, 6, 1, 11)])
    timing = compute(data, plan.route, plan.sorties)
    moves = meeting_moves(data, plan)
    assert all(a_new[3] == b_new[1] and a_new[2] == a[2] and b_new[2] == b[2] for _, a, b, a_new, b_new in moves)
    # recovering at 8 (before 6 on the route) alone does not help; relaunching at 8 alone is no plan
    alone = compute(data, plan.route, [(1, 0, 3, 8), (1, 6, 1, 11)])
    assert alone.makespan >= timing.makespan - TOL_S
    new, t = shift_meetings(data, plan, timing)
    assert sorted(new.sorties) == [(1, 0, 3, 8), (1, 8, 1, 11)]
    assert t.makespan == pytest.approx(60 * 45.601525, abs=0.01)
    assert evaluate(problem, new.to_solution()).makespan_s == pytest.approx(t.makespan, abs=TOL_S)


def test_switch_and_retour_takes_a_customer_off_the_truck_with_a_new_tour():
    """On Murray & Chu's 37v5 (mc, 20 min), customer 9 pays off on the drone only with a new truck tour."""
    folder = shared_path("data", "murray_chu_fstsp", "20140810T123437v5")
    problem = murray_chu.read_problem(folder, 20, "mc")
    data = Data(problem)
    inserter = Inserter(data)
    plan = Plan([0, 8, 4, 2, 9, 10, 1, 7, 5, 6, 11], [(1, 0, 3, 1)])
    timing = compute(data, plan.route, plan.sorties)
    same, t_same = switch_and_retour(data, inserter, plan, timing, [])
    assert same is plan and t_same is timing
    late, t_late = switch_and_retour(data, inserter, plan, timing, [9], out=lambda: True)   # no time left
    assert late is plan and t_late is timing
    new, t = switch_and_retour(data, inserter, plan, timing, [9])
    assert 9 not in new.route
    assert t.makespan < timing.makespan - 1.0
    check = evaluate(problem, new.to_solution())
    assert check.feasible and check.makespan_s == pytest.approx(t.makespan, abs=TOL_S)


def test_mirror_drives_the_plan_backwards():
    """On Murray & Chu's 37v5 (mc, 40 min) the backward plan is the optimum 44.835347 min."""
    folder = shared_path("data", "murray_chu_fstsp", "20140810T123437v5")
    problem = murray_chu.read_problem(folder, 40, "mc")
    data = Data(problem)
    inserter = Inserter(data)
    plan = Plan([0, 10, 9, 2, 4, 8, 6, 5, 7, 11], [(1, 0, 3, 4), (1, 4, 1, 11)])
    timing = compute(data, plan.route, plan.sorties)
    back, t = mirror(data, inserter, plan)
    assert back.route == [0, 7, 5, 6, 8, 4, 2, 9, 10, 11]
    assert sorted(back.sorties) == [(1, 0, 1, 4), (1, 4, 3, 11)]
    assert t.makespan == pytest.approx(60 * 44.835347, abs=0.01) and t.makespan < timing.makespan - 1.0
    again, t_again = mirror(data, inserter, back)
    assert again.key() == plan.key() and t_again.makespan == pytest.approx(timing.makespan, abs=TOL_S)


def test_split_insert_gives_a_busy_drone_a_second_customer():
    """On Murray & Chu's 37v7 (mc, 40 min): customer 1 after 3 on the one drone, meeting at 7, is the optimum."""
    folder = shared_path("data", "murray_chu_fstsp", "20140810T123437v7")
    problem = murray_chu.read_problem(folder, 40, "mc")
    data = Data(problem)
    inserter = Inserter(data)
    plan = Plan([0, 9, 2, 4, 8, 6, 5, 7, 10, 11], [(1, 0, 3, 10)])
    timing = compute(data, plan.route, plan.sorties)
    greedy, t_greedy = inserter.insert(plan, timing, 1)
    assert 1 in greedy.route          # the drone is busy from 0 to 10: the best timed place is on the truck
    split, t = split_insert(data, plan, timing, 1)
    assert sorted(split.sorties) == [(1, 0, 3, 7), (1, 7, 1, 11)]
    assert t.makespan == pytest.approx(60 * 46.620594, abs=0.01) and t.makespan < t_greedy.makespan - 1.0
    check = evaluate(problem, split.to_solution())
    assert check.feasible and check.makespan_s == pytest.approx(t.makespan, abs=TOL_S)
