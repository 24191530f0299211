"""The SoC-aware LiPo battery: circuit, integrators, cut-off and the battery protocol."""

import math

import numpy as np
import pytest

from truckdrone.energy import get_model, preset
from truckdrone.energy.battery import BatteryModel
from truckdrone.energy.errors import SpecError
from truckdrone.energy.lipo import (CRM2006_PL383562, LipoBattery, LipoPack, PackState, baek2018_pack, discharge,
                         time_to_cutoff_s)
from truckdrone.energy.profile import route_profile
from truckdrone.energy.soc_cache import SocCache
from truckdrone.energy.specs import Battery
from truckdrone.energy.task_table import task_profile


@pytest.fixture(scope="module")
def model():
    p = preset("ar-drone-2")
    return get_model("baek", p.drone, p.environment)


def test_crm_cell_open_circuit_voltage():
    # Chen & Rincon-Mora (2006): the fitted OCV is -1.031 e^{-35 s} + 3.685 + 0.2156 s - 0.1178 s^2 + 0.3201 s^3;
    # full 4.10 V, about 3.70 V at 20 %; the 3S pack is three in series.
    pack = baek2018_pack()
    full = -1.031 * math.exp(-35) + 3.685 + 0.2156 - 0.1178 + 0.3201
    assert pack.ocv_cell_v(1.0) == pytest.approx(full, rel=1e-12)
    assert pack.circuit(1.0)[0] == pytest.approx(3 * full, rel=1e-12)
    assert np.all(np.diff(pack.ocv_cell_v(np.linspace(0.02, 1, 50))) > 0)


def test_pack_scaling_of_resistance_and_time_constants():
    # docs/battery.md §2 (pack scaling): R x n_s / (C_pack / C_cell) x r_scale; time constants R*C unchanged
    pack = baek2018_pack()
    ocv, r0, r_ts, tau_ts, r_tl, tau_tl = pack.circuit(0.5)
    factor = 3 / (pack.capacity_ah / 0.85) * 0.3
    assert r0 == pytest.approx(factor * (0.1562 * math.exp(-24.37 * 0.5) + 0.07446), rel=1e-12)
    r_cell = 0.3208 * math.exp(-29.14 * 0.5) + 0.04669
    assert r_ts == pytest.approx(factor * r_cell, rel=1e-12)
    assert tau_ts == pytest.approx(r_cell * (-752.9 * math.exp(-13.51 * 0.5) + 703.6), rel=1e-12)
    assert 20 < tau_ts < 40 and 150 < tau_tl < 300      # ~33 s and ~220 s (docs/battery.md §2)


def test_fast_matches_reference(model):
    # docs/battery.md §"Speed": the fast per-sub-leg scheme stays within 0.02 SoC points of dt = 1 s steps
    rng = np.random.default_rng(7)
    powers = rng.uniform(40.0, 160.0, size=(24, 6))
    durations = rng.uniform(5.0, 200.0, size=(24, 6))
    soc0 = rng.uniform(0.3, 1.0, size=24)
    fast = LipoBattery(scheme="fast").discharge(powers, durations, soc=soc0)
    ref = LipoBattery(scheme="reference").discharge(powers, durations, soc=soc0)
    assert np.array_equal(fast.feasible, ref.feasible)
    both = fast.feasible
    assert 8 <= both.sum() <= 20               # both outcomes are exercised
    assert np.max(np.abs(fast.soc[both] - ref.soc[both])) < 2e-4
    cut = ~both
    assert np.max(np.abs(fast.cutoff_time_s[cut] - ref.cutoff_time_s[cut]), initial=0.0) < 5.0


