"""Validation of specs and the registry: bad values name their field."""

import math

import pytest

from truckdrone.energy import Battery, Drone, Environment, get_model, preset
from truckdrone.energy.errors import SpecError, UnknownNameError


@pytest.mark.parametrize("field, value", [
    ("body_mass_kg", -1.0), ("body_mass_kg", 0.0), ("battery_mass_kg", -0.1), ("rotor_area_m2", 0.0),
    ("efficiency", 0.0), ("efficiency", 1.5), ("n_rotors", 0), ("cruise_speed_m_s", -3.0),
    ("avionics_power_w", math.nan), ("payload_kg", -2.0),
])
def test_bad_drone_field_names_the_field(field, value):
    with pytest.raises(SpecError, match=field):
        Drone(**{field: value})


@pytest.mark.parametrize("kwargs, field", [
    ({"capacity_j": -5.0}, "capacity_j"),
    ({"capacity_j": 1.0, "depth_of_discharge": 0.0}, "depth_of_discharge"),
    ({"capacity_j": 1.0, "safety_factor": 0.5}, "safety_factor"),
    ({"capacity_j": 1.0, "charging_efficiency": 2.0}, "charging_efficiency"),
    ({}, "capacity_j"),
])
def test_bad_battery_field(kwargs, field):
    with pytest.raises(SpecError, match=field):
        Battery(**kwargs)


def test_battery_usable_energy():
    b = Battery(specific_energy_j_per_kg=540_000, mass_kg=1.0, depth_of_discharge=0.5, safety_factor=1.2)
    assert b.capacity_j == 540_000
    assert b.usable_j == pytest.approx(225_000)


def test_bad_environment():
    with pytest.raises(SpecError, match="air_density_kg_m3"):
        Environment(air_density_kg_m3=0)


def test_unknown_names():
    with pytest.raises(UnknownNameError, match="unknown energy model 'nope'"):
        get_model("nope", Drone())
    with pytest.raises(UnknownNameError, match="unknown drone preset 'nope'"):
        preset("nope")


def test_payload_over_capacity():
    with pytest.raises(SpecError, match="payload_kg"):
        Drone(payload_kg=3.0, max_payload_kg=2.0)
