"""Cheng, Adulyasak & Rousseau's (2020) model: parameters, arc energies, the objectives R, E, R + E."""

from __future__ import annotations

import csv
import itertools
import math

import pytest

from tests.conftest import shared_path
from truckdrone.cli.main import main
from truckdrone.instances.cheng import read_cheng, read_problem
from truckdrone.routing.multitrip import solve
from truckdrone.routing.multitrip.evaluate import trip_energy

G, RHO, ZETA, H = 9.81, 1.204, 0.0064, 6
W_KG, M_KG = 1.5, 1.5
K = math.sqrt(G ** 3 / (2 * RHO * ZETA * H))      # the paper's k [W / kg^1.5]

# a depot, three customers; wide windows so that only battery and capacity bind
TINY = """CustNum\t4
DroneNum\t2
#Node\tX_coor\tY_coor\tDemand\tReadyTime\tDueTime
0\t0\t0\t0.0\t0\t\t100000
1\t300\t40\t0.6\t0\t\t100000
2\t320\t-60\t0.5\t0\t\t100000
3\t-150\t400\t0.9\t0\t\t100000
4\t-90\t430\t0.4\t0\t\t100000
5\t0\t0\t0.0\t0\t\t100000
"""


def _tiny(tmp_path, **kw):
    path = tmp_path / "tiny.txt"
    path.write_text(TINY)
    return read_cheng(path, **kw)


def test_parameters(tmp_path):
    problem = _tiny(tmp_path)
    cls = problem.fleet[0]
    assert cls.capacity_kg == 1.5 and cls.count == 2 and cls.turnaround_s == 0.0
    assert cls.battery.usable_j == pytest.approx(0.27 * 3.6e6)
    assert problem.energy_cost_per_kwh == 360.0 and problem.horizon_s == 100000
    assert float(problem.service_s.max()) == 0.0
    assert float(cls.takeoff_s.max()) == 0.0 and float(cls.landing_s.max()) == 0.0   # level flight only
    # an arc takes its Euclidean length in coordinate units, in s
    assert cls.time_s[0, 1] == pytest.approx(math.hypot(300, 40), rel=1e-12)


@pytest.mark.parametrize("energy", ["rh", "linear"])
def test_arc_energies_by_hand(tmp_path, energy):
    """Trip 0 -> 1 -> 2 -> 0: each arc's power at the payload still on board, times its time."""
    problem = _tiny(tmp_path, energy=energy)
    t01, t12, t20 = math.hypot(300, 40), math.hypot(20, 100), math.hypot(320, 60)
    loads = (0.6 + 0.5, 0.5, 0.0)

    def power(q):
        if energy == "rh":
            return K * (W_KG + M_KG + q) ** 1.5
        return 217.0 * (M_KG + q) + 185.0          # alpha (m + q) + beta, W

    expected = sum(power(q) * t for q, t in zip(loads, (t01, t12, t20)))
    energy_j, ok, flight_s = trip_energy(problem, 0, (1, 2))
    assert energy_j == pytest.approx(expected, rel=1e-12)
    assert ok and flight_s == pytest.approx(t01 + t12 + t20, rel=1e-12)


