"""The lift-to-drag model ``ld`` against D'Andrea (2014), Figliozzi (2018) and Zhang et al. (2020)."""

import dataclasses
import json

import numpy as np
import pytest

from truckdrone.energy import Environment, get_model, preset
from truckdrone.energy.errors import SpecError
from truckdrone.cli.main import main

KMH = 1000.0 / 3600.0          # km/h -> m/s
HEADWIND_30_KMH = 30.0 * KMH   # D'Andrea's headwind, quoted as 8.33 m/s


def dandrea(headwind=0.0, avionics=True):
    p = preset("dandrea-2014")
    drone = p.drone if avionics else p.drone.with_(avionics_power_w=0.0)
    return get_model("ld", drone, dataclasses.replace(p.environment, headwind_m_s=headwind))


def test_dandrea_power_590_w():
    # D'Andrea (2014) via Zhang et al. (2020) Sec. 3.2: P = 590 W (D'Andrea: 0.59 kW, two significant
    # digits).  Ours: 2*3*2 kg * 45 km/h / (370 * 3 * 0.5) kW + 0.1 kW = 586.49 W; pinned to 1e-9,
    # and equal to the published figure at its two digits.
    model = dandrea()
    power = float(model.power_w(6.0, 12.5))
    assert power == pytest.approx(6.0 * 45.0 / (370.0 * 3.0 * 0.5) * 1000.0 + 100.0, rel=1e-12)
    assert power == pytest.approx(586.486486, abs=1e-6)
    assert round(power, -1) == 590.0


@pytest.mark.parametrize("avionics, headwind, published", [
    # Zhang et al. (2020) Sec. 3.2, quoting D'Andrea (2014): 46.9 / 140.8 J/m with 100 W avionics,
    # 38.9 / 116.8 J/m without, at no wind / a 30 km/h (8.33 m/s) headwind.  Published to 0.1 J/m,
    # so the tolerance is half a unit of the last digit.
    (True, 0.0, 46.9),
    (True, HEADWIND_30_KMH, 140.8),
    (False, 0.0, 38.9),
    (False, HEADWIND_30_KMH, 116.8),
])
def test_dandrea_epm(avionics, headwind, published):
    epm = float(dandrea(headwind, avionics).epm_j_per_m(2.0, 12.5))
    assert epm == pytest.approx(published, abs=0.05)


def test_dandrea_headwind_833_rounds_one_digit_lower():
    # With the headwind rounded to 8.33 m/s the ground speed is 4.17 m/s, not 4.1667: E_pm = 140.65 J/m,
    # one unit below the published 140.8 in the last digit; the published figures use 30 km/h exactly.
    epm = float(dandrea(8.33).epm_j_per_m(2.0, 12.5))
    assert epm == pytest.approx(586.486486 / (12.5 - 8.33), rel=1e-9)
    assert round(epm, 1) == 140.6


def test_si_gravity_does_not_reproduce_dandrea():
    # With g = 9.81 instead of D'Andrea's 3600/370 the no-avionics E_pm is 39.24 J/m, not 38.9 J/m: the
    # constant 370 is part of the published example (docs/energy-fidelity.md).
    p = preset("dandrea-2014")
    model = get_model("ld", p.drone.with_(avionics_power_w=0.0), Environment(gravity_m_s2=9.81))
    assert float(model.epm_j_per_m(2.0, 12.5)) == pytest.approx(39.24, abs=1e-9)


def test_headwind_is_zhang_eq4():
    # Zhang et al. (2020) eq. (4): E_pm = (m g / (r eta) + P_avio / v_a) / (1 - phi), phi = headwind / v_a.
    model = dandrea(headwind=3.0)
    d, g = model.drone, model.environment.gravity_m_s2
    speeds = np.array([5.0, 12.5, 20.0])
    phi = 3.0 / speeds
    expected = (6.0 * g / (d.lift_to_drag * d.efficiency) + d.avionics_power_w / speeds) / (1.0 - phi)
    np.testing.assert_allclose(model.epm_j_per_m(2.0, speeds), expected, rtol=1e-12)


def test_zhang_small_common_setting():
    # Zhang et al. (2020) Sec. 4.2.1, Tables C.1-C.2 (small drone, eta 0.7, r 3, 10 m/s): LD "about 10 J/m"
    # and range 10.4 km at 0.5 kg (Fig. 7); range 10-12 km falling by 1.3 km (11 %) from 0 to 0.5 kg
    # (Fig. 5).  Ours: 10.83 J/m round trip, 10.384 km and 11.64 km; range pinned to 0.05 km (the
    # published digit), the drop to 0.05 km, the E_pm to the stated "about 10" as 9.5-11.5.
    p = preset("zhang-small")
    model = get_model("ld", p.drone, p.environment)
    assert 9.5 < float(model.epm_round_trip_j_per_m(0.5, 10.0)) < 11.5
    loaded, empty = (float(model.range_m(p.battery, m, 10.0)) / 1000 for m in (0.5, 0.0))
    assert loaded == pytest.approx(10.38, abs=0.005)
    assert empty == pytest.approx(11.64, abs=0.005)
    assert empty - loaded == pytest.approx(1.3, abs=0.05)
    assert (empty - loaded) / empty == pytest.approx(0.11, abs=0.005)


