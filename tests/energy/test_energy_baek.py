"""The baek model: Baek et al. (2018) eqs. (1)-(8) on the ar-drone-2 preset.

The paper leaves the drag area, the rotor constant and the per-motor reading of
eq. (6) open; ``docs/battery.md`` calibrates them to the one number it gives for
the drone alone, the Fig. 1 optimum (6.96 Wh at 8.5 m/s for 100 g over 1 km).
"""

import math

import numpy as np
import pytest

from truckdrone.energy import get_model, preset
from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.baek import MAX_ROTOR_SPEED_RAD_S, BaekArDrone, motor_power_w
from truckdrone.energy.task_table import task_profile


@pytest.fixture(scope="module")
def model():
    p = preset("ar-drone-2")
    return get_model("baek", p.drone, p.environment)


def task_energy_wh(model, payload_kg, distance_m, speeds):
    powers, durations = task_profile(model, payload_kg, distance_m, speeds)
    return np.sum(powers * durations, axis=-1) / 3600.0


def test_fig1_minimum_energy_and_speed(model):
    # Baek et al. (2018) Fig. 1 / §2: 100 g payload, 1 km, minimum 6.96 Wh at 8.5 m/s.  The constants were
    # calibrated to this point and then rounded to 3 digits (C_t = 0.0557, A_f C_d = 0.094 m^2): 0.02 Wh and
    # 0.1 m/s cover the rounding; the paper quotes 3 digits.
    speeds = np.arange(5.0, 12.0, 0.01)
    energy = task_energy_wh(model, 0.1, 1000.0, speeds)
    k = int(np.argmin(energy))
    assert energy[k] == pytest.approx(6.96, abs=0.02)
    assert speeds[k] == pytest.approx(8.5, abs=0.1)


def test_fig1_curve_flat_above_7(model):
    # Fig. 1: "virtually constant from about 7.0 m/s on" up to the 11 m/s maximum; ours is within 8 % of the
    # minimum there (7.22 and 7.48 Wh), while 5 m/s costs 25 % more.
    e_min = 6.96
    e7, e11, e5 = task_energy_wh(model, 0.1, 1000.0, np.array([7.0, 11.0, 5.0]))
    assert e7 / e_min - 1 < 0.08 and e11 / e_min - 1 < 0.08
    assert e5 / e_min - 1 > 0.2


def test_rotor_speed_is_eq4_and_eq5(model):
    # eqs. (4)-(5) written out with the lumped constants K = r^2 rho A_p C_t and rho A_f C_d, rho A_t C_d
    rho, g = 1.225, 9.81
    k_rot = 0.10 ** 2 * rho * 4 * 0.031416 * 0.0557
    m, vh, vv = 0.62, 9.0, 3.0
    omega_h = (4 * m ** 2 * g ** 2 + rho ** 2 * 0.094 ** 2 * vh ** 4) ** 0.25 / math.sqrt(k_rot)
    omega_v = math.sqrt(2 * m * g + rho * 0.05 * vv ** 2) / math.sqrt(k_rot)
    assert model.rotor_constant_kg_m == pytest.approx(k_rot, rel=1e-12)
    assert model.rotor_speed_rad_s(m, vh, 0.0) == pytest.approx(omega_h, rel=1e-12)
    assert model.rotor_speed_rad_s(m, 0.0, vv) == pytest.approx(omega_v, rel=1e-12)


def test_power_is_four_motors_of_eq6(model):
    # eq. (6): g(500) = 2.258e-7*500^3 + 3.866e-5*500^2 + 5.137e-3*500 + 2.616 = 42.99 W per motor
    assert motor_power_w(500.0) == pytest.approx(28.225 + 9.665 + 2.5685 + 2.616, rel=1e-12)
    omega = model.rotor_speed_rad_s(0.52, 4.0, 0.0)
    assert model.power_w(0.52, 4.0, 0.0) == pytest.approx(4 * motor_power_w(omega), rel=1e-12)


def test_climb_and_descent_cost_the_same(model):
    # eq. (5) has v_v squared, so eq. (8) charges take-off and landing alike
    assert model.power_w(0.6, 0.0, 3.0) == pytest.approx(model.power_w(0.6, 0.0, -3.0), rel=1e-15)
    assert model.power_w(0.6, 0.0, 3.0) > model.hover_power_w(0.18)


def test_hover_and_speed_limits(model):
    # §4: omega_max = 500 rad/s.  Hover with the heaviest payload of Tables 2-3 (400 g) stays below it, and
    # the 11 m/s maximum speed of Fig. 1 is reachable with 400 g (ours 11.09 m/s; 12.8 m/s with 100 g).
    assert model.rotor_speed_rad_s(0.42 + 0.4, 0.0, 0.0) < MAX_ROTOR_SPEED_RAD_S
    v_max = model.max_airspeed_m_s(np.array([0.0, 0.1, 0.4]))
    assert v_max[2] >= 11.0
    assert np.all(np.diff(v_max) < 0)          # Fig. 6: the maximum speed falls with the payload
    assert np.isfinite(model.power_w(0.82, v_max[2] - 1e-6, 0.0))
    assert np.isinf(model.power_w(0.82, v_max[2] + 1e-3, 0.0))


def test_power_nearly_constant_at_low_speed(model):
    # Fig. 5: "almost constant at slow horizontal speeds" (drag small next to weight), rising quickly after
    hover = model.hover_power_w(0.2)
    assert model.power_w(0.62, 2.0, 0.0) / hover - 1 < 0.01
    assert model.power_w(0.62, 10.0, 0.0) / hover - 1 > 0.3


def test_energy_optimal_speed_rises_with_payload(model):
    # §4.1 (Fig. 6b): "The energy-optimal speed should be increased as the payload increases"
    speeds = np.arange(5.0, 11.0, 0.05)
    best = [speeds[np.argmin(task_energy_wh(model, w, 500.0, speeds))] for w in (0.1, 0.2, 0.3, 0.4)]
    assert all(b2 > b1 for b1, b2 in zip(best, best[1:]))


def test_bad_parameters_name_the_field():
    drone = preset("ar-drone-2").drone
    with pytest.raises(SpecError, match="thrust_coef"):
        BaekArDrone(drone, thrust_coef=0.0)
    with pytest.raises(SpecError, match="vertical_drag_area_m2"):
        BaekArDrone(drone, vertical_drag_area_m2=-1.0)
