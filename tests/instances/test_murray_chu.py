"""Murray & Chu (2015) FSTSP folders: reading, unit conversion and the three readings of their rules.

The readings MC / FM / PO are those of ``docs/rules.md`` §"Murray & Chu's readings"; s_L = s_R = 1 min.
"""

import csv
import re

import numpy as np
import pytest

from truckdrone.instances.murray_chu import is_problem_folder, read_problem
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.solution import Solution, Sortie
from tests.conftest import DATA, shared_path

TINY = DATA / "murray_chu_tiny"


def test_tiny_folder_is_read_in_seconds():
    p = read_problem(TINY, endurance_min=20)
    assert is_problem_folder(TINY)
    assert p.n_customers == 3 and p.end_depot == 4
    # tau.csv row 1: 5,0,4,7,5 minutes
    assert p.truck_time_s[1].tolist() == [300.0, 0.0, 240.0, 420.0, 300.0]
    # the all-zero row of the end depot becomes the depot's row
    assert p.truck_time_s[4].tolist() == p.truck_time_s[0].tolist()
    d = p.uavs[0].type
    assert d.time_s[1, 2] == 360.0 and not d.takeoff_s.any() and not d.landing_s.any()
    # nodes 1 and 2 lie 1.0 mi and 0.5 mi apart in x and y: sqrt(1.25) mi
    assert d.distance_m[1, 2] == pytest.approx(np.sqrt(1.25) * 1609.344, rel=1e-12)
    assert p.drone_eligible.tolist() == [False, False, True, True, False]
    assert d.launch_time_s == d.recovery_time_s == 60.0 and d.service_time_s == 0.0
    assert not p.truck_service_s.any()
    assert d.model.name == "fixed-time" and d.model.endurance_s_limit == 1200.0


def _tiny(rules, endurance_min=20):
    return read_problem(TINY, endurance_min=endurance_min, rules=rules)


def test_hand_checked_customer_launch():
    """Route 0-1-3-4, drone 1 → 2 → 3.  Times in minutes from tau.csv / tauprime.csv.

    Truck reaches 1 at 5, then 1 → 3 takes 7, 3 → 4 takes 6; the drone flies
    τ'(1,2) + τ'(2,3) = 6 + 5 = 11.
    MC: launch 5–6, drone leaves at 6, is at 3 at 17, recovery 17–18, end 18 + 6 = 24.
    FM: the drone leaves at 5 (s_L only delays the truck), at 3 at 16, recovery 16–17, end 23.
    PO: as MC (the drone pays s_L), 24.
    """
    sol = Solution((0, 1, 3, 4), (Sortie(1, 1, (2,), 3),))
    for rules, minutes in (("mc", 24), ("fm", 23), ("po", 24)):
        ev = evaluate(_tiny(rules), sol)
        assert ev.feasible, (rules, ev.violations)
        assert ev.makespan_s == pytest.approx(minutes * 60.0, abs=1e-9), rules


def test_hand_checked_endurance_readings():
    """Same plan with E = 12 min.  MC and FM charge fly + s_R = 12 ≤ 12: feasible.

    PO charges the operation from launch start (5) to recovery end (18), 13 > 12,
    and also fly + s_L + s_R = 13 > 12: infeasible.
    """
    sol = Solution((0, 1, 3, 4), (Sortie(1, 1, (2,), 3),))
    assert evaluate(_tiny("mc", 12), sol).feasible
    assert evaluate(_tiny("fm", 12), sol).feasible
    ev = evaluate(_tiny("po", 12), sol)
    assert not ev.feasible and any("endurance" in v for v in ev.violations)
    assert not evaluate(_tiny("mc", 11.9), sol).feasible


def test_hand_checked_depot_launch_mc_fm():
    """Route 0-1-3-4, drone 0 → 2 → 3: τ'(0,2) + τ'(2,3) = 4 + 5 = 9.

    MC, FM: no launch time at the depot; the drone waits above 3 from 9 until
    the truck arrives at 5 + 7 = 12; recovery 12–13; end 13 + 6 = 19.
    """
    sol = Solution((0, 1, 3, 4), (Sortie(1, 0, (2,), 3),))
    for rules in ("mc", "fm"):
        assert evaluate(_tiny(rules), sol).makespan_s == pytest.approx(19 * 60.0, abs=1e-9)