def test_zhang_small_cli_range_km(capsys):
    # The acceptance command of the project: range_km ~ 10.38 (Zhang et al. 2020, Fig. 7: 10.4 km).
    status = main(["energy", "epm", "--model", "ld", "--drone", "zhang-small", "--payload", "0.5",
                   "--speed", "10", "--json"])
    out, _ = capsys.readouterr()
    assert status == 0
    assert json.loads(out)["range_km"] == pytest.approx(10.3836, abs=1e-4)


def test_zhang_large_common_setting():
    # Zhang et al. (2020) Sec. 4.2.2 (large drone): LD E_pm 80-96 J/m for 0-7 kg (Fig. 8); range 11.8 km
    # at 7 kg (Fig. 11 text).  Ours: 95.74 J/m and 11.75 km, within half the published last digit.  The
    # empty end is 79.39 J/m (17 kg * 9.807 / 2.1), which rounds to 79, not 80: pinned to our value
    # (docs/energy-fidelity.md).
    p = preset("zhang-large")
    model = get_model("ld", p.drone, p.environment)
    assert float(model.epm_round_trip_j_per_m(0.0, 10.0)) == pytest.approx(17 * 9.807 / 2.1, rel=1e-12)
    assert float(model.epm_round_trip_j_per_m(7.0, 10.0)) == pytest.approx(96.0, abs=0.5)
    assert float(model.range_m(p.battery, 7.0, 10.0)) / 1000 == pytest.approx(11.8, abs=0.05)


def test_zhang_large_range_span_pinned():
    # Zhang et al. (2020) Fig. 9 text: range 11.6-14.1 km for 0-7 kg.  Ours: 11.75-14.17 km (eq. 17 with
    # Tables C.1-C.2); the 11.6 contradicts the same paper's 11.8 km of Fig. 11 and is not reproduced.
    # Pinned to our values (docs/energy-fidelity.md).
    p = preset("zhang-large")
    model = get_model("ld", p.drone, p.environment)
    ranges = model.range_m(p.battery, np.array([0.0, 7.0]), 10.0) / 1000
    np.testing.assert_allclose(ranges, [14.1706, 11.7512], atol=1e-4)


def test_figliozzi_eq5_md4_3000():
    # Figliozzi (2018) Table 3 / Zhang et al. (2020) eq. (5): MD4-3000, 10.1 + 5 kg, eta_p eta_r =
    # 0.90 * 0.73, r = 2.4 (Zhang's back-computation), E_pm = 77.8 J/m (21.6 Wh/km).  Ours with
    # r = 2.4: 78.39 J/m; r is published to two digits (2.35-2.45, +-2.1 %), so 2.1 % is the tolerance.
    p = preset("md4-3000")
    grid = get_model("ld", p.drone, p.environment, recharging_efficiency=p.battery.charging_efficiency)
    epm = float(grid.epm_round_trip_j_per_m())
    assert epm == pytest.approx(77.8, rel=0.021)
    assert epm == pytest.approx(9.81 * (15.1 + 10.1) / 2 / (2.4 * 0.9 * 0.73), rel=1e-12)
    # Figliozzi's 36 km is the battery divided by this charger-side E_pm (round trip, total distance).
    assert p.battery.capacity_j / epm / 1000 == pytest.approx(36.0, rel=0.021)


def test_recharging_divides_everything():
    p = preset("dandrea-2014")
    battery_side = get_model("ld", p.drone, p.environment)
    grid_side = get_model("ld", p.drone, p.environment, recharging_efficiency=0.8)
    np.testing.assert_allclose(grid_side.power_w(6.0, [0.0, 12.5]), battery_side.power_w(6.0, [0.0, 12.5]) / 0.8)


@pytest.mark.parametrize("value", [0.0, 1.5, -0.2, "0.7"])
def test_bad_recharging_efficiency(value):
    with pytest.raises(SpecError, match="recharging_efficiency"):
        get_model("ld", preset("dandrea-2014").drone, recharging_efficiency=value)


def test_hover_and_climb_cost_only_avionics():
    # D'Andrea's model is for steady level flight: no airspeed, no propulsive power.
    model = dandrea()
    np.testing.assert_allclose(model.power_w(6.0, 0.0, np.array([-2.0, 0.0, 3.0])), 100.0)


def test_ld_broadcasts():
    model = dandrea()
    mass = np.array([4.0, 5.0, 6.0])[:, None]
    speed = np.array([5.0, 10.0])[None, :]
    vz = np.zeros((1, 1, 1))
    power = model.power_w(mass, speed, vz)
    assert isinstance(power, np.ndarray) and power.shape == (1, 3, 2)
    assert power[0, 2, 1] == pytest.approx(float(model.power_w(6.0, 10.0)))
    assert model.epm_j_per_m(np.array([0.0, 1.0, 2.0]), np.array([[10.0], [12.5]])).shape == (2, 3)
