"""The sustainability formulas' identities, the plan-level report and input validation."""

import dataclasses
import math

import numpy as np
import pytest

from truckdrone.energy.errors import InputError, SpecError
from truckdrone.energy.sustainability import (DIESEL_VAN, E_VAN, MD4_3000, UAV, CPFHAssumptions, EmissionFactors,
                                   GroundVehicle, breakeven_customers, cost_per_flying_hour,
                                   fuel_wh_per_km_from_mpg, ground_energy_j_per_m, ground_vehicle, plan_report,
                                   rho_n, rho_one, route_distance_km, uav, uav_energy_j_per_m,
                                   uav_wh_per_km_from_model)


def test_rho1_equals_closed_form_eq6():
    # eq. (6): rho_1 = 2 k_c c_f f_c theta eta_p eta_r / (g m (1 + c_m)) is e1c / e1u.
    m, c_m, theta, eta_p, eta_r, g, k_c = 15.1, 0.67, 2.5, 0.9, 0.73, 9.81, 1.3
    f_c, c_f = 10.7, 34.2e6
    e_u = uav_energy_j_per_m(m, c_m, theta, eta_p, eta_r, g)
    e_c = ground_energy_j_per_m(f_c, c_f)
    closed = 2 * k_c * c_f * (f_c / 100 / 1000) * theta * eta_p * eta_r / (g * m * (1 + c_m))
    assert rho_one(e_c, e_u, k_c) == pytest.approx(closed, rel=1e-12)


def test_ground_energy_of_22_mpg():
    # 22 mpg = 10.69 l/100 km; with 34.2 MJ/l that is 1 015.7 Wh/km (Table 3 note), in J/m x 1/3.6.
    l_per_100km = 100 * 3.785411784 / (22 * 1.609344)
    assert ground_energy_j_per_m(l_per_100km, 34.2e6) / 3.6 == pytest.approx(fuel_wh_per_km_from_mpg(22), rel=1e-12)
    assert DIESEL_VAN.fuel_l_per_km() * 100 == pytest.approx(l_per_100km, rel=1e-12)


@pytest.mark.parametrize("n_vehicles", [None, 1, 2])
def test_breakeven_solves_rho_n_equal_one(n_vehicles):
    rho1 = np.array([1.4, 9.5, 47.0, 94.0])
    d, a = 9.0, 40.0
    n_star = breakeven_customers(rho1, d, a, 0.72, 1.1, n_vehicles)
    # rho_n is the ground/UAV ratio with e_ground = rho1 and e_uav = 1.
    np.testing.assert_allclose(rho_n(n_star, rho1, 1.0, d, a, 0.72, 1.1, n_vehicles), 1.0, rtol=1e-9)
    below = rho_n(n_star * 0.9, rho1, 1.0, d, a, 0.72, 1.1, n_vehicles)
    assert np.all(below > 1.0)  # fewer customers: the UAV is better


def test_route_distance_small_n_is_shorter():
    assert route_distance_km(1, 8, 60, 0.72, n_vehicles=1) == pytest.approx(16.0)
    assert route_distance_km(4, 8, 60, 0.72) == pytest.approx(16 + 0.72 * math.sqrt(240))


def test_uav_energy_from_model_is_round_trip_mean():
    from truckdrone.energy import get_model, preset

    p = preset("md4-3000")
    model = get_model("ld", p.drone, p.environment)
    loaded, empty = float(model.epm_j_per_m()), float(model.epm_j_per_m(0.0))
    assert uav_wh_per_km_from_model(model) == pytest.approx((loaded + empty) / 2 / 3.6, rel=1e-12)
    assert uav_wh_per_km_from_model(model, recharge_efficiency=0.5) == pytest.approx((loaded + empty) / 3.6)
    limit = get_model("unlimited", p.drone)
    with pytest.raises(SpecError, match="model"):
        uav_wh_per_km_from_model(limit)


def test_dataclasses_validate_and_name_the_field():
    with pytest.raises(SpecError, match="gross_mass_kg"):
        dataclasses.replace(MD4_3000, gross_mass_kg=20.0)
    with pytest.raises(SpecError, match="energy_wh_per_km"):
        GroundVehicle("x", energy_wh_per_km=-1.0, powertrain="diesel")
    with pytest.raises(SpecError, match="powertrain"):
        GroundVehicle("x", energy_wh_per_km=1.0, powertrain="steam")
    with pytest.raises(SpecError, match="gtb_kg_co2e_per_kwh"):
        EmissionFactors(gtb_kg_co2e_per_kwh=float("nan"))
    with pytest.raises(SpecError, match="uavs_per_staff"):
        CPFHAssumptions(uavs_per_staff=0)
    with pytest.raises(InputError, match="unknown UAV 'x'"):
        uav("x")
    with pytest.raises(InputError, match="unknown ground vehicle"):
        ground_vehicle("bus")
    assert isinstance(MD4_3000, UAV) and E_VAN.powertrain == "electric"


