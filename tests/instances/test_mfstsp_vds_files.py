"""Raj & Murray's mFSTSP-VDS data: the problem reader, the solution files' speeds, the writer, bad input.

The archive test re-evaluates every schedule of the peer data set ``data/mfstsp_vds``: only the
decisions and the leg speeds (leg length over cruise-row time) are taken from each file; all times
are recomputed and compared with the file's objective.
"""

import csv
import math
import re

import numpy as np
import pytest

from truckdrone.energy.errors import FormatError, InputError, SolutionError
from truckdrone.instances import detect_format, read_problem as read_any, read_solution as read_any_solution
from truckdrone.instances.mfstsp import read_problem as read_mfstsp
from truckdrone.instances.mfstsp_solution import (check_against_problem, read_solution, solution_with_speeds,
                                                  write_solution)
from truckdrone.instances.mfstsp_vds import read_problem
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.problem import SPEED_POLICIES, Uav
from truckdrone.routing.solve import solve
from truckdrone.routing.stop import MaxIterations
from tests.conftest import DATA, shared_path

TINY = DATA / "mfstsp_vds_tiny"
BAD = DATA / "bad" / "mfstsp_vds"


def test_reader_sets_speed_bounds_from_the_vehicle_file():
    problem = read_problem(TINY, 102, 2, speeds="variable", min_speed_m_s=2.5)
    plain = read_mfstsp(TINY, 102, 2)
    for u in problem.uavs:
        sp = u.type.speeds
        assert (sp.min_m_s, sp.max_m_s, sp.policy) == (2.5, 20.0, "variable")
    dtype, base = problem.uavs[0].type, plain.uavs[0].type
    # the tabulated legs stay those of the mFSTSP reading: cruise at the maximum speed
    for name in ("takeoff_s", "cruise_s", "landing_s", "distance_m"):
        assert np.array_equal(getattr(dtype, name), getattr(base, name)), name
    moving = dtype.cruise_s > 0
    assert np.allclose(dtype.distance_m[moving] / dtype.cruise_s[moving], 20.0)
    assert [u.id for u in problem.uavs] == [2, 3]
    assert read_problem(TINY, 102).uavs[0].type.speeds.policy == "maximum"


def test_registry_reads_the_format_only_when_asked():
    assert detect_format(TINY) == "mfstsp"
    problem = read_any(TINY, "mfstsp-vds", vehicles=102, n_uavs=1, speeds="maximum-range")
    assert problem.uavs[0].type.speeds.policy == "maximum-range"
    assert read_any(TINY, vehicles=102).uavs[0].type.speeds is None


@pytest.mark.parametrize("options, message", [
    ({"speeds": "fastest"}, r"unknown speed policy 'fastest'"),
    ({"min_speed_m_s": 25.0}, r"25\.0 m/s is above the maximum 20\.0 m/s"),
    ({"min_speed_m_s": "slow"}, r"must be a speed in m/s, got 'slow'"),
    ({"speeds": "variable", "energy": "unlimited"}, r"only the policy 'maximum' applies"),
])
def test_reader_rejects_bad_speed_options(options, message):
    with pytest.raises(InputError, match=message):
        read_problem(TINY, 102, 1, **options)