def _brute_force(problem) -> dict[str, float]:
    """Least R, E and R + E over every partition of the customers into trips and every visiting order.

    The windows are wide and the horizon long, so any set of feasible trips can be flown
    by one drone back to back: only capacity and battery limit a trip.
    """
    cls = problem.fleet[0]
    customers = [int(c) for c in problem.customers]
    price = problem.energy_cost_per_kwh / 3.6e6
    best_trip: dict[frozenset, list] = {}
    for size in range(1, len(customers) + 1):
        for subset in itertools.combinations(customers, size):
            if problem.parcel_kg[list(subset)].sum() > cls.capacity_kg + 1e-12:
                continue
            options = []
            for order in itertools.permutations(subset):
                energy, ok, _ = trip_energy(problem, 0, order)
                stops = (0, *order, 0)
                travel = sum(cls.time_s[a, b] for a, b in zip(stops, stops[1:]))
                if ok:
                    options.append((travel, price * energy))
            if options:
                best_trip[frozenset(subset)] = options

    def partitions(items):
        if not items:
            yield []
            return
        first, rest = items[0], items[1:]
        for size in range(len(rest) + 1):
            for others in itertools.combinations(rest, size):
                block = frozenset((first, *others))
                if block in best_trip:
                    for tail in partitions([c for c in rest if c not in others]):
                        yield [block, *tail]

    best = {"travel": math.inf, "energy-cost": math.inf, "travel+energy-cost": math.inf}
    for blocks in partitions(customers):
        r = sum(min(t for t, _ in best_trip[b]) for b in blocks)
        e = sum(min(c for _, c in best_trip[b]) for b in blocks)
        re = sum(min(t + c for t, c in best_trip[b]) for b in blocks)
        best = {"travel": min(best["travel"], r), "energy-cost": min(best["energy-cost"], e),
                "travel+energy-cost": min(best["travel+energy-cost"], re)}
    return best


def test_objectives_match_brute_force(tmp_path):
    expected = _brute_force(_tiny(tmp_path))
    for name, value in expected.items():
        result = solve(_tiny(tmp_path, objective=(name,)), method="exact", time_limit_s=20)
        assert result.status == "optimal" and result.evaluation.feasible
        assert result.evaluation.objective(name) == pytest.approx(value, rel=1e-6)
        assert result.evaluation.objectives[name] == result.evaluation.objective(name)


def test_heuristic_reports_every_objective(tmp_path):
    result = solve(_tiny(tmp_path, objective=("energy-cost", "travel")), method="heuristic", time_limit_s=2)
    ev = result.evaluation
    assert ev.feasible
    assert ev.objective("travel+energy-cost") == pytest.approx(ev.travel_s + ev.energy_cost)
    assert ev.energy_cost == pytest.approx(360.0 * ev.energy_j / 3.6e6)


def test_unified_problem_keeps_delta_and_objective(tmp_path):
    path = tmp_path / "tiny.txt"
    path.write_text(TINY)
    problem = read_problem(path, objective=("travel", "energy-cost"))
    assert problem.objective == ("travel", "energy-cost") and problem.energy_cost_per_kwh == 360.0


def test_cli_objective(tmp_path, capsys):
    import json

    path = tmp_path / "tiny.txt"
    path.write_text(TINY)
    assert main(["solve", str(path), "--method", "exact", "--objective", "energy-cost", "--time-limit", "20",
                 "--json", "--quiet"]) in (0, None)
    doc = json.loads(capsys.readouterr().out)
    assert doc["objective"] == ["energy-cost"]
    assert doc["objective_value"] == pytest.approx(doc["objectives"]["energy-cost"])
    assert doc["objective_value"] == pytest.approx(_brute_force(_tiny(tmp_path))["energy-cost"], rel=1e-6)
    assert all({"drone", "customers", "start_s"} <= set(t) for t in doc["trips"])
    assert main(["solve", str(path), "--objective", "travel,nonsense"]) == 2
    assert "nonsense" in capsys.readouterr().err


def test_set_a1_optimum_reproduced():
    """Set_A1_Cust_10_1: each of R, E, R + E rounds to the optimum of the paper's Table C1."""
    folder = shared_path("data", "cheng_drp_a")
    with open(folder / "published_results.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
    row = next(r for r in rows if r["table"] == "C1" and r["customers"] == "10" and r["instance"] == "1")
    for tag, name in (("R", "travel"), ("E", "energy-cost"), ("RE", "travel+energy-cost")):
        result = solve(read_cheng(folder / "Set_A1_Cust_10_1.txt", objective=(name,)), method="exact",
                       time_limit_s=30)
        assert result.status == "optimal" and result.evaluation.feasible
        assert round(result.evaluation.objective(name), 1) == pytest.approx(float(row[f"{tag}_ub"]), abs=1e-9)