def test_charge_counting_and_peukert():
    powers, durations = np.array([90.0, 60.0]), np.array([300.0, 200.0])
    plain = LipoBattery(baek2018_pack(peukert_exponent=1.0)).discharge(powers, durations)
    # k = 1: SoC drop times capacity is the charge drawn; the energy drawn is P/eta
    assert (1 - plain.soc) * baek2018_pack().capacity_ah == pytest.approx(plain.charge_ah, rel=1e-9)
    assert plain.energy_wh == pytest.approx((90 * 300 + 60 * 200) / 0.9 / 3600, rel=1e-12)
    rate = LipoBattery(baek2018_pack(peukert_exponent=1.05)).discharge(powers, durations)
    assert 1 - rate.soc > 1 - plain.soc          # currents above 1C cost extra capacity


def test_cutoff_time_and_feasibility():
    battery = LipoBattery()
    t_cut = float(battery.time_to_cutoff_s(100.0))
    assert 500 < t_cut < 1500
    assert bool(battery.feasible([100.0], [0.97 * t_cut]))
    assert not bool(battery.feasible([100.0], [1.03 * t_cut]))
    run = battery.discharge([100.0], [2 * t_cut])
    assert run.cutoff_segment == 0 and run.cutoff_time_s == pytest.approx(t_cut, rel=1e-3)
    assert run.min_voltage_v == pytest.approx(9.0)


def test_power_beyond_the_pack_is_infeasible_at_once():
    run = LipoBattery().discharge([5000.0], [10.0])
    assert not run.feasible and run.cutoff_time_s == 0.0 and run.soc == 1.0


def test_rest_relaxes_the_rc_pairs():
    battery = LipoBattery()
    loaded = battery.discharge([120.0], [200.0])
    assert loaded.state.v_ts > 0 and loaded.state.v_tl > 0
    rested = battery.discharge([0.0], [2000.0], state=loaded.state)
    assert rested.soc == pytest.approx(loaded.soc, abs=1e-15)
    assert rested.state.v_ts < 1e-6 * loaded.state.v_ts and rested.state.v_tl < 0.01 * loaded.state.v_tl


def test_battery_protocol_and_shapes():
    battery = LipoBattery()
    assert isinstance(battery, BatteryModel)
    powers = np.full((2, 3, 4), 80.0)
    durations = np.full((2, 3, 4), 60.0)
    durations[1, 2, :] = 600.0
    feasible = battery.feasible(powers, durations)
    assert feasible.shape == (2, 3) and feasible[0, 0] and not feasible[1, 2]
    reserve = battery.reserve_time_s(powers, durations, 70.0)
    assert reserve.shape == (2, 3) and reserve[1, 2] == -np.inf and reserve[0, 0] > 0
    # the ideal battery of the same nominal energy gives a longer reserve (no losses, no cut-off sag)
    ideal = Battery(capacity_j=battery.usable_j)
    assert ideal.reserve_time_s(powers[0, 0], durations[0, 0], 70.0) > reserve[0, 0]


def test_premise_soc_drop_grows_at_low_soc_and_with_payload(model):
    # Baek et al. §4.2.1 and docs/battery.md §4: the same task costs more SoC from a lower SoC
    # (27.1 / 28.7 / 29.2 % from 1.0 / 0.6 / 0.4 for 520 g over 1 km) and more with a heavier payload.
    battery = LipoBattery()
    powers, durations = task_profile(model, 0.1, 1000.0, 8.0)
    soc0 = np.array([1.0, 0.6, 0.4])
    drop = soc0 - battery.discharge(powers, durations, soc=soc0).soc
    assert np.all(np.diff(drop) > 0)
    assert drop[0] == pytest.approx(0.271, abs=0.015)   # within 1.5 points of the reference run (docs/battery.md §4)
    heavy_p, heavy_d = task_profile(model, 0.3, 1000.0, 8.0)
    assert 1 - battery.discharge(heavy_p, heavy_d).soc > drop[0]


def test_pack_validation_names_the_field():
    with pytest.raises(SpecError, match="cutoff_v"):
        LipoPack("x", CRM2006_PL383562, 3, 2.0, cutoff_v=13.0)
    with pytest.raises(SpecError, match="peukert_exponent"):
        baek2018_pack(peukert_exponent=0.9)
    with pytest.raises(SpecError, match="initial_soc"):
        LipoBattery(initial_soc=1.5)


