"""The JSON problem and solution format: write → read gives back exactly what was written."""

import json
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from truckdrone.energy import Battery, Environment, get_model, preset
from truckdrone.instances import examples_path, example_names, read_problem as read_any, read_solution as read_any_solution
from truckdrone.instances.json_format import make_model, model_spec, problem_to_dict, read_problem, write_problem
from truckdrone.instances.json_solution import read_solution, write_solution
from truckdrone.routing.legs import with_end_depot
from truckdrone.routing.legs import distance_m, drone_legs, truck_times_s
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav
from truckdrone.routing.solution import Solution, Sortie

finite = st.floats(min_value=0.0, max_value=1e4, allow_nan=False, allow_infinity=False)
coordinate = st.floats(min_value=-5e4, max_value=5e4, allow_nan=False, allow_infinity=False)


@st.composite
def problems(draw):
    c = draw(st.integers(1, 5))
    n = c + 2
    with_coords = draw(st.booleans())
    system = draw(st.sampled_from(["xy", "latlon"]))
    coords = None
    if with_coords:
        pair = st.tuples(coordinate, coordinate) if system == "xy" else \
            st.tuples(st.floats(47.0, 48.0), st.floats(-123.0, -122.0))
        xy = np.array(draw(st.lists(pair, min_size=c + 1, max_size=c + 1)))
        coords = np.vstack([xy, xy[:1]])

    def matrix():
        m = np.array(draw(st.lists(st.lists(finite, min_size=n, max_size=n), min_size=n, max_size=n)))
        return with_end_depot(m[:-1, :-1]) if draw(st.booleans()) else m

    road = None
    if with_coords and draw(st.booleans()):
        metric = draw(st.sampled_from(["euclidean", "manhattan"])) if system == "xy" else "euclidean"
        truck = with_end_depot(truck_times_s(coords[:-1], draw(st.sampled_from([5.0, 8.3, 13.0])), metric, system))
        if draw(st.booleans()):
            road = with_end_depot(distance_m(coords[:-1], system, metric))
    else:
        truck = matrix()
        if draw(st.booleans()):
            road = matrix()
    types = []
    for k in range(draw(st.integers(1, 2))):
        base = preset(draw(st.sampled_from(["matternet-m2", "md4-3000", "zhang-small"])))
        drone = base.drone
        if draw(st.booleans()):
            drone = drone.with_(name=f"custom{k}", cruise_speed_m_s=draw(st.floats(1.0, 40.0)),
                                yaw_rate_deg_s=draw(st.sampled_from([float("inf"), 90.0])))
        env = draw(st.sampled_from([base.environment, Environment(headwind_m_s=2.5)]))
        kind = draw(st.sampled_from(["mfstsp-nonlinear", "fixed-time", "fixed-range", "unlimited", "ld", "raw"]))
        if kind == "fixed-time":
            model = make_model(kind, drone, env, {"endurance_s": draw(st.floats(10.0, 5000.0))})
        elif kind == "fixed-range":
            model = make_model(kind, drone, env, {"range_m": draw(st.floats(10.0, 5e4))})
        elif kind == "ld":
            model = make_model(kind, drone, env, {"recharging_efficiency": draw(st.floats(0.5, 1.0))})
        elif kind == "raw":  # built without make_model: parameters recovered from attributes
            model = get_model("fixed-time", drone, env, endurance_s=700.0)
        else:
            model = make_model(kind, drone, env)
        battery = base.battery
        if model.kind == "limit" and draw(st.booleans()):
            battery = None
        elif draw(st.booleans()):
            battery = Battery(capacity_j=draw(st.floats(1e3, 1e7)), depth_of_discharge=0.8, safety_factor=1.1)
        if with_coords and draw(st.booleans()):
            legs = [with_end_depot(m) for m in drone_legs(coords[:-1], drone, system)]
        else:
            legs = [matrix() for _ in range(4)]
        types.append(DroneType(f"type{k}", model, battery, draw(st.one_of(finite, st.just(float("inf")))),
                               draw(finite), draw(finite), draw(finite), *legs))
    ids = draw(st.lists(st.integers(0, 50), min_size=1, max_size=3, unique=True))
    uavs = tuple(Uav(i, draw(st.sampled_from(types))) for i in ids)
    rules = Rules(name=draw(st.sampled_from(["mfstsp", "custom"])), require_truck_at_depot=draw(st.booleans()),
                  require_driver=draw(st.booleans()),
                  depot_launch_time_s=draw(st.one_of(st.none(), finite)),
                  drone_departs_at=draw(st.sampled_from(["launch_end", "launch_start"])),
                  endurance_window=draw(st.sampled_from(["takeoff_to_touchdown", "flight_plus_recovery",
                                                         "launch_to_recovery_end"])),
                  allow_depot_round_trip=draw(st.booleans()))
    parcel = np.array([0.0, *draw(st.lists(finite, min_size=c, max_size=c)), 0.0])
    service = np.array([0.0, *draw(st.lists(finite, min_size=c, max_size=c)), 0.0])
    eligible = np.array([False, *draw(st.lists(st.booleans(), min_size=c, max_size=c)), False])
    return Problem(name="p", truck_time_s=truck, parcel_kg=parcel, truck_service_s=service, drone_eligible=eligible,
                   uavs=uavs, rules=rules, coordinates=coords, coordinate_system=system, truck_distance_m=road)


