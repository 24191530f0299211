"""Dorling et al. (2017): the hover model ``rh``, the linear model ``linear`` and ``fit_linear``."""

import math

import numpy as np
import pytest

from truckdrone.energy import Environment, FlightProfile, SegmentKind, get_model, preset, route_profile
from truckdrone.energy.errors import SpecError, UnknownNameError
from truckdrone.energy.models.dorling import LINEAR_FITS, default_fit_range_kg, fit_linear


def hexa(model="rh", **params):
    p = preset("dorling-hexa")
    return get_model(model, p.drone, p.environment, **params)


def test_rh_is_eq7():
    # Zhang et al. (2020) eq. (7) / Table 4: P = (m g)^1.5 / (eta sqrt(2 n rho zeta)).
    p = preset("zhang-small")
    model = get_model("rh", p.drone, p.environment)
    mass = np.array([2.07, 2.57])
    expected = (mass * 9.807) ** 1.5 / (0.7 * math.sqrt(2 * 4 * 1.225 * 0.05067))
    np.testing.assert_allclose(model.power_w(mass, 10.0), expected, rtol=1e-12)


def test_rh_independent_of_speeds():
    model = hexa()
    power = model.power_w(3.0, np.array([0.0, 6.0, 20.0]), np.array([[-3.0], [0.0], [5.0]]))
    assert power.shape == (3, 3)
    np.testing.assert_allclose(power, float(model.power_w(3.0, 0.0)))


def test_fit_linear_hexa_b_reproduces_dorling_eq9():
    # Zhang et al. (2020) eq. (9): beta1 = 46.7 W/kg, beta0 = 26.9 W from eq. (7) for the Hexa-B (n = 6,
    # zeta = 0.2 m2, m1 = 1.5 kg), m2 + m3 from 0 to 3 kg by 0.001 kg.  Ours (rho 1.204, g 9.81):
    # 46.657 and 26.903, within half a unit of the published last digit.
    fit = fit_linear(hexa(), (0.0, 3.0), 0.001)
    assert fit.beta1_w_per_kg == pytest.approx(46.7, abs=0.05)
    assert fit.beta0_w == pytest.approx(26.9, abs=0.05)
    assert fit.r_squared > 0.99
    assert fit.mass_range_kg == (0.0, 3.0)


def test_fit_linear_with_zhang_air_density_misses_dorling():
    # With Zhang's Table C.1 air (rho = 1.225) the same fit gives 46.26 / 26.67: the published digits
    # need rho = 1.204 (docs/energy-fidelity.md).  Pinned to 1e-3.
    p = preset("dorling-hexa")
    model = get_model("rh", p.drone, Environment(air_density_kg_m3=1.225, gravity_m_s2=9.81))
    fit = fit_linear(model, (0.0, 3.0))
    assert fit.beta1_w_per_kg == pytest.approx(46.255, abs=1e-3)
    assert fit.beta0_w == pytest.approx(26.672, abs=1e-3)


def test_linear_default_fits_rh_like_dorling():
    # With no coefficients the linear model is eq. (9) fitted to this drone's rh over 0-3 kg.
    model = hexa("linear")
    assert default_fit_range_kg(model.drone) == (0.0, 3.0)
    assert model.fit.beta1_w_per_kg == pytest.approx(46.657, abs=1e-3)
    assert float(model.power_w(1.5, 0.0)) == pytest.approx(model.fit.beta0_w)


def test_default_fit_range_covers_heavy_drones():
    drone = preset("zhang-large").drone      # 10 kg battery, unlimited capacity, nominal 7 kg payload
    assert default_fit_range_kg(drone) == (0.0, 17.0)


@pytest.mark.parametrize("fit, beta1, beta0", [
    # Zhang et al. (2020) eqs. (9)-(11), Dorling et al. (2017): exact published coefficients.
    ("dorling-eq9", 46.7, 26.9),
    ("dorling-eq10", 217.0, 185.0),
    ("dorling-eq11", 171.0, 187.0),
])
def test_named_fits(fit, beta1, beta0):
    model = hexa("linear", fit=fit)
    # m2 + m3 = 0.5 kg battery + 1 kg payload = 1.5 kg above the 1.5-kg frame.
    assert float(model.power_w(3.0, 6.0)) == pytest.approx(beta1 * 1.5 + beta0, rel=1e-12)


def test_dorling_eq10_epm_at_6_m_s():
    # Zhang et al. (2020) Table 3 and eq. (10), DR-6-L: E_pm = (217 (m2 + m3) + 185) / v_a at 6 m/s with
    # 0-1 kg of payload on the 0.5-kg battery: 48.9-85.1 J/m (exact arithmetic, 1e-9).
    model = hexa("linear", fit="dorling-eq10")
    epm = model.epm_j_per_m(np.array([0.0, 1.0]), 6.0)
    np.testing.assert_allclose(epm, [(217 * 0.5 + 185) / 6, (217 * 1.5 + 185) / 6], rtol=1e-9)


def test_dorling_hover_epm_fig3():
    # Zhang et al. (2020) Fig. 3 text: DH-6-L (eq. 8; 2 kg + 1 kg payload) gives 16 J/m, the lowest light-
    # drone value.  The airspeed is not stated; at the DR-6-L speed of 6 m/s ours is 15.65 J/m, which
    # rounds to the published 16.
    assert float(hexa().epm_j_per_m(1.0, 6.0)) == pytest.approx(15.65, abs=0.005)


