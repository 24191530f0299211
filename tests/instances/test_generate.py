"""The seeded problem generator."""

import json

import numpy as np
import pytest

from truckdrone.energy import preset
from truckdrone.energy.errors import InputError
from truckdrone.instances.generate import generate
from truckdrone.instances.json_format import problem_to_dict, read_problem, write_problem


def test_same_seed_same_problem_other_seed_other_problem():
    kw = dict(n_customers=12, layout="clustered", depot="corner", n_drones=2, heavy_share=0.25)
    a, b, c = generate(seed=7, **kw), generate(seed=7, **kw), generate(seed=8, **kw)
    assert json.dumps(problem_to_dict(a)) == json.dumps(problem_to_dict(b))
    assert not np.array_equal(a.coordinates, c.coordinates)


@pytest.mark.parametrize("depot, origin", [("central", (2500.0, 2500.0)), ("corner", (0.0, 0.0))])
def test_layout_inside_the_area_and_depot_position(depot, origin):
    for layout in ("uniform", "clustered"):
        p = generate(40, seed=3, layout=layout, depot=depot, area_m=5000.0)
        xy = p.coordinates
        assert tuple(xy[0]) == origin and tuple(xy[-1]) == origin
        assert xy.min() >= 0.0 and xy.max() <= 5000.0
        assert np.array_equal(xy, np.round(xy, 1))


def _mean_nearest_neighbour(xy):
    d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1).mean()


def test_clusters_are_tighter_than_uniform():
    """60 points in 3 clusters of sd = area/10 have far closer neighbours than 60 uniform points
    (uniform: about 0.5 · area / sqrt(60) ≈ 0.065 area)."""
    u = generate(60, seed=1, layout="uniform").coordinates[1:-1]
    c = generate(60, seed=1, layout="clustered", n_clusters=3).coordinates[1:-1]
    assert _mean_nearest_neighbour(c) < 0.6 * _mean_nearest_neighbour(u)


def test_parcels_and_truck_only_share():
    cap = preset("matternet-m2").drone.max_payload_kg
    p = generate(20, seed=5, heavy_share=0.3, min_parcel_kg=0.2)
    w = p.parcel_kg[1:-1]
    assert p.parcel_kg[0] == p.parcel_kg[-1] == 0.0
    heavy = w > cap
    assert heavy.sum() == 6
    assert np.all(w[heavy] <= 3 * cap + 1e-3)
    assert np.all((w[~heavy] >= 0.2) & (w[~heavy] <= cap))
    assert generate(20, seed=5, heavy_share=0.0).parcel_kg.max() <= cap


def test_fleet_model_and_travel():
    p = generate(6, seed=2, n_drones=3, drone="md4-3000", energy="fixed-time", energy_params={"endurance_s": 900},
                 truck_speed_m_s=8.0, metric="euclidean")
    assert p.drone_ids == [1, 2, 3] and len({id(u.type) for u in p.uavs}) == 1
    t = p.uavs[0].type
    assert t.model.name == "fixed-time" and t.model.endurance_s_limit == 900.0
    assert t.capacity_kg == 5.0 and t.launch_time_s == 60.0 and t.recovery_time_s == 30.0
    d = np.hypot(*(p.coordinates[1] - p.coordinates[2]))
    assert p.truck_time_s[1, 2] == pytest.approx(d / 8.0, rel=1e-12)
    assert t.cruise_s[1, 2] == pytest.approx(d / 15.0, rel=1e-12)  # md4-3000 cruises at 15 m/s
    assert p.truck_service_s[1] == 30.0 and p.truck_service_s[0] == 0.0


def test_written_as_json_compactly_and_read_back(tmp_path):
    p = generate(10, seed=4, layout="clustered")
    path = write_problem(tmp_path / "g.json", p)
    doc = json.loads(path.read_text())
    assert doc["truck"] == {"speed_m_s": 10.0, "metric": "manhattan"}
    assert doc["drone_types"][0]["travel"] == "coordinates" and doc["drone_types"][0]["preset"] == "matternet-m2"
    q = read_problem(path)
    assert np.array_equal(q.truck_time_s, p.truck_time_s)
    assert np.array_equal(q.uavs[0].type.time_s, p.uavs[0].type.time_s)


@pytest.mark.parametrize("kw, field", [
    (dict(n_customers=0), "n_customers"), (dict(n_customers=3, layout="ring"), "layout"),
    (dict(n_customers=3, depot="edge"), "depot"), (dict(n_customers=3, heavy_share=1.5), "heavy_share"),
    (dict(n_customers=3, drone="zhang-small"), "drone"), (dict(n_customers=3, n_drones=0), "n_drones"),
    (dict(n_customers=3, min_parcel_kg=9.0), "min_parcel_kg")])
def test_bad_arguments(kw, field):
    with pytest.raises(InputError, match=f"^{field}"):
        generate(**kw)
