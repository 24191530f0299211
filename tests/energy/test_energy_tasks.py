"""Task sequences, battery-aware speeds and task order: Baek et al. (2018) §5.2.

Set-up of docs/battery.md §4: the baek model on ar-drone-2, the paper's speed grid 1-11 m/s, the paper's
procedure (one table, the pack rested before each task, greedy speed per task) and the ``baek-2018-3s``
pack (CRM cell, r_scale 0.3, eta 0.9, 9.0 V cut-off, capacity 2.583 Ah calibrated so that energy summing
leaves 15 % after Table 3).

Not reproducible from the paper's stated parameters (docs/battery.md): the absolute SoC values (the stated
5 Ah pack is only ~40 % used by these tasks), the 7.81 % left by Set A's best order, the mirror order failing,
and the size of the ordering effect (the paper: > 7.8 points between best and worst; ours: ~0.1 point).
The tests check rankings and directions.
"""

import itertools

import numpy as np
import pytest

from truckdrone.energy import get_model, preset
from truckdrone.energy.errors import SpecError
from truckdrone.energy.lipo import LipoBattery, baek2018_pack
from truckdrone.energy.task_table import SocTable, task_profile
from truckdrone.energy.tasks import DeliveryTask, TaskPlanner, fly_profiles, heaviest_longest_first
from truckdrone.instances.tasks_csv import EXAMPLES, read_tasks_csv

SOC_GRID = np.linspace(0.0, 1.0, 201)


@pytest.fixture(scope="module")
def ar_drone():
    p = preset("ar-drone-2")
    return get_model("baek", p.drone, p.environment), p.battery


def planner(ar_drone, name, peukert=1.05, **kw):
    model, _ = ar_drone
    battery = LipoBattery(baek2018_pack(peukert_exponent=peukert))
    return TaskPlanner(model, battery, read_tasks_csv(EXAMPLES / name), soc_grid=SOC_GRID, **kw)


@pytest.fixture(scope="module")
def set_a(ar_drone):
    p = planner(ar_drone, "baek_set_a.csv")
    return p, p.rank_orders()


@pytest.fixture(scope="module")
def set_b(ar_drone):
    p = planner(ar_drone, "baek_set_b.csv")
    return p, p.rank_orders()


def test_set_a_best_order_first_and_mirror_last(set_a):
    # Baek et al. §5.2.1: Set A best F->E->B->D->C->A, worst the mirrored order.  Ours: ranks 1 and 720 of
    # 720 (also without the Peukert factor, docs/battery.md §4); all orders complete here, with a spread
    # of only 0.09 points (not the paper's "cannot finish").
    p, (orders, completed, soc) = set_a
    assert len(orders) == 720 and np.all(completed == 6)
    assert p.rank_of("FEBDCA", orders) == 1
    assert p.rank_of("ACDBEF", orders) == 720
    assert p.best_order() == p.order_indices("FEBDCA") and p.best_order(worst=True) == p.order_indices("ACDBEF")
    assert 0.0005 < soc[0] - soc[-1] < 0.005


def test_set_b_paper_best_in_top_few_percent(set_b):
    # §5.2.1: Set B best D->B->C->A->E->F, worst the reverse.  Ours: the best order starts with D (heaviest,
    # longest of the 400-g tasks), the paper's order ranks 17/720 (top 5 % = 36; 22 without Peukert), its
    # mirror 684/720 (683 without Peukert): bottom 10 % asserted.
    p, (orders, _, _) = set_b
    assert p.tasks[orders[0][0]].name == "D"
    assert p.rank_of("DBCAEF", orders) <= 36
    assert p.rank_of("FEACBD", orders) >= 648


def test_heaviest_longest_first_is_the_table3_order():
    # §5.2.2: heaviest-and-longest-first on Table 3 gives E->C->D->A->F->B
    tasks = read_tasks_csv(EXAMPLES / "baek_table3.csv")
    assert "".join(tasks[i].name for i in heaviest_longest_first(tasks)) == "ECDAFB"


