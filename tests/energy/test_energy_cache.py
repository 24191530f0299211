"""truckdrone.energy.cache.CachedModel gives the direct model's answers."""

import numpy as np
import pytest

from truckdrone.energy import get_model, preset
from truckdrone.energy.cache import CachedModel
from truckdrone.energy.profile import FlightProfile, route_profile

# Every model computes elementwise, so cached and direct powers agree up to the last bits of
# numpy's vectorised transcendental functions: 1e-12 relative.
RTOL = 1e-12


@pytest.mark.parametrize("name, drone", [("r3", "zhang-small"), ("r2", "zhang-large"), ("liu", "zhang-small"),
                                         ("mfstsp-nonlinear", "matternet-m2")])
def test_cached_power_equals_direct_on_random_states(name, drone):
    p = preset(drone)
    model = get_model(name, p.drone, p.environment)
    cached = CachedModel(model)
    rng = np.random.default_rng(7)
    n = 5000
    # Few distinct states, many repeats, as in routing; plus fully random states.
    mass = p.drone.empty_mass_kg + rng.choice(np.round(rng.uniform(0.0, 1.0, 40), 2), n)
    speed = rng.choice([0.0, 5.0, p.drone.cruise_speed_m_s], n)
    vz = rng.choice([0.0, p.drone.takeoff_speed_m_s, -p.drone.landing_speed_m_s], n)
    for args in ((mass, speed, vz), (rng.uniform(1.0, 3.0, n), rng.uniform(0.0, 25.0, n), rng.uniform(-5, 5, n))):
        np.testing.assert_allclose(cached.power_w(*args), model.power_w(*args), rtol=RTOL)
    np.testing.assert_allclose(cached.power_w(mass, speed, vz), model.power_w(mass, speed, vz), rtol=RTOL)


def test_cache_keeps_states_between_calls_and_broadcasts():
    p = preset("zhang-small")
    cached = CachedModel(get_model("r3", p.drone, p.environment))
    out = cached.power_w(np.array([[2.07], [2.57]]), np.array([0.0, 10.0, 10.0]), 0.0)
    assert out.shape == (2, 3)
    assert len(cached._memo) == 4
    cached.power_w(2.57, 10.0, 0.0)
    assert len(cached._memo) == 4
    assert cached.power_w(np.empty((0, 3)), 1.0, 0.0).shape == (0, 3)
    cached.clear()
    assert not cached._memo


def test_cached_profile_answers_equal_direct():
    p = preset("zhang-small")
    model = get_model("r3", p.drone, p.environment)
    cached = CachedModel(model, max_entries=8)  # overflow clears the memory; answers stay right
    rng = np.random.default_rng(3)
    profiles = FlightProfile.stack([
        route_profile(list(rng.uniform(200.0, 2500.0, 3)), list(np.round(rng.uniform(0.05, 0.25, 2), 2)), p.drone,
                      service_times_s=60.0, final_hover_s=float(rng.uniform(0, 120)))
        for _ in range(200)])
    np.testing.assert_allclose(cached.profile_energy_j(profiles), model.profile_energy_j(profiles), rtol=RTOL)
    np.testing.assert_allclose(cached.max_duration_s(profiles, p.battery), model.max_duration_s(profiles, p.battery),
                               rtol=RTOL)
    assert np.array_equal(cached.is_feasible(profiles, p.battery), model.is_feasible(profiles, p.battery))
    assert cached.name == "r3" and cached.kind == model.kind


def test_limit_models_are_refused():
    p = preset("matternet-m2")
    with pytest.raises(TypeError, match="limit model"):
        CachedModel(get_model("unlimited", p.drone, p.environment))
