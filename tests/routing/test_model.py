"""The problem builder: a few lines give the same problem the readers give."""

from __future__ import annotations

import math

import numpy as np
import pytest

import truckdrone as td
from truckdrone.routing.legs import distance_m


def test_fifteen_customers_in_a_few_lines():
    rng = np.random.default_rng(7)
    m = td.Model()
    m.add_depot(0, 0)
    for x, y, kg in zip(*rng.uniform(-4000, 4000, (2, 15)), rng.uniform(0.1, 2.5, 15)):
        m.add_customer(x, y, parcel_kg=kg, truck_service_s=30)
    m.add_truck(speed_m_s=10)
    m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=2, launch_time_s=60, recovery_time_s=30)
    result = m.solve(stop=td.MaxIterations(300), seed=1)
    assert result.evaluation.feasible
    problem = m.data()
    assert problem.kind == "mfstsp" and problem.n_customers == 15 and len(problem.carried) == 2
    pts = problem.coordinates[:-1]
    assert problem.truck_time_s[0, 5] == pytest.approx(distance_m(pts)[0, 5] / 10)
    assert np.array_equal(problem.truck_time_s[-1], problem.truck_time_s[0])          # the end depot copy
    drone = problem.uavs[0].type
    assert drone.capacity_kg == pytest.approx(td.preset("matternet-m2").drone.max_payload_kg)
    heavy = [c for c in problem.customers if problem.parcel_kg[c] > drone.capacity_kg]
    assert all(c not in result.solution.drone_customers for c in heavy)


def test_the_same_seed_and_iterations_give_the_same_plan():
    def plan():
        m = td.Model()
        m.add_depot(0, 0)
        for k in range(6):
            m.add_customer(1000 * math.cos(k), 1000 * math.sin(k), parcel_kg=0.5)
        m.add_truck(speed_m_s=8, metric="manhattan")
        m.add_drone_type("matternet-m2", energy="linear" if "linear" in td.model_names() else "mfstsp-linear")
        return m.solve(stop=td.MaxIterations(100), seed=3).solution
    assert plan() == plan()


def test_time_windows_and_based_drones():
    m = td.Model()
    m.add_depot(0, 0)
    m.add_customer(500, 0, parcel_kg=0.5, ready_s=300, due_s=900)
    m.add_customer(0, 700, parcel_kg=0.5)
    m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=1, mode="based", service_time_s=20)
    problem = m.data()
    assert problem.kind == "multitrip" and problem.has_time_windows
    result = td.solve(problem, stop=td.MaxRuntime(10), method="exact")
    assert result.status == "optimal"
    first = next(t for t in result.evaluation.trips if 1 in t.customers)
    assert first.end_s >= 300


@pytest.mark.parametrize("call, message", [
    (lambda m: m.add_customer(1, "a"), "customer 1 y: expected a finite number"),
    (lambda m: m.add_customer(1, 2, parcel_kg=-1), "customer 1 parcel_kg: expected a non-negative number"),
    (lambda m: m.add_truck(), "give speed_m_s or times_s"),
    (lambda m: m.add_truck(speed_m_s=0), "truck speed_m_s: expected a positive number"),
    (lambda m: m.add_drone_type("matternet-m2", count=0), r"count must be an integer in 1\.\.10000"),
    (lambda m: m.add_drone_type("matternet-m2", count=10**9), r"count must be an integer in 1\.\.10000, got 1000000000"),
    (lambda m: m.add_drone_type("matternet-m2", mode="towed"), "mode must be 'carried' or 'based'"),
    (lambda m: m.add_drone_type("no-such-drone"), "no-such-drone"),
    (lambda m: m.add_depot(1, 1), "has a depot already"),
])
def test_bad_calls_name_what_is_wrong(call, message):
    m = td.Model()
    m.add_depot(0, 0)
    with pytest.raises(td.InputError, match=message):
        call(m)


def test_incomplete_models_are_refused():
    m = td.Model()
    with pytest.raises(td.InputError, match="no depot"):
        m.data()
    m.add_depot(0, 0)
    with pytest.raises(td.InputError, match="no customer"):
        m.data()
    m.add_customer(10, 10)
    with pytest.raises(td.InputError, match="no vehicle"):
        m.data()
    m.add_drone_type("matternet-m2")                 # carried, but no truck
    with pytest.raises(td.SpecError, match="carried drones need a truck"):
        m.data()


def test_drones_beyond_one_per_customer_stay_idle():
    """Each sortie serves a customer, so the search plans with at most one carried drone per customer
    of each type; the plan is judged on the whole fleet."""
    from truckdrone.routing.solve import without_idle_drones

    m = td.Model()
    m.add_depot(0, 0)
    for x, y in [(900, 400), (-700, 300), (200, -800)]:
        m.add_customer(x, y, parcel_kg=0.5)
    m.add_truck(speed_m_s=10)
    m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=50)
    problem = m.data()
    active = without_idle_drones(problem)
    assert [u.id for u in active.carried] == [u.id for u in problem.carried][:3]
    assert without_idle_drones(active) is active
    result = td.solve(problem, stop=td.MaxIterations(50), seed=0)
    assert result.evaluation.feasible and {s.drone for s in result.solution.sorties} <= {u.id for u in active.carried}
    assert result.evaluation == td.evaluate(problem, result.solution)
