"""Writing Murray & Raj's tbl_solutions layout: what we write reads back to the same plan."""

import pytest

from truckdrone.instances.mfstsp import read_problem
from truckdrone.instances.mfstsp_solution import read_solution, write_solution
from truckdrone.routing.evaluate import evaluate
from tests.conftest import shared_path

CASES = ["tbl_solutions_101_1_IP.csv", "tbl_solutions_104_4_Heuristic.csv", "tbl_solutions_102_3_IP.csv"]


@pytest.mark.parametrize("name", CASES)
def test_round_trip(tmp_path, name):
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    archived = read_solution(folder / name)
    problem = read_problem(folder, archived.vehicle_file, archived.n_uavs)
    ev = evaluate(problem, archived.solution)
    out = write_solution(tmp_path / name, problem, archived.solution, ev, vehicle_file=archived.vehicle_file)
    again = read_solution(out)
    assert again.vehicle_file == archived.vehicle_file and again.n_uavs == archived.n_uavs
    assert again.objective_s == pytest.approx(ev.makespan_s, abs=1e-6)
    assert again.solution.truck_route == archived.solution.truck_route
    assert sorted(again.solution.sorties, key=str) == sorted(archived.solution.sorties, key=str)
    assert evaluate(problem, again.solution).makespan_s == pytest.approx(ev.makespan_s, abs=1e-6)
    text = out.read_text()
    assert "Objective Function Value:" in text and "At the Depot.  Total Time =" in text
    assert not list(tmp_path.glob(".tmp-*")), "no temporary file is left behind"


def test_rows_are_chronological_per_vehicle(tmp_path):
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    archived = read_solution(folder / "tbl_solutions_101_2_IP.csv")
    problem = read_problem(folder, 101, 2)
    ev = evaluate(problem, archived.solution)
    out = write_solution(tmp_path / "s.csv", problem, archived.solution, ev)
    rows = [line.split(", ") for line in out.read_text().splitlines()[7:] if line.strip()]
    by_vehicle = {}
    for r in rows:
        by_vehicle.setdefault(r[0], []).append(float(r[3]))
    for vid, starts in by_vehicle.items():
        assert starts == sorted(starts), vid
    # every UAV activity chain is contiguous: each row starts where the previous ended
    for vid in by_vehicle:
        if vid == "1":
            continue
        chain = [(float(r[3]), float(r[5])) for r in rows if r[0] == vid]
        for (s0, e0), (s1, _) in zip(chain, chain[1:]):
            assert s1 >= e0 - 1e-5
