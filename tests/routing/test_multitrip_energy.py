"""Trip energy of the multi-trip problem: vectorised vs scalar, payload falling along the trip, exact pruning."""

from __future__ import annotations

import copy
import dataclasses
import itertools
import warnings

import numpy as np
import pytest

from conftest import DATA, shared_path
from truckdrone.energy import Battery
from truckdrone.instances.mfstsp_multitrip import read_mfstsp_multitrip
from truckdrone.routing.multitrip.evaluate import trip_energy
from truckdrone.routing.multitrip.generate import generate
from truckdrone.routing.multitrip.monotone import pruning_rule
from truckdrone.routing.multitrip.pool import enumerate_trips
from truckdrone.energy.errors import SpecError
from truckdrone.routing.multitrip.trips import evaluate_trips


@pytest.mark.parametrize("energy", ["rh", "linear", "ld", "liu", "r3", "mfstsp-nonlinear", "tseng"])
@pytest.mark.parametrize("mode", ["ground", "hover"])
def test_vectorised_energy_equals_segment_by_segment(energy, mode):
    problem = generate(8, 1, seed=3, energy=energy, capacity_kg=3.0)
    problem = dataclasses.replace(problem, fleet=(dataclasses.replace(problem.fleet[0], service_mode=mode),))
    rng = np.random.default_rng(0)
    for m in (1, 2, 4):
        seqs = np.array([rng.choice(np.arange(1, 9), size=m, replace=False) for _ in range(20)])
        data = evaluate_trips(problem, 0, seqs)
        for row, seq in enumerate(seqs):
            energy_j, ok, flight = trip_energy(problem, 0, tuple(int(c) for c in seq))
            assert data.energy_j[row] == pytest.approx(energy_j, rel=1e-12)
            assert bool(data.energy_ok[row]) == ok
            assert data.duration_s[row] == pytest.approx(flight, rel=1e-12)


def test_payload_falls_after_each_delivery():
    # rh: P = k (m g)^1.5 charged over every segment, so a heavier first parcel costs more when delivered last
    problem = generate(2, 1, seed=1, energy="rh", capacity_kg=3.0, service_s=0.0)
    problem = dataclasses.replace(problem, parcel_kg=np.array([0.0, 1.0, 0.1]))
    e12 = trip_energy(problem, 0, (1, 2))[0]
    e21 = trip_energy(problem, 0, (2, 1))[0]
    cls = problem.fleet[0]
    model = cls.model
    t = cls.time_s
    p = lambda load: float(model.power_w(model.total_mass_kg(load), 0.0, 0.0))
    expected12 = p(1.1) * t[0, 1] + p(0.1) * t[1, 2] + p(0.0) * t[2, 0]
    expected21 = p(1.1) * t[0, 2] + p(1.0) * t[2, 1] + p(0.0) * t[1, 0]
    assert e12 == pytest.approx(expected12, rel=1e-12)
    assert e21 == pytest.approx(expected21, rel=1e-12)


def test_hover_service_costs_energy_ground_service_does_not():
    problem = generate(3, 1, seed=2, energy="rh", service_s=60.0)
    hover = dataclasses.replace(problem, fleet=(dataclasses.replace(problem.fleet[0], service_mode="hover"),))
    diff = trip_energy(hover, 0, (1,))[0] - trip_energy(problem, 0, (1,))[0]
    model = problem.fleet[0].model
    assert diff == pytest.approx(60.0 * float(model.hover_power_w(problem.parcel_kg[1])), rel=1e-12)


def test_monotonicity_is_detected():
    assert pruning_rule(generate(5, 1, energy="rh"), 0).monotone_power
    # Murray & Raj's nonlinear model at 31.2928 m/s: a 1-lb parcel lowers cruise power (docs/energy-models.md §"mfstsp-nonlinear")
    problem = read_mfstsp_multitrip(DATA / "mfstsp_tiny", 101)
    rule = pruning_rule(problem, 0)
    assert not rule.monotone_power and rule.triangle and rule.exact
    lipo = dataclasses.replace(problem.fleet[0], battery=_FakeBattery(problem.fleet[0].battery))
    assert not pruning_rule(dataclasses.replace(problem, fleet=(lipo,)), 0).exact


