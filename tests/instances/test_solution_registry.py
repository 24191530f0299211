"""read_solution / write_solution: every plan a solver returns can be written, read back and re-evaluated."""

from __future__ import annotations

import numpy as np
import pytest

import truckdrone as td
from truckdrone.instances import examples_path


def drones_only() -> td.Problem:
    rng = np.random.default_rng(2)
    m = td.Model()
    m.add_depot(0, 0)
    for x, y in rng.uniform(-2000, 2000, (6, 2)):
        m.add_customer(x, y, parcel_kg=0.6)
    m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=2, mode="based", turnaround_s=30)
    return m.data()


def test_a_multitrip_plan_round_trips_through_json(tmp_path):
    problem = drones_only()
    result = td.solve(problem, stop=td.MaxRuntime(10), method="exact")
    path = td.write_solution(tmp_path / "plan.json", problem, result.solution, result.evaluation)
    record = td.read_solution(path, problem)
    assert record.solution.trips == result.solution.trips
    assert record.objective_s == pytest.approx(result.objective_s)
    again = td.evaluate(problem, record.solution)
    assert again.feasible and again.makespan_s == pytest.approx(result.objective_s)


def test_a_trip_naming_an_unknown_drone_is_refused(tmp_path):
    problem = drones_only()
    path = tmp_path / "bad.json"
    path.write_text('{"format": "truckdrone-solution", "version": 1, '
                    '"trips": [{"drone": 7, "customers": [1], "start_s": 0}]}')
    with pytest.raises(td.FormatError, match=r"trips\[0\].drone.*drone 7 is not in problem"):
        td.read_solution(path, problem)


def test_a_truck_plan_writes_as_murray_raj_csv(tmp_path):
    problem = td.read_problem(examples_path("small-8"))
    result = td.solve(problem, stop=td.MaxIterations(100), seed=0)
    path = td.write_solution(tmp_path / "tbl_solutions_101_1_Heuristic.csv", problem, result.solution)
    record = td.read_solution(path, problem)
    assert td.evaluate(problem, record.solution).makespan_s == pytest.approx(result.objective_s, abs=1e-3)
