"""``truckdrone compare``: every plan under every model, and one error line for bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest


from truckdrone.cli.loading import load_problem
from truckdrone.cli.main import main
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.solution import Solution, Sortie

SMALL = Path(__file__).resolve().parents[2] / "instances" / "examples" / "small-8.json"


def test_compare_json_re_evaluates_each_plan_under_each_model(capsys):
    models = ["mfstsp-nonlinear", "fixed-time"]
    assert main(["compare", str(SMALL), "--energy", ",".join(models), "--time-limit", "0.5", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["models"] == models and len(doc["evaluations"]) == 4
    for row in doc["evaluations"]:
        plan = doc["plans"][row["plan_model"]]
        solution = Solution(tuple(plan["truck_route"]), tuple(
            Sortie(s["drone"], s["launch"], tuple(s["customers"]), s["recovery"]) for s in plan["sorties"]))
        ev = evaluate(load_problem(SMALL, energy=row["eval_model"]), solution)
        assert row["makespan_s"] == pytest.approx(ev.makespan_s) and row["feasible"] == ev.feasible
        assert (row["drone_wh_per_delivery"] is None) == (row["eval_model"] == "fixed-time")


def test_compare_text_is_a_matrix(capsys):
    assert main(["compare", str(SMALL), "--energy", "linear,mfstsp-nonlinear", "--time-limit", "0.5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].split() == ["linear", "mfstsp-nonlinear"]
    assert [line.split()[0] for line in lines[2:4]] == ["linear", "mfstsp-nonlinear"]


@pytest.mark.parametrize("energy, message", [
    ("linear", "two or more models"),
    ("linear,linear", "named twice"),
    ("linear,nope", "unknown energy model 'nope'"),
])
def test_bad_model_lists_are_one_error_line(energy, message, capsys):
    assert main(["compare", str(SMALL), "--energy", energy, "--time-limit", "0.5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and message in err[0]
