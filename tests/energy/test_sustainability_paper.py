"""Figliozzi (2018), *Modeling the Sustainability of Small UAV Technologies*: its tables reproduced.

Each test names the table or section and justifies its tolerance.  The report
rounds its printed numbers ("to improve readability, numbers have been
rounded"), so most tolerances are half a unit of the last printed digit.
Where the report cannot be reproduced from its own inputs we pin our value and
docs/sustainability.md gives both numbers.
"""

import numpy as np
import pytest

from truckdrone.energy.sustainability import (DIESEL_VAN, DIESEL_VAN_PHASE, E_TRICYCLE, E_TRUCK, E_VAN, FIGLIOZZI_FACTORS,
                                   FIGLIOZZI_FACTORS_AS_PRINTED, MD4_3000, TABLE4_SCENARIOS, TABLE9_RANGE_KM,
                                   TABLE9_UTILIZATION, TRICYCLE_PHASE, CPFHAssumptions, breakeven_table,
                                   cost_per_flying_hour, implied_lift_to_drag, kg_co2e_per_km, one_to_one,
                                   per_delivery, uav_vehicle_phase)

D_BAR, AREA = (np.array(v) for v in zip(*TABLE4_SCENARIOS, strict=True))


# --- Table 3 ------------------------------------------------------------------------------------

def test_table3_md4_3000_energy_per_km():
    # Table 3: 21.6 Wh/km "calculated utilizing manufacturer information" = 777 Wh / 36 km; printed to 0.1.
    assert MD4_3000.wh_per_km == pytest.approx(21.6, abs=0.05)


def test_table3_van_energy_per_km():
    # Table 3 note: 22 mpg with 34 200 kJ/l = 1 016 Wh/km; printed to 1 Wh/km.
    assert DIESEL_VAN.energy_wh_per_km == pytest.approx(1016, abs=0.5)


def test_table3_empty_weight_fractions():
    # Table 3: c_m = 0.67 (UAV) and 0.53 (van), printed to 0.01.
    assert MD4_3000.empty_weight_fraction == pytest.approx(0.67, abs=0.005)
    assert DIESEL_VAN.empty_weight_fraction == pytest.approx(0.53, abs=0.005)


def test_table3_emission_factors_in_kg():
    # §7.1: WTT 5.1 lb/gal; TTW 22.7 lb/gal "or 2.7 kg CO2e/liter"; GTB 1.235 lb/kWh (Table 3).
    assert FIGLIOZZI_FACTORS.ttw_kg_co2e_per_l == pytest.approx(2.7, abs=0.05)
    assert FIGLIOZZI_FACTORS.gtb_kg_co2e_per_kwh == pytest.approx(0.56, abs=0.005)
    # The text's "0.22 kg CO2e/liter" for WTT contradicts its 5.1 lb/gal (= 0.61 kg/l); we keep the
    # Table 3 value, 0.612 kg/l (docs/sustainability.md).
    assert FIGLIOZZI_FACTORS.wtt_kg_co2e_per_l == pytest.approx(0.612, abs=0.001)


# --- §6.2 one-to-one ----------------------------------------------------------------------------

def test_rho1_and_its_decomposition():
    # §6.2: rho_1 "almost 47"; 2/(1+c_m) "approximately equal to 1.2"; the second term "approximately 39".
    r = one_to_one(MD4_3000, DIESEL_VAN)
    assert r.rho_energy == pytest.approx(47, abs=0.5)
    assert r.mass_term == pytest.approx(1.2, abs=0.05)
    assert r.energy_term == pytest.approx(39, abs=0.5)
    assert r.mass_term * r.energy_term == pytest.approx(r.rho_energy, rel=1e-12)


def test_ld_model_with_figliozzi_efficiencies_gives_table3_energy():
    # §6.2: eta_p eta_r = 0.90 x 0.73 = 0.66.  The L/D that makes e1u = 21.6 Wh/km is 2.42; the ld model with
    # the md4-3000 preset (r = 2.4, rounded) and eta_r = 0.73 must then give 21.6 x 2.42 / 2.4 = 21.78 Wh/km,
    # i.e. 21.6 within the 0.8 % that the rounding of r explains.
    from truckdrone.energy import get_model, preset
    from truckdrone.energy.sustainability import uav_wh_per_km_from_model

    lift_to_drag = implied_lift_to_drag(21.6, 15.1, 10.1 / 15.1, 0.90, 0.73)
    assert lift_to_drag == pytest.approx(2.42, abs=0.005)
    p = preset("md4-3000")
    model = get_model("ld", p.drone, p.environment, recharging_efficiency=0.73)
    assert uav_wh_per_km_from_model(model) == pytest.approx(21.6 * lift_to_drag / 2.4, rel=1e-3)
    assert uav_wh_per_km_from_model(model) == pytest.approx(21.6, rel=0.01)


