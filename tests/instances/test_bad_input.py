"""Malformed inputs: each file in tests/data/bad breaks one rule and gets a precise error (file, line, field).

Customers served twice or never are well-formed decisions: the evaluator reports them as violations.
"""

import re

import pytest

from truckdrone.energy.errors import InputError
from truckdrone.instances import detect_format, read_problem, read_solution
from truckdrone.energy.errors import FormatError, SolutionError
from truckdrone.instances.mfstsp import read_locations, read_truck_times, read_vehicles
from truckdrone.routing.evaluate import evaluate
from tests.conftest import DATA

BAD = DATA / "bad"
MR, JS = BAD / "mfstsp", BAD / "json"


def _raises(fn, path, line, field, message, cls=FormatError):
    with pytest.raises(cls) as info:
        fn(path)
    err = info.value
    assert err.path == str(path)
    assert (err.line, err.field) == (line, field)
    assert re.search(message, str(err)), str(err)
    assert str(err).startswith(str(path))
    return err


@pytest.mark.parametrize("name, line, field, message", [
    ("locations_missing_column.csv", 4, None, r"expected at least 6 fields .*, got 5"),
    ("locations_extra_columns.csv", 3, None, r"expected at most 10 fields, got 11"),
    ("locations_non_numeric.csv", 4, "latDeg", r"'47\.6x' is not a number"),
    ("locations_negative_weight.csv", 5, "parcelWtLbs", r"customer 3 has a negative parcel weight -2\.0 lb"),
    ("locations_no_depot.csv", 2, "nodeType", r"no depot: node 0 must have nodeType 0 \(the depot\), got 1"),
    ("locations_duplicate_id.csv", 4, "nodeID", r"duplicate node id 1$"),
])
def test_mfstsp_locations(name, line, field, message):
    _raises(read_locations, MR / name, line, field, message)


@pytest.mark.parametrize("name, line, field, message", [
    ("truck_negative_time.csv", 8, "time [sec]", r"negative travel time -5\.0"),
    ("truck_unknown_node.csv", 8, "to location j", r"node 7 is not in tbl_locations\.csv \(0\.\.3\)"),
])
def test_mfstsp_truck_times(name, line, field, message):
    _raises(lambda p: read_truck_times(p, 4), MR / name, line, field, message)


@pytest.mark.parametrize("name, line, field, message", [
    ("vehicles_missing_truck.csv", None, None, r"no truck row \(vehicleType 1\)"),
    ("vehicles_duplicate_id.csv", 6, "vehicleID", r"duplicate vehicleID 3 \(first on line 5\)"),
    ("vehicles_unknown_type.csv", 4, "vehicleType", r"vehicleType must be 1 \(truck\) or 2 \(UAV\), got 3"),
])
def test_mfstsp_vehicle_file(name, line, field, message):
    _raises(read_vehicles, MR / name, line, field, message)


def test_mfstsp_unknown_vehicle_file_and_too_many_uavs():
    folder = DATA / "mfstsp_tiny"
    with pytest.raises(FormatError, match=r"tbl_vehicles_105\.csv: vehicle file tbl_vehicles_105\.csv not found"):
        read_problem(folder, vehicles=105)
    with pytest.raises(FormatError, match=r"tbl_vehicles_101\.csv: 5 UAVs requested but the file has 4 UAV rows"):
        read_problem(folder, vehicles=101, n_uavs=5)


@pytest.fixture(scope="module")
def mr_problem():
    return read_problem(DATA / "mfstsp_tiny", vehicles=101)


def test_mfstsp_valid_solution_is_feasible(mr_problem):
    ev = evaluate(mr_problem, read_solution(MR / "tbl_solutions_valid.csv", mr_problem).solution)
    assert ev.feasible and ev.makespan_s == pytest.approx(1105.653309, abs=1e-6)  # the file's own objective


