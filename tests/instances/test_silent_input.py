"""Input that used to be accepted silently is refused with file, line and field; a byte-order mark is read alike everywhere.

Each tiny bad file in ``tests/data/bad/<reader>/`` breaks one rule of a valid
file beside it (or of ``tests/data/mfstsp_tiny``).
"""

from __future__ import annotations

import json
import math
import re
import shutil

import numpy as np
import pytest

from tests.conftest import DATA
from truckdrone import instances
from truckdrone.cli.main import main
from truckdrone.energy.errors import FormatError, InputError
from truckdrone.instances import agatz, cheng, murray_chu
from truckdrone.instances.json_format import problem_from_dict
from truckdrone.instances.mfstsp import read_locations, read_truck_times, read_vehicles
from truckdrone.instances.multitrip_json import read_multitrip_json
from truckdrone.instances.tasks_csv import read_tasks_csv
from truckdrone.routing.model import Model

BAD = DATA / "bad"
MR, JS, MT = BAD / "mfstsp", BAD / "json", BAD / "multitrip_json"
TINY = DATA / "mfstsp_tiny"
BOM = "\ufeff"


def _raises(fn, path, line, field, message):
    with pytest.raises(FormatError) as info:
        fn(path)
    err = info.value
    assert err.path == str(path)
    assert (err.line, err.field) == (line, field), str(err)
    assert re.search(message, str(err)), str(err)
    return err


# --- 1. a duplicated (i, j) row of the truck travel times -------------------------------------------

def test_duplicate_truck_pair_names_both_lines():
    _raises(lambda p: read_truck_times(p, 4), MR / "truck_duplicate_pair.csv", 18, "from location i",
            r"second row for the leg 1 → 2 \(the first is line 8\)")


# --- 2. UAV rows of a vehicle file that differ --------------------------------------------------------

@pytest.mark.parametrize("name, line, field, message", [
    ("vehicles_uav_rows_differ.csv", 6, "cruiseSpeed",
     r"UAV 4 has cruiseSpeed 20\.0 but the first UAV row \(line 4, UAV 2\) has 31\.2928"),
    ("vehicles_uav_range_differs.csv", 7, "range",
     r"UAV 5 has range 'high' but the first UAV row \(line 4, UAV 2\) has 'low'"),
])
def test_uav_rows_must_be_alike(name, line, field, message):
    _raises(read_vehicles, MR / name, line, field, message)


# --- 3. non-finite numbers in CSV fields --------------------------------------------------------------

@pytest.mark.parametrize("reader, name, line, field, text", [
    (read_vehicles, "vehicles_service_inf.csv", 4, "serviceTime", "inf"),
    (read_vehicles, "vehicles_truck_service_overflow.csv", 3, "serviceTime", "1e400"),
    (read_locations, "locations_altitude_nan.csv", 3, "altMeters", "nan"),
])
def test_non_finite_csv_numbers(reader, name, line, field, text):
    _raises(reader, MR / name, line, field, rf"'{text}' is not a finite number")


def _edited(tmp_path, source, old, new, name=None):
    text = source.read_text()
    assert old in text
    path = tmp_path / (name or source.name)
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("value", ["inf", "-Infinity", "1e400", "NaN"])
def test_non_finite_numbers_in_every_csv_reader(tmp_path, value):
    """Every reader parses through ``instances.fields.parse_number``; its refusal names the field."""
    cases = [
        (lambda p: read_truck_times(p, 4), TINY / "tbl_truck_travel_data_PG.csv", "0, 1, 202.616920",
         f"0, 1, {value}", 3, "time [sec]"),
        (lambda p: murray_chu.read_nodes(p), DATA / "murray_chu_tiny" / "nodes.csv", None, None, 2, "x"),
        (cheng.read_cheng, BAD / "cheng" / "instance_valid.txt", "1\t100\t0\t0.5", f"1\t100\t0\t{value}", 5, "demand"),
        (agatz.read_instance, BAD / "agatz" / "instance_valid.txt", "30.0 40.0 loc1", f"{value} 40.0 loc1", 9,
         "x of node 1"),
    ]
    for k, (reader, source, old, new, line, field) in enumerate(cases):
        folder = tmp_path / str(k)
        folder.mkdir()
        if old is None:  # Murray & Chu nodes: replace the x of node 1
            rows = source.read_text().splitlines()
            parts = rows[1].split(",")
            parts[1] = value
            rows[1] = ",".join(parts)
            path = folder / source.name
            path.write_text("\n".join(rows) + "\n")
        else:
            path = _edited(folder, source, old, new)
        _raises(reader, path, line, field, rf"'{re.escape(value)}' is not a finite number")


def test_agatz_maxfly_infinity_still_means_unlimited(tmp_path):
    path = _edited(tmp_path, BAD / "agatz" / "instance_valid.txt", "0.0 20.0 loc3", "0.0 20.0 loc3\n#MAXFLY Infinity")
    assert math.isinf(agatz.read_instance(path).max_fly_s)