# --- §7.2, Table 5 --------------------------------------------------------------------------------

def test_table5_consistent_ratios():
    # Table 5 rows 1, 4, 5 (energy, payload, energy per km-kg) need no emission factor: 47, 378, 0.12.
    ratios = one_to_one(MD4_3000, DIESEL_VAN).ratios
    assert ratios["energy_per_km"] == pytest.approx(47, abs=0.5)
    assert ratios["payload"] == pytest.approx(378, abs=0.5)
    assert ratios["energy_per_km_kg"] == pytest.approx(0.12, abs=0.005)


def test_table5_emission_rows_as_printed():
    # Table 5 rows 2, 3, 6 (22.5, 1 056, 2.8) and the van's 12.6 g/Wh and 12.83 kg/km follow only when the
    # WTT+TTW factor in kg per gallon is read as kg per kWh (FIGLIOZZI_FACTORS_AS_PRINTED).
    r = one_to_one(MD4_3000, DIESEL_VAN, FIGLIOZZI_FACTORS_AS_PRINTED)
    assert r.vehicle_g_co2e_per_wh == pytest.approx(12.6, abs=0.05)
    assert r.uav_g_co2e_per_wh == pytest.approx(0.6, abs=0.05)
    # 12.62 g/Wh x 1.0157 kWh/km = 12.82; the paper multiplies its rounded 12.63 x 1.016 = 12.83.
    assert r.vehicle_kg_co2e_per_km == pytest.approx(12.83, abs=0.015)
    assert r.uav_kg_co2e_per_km == pytest.approx(0.012, abs=0.0005)
    ratios = r.ratios
    assert ratios["emissions_per_wh"] == pytest.approx(22.5, abs=0.05)
    # 1 060 from unrounded inputs; the paper's 1 056 = 12.83 / 0.01215, i.e. rounded intermediates: 0.5 %.
    assert ratios["emissions_per_km"] == pytest.approx(1056, rel=0.005)
    assert ratios["emissions_per_km_kg"] == pytest.approx(2.8, abs=0.05)
    # Row 6 in g CO2e per km-kg (the table's "kg" unit is a slip): van 6.79, UAV 2.42.
    assert 1000 * r.vehicle_kg_co2e_per_km / 1890 == pytest.approx(6.79, abs=0.01)
    assert 1000 * r.uav_kg_co2e_per_km / 5.0 == pytest.approx(2.42, abs=0.005)


def test_table5_emission_rows_in_consistent_units_pinned():
    # OUR values with diesel at 12.62 kg/gal / 35.96 kWh/gal = 0.351 kg/kWh (docs/sustainability.md): the van
    # emits 0.357 kg/km (22 mpg x 10.2 kg/gal ~ 0.36 kg/km), rho_1^em = 29.5, per km-kg the van wins 1/0.078.
    r = one_to_one(MD4_3000, DIESEL_VAN)
    assert r.vehicle_g_co2e_per_wh == pytest.approx(0.3510, abs=5e-5)
    assert r.vehicle_kg_co2e_per_km == pytest.approx(0.3565, abs=5e-5)
    assert r.rho_emissions == pytest.approx(29.49, abs=0.01)
    assert r.ratios["emissions_per_km_kg"] == pytest.approx(0.0780, abs=5e-5)


# --- §7.3 electric vehicles ---------------------------------------------------------------------

@pytest.mark.parametrize("vehicle, published", [(E_TRUCK, 35), (E_VAN, 9.5), (E_TRICYCLE, 1.4)])
def test_rho1_against_electric_vehicles(vehicle, published):
    # §7.3: rho_1^en = rho_1^em = 35 (e-truck, 760 Wh/km), ~9.5 (e-van, 205), 1.4 (tricycle, 30.24);
    # tolerance: half a unit of the last printed digit.
    r = one_to_one(MD4_3000, vehicle)
    half_digit = 0.5 if published == 35 else 0.05
    assert r.rho_energy == pytest.approx(published, abs=half_digit)
    assert r.rho_emissions == pytest.approx(r.rho_energy, rel=1e-12)


# --- Tables 4, 6, 7: breakeven n* -----------------------------------------------------------------

TABLE4 = np.array([[1340, 362, 173], [785, 224, 113], [413, 131, 72], [219, 83, 50], [127, 58, 37]], float)
TABLE6 = np.array([[214, 26], [137, 20], [85, 15], [58, 12], [42, 10]], float)
TABLE7 = np.array([2.1, 1.9, 1.7, 1.6, 1.5])


