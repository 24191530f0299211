"""Model r3 (Kirschstein 2020 / Langelaan et al. 2017 in Zhang et al. 2020 eqs. 20-21, B1-B4)."""

import math

import numpy as np
import pytest

from truckdrone.energy import get_model, preset
from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.rotor import blade_coefficients, profile_factors
from truckdrone.energy.specs import Environment

SPEEDS = np.arange(1.0, 25.0 + 1e-9, 0.05)
ROTOR_17_INCH_M2 = math.pi * (17 * 0.0254 / 2) ** 2


def r3(preset_name, **changes):
    p = preset(preset_name)
    return p, get_model("r3", p.drone.with_(**changes) if changes else p.drone, p.environment)


def test_profile_factors_of_table_c2_small_drone():
    # Zhang Table C.2 small drone: kappa2 = 0.790 (m/kg)^1/2, kappa3 = 0.0042 (m/kg)^-1/2, from its
    # blades (N = 4, c = 0.0157 m, c_l = 0.271, c_d = 0.012, s = 0.05067 m^2).  Printed to 3 and 2
    # significant figures: half a unit of the last digit.
    p = preset("zhang-small")
    k2, k3 = profile_factors(p.drone, p.environment.air_density_kg_m3)
    assert k2 == pytest.approx(0.790, abs=0.0005)
    assert k3 == pytest.approx(0.0042, abs=0.00005)


def test_profile_factors_of_table_c2_large_drone_need_17_inch_rotors():
    # Zhang Table C.2 large drone: kappa2 = 0.683, kappa3 = 0.0868.  With the stated disc 0.027 m^2
    # the blades give 1.043 and 0.0569 (pinned, 0.1 %); with a 17-inch disc they give Zhang's values
    # (half a unit of the last printed digit).  See docs/energy-fidelity.md.
    p = preset("zhang-large")
    rho = p.environment.air_density_kg_m3
    k2, k3 = profile_factors(p.drone, rho)
    assert (k2, k3) == (pytest.approx(1.0432, rel=1e-3), pytest.approx(0.05687, rel=1e-3))
    k2, k3 = profile_factors(p.drone.with_(rotor_area_m2=ROTOR_17_INCH_M2), rho)
    assert k2 == pytest.approx(0.683, abs=0.0015)
    assert k3 == pytest.approx(0.0868, abs=0.00005)


def test_blade_coefficients_invert_profile_factors():
    c_l, c_d = blade_coefficients(0.502, 0.118, 8, 3, 0.08, 0.2, 1.225)
    drone = preset("zhang-small").drone.with_(n_rotors=8, n_blades=3, blade_chord_m=0.08, rotor_area_m2=0.2,
                                              blade_lift_coef=c_l, blade_drag_coef=c_d)
    assert profile_factors(drone, 1.225) == (pytest.approx(0.502, rel=1e-12), pytest.approx(0.118, rel=1e-12))


def test_small_drone_table_c2_as_stated_pinned():
    # Table C.2 as stated (kappa = 1): OUR values, pinned to 0.1 %.  Zhang §4.2.1 publishes 71 J/m at
    # 5 m/s and a 37.8 J/m minimum; the stated kappa = 1 gives 65.10 and 34.79 J/m (11.6 m/s), range
    # 3.23 km (docs/energy-fidelity.md).
    p, model = r3("zhang-small")
    assert model.epm_round_trip_j_per_m(0.5, 5.0) == pytest.approx(65.10, rel=1e-3)
    assert model.epm_round_trip_j_per_m(0.5, SPEEDS).min() == pytest.approx(34.79, rel=1e-3)
    assert model.range_m(p.battery, 0.5, SPEEDS).max() == pytest.approx(3234.0, rel=1e-3)


