"""Murray & Raj (2020) endurance models against the values of docs/energy-models.md.

Tolerance 1e-6 (relative for powers, absolute in s for endurances): the page
prints values to 6 decimals, and the archive reproduces them to print rounding.
"""

import numpy as np
import pytest

from truckdrone.energy import LB_TO_KG, get_model, matternet_m2
from truckdrone.energy.profile import FlightProfile, Segment, SegmentKind as K


def test_empty_hover_power():
    model = get_model("mfstsp-nonlinear", matternet_m2(101).drone)
    assert model.hover_power_w(0.0) == pytest.approx(175.922498, abs=1e-6)


@pytest.mark.parametrize("payload_lb, cruise, climb, descent", [
    (0, 1453.475, 302.413, 232.587),
    (1, 1417.452, 422.269, 334.117),
    (5, 1440.702, 994.295, 835.968),
])
def test_segment_powers_fast_uav(payload_lb, cruise, climb, descent):
    """docs/energy-models.md §"mfstsp-nonlinear" segment powers at q = 31.2928, p = 15.6464, r = 7.8232 (3 decimals given)."""
    model = get_model("mfstsp-nonlinear", matternet_m2(101).drone)
    mass = 1.5 + payload_lb * LB_TO_KG
    assert model.power_w(mass, 31.2928, 0.0) == pytest.approx(cruise, abs=5e-4)
    assert model.power_w(mass, 0.0, 15.6464) == pytest.approx(climb, abs=5e-4)
    assert model.power_w(mass, 0.0, -7.8232) == pytest.approx(descent, abs=5e-4)


@pytest.mark.parametrize("payload_lb, cruise, climb, descent", [
    (0, 224.939, 232.587, 202.418),
    (1, 285.130, 334.117, 295.682),
    (5, 656.207, 835.968, 765.199),
])
def test_segment_powers_slow_uav(payload_lb, cruise, climb, descent):
    model = get_model("mfstsp-nonlinear", matternet_m2(103).drone)
    mass = 1.5 + payload_lb * LB_TO_KG
    assert model.power_w(mass, 15.6464, 0.0) == pytest.approx(cruise, abs=5e-4)
    assert model.power_w(mass, 0.0, 7.8232) == pytest.approx(climb, abs=5e-4)
    assert model.power_w(mass, 0.0, -3.9116) == pytest.approx(descent, abs=5e-4)


def _sortie_7_5_8(vehicle_file):
    """Sortie 7→5→8 of problem 20170608T121355407419 (docs/rules.md §"The least schedule"): 1-lb parcel."""
    d = matternet_m2(vehicle_file).drone
    tt = 50 / d.takeoff_speed_m_s + 0.5
    lt = 50 / d.landing_speed_m_s
    scale = 31.2928 / d.cruise_speed_m_s
    m = LB_TO_KG
    return FlightProfile.from_segments([
        Segment(K.CLIMB, tt, 0, d.takeoff_speed_m_s, m),
        Segment(K.CRUISE, 181.001898 * scale, d.cruise_speed_m_s, 0, m),
        Segment(K.DESCENT, lt, 0, -d.landing_speed_m_s, m),
        Segment(K.SERVICE, 60.0),
        Segment(K.CLIMB, tt, 0, d.takeoff_speed_m_s, 0),
        Segment(K.CRUISE, 114.798635 * scale, d.cruise_speed_m_s, 0, 0),
        Segment(K.DESCENT, lt, 0, -d.landing_speed_m_s, 0),
    ])


@pytest.mark.parametrize("vehicle_file, nonlinear, linear", [
    (101, 533.909618, 387.158758),
    (102, 3072.129602, 707.943740),
    (103, 1406.935791, 1464.961726),
    (104, 2952.480011, 2965.374773),
])
def test_example_endurance(vehicle_file, nonlinear, linear):
    """docs/energy-models.md example End values; cruise times are given to 1e-6 s, hence 1e-5 s."""
    p = matternet_m2(vehicle_file)
    profile = _sortie_7_5_8(vehicle_file)
    for name, expected in (("mfstsp-nonlinear", nonlinear), ("mfstsp-linear", linear)):
        end = get_model(name, p.drone).max_duration_s(profile, p.battery)
        assert end == pytest.approx(expected, abs=1e-5), name


def test_energy_over_budget_is_infeasible():
    p = matternet_m2(101)
    model = get_model("mfstsp-nonlinear", p.drone)
    long = FlightProfile.from_segments([Segment(K.CRUISE, 1000.0, 31.2928, 0, 0)])
    assert model.max_duration_s(long, p.battery) == -np.inf
    assert not model.is_feasible(long, p.battery)


def test_vectorised_over_batch():
    p = matternet_m2(101)
    model = get_model("mfstsp-nonlinear", p.drone)
    profiles = FlightProfile.stack([_sortie_7_5_8(101), FlightProfile.from_segments([Segment(K.HOVER, 10.0)])])
    ends = model.max_duration_s(profiles, p.battery)
    assert ends.shape == (2,)
    assert ends[0] == pytest.approx(533.909618, abs=1e-5)
    assert ends[1] == pytest.approx(p.battery.usable_j / 175.922498, rel=1e-9)


def test_linear_refuses_other_speeds():
    from truckdrone.energy.errors import SpecError
    with pytest.raises(SpecError, match="cruise_speed_m_s"):
        get_model("mfstsp-linear", matternet_m2(101).drone.with_(cruise_speed_m_s=20.0))
