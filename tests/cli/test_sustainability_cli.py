"""``truckdrone sustainability``: JSON documents (docs/cli.md §"sustainability") and input errors."""

import json

import pytest

from truckdrone.cli.main import main


def run(capsys, *argv):
    status = main(["sustainability", *argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_one_to_one_json(capsys):
    status, out, _ = run(capsys, "one-to-one", "--json")
    assert status == 0
    doc = json.loads(out)
    # docs/cli.md §"sustainability": at least uav_wh_per_km, vehicle_wh_per_km, rho_energy, rho_emissions.
    assert doc["uav_wh_per_km"] == pytest.approx(777 / 36)
    assert doc["vehicle_wh_per_km"] == pytest.approx(1015.7, abs=0.01)
    assert doc["rho_energy"] == pytest.approx(doc["vehicle_wh_per_km"] / doc["uav_wh_per_km"])
    assert doc["rho_emissions"] == pytest.approx(29.49, abs=0.01)
    assert doc["emission_units"] == "consistent"


def test_one_to_one_as_printed_and_e_van(capsys):
    _, out, _ = run(capsys, "one-to-one", "--as-printed", "--json")
    assert json.loads(out)["rho_emissions"] == pytest.approx(1056, rel=0.005)  # Table 5, as printed
    _, out, _ = run(capsys, "one-to-one", "--vehicle", "e-van", "--json")
    doc = json.loads(out)
    assert doc["rho_energy"] == pytest.approx(9.5, abs=0.05)
    assert doc["rho_emissions"] == pytest.approx(doc["rho_energy"])


def test_one_to_one_with_energy_model(capsys):
    status, out, _ = run(capsys, "one-to-one", "--model", "ld", "--param", "recharging_efficiency=0.73", "--json")
    assert status == 0
    assert json.loads(out)["uav_wh_per_km"] == pytest.approx(21.775, abs=0.001)  # ld, md4-3000 preset


def test_breakeven_json(capsys):
    status, out, _ = run(capsys, "breakeven", "--avg-distance-km", "8", "--area-km2", "60", "--json")
    assert status == 0
    doc = json.loads(out)
    assert doc["n_star"] == pytest.approx(362, rel=0.065)  # Table 4, 21.6 Wh/km column (k_l: see paper tests)
    _, out, _ = run(capsys, "breakeven", "--avg-distance-km", "8", "--area-km2", "60", "--uav-wh-per-km", "10.8",
                    "--json")
    assert json.loads(out)["n_star"] > doc["n_star"]


def test_one_to_many_json(capsys):
    _, out, _ = run(capsys, "one-to-many", "--avg-distance-km", "10", "--area-km2", "20", "--customers", "1",
                    "--routes", "1", "--json")
    doc = json.loads(out)
    # One customer, small-n distance = 2 d: rho_n = rho_1.
    assert doc["route_km"] == pytest.approx(20.0)
    assert doc["rho_energy"] == pytest.approx(doc["vehicle_wh_per_km"] / doc["uav_wh_per_km"])


def test_per_delivery_and_cpfh_json(capsys):
    _, out, _ = run(capsys, "per-delivery", "--json")
    rows = {r["vehicle"]: r for r in json.loads(out)}
    assert set(rows) == {"md4-3000", "e-tricycle", "diesel-van"}
    assert rows["md4-3000"]["equivalent_km"] == pytest.approx(13.0, abs=0.05)  # Table 9
    _, out, _ = run(capsys, "per-delivery", "--vehicle", "md4-3000", "--life-years", "6", "--json")
    assert json.loads(out)[0]["kg_co2e_per_delivery"] == pytest.approx(rows["md4-3000"]["kg_co2e_per_delivery"] / 2)
    _, out, _ = run(capsys, "cpfh", "--uavs-per-staff", "0.9", "--json")
    doc = json.loads(out)
    assert doc["total_usd_per_hour"] == pytest.approx(67.64, rel=0.005)  # Table 2
    assert sum(doc["percent"].values()) == pytest.approx(100.0)


def test_text_output(capsys):
    status, out, _ = run(capsys, "one-to-one")
    assert status == 0 and "rho_energy" in out


@pytest.mark.parametrize("argv, message", [
    (["one-to-one", "--vehicle", "bus"], "unknown ground vehicle 'bus'"),
    (["one-to-one", "--drone", "nope"], "unknown drone preset 'nope'"),
    (["one-to-one", "--drone", "zhang-small"], "add --model"),
    (["one-to-one", "--payload", "2"], "--payload needs --model"),
    (["one-to-one", "--model", "ld", "--uav-wh-per-km", "20"], "exclude each other"),
    (["one-to-one", "--uav-wh-per-km", "0"], "energy_wh_per_km"),
    (["breakeven", "--avg-distance-km", "-1", "--area-km2", "3"], "avg_distance_km"),
    (["one-to-many", "--avg-distance-km", "1", "--area-km2", "3", "--customers", "0"], "n_customers"),
    (["per-delivery", "--life-years", "3"], "need one --vehicle"),
    (["per-delivery", "--vehicle", "bus"], "unknown Table 9 vehicle"),
    (["per-delivery", "--vehicle", "md4-3000", "--batteries", "0"], "n_batteries"),
    (["cpfh", "--uavs-per-staff", "0"], "uavs_per_staff"),
    (["breakeven", "--area-km2", "3"], ""),
])
def test_bad_input_exit_2(capsys, argv, message):
    status, out, err = run(capsys, *argv)
    assert status == 2 and out == ""
    assert message in err
