"""Round trips: a sortie recovered at the stop it left while the truck waits (Rules.allow_return_to_launch)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from truckdrone.instances import agatz
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.problem import Rules, Uav
from truckdrone.routing.solution import Solution, Sortie

# depot (0, 0), customer 1 at (100, 0), customer 2 at (100, 30), customer 3 at (0, 40); truck 1 s/m, drone 0.5 s/m
XY = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 30.0], [0.0, 40.0]])


def _problem(launch_s=0.0, recovery_s=0.0, rules=None):
    problem = agatz.to_problem(agatz.AgatzInstance("rt", 1.0, 0.5, XY, ("depot", "loc1", "loc2", "loc3")))
    dtype = replace(problem.uavs[0].type, launch_time_s=launch_s, recovery_time_s=recovery_s)
    problem = problem.with_uavs([Uav(1, dtype)])
    return problem if rules is None else problem.with_rules(rules)


LOOP = Solution((0, 1, 3, 4), (Sortie(1, 1, (2,), 1),))


def test_tspd_rules():
    rules = Rules.tspd()
    assert rules.allow_return_to_launch and rules.allow_depot_round_trip and rules.require_truck_at_depot


def test_round_trip_refused_without_the_rule():
    ev = evaluate(_problem(rules=Rules()), LOOP)
    assert not ev.feasible
    assert any("returns to its launch node 1" in v for v in ev.violations)


def test_truck_waits_for_the_round_trip():
    ev = evaluate(_problem(), LOOP)
    tour = 100.0 + math.hypot(100, 40) + 40.0
    assert ev.feasible, ev.violations
    assert ev.makespan_s == pytest.approx(tour + 0.5 * 2 * 30.0)
    (timing,) = ev.schedule.sorties
    assert timing.takeoff_s == pytest.approx(100.0) and timing.touchdown_s == pytest.approx(130.0)
    assert timing.hover_s == 0.0
    assert [o.op for o in ev.schedule.operations if o.node == 1] == ["S", "W1"]


def test_round_trip_takes_launch_and_recovery_times():
    ev = evaluate(_problem(launch_s=7.0, recovery_s=11.0), LOOP)
    tour = 100.0 + math.hypot(100, 40) + 40.0
    assert ev.makespan_s == pytest.approx(tour + 7.0 + 30.0 + 11.0)
    (timing,) = ev.schedule.sorties
    assert timing.takeoff_s == pytest.approx(107.0)


def test_round_trips_sit_between_recovery_and_launch_at_a_stop():
    """Drone 0→3→1, recovered at 1, then a round trip 1→2→1 before the truck drives back."""
    plan = Solution((0, 1, 4), (Sortie(1, 0, (3,), 1), Sortie(1, 1, (2,), 1)))
    ev = evaluate(_problem(), plan)
    first = max(100.0, 0.5 * (40.0 + math.hypot(100, 40)))
    assert ev.feasible, ev.violations
    assert ev.makespan_s == pytest.approx(first + 30.0 + 100.0)


def test_round_trip_while_the_drone_is_away_is_refused():
    plan = Solution((0, 1, 3, 4), (Sortie(1, 0, (2,), 3), Sortie(1, 1, (2,), 1)))
    ev = evaluate(_problem(), plan)
    assert not ev.feasible
    assert any("round trip from node 1 while it is on the sortie launched at 0" in v for v in ev.violations)


def test_two_drones_loop_in_parallel():
    problem = _problem()
    problem = problem.with_uavs([Uav(1, problem.uavs[0].type), Uav(2, problem.uavs[0].type)])
    plan = Solution((0, 1, 4), (Sortie(1, 1, (2,), 1), Sortie(2, 0, (3,), 0)))
    ev = evaluate(problem, plan)
    assert ev.feasible, ev.violations
    assert ev.makespan_s == pytest.approx(40.0 + 100.0 + 30.0 + 100.0)


def test_two_drones_round_trips_at_one_stop_overlap():
    problem = _problem()
    problem = problem.with_uavs([Uav(1, problem.uavs[0].type), Uav(2, problem.uavs[0].type)])
    plan = Solution((0, 1, 4), (Sortie(1, 1, (2,), 1), Sortie(2, 1, (3,), 1)))
    ev = evaluate(problem, plan)
    both = max(0.5 * 2 * 30.0, 0.5 * 2 * math.hypot(100, 40))
    assert ev.feasible, ev.violations
    assert ev.makespan_s == pytest.approx(100.0 + both + 100.0)


def test_round_trips_cannot_go_to_murray_and_raj_files(tmp_path):
    from truckdrone.energy.errors import InputError
    from truckdrone.instances.mfstsp_solution import write_solution

    problem = _problem()
    with pytest.raises(InputError, match="round trips"):
        write_solution(tmp_path / "tbl_solutions.csv", problem, LOOP, evaluate(problem, LOOP))
    assert not (tmp_path / "tbl_solutions.csv").exists()
