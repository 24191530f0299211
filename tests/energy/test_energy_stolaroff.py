"""Model r2 (Stolaroff et al. 2018 in Zhang et al. 2020 eqs. 12-16) and the induced-velocity solver."""

import math

import numpy as np
import pytest

from truckdrone.energy import get_model, preset
from truckdrone.energy.models.rotor import disc_flow, induced_velocity
from truckdrone.energy.registry import model_names

SPEEDS = np.arange(1.0, 25.0 + 1e-9, 0.05)
ROTOR_17_INCH_M2 = math.pi * (17 * 0.0254 / 2) ** 2
"""Disc of a 17-inch rotor; the disc Zhang's own kappa2/kappa3 of the large drone imply (docs/energy-fidelity.md)."""


@pytest.fixture(scope="module")
def small():
    p = preset("zhang-small")
    return p, get_model("r2", p.drone, p.environment)


def test_small_drone_epm_at_5_m_s(small):
    # Zhang et al. (2020) §4.2.1, Fig. 6 text: "at 5 m/s ... 43 J/m for R2" (round-trip mean, 0.5 kg).
    # Published to 2 significant figures, so +-0.5 J/m; we get 43.10.
    _, model = small
    assert model.epm_round_trip_j_per_m(0.5, 5.0) == pytest.approx(43.0, abs=0.5)


def test_small_drone_minimum_epm(small):
    # Zhang §4.2.1: minimum R2 E_pm 28.2 J/m, energy-minimising speed "about 10-11 m/s".  Our curve
    # is flat there: 28.13 J/m at 9.55 m/s, 28.24 J/m at 10 m/s (Zhang's base speed).  28.2 is
    # given to 0.1 J/m; we allow 0.1 J/m for reading a flat curve, and 9-11 m/s for its minimiser.
    _, model = small
    epm = model.epm_round_trip_j_per_m(0.5, SPEEDS)
    assert epm.min() == pytest.approx(28.2, abs=0.1)
    assert model.epm_round_trip_j_per_m(0.5, 10.0) == pytest.approx(28.2, abs=0.1)
    assert 9.0 <= model.optimal_airspeed_m_s(0.5, round_trip=True) <= 11.0


def test_small_drone_max_range(small):
    # Zhang §4.2.1, Fig. 7: maximum R2 range "about 4 km" (eq. 17, 1 kg battery, 540 kJ/kg, gamma 0.5,
    # f 1.2).  We get 3.999 km; "about" read as +-2 %.
    p, model = small
    assert model.range_m(p.battery, 0.5, SPEEDS).max() == pytest.approx(4000.0, rel=0.02)


@pytest.mark.skipif("rh" not in model_names(), reason="model rh (energy/models/dorling.py) is not available")
def test_small_drone_r2_close_to_rh_below_8_m_s(small):
    # Zhang §4.2.1: "R2 and RH are remarkably similar for speeds up to 8 m/s".  Ours: within 2.6 %
    # on 1-7 m/s (3 % allowed), 6.5 % at 8 m/s (7 % allowed) where the parasite power starts to count.
    p, model = small
    rh = get_model("rh", p.drone, p.environment)
    v = np.arange(1.0, 7.0 + 1e-9, 0.25)
    rel = model.epm_round_trip_j_per_m(0.5, v) / rh.epm_round_trip_j_per_m(0.5, v) - 1.0
    assert np.abs(rel).max() < 0.03
    assert abs(model.epm_round_trip_j_per_m(0.5, 8.0) / rh.epm_round_trip_j_per_m(0.5, 8.0) - 1.0) < 0.07


@pytest.mark.skipif("rh" not in model_names(), reason="model rh (energy/models/dorling.py) is not available")
def test_hover_is_rh_power(small):
    # At V = 0 eqs. (12)-(14) give T = W, v_i = sqrt(W / (2 n rho s)): Zhang eq. (7) over eta = RH.
    p, model = small
    rh = get_model("rh", p.drone, p.environment)
    payload = np.array([0.0, 0.2, 0.5])
    np.testing.assert_allclose(model.hover_power_w(payload), rh.hover_power_w(payload), rtol=1e-12)


def test_large_drone_stated_parameters_pinned():
    # Zhang Table C.2 large drone as stated (rotor disc 0.027 m^2): OUR values, pinned to 0.1 %.
    # Zhang §4.2.2 publishes 467-486 J/m at 5 m/s, 235-243 at 10 m/s, minimum 212 J/m at ~13 m/s
    # and 5.4 km range for R2; the stated disc cannot give them (docs/energy-fidelity.md).
    p = preset("zhang-large")
    model = get_model("r2", p.drone, p.environment)
    assert model.epm_round_trip_j_per_m(7.0, 5.0) == pytest.approx(1157.38, rel=1e-3)
    assert model.epm_round_trip_j_per_m(7.0, 10.0) == pytest.approx(629.87, rel=1e-3)
    assert model.epm_round_trip_j_per_m(7.0, SPEEDS).min() == pytest.approx(497.02, rel=1e-3)


