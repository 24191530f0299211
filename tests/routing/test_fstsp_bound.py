"""The truck-work lower bound: below every optimum, below every archived plan, tight where drones never wait."""

import pytest

from truckdrone.instances.mfstsp import read_problem
from truckdrone.instances.mfstsp_solution import read_solution
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp.bound import held_times, truck_work_bound
from truckdrone.routing.fstsp.exact import solve_exact
from truckdrone.routing.problem import Rules
from tests.conftest import shared_path
from tests.fstsp_instances import random_problem


@pytest.mark.parametrize("rules", [Rules(), Rules(require_driver=False), Rules(require_truck_at_depot=False),
                                   Rules.murray_chu("po")], ids=["mfstsp", "no-driver", "no-truck-at-depot", "po"])
@pytest.mark.parametrize("seed", range(3))
def test_bound_never_exceeds_the_optimum(rules, seed):
    problem = random_problem(7, 2, seed=seed, rules=rules)
    exact = solve_exact(problem, time_limit_s=60)
    b = truck_work_bound(problem, time_limit_s=30)
    assert b.optimal
    # below the optimum (or, where the exact solver gives only a plan, below that plan)
    assert b.bound_s <= exact.objective_s + 1e-6
    if rules.require_driver and exact.status == "optimal":
        # the driver's own work (travel, deliveries, launches, recoveries) is most of the makespan
        assert b.bound_s > 0.5 * exact.objective_s


def test_held_time_is_launch_plus_recovery_when_the_driver_does_both():
    problem = random_problem(6, 1, seed=4)
    h, launch_ok, recovery_ok = held_times(problem)
    t = problem.uavs[0].type
    drone_customers = [j for j in range(1, problem.end_depot) if launch_ok[:, j].any()]
    assert drone_customers
    for j in drone_customers:
        assert h[j] == pytest.approx(t.launch_time_s + t.recovery_time_s)
        assert recovery_ok[:, j].any()
    no_driver = held_times(problem.with_rules(Rules(require_driver=False)))[0]
    assert all(no_driver[j] == 0.0 for j in drone_customers)


@pytest.fixture(scope="module")
def archive_25():
    root = shared_path("data", "mfstsp", "Problems")
    out = []
    for f in sorted(root.glob("*/tbl_solutions_*_Heuristic.csv")):
        sf = read_solution(f)
        out.append((f, sf))
    return out


def test_bound_is_below_every_archived_plan_of_25_customers_and_1_or_2_drones(archive_25):
    checked = 0
    bounds, gaps = {}, []
    for f, sf in archive_25:
        problem = read_problem(f.parent, sf.vehicle_file, sf.n_uavs, energy=sf.energy_model)
        if problem.n_customers != 25 or sf.n_uavs > 2:
            continue
        key = (f.parent, sf.vehicle_file, sf.n_uavs)
        if key not in bounds:
            # deterministic time: the same bound on any machine, however loaded
            bounds[key] = truck_work_bound(problem, time_limit_s=3, deterministic=True)
        ev = evaluate(problem, sf.solution)
        assert bounds[key].bound_s <= ev.makespan_s + 1e-6, f
        gaps.append((ev.makespan_s - bounds[key].bound_s) / ev.makespan_s)
        checked += 1
    assert checked >= 48
    # not a trivial bound: the closest archived plan is 2.2 % above it (1-2 drones; with 3-4 fast drones
    # some archived plans meet it), so a bound that lost the truck's work would fail here
    assert min(gaps) < 0.05