def test_table4_breakeven_diesel_van():
    # Table 4: k_l is not stated.  k_l = 0.72 (our default) fits all 25 n* of Tables 4 and 6 within 6.5 %;
    # no single k_l does better than 5.5 % (the columns imply 0.75, 0.72 and 0.70).
    rho = [DIESEL_VAN.energy_wh_per_km / e for e in (10.8, 21.6, 32.4)]
    n_star = breakeven_table(rho, D_BAR, AREA)
    np.testing.assert_allclose(n_star, TABLE4, rtol=0.065)


def test_table4_first_column_fixes_k_l():
    # Table 4, 10.8 Wh/km column alone: k_l = 0.747 reproduces it within 0.6 % (integer rounding and
    # the rounding of k_l), which shows the formula is the one used.
    n_star = breakeven_table([DIESEL_VAN.energy_wh_per_km / 10.8], D_BAR, AREA, k_l=0.747)[:, 0]
    np.testing.assert_allclose(n_star, TABLE4[:, 0], rtol=0.006)


def test_table6_breakeven_e_truck_and_e_van():
    # Table 6: rho ~ 35 (e-truck) and ~ 9.5 (e-van); k_l = 0.72; printed as integers -> 6.5 % as Table 4.
    rho = [E_TRUCK.energy_wh_per_km / MD4_3000.wh_per_km, E_VAN.energy_wh_per_km / MD4_3000.wh_per_km]
    np.testing.assert_allclose(breakeven_table(rho, D_BAR, AREA), TABLE6, rtol=0.065)


def test_table7_breakeven_tricycle_large_n_formula():
    # Table 7 (rho ~ 1.4) is reproduced by the large-n distance 2 k_c d + k_l sqrt(nA) with k_l = 0.72,
    # within 0.06 (one printed decimal plus the k_l uncertainty), although the text says the small-n
    # variant was used.
    n_star = breakeven_table([E_TRICYCLE.energy_wh_per_km / MD4_3000.wh_per_km], D_BAR, AREA)[:, 0]
    np.testing.assert_allclose(n_star, TABLE7, atol=0.06)


def test_table7_small_n_variant_pinned():
    # OUR values with the small-n distance (n - m)/n, m = 1, that §7.3 names for the tricycle: 1.64 ... 1.41,
    # not the printed 2.1 ... 1.5 (docs/sustainability.md).  Pinned to 0.005.
    n_star = breakeven_table([E_TRICYCLE.energy_wh_per_km / MD4_3000.wh_per_km], D_BAR, AREA, n_vehicles=1)[:, 0]
    np.testing.assert_allclose(n_star, [1.645, 1.558, 1.490, 1.444, 1.414], atol=0.005)


# --- Table 8 ------------------------------------------------------------------------------------

def test_table8_uav_vehicle_phase():
    # Table 8 formula n_b w_b e_b + m_t e_t with 4 x 0.777 kWh x 140 and (10.1 - 40 %) kg x 9.3:
    # 435 and 56 kg CO2e, 48.6 per kg of tare (printed rounded: half a unit, or 0.1 for 48.6 because the paper
    # divides the rounded 491 by 10.1 = 48.6 while unrounded inputs give 48.66).
    p = uav_vehicle_phase(MD4_3000)
    assert p.battery_kg_co2e == pytest.approx(435, abs=0.5)
    assert p.vehicle_kg_co2e == pytest.approx(56, abs=0.5)
    assert p.kg_co2e_per_kg_tare == pytest.approx(48.6, abs=0.1)


def test_table8_van():
    # Table 8, van: 10 076 kg CO2e (GREET input) over 2 170 kg tare = 4.6 and 1 890 kg payload = 5.3.
    assert DIESEL_VAN_PHASE.kg_co2e_per_kg_tare == pytest.approx(4.6, abs=0.05)
    assert DIESEL_VAN_PHASE.kg_co2e_per_kg_payload == pytest.approx(5.3, abs=0.05)


def test_table8_per_payload_discrepancies_pinned():
    # Table 8 row 4 prints 69.2 (UAV) and 2.6 (tricycle).  From the stated masses OUR values are
    # 491.5 / 5 kg = 98.3 and 652 / 270 kg = 2.41 (54 parcels of 5 kg, §7.4.1); 69.2 x 5 = 346 is the
    # tricycle's vehicle entry (docs/sustainability.md).
    assert uav_vehicle_phase(MD4_3000).kg_co2e_per_kg_payload == pytest.approx(98.30, abs=0.01)
    assert TRICYCLE_PHASE.kg_co2e_per_kg_payload == pytest.approx(2.415, abs=0.001)