def test_rh_zhang_small_ratios():
    # Zhang et al. (2020) Sec. 4.2.1 (small drone, 0.5 kg): RH about twice LD (Fig. 4, 10 m/s); at 5 m/s
    # RH lies next to R2's 43 J/m (Fig. 6).  Ours: 2.04 x LD and 44.2 J/m; the text's "about" and
    # "similar" are read as +-10 %.
    p = preset("zhang-small")
    rh, ld = (get_model(n, p.drone, p.environment) for n in ("rh", "ld"))
    ratio = float(rh.epm_round_trip_j_per_m(0.5, 10.0) / ld.epm_round_trip_j_per_m(0.5, 10.0))
    assert ratio == pytest.approx(2.0, rel=0.1)
    assert float(rh.epm_round_trip_j_per_m(0.5, 5.0)) == pytest.approx(43.0, rel=0.1)
    assert float(rh.epm_round_trip_j_per_m(0.5, 5.0)) == pytest.approx(44.194, abs=1e-3)


def test_rh_zhang_large_pinned():
    # Zhang et al. (2020) Sec. 4.2.2 (large drone, 7 kg): RH/R2 467-486 J/m at 5 m/s and 235-243 J/m at
    # 10 m/s.  From Tables C.1-C.2, eq. (8) gives 1131.8 and 565.9 J/m, about 2.4 times more; the published
    # large-drone RH curve cannot be reproduced from the stated parameters.  Pinned to our values.
    p = preset("zhang-large")
    model = get_model("rh", p.drone, p.environment)
    np.testing.assert_allclose(model.epm_round_trip_j_per_m(7.0, np.array([5.0, 10.0])), [1131.846, 565.923],
                               atol=1e-3)


def test_fit_linear_any_model_and_speed():
    # A model exactly linear in mass is recovered exactly, at any airspeed.
    p = preset("zhang-small")
    ld = get_model("ld", p.drone, p.environment)
    fit = fit_linear(ld, (0.0, 2.0), 0.01, airspeed_m_s=10.0)
    assert fit.beta1_w_per_kg == pytest.approx(9.807 * 10.0 / 2.1, rel=1e-9)
    assert fit.beta0_w == pytest.approx(1.07 * 9.807 * 10.0 / 2.1, rel=1e-9)
    assert fit.r_squared == pytest.approx(1.0)


def test_fit_linear_rejects_limit_models_and_bad_ranges():
    p = preset("zhang-small")
    with pytest.raises(SpecError, match="model"):
        fit_linear(get_model("unlimited", p.drone), (0.0, 3.0))
    rh = get_model("rh", p.drone, p.environment)
    with pytest.raises(SpecError, match="mass_range_kg"):
        fit_linear(rh, (2.0, 1.0))
    with pytest.raises(SpecError, match="step_kg"):
        fit_linear(rh, (0.0, 1.0), 0.0)


def test_linear_parameter_errors():
    with pytest.raises(UnknownNameError, match="linear fit 'nope'"):
        hexa("linear", fit="nope")
    with pytest.raises(SpecError, match="beta0_w"):
        hexa("linear", beta1_w_per_kg=40.0)
    with pytest.raises(SpecError, match="fit"):
        hexa("linear", fit="dorling-eq10", beta1_w_per_kg=1.0, beta0_w=1.0)
    with pytest.raises(SpecError, match="beta1_w_per_kg"):
        hexa("linear", beta1_w_per_kg=float("nan"), beta0_w=1.0)


def test_linear_given_coefficients():
    model = hexa("linear", beta1_w_per_kg=100.0, beta0_w=50.0)
    assert float(model.power_w(2.5, 0.0)) == pytest.approx(150.0)
    assert set(LINEAR_FITS) == {"dorling-eq9", "dorling-eq10", "dorling-eq11"}


@pytest.mark.parametrize("name", ["rh", "linear"])
def test_broadcast_shape(name):
    model = hexa(name)
    power = model.power_w(np.array([2.0, 3.0]), np.array([[0.0], [6.0], [9.0]]), 0.0)
    assert isinstance(power, np.ndarray) and power.shape == (3, 2)
    assert model.epm_round_trip_j_per_m(np.linspace(0, 1, 4), np.array([[5.0], [6.0]])).shape == (2, 4)


def test_profile_energy_and_feasibility_vectorised():
    # A stacked batch of out-and-back sorties: rh charges hover power for the whole airborne time, and the
    # base-class feasibility is the usable energy against that sum.
    p = preset("dorling-hexa")
    model = get_model("rh", p.drone, p.environment)
    profiles = [route_profile([d, d], [1.0], p.drone, service_times_s=30.0) for d in (500.0, 2000.0, 6000.0)]
    batch = FlightProfile.stack(profiles)
    energy = model.profile_energy_j(batch)
    assert energy.shape == (3,)
    for prof, e in zip(profiles, energy):
        powers = model.power_w(model.total_mass_kg(prof.payload_kg), 0.0)
        airborne = np.where(prof.kind == SegmentKind.SERVICE, 0.0, prof.duration_s)
        assert e == pytest.approx(float(np.sum(powers * airborne)), rel=1e-12)
    np.testing.assert_array_equal(model.is_feasible(batch, p.battery), energy <= p.battery.usable_j)
    assert model.is_feasible(batch, p.battery).tolist() == [True, True, False]   # 112.5 kJ usable
