"""The evaluator on hand-checked cases, every rule flag, and sabotaged archived solutions."""

import math
from dataclasses import replace

import numpy as np
import pytest

from truckdrone.energy import Battery, Drone, get_model
from truckdrone.instances.mfstsp import read_problem
from truckdrone.instances.mfstsp_solution import read_solution
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav
from truckdrone.routing.solution import Solution, Sortie
from tests.conftest import shared_path


def tiny_problem(endurance_s=1000.0, rules=Rules()):
    """Depot 0, customers 1 and 2, end depot 3.

    Truck: 100 s between any two distinct nodes, service 30 s.  Drone: 50 s
    legs (all cruise), service 10 s, launch 60 s, recovery 30 s, fixed time.
    """
    n = 4
    tau = np.full((n, n), 100.0)
    np.fill_diagonal(tau, 0.0)
    tau[0, 3] = tau[3, 0] = 0.0
    cruise = np.full((n, n), 50.0)
    np.fill_diagonal(cruise, 0.0)
    zeros = np.zeros((n, n))
    drone = Drone(name="test")
    dtype = DroneType("t", get_model("fixed-time", drone, endurance_s=endurance_s), Battery(capacity_j=1.0),
                      capacity_kg=5.0, launch_time_s=60.0, recovery_time_s=30.0, service_time_s=10.0,
                      takeoff_s=zeros, cruise_s=cruise, landing_s=zeros, distance_m=cruise * 10)
    return Problem("tiny", tau, np.array([0, 1.0, 1.0, 0]), np.array([0, 30.0, 30.0, 0]),
                   np.array([False, True, True, False]), (Uav(1, dtype),), rules)


# Route 0 -> 1 -> 3, drone 1 launched at the depot serves 2 and is recovered at 1.
# Launch [0, 60], take-off 60, drone at 1 after 50 + 10 + 50 = 170; truck at 1 at 160.
SOLUTION = Solution((0, 1, 3), (Sortie(1, 0, (2,), 1),))


def test_serialised_driver_best_order():
    """S [160, 190] then R [190, 220]: truck at 3 at 320 (the order R, S would give 330)."""
    ev = evaluate(tiny_problem(), SOLUTION)
    assert ev.feasible
    assert ev.makespan_s == pytest.approx(320.0)
    assert ev.operation_order[1] == ("S", "R1")
    assert ev.schedule.sorties[0].hover_s == pytest.approx(20.0)


def test_given_order_is_respected():
    ev = evaluate(tiny_problem(), replace(SOLUTION, operation_order={1: ("R1", "S")}))
    assert ev.makespan_s == pytest.approx(330.0)


def test_require_driver_false_parallel_service():
    """S [160, 190] in parallel with R [170, 200]: departure 200, back at 300."""
    ev = evaluate(tiny_problem(rules=Rules(require_driver=False)), SOLUTION)
    assert ev.makespan_s == pytest.approx(300.0)


def test_require_truck_at_depot_false():
    """The truck leaves at 0 (arrives at 1 at 100); drone ready at 170; S [100, 130], R [170, 200]: back at 300."""
    ev = evaluate(tiny_problem(rules=Rules(require_truck_at_depot=False)), SOLUTION)
    assert ev.makespan_s == pytest.approx(300.0)


def test_makespan_without_truck_at_depot_is_truck_return():
    """A drone landing at the end depot after the truck does not count when requireTruckAtDepot is False."""
    sol = Solution((0, 1, 3), (Sortie(1, 1, (2,), 3),))
    # Truck: S [100, 130], L [130, 190], departs 190, back at 290; drone lands at 190 + 110 = 300.
    ev = evaluate(tiny_problem(rules=Rules(require_truck_at_depot=False)), sol)
    assert ev.feasible and ev.makespan_s == pytest.approx(290.0)
    # With the truck at the depot: L [100, 160], S [160, 190], back at 290; the drone (take-off 160)
    # lands at 270 and is recovered after the truck's arrival, [290, 320].
    ev = evaluate(tiny_problem(), sol)
    assert ev.makespan_s == pytest.approx(320.0)
    assert ev.operation_order[1] == ("L1", "S")


def test_endurance_changes_best_order():
    """With End = 120 s, S-then-R makes the drone hover 20 s (130 s > 120 s); R-then-S is the only feasible order."""
    ev = evaluate(tiny_problem(endurance_s=120.0), SOLUTION)
    assert ev.feasible
    assert ev.operation_order[1] == ("R1", "S")
    assert ev.makespan_s == pytest.approx(330.0)


