"""Re-evaluation of every archived Murray & Raj (2020) schedule in the peer data set ``data/mfstsp``.

Only the decisions (route, sorties, operation order per stop) are taken from
each file; all times are recomputed.  docs/rules.md §"Archived schedules and tolerances": the archived values
are reproduced within 0.02 s, and within 1e-3 s for all but a few files whose
archived schedule overlaps two serialised operations by a few ms (solver
tolerance), so the archived value is slightly below the exact one.
"""

from pathlib import Path

import pytest

from truckdrone.instances.mfstsp import read_problem
from truckdrone.instances.mfstsp_solution import read_solution
from truckdrone.routing.evaluate import evaluate
from tests.conftest import shared_path


@pytest.fixture(scope="module")
def archive():
    root = shared_path("data", "mfstsp", "Problems")
    files = sorted(root.glob("*/tbl_solutions_*.csv"))
    problems = {}
    results = []
    for f in files:
        sf = read_solution(f)
        key = (f.parent, sf.vehicle_file, sf.n_uavs)
        if key not in problems:
            problems[key] = read_problem(*key, energy=sf.energy_model)
        ev = evaluate(problems[key], sf.solution)
        results.append((f, sf, ev))
    return results


def test_every_file_is_read(archive):
    assert len(archive) == 1152


def test_objective_values_reproduced(archive):
    diffs = [ev.makespan_s - sf.objective_s for _, sf, ev in archive]
    assert all(-1e-5 <= d <= 0.02 for d in diffs), max(diffs, key=abs)
    assert sum(abs(d) <= 1e-3 for d in diffs) >= 1147


def test_all_feasible_under_nonlinear_model(archive):
    infeasible = [(f.name, ev.violations) for f, _, ev in archive if not ev.feasible]
    assert infeasible == []


def test_ip_101_1_exact(archive):
    """docs/rules.md §"Archived schedules and tolerances": the 101_1_IP files match to print rounding (1e-6 s)."""
    diffs = [abs(ev.makespan_s - sf.objective_s) for f, sf, ev in archive if f.name == "tbl_solutions_101_1_IP.csv"]
    assert diffs and max(diffs) <= 1.5e-6


def test_worked_example_schedule():
    """docs/rules.md §"The least schedule", worked example: arrivals and makespan of problem 20170608T121355407419, 101_1_IP."""
    folder = shared_path("data", "mfstsp", "Problems", "20170608T121355407419")
    sf = read_solution(folder / "tbl_solutions_101_1_IP.csv")
    ev = evaluate(read_problem(folder, 101, 1), sf.solution)
    arrivals = [ev.schedule.arrival_s[n] for n in sf.solution.truck_route[1:]]
    expected = [31.022915, 493.440420, 895.703478, 2172.081690, 2345.462047, 2858.178540, 3408.714787]
    assert arrivals == pytest.approx(expected, abs=2e-6)
    sortie = next(t for t in ev.schedule.sorties if t.sortie.customers == (5,))
    assert sortie.endurance_s == pytest.approx(533.909618, abs=1e-5)