# --- Table 9 ------------------------------------------------------------------------------------

def _table9(name, factors):
    phase = {"md4-3000": uav_vehicle_phase(MD4_3000), "e-tricycle": TRICYCLE_PHASE,
             "diesel-van": DIESEL_VAN_PHASE}[name]
    vehicle = {"md4-3000": MD4_3000.wh_per_km, "e-tricycle": E_TRICYCLE.energy_wh_per_km,
               "diesel-van": DIESEL_VAN.energy_wh_per_km}[name]
    powertrain = "diesel" if name == "diesel-van" else "electric"
    per_km = float(kg_co2e_per_km(vehicle, factors.kg_co2e_per_kwh(powertrain)))
    return per_delivery(phase, TABLE9_UTILIZATION[name], per_km, TABLE9_RANGE_KM[name])


@pytest.mark.parametrize("name, per_delivery_kg, equivalent_km, percent", [
    ("md4-3000", 0.16, 13.0, 52), ("e-tricycle", 0.02, 1.2, 2.5)])
def test_table9_electric(name, per_delivery_kg, equivalent_km, percent):
    # Table 9: per-delivery kg CO2e (2 decimals), equivalent km (1 decimal) and % of range; half a unit of
    # the last printed digit (0.5 % point for the UAV's 52, 0.05 for the tricycle's 2.5).
    row = _table9(name, FIGLIOZZI_FACTORS)
    assert row.kg_co2e_per_delivery == pytest.approx(per_delivery_kg, abs=0.005)
    assert row.equivalent_km == pytest.approx(equivalent_km, abs=0.05)
    assert row.equivalent_percent_of_range == pytest.approx(percent, abs=0.5 if percent > 10 else 0.05)


def test_table9_van():
    # Table 9, van: 0.03 kg per delivery (10 076 / 390 000 = 0.026); its 0.002 km follows from the
    # as-printed 12.83 kg/km (Table 5).  OUR consistent value is 0.0725 km (pinned), 0.0 % of range either way.
    printed = _table9("diesel-van", FIGLIOZZI_FACTORS_AS_PRINTED)
    assert printed.kg_co2e_per_delivery == pytest.approx(0.03, abs=0.005)
    assert printed.equivalent_km == pytest.approx(0.002, abs=0.0005)
    consistent = _table9("diesel-van", FIGLIOZZI_FACTORS)
    assert consistent.equivalent_km == pytest.approx(0.0725, abs=0.0001)
    assert consistent.equivalent_percent_of_range < 0.05


# --- Tables 1-2: CPFH -------------------------------------------------------------------------

TABLE1 = {"drone": 5.57, "battery": 4.06, "energy": 0.15, "staff": 5.21}
TABLE2 = {"drone": 5.57, "battery": 4.06, "energy": 0.15, "staff": 57.87}


@pytest.mark.parametrize("uavs_per_staff, table, total", [(10, TABLE1, 14.98), (0.9, TABLE2, 67.64)])
def test_cpfh_tables(uavs_per_staff, table, total):
    # Tables 1-2.  The drone and battery prices, flight time, speed and electricity price are not stated:
    # our round defaults (docs/sustainability.md) reproduce each item within 1 % and the percentages within
    # 0.3 points.  The independent check is the staff line, 40 $/h x (20 + 6) / 20 / UAVs per staff.
    c = cost_per_flying_hour(CPFHAssumptions(uavs_per_staff=uavs_per_staff))
    for item, value in table.items():
        assert c.items[item] == pytest.approx(value, rel=0.01), item
    assert c.total_usd_per_hour == pytest.approx(total, rel=0.005)
    published = {k: 100 * v / total for k, v in table.items()}
    for item, share in c.percentages.items():
        assert share == pytest.approx(published[item], abs=0.3), item


def test_cpfh_staff_scales_between_tables():
    # Table 2 staff / Table 1 staff = 57.87 / 5.21 = 11.11 = 10 / 0.9: staff cost is inversely
    # proportional to UAVs per staff and nothing else changes (0.2 % = rounding of 5.21).
    t1 = cost_per_flying_hour(CPFHAssumptions(uavs_per_staff=10))
    t2 = cost_per_flying_hour(CPFHAssumptions(uavs_per_staff=0.9))
    assert t2.staff_usd_per_hour / t1.staff_usd_per_hour == pytest.approx(57.87 / 5.21, rel=0.002)
    assert t2.drone_usd_per_hour == t1.drone_usd_per_hour and t2.battery_usd_per_hour == t1.battery_usd_per_hour