def test_table3_battery_aware_below_energy_summing(ar_drone):
    # §5.2.2, Fig. 9: energy summing leaves 15 %, the battery-aware model is nearly exhausted during B (the
    # paper: ~17 points less).  15.0 % is our capacity calibration (2.583 Ah), checked to 0.1 point.  Battery-
    # aware without a rate factor: 5.6 %, at least 8 points lower (docs/battery.md §4); with Peukert 1.05
    # the pack reaches cut-off during B, as in the paper.
    model, ideal = ar_drone
    tasks = read_tasks_csv(EXAMPLES / "baek_table3.csv")
    traditional = TaskPlanner(model, ideal, tasks, speed_rule="energy").fly("ECDAFB")
    assert not traditional.exhausted and traditional.final_soc == pytest.approx(0.15, abs=0.001)
    plain = TaskPlanner(model, LipoBattery(baek2018_pack(peukert_exponent=1.0)), tasks).fly("ECDAFB")
    assert traditional.final_soc - plain.final_soc >= 0.08
    rate = TaskPlanner(model, LipoBattery(baek2018_pack(peukert_exponent=1.05)), tasks).fly("ECDAFB")
    assert rate.exhausted and rate.exhausted_during == "B"
    assert [r.task for r in rate.runs] == list("ECDAFB") and not rate.runs[-1].completed


def test_battery_aware_speed_below_energy_optimal(ar_drone):
    # §2, Fig. 1: the battery-aware optimum lies below the battery-agnostic one, and not higher at low SoC.
    # Ours: 8.25 m/s against 8.5 m/s for 100 g over 1 km (docs/battery.md §4), on a 0.05 m/s grid.
    model, _ = ar_drone
    p = TaskPlanner(model, LipoBattery(), [DeliveryTask("X", 0.1, 1000.0), DeliveryTask("Y", 0.4, 500.0)],
                    speeds_m_s=np.arange(5.0, 11.0 + 1e-9, 0.05))
    assert p.energy_optimal_speed(0) == pytest.approx(8.5, abs=0.05)
    for task in (0, 1):
        full, low = p.battery_optimal_speed(task, 1.0), p.battery_optimal_speed(task, 0.35)
        assert full < p.energy_optimal_speed(task) - 0.1
        assert low <= full + 1e-9
    assert np.isnan(p.battery_optimal_speed(0, 0.2))    # 1 km with 100 g needs ~27 points


def test_fly_agrees_with_the_table(set_a):
    # fly() simulates each task from the exact SoC; the table interpolates in SoC (0.5 % grid)
    p, (orders, _, soc) = set_a
    for k in (0, 359, 719):
        flown = p.fly(orders[k])
        assert flown.final_soc == pytest.approx(soc[k], abs=2e-4)
        befores = [r.soc_before for r in flown.runs]
        assert befores[0] == 1.0 and all(r.soc_after < r.soc_before for r in flown.runs)


def test_ideal_battery_order_does_not_matter(ar_drone):
    model, ideal = ar_drone
    p = TaskPlanner(model, ideal, read_tasks_csv(EXAMPLES / "baek_set_a.csv"), speed_rule="energy")
    _, completed, soc = p.rank_orders()
    assert np.all(completed == 6) and np.ptp(soc) < 1e-12
    total = sum(p.energy_wh[i].min() for i in range(6))
    assert p.fly().final_soc == pytest.approx(1 - total * 3600 / ideal.capacity_j, rel=1e-12)


def test_local_search_beyond_exhaustive(ar_drone):
    model, _ = ar_drone
    rng = np.random.default_rng(3)
    tasks = [DeliveryTask(f"T{i}", float(rng.choice([0.1, 0.2, 0.3])), float(rng.choice([100, 200, 300])))
             for i in range(10)]
    p = TaskPlanner(model, LipoBattery(), tasks, soc_grid=SOC_GRID)
    best = p.best_order()
    start = heaviest_longest_first(tasks)
    (c_best, c_start), (s_best, s_start) = p.score_orders([best, start])
    assert sorted(best) == list(range(10))
    assert (c_best, s_best) >= (c_start, s_start)
    worst = p.best_order(worst=True)
    assert p.score_orders([worst])[1][0] <= s_best


