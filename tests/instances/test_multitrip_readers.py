"""Readers of multi-trip instances (JSON, Cheng Set A, Murray & Raj drone-only) and the CLI module."""

from __future__ import annotations

import json
import re
import math
from types import SimpleNamespace

import numpy as np
import pytest

from conftest import DATA, shared_path
from truckdrone.energy import preset
from truckdrone.energy.errors import InputError
from truckdrone.energy.specs import LB_TO_KG
from truckdrone.instances.cheng import read_cheng
from truckdrone.energy.errors import FormatError
from truckdrone.instances.mfstsp_multitrip import read_mfstsp_multitrip
from truckdrone.instances.multitrip_json import read_multitrip_json
from truckdrone.cli.main import main
from truckdrone.routing.multitrip import solve

CHENG = """CustNum\t2
DroneNum\t1
#Node\tX_coor\tY_coor\tDemand\tReadyTime\tDueTime
0\t0\t0\t0.0\t0\t\t2000
1\t100\t0\t0.5\t100\t\t900
2\t0\t200\t0.7\t0\t\t1500
3\t0\t0\t0.0\t0\t\t2000
"""


def _doc(**changes):
    doc = {"format": "truckdrone-multitrip", "version": 1, "name": "tiny", "depot": [0, 0],
           "customers": [{"id": 11, "point": [800, 0], "parcel_kg": 0.4, "service_s": 30},
                         {"id": 12, "point": [0, 900], "parcel_kg": 0.3, "ready_s": 100, "due_s": 2000},
                         {"id": 13, "point": [-700, -300], "parcel_kg": 0.6}],
           "fleet": [{"name": "small", "count": 2, "preset": "zhang-small", "energy": "rh", "capacity_kg": 1.2,
                      "max_parcels": 2, "turnaround_s": 90}],
           "objective": ["makespan", "energy"]}
    doc.update(changes)
    return doc


def _write(tmp_path, text, name="p.json"):
    path = tmp_path / name
    path.write_text(text if isinstance(text, str) else json.dumps(text))
    return path


def test_json_reads_and_solves(tmp_path):
    problem = read_multitrip_json(_write(tmp_path, _doc()))
    assert problem.n_customers == 3 and problem.node_ids == (0, 11, 12, 13)
    assert problem.objective == ("makespan", "energy")
    cls = problem.fleet[0]
    assert cls.count == 2 and cls.max_parcels == 2 and cls.turnaround_s == 90
    assert cls.battery == preset("zhang-small").battery
    assert problem.ready_s[2] == 100 and problem.due_s[2] == 2000 and math.isinf(problem.due_s[1])
    # leg 0 -> 11: 800 m at the preset's cruise speed, climb and descent to its cruise altitude
    d = preset("zhang-small").drone
    assert cls.time_s[0, 1] == pytest.approx(800 / d.cruise_speed_m_s + d.cruise_altitude_m / d.takeoff_speed_m_s
                                             + d.cruise_altitude_m / d.landing_speed_m_s)
    result = solve(problem, method="exact", time_limit_s=10)
    assert result.status == "optimal" and result.evaluation.feasible


@pytest.mark.parametrize("change, message", [
    ({"format": "other"}, "format"),
    ({"customers": []}, "no customer"),
    ({"customers": [{"id": 1, "point": [1, 2, 3], "parcel_kg": 1}]}, "point"),
    ({"customers": [{"id": 1, "point": [1, 2]}]}, "parcel_kg"),
    ({"fleet": [{"count": 1, "preset": "nope", "energy": "rh"}]}, "unknown drone preset"),
    ({"fleet": [{"count": 1, "preset": "zhang-small", "energy": "nope"}]}, "unknown energy model"),
    ({"fleet": [{"count": 0, "preset": "zhang-small", "energy": "rh"}]}, "count"),
    ({"objective": ["time"]}, "objective"),
])
def test_json_bad_input(tmp_path, change, message):
    with pytest.raises(FormatError, match=message):
        read_multitrip_json(_write(tmp_path, _doc(**change)))


def test_json_syntax_error_names_the_line(tmp_path):
    with pytest.raises(FormatError, match=r"p.json, line 2"):
        read_multitrip_json(_write(tmp_path, '{"format":\n ]'))


