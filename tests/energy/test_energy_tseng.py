"""The regression model ``tseng`` (Tseng et al. 2017 as given by Zhang et al. 2020, eqs. 22-23, LR)."""

import numpy as np
import pytest

from truckdrone.energy import get_model, preset
from truckdrone.energy.errors import SpecError, UnknownNameError
from truckdrone.energy.models.tseng import TSENG_FITS


def model_for(name, **params):
    p = preset(name)
    return get_model("tseng", p.drone, p.environment, **params), p


@pytest.mark.parametrize("drone, b1, b7_per_g, b9", [
    # Zhang et al. (2020) eq. (23) (3DR Solo) and eq. (22) (DJI Matrice 100): E_pm = b1 + (b7 m + b9)/v_a,
    # m the payload in grams.  Exact published coefficients, so 1e-12.
    ("tseng-solo", -2.595, 0.197, 251.7),
    ("tseng-m100", -1.526, 0.220, 433.9),
])
def test_published_epm(drone, b1, b7_per_g, b9):
    model, _ = model_for(drone)
    payload_kg = np.array([0.0, 0.25, 0.5])
    speed = np.array([[1.0], [3.0], [5.0]])
    expected = b1 + (b7_per_g * payload_kg * 1000.0 + b9) / speed
    np.testing.assert_allclose(model.epm_j_per_m(payload_kg, speed), expected, rtol=1e-12)


def test_default_fit_follows_drone():
    assert model_for("tseng-m100")[0].fit == TSENG_FITS["dji-m100"]
    assert model_for("tseng-solo")[0].fit == TSENG_FITS["3dr-solo"]
    # Zhang's common setting uses the Solo fit for the small drone (Table 4, LR).
    assert model_for("zhang-small")[0].fit == TSENG_FITS["3dr-solo"]


def test_payload_in_grams_matches_momentum_theory():
    # The unit argument of energy/models/tseng.py: with m in grams, 0.5 kg on the 2-kg Solo raises the power
    # at 5 m/s by the factor 1.413, momentum theory's (2.5/2)^1.5 = 1.398 within 2 %.
    model, _ = model_for("tseng-solo")
    ratio = float(model.power_w(2.5, 5.0) / model.power_w(2.0, 5.0))
    assert ratio == pytest.approx(337.225 / 238.725, rel=1e-12)
    assert ratio == pytest.approx(1.25 ** 1.5, rel=0.02)


def test_zhang_small_fig4_fig5():
    # Zhang et al. (2020) Sec. 4.2.1, small drone at 10 m/s, payload 0-0.5 kg (Figs. 4-5): LR's E_pm rises
    # about linearly with the payload, "about 2.5 times the LD results"; all models but LD give ranges of
    # 3-6 km, and ranges drop by 0.6-1.3 km from 0 to 0.5 kg.  Ours: 22.6 -> 27.5 J/m (2.34-2.54 x LD),
    # 4.98 -> 4.09 km, a 0.89-km drop.  "About 2.5" is read as 2.25-2.75.
    tseng, p = model_for("zhang-small")
    ld = get_model("ld", p.drone, p.environment)
    payload = np.array([0.0, 0.5])
    epm = tseng.epm_round_trip_j_per_m(payload, 10.0)
    np.testing.assert_allclose(epm, [22.575, 27.5], rtol=1e-12)
    ratio = epm / ld.epm_round_trip_j_per_m(payload, 10.0)
    assert np.all((2.25 < ratio) & (ratio < 2.75))
    ranges = tseng.range_m(p.battery, payload, 10.0) / 1000
    assert np.all((3.0 < ranges) & (ranges < 6.0))
    assert 0.6 < ranges[0] - ranges[1] < 1.3
    assert ranges[0] - ranges[1] == pytest.approx(0.8925, abs=1e-4)


def test_zhang_small_fig7_range_about_linear_in_speed():
    # Zhang et al. (2020) Fig. 7 text: the LR range increases linearly with speed (1-5 m/s, 0.5 kg).  Ours:
    # 0.377 ... 1.953 km; the increments vary by under 6 % of their size.
    tseng, p = model_for("zhang-small")
    ranges = tseng.range_m(p.battery, 0.5, np.arange(1.0, 6.0))
    steps = np.diff(ranges)
    assert np.all(steps > 0)
    assert (steps.max() - steps.min()) / steps.mean() < 0.06


def test_fig3_t2_value_pinned():
    # Zhang et al. (2020) Fig. 3 text: T2-4-L reaches 107 J/m.  With grams, eq. (22) gives 111.65 J/m at
    # 5 m/s and 0.6 kg (85.25 J/m empty); 107 J/m is reproduced only by kilograms at 4 m/s (106.95 J/m),
    # which contradicts Figs. 4-5.  Pinned to our value (docs/energy-fidelity.md).
    model, _ = model_for("tseng-m100")
    np.testing.assert_allclose(model.epm_j_per_m(np.array([0.0, 0.6]), 5.0), [85.254, 111.654], atol=1e-9)


def test_overrides_and_errors():
    model, _ = model_for("tseng-solo", beta_const_w=200.0)
    assert model.fit.beta_const_w == 200.0 and model.fit.beta_speed_w_s_per_m == -2.595
    assert model.fit.source.endswith("(modified)")
    assert model_for("tseng-solo", fit="dji-m100")[0].fit == TSENG_FITS["dji-m100"]
    with pytest.raises(UnknownNameError, match="Tseng fit 'nope'"):
        model_for("tseng-solo", fit="nope")
    with pytest.raises(SpecError, match="beta_speed_w_s_per_m"):
        model_for("tseng-solo", beta_speed_w_s_per_m=float("inf"))


def test_vertical_speed_ignored_and_broadcast():
    model, _ = model_for("tseng-solo")
    power = model.power_w(np.array([2.0, 2.25, 2.5]), np.array([[0.0], [5.0]]), np.zeros((4, 1, 1)))
    assert isinstance(power, np.ndarray) and power.shape == (4, 2, 3)
    np.testing.assert_allclose(power[0], power[3])
    assert float(power[0, 0, 0]) == pytest.approx(251.7)
