"""The ``truckdrone energy`` command line: JSON documents and input errors."""

import json

from truckdrone.cli.main import main


def run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_models_json(capsys):
    status, out, _ = run(capsys, "energy", "models", "--json")
    assert status == 0
    names = {row["name"] for row in json.loads(out)}
    assert {"fixed-range", "fixed-time", "unlimited", "mfstsp-nonlinear", "mfstsp-linear"} <= names


def test_epm_json_keys(capsys):
    status, out, _ = run(capsys, "energy", "epm", "--model", "mfstsp-nonlinear", "--drone", "matternet-m2", "--json")
    assert status == 0
    doc = json.loads(out)
    for key in ("model", "drone", "payload_kg", "speed_m_s", "power_loaded_w", "power_empty_w",
                "epm_loaded_j_per_m", "epm_empty_j_per_m", "epm_round_trip_j_per_m", "range_km"):
        assert key in doc
    assert doc["epm_round_trip_j_per_m"] == (doc["epm_loaded_j_per_m"] + doc["epm_empty_j_per_m"]) / 2


def test_unknown_model_exit_2(capsys):
    status, out, err = run(capsys, "energy", "epm", "--model", "nope", "--drone", "matternet-m2")
    assert status == 2 and out == ""
    assert err.startswith("error: unknown energy model 'nope'") and err.count("\n") == 1


def test_unknown_drone_exit_2(capsys):
    status, _, err = run(capsys, "energy", "epm", "--model", "unlimited", "--drone", "nope")
    assert status == 2 and "unknown drone preset 'nope'" in err


def test_negative_payload_exit_2(capsys):
    status, _, err = run(capsys, "energy", "epm", "--model", "mfstsp-nonlinear", "--drone", "matternet-m2",
                         "--payload", "-1")
    assert status == 2 and "payload" in err