def test_cheng_reader(tmp_path):
    problem = read_cheng(_write(tmp_path, CHENG, "c.txt"))
    assert problem.n_customers == 2 and problem.n_drones == 1
    assert problem.horizon_s == 2000 and problem.ready_s[1] == 100 and problem.due_s[2] == 1500
    cls = problem.fleet[0]
    # one coordinate unit = 10 m at 10 m/s: arc time = Euclidean distance [s]
    assert cls.time_s[0, 2] == pytest.approx(200.0)
    assert cls.model.name == "rh" and cls.battery.usable_j == pytest.approx(270 * 3600)
    # rh hover power with W = m = 1.5 kg, h = 6, zeta = 0.0064 m^2, rho = 1.204: (3 g)^1.5 / sqrt(2 rho h zeta)
    expected = (3.0 * 9.81) ** 1.5 / math.sqrt(2 * 1.204 * 6 * 0.0064)
    assert float(cls.model.hover_power_w(0.0)) == pytest.approx(expected, rel=1e-12)
    result = solve(problem, method="exact", time_limit_s=10)
    assert result.status == "optimal" and result.evaluation.feasible


@pytest.mark.parametrize("text, message", [
    (CHENG.replace("CustNum\t2\n", ""), "CustNum"),
    (CHENG.replace("1\t100\t0\t0.5", "1\t100\t0"), "line 5.*6 fields"),
    (CHENG.replace("0.5\t100\t\t900", "0.5\t1000\t\t900"), "line 5.*ready time"),
    (CHENG.replace("2\t0\t200", "5\t0\t200"), "line 6.*numbered"),
    (CHENG.replace("0.7", "x"), "line 6.*demand"),
    (CHENG.replace("3\t0\t0\t0.0", "3\t5\t0\t0.0"), "repeat the depot"),
])
def test_cheng_bad_input(tmp_path, text, message):
    with pytest.raises(FormatError, match=message):
        read_cheng(_write(tmp_path, text, "c.txt"))


def test_cheng_set_a_file():
    path = shared_path("data", "cheng_drp_a", "Set_A1_Cust_10_1.txt")
    problem = read_cheng(path)
    assert problem.n_customers == 10 and problem.n_drones == 2 and problem.horizon_s == 3242
    result = solve(problem, method="exact", time_limit_s=20)
    assert result.status == "optimal" and result.evaluation.feasible


def test_mfstsp_drone_only():
    problem = read_mfstsp_multitrip(DATA / "mfstsp_tiny", 101)
    cls = problem.fleet[0]
    assert cls.count == 4 and cls.capacity_kg == pytest.approx(5 * LB_TO_KG)
    assert cls.battery.usable_j == 457503 and np.all(problem.service_s[1:] == 60)
    # docs/formats.md §"Drone leg times": TT = 50/15.6464 + 180/360, LT = 50/7.8232 on every leg
    assert cls.takeoff_s[0, 1] == pytest.approx(3.695623, abs=1e-6)
    assert cls.landing_s[0, 1] == pytest.approx(6.391247, abs=1e-6)
    result = solve(problem, method="exact", time_limit_s=10)
    assert 3 in result.solution.unserved          # 12 lb > 5 lb
    assert result.status == "infeasible"
    assert [v for v in result.evaluation.violations if "not served" in v] == [
        f"customer {problem.node_ids[c]} is not served: no drone class can serve it, even alone "
        f"(parcel {problem.parcel_kg[c]:.3f} kg)" for c in result.solution.unserved]


def test_cli_run(tmp_path, capsys):
    out = tmp_path / "out.json"
    path = _write(tmp_path, _doc())
    status = main(["solve", str(path), "--method", "exact", "--time-limit", "10", "--out", str(out), "--json", "--quiet"])
    report = json.loads(capsys.readouterr().out)
    assert status == 0
    for key in ("objective_s", "feasible", "status", "bound_s", "runtime_s", "truck_route", "sorties", "trips",
                "n_drone_customers", "n_truck_customers", "objectives", "problem_class"):
        assert key in report
    assert report["truck_route"] == [] and report["sorties"] == [] and report["n_truck_customers"] == 0
    assert report["n_drone_customers"] == 3 and report["status"] == "optimal"
    assert report["problem_class"] == "multitrip"
    assert sorted(c for t in report["trips"] for c in t["customers"]) == [1, 2, 3]
    assert {t["drone"] for t in report["trips"]} <= {1, 2, 3}       # drones numbered from 1, as everywhere
    # the plan written with --out is a solution file that evaluate reads back
    assert main(["evaluate", str(path), "--solution", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)[0]["makespan_s"] == pytest.approx(report["objective_s"])
    # the text schedule names each trip's customers in flight order, as the trip lines below it do
    assert main(["show", str(path), "--solution", str(out)]) == 0
    text = capsys.readouterr().out
    for t in report["trips"]:
        stops = f"0 -> {','.join(map(str, t['customers']))} -> 0"
        assert re.search(rf"^ +[0-9.]+ - +[0-9.]+  trip +{re.escape(stops)}$", text, flags=re.M), text
    assert main(["solve", str(path), "--energy", "linear"]) == 2
    assert "--energy" in capsys.readouterr().err
    assert main(["solve", str(tmp_path / "missing.json")]) == 2
    assert "missing.json" in capsys.readouterr().err