# --- 4. JSON numbers that overflow to infinity --------------------------------------------------------

@pytest.mark.parametrize("reader, name, line, field", [
    (instances.read_problem, JS / "problem_overflow.json", 7, "nodes[1].parcel_kg"),
    (instances.read_solution, JS / "solution_overflow.json", 14, "objective_s"),
    (read_multitrip_json, MT / "problem_overflow.json", 5, "customers[1].due_s"),
])
def test_json_overflow_is_refused_with_its_key(reader, name, line, field):
    _raises(reader, name, line, field, r"1e400 is too large in magnitude for a number")


def test_json_integer_beyond_a_double_is_refused_with_its_key(tmp_path):
    path = _edited(tmp_path, JS / "problem_valid.json", '"parcel_kg": 0.5', '"parcel_kg": 1' + "0" * 400)
    _raises(instances.read_problem, path, None, "nodes[2].parcel_kg", r"integer is too large in magnitude")


def test_json_document_in_memory_with_infinity_is_refused():
    doc = json.loads((JS / "problem_valid.json").read_text())
    doc["nodes"][1]["parcel_kg"] = math.inf
    with pytest.raises(FormatError, match=r"field 'nodes\[1\]\.parcel_kg': must be a finite number, got inf"):
        problem_from_dict(doc)


# --- 5. latitudes and longitudes out of range ---------------------------------------------------------

@pytest.mark.parametrize("name, field, message", [
    ("problem_latitude_200.json", "depot", r"latitude 200\.0 is outside \[-90, 90\]"),
    ("problem_longitude_200.json", "customers[1].point", r"longitude 200\.0 is outside \[-180, 180\]"),
])
def test_multitrip_latlon_range(name, field, message):
    _raises(read_multitrip_json, MT / name, None, field, message)


def test_json_problem_names_the_coordinate_out_of_range():
    doc = json.loads((JS / "problem_valid.json").read_text())
    doc["coordinates"] = "latlon"
    doc["nodes"] = [{"id": n["id"], "lat": 47.6, "lon": -122.3 + 0.01 * n["id"], **{k: v for k, v in n.items()
                     if k not in ("id", "x", "y")}} for n in doc["nodes"]]
    doc["truck"] = {"speed_m_s": 10.0}
    problem_from_dict(doc)
    doc["nodes"][2]["lon"] = 200.0
    with pytest.raises(FormatError, match=r"field 'nodes\[2\]\.lon': longitude 200\.0 is outside \[-180, 180\]"):
        problem_from_dict(doc)
    doc["nodes"][2]["lon"], doc["nodes"][3]["lat"] = -122.3, -91.0
    with pytest.raises(FormatError, match=r"field 'nodes\[3\]\.lat': latitude -91\.0 is outside \[-90, 90\]"):
        problem_from_dict(doc)


def test_model_builder_latlon_range():
    m = Model(coordinates="latlon")
    with pytest.raises(InputError, match=r"depot x: latitude 200\.0 is outside \[-90, 90\]"):
        m.add_depot(200.0, 0.0)
    m.add_depot(47.6, -122.3)
    with pytest.raises(InputError, match=r"customer 1 y: longitude -181\.0 is outside \[-180, 180\]"):
        m.add_customer(47.6, -181.0)
    assert m.add_customer(47.6, -122.2) == 1
    Model().add_depot(200.0, 5000.0)  # planar coordinates have no range


# --- 6. a UTF-8 byte-order mark is read like its absence ----------------------------------------------

def _problem_key(p):
    truck = None if p.truck_time_s is None else p.truck_time_s.tolist()
    return (p.name, truck, p.parcel_kg.tolist(), [u.id for u in p.uavs], p.uavs[0].type.time_s.tolist())


def _copy(source, target):
    if source.is_dir():
        shutil.copytree(source, target)
    else:
        shutil.copy(source, target)
    return target


def _with_bom(path):
    for f in ([path] if path.is_file() else sorted(path.iterdir())):
        f.write_bytes(BOM.encode() + f.read_bytes())
    return path


PROBLEM = instances.read_problem
READERS = {
    "mfstsp folder": (TINY, PROBLEM, _problem_key),
    "murray-chu folder": (DATA / "murray_chu_tiny", PROBLEM, _problem_key),
    "agatz instance": (BAD / "agatz" / "instance_valid.txt", PROBLEM, _problem_key),
    "cheng": (BAD / "cheng" / "instance_valid.txt", PROBLEM, _problem_key),
    "json problem": (JS / "problem_valid.json", PROBLEM, _problem_key),
    "multitrip json": (MT / "problem_valid.json", PROBLEM, _problem_key),
    "json solution": (JS / "solution_valid.json", instances.read_solution, lambda r: (r.format, r.solution)),
    "tbl_solutions": (MR / "tbl_solutions_valid.csv", instances.read_solution,
                      lambda r: (r.format, r.solution, r.objective_s, r.problem_options)),
    "tbl_solutions vds": (BAD / "mfstsp_vds" / "tbl_solutions_valid.csv", instances.read_solution,
                          lambda r: (r.format, r.solution, r.problem_options)),
    "agatz solution": (BAD / "agatz" / "solution_valid.txt", instances.read_solution,
                       lambda r: (r.format, r.solution, r.objective_s)),
    "tasks csv": (instances.tasks_csv.EXAMPLES / "baek_set_a.csv", read_tasks_csv, list),
}