def assert_same_problem(p: Problem, q: Problem):
    assert q.name == p.name and q.rules == p.rules and q.coordinate_system == p.coordinate_system
    for name in ("truck_time_s", "parcel_kg", "truck_service_s", "drone_eligible"):
        assert np.array_equal(getattr(p, name), getattr(q, name)), name
    assert (p.truck_distance_m is None) == (q.truck_distance_m is None)
    if p.truck_distance_m is not None:
        assert np.array_equal(p.truck_distance_m, q.truck_distance_m)
    assert (p.coordinates is None) == (q.coordinates is None)
    if p.coordinates is not None:
        assert np.array_equal(p.coordinates, q.coordinates)
    assert [u.id for u in p.uavs] == [u.id for u in q.uavs]
    for u, v in zip(p.uavs, q.uavs):
        a, b = u.type, v.type
        assert a.name == b.name and a.battery == b.battery
        assert (a.capacity_kg, a.launch_time_s, a.recovery_time_s, a.service_time_s) == \
               (b.capacity_kg, b.launch_time_s, b.recovery_time_s, b.service_time_s)
        for m in ("takeoff_s", "cruise_s", "landing_s", "distance_m"):
            assert np.array_equal(getattr(a, m), getattr(b, m)), m
        assert type(a.model) is type(b.model)
        assert a.model.drone == b.model.drone and a.model.environment == b.model.environment
        assert model_spec(a.model) == model_spec(b.model)
    # drones sharing a type in p share it in q
    assert len({id(u.type) for u in p.uavs}) == len({id(u.type) for u in q.uavs})


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems())
def test_problem_round_trip_is_exact(p):
    with tempfile.TemporaryDirectory() as tmp:
        path = write_problem(Path(tmp) / "p.json", p)
        q = read_problem(path)
        assert_same_problem(p, q)
        again = write_problem(Path(tmp) / "q.json", q)
        assert again.read_text() == path.read_text()


@st.composite
def solutions(draw):
    c = draw(st.integers(1, 8))
    route = [0, *draw(st.permutations(range(1, c + 1)))[: draw(st.integers(0, c))], c + 1]
    sorties = tuple(Sortie(draw(st.integers(0, 9)), draw(st.integers(0, c)),
                           tuple(draw(st.lists(st.integers(1, c), min_size=1, max_size=3))),
                           draw(st.integers(1, c + 1))) for _ in range(draw(st.integers(0, 4))))
    ops = st.lists(st.one_of(st.just("S"), st.builds(lambda k, v: f"{k}{v}", st.sampled_from("LR"),
                                                      st.integers(0, 9))), max_size=4)
    order = draw(st.dictionaries(st.sampled_from(route), ops.map(tuple), max_size=3))
    return Solution(tuple(route), sorties, order)


@settings(max_examples=100, deadline=None)
@given(solutions())
def test_solution_round_trip_is_exact(sol):
    with tempfile.TemporaryDirectory() as tmp:
        path = write_solution(Path(tmp) / "s.json", sol)
        back = read_solution(path).solution
    assert back.truck_route == sol.truck_route
    assert back.sorties == sol.sorties
    assert dict(back.operation_order) == dict(sol.operation_order)


def test_a_plan_without_truck_and_trips_reads_back(tmp_path):
    # a drone-only plan that serves nobody (every parcel too heavy) is written with its empty trips
    path = write_solution(tmp_path / "s.json", Solution())
    back = read_solution(path).solution
    assert back.truck_route == () and back.trips == ()


def test_solution_file_layout_and_informative_fields(tmp_path):
    p = read_problem(examples_path("small-8"))
    sol = Solution((0, 1, 2, 3, 4, 5, 6, 8, 9), (Sortie(1, 0, (7,), 8),), {8: ("R1", "S")})
    ev = evaluate(p, sol)
    path = write_solution(tmp_path / "s.json", sol, p, ev)
    doc = json.loads(path.read_text())
    assert doc["format"] == "truckdrone-solution" and doc["version"] == 1 and doc["problem"] == "small-8"
    assert doc["sorties"] == [{"drone": 1, "launch": 0, "customers": [7], "recovery": 8}]
    assert doc["operation_order"] == {"8": ["R1", "S"]}
    assert doc["objective_s"] == ev.makespan_s and doc["feasible"] == ev.feasible
    rec = read_any_solution(path, p)
    assert rec.format == "json" and rec.objective_s == ev.makespan_s and rec.problem_name == "small-8"