def test_endurance_violation_reported():
    ev = evaluate(tiny_problem(endurance_s=100.0), SOLUTION)   # flight alone is 110 s
    assert not ev.feasible
    assert any("endurance" in v for v in ev.violations)


def test_murray_chu_reading_ignores_waiting():
    """Murray & Chu's model charges only flight + recovery (110 + 30 s), never hovering."""
    problem = tiny_problem(endurance_s=140.0, rules=Rules.murray_chu("mc"))
    ev = evaluate(problem, replace(SOLUTION, operation_order={1: ("S", "R1")}))
    assert ev.feasible
    ev = evaluate(tiny_problem(endurance_s=139.0, rules=Rules.murray_chu("mc")), SOLUTION)
    assert not ev.feasible


def test_schedule_satisfies_every_constraint():
    ev = evaluate(tiny_problem(), SOLUTION)
    sch = ev.schedule
    t = sch.sorties[0]
    assert t.touchdown_s >= t.takeoff_s + 110.0 - 1e-9
    ops = sorted(sch.operations, key=lambda o: o.start_s)
    at1 = [o for o in ops if o.node == 1]
    assert all(b.start_s >= a.end_s - 1e-9 for a, b in zip(at1, at1[1:]))
    assert sch.arrival_s[3] >= sch.departure_s[1] + 100.0 - 1e-9


# --- sabotaged archived solutions (problem 20170608T121355407419, 101, 1 UAV, IP) -------------------------

@pytest.fixture(scope="module")
def archived():
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    sf = read_solution(folder / "tbl_solutions_101_1_IP.csv")
    return read_problem(folder, 101, 1), sf.solution.without_order()


def _replace_sortie(solution, index, **changes):
    sorties = list(solution.sorties)
    sorties[index] = replace(sorties[index], **changes)
    return replace(solution, sorties=tuple(sorties))


def test_archived_is_feasible(archived):
    problem, solution = archived
    ev = evaluate(problem, solution)
    assert ev.feasible and ev.makespan_s == pytest.approx(3408.714787, abs=1e-5)


def test_shifted_recovery_exceeds_energy(archived):
    """Recovering the 7→5 sortie at 4 instead of 8: the 5→4 leg alone needs more energy than the battery has."""
    problem, solution = archived
    i = next(k for k, s in enumerate(solution.sorties) if s.customers == (5,))
    ev = evaluate(problem, _replace_sortie(solution, i, recovery=4))
    assert not ev.feasible
    assert any("7→5→4): energy" in v for v in ev.violations)


def test_hover_breaks_endurance(archived):
    """A truck detour 7→4→8 keeps the 7→5→8 flight but makes the drone hover past its 533.9-s window."""
    problem, solution = archived
    route = (0, 1, 7, 4, 8, 2, 3, 9)
    ev = evaluate(problem, replace(solution, truck_route=route))
    assert not ev.feasible
    assert any("endurance" in v for v in ev.violations)


def test_dropped_customer(archived):
    problem, solution = archived
    sol = replace(solution, sorties=tuple(s for s in solution.sorties if s.customers != (5,)))
    ev = evaluate(problem, sol)
    assert not ev.feasible and "customer 5 is never served" in ev.violations


def test_served_twice(archived):
    problem, solution = archived
    sol = replace(solution, truck_route=solution.truck_route[:-1] + (5, solution.truck_route[-1]))
    ev = evaluate(problem, sol)
    assert "customer 5 is served 2 times" in ev.violations


def test_launch_after_recovery(archived):
    problem, solution = archived
    i = next(k for k, s in enumerate(solution.sorties) if s.customers == (5,))
    ev = evaluate(problem, _replace_sortie(solution, i, launch=8, recovery=7))
    assert not ev.feasible and ev.schedule is None
    assert any("recovered at or before its launch" in v for v in ev.violations)


def test_parcel_over_capacity(archived):
    problem, solution = archived
    heavy = problem.parcel_kg.copy()
    heavy[5] = 10 * 0.453592
    ev = evaluate(replace(problem, parcel_kg=heavy), solution)
    assert not ev.feasible
    assert any("exceed the drone's capacity" in v for v in ev.violations)


def test_unknown_drone(archived):
    problem, solution = archived
    ev = evaluate(problem, _replace_sortie(solution, 0, drone=9))
    assert not ev.feasible and any("no drone 9" in v for v in ev.violations)


def test_order_search_matches_archive(archived):
    """Without the archived orders the search finds the same makespan (it cannot be worse than the optimum)."""
    problem, solution = archived
    assert evaluate(problem, solution).makespan_s <= 3408.714787 + 1e-5
