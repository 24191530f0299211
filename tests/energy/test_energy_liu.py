"""Model liu (Liu et al. 2017 in Zhang et al. 2020 eqs. 18-19, general form)."""

import math

import numpy as np
import pytest

from truckdrone.energy import get_model, preset
from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.murray_raj import liu_power_w
from truckdrone.energy.models.rotor import profile_factors
from truckdrone.energy.specs import Drone, Environment

# Liu et al. (2017) fit for the 3DR IRIS+, the constants of docs/energy-models.md §"mfstsp-nonlinear" (Murray & Raj's code):
# k1 = 0.8554, k2 = sqrt(2 n rho s) = 0.3051, c2 = 0.3177, c4 = 1/2 rho CDA = 0.0296, c5 = 0.0279, alpha = 10 deg.
RHO = 1.225
IRIS = Drone(name="iris-liu", body_mass_kg=1.5, n_rotors=4, rotor_area_m2=0.3051 ** 2 / (2 * 4 * RHO),
             body_drag_coef=1.0, body_area_m2=2 * 0.0296 / RHO, battery_area_m2=0.0, payload_area_m2=0.0,
             efficiency=1.0, induced_power_factor=0.8554)
IRIS_ENV = Environment(air_density_kg_m3=RHO, gravity_m_s2=9.8)


@pytest.fixture(scope="module")
def iris():
    return get_model("liu", IRIS, IRIS_ENV, c2=0.3177, c5=0.0279, angle_of_attack_deg=10.0)


def test_general_form_with_iris_constants_is_mfstsp_nonlinear(iris):
    # With Liu's IRIS+ parameters the general form must give Murray & Raj's hard-coded model
    # (energy.models.murray_raj.liu_power_w) in level flight and climbs: same formula, so 1e-12.
    mass = np.array([1.5, 1.5 + 0.453592, 1.5 + 2.26796])[:, None]
    speeds = np.array([0.0, 15.6464, 31.2928])[None, :]
    np.testing.assert_allclose(iris.power_w(mass, speeds, 0.0), liu_power_w(mass, speeds, 0.0), rtol=1e-12)
    np.testing.assert_allclose(iris.power_w(mass, 0.0, 7.8232), liu_power_w(mass, 0.0, 7.8232), rtol=1e-12)


def test_descent_is_cheaper_than_hover_with_signed_vertical_speed(iris):
    # Liu's induced term k1 T (V_z/2 + sqrt((V_z/2)^2 + T/k2^2)) with signed V_z: descending costs
    # less than hovering (Liu's field tests: -8.5 %); Murray & Raj's code uses |V_z| instead.
    hover = float(iris.power_w(1.5, 0.0, 0.0))
    descent = float(iris.power_w(1.5, 0.0, -3.9116))
    assert descent < hover < float(iris.power_w(1.5, 0.0, 3.9116))
    assert descent < float(liu_power_w(1.5, 0.0, -3.9116))


def test_level_epm_is_zhang_eq_19():
    # Zhang eq. (19) written out: E_pm = k1 T^1.5 / (sqrt(2 n rho s) V) + 1/2 rho CDA V^2 + c2 T^1.5 / V,
    # T from eq. (18) with alpha from eq. (15) and c5 = 0 by default.
    p = preset("zhang-small")
    d, env = p.drone.with_(efficiency=1.0), p.environment
    model = get_model("liu", d, env)
    v, mass = 12.0, d.empty_mass_kg + 0.5
    w = env.gravity_m_s2 * mass
    half_rho_cda = 0.5 * env.air_density_kg_m3 * (d.body_battery_drag_area_m2 + d.payload_drag_area_m2)
    thrust = math.hypot(w, half_rho_cda * v * v)
    c2 = profile_factors(d, env.air_density_kg_m3)[0]
    expected = (d.induced_power_factor * thrust ** 1.5 / (math.sqrt(2 * d.n_rotors * env.air_density_kg_m3
                                                                    * d.rotor_area_m2) * v)
                + half_rho_cda * v * v + c2 * thrust ** 1.5 / v)
    assert float(model.epm_j_per_m(0.5, v)) == pytest.approx(expected, rel=1e-12)


def test_defaults_come_from_the_drone():
    # c2 defaults to the blade-element kappa2 (0.790 for Zhang's small drone, Table C.2), k1 to kappa.
    p = preset("zhang-small")
    model = get_model("liu", p.drone, p.environment)
    assert model.c2 == pytest.approx(0.790, abs=0.0005)
    assert model.k1 == p.drone.induced_power_factor
    assert model.c5 == 0.0


def test_lift_from_horizontal_motion_lowers_power(iris):
    no_lift = get_model("liu", IRIS, IRIS_ENV, c2=0.3177, c5=0.0, angle_of_attack_deg=10.0)
    assert float(iris.power_w(1.5, 20.0, 0.0)) < float(no_lift.power_w(1.5, 20.0, 0.0))
    assert float(iris.power_w(1.5, 0.0, 0.0)) == pytest.approx(float(no_lift.power_w(1.5, 0.0, 0.0)), rel=1e-15)


def test_efficiency_and_avionics():
    p = preset("zhang-small")
    base = get_model("liu", p.drone.with_(efficiency=1.0), p.environment)
    model = get_model("liu", p.drone.with_(efficiency=0.7, avionics_power_w=20.0), p.environment)
    np.testing.assert_allclose(model.power_w(2.57, [0.0, 10.0], 0.0),
                               base.power_w(2.57, [0.0, 10.0], 0.0) / 0.7 + 20.0, rtol=1e-12)


@pytest.mark.parametrize("params, field", [({"c2": -1.0}, "c2"), ({"k1": float("nan")}, "k1"),
                                           ({"angle_of_attack_deg": 95.0}, "angle_of_attack_deg")])
def test_bad_parameters_name_the_field(params, field):
    p = preset("zhang-small")
    with pytest.raises(SpecError, match=field):
        get_model("liu", p.drone, p.environment, **params)
