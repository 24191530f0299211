"""Agatz, Bouman & Schmidt (2018) TSP-D instances and solutions: reader, writer, evaluation."""

from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tests.conftest import DATA, shared_path
from truckdrone import instances
from truckdrone.energy.errors import InputError
from truckdrone.instances import agatz
from truckdrone.energy.errors import FormatError, SolutionError
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.solution import Solution, Sortie

BAD = DATA / "bad" / "agatz"

INSTANCE = """/*The speed of the Truck*/
1.0
/*The speed of the Drone*/ 0.5 /* a comment
   over two lines */
/*Number of Nodes*/
4
0.0 0.0 depot
30.0 40.0 loc1
60.0 0.0 loc2
0.0 20.0 loc3
"""


def _write(tmp_path, text, name="tiny-n4.txt"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_reads_factors_nodes_and_comments(tmp_path):
    inst = agatz.read_instance(_write(tmp_path, INSTANCE))
    assert (inst.truck_factor_s_m, inst.drone_factor_s_m, inst.n_nodes) == (1.0, 0.5, 4)
    assert inst.names == ("depot", "loc1", "loc2", "loc3")
    assert math.isinf(inst.max_fly_s) and inst.no_visit == ()
    problem = agatz.to_problem(inst)
    assert problem.end_depot == 4 and problem.rules.name == "tspd"
    assert problem.truck_time_s[0, 1] == pytest.approx(50.0)
    assert problem.uavs[0].type.time_s[0, 1] == pytest.approx(25.0)
    assert problem.truck_time_s[2, 4] == pytest.approx(60.0)  # end depot copies the depot
    assert problem.uavs[0].type.model.name == "unlimited"
    assert list(problem.drone_eligible) == [False, True, True, True, False]


def test_hand_checked_plan_with_round_trip(tmp_path):
    """Truck 0→2→0, drone 0→1→2 then a round trip 2→3→2 while the truck waits at 2."""
    problem = agatz.read_problem(_write(tmp_path, INSTANCE))
    plan = Solution((0, 2, 4), (Sortie(1, 0, (1,), 2), Sortie(1, 2, (3,), 2)))
    ev = evaluate(problem, plan)
    leg1 = max(60.0, 0.5 * (50.0 + math.hypot(30, 40)))      # truck 60 s, drone 25 + 25 s
    trip = 0.5 * 2 * math.hypot(60, 20)                      # 2→3→2 at 0.5 s/m
    assert ev.feasible, ev.violations
    assert ev.makespan_s == pytest.approx(leg1 + trip + 60.0)


def test_maxfly_is_flying_time_over_both_legs_of_an_operation(tmp_path):
    text = INSTANCE + "#MAXFLY 50.0\n#NOVISIT 2\n"        # 50 s at 0.5 s/m: 100 m
    inst = agatz.read_instance(_write(tmp_path, text))
    assert inst.max_fly_s == 50.0 and inst.no_visit == (2,)
    problem = agatz.to_problem(inst)
    assert problem.uavs[0].type.model.name == "fixed-range"
    assert problem.uavs[0].type.model.range_m_limit == 100.0
    assert not problem.drone_eligible[2]
    ok = evaluate(problem, Solution((0, 2, 3, 4), (Sortie(1, 0, (1,), 2),)))   # 50 + 50 m
    assert ok.feasible, ok.violations
    far = evaluate(problem, Solution((0, 3, 1, 4), (Sortie(1, 0, (2,), 4),)))  # 60 + 60 m, and node 2 is NOVISIT
    assert not far.feasible
    assert any("may not be served by a drone" in v for v in far.violations)
    assert any("fixed-range" in v for v in far.violations)


def test_maxfly_infinity_is_unlimited(tmp_path):
    inst = agatz.read_instance(_write(tmp_path, INSTANCE + "#MAXFLY Infinity\n#NOVISIT 1\n"))
    assert math.isinf(inst.max_fly_s) and inst.no_visit == (1,)
    assert agatz.to_problem(inst).uavs[0].type.model.name == "unlimited"


def test_k_drones(tmp_path):
    problem = agatz.read_problem(_write(tmp_path, INSTANCE), n_drones=3)
    assert problem.drone_ids == [1, 2, 3]


BAD_FILES = [
    ("instance_short.txt", 8, "node 2", "3 nodes announced but the file ends after 2 complete 'x y name' entries"),
    ("instance_bad_y.txt", 5, "y of node 1", "'abc' is not a number"),
    ("instance_bad_maxfly.txt", 7, "MAXFLY", "expected '#MAXFLY <flying time>'"),
    ("instance_bad_novisit.txt", 7, "NOVISIT", "3 is not a customer (1..2)"),
    ("instance_unclosed_comment.txt", 2, None, "comment opened with '/*' is never closed with '*/'"),
    ("instance_bad_drone_factor.txt", 2, "drone factor", "must be a positive finite number, got -0.5"),
    ("solution_fly_depot.txt", 3, "fly", "the drone node 0 is the depot; -1 marks an operation without a drone node"),
    ("solution_bad_count.txt", 3, "count", "1 internal nodes announced, 0 given"),
    ("solution_missing_op.txt", 2, "operation count", "3 operations announced, 2 found"),
    ("solution_broken_chain.txt", 4, "start", "the operation starts at node 1 but the truck is at node 2"),
    ("solution_no_return.txt", 3, "end", "the tour ends at node 2, not at the depot 0"),
]


@pytest.mark.parametrize("name, line, field, message", BAD_FILES)
def test_bad_file_gives_its_exact_message(name, line, field, message):
    path = BAD / name
    read = agatz.read_instance if name.startswith("instance") else agatz.read_solution
    with pytest.raises(FormatError) as err:
        read(path)
    where = str(path) + (f", line {line}" if line is not None else "") + (f", field {field!r}" if field else "")
    assert str(err.value) == f"{where}: {message}"


def test_solution_naming_a_missing_node(tmp_path):
    path = _write(tmp_path, "2\n0\t5\t1\t0\n5\t0\t-1\t0\n", "sol-DP.txt")
    with pytest.raises(SolutionError, match=re.escape("line 2: node 5 does not exist: the instance has nodes 0..3")):
        agatz.read_solution(path, n_nodes=4)


def _detected(path):
    """The problem format detected for ``path``, None if none."""
    try:
        return instances.detect_format(path)
    except FormatError:
        return None


def test_detects_agatz_files_and_not_cheng(tmp_path):
    inst = _write(tmp_path, INSTANCE)
    sol = _write(tmp_path, "/* Number of Operations */\n2\n0\t2\t1\t0\n2\t0\t3\t0\n/* Total cost : 1.5 */\n", "tiny-n4-DP.txt")
    cheng = _write(tmp_path, "CustNum\t1\nDroneNum\t1\n#Node\tX\n0\t0\t0\t0.0\t0\t10\n", "Set_A1_Cust_1_1.txt")
    assert instances.detect_format(inst) == "agatz"
    assert instances.detect_solution_format(sol) == "agatz"
    assert not agatz.is_instance_file(cheng) and _detected(cheng) != "agatz"
    with pytest.raises(FormatError, match="unknown problem format"):
        instances.detect_format(sol)
    problem = instances.read_problem(inst)
    record = instances.read_solution(sol, problem)
    assert record.format == "agatz" and record.problem_name == "tiny-n4" and record.objective_s == 1.5
    assert record.solution == Solution((0, 2, 4), (Sortie(1, 0, (1,), 2), Sortie(1, 2, (3,), 4)))


def test_detects_the_shared_cheng_files():
    folder = shared_path("data", "cheng_drp_a")
    for path in sorted(folder.glob("*.txt"))[:5]:
        assert not agatz.is_instance_file(path) and not agatz.is_solution_file(path)
        assert _detected(path) != "agatz"


# --- round trips --------------------------------------------------------------------------------------

coordinate = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
factor = st.floats(1e-3, 1e3, allow_nan=False, allow_infinity=False)


@st.composite
def instances_(draw):
    n = draw(st.integers(2, 8))
    xy = np.array([[draw(coordinate), draw(coordinate)] for _ in range(n)])
    max_fly = draw(st.one_of(st.just(math.inf), st.floats(1e-3, 1e6, allow_nan=False)))
    no_visit = tuple(draw(st.lists(st.integers(1, n - 1), unique=True, max_size=n - 1)))
    return agatz.AgatzInstance("drawn", draw(factor), draw(factor), xy, ("depot",) + tuple(f"loc{i}" for i in range(1, n)),
                               max_fly, no_visit)


@settings(max_examples=60, deadline=None)
@given(inst=instances_())
def test_instance_round_trip(tmp_path_factory, inst):
    path = agatz.write_instance(inst, tmp_path_factory.mktemp("inst") / "drawn.txt")
    back = agatz.read_instance(path)
    assert (back.truck_factor_s_m, back.drone_factor_s_m, back.names) == \
        (inst.truck_factor_s_m, inst.drone_factor_s_m, inst.names)
    assert np.array_equal(back.xy_m, inst.xy_m)
    assert back.max_fly_s == inst.max_fly_s and back.no_visit == inst.no_visit


@st.composite
def plans(draw):
    """A truck route over some customers, one drone serving the others (sorties and round trips)."""
    c = draw(st.integers(1, 9))
    customers = draw(st.permutations(range(1, c + 1)))
    k = draw(st.integers(0, c))
    truck, drone = list(customers[:k]), list(customers[k:])
    route = [0, *truck, c + 1]
    sorties, p = [], 0
    for j in drone:
        if p >= len(route) - 1 or len(route) == 2 or draw(st.booleans()):
            sorties.append(Sortie(1, route[p], (j,), route[p]))           # round trip
        else:
            q = draw(st.integers(p + 1, len(route) - 1))
            sorties.append(Sortie(1, route[p], (j,), route[q]))
            p = q
    return c, Solution(tuple(route), tuple(sorties))


@settings(max_examples=100, deadline=None)
@given(plan=plans(), cost=st.one_of(st.none(), st.floats(0, 1e6, allow_nan=False)))
def test_solution_round_trip(tmp_path_factory, plan, cost):
    c, solution = plan
    path = agatz.write_solution(solution, c + 1, tmp_path_factory.mktemp("sol") / "drawn-DP.txt", cost)
    back = agatz.read_solution(path, n_nodes=c + 1)
    assert back.solution == solution
    assert back.total_cost_s == cost


def test_depot_to_depot_sortie_reads_back_as_a_round_trip(tmp_path):
    """With the truck never leaving, 0→j→end depot and a round trip 0→j→0 are one operation '0 0 j 0'."""
    one = agatz.to_problem(agatz.AgatzInstance("two", 1.0, 0.5, np.array([[0.0, 0.0], [3.0, 4.0]]), ("depot", "loc1")))
    direct = Solution((0, 2), (Sortie(1, 0, (1,), 2),))
    path = agatz.write_solution(direct, 2, tmp_path / "two-DP.txt")
    assert path.read_text().splitlines()[1:] == ["1", "/* List of Operations. */",
                                                 "/* Start\tEnd\tFly\t#Internal\tLocations...*/", "0\t0\t1\t0"]
    back = agatz.read_solution(path, n_nodes=2).solution
    assert back == Solution((0, 2), (Sortie(1, 0, (1,), 0),))
    assert evaluate(one, back).makespan_s == pytest.approx(evaluate(one, direct).makespan_s) == pytest.approx(5.0)


def test_writer_refuses_what_the_format_cannot_hold(tmp_path):
    two = Solution((0, 1, 4), (Sortie(1, 0, (2,), 1), Sortie(2, 0, (3,), 4)))
    with pytest.raises(InputError, match="one drone"):
        agatz.write_solution(two, 4, tmp_path / "x.txt")
    multi = Solution((0, 1, 4), (Sortie(1, 0, (2, 3), 1),))
    with pytest.raises(InputError, match="one customer per sortie"):
        agatz.write_solution(multi, 4, tmp_path / "y.txt")


# --- the published files ------------------------------------------------------------------------------

def _solution_files():
    root = shared_path("data", "agatz_tspd")
    return sorted(root.glob("*/solutions/*.txt"))


def _instance_of(path: Path) -> agatz.AgatzInstance:
    return agatz.read_instance(path.parent.parent / f"{agatz.instance_name(path)}.txt")


@pytest.fixture(scope="module")
def published():
    """Every published solution file: path -> (record, its evaluation)."""
    out = {}
    for path in _solution_files():
        inst = _instance_of(path)
        record = agatz.read_solution(path, inst.n_nodes)
        out[path] = (record, agatz.evaluate_solution(inst, record))
    return out


def test_every_published_solution_reproduces_its_cost(published):
    """Every solution file is feasible; where it states a total cost the evaluator gives it (rel. error ≤ 1e-9)."""
    assert len(published) > 1000
    bad = [(p.name, ev.violations[:2]) for p, (_, ev) in published.items() if not ev.feasible]
    errors = [abs(ev.makespan_s - r.total_cost_s) / r.total_cost_s for r, ev in published.values()
              if r.total_cost_s is not None]
    assert not bad
    assert len(errors) == sum(1 for p in published if not p.name.endswith("-tsp.txt"))
    assert max(errors) <= 1e-9


def test_drone_plans_beat_the_tsp_tours(published):
    """An optimal TSP-D plan is never slower than the truck alone on the Concorde tour of the same instance."""
    pairs = 0
    for path, (record, _) in published.items():
        tsp = path.with_name(path.name.replace("-DP.txt", "-tsp.txt"))
        if not path.name.endswith("-DP.txt") or "-lim_" in path.name or tsp not in published:
            continue
        tour, tour_ev = published[tsp]
        assert not tour.sorties and not tour.revisited
        assert record.total_cost_s <= tour_ev.makespan_s * (1 + 1e-12)
        pairs += 1
    assert pairs > 100


def test_round_trip_of_the_published_solutions(tmp_path):
    """Writing a published plan and reading it back gives the same plan, walks included."""
    files = _solution_files()
    revisiting = [p for p in files if agatz.read_solution(p).revisited]
    assert len(revisiting) > 30
    for path in files[::7] + revisiting:
        inst = _instance_of(path)
        record = agatz.read_solution(path, inst.n_nodes)
        out = agatz.write_solution(record.solution, inst.n_nodes, tmp_path / path.name, record.total_cost_s)
        back = agatz.read_solution(out, inst.n_nodes)
        assert back.visits == record.visits and back.total_cost_s == record.total_cost_s
        assert sorted(back.sorties) == sorted(record.sorties)
        assert back.solution == record.solution


def test_a_revisiting_plan_is_a_walk():
    """The truck goes 0 → 5 → 6 → 5 → 0: node 5 twice, the depot mid-way; the sorties name their visits."""
    path = shared_path("data", "agatz_tspd", "doublecenter", "solutions", "doublecenter-35-n8-DP.txt")
    inst = _instance_of(path)
    record = agatz.read_solution(path, inst.n_nodes)
    assert record.visits == (0, 5, 6, 5, 0)
    assert record.sorties == ((0, 2, 1), (1, 4, 2), (2, 3, 3), (3, 1, 4), (4, 7, 4))  # the last: a round trip
    assert record.revisited == [5]
    plan = record.solution
    assert plan.truck_route == (0, 5, 6, 5, 8)
    assert plan.sorties[2] == Sortie(1, 6, (3,), 5, recovery_visit=1)
    assert plan.sorties[3] == Sortie(1, 5, (1,), 8, launch_visit=1)
    ev = agatz.evaluate_solution(inst, record)
    assert ev.feasible and ev.makespan_s == pytest.approx(record.total_cost_s, rel=1e-12)
    assert [n for n, _, _ in ev.schedule.visits] == [0, 5, 6, 5, 8]
    assert ev.schedule.arrival_s[5] < ev.schedule.arrival_s[6] < ev.schedule.departure_s[5]
    problem = agatz.to_problem(inst)
    no_walks = problem.with_rules(replace(problem.rules, allow_truck_revisits=False))
    ev = evaluate(no_walks, plan)
    assert not ev.feasible and "node 5 is visited twice" in ev.violations[0]
    wrong = Solution(plan.truck_route, (*plan.sorties[:3], replace(plan.sorties[3], launch_visit=2), plan.sorties[4]))
    ev = evaluate(problem, wrong)
    assert not ev.feasible and "launch_visit 2, but the route reaches node 5 2 time(s)" in ev.violations[0]


def test_a_walk_survives_our_json_solution_files(tmp_path):
    from truckdrone.instances import json_solution

    path = shared_path("data", "agatz_tspd", "doublecenter", "solutions", "doublecenter-35-n8-DP.txt")
    inst = _instance_of(path)
    problem = agatz.to_problem(inst)
    plan = agatz.read_solution(path, inst.n_nodes).solution
    out = json_solution.write_solution(tmp_path / "plan.json", plan, problem, evaluate(problem, plan))
    assert json_solution.read_solution(out, problem).solution == plan


def test_round_trips_survive_our_json_solution_files(tmp_path):
    from truckdrone.instances import json_solution

    problem = agatz.read_problem(_write(tmp_path, INSTANCE))
    plan = Solution((0, 2, 4), (Sortie(1, 0, (1,), 2), Sortie(1, 2, (3,), 2)))
    path = json_solution.write_solution(tmp_path / "plan.json", plan, problem, evaluate(problem, plan))
    assert json_solution.read_solution(path, problem).solution == plan
    with pytest.raises(SolutionError, match=r"recovered at its launch node 2, which rules mfstsp do not allow"):
        json_solution.read_solution(path, problem.with_rules(replace(problem.rules, name="mfstsp",
                                                                     allow_return_to_launch=False)))


def test_maxradius_files_set_maxfly_as_a_share_of_the_longest_drone_flight():
    """`maxradius-P`: #MAXFLY = P % of the longest drone flight time between two nodes, so it is a time.

    Read as a distance it would be twice as strict at α = 2, three times at α = 3.  At P = 200 no
    operation can exceed the limit (two legs of at most the longest pair), and the files say Infinity."""
    files = sorted(shared_path("data", "agatz_tspd", "restricted", "maxradius").glob("*.txt"))
    assert len(files) >= 300
    for path in files:
        inst = agatz.read_instance(path)
        share = int(path.stem.rsplit("-", 1)[1]) / 100.0
        xy = inst.xy_m
        longest_m = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1)).max()
        if share >= 2.0:
            assert math.isinf(inst.max_fly_s), path.name
            continue
        assert inst.max_fly_s == pytest.approx(share * longest_m * inst.drone_factor_s_m, rel=1e-9), path.name
        problem = agatz.to_problem(inst)
        assert problem.uavs[0].type.model.range_m_limit == pytest.approx(share * longest_m, rel=1e-9), path.name
