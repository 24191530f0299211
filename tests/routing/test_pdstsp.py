"""A truck and based drones in parallel (PDSTSP): built, solved both ways, judged by the one evaluator."""

from __future__ import annotations

import numpy as np
import pytest

import truckdrone as td
from truckdrone.routing.views import based_part, truck_part


def build(seed: int, n: int = 8, truck: bool = True, based: int = 2, carried: int = 0) -> td.Model:
    rng = np.random.default_rng(seed)
    m = td.Model(name=f"pdstsp-{seed}")
    m.add_depot(0, 0)
    for x, y in rng.uniform(-3000, 3000, (n, 2)):
        m.add_customer(x, y, parcel_kg=float(rng.uniform(0.1, 2.0)), truck_service_s=30)
    if truck:
        m.add_truck(speed_m_s=8)
    if based:
        m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=based, mode="based", turnaround_s=60)
    if carried:
        m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=carried, launch_time_s=60,
                         recovery_time_s=30, service_time_s=60)
    return m


@pytest.mark.parametrize("seed", [0, 4, 5])
def test_heuristic_reaches_the_proven_optimum(seed):
    problem = build(seed).data()
    assert problem.kind == "pdstsp"
    exact = td.solve(problem, stop=td.MaxRuntime(60), method="exact")
    assert exact.status == "optimal"
    assert exact.bound_s <= exact.objective_s + 1e-9
    heuristic = td.solve(problem, stop=td.MaxRuntime(6), seed=1)
    for result in (exact, heuristic):
        again = td.evaluate(problem, result.solution)
        assert again.feasible, again.violations
        assert again.makespan_s == pytest.approx(result.objective_s, abs=1e-9)
        served = sorted(result.solution.truck_route[1:-1] + tuple(result.solution.trip_customers))
        assert served == list(problem.customers)
    assert exact.solution.trips and len(exact.solution.truck_route) > 2   # both vehicles work
    assert heuristic.objective_s == pytest.approx(exact.objective_s, rel=1e-6)


def test_without_based_drones_it_is_an_fstsp_and_without_a_truck_a_multitrip_problem():
    fstsp = build(0, based=0, carried=1).data()
    assert fstsp.kind == "fstsp" and not fstsp.based
    result = td.solve(fstsp, stop=td.MaxIterations(200), seed=0)
    assert result.evaluation.feasible and not result.solution.trips
    assert td.evaluate(fstsp, result.solution).makespan_s == pytest.approx(result.objective_s)

    drones_only = build(0, truck=False).data()
    assert drones_only.kind == "multitrip" and not drones_only.has_truck
    result = td.solve(drones_only, stop=td.MaxRuntime(30), method="exact")
    assert result.status == "optimal" and not result.solution.truck_route
    ev = td.evaluate(drones_only, result.solution)
    assert ev.feasible and ev.makespan_s == pytest.approx(result.objective_s)
    assert {t.drone for t in result.solution.trips} <= {u.id for u in drones_only.based}


def test_the_evaluator_sees_every_vehicle():
    problem = build(0).data()
    result = td.solve(problem, stop=td.MaxRuntime(30), method="exact")
    sol = result.solution
    trip = sol.trips[0]
    # a customer served twice: by its trip and by the truck
    twice = td.Solution(sol.truck_route[:-1] + (trip.customers[0], problem.end_depot), trips=sol.trips)
    assert any("served 2 times" in v for v in td.evaluate(problem, twice).violations)
    # a customer never served
    dropped = td.Solution(sol.truck_route, trips=sol.trips[1:])
    assert any("never served" in v for v in td.evaluate(problem, dropped).violations)
    # a trip of a drone that does not exist, and a trip given to a problem without based drones
    ghost = td.Solution(sol.truck_route, trips=sol.trips + (td.Trip(99, (1,), 0.0),))
    assert any("no based drone 99" in v for v in td.evaluate(problem, ghost).violations)
    # the makespan is when the last vehicle is back
    ev = td.evaluate(problem, sol)
    assert ev.makespan_s == pytest.approx(max(max(t.end_s for t in ev.trips), ev.schedule.makespan_s))


def test_parts_map_back_to_the_problem():
    problem = build(1, n=6).data()
    part = truck_part(problem, [2, 5])
    assert part.problem.n_customers == 2 and list(part.nodes) == [0, 2, 5, problem.end_depot]
    assert part.problem.truck_time_s[1, 2] == problem.truck_time_s[2, 5]
    drones = based_part(problem, [1, 3, 4])
    assert drones.problem.n_customers == 3 and drones.drone_ids == tuple(u.id for u in problem.based)
    assert drones.problem.fleet[0].time_s[1, 2] == problem.based[0].type.time_s[1, 3]


def test_a_truck_with_carried_and_based_drones_is_planned_by_the_heuristic():
    problem = build(2, n=7, carried=1).data()
    assert problem.kind == "pdstsp" and problem.carried and problem.based
    result = td.solve(problem, stop=td.MaxRuntime(4), seed=0)
    assert result.evaluation.feasible, result.evaluation.violations
    with pytest.raises(td.InputError, match="heuristic only"):
        td.solve(problem, stop=td.MaxRuntime(5), method="exact")