def test_discharge_broadcasts_state_over_batch():
    pack = baek2018_pack()
    run = discharge(pack, np.full((3, 2), 70.0), np.full((3, 2), 30.0), PackState.rested([1.0, 0.5, 0.2]))
    assert run.soc.shape == (3,) and np.all(np.diff(run.soc) < 0)


@pytest.mark.parametrize("soc0, seconds", [(1.0, 300.0), (0.45, 300.0), (0.3, 900.0), (0.005, 10.0)])
def test_single_profile_path_matches_batched(soc0, seconds):
    # one profile runs through the plain-float path; two identical ones through the vectorised loop
    pack = baek2018_pack()
    powers, durations = np.array([95.0, 70.0, 0.0, 120.0]), np.array([40.0, seconds, 0.0, 60.0])
    state = PackState(np.float64(soc0), np.float64(0.05), np.float64(0.02))
    one = discharge(pack, powers, durations, state)
    two = discharge(pack, np.stack([powers, powers]), np.stack([durations, durations]), state)
    for field in ("feasible", "min_voltage_v", "charge_ah", "energy_wh", "cutoff_segment"):
        assert np.allclose(getattr(one, field), getattr(two, field)[0], rtol=1e-9, atol=1e-12), field
    assert np.allclose(one.soc, two.soc[0], rtol=1e-9) and np.allclose(one.state.v_tl, two.state.v_tl[0], rtol=1e-9)
    assert np.allclose(one.cutoff_time_s, two.cutoff_time_s[0], rtol=1e-9, equal_nan=True)


def test_sortie_checks_accept_the_lipo_battery(model):
    # EnergyModel.is_feasible / max_duration_s take any BatteryModel; the LiPo pack sags, so it allows less
    # hover after the sortie than the ideal battery of the same nominal drone-side energy
    lipo = LipoBattery()
    ideal = Battery(capacity_j=lipo.usable_j)
    sortie = route_profile([600.0, 500.0], [0.3], model.drone)
    assert bool(model.is_feasible(sortie, lipo)) and bool(model.is_feasible(sortie, ideal))
    t_lipo, t_ideal = float(model.max_duration_s(sortie, lipo)), float(model.max_duration_s(sortie, ideal))
    assert float(sortie.total_duration_s) < t_lipo < t_ideal
    far = route_profile([6000.0, 6000.0], [0.3], model.drone)
    assert not bool(model.is_feasible(far, lipo)) and model.max_duration_s(far, lipo) == -np.inf


def test_single_time_to_cutoff_matches_batched():
    pack = baek2018_pack()
    for power, soc0 in ((70.0, 1.0), (150.0, 0.4), (0.0, 0.5), (5000.0, 1.0)):
        one = time_to_cutoff_s(pack, power, PackState.rested(soc0))
        two = time_to_cutoff_s(pack, np.array([power, power]), PackState.rested(soc0))
        assert np.allclose(one, two[0], rtol=1e-9), (power, soc0)


def test_soc_cache_memoises_and_interpolates(model):
    battery = LipoBattery()
    cache = SocCache(battery)
    sortie = route_profile([700.0, 400.0, 500.0], [0.2, 0.1], model.drone)
    powers, durations = model.segment_power_w(sortie), sortie.duration_s
    soc = np.array([1.0, 0.73, 0.5, 0.05])
    cached = cache.soc_after(powers, durations, soc)
    cache.soc_after(powers, durations, 0.6)
    assert cache.misses == 1 and cache.hits == 1 and len(cache) == 1
    direct = battery.soc_after(powers, durations, soc)
    assert np.allclose(cached[:3], direct[:3], atol=5e-4)      # 2 % grid: interpolation error < 0.05 points
    assert np.isnan(cached[3]) and np.isnan(direct[3])
    ideal = SocCache(Battery(capacity_j=battery.usable_j))
    assert ideal.soc_after(powers, durations, 1.0) > cached[0]