@pytest.mark.parametrize("name, line, message", [
    ("solution_recovered_before_launch.csv", 16, r"UAV 2 is recovered without being launched"),
    ("solution_unknown_node.csv", None, r"UAV 2: node 7 does not exist \(nodes 0\.\.4\)"),
    ("solution_unknown_uav.csv", None, r"UAV 5 is not among the problem's drones \[2\]"),
])
def test_mfstsp_solution_errors(mr_problem, name, line, message):
    _raises(lambda p: read_solution(p, mr_problem), MR / name, line, None, message, SolutionError)


@pytest.mark.parametrize("name, violation", [
    ("solution_customer_twice.csv", "customer 2 is served 2 times"),
    ("solution_customer_never.csv", "customer 2 is never served"),
])
def test_mfstsp_solution_coverage_violations(mr_problem, name, violation):
    ev = evaluate(mr_problem, read_solution(MR / name, mr_problem).solution)
    assert not ev.feasible and ev.violations == (violation,)


@pytest.mark.parametrize("name, line, field, message", [
    ("problem_unknown_key.json", None, "nodes[2].weight_kg",
     r"unknown key; allowed here: drone_eligible, id, parcel_kg, service_s, x, y"),
    ("problem_unknown_version.json", None, "version", r"version 2 is not supported \(this reader knows version 1\)"),
    ("problem_wrong_format.json", None, "format", r"must be 'truckdrone-problem', got 'truckdrone-solution'"),
    ("problem_wrong_type.json", None, "truck.speed_m_s", r"must be a number, got the string 'fast'"),
    ("problem_negative_mass.json", None, "nodes[3].parcel_kg", r"must be at least 0, got -1$"),
    ("problem_duplicate_node_id.json", None, "nodes[2].id", r"duplicate node id 1$"),
    ("problem_missing_key.json", None, "drones", r"missing required key"),
    ("problem_unknown_preset.json", None, "drone_types[0].preset", r"unknown drone preset 'matternet-m3'; known: "),
    ("problem_unknown_model.json", None, "drone_types[0].energy_model.name", r"unknown energy model 'magic'"),
    ("problem_unknown_model_parameter.json", None, "drone_types[0].energy_model.params.endurance",
     r"unknown key; allowed here: endurance_s"),
    ("problem_bad_drone_field.json", None, "drone_types[0].drone.cruise_speed_m_s", r"must be positive, got -3\.0"),
    ("problem_matrix_size.json", None, "truck.time_s", r"must have 4 or 5 rows, got 3"),
    ("problem_matrix_negative.json", None, "truck.time_s[1][2]", r"must be at least 0, got -8"),
    ("problem_unknown_drone_type.json", None, "drones[0].type", r"no drone type 'm3'; types are m2"),
    ("problem_duplicate_drone_id.json", None, "drones[1].id", r"duplicate drone id 1"),
    ("problem_missing_battery.json", None, "drone_types[0].battery",
     r"energy model 'mfstsp-nonlinear' needs a battery \(null only for limit models\)"),
    ("problem_mixed_coordinates.json", None, "nodes[2].x", r"either every node has coordinates or none has"),
    ("problem_syntax_error.json", 11, None, r"invalid JSON: Expecting ':' delimiter \(column 11\)"),
    ("problem_nan.json", 8, None, r"NaN is not valid JSON"),
])
def test_json_problem_errors(name, line, field, message):
    _raises(read_problem, JS / name, line, field, message)


@pytest.fixture(scope="module")
def json_problem():
    return read_problem(JS / "problem_valid.json")


def test_json_valid_problem_and_solution(json_problem):
    assert json_problem.n_customers == 3 and json_problem.drone_ids == [1]
    assert evaluate(json_problem, read_solution(JS / "solution_valid.json", json_problem).solution).feasible