@pytest.mark.parametrize("name", sorted(READERS))
def test_byte_order_mark_is_accepted_by_every_reader(tmp_path, name):
    source, reader, key = READERS[name]
    (tmp_path / "plain").mkdir()
    (tmp_path / "bom").mkdir()
    plain = _copy(source, tmp_path / "plain" / source.name)
    marked = _with_bom(_copy(source, tmp_path / "bom" / source.name))
    assert marked.is_dir() or marked.read_bytes().startswith(BOM.encode())
    assert key(reader(marked)) == key(reader(plain))


def test_byte_order_mark_then_bad_field_keeps_the_line_number(tmp_path):
    path = _with_bom(_copy(MR / "vehicles_service_inf.csv", tmp_path / "v.csv"))
    _raises(read_vehicles, path, 4, "serviceTime", r"'inf' is not a finite number")


def test_undecodable_byte_names_the_line(tmp_path):
    path = tmp_path / "c.txt"
    path.write_bytes((BAD / "cheng" / "instance_valid.txt").read_bytes().replace(b"#Node", b"#N\xf6de"))
    _raises(cheng.read_cheng, path, 3, None, r"not UTF-8 text")


@pytest.mark.parametrize("reader", [cheng.read_cheng, agatz.read_instance, read_multitrip_json])
def test_a_folder_or_missing_file_is_a_format_error(tmp_path, reader):
    folder = tmp_path / "plan.json"
    folder.mkdir()
    with pytest.raises(FormatError, match=r"plan\.json: is a folder, not a file"):
        reader(folder)
    with pytest.raises(FormatError, match=r"absent\.json: no such file"):
        reader(tmp_path / "absent.json")


# --- 7. a multi-trip plan that leaves customers unserved ----------------------------------------------

def test_cli_evaluate_multitrip_plan_missing_customers_is_infeasible(tmp_path, capsys):
    problem = MT / "problem_valid.json"
    plan = tmp_path / "plan.json"
    assert main(["solve", str(problem), "--method", "exact", "--time-limit", "10", "--out", str(plan), "--quiet"]) == 0
    doc = json.loads(plan.read_text())
    assert len({c for t in doc["trips"] for c in t["customers"]}) == 2
    doc["trips"] = [dict(t, customers=t["customers"][:1]) for t in doc["trips"][:1]]
    doc.pop("feasible", None)
    doc.pop("objective_s", None)
    partial = tmp_path / "partial.json"
    partial.write_text(json.dumps(doc))
    capsys.readouterr()
    main(["evaluate", str(problem), "--solution", str(partial), "--json"])
    report = json.loads(capsys.readouterr().out)
    report = report[0] if isinstance(report, list) else report
    assert report["feasible"] is False
    assert any("is not served" in v for v in report["violations"])


# --- the command line: one error line, status 2 -------------------------------------------------------

def _cli_error(capsys, argv):
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    assert "Traceback" not in err[0]
    return err[0]


def test_cli_duplicate_truck_pair(tmp_path, capsys):
    folder = _copy(TINY, tmp_path / "p")
    shutil.copy(MR / "truck_duplicate_pair.csv", folder / "tbl_truck_travel_data_PG.csv")
    line = _cli_error(capsys, ["solve", str(folder), "--time-limit", "2", "--quiet"])
    assert "tbl_truck_travel_data_PG.csv, line 18" in line and "the first is line 8" in line


def test_cli_service_time_inf(tmp_path, capsys):
    folder = _copy(TINY, tmp_path / "p")
    shutil.copy(MR / "vehicles_service_inf.csv", folder / "tbl_vehicles_101.csv")
    line = _cli_error(capsys, ["solve", str(folder), "--time-limit", "2", "--quiet"])
    assert "tbl_vehicles_101.csv, line 4, field 'serviceTime'" in line and "not a finite number" in line


def test_cli_json_overflow_and_latitude(capsys):
    line = _cli_error(capsys, ["solve", str(JS / "problem_overflow.json"), "--time-limit", "2", "--quiet"])
    assert "field 'nodes[1].parcel_kg'" in line and "1e400" in line
    line = _cli_error(capsys, ["solve", str(MT / "problem_latitude_200.json"), "--time-limit", "2", "--quiet"])
    assert "field 'depot'" in line and "latitude 200.0" in line