def test_local_search_finds_small_optimum(set_a):
    p, (orders, _, soc) = set_a
    found = p._local_search([0, 1, 2, 3, 4, 5], 1.0)
    assert p.score_orders([found])[1][0] >= soc[0] - 1e-4


def test_table_lookup_exact_at_nodes_and_bounded(ar_drone):
    model, _ = ar_drone
    table = SocTable.build(model, LipoBattery(), [0.1, 0.3], [200.0, 600.0], [6.0, 9.0], np.linspace(0.2, 1, 9))
    assert table.delta_soc.shape == (2, 2, 2, 9) and table.energy_wh.shape == (2, 2, 2)
    assert np.allclose(table.lookup(0.3, 600.0, 0.6), table.delta_soc[1, 1, :, 4])
    mid = table.lookup(0.2, 400.0, 0.65)
    corners = table.delta_soc[:, :, :, 4:6].reshape(-1, 2, 2)
    assert np.all(mid >= corners.min(axis=(0, 2)) - 1e-12) and np.all(mid <= corners.max(axis=(0, 2)) + 1e-12)
    with pytest.raises(SpecError, match="payload_kg"):
        table.lookup(0.5, 400.0, 0.5)


def test_fly_profiles_sequence(ar_drone):
    model, ideal = ar_drone
    trips = [task_profile(model, 0.2, 800.0, 9.0)] * 5
    # energy counting flies four of these trips (13 % left), the LiPo pack only three
    socs = fly_profiles(LipoBattery(), trips)
    assert len(socs) == 4 and np.isnan(socs[-1]) and all(np.diff(socs[:-1]) < 0)
    ideal_socs = fly_profiles(ideal, trips)
    assert len(ideal_socs) == 5 and np.isnan(ideal_socs[-1]) and ideal_socs[3] > 0.1
    carried = fly_profiles(LipoBattery(), trips[:2], carry_rc=True)
    assert carried[1] <= socs[1] + 1e-9


def test_task_validation():
    with pytest.raises(SpecError, match="payload_kg"):
        DeliveryTask("A", -0.1, 100.0)
    with pytest.raises(SpecError, match="distance_m"):
        DeliveryTask("A", 0.1, 0.0)


def test_order_errors(set_a):
    p, _ = set_a
    with pytest.raises(SpecError, match="unknown task"):
        p.fly(["A", "B", "C", "D", "E", "Z"])
    with pytest.raises(SpecError, match="every task"):
        p.fly(["A", "B"])


def test_exhaustive_ranking_covers_all_permutations(set_a):
    _, (orders, _, _) = set_a
    assert {tuple(o) for o in orders} == set(itertools.permutations(range(6)))


def test_fig8_task_f_draws_more_current_in_the_worst_order(set_a):
    # §5.2.1, Fig. 8: at constant power the current rises as the voltage sags at low SoC, so task F draws
    # slightly more current at the end of the mirrored order than first in the best order
    p, _ = set_a
    best, worst = p.fly("FEBDCA"), p.fly("ACDBEF")
    f_best, f_worst = best.runs[0], worst.runs[-1]
    assert f_best.task == f_worst.task == "F" and f_worst.soc_before < 0.6
    k = [t.name for t in p.tasks].index("F")
    powers, durations = task_profile(p.model, p.tasks[k].payload_kg, p.tasks[k].distance_m, f_best.speed_m_s)
    runs = [p.battery.discharge(powers, durations, soc=s) for s in (f_best.soc_before, f_worst.soc_before)]
    mean_current = [float(r.charge_ah) * 3600 / durations.sum() for r in runs]
    assert mean_current[1] > 1.02 * mean_current[0]
