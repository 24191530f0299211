"""The giant-tour split (routing.fstsp.split) and the giant-tour search (routing.fstsp.tspd_search)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tests.conftest import shared_path
from truckdrone.energy.errors import InputError
from truckdrone.instances.agatz import AgatzInstance, read_problem, read_solution, to_problem
from truckdrone.routing.evaluate import evaluate, required_operations
from truckdrone.routing.fstsp.split import Splitter, giant_tour, split_applies
from truckdrone.routing.fstsp.tspd_search import solve_tspd
from truckdrone.routing.problem import Rules
from truckdrone.routing.solution import Solution, Sortie
from truckdrone.routing.sortie_table import sortie_table
from truckdrone.routing.stop import MaxIterations, MaxRuntime


def _problem(rng, m, alpha=2.0, max_fly_s=math.inf, no_visit=(), handling=(0.0, 0.0, 0.0, 0.0), rules=None):
    """A random Euclidean TSP-D problem with m customers and optional handling and service times [s]."""
    xy = rng.uniform(0, 100, size=(m + 1, 2))
    inst = AgatzInstance("random", 1.0, 1.0 / alpha, xy, tuple(f"n{i}" for i in range(m + 1)), max_fly_s, tuple(no_visit))
    p = to_problem(inst)
    s_l, s_r, s_drone, s_truck = handling
    if any(handling):
        dtype = replace(p.uavs[0].type, launch_time_s=s_l, recovery_time_s=s_r, service_time_s=s_drone)
        service = np.full(m + 2, s_truck)
        service[[0, m + 1]] = 0.0
        p = replace(p.with_uavs([replace(p.uavs[0], type=dtype)]), truck_service_s=service)
    return p.with_rules(rules) if rules is not None else p


def _plan(problem, tour, ops):
    """The plan of a giant tour cut into drone operations ``ops`` (positions), with the canonical orders."""
    drone_pos = {j for _, j, _ in ops}
    route = tuple(int(tour[p]) for p in range(len(tour)) if p not in drone_pos)
    sorties = tuple(Sortie(1, int(tour[i]), (int(tour[j]),), int(tour[k])) for i, j, k in ops)
    plain = Solution(route, sorties)
    return Solution(route, sorties, operation_order=required_operations(problem, plain))


def _all_partitions(last, round_trips=False):
    """Every cut of positions 0..last into truck legs and drone operations (i, j, k); with
    ``round_trips``, a stop p may first send the drone to p + 1 and back ((p, p + 1, p))."""
    def rec(p):
        if p == last:
            yield ()
            return
        for loop in ((), ((p, p + 1, p),)) if round_trips else ((),):
            start = p + 1 + len(loop)
            if start > last:
                continue
            for rest in rec(start):
                yield loop + rest
            for k in range(start + 1, last + 1):
                for j in range(start, k):
                    for rest in rec(k):
                        yield loop + ((p, j, k),) + rest
    return rec(0)


CASES = [
    dict(alpha=2.0),
    dict(alpha=1.0),
    dict(alpha=3.0, max_fly_s=70.0 / 3.0, no_visit=(2,)),   # 70 m
    dict(alpha=2.0, handling=(3.0, 5.0, 7.0, 4.0), rules=Rules()),
    dict(alpha=2.0, handling=(3.0, 5.0, 0.0, 2.0), rules=Rules(drone_departs_at="launch_start",
                                                               depot_launch_time_s=0.0)),
    dict(alpha=3.0, handling=(3.0, 5.0, 7.0, 4.0), rules=Rules(allow_return_to_launch=True)),
    dict(alpha=3.0, handling=(6.0, 2.0, 1.0, 9.0), rules=Rules(allow_return_to_launch=True,
                                                               drone_departs_at="launch_start")),
]


@pytest.mark.parametrize("case", CASES)
def test_split_equals_brute_force_over_all_partitions(case):
    rng = np.random.default_rng(7)
    for trial in range(3):
        p = _problem(rng, 5, **case)
        tour = np.concatenate([[0], rng.permutation(np.arange(1, 6)), [6]])
        res = Splitter(p).split(tour)
        best = math.inf
        for ops in _all_partitions(len(tour) - 1, p.rules.allow_return_to_launch):
            ev = evaluate(p, _plan(p, tour, ops))
            if ev.feasible:
                best = min(best, ev.makespan_s)
        assert res.cost_s == pytest.approx(best, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("case", CASES)
def test_split_cost_is_the_evaluators_makespan(case):
    rng = np.random.default_rng(11)
    for trial in range(4):
        m = int(rng.integers(3, 25))
        p = _problem(rng, m, **case)
        sp = Splitter(p, None if trial % 2 else 3)
        res = sp.split(np.concatenate([[0], rng.permutation(np.arange(1, m + 1)), [m + 1]]))
        sol = sp.solution(res)
        ev = evaluate(p, sol)
        assert ev.feasible, ev.violations
        assert ev.makespan_s == pytest.approx(res.cost_s, rel=1e-9)
        free = evaluate(p, sol.without_order())   # the evaluator's own orders are never worse
        assert free.makespan_s <= res.cost_s + 1e-6


def test_limit_on_truck_nodes_and_incremental_pricing():
    rng = np.random.default_rng(3)
    p = _problem(rng, 30, alpha=3.0)
    tour = np.concatenate([[0], rng.permutation(np.arange(1, 31)), [31]])
    exact = Splitter(p).split(tour)
    limited = Splitter(p, 2)
    res = limited.split(tour)
    assert res.cost_s >= exact.cost_s - 1e-9
    assert all(k - i - 2 <= 2 for i, _, k in res.operations)
    forward, backward = limited.labels(tour)
    assert forward[-1] == pytest.approx(res.cost_s) and backward[0] == pytest.approx(res.cost_s)
    moves = []
    for a, b in ((3, 9), (1, 2), (20, 30)):
        cand = tour.copy()
        cand[a:b + 1] = cand[a:b + 1][::-1]
        moves.append((cand, a, b))
    priced = limited.move_costs(moves, forward, backward)
    assert priced == pytest.approx([limited.split(c).cost_s for c, _, _ in moves], rel=1e-12)


def test_giant_tour_of_a_plan_and_bad_input():
    rng = np.random.default_rng(5)
    p = _problem(rng, 8)
    sp = Splitter(p)
    res = sp.split(np.arange(10))
    assert res.operations
    again = giant_tour(sp.solution(res), p.end_depot)   # drone customers right after their launch node
    assert sorted(again) == list(range(10)) and again[0] == 0 and again[-1] == 9
    assert sp.split(again).cost_s <= res.cost_s + 1e-9
    with pytest.raises(InputError, match="giant tour"):
        sp.split([0, 1, 2, 9])
    based_rules = p.with_rules(Rules(require_truck_at_depot=False))
    assert "end depot" in split_applies(based_rules)
    with pytest.raises(InputError, match="split"):
        Splitter(based_rules)


def test_search_reaches_the_dp_optimum_of_an_agatz_file():
    folder = shared_path("data", "agatz_tspd", "uniform")
    p = read_problem(folder / "uniform-2-n11.txt")
    optimum = read_solution(folder / "solutions" / "uniform-2-n11-DP.txt").total_cost_s
    res = solve_tspd(p, MaxRuntime(20) | MaxIterations(30), seed=1)
    assert res.evaluation.feasible
    assert res.objective_s == pytest.approx(optimum, rel=1e-9)


def test_search_plan_passes_the_evaluator_under_a_range_limit():
    rng = np.random.default_rng(2)
    p = _problem(rng, 40, alpha=2.0, max_fly_s=30.0, no_visit=(1, 5, 9))   # 60 m at 0.5 s/m
    res = solve_tspd(p, MaxIterations(5), seed=0)
    assert res.evaluation.feasible and res.status == "feasible"
    assert res.objective_s == pytest.approx(evaluate(p, res.solution).makespan_s)
    served_by_drone = {c for s in res.solution.sorties for c in s.customers}
    assert not served_by_drone & {1, 5, 9}
    assert all(p.uavs[0].type.distance_m[s.launch, s.customers[0]] + p.uavs[0].type.distance_m[s.customers[0], s.recovery]
               <= 60.0 + 1e-9 for s in res.solution.sorties)


def _energy_problem(rules, energy, handling):
    """A 24-customer problem whose drone has an energy model (the splitter tabulates its windows)."""
    from truckdrone.instances.generate import generate

    s = 30.0 if handling else 0.0
    return generate(24, seed=5, area_m=6000.0, energy=energy, rules=rules, truck_service_s=s, launch_time_s=2 * s,
                    recovery_time_s=s, drone_service_time_s=2 * s)


PRICED = ([("agatz", case) for case in CASES]
          + [("energy", (Rules.tspd(), "r3", False)), ("energy", (Rules.tspd(), "mfstsp-nonlinear", False)),
             ("energy", (Rules(), "mfstsp-nonlinear", True)),
             ("energy", (Rules(endurance_window="flight_plus_recovery"), "r2", True)),
             ("energy", (Rules(endurance_window="launch_to_recovery_end"), "liu", True))])


@pytest.mark.parametrize("kind, case", PRICED)
@pytest.mark.parametrize("max_truck_nodes", [None, 3])
def test_compiled_moves_equal_the_batched_split_pricing(kind, case, max_truck_nodes):
    from truckdrone.routing.fstsp.tspd_search import _Clock, _Search

    rng = np.random.default_rng(11)
    p = _problem(rng, 24, **case) if kind == "agatz" else _energy_problem(*case)
    sp = Splitter(p, max_truck_nodes)
    assert sp.compiled
    batched = Splitter(p, max_truck_nodes)
    batched.end_table = None          # the reference prices every arc's energy afresh
    if kind == "energy":              # the battery rules some sorties out
        table = sortie_table(p, p.uavs[0].type)
        assert (table.end < table.flight)[np.isfinite(table.flight)].any()
    compared = 0
    for _ in range(4 if kind == "agatz" else 1):
        tour = np.concatenate([[0], rng.permutation(np.arange(1, 25)), [25]])
        search = _Search(sp, tour, rng, _Clock(MaxRuntime(60)))
        forward, backward = batched.labels(tour)
        assert np.allclose(search.forward, forward, rtol=1e-12) and np.allclose(search.backward, backward, rtol=1e-12)
        for u in range(1, 25):
            moves = list(search._candidates(u))
            costs = batched.move_costs(moves, forward, backward)
            got = search.best_move(u)
            if not costs or min(costs) >= search.cost - 1e-9:
                assert got is None
                continue
            i = int(np.argmin(costs))
            assert got[0] == pytest.approx(costs[i], rel=1e-12)
            assert np.array_equal(got[1], moves[i][0]) and got[2:] == moves[i][1:]
            assert sp.split(got[1]).cost_s == pytest.approx(got[0], rel=1e-12)
            compared += 1
    assert compared > (20 if kind == "agatz" else 5)


@pytest.mark.parametrize("kind, case", PRICED[::2])
def test_labels_updated_near_a_change_equal_labels_made_afresh(kind, case):
    """After every move, perturbation and reset of a search (the arcs recomputed only near the positions that
    changed), the labels and arcs are those of the tour computed from scratch."""
    from truckdrone.routing.fstsp import tspd_moves
    from truckdrone.routing.fstsp.tspd_search import _Clock, _Search

    rng = np.random.default_rng(5)
    p = _problem(rng, 40, **case) if kind == "agatz" else _energy_problem(*case)
    m = p.n_customers
    sp = Splitter(p, 4)
    search = _Search(sp, np.concatenate([[0], rng.permutation(np.arange(1, m + 1)), [m + 1]]), rng,
                     _Clock(MaxRuntime(60)))
    checked = 0
    for step in range(30):
        if step % 3 == 0:
            saved = search.tour.copy()
            search.perturb()
            if step % 2:
                search.reset(saved, None)
        else:
            move = search.best_move(int(rng.integers(1, m + 1)))
            if move is None:
                continue
            search.reset(move[1], move[0])
        forward, backward, rows = tspd_moves.labels(search.tour, *search.compiled)
        assert np.array_equal(search.forward, forward) and np.array_equal(search.backward, backward)
        last = len(search.tour) - 1
        for r in range(last):      # the arcs a row holds (the rest of a short row near the end is unused)
            length = min(last - r, sp.span)
            assert np.array_equal(search.rows[r, 1:length + 1], rows[r, 1:length + 1]), (step, r)
        checked += 1
    assert checked >= 15


def test_round_trips_are_priced_only_where_they_can_beat_the_truck():
    """With a drone no faster than the truck on one Euclidean metric, a round trip never beats the truck
    serving its customer on the same tour, so the split leaves them out and stays exact (the brute force
    over every partition with round trips agrees)."""
    rng = np.random.default_rng(13)
    assert Splitter(_problem(rng, 6, alpha=2.0)).round_trips
    assert Splitter(_problem(rng, 6, alpha=1.0, max_fly_s=80.0)).round_trips       # a range limit
    assert Splitter(_problem(rng, 6, alpha=1.0, handling=(1.0, 0.0, 0.0, 0.0), rules=Rules.tspd())).round_trips
    for alpha in (1.0, 0.5):
        p = _problem(rng, 5, alpha=alpha)
        sp = Splitter(p)
        assert not sp.round_trips
        for _ in range(3):
            tour = np.concatenate([[0], rng.permutation(np.arange(1, 6)), [6]])
            best = min(ev.makespan_s for ops in _all_partitions(len(tour) - 1, round_trips=True)
                       if (ev := evaluate(p, _plan(p, tour, ops))).feasible)
            assert sp.split(tour).cost_s == pytest.approx(best, rel=1e-9)


def test_a_widened_splitter_prices_like_a_new_one_and_the_search_widens_when_operations_fill_the_band():
    from truckdrone.routing.fstsp.tspd_search import MOST_TRUCK_NODES, WIDEN_BY, _Clock, _Search

    rng = np.random.default_rng(5)
    p = _problem(rng, 40, alpha=1.0)
    tour = np.concatenate([[0], rng.permutation(np.arange(1, 41)), [41]])
    for limit in (2, 6, 10, None):
        assert Splitter(p, 2).widened(limit).split(tour).cost_s == pytest.approx(
            Splitter(p, limit).split(tour).cost_s, rel=1e-12)
    narrow = Splitter(p, 1)
    full = narrow.split(tour)
    assert narrow.operations_at_limit(full) == sum(1 for i, _, k in full.operations if k - i == 3)
    stop = MaxRuntime(5)
    stop.start()
    search = _Search(narrow, tour, rng, _Clock(stop))
    search.local_search(range(1, 41))
    before = search.cost
    assert narrow.operations_at_limit(narrow.split(search.tour)) >= 2
    assert search.widen()
    assert search.sp.span == narrow.span + WIDEN_BY and search.cost <= before + 1e-9
    assert search.cost == pytest.approx(search.sp.split(search.tour).cost_s, rel=1e-12)
    search.sp = Splitter(p, MOST_TRUCK_NODES)
    assert not search.widen()                                  # never past the most truck nodes
    capped = solve_tspd(p, MaxIterations(30), max_truck_nodes=1)   # an explicit limit stays
    assert capped.evaluation.feasible
    route = capped.solution.truck_route
    assert all(route.index(s.recovery) - route.index(s.launch) - 1 <= 1 for s in capped.solution.sorties)