def test_large_drone_with_17_inch_rotors_reproduces_zhang():
    # With a 17-inch disc (the radius Zhang's own kappa3/kappa2 of Table C.2 imply) R2 gives Zhang
    # §4.2.2's numbers: 467 J/m at 5 m/s, 235 at 10, minimum 212 J/m near 13 m/s, range 5.4 km.
    # Published to 3 significant figures (range to 2); tolerance 1 % (2 % for the range).
    p = preset("zhang-large")
    model = get_model("r2", p.drone.with_(rotor_area_m2=ROTOR_17_INCH_M2), p.environment)
    assert model.epm_round_trip_j_per_m(7.0, 5.0) == pytest.approx(467.0, rel=0.01)
    assert model.epm_round_trip_j_per_m(7.0, 10.0) == pytest.approx(235.0, rel=0.01)
    assert model.epm_round_trip_j_per_m(7.0, SPEEDS).min() == pytest.approx(212.0, rel=0.01)
    assert 12.0 <= model.optimal_airspeed_m_s(7.0, round_trip=True) <= 14.0
    assert model.range_m(p.battery, 7.0, SPEEDS).max() == pytest.approx(5400.0, rel=0.02)


def test_vertical_climb_and_descent_closed_form(small):
    # Pure vertical flight: T = W +- D (drag along the weight), and eq. (14) becomes
    # v_i (V_z + v_i) = k, so v_i = -V_z/2 + sqrt(V_z^2/4 + k), P = T (V_z + v_i) / eta.
    p, model = small
    d, env = p.drone, p.environment
    mass = d.empty_mass_kg + 0.5
    w = env.gravity_m_s2 * mass
    k = w / (2 * d.n_rotors * env.air_density_kg_m3 * d.rotor_area_m2)
    cda = d.body_battery_drag_area_m2 + d.payload_drag_area_m2
    for vz in (3.0, -2.0):
        drag = 0.5 * env.air_density_kg_m3 * cda * vz * abs(vz)
        vi = -vz / 2 + math.sqrt(vz * vz / 4 + k)
        expected = (w + drag) * (vz + vi) / d.efficiency
        assert float(model.power_w(mass, 0.0, vz)) == pytest.approx(expected, rel=1e-12)
    hover = float(model.power_w(mass, 0.0, 0.0))
    assert float(model.power_w(mass, 0.0, 3.0)) > hover > float(model.power_w(mass, 0.0, -2.0))


def test_inclined_flight_is_continuous_with_level(small):
    p, model = small
    mass = p.drone.empty_mass_kg
    level = model.power_w(mass, 10.0, 0.0)
    np.testing.assert_allclose(model.power_w(mass, 10.0, [1e-7, -1e-7]), level, rtol=1e-6)
    assert model.power_w(mass, 10.0, 2.0) > level > model.power_w(mass, 10.0, -2.0) >= 0.0


def test_power_broadcasts(small):
    _, model = small
    out = model.power_w(np.array([[2.07], [2.57]]), np.array([0.0, 5.0, 10.0]), 0.0)
    assert out.shape == (2, 3)
    assert out[1, 2] == pytest.approx(float(model.power_w(2.57, 10.0, 0.0)), rel=1e-12)


def test_induced_velocity_solves_eq_14_everywhere():
    # Residual of v_i sqrt(V_par^2 + (V_perp + v_i)^2) = k over random states, including fast
    # inclined descents (V_perp << 0), where the solver may leave the normal working state.
    rng = np.random.default_rng(1)
    k = rng.uniform(1.0, 500.0, 20_000)
    a = rng.uniform(0.0, 40.0, k.size) * (rng.random(k.size) > 0.1)
    b = rng.uniform(-30.0, 30.0, k.size) * (rng.random(k.size) > 0.1)
    vi = induced_velocity(k, a, b)
    assert np.all(vi > 0)
    residual = vi * np.sqrt(a * a + (b + vi) ** 2) - k
    np.testing.assert_allclose(residual, 0.0, atol=1e-9 * k.max())
    normal = (b >= 0) | (-b * a < k)
    assert np.all(b[normal] + vi[normal] > 0)  # flow down through the disc on the hover branch


def test_induced_velocity_hover_and_fast_flight_limits():
    # Hover: v_i = sqrt(k); fast level flight: v_i -> k / V (Glauert).
    assert float(induced_velocity(49.0, 0.0, 0.0)) == pytest.approx(7.0, rel=1e-14)
    assert float(induced_velocity(50.0, 1000.0, 0.0)) == pytest.approx(0.05, rel=1e-5)


def test_disc_flow_level_is_v_sin_and_cos_alpha():
    # Zhang eq. (15): tan alpha = D / W; the free stream through the disc is V sin alpha.
    v, drag, weight = 10.0, 7.5, 25.0
    alpha = math.atan(drag / weight)
    normal, parallel = disc_flow(v, 0.0, drag, weight)
    assert float(normal) == pytest.approx(v * math.sin(alpha), rel=1e-14)
    assert float(parallel) == pytest.approx(v * math.cos(alpha), rel=1e-14)


@pytest.mark.parametrize("name", ["r2", "r3", "liu"])
def test_power_rises_with_mass_in_every_flight_state(name):
    # Physical sanity of the component models: more mass, more power, in hover, level, climbing and
    # descending flight (the payload's drag only adds to it).
    p = preset("zhang-small")
    model = get_model(name, p.drone, p.environment)
    mass = p.drone.empty_mass_kg + np.linspace(0.0, 1.0, 21)[:, None, None]
    speed = np.array([0.0, 5.0, 10.0, 20.0])[None, :, None]
    vz = np.array([-3.0, 0.0, 5.0])[None, None, :]
    power = model.power_w(mass, speed, vz)
    assert np.all(np.diff(power, axis=0) > 0)