def test_small_drone_with_kirschstein_kappa_reproduces_zhang():
    # With Kirschstein's kappa = 1.15 (Zhang §3.3), which Zhang's R3 curves evidently used:
    # 71 J/m at 5 m/s (2 significant figures: +-0.5), 37.8 J/m at the 10-m/s base speed where
    # Zhang reads its "minimum" (ours 37.91; 0.15 J/m for reading a flat curve), maximum range
    # "about 3 km" (ours 3.09 km; +-5 %).  Our true minimum is 36.44 J/m at 11.85 m/s.
    p, model = r3("zhang-small", induced_power_factor=1.15)
    assert model.epm_round_trip_j_per_m(0.5, 5.0) == pytest.approx(71.0, abs=0.5)
    assert model.epm_round_trip_j_per_m(0.5, 10.0) == pytest.approx(37.8, abs=0.15)
    assert model.epm_round_trip_j_per_m(0.5, SPEEDS).min() == pytest.approx(36.44, rel=1e-3)
    assert 10.0 <= model.optimal_airspeed_m_s(0.5, round_trip=True) <= 12.0
    assert model.range_m(p.battery, 0.5, SPEEDS).max() == pytest.approx(3000.0, rel=0.05)


def test_large_drone_pinned_and_with_17_inch_rotors():
    # Zhang §4.2.2 (7 kg payload): R3 1090 J/m at 5 m/s, 539 at 10 m/s, minimum 416 J/m near 16 m/s,
    # range 2.1-2.8 km over payloads 7-0 kg.  Stated parameters (0.027 m^2, kappa = 1): OUR values
    # pinned (0.1 %).  17-inch disc and kappa = 1.15: 1089.5 (1 %), 534.8 vs 539 (1 %), range 2.10-2.85
    # km (3 %); the minimum stays 5 % below (394.7 at 17.45 m/s, pinned) - docs/energy-fidelity.md.
    p, stated = r3("zhang-large")
    assert stated.epm_round_trip_j_per_m(7.0, 5.0) == pytest.approx(1984.5, rel=1e-3)
    assert stated.epm_round_trip_j_per_m(7.0, 10.0) == pytest.approx(1002.5, rel=1e-3)
    p, model = r3("zhang-large", rotor_area_m2=ROTOR_17_INCH_M2, induced_power_factor=1.15)
    assert model.epm_round_trip_j_per_m(7.0, 5.0) == pytest.approx(1090.0, rel=0.01)
    assert model.epm_round_trip_j_per_m(7.0, 10.0) == pytest.approx(539.0, rel=0.01)
    assert model.epm_round_trip_j_per_m(7.0, SPEEDS).min() == pytest.approx(394.7, rel=1e-3)
    ranges = model.range_m(p.battery, np.array([7.0, 0.0]), 10.0)
    np.testing.assert_allclose(ranges, [2100.0, 2800.0], rtol=0.03)


def test_vertical_climb_closed_form():
    # Vertical climb (theta = 90 deg): T = W + D, w (V_z + w) = T / (2 n rho s), and B1 reduces to
    # kappa T w + T V_z + kappa2 W^1.5 (no edgewise speed); battery power divides by eta.
    p, model = r3("zhang-small", induced_power_factor=1.15)
    d, env = p.drone, p.environment
    mass, vz = d.empty_mass_kg, 4.0
    w_n = env.gravity_m_s2 * mass
    thrust = w_n + 0.5 * env.air_density_kg_m3 * d.body_battery_drag_area_m2 * vz * vz
    k = thrust / (2 * d.n_rotors * env.air_density_kg_m3 * d.rotor_area_m2)
    w = -vz / 2 + math.sqrt(vz * vz / 4 + k)
    expected = (1.15 * thrust * w + thrust * vz + model.kappa2 * w_n ** 1.5) / d.efficiency
    assert float(model.power_w(mass, 0.0, vz)) == pytest.approx(expected, rel=1e-12)


def test_45_degree_climb_uses_law_of_cosines_thrust():
    # Eq. (20) read as T^2 = W^2 + D^2 + 2 W D sin(theta): the climb power term T V_perp must equal
    # parasite plus climb power, 1/2 rho CDA |V|^3 + W V_z (B1), whatever the disc tilt.
    p, model = r3("zhang-small")
    d, env = p.drone, p.environment
    flat = model.drone.with_(blade_drag_coef=0.0, induced_power_factor=0.0, efficiency=1.0)
    bare = get_model("r3", flat, env)
    mass, v = d.empty_mass_kg, 8.0
    w_n = env.gravity_m_s2 * mass
    speed = math.hypot(v, v)
    expected = 0.5 * env.air_density_kg_m3 * d.body_battery_drag_area_m2 * speed ** 3 + w_n * v
    assert float(bare.power_w(mass, v, v)) == pytest.approx(expected, rel=1e-12)