def test_examples_are_bundled_and_solvable_by_the_evaluator():
    assert set(example_names()) >= {"small-8", "clustered-10", "uniform-20"}
    sizes = {}
    for name in ("small-8", "clustered-10", "uniform-20"):
        p = read_any(examples_path(name))
        sizes[name] = p.n_customers
        ev = evaluate(p, Solution((0, *p.customers, p.end_depot)))
        assert ev.feasible, ev.violations
    assert sizes == {"small-8": 8, "clustered-10": 10, "uniform-20": 20}
    p = read_any(examples_path("small-8.json"))
    assert p.uavs[0].type.model.name == "mfstsp-nonlinear"
    assert json.loads(examples_path("small-8").read_text())["drone_types"][0]["preset"] == "matternet-m2"


def test_compact_forms_are_chosen_when_exact():
    """Generated problems store a truck speed and 'coordinates' drone travel, not matrices."""
    doc = json.loads(examples_path("clustered-10").read_text())
    assert doc["truck"] == {"speed_m_s": 10.0, "metric": "manhattan"}
    assert all(t["travel"] == "coordinates" for t in doc["drone_types"])


def test_energy_override_on_read():
    p = read_any(examples_path("small-8"), energy="fixed-time", energy_params={"endurance_s": 900.0})
    m = p.uavs[0].type.model
    assert m.name == "fixed-time" and m.endurance_s_limit == 900.0
    assert model_spec(m) == ("fixed-time", {"endurance_s": 900.0})


def test_travel_from_coordinates_by_hand(tmp_path):
    """Two nodes 300 m / 400 m apart in x / y: Euclidean 500 m, Manhattan 700 m.

    Truck at 10 m/s Manhattan: 70 s.  Drone of Drone defaults except cruise 20 m/s,
    altitude 50 m, climb 5 m/s, descent 2.5 m/s, yaw 90 °/s:
    take-off 50/5 + 180/90 = 12 s, cruise 500/20 = 25 s, landing 50/2.5 = 20 s.
    """
    doc = {"format": "truckdrone-problem", "version": 1, "name": "hand",
           "nodes": [{"id": 0, "x": 0, "y": 0}, {"id": 1, "x": 300, "y": 400, "parcel_kg": 1.5}],
           "truck": {"speed_m_s": 10, "metric": "manhattan"},
           "drone_types": [{"name": "d", "energy_model": {"name": "unlimited"},
                            "drone": {"cruise_speed_m_s": 20, "cruise_altitude_m": 50, "takeoff_speed_m_s": 5,
                                      "landing_speed_m_s": 2.5, "yaw_rate_deg_s": 90}}],
           "drones": [{"id": 1, "type": "d"}]}
    path = tmp_path / "hand.json"
    path.write_text(json.dumps(doc))
    p = read_problem(path)
    assert p.truck_time_s[0, 1] == 70.0 and p.truck_time_s[1, 2] == 70.0 and p.truck_time_s[0, 2] == 0.0
    d = p.uavs[0].type
    assert (d.takeoff_s[0, 1], d.cruise_s[0, 1], d.landing_s[0, 1], d.distance_m[0, 1]) == (12.0, 25.0, 20.0, 500.0)
    assert d.battery is None and d.capacity_kg == float("inf")
    assert p.parcel_kg.tolist() == [0.0, 1.5, 0.0] and p.rules == Rules()


def test_murray_chu_and_mfstsp_problems_round_trip(tmp_path):
    from truckdrone.instances.murray_chu import read_problem as read_mc
    from tests.conftest import DATA
    p = read_mc(DATA / "murray_chu_tiny", endurance_min=40, rules="po")
    q = read_problem(write_problem(tmp_path / "mc.json", p))
    assert_same_problem(p, q)
    sol = Solution((0, 1, 3, 4), (Sortie(1, 1, (2,), 3),))
    assert evaluate(q, sol).makespan_s == evaluate(p, sol).makespan_s
    m = read_any(DATA / "mfstsp_tiny", vehicles=101)
    assert_same_problem(m, read_problem(write_problem(tmp_path / "mr.json", m)))


def test_model_without_recoverable_parameters_is_refused():
    """A model instantiated from its class (not through the registry) whose parameters are not attributes."""
    from truckdrone.energy.errors import InputError
    from truckdrone.energy.registry import model_class
    model = model_class("linear")(preset("dorling-hexa").drone)
    with pytest.raises(InputError, match="parameter 'beta1_w_per_kg' cannot be recovered"):
        model_spec(model)
    assert model_spec(get_model("linear", preset("dorling-hexa").drone)) == ("linear", {})


def test_problem_to_dict_is_plain_json():
    p = read_problem(examples_path("uniform-20"))
    text = json.dumps(problem_to_dict(p), allow_nan=False)
    assert json.loads(text)["version"] == 1


def test_override_fleet_energy_and_size():
    from truckdrone.instances.json_format import override_fleet
    p = read_problem(examples_path("clustered-10"))
    assert p.drone_ids == [1, 2]
    q = override_fleet(p, energy="unlimited", n_drones=4)
    assert q.drone_ids == [1, 2, 3, 4] and len({id(u.type) for u in q.uavs}) == 1
    assert q.uavs[0].type.model.name == "unlimited" and q.uavs[0].type.model.drone == p.uavs[0].type.model.drone
    assert override_fleet(p, n_drones=1).drone_ids == [1]
    assert override_fleet(p).uavs == p.uavs