@pytest.mark.parametrize("policy", SPEED_POLICIES)
@pytest.mark.parametrize("n_uavs", [1, 2])
def test_written_file_reads_back_to_the_same_speeds_and_makespan(tmp_path, policy, n_uavs):
    problem = read_problem(TINY, 102, n_uavs, speeds=policy)
    result = solve(problem, MaxIterations(100))
    ev = result.evaluation
    assert ev.feasible and ev.schedule.sorties
    out = write_solution(tmp_path / f"tbl_solutions_102_{n_uavs}_{policy}.csv", problem, result.solution, ev,
                         vehicle_file=102)
    lines = out.read_bytes().decode().split("\r\n")
    assert lines[0] == "problemName,vehicleFileID,UAVSpeedType,numUAVs,numTrucks"
    assert lines[1] == f"mfstsp_vds_tiny,102,{policy},{n_uavs},-1"
    record = read_any_solution(out, problem)
    assert record.format == "mfstsp-vds"
    assert record.problem_options == {"vehicles": 102, "n_uavs": n_uavs, "speeds": policy}
    again = record.solution
    assert again.truck_route == result.solution.truck_route
    flown = {(t.sortie.drone, t.sortie.launch, t.sortie.customers, t.sortie.recovery): t.speeds_m_s
             for t in ev.schedule.sorties}
    assert len(again.sorties) == len(flown)
    for s in again.sorties:
        want = flown[(s.drone, s.launch, s.customers, s.recovery)]
        assert s.speeds_m_s == pytest.approx(want, rel=1e-9)
    ev2 = evaluate(problem, again)
    assert ev2.feasible, ev2.violations
    assert abs(ev2.makespan_s - ev.makespan_s) <= 1e-6
    assert record.objective_s == pytest.approx(ev.makespan_s, abs=1e-6)


def test_writer_refuses_drones_under_two_policies(tmp_path):
    problem = read_problem(TINY, 102, 2, speeds="variable")
    result = solve(problem, MaxIterations(20))
    slow = problem.uavs[1].type.with_speed_policy("maximum")
    mixed = problem.with_uavs([problem.uavs[0], Uav(problem.uavs[1].id, slow)])
    with pytest.raises(InputError, match=r"different speed policies \(maximum, variable\)"):
        write_solution(tmp_path / "s.csv", mixed, result.solution, result.evaluation)
    assert not list(tmp_path.iterdir())


def test_valid_file_reads_and_evaluates_to_its_objective():
    problem = read_problem(TINY, 102, 2, speeds="variable")
    sf = read_solution(BAD / "tbl_solutions_valid.csv")
    assert (sf.vehicle_file, sf.n_uavs, sf.speed_policy) == (102, 2, "variable")
    assert [len(rows) for rows in sf.cruise_rows] == [2] * len(sf.solution.sorties)
    assert all(s.speeds_m_s is None for s in sf.solution.sorties)
    ev = evaluate(problem, solution_with_speeds(sf, problem))
    assert ev.feasible and abs(ev.makespan_s - sf.objective_s) <= 1e-6


def _raises(fn, path, line, field, message, cls=FormatError):
    with pytest.raises(cls) as info:
        fn(path)
    err = info.value
    assert err.path == str(path)
    assert (err.line, err.field) == (line, field)
    assert re.search(message, str(err)), str(err)
    return err


@pytest.mark.parametrize("name, line, field, message", [
    ("vds_header_malformed.csv", 1, None,
     r"expected the header .* \(mFSTSP\) or problemName,vehicleFileID,UAVSpeedType,numUAVs,numTrucks \(mFSTSP-VDS\)"),
    ("vds_header_values.csv", 2, None, r"expected 5 header values, got 4"),
    ("vds_unknown_speed_type.csv", 2, "UAVSpeedType", r"unknown speed type 'fastest'; known: maximum, "),
    ("vds_cruise_zero_duration.csv", 26, "endTime", r"a cruise row must last a positive time .*, got 0 s"),
    ("vds_node_not_whole.csv", 30, "startNode", r"'7\.5' is not a whole number"),
    ("vds_cruise_wrong_leg.csv", 30, "endNode", r"UAV 2: cruise row from node 7 to 5, but the sortie's leg is 7 → 4"),
    ("vds_missing_cruise_row.csv", 32, None, r"UAV 2: the sortie recovered here has 2 legs but 1 cruise rows"),
])
def test_malformed_vds_files(name, line, field, message):
    _raises(read_solution, BAD / name, line, field, message)


def test_speeds_need_a_problem_with_speed_bounds():
    plain = read_mfstsp(TINY, 102, 2)
    _raises(lambda p: read_any_solution(p, plain), BAD / "tbl_solutions_valid.csv", None, None,
            r"has none \(read the folder as mfstsp-vds\)", SolutionError)


