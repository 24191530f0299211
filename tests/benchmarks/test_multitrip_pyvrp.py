"""Energy-relaxed comparison with PyVRP's reload model (benchmarks.pyvrp_relaxed)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from truckdrone.benchmarks import pyvrp_relaxed
from truckdrone.benchmarks.pyvrp_relaxed import pyvrp_routes, pyvrp_row, recheck
from truckdrone.routing.multitrip import servable_customers
from truckdrone.routing.multitrip.evaluate import trip_energy
from truckdrone.routing.multitrip.generate import generate
from truckdrone.routing.multitrip.relaxed import range_limit_m


@pytest.fixture(scope="module")
def case():
    pytest.importorskip("pyvrp")
    problem = generate(9, 2, seed=3, energy="rh", side_m=4000.0, capacity_kg=2.0)
    servable, _ = servable_customers(problem)
    return problem, servable, pyvrp_routes(problem, servable, time_limit_s=1.0)


def test_trips_cover_served_customers_once(case):
    problem, servable, routes = case
    assert routes
    served = [c for _, _, seq in routes for c in seq]
    assert len(served) == len(set(served))
    assert set(served) <= set(servable)
    # Every servable customer fits a trip of its own and there is no horizon, so none is dropped.
    assert sorted(served) == sorted(servable)
    for drone, _, seq in routes:
        assert 0 <= drone < problem.n_drones and seq
        cls = problem.fleet[int(problem.drone_class_index[drone])]
        assert sum(problem.parcel_kg[c] for c in seq) <= cls.capacity_kg + 1e-9
        assert len(seq) <= cls.max_parcels
    trips_of = {}
    for drone, r, _ in routes:
        trips_of.setdefault(drone, []).append(r)
    assert all(rs == list(range(len(rs))) for rs in trips_of.values())


def test_violation_counts_match_an_independent_recount(case):
    problem, _, routes = case
    counts = recheck(problem, routes)
    energy_bad = range_bad = 0
    for drone, _, seq in routes:
        k = int(problem.drone_class_index[drone])
        _, ok, _ = trip_energy(problem, k, seq)  # segment-by-segment path, not the vectorised batch
        energy_bad += int(not ok)
        legs = zip((0, *seq), (*seq, 0))
        range_bad += int(sum(problem.fleet[k].distance_m[i, j] for i, j in legs) > range_limit_m(problem, problem.fleet[k]))
    assert counts["energy_violations"] == energy_bad
    assert counts["range_violations"] == range_bad
    assert counts["trips"] == len(routes)
    assert counts["served"] == sum(len(s) for _, _, s in routes)
    assert np.isfinite(counts["makespan_s"]) and counts["makespan_s"] > 0


def test_row_without_pyvrp_is_a_note(monkeypatch):
    monkeypatch.setattr(pyvrp_relaxed, "pyvrp_available", lambda: False)
    problem = generate(3, 1, seed=0, energy="rh")
    row = pyvrp_row(problem, [1, 2, 3], 1.0)
    assert row["pyvrp_note"] == "pyvrp not installed"
    assert math.isnan(row["pyvrp_energy_violations"])


def test_parcel_at_exactly_the_capacity_is_served():
    pytest.importorskip("pyvrp")
    base = generate(5, 1, seed=2, energy="rh", side_m=2000.0)
    heaviest = int(np.argmax(base.parcel_kg[1:])) + 1
    # The heaviest parcel made 0.66 g heavier (not a whole number of grams) and the capacity equal
    # to it: capacity and parcel must round to the same grams (truncating the capacity made it 1 g short).
    parcels = base.parcel_kg.copy()
    parcels[heaviest] += 0.00066
    fleet = (replace(base.fleet[0], capacity_kg=float(parcels[heaviest])),)
    problem = replace(base, parcel_kg=parcels, fleet=fleet)
    servable, _ = servable_customers(problem)
    assert heaviest in servable
    routes = pyvrp_routes(problem, servable, time_limit_s=0.5)
    assert heaviest in {c for _, _, seq in routes for c in seq}