def test_plan_report_columns_and_totals():
    df = plan_report(n_truck_deliveries=6, n_drone_deliveries=4, truck_distance_m=25_000,
                     drone_energies_j=[1.8e5, 2.2e5, 1.5e5, 2.5e5])
    assert list(df.index) == ["truck", "drones", "total"]
    truck_wh = DIESEL_VAN.energy_wh_per_km * 25
    assert df.loc["truck", "energy_wh"] == pytest.approx(truck_wh)
    assert df.loc["drones", "energy_wh"] == pytest.approx(8.0e5 / 3600)
    assert df.loc["truck", "co2e_kg"] == pytest.approx(truck_wh / 1000 * 0.3510028525646365)
    assert df.loc["drones", "co2e_kg"] == pytest.approx(8.0e5 / 3.6e6 * 0.56018612)
    assert df.loc["total", "co2e_kg"] == pytest.approx(df.loc["truck", "co2e_kg"] + df.loc["drones", "co2e_kg"])
    assert df.loc["total", "energy_wh_per_delivery"] == pytest.approx(df.loc["total", "energy_wh"] / 10)
    assert df.loc["drones", "co2e_kg_per_delivery"] == pytest.approx(df.loc["drones", "co2e_kg"] / 4)
    assert df["cost_usd"].isna().all()
    assert df.loc["total", "deliveries"] == 10


def test_plan_report_truck_energy_equals_distance_form_and_costs():
    by_distance = plan_report(n_truck_deliveries=3, n_drone_deliveries=0, truck_distance_m=12_000)
    by_energy = plan_report(n_truck_deliveries=3, n_drone_deliveries=0,
                            truck_energy_j=DIESEL_VAN.energy_wh_per_km * 12 * 3600)
    np.testing.assert_allclose(by_distance["energy_wh"], by_energy["energy_wh"])
    assert math.isnan(by_distance.loc["drones", "energy_wh_per_delivery"])
    cpfh = cost_per_flying_hour()
    df = plan_report(n_truck_deliveries=2, n_drone_deliveries=2, truck_distance_m=10_000,
                     drone_energies_j=[1e5, 1e5], drone_flight_times_s=[1200, 600], drone_cpfh=cpfh,
                     truck_usd_per_km=1.5, truck_usd_per_hour=30.0, truck_time_s=1800,
                     drone_phase_kg_co2e_per_delivery=0.16, truck_phase_kg_co2e_per_delivery=0.03)
    assert df.loc["drones", "cost_usd"] == pytest.approx(cpfh.total_usd_per_hour * 0.5)
    assert df.loc["truck", "cost_usd"] == pytest.approx(1.5 * 10 + 30 * 0.5)
    assert df.loc["drones", "lifecycle_co2e_kg"] == pytest.approx(df.loc["drones", "co2e_kg"] + 0.32)
    assert df.loc["total", "cost_usd_per_delivery"] == pytest.approx(df.loc["total", "cost_usd"] / 4)


@pytest.mark.parametrize("kwargs, field", [
    (dict(truck_distance_m=1.0, truck_energy_j=1.0), "truck_distance_m"),
    (dict(), "truck_distance_m"),
    (dict(truck_distance_m=-5.0), "truck_distance_m"),
    (dict(truck_distance_m=1.0, drone_energies_j=[1.0, -2.0]), "drone_energies_j"),
    (dict(truck_distance_m=1.0, drone_cpfh=cost_per_flying_hour()), "drone_flight_times_s"),
    (dict(truck_distance_m=1.0, truck_usd_per_hour=10.0), "truck_time_s"),
    (dict(truck_distance_m=1.0, recharge_efficiency=0.0), "recharge_efficiency"),
])
def test_plan_report_rejects_bad_input(kwargs, field):
    with pytest.raises(SpecError, match=field):
        plan_report(n_truck_deliveries=1, n_drone_deliveries=1, **kwargs)
    with pytest.raises(SpecError, match="n_drone_deliveries"):
        plan_report(n_truck_deliveries=1, n_drone_deliveries=1.5, truck_distance_m=1.0)


def test_ld_model_round_trip_is_figliozzi_e1u():
    # The ld model's loaded/empty mean with eta_r (Zhang et al. 2020 eq. 5) is Figliozzi's e1u of §6.1:
    # g m (1 + c_m) / (2 theta eta_p eta_r), to rounding error.
    from truckdrone.energy import get_model, preset

    p = preset("md4-3000")
    model = get_model("ld", p.drone, p.environment, recharging_efficiency=0.73)
    d = p.drone
    m = d.empty_mass_kg + d.payload_kg
    e1u = uav_energy_j_per_m(m, d.empty_mass_kg / m, d.lift_to_drag, d.efficiency, 0.73, p.environment.gravity_m_s2)
    assert uav_wh_per_km_from_model(model) == pytest.approx(float(e1u) / 3.6, rel=1e-12)