def test_a_power_table_that_ends_in_inf_is_still_monotone():
    # masses the model cannot fly have infinite power: inf after inf is no decrease
    problem = generate(5, 1, energy="rh", capacity_kg=3.0)
    model = problem.fleet[0].model
    heavy = float(model.total_mass_kg(1.5))
    capped = dataclasses.replace(problem.fleet[0], model=_capped(model, heavy))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rule = pruning_rule(dataclasses.replace(problem, fleet=(capped,)), 0)
    assert rule.monotone_power and rule.exact
    falling = dataclasses.replace(problem.fleet[0], model=_capped(model, heavy, above=0.0))
    assert not pruning_rule(dataclasses.replace(problem, fleet=(falling,)), 0).monotone_power


def _capped(model, mass_kg: float, above: float = np.inf):
    """``model`` with power ``above`` over ``mass_kg`` (default inf: it cannot fly that heavy)."""

    class Capped(type(model)):
        def power_w(self, mass, airspeed_m_s, climb_m_s):
            power = np.asarray(super().power_w(mass, airspeed_m_s, climb_m_s), dtype=float)
            return np.where(np.asarray(mass) > mass_kg, above, power)

    capped = copy.copy(model)
    capped.__class__ = Capped
    return capped


class _FakeBattery:
    """A battery that implements the protocol without being the ideal budget."""

    def __init__(self, inner: Battery):
        self.inner = inner

    @property
    def usable_j(self):
        return self.inner.usable_j

    def feasible(self, powers_w, durations_s):
        return self.inner.feasible(powers_w, durations_s)

    def reserve_time_s(self, powers_w, durations_s, hover_power_w):
        return self.inner.reserve_time_s(powers_w, durations_s, hover_power_w)


def _all_feasible_sets(problem):
    """Brute force: every order of every subset within capacity, checked exactly."""
    cls = problem.fleet[0]
    customers = [int(c) for c in problem.customers if problem.parcel_kg[c] <= cls.capacity_kg]
    sets = set()
    for m in range(1, len(customers) + 1):
        for subset in itertools.combinations(customers, m):
            if problem.parcel_kg[list(subset)].sum() > cls.capacity_kg + 1e-12:
                continue
            orders = np.array(list(itertools.permutations(subset)))
            if evaluate_trips(problem, 0, orders).feasible.any():
                sets.add(frozenset(subset))
    return sets


@pytest.mark.parametrize("vehicles", [101, 103])
def test_lower_bound_pruning_is_exact_for_a_non_monotone_model(vehicles):
    name = "20170608T121944818056"
    folder = shared_path("data", "mfstsp", "Problems", name)
    problem = read_mfstsp_multitrip(folder, vehicles)
    pool = enumerate_trips(problem)
    assert pool.complete and pool.exact_pruning
    assert {frozenset(c) for c in pool.customers} == _all_feasible_sets(problem)


def test_problem_validation_names_the_field():
    problem = generate(3, 1)
    with pytest.raises(SpecError, match="objective"):
        dataclasses.replace(problem, objective=("speed",))
    with pytest.raises(SpecError, match=r"fleet\[0\].count"):
        dataclasses.replace(problem, fleet=(dataclasses.replace(problem.fleet[0], count=0),))
    with pytest.raises(SpecError, match="parcel_kg"):
        dataclasses.replace(problem, parcel_kg=np.array([0.0, -1.0, 0.2, 0.3]))
    with pytest.raises(SpecError, match=r"due_s\[1\]"):
        dataclasses.replace(problem, ready_s=np.array([0.0, 50.0, 0, 0]), due_s=np.array([0.0, 10.0, 99, 99]))
    with pytest.raises(SpecError, match=r"fleet\[0\].cruise_s"):
        dataclasses.replace(problem, fleet=(dataclasses.replace(problem.fleet[0], cruise_s=np.zeros((2, 2))),))
