"""The TSP-D exact-solver study: its cases and one run against a published optimum."""

from __future__ import annotations

import pytest

from tests.conftest import shared_path
from truckdrone.benchmarks import tspd_exact
from truckdrone.instances import agatz
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp.exact import solve_exact


def test_cases_are_the_small_instances_of_every_set_and_the_uniform_ones_to_20():
    root = shared_path("data", "agatz_tspd")
    cases = tspd_exact.cases(root)
    names = {p.stem for p in cases}
    assert len(cases) == 3 * 3 * 5 * 10 + 11 * 10
    assert {"doublecenter-alpha_3-41-n9", "uniform-1-n17", "uniform-51-n10", "uniform-61-n20"} <= names
    assert "uniform-alpha_1-51-n10" not in names and "uniform-alpha_1-61-n20" not in names


def test_instances_without_an_optimum_take_the_best_restricted_plan():
    root = shared_path("data", "agatz_tspd", "uniform")
    assert tspd_exact.reference(root / "uniform-1-n17.txt")[1] == "DP"
    value, kind, _, _ = tspd_exact.reference(root / "uniform-2-n18.txt")
    assert kind in ("lim_2-DP", "lim_4-ASTAR")
    assert value == min(agatz.read_solution(root / "solutions" / f"uniform-2-n18-{k}.txt").total_cost_s
                        for k in ("lim_2-DP", "lim_4-ASTAR"))
    assert tspd_exact.reference(root / "uniform-61-n20.txt")[1] == "lim_2-ASTAR"
    assert tspd_exact.reference(root / "uniform-51-n10.txt")[:2] == (None, "")


def test_one_run_matches_the_published_optimum():
    path = shared_path("data", "agatz_tspd", "uniform", "uniform-1-n5.txt")
    row = tspd_exact.run_case(path, time_limit_s=30.0)
    assert row["status"] == "optimal" and row["feasible"]
    assert row["published_s"] == pytest.approx(158.65169431234995, rel=1e-15)
    assert abs(row["rel_diff"]) <= tspd_exact.MATCH_REL
    assert not row["published_round_trips"] and not row["published_revisits"]


@pytest.mark.parametrize("family, name", [("uniform", "uniform-2-n5"), ("doublecenter", "doublecenter-15-n6"),
                                          ("singlecenter", "singlecenter-alpha_3-19-n6")])
def test_optima_with_round_trips_are_proven(family, name):
    # the published plans land the drone where it took off: mid-route, from the depot, three at one stop
    path = shared_path("data", "agatz_tspd", family, f"{name}.txt")
    problem = agatz.read_problem(path)
    result = solve_exact(problem, time_limit_s=30.0)
    ev = evaluate(problem, result.solution)
    published, _, round_trips, _ = tspd_exact.reference(path)
    assert round_trips
    assert result.status == "optimal" and ev.feasible
    assert ev.makespan_s == pytest.approx(published, rel=tspd_exact.MATCH_REL)
    assert any(s.launch == s.recovery for s in result.solution.sorties)


def test_optima_whose_truck_walks_are_proven():
    """Every published optimum of 5–13 nodes whose truck reaches a node twice (the depot included) is
    proven; all but the 3 that have an equal plan without one are walks in our plans too."""
    root = shared_path("data", "agatz_tspd")
    cases = [p for p in tspd_exact.cases(root) if int(p.stem.rsplit("-n", 1)[1]) <= 13 and tspd_exact.reference(p)[3]]
    assert len(cases) == 42
    rows = [tspd_exact.run_case(p, time_limit_s=30.0) for p in cases]
    assert all(r["status"] == "optimal" and r["feasible"] for r in rows)
    assert max(abs(r["rel_diff"]) for r in rows) <= tspd_exact.MATCH_REL
    assert sum(r["revisits"] for r in rows) >= 39


def test_summary_counts_matches_and_misses():
    rows = [{"nodes": 5, "status": "optimal", "runtime_s": 0.1, "rel_diff": 0.0, "published_revisits": False,
             "revisits": True},
            {"nodes": 5, "status": "optimal", "runtime_s": 0.3, "rel_diff": 0.02, "published_revisits": True,
             "revisits": False},
            {"nodes": 6, "status": "feasible", "runtime_s": 2.0, "rel_diff": None, "published_revisits": False,
             "revisits": False}]
    table = tspd_exact.summary(rows).splitlines()
    assert table[2] == "| 5 | 2 | 2 | 1 | 1 | 0 | 1 | 1 | 0.30 | 0.30 |"
    assert table[3] == "| 6 | 1 | 0 | 0 | 0 | 0 | 0 | 0 | 2.00 | 2.00 |"


def test_a_data_folder_without_the_set_is_an_error(tmp_path, capsys):
    assert tspd_exact.main(["--data", str(tmp_path), "--out", str(tmp_path / "out")]) == 2
    assert "no agatz_tspd/" in capsys.readouterr().err