@pytest.mark.parametrize("name, field, message, cls", [
    ("solution_unknown_node.json", "truck_route[2]", r"node 9 does not exist in problem tiny \(nodes 0\.\.4\)",
     SolutionError),
    ("solution_recovered_before_launch.json", "sorties[0].recovery",
     r"drone 1 is recovered at node 1 before it is launched at node 3", SolutionError),
    ("solution_unknown_drone.json", "sorties[0].drone", r"drone 5 is not in problem tiny \(drones \[1\]\)",
     SolutionError),
    ("solution_bad_operation.json", "operation_order.1[1]", r"an operation is \"S\", \"L<drone>\" or \"R<drone>\", "
                                                            r"got 'X'", FormatError),
    ("solution_unknown_version.json", "version", r"version 3 is not supported", FormatError),
    ("solution_wrong_type.json", "sorties[0].customers", r"must be a list, got the number 2", FormatError),
])
def test_json_solution_errors(json_problem, name, field, message, cls):
    _raises(lambda p: read_solution(p, json_problem), JS / name, None, field, message, cls)


@pytest.mark.parametrize("name, violation", [
    ("solution_customer_twice.json", "customer 2 is served 2 times"),
    ("solution_customer_never.json", "customer 2 is never served"),
])
def test_json_solution_coverage_violations(json_problem, name, violation):
    ev = evaluate(json_problem, read_solution(JS / name, json_problem).solution)
    assert not ev.feasible and ev.violations == (violation,)


def test_unknown_formats_and_options(tmp_path):
    with pytest.raises(FormatError, match="unknown problem format: a folder with neither"):
        detect_format(BAD)
    other = tmp_path / "plan.txt"
    other.write_text("route: 0 1 2\n")
    with pytest.raises(FormatError, match="unknown problem format: expected a problem folder, a .json file or an Agatz TSP-D .txt instance"):
        read_problem(other)
    with pytest.raises(FormatError, match=r"unknown solution format"):
        read_solution(MR / "locations_no_depot.csv")
    with pytest.raises(FormatError, match="no such file or folder"):
        read_problem(tmp_path / "missing")
    with pytest.raises(InputError, match=r"option 'vehicles' does not apply to json problems"):
        read_problem(JS / "problem_valid.json", vehicles=101)
    with pytest.raises(InputError, match=r"unknown problem format 'tsplib'"):
        read_problem(JS / "problem_valid.json", format="tsplib")
    assert read_problem(JS / "problem_valid.json", vehicles=None).name == "tiny"


def test_murray_chu_errors(tmp_path):
    from truckdrone.instances.murray_chu import read_problem as read_mc
    src = DATA / "murray_chu_tiny"
    for name in ("nodes.csv", "tau.csv", "tauprime.csv", "Cprime.csv"):
        (tmp_path / name).write_bytes((src / name).read_bytes())
    (tmp_path / "tau.csv").write_text("0,5,8,6,0\n5,0,4,7,5\n8,4,0,-5,8\n6,7,5,0,6\n0,0,0,0,0\n")
    with pytest.raises(FormatError, match=r"tau\.csv, line 3, field 'column 3': time from node 2 to node 3 must be "
                                          r"finite and non-negative, got -5"):
        read_mc(tmp_path)
    (tmp_path / "tau.csv").write_bytes((src / "tau.csv").read_bytes())
    (tmp_path / "Cprime.csv").write_text("2,7")
    with pytest.raises(FormatError, match=r"Cprime\.csv, line 1, field 'entry 2': 7 is not a customer \(1\.\.3\)"):
        read_mc(tmp_path)
    (tmp_path / "Cprime.csv").write_text("2,3")
    (tmp_path / "tauprime.csv").write_text("0,3,4,3\n")
    with pytest.raises(FormatError, match=r"tauprime\.csv, line 1: expected 5 fields"):
        read_mc(tmp_path)
    with pytest.raises(InputError, match=r"rules: unknown reading 'xx'"):
        read_mc(src, rules="xx")