def test_efficiency_and_avionics_enter_as_battery_power():
    # power_w = P_rotor / eta + P_avio (Zhang B3-B4 with eta_c = 1 on the battery side).
    p, base = r3("zhang-small")
    model = get_model("r3", p.drone.with_(efficiency=0.5, avionics_power_w=100.0), p.environment)
    mass = np.array([2.07, 2.57])
    expected = base.power_w(mass, 10.0, 0.0) * p.drone.efficiency / 0.5 + 100.0
    np.testing.assert_allclose(model.power_w(mass, 10.0, 0.0), expected, rtol=1e-12)


def test_fast_descent_never_charges_the_battery():
    p, model = r3("kirschstein-octocopter")
    power = model.power_w(14.5, np.array([0.0, 10.0, 22.2]), -22.2)
    assert np.all(power >= p.drone.avionics_power_w)
    assert np.all(np.isfinite(power))


def test_b4_closed_form_equals_profile_energy():
    # Zhang eq. (B4): per-metre energy of ascent at 45 deg, level flight, descent at 45 deg and hover
    # equals the energy of the same flight profile divided by its distance.
    p, model = r3("kirschstein-octocopter")
    for payload, hover_s in ((2.5, 300.0), (0.0, 0.0)):
        profile = model.delivery_profile(9000.0, payload, hover_s=hover_s)
        energy = float(model.profile_energy_j(profile))
        assert float(model.delivery_epm_j_per_m(9000.0, payload, hover_s=hover_s)) == pytest.approx(energy / 9000.0,
                                                                                                   rel=1e-12)
    with pytest.raises(SpecError, match="distance_m"):
        model.delivery_profile(200.0, 0.0)


def test_kirschstein_octocopter_preset():
    # Zhang §3.3 quotes kappa = 1.15, kappa2 = 0.502, kappa3 = 0.118 and a loaded E_pm of 131.5 J/m at
    # 22.2 m/s (no avionics, no wind).  The preset's blades reproduce kappa2, kappa3 (to the printed
    # digits) and its drag area is calibrated to 131.5 J/m (checked to 0.05 J/m); its battery makes
    # the quoted 9-km flight radius (5 min hover, out loaded, back empty) the limit.
    p, model = r3("kirschstein-octocopter")
    assert model.kappa2 == pytest.approx(0.502, abs=0.0005)
    assert model.kappa3 == pytest.approx(0.118, abs=0.0005)
    no_avionics = get_model("r3", p.drone.with_(avionics_power_w=0.0), p.environment)
    assert float(no_avionics.epm_j_per_m(2.5, 22.2)) == pytest.approx(131.5, abs=0.05)

    def mission_j(radius_m):
        out = model.profile_energy_j(model.delivery_profile(radius_m, 2.5, hover_s=300.0))
        back = model.profile_energy_j(model.delivery_profile(radius_m, 0.0))
        return float(out + back)

    assert mission_j(9000.0) <= p.battery.usable_j < mission_j(9100.0)


def test_headwind_raises_energy_per_metre():
    p, model = r3("kirschstein-octocopter")
    windy = get_model("r3", p.drone, Environment(headwind_m_s=10.0))
    assert float(windy.epm_j_per_m(2.5, 32.2)) > float(model.epm_j_per_m(2.5, 22.2))


def test_blade_lift_needed_for_profile_power():
    p = preset("zhang-small")
    with pytest.raises(SpecError, match="blade_lift_coef"):
        get_model("r3", p.drone.with_(blade_lift_coef=0.0), p.environment)


def test_hover_closed_form():
    # B1 at V = 0 (the hover term of B4): T = W, w = sqrt(W / (2 n rho s)), P = (kappa W w + kappa2 W^1.5) / eta.
    p, model = r3("zhang-small", induced_power_factor=1.15)
    d, env = p.drone, p.environment
    w_n = env.gravity_m_s2 * (d.empty_mass_kg + 0.5)
    w = math.sqrt(w_n / (2 * d.n_rotors * env.air_density_kg_m3 * d.rotor_area_m2))
    expected = (1.15 * w_n * w + model.kappa2 * w_n ** 1.5) / d.efficiency
    assert float(model.hover_power_w(0.5)) == pytest.approx(expected, rel=1e-12)
