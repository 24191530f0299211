"""``truckdrone energy tasks``: the JSON document of docs/cli.md §"energy", orders, and input errors."""

import json

import pytest

from truckdrone.instances.tasks_csv import EXAMPLES
from truckdrone.cli.main import main

SET_A = str(EXAMPLES / "baek_set_a.csv")
TABLE3 = str(EXAMPLES / "baek_table3.csv")


def run(capsys, *argv):
    status = main(["energy", "tasks", "--drone", "ar-drone-2", *argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_json_document(capsys):
    status, out, err = run(capsys, "--battery", "soc-aware", "--tasks", SET_A, "--json")
    assert status == 0 and err == ""
    doc = json.loads(out)
    assert doc["order"] == list("ABCDEF")
    assert set(doc) >= {"order", "tasks", "final_soc", "exhausted", "exhausted_during"}
    assert [t["task"] for t in doc["tasks"]] == doc["order"]
    for t in doc["tasks"]:
        assert set(t) == {"task", "speed_m_s", "energy_wh", "soc_before", "soc_after"}
        assert 1 <= t["speed_m_s"] <= 11 and t["energy_wh"] > 0 and 0 <= t["soc_after"] < t["soc_before"] <= 1
    for prev, nxt in zip(doc["tasks"], doc["tasks"][1:]):
        assert nxt["soc_before"] == prev["soc_after"]
    assert doc["final_soc"] == doc["tasks"][-1]["soc_after"]
    assert doc["exhausted"] is False and doc["exhausted_during"] is None


def test_best_and_worst_order_of_set_a(capsys):
    # Baek et al. (2018) §5.2.1: best F->E->B->D->C->A, worst its mirror (tests/energy/test_energy_tasks.py)
    best = json.loads(run(capsys, "--tasks", SET_A, "--order", "best", "--json")[1])
    worst = json.loads(run(capsys, "--tasks", SET_A, "--order", "worst", "--json")[1])
    assert "".join(best["order"]) == "FEBDCA" and "".join(worst["order"]) == "ACDBEF"
    assert best["final_soc"] > worst["final_soc"]


def test_table3_ideal_versus_soc_aware(capsys):
    # §5.2.2: energy summing leaves 15 %; the battery-aware pack is exhausted during B
    ideal = json.loads(run(capsys, "--battery", "ideal", "--tasks", TABLE3, "--order", "E,C,D,A,F,B", "--json")[1])
    aware = json.loads(run(capsys, "--battery", "soc-aware", "--tasks", TABLE3, "--order", "E,C,D,A,F,B",
                           "--json")[1])
    assert ideal["final_soc"] == pytest.approx(0.15, abs=0.001) and not ideal["exhausted"]
    assert aware["exhausted"] is True and aware["exhausted_during"] == "B"
    assert aware["final_soc"] < 0.05


def test_text_output(capsys):
    status, out, _ = run(capsys, "--tasks", TABLE3)
    assert status == 0 and out.splitlines()[0].split()[0] == "task"
    assert "final SoC" in out.splitlines()[-1]


def write(tmp_path, text):
    path = tmp_path / "tasks.csv"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("text, expected", [
    ("task,payload_g\nA,100\n", "line 1, field 'distance_m': missing column 'distance_m'"),
    ("task,payload_g,distance_m\nA,100,100\nB,heavy,200\n", "line 3, field 'payload_g': 'heavy' is not a number"),
    ("task,payload_g,distance_m\nA,-5,100\n", "line 2, field 'payload_g': payload must be a non-negative"),
    ("task,payload_g,distance_m\nA,100,0\n", "line 2, field 'distance_m'"),
    ("task,payload_g,distance_m\nA,100,100\nA,200,100\n", "line 3, field 'task': task 'A' already defined"),
    ("task,payload_g,distance_m\nA,100\n", "line 2, field 'distance_m'"),
    ("# nothing\n", "empty file"),
    ("task,payload_g,distance_m\n", "no tasks"),
])
def test_bad_csv_exit_2(capsys, tmp_path, text, expected):
    path = write(tmp_path, text)
    status, out, err = run(capsys, "--tasks", path)
    assert status == 2 and out == ""
    assert err.startswith(f"error: {path}") and expected in err and err.count("\n") == 1


def test_other_input_errors_exit_2(capsys, tmp_path):
    status, _, err = run(capsys, "--tasks", str(tmp_path / "missing.csv"))
    assert status == 2 and "missing.csv" in err
    status, _, err = run(capsys, "--tasks", SET_A, "--order", "A,B,C,D,E,Z")
    assert status == 2 and "unknown task 'Z'" in err
    status, _, err = run(capsys, "--tasks", write(tmp_path, "task,payload_g,distance_m\nA,900,100\n"))
    assert status == 2 and "exceeds the capacity" in err
    status, _, err = run(capsys, "--tasks", SET_A, "--speed-step", "0")
    assert status == 2 and "speed" in err
    status, _, err = run(capsys, "--tasks", SET_A, "--speed-step", "1e-9")      # asked for 74.5 GiB
    assert status == 2 and err.strip() == ("error: speed-step: 1e-09 m/s gives 1e+10 speeds from 1.0 to 11.0 m/s; "
                                           "at most 1000 (each is flown for every task)")
    status, _, err = run(capsys, "--tasks", SET_A, "--model", "fixed-time")
    assert status == 2 and "no power curve" in err


def test_best_order_of_too_many_tasks_is_refused_at_once(capsys, tmp_path):
    from truckdrone.energy.tasks import SEARCH_MAX_TASKS

    path = tmp_path / "many.csv"
    path.write_text("task,payload_g,distance_m\n" + "".join(f"T{i},50,{100 + i}\n" for i in range(SEARCH_MAX_TASKS + 1)))
    code, out, err = run(capsys, "--tasks", str(path), "--order", "best")
    assert code == 2 and out == ""
    assert err.strip() == (f"error: tasks: {SEARCH_MAX_TASKS + 1} tasks: the best and worst orders are searched for "
                           f"at most {SEARCH_MAX_TASKS} (a round of the search scores about 1.5 n² orders of n tasks)")
