"""``truckdrone evaluate`` / ``show`` on the shared data, and their input errors (exit 2, one line)."""

import json

from truckdrone.cli.main import main
from tests.conftest import DATA, shared_path


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_evaluate_several_files_json(capsys):
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    files = [folder / "tbl_solutions_101_1_IP.csv", folder / "tbl_solutions_103_2_Heuristic.csv"]
    status, out, _ = run(capsys, "evaluate", folder, "--solution", files[0], "--solution", files[1], "--json")
    assert status == 0
    docs = json.loads(out)
    assert [d["solution"] for d in docs] == [str(f) for f in files]
    assert all(d["feasible"] and d["violations"] == [] for d in docs)
    assert abs(docs[0]["makespan_s"] - 3408.714786) < 1e-5
    assert docs[0]["n_drone_customers"] == 2 and docs[0]["n_truck_customers"] == 6


def test_evaluate_under_another_model_finds_violations(capsys):
    """The fixed-time model of file 101 allows 350 s; the 533.9-s sortie of this plan breaks it."""
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    status, out, _ = run(capsys, "evaluate", folder, "--solution", folder / "tbl_solutions_101_1_IP.csv",
                         "--energy", "fixed-time", "--json")
    doc = json.loads(out)[0]
    assert status == 0 and not doc["feasible"]
    assert any("endurance" in v for v in doc["violations"])


def test_show_prints_schedule_and_map(capsys, tmp_path):
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    png = tmp_path / "map.png"
    status, out, _ = run(capsys, "show", folder, "--solution", folder / "tbl_solutions_101_2_IP.csv", "--plot", png)
    assert status == 0
    assert "truck:" in out and "drone 2:" in out and "makespan" in out
    assert png.stat().st_size > 10_000


def test_missing_problem_folder(capsys, tmp_path):
    status, out, err = run(capsys, "evaluate", tmp_path / "nope", "--solution", tmp_path / "s.csv")
    assert status == 2 and out == ""
    assert err.startswith("error: ") and err.count("\n") == 1 and "nope" in err


def test_unknown_energy_model(capsys):
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    status, _, err = run(capsys, "evaluate", folder, "--solution", folder / "tbl_solutions_101_1_IP.csv",
                         "--energy", "warp-drive")
    assert status == 2 and "unknown energy model 'warp-drive'" in err