def test_hand_checked_depot_launch_po():
    """PO: the drone pays s_L even at the depot, the truck does not (spec §2).

    Drone takes off at 1, is at 3 at 10; the truck left at 0 and reaches 3 at 12;
    recovery 12–13; end 19 min.  (Holding the truck for s_L would give 20.)
    """
    sol = Solution((0, 1, 3, 4), (Sortie(1, 0, (2,), 3),))
    assert evaluate(_tiny("po"), sol).makespan_s == pytest.approx(19 * 60.0, abs=1e-9)


def test_hand_checked_relaunch_fm_po():
    """Route 0-1-4, sorties 0 → 2 → 1 and 1 → 3 → 4 (τ' 4 + 6, then 4 + 3).

    FM: drone at 1 at 10, recovery 10–11, relaunch starts 11 and the drone
    leaves then; truck leaves at 12, the drone reaches 4 at 18, recovery 18–19.
    PO: drone leaves the depot at 1 (s_L), at 1 at 11, recovery 11–12, launch
    12–13, at 4 at 20, recovery 20–21.
    """
    sol = Solution((0, 1, 4), (Sortie(1, 0, (2,), 1), Sortie(1, 1, (3,), 4)))
    assert evaluate(_tiny("fm"), sol).makespan_s == pytest.approx(19 * 60.0, abs=1e-9)
    assert evaluate(_tiny("po"), sol).makespan_s == pytest.approx(21 * 60.0, abs=1e-9)


def test_hand_checked_relaunch_mc():
    """MC: at 1 the truck clock is max(arrival 5 + s_L + s_R, drone 10 + s_R) = 11 and the
    drone leaves at 11; it reaches 4 at 18, + s_R = 19.  Serialising R then L gives 20."""
    sol = Solution((0, 1, 4), (Sortie(1, 0, (2,), 1), Sortie(1, 1, (3,), 4)))
    assert evaluate(_tiny("mc"), sol).makespan_s == pytest.approx(19 * 60.0, abs=1e-9)


# --- the exact optima of data/murray_chu_fstsp/reference_optima.csv -------------------------------

def _reference_rows():
    root = shared_path("data", "murray_chu_fstsp")
    with open(root / "reference_optima.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    return root, rows


def _evaluate_rows(rows, root):
    cache = {}
    out = []
    for r in rows:
        key = (r["instance"], float(r["endurance_min"]), r["rules"].lower())
        if key not in cache:
            cache[key] = read_problem(root / r["instance"], endurance_min=key[1], rules=key[2])
        route = [int(x) for x in r["truck_route"].split("-")]
        sorties = [Sortie(1, int(a), (int(b),), int(c)) for a, b, c in
                   re.findall(r"\((\d+),(\d+),(\d+)\)", r["sorties_launch_customer_recovery"])]
        ev = evaluate(cache[key], Solution(route, sorties))
        # objective_min has 6 decimals of a minute (6e-5 s); 1e-3 s leaves room for the float sums
        out.append((r, ev, abs(ev.makespan_s - float(r["objective_min"]) * 60.0) <= 1e-3 and ev.feasible))
    return out


def test_reference_optima_reproduced():
    """Every listed optimum, evaluated under its reading, gives the listed value (minutes → s).

    75 of the 144 rows relaunch at a recovery node (MC) or launch at the depot (PO), so they
    check ``relaunch_overlaps_launch`` and ``depot_launch_holds_truck``.
    """
    root, rows = _reference_rows()
    assert len(rows) == 144
    results = _evaluate_rows(rows, root)
    bad = [(r["instance"], r["endurance_min"], r["rules"], ev.makespan_s / 60.0, r["objective_min"], ev.violations)
           for r, ev, ok in results if not ok]
    assert bad == []
