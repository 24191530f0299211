"""``truckdrone solve``: JSON contract, written files, and input errors."""

import json
import os

import pytest

from truckdrone.instances import examples_path
from truckdrone.cli.main import main
from tests.conftest import shared_path

KEYS = {"objective_s", "feasible", "status", "bound_s", "runtime_s", "truck_route", "sorties",
        "n_drone_customers", "n_truck_customers"}


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_solve_example_writes_json_that_evaluates(capsys, tmp_path):
    out = tmp_path / "plan.json"
    status, text, _ = run(capsys, "solve", examples_path("small-8"), "--time-limit", "1", "--drones", "2",
                          "--out", out, "--json", "--quiet")
    assert status == 0
    doc = json.loads(text)
    assert KEYS <= set(doc)
    assert doc["feasible"] and doc["status"] == "feasible" and doc["bound_s"] is None
    assert doc["truck_route"][0] == 0 and doc["truck_route"][-1] == 9
    assert doc["n_drone_customers"] + doc["n_truck_customers"] == 8
    status, text, _ = run(capsys, "evaluate", examples_path("small-8"), "--solution", out, "--drones", "2", "--json")
    again = json.loads(text)[0]
    assert again["feasible"] and again["makespan_s"] == pytest.approx(doc["objective_s"], abs=1e-6)


def test_solve_mfstsp_writes_tbl_solutions(capsys, tmp_path):
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    csv = tmp_path / "tbl_solutions_101_2_Heuristic.csv"
    status, text, _ = run(capsys, "solve", folder, "--drones", "2", "--time-limit", "1", "--quiet",
                          "--write-mfstsp-solution", csv, "--json")
    assert status == 0
    doc = json.loads(text)
    assert doc["sustainability"]["truck"]["energy_wh"] > 0
    status, text, _ = run(capsys, "evaluate", folder, "--solution", csv, "--json")
    again = json.loads(text)[0]
    assert again["feasible"] and again["makespan_s"] == pytest.approx(doc["objective_s"], abs=1e-5)


def test_solve_exact_reports_a_bound(capsys):
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    status, text, _ = run(capsys, "solve", folder, "--method", "exact", "--time-limit", "60", "--json")
    doc = json.loads(text)
    assert status == 0 and doc["status"] == "optimal"
    # docs/rules.md §"The least schedule" and the archive: 101, 1 UAV, proven optimum 3408.714786 s
    assert doc["objective_s"] == pytest.approx(3408.714786, abs=1e-3)
    assert doc["bound_s"] <= doc["objective_s"] + 1e-6


def test_solve_heuristic_with_a_bound(capsys):
    status, text, _ = run(capsys, "solve", examples_path("small-8"), "--time-limit", "11", "--drones", "2",
                          "--bound", "10", "--json", "--quiet")
    doc = json.loads(text)
    assert status == 0 and doc["feasible"]
    assert 0.5 * doc["objective_s"] < doc["bound_s"] <= doc["objective_s"]
    assert doc["status"] in ("optimal", "feasible")
    assert (doc["status"] == "optimal") == (doc["bound_s"] >= doc["objective_s"] * (1 - 1e-6))


def test_solve_multitrip_cheng(capsys):
    path = shared_path("data", "cheng_drp_a", "Set_A1_Cust_10_1.txt")
    status, text, _ = run(capsys, "solve", path, "--problem", "multitrip", "--time-limit", "20", "--json")
    doc = json.loads(text)
    assert status == 0 and doc["feasible"] and doc["problem_class"] == "multitrip"
    assert doc["sorties"] == [] and doc["truck_route"] == []
    assert sorted(c for t in doc["trips"] for c in t["customers"]) == list(range(1, 11))


@pytest.mark.parametrize("argv, needle", [
    (["--energy", "nope"], "unknown energy model 'nope'"),
    (["--time-limit", "-1"], "--time-limit must be positive"),
    (["--drones", "0"], "--drones must be 1..10000, got 0"),
    (["--drones", "100000"], "--drones must be 1..10000, got 100000"),
    (["--problem", "fstsp", "--drones", "2"], "--problem fstsp has one drone"),
    (["--bound", "0", "--time-limit", "1"], "--bound must be a positive time limit"),
])
def test_solve_bad_options(capsys, argv, needle):
    status, out, err = run(capsys, "solve", examples_path("small-8"), *argv)
    assert status == 2 and out == ""
    assert err.startswith("error: ") and needle in err and err.count("\n") == 1


def test_solve_missing_file(capsys, tmp_path):
    status, _, err = run(capsys, "solve", tmp_path / "missing.json")
    assert status == 2 and "missing.json" in err


def test_a_sortie_table_over_the_memory_budget_is_refused_before_it_is_built(capsys, monkeypatch, tmp_path):
    monkeypatch.delenv("TRUCKDRONE_MAX_MEMORY_GIB", raising=False)
    out = tmp_path / "plan.json"
    code = main(["solve", str(examples_path("uniform-20.json")), "--max-memory", "1e-5", "--time-limit", "2",
                 "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert err[0].startswith("error: sortie table: 22 nodes need") and "--max-memory" in err[0]
    assert not out.exists()
    assert "TRUCKDRONE_MAX_MEMORY_GIB" not in os.environ   # the option holds for its command only
    monkeypatch.setenv("TRUCKDRONE_MAX_MEMORY_GIB", "lots")
    assert main(["solve", str(examples_path("uniform-20.json")), "--time-limit", "2"]) == 2
    assert "TRUCKDRONE_MAX_MEMORY_GIB: expected a number" in capsys.readouterr().err


def test_the_bound_is_part_of_the_time_limit(capsys):
    status, _, err = run(capsys, "solve", examples_path("small-8"), "--time-limit", "5", "--bound", "5")
    assert status == 2 and err.strip() == ("error: --bound 5: the bound's time is part of --time-limit 5; "
                                           "give it less")