def test_a_leg_of_no_length_gives_no_speed():
    problem = read_problem(BAD / "coincident_nodes", 102, 2, speeds="variable")
    _raises(lambda p: read_any_solution(p, problem), BAD / "tbl_solutions_valid.csv", 26, None,
            r"UAV 2: leg 0 → 7 has no length in problem coincident_nodes", SolutionError)


def test_worked_example_speeds_and_energy():
    """Spec mfstsp_vds.md §4, first worked example: the archived speeds and energy of sortie (2, 38, 3, 39)."""
    folder = shared_path("data", "mfstsp_vds", "Problems", "20191118T122820306867")
    problem = read_problem(folder, 104, 2, speeds="variable")
    record = read_any_solution(folder / "tbl_solutions_104_2_variable.csv", problem)
    sortie = next(s for s in record.solution.sorties if s.stops == (38, 3, 39))
    assert sortie.drone == 2
    assert sortie.speeds_m_s == pytest.approx((29.28, 35.6389), abs=5e-5)
    timing = next(t for t in evaluate(problem, record.solution).schedule.sorties if t.sortie.stops == (38, 3, 39))
    assert timing.hover_s == pytest.approx(0.0, abs=1e-6)
    assert timing.energy_j == pytest.approx(148977.2, abs=0.05)


@pytest.fixture(scope="module")
def vds_archive():
    """(file, parsed file, evaluation) for every archived schedule.

    Each folder is read once per vehicle file, with all four UAVs; the file's
    policy and UAV count are set on that problem.
    """
    root = shared_path("data", "mfstsp_vds", "Problems")
    problems, results = {}, []
    for f in sorted(root.glob("*/tbl_solutions_*.csv")):
        sf = read_solution(f)
        key = (f.parent, sf.vehicle_file)
        if key not in problems:
            problems[key] = read_problem(f.parent, sf.vehicle_file, 4)
        full = problems[key].with_speed_policy(sf.speed_policy)
        problem = full.with_uavs(full.uavs[: sf.n_uavs])
        assert problem.uavs[0].type.speeds.policy == sf.speed_policy
        check_against_problem(sf, problem)
        results.append((f, sf, evaluate(problem, solution_with_speeds(sf, problem))))
    return results


def _summary_rows():
    with open(shared_path("data", "mfstsp_vds", "performance_summary_archive.csv"), newline="") as fh:
        return [{k.strip(): v.strip() for k, v in row.items()} for row in csv.DictReader(fh)]


@pytest.mark.slow
def test_archive_every_run_has_its_file(vds_archive):
    runs = {(r["problemName"], int(r["vehicleFileID"]), int(r["numUAVs"]), r["UAVSpeedType"]) for r in _summary_rows()}
    files = {(sf.problem_name, sf.vehicle_file, sf.n_uavs, sf.speed_policy) for _, sf, _ in vds_archive}
    on_disk = list(shared_path("data", "mfstsp_vds", "Problems").glob("*/tbl_solutions_*.csv"))
    assert len(vds_archive) == len(on_disk) == len(runs)
    assert files == runs
    for f, sf, _ in vds_archive:
        assert f.name == f"tbl_solutions_{sf.vehicle_file}_{sf.n_uavs}_{sf.speed_policy}.csv"
        assert sf.problem_name == f.parent.name


@pytest.mark.slow
def test_archive_makespans_reproduced(vds_archive):
    diffs = [abs(ev.makespan_s - sf.objective_s) for _, sf, ev in vds_archive]
    assert all(math.isfinite(d) for d in diffs)
    assert max(diffs) <= 1e-3


@pytest.mark.slow
def test_archive_all_feasible_at_their_speeds(vds_archive):
    """Every archived sortie is energy-feasible at its own speeds, within the print rounding of 12-digit times
    (speeds up to 5e-9 above the maximum, battery-limited sorties up to 3e-4 J over: ``energy.specs.ENERGY_TOL``)."""
    infeasible = [(f.parent.name, f.name, ev.violations) for f, _, ev in vds_archive if not ev.feasible]
    assert infeasible == []
