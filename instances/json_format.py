"""truckdrone's own JSON format for problems (``truckdrone-problem``, version 1).

The schema, every key with its unit and default, is in ``docs/formats.md``.
:func:`write_problem` followed by :func:`read_problem` gives back the same
problem: the same matrices bit for bit, equal drone, battery, environment and
rules, the same energy model with the same parameters.  Solutions are in
:mod:`instances.json_solution`.
"""

from __future__ import annotations

import math
import typing
from dataclasses import fields, replace
from pathlib import Path

import numpy as np

from truckdrone.energy import Battery, Drone, Environment, preset
from truckdrone.energy.errors import InputError, SpecError, UnknownNameError
from truckdrone.energy.registry import model_class
from truckdrone.energy.errors import FormatError
from truckdrone.instances.json_write import PROBLEM_FORMAT, TRAVEL_KEYS, VERSION, asdict, problem_to_dict, write_problem
from truckdrone.instances.jsoncheck import Checker, load_json
from truckdrone.routing.legs import with_end_depot
from truckdrone.instances.model_spec import make_model, model_parameters, model_spec
from truckdrone.routing.legs import METRICS, distance_m, drone_legs, latlon_error, truck_times_s
from truckdrone.routing.problem import MAX_DRONES, SPEED_POLICIES, DroneType, Problem, Rules, Speeds, Uav

__all__ = ["PROBLEM_FORMAT", "VERSION", "make_model", "model_spec", "override_fleet", "problem_from_dict",
           "problem_to_dict", "read_problem", "write_problem",
           "write_solution_json"]

RULE_SETS = {"mfstsp": Rules(), "murray-chu-mc": Rules.murray_chu("mc"), "murray-chu-fm": Rules.murray_chu("fm"),
             "murray-chu-po": Rules.murray_chu("po")}
"""Named rule sets a problem's ``rules.base`` may start from."""



# --- reading -------------------------------------------------------------------------------------

def read_problem(path, energy: str | None = None, energy_params: dict | None = None) -> Problem:
    """Read a ``truckdrone-problem`` JSON file.

    Parameters
    ----------
    path : str or Path
    energy : str, optional
        Replace every drone type's energy model by this registry model.
    energy_params : dict, optional
        Parameters of that model.
    """
    problem = problem_from_dict(load_json(path), path)
    return problem if energy is None else override_fleet(problem, energy=energy, energy_params=energy_params)


def override_fleet(problem: Problem, energy: str | None = None, n_drones: int | None = None,
                   energy_params: dict | None = None) -> Problem:
    """``problem`` with another energy model for every drone type and/or another number of drones.

    ``n_drones`` keeps the first drones when smaller than the fleet and adds
    drones of the last drone's type (ids after the largest) when larger.
    """
    uavs = list(problem.uavs)
    if energy is not None:
        types = {}
        for k, u in enumerate(uavs):
            t = u.type
            if id(t) not in types:
                m = t.model
                types[id(t)] = _retype(t, make_model(energy, m.drone, m.environment, energy_params))
            uavs[k] = Uav(u.id, types[id(t)])
    if n_drones is not None:
        if not (isinstance(n_drones, int) and 1 <= n_drones <= MAX_DRONES):
            raise InputError(f"number of drones must be an integer in 1..{MAX_DRONES}, got {n_drones!r}")
        last = uavs[-1]
        extra = [Uav(max(u.id for u in uavs) + k, last.type) for k in range(1, n_drones - len(uavs) + 1)]
        uavs = (uavs + extra)[:n_drones]
    return problem.with_uavs(uavs)


def write_solution_json(path, problem: Problem | None, solution, evaluation=None) -> Path:
    """Write ``solution`` as a ``truckdrone-solution`` file (see :mod:`instances.json_solution`)."""
    from truckdrone.instances.json_solution import write_solution
    return write_solution(path, solution, problem, evaluation)


def _retype(t: DroneType, model) -> DroneType:
    return replace(t, model=model)


def problem_from_dict(doc, path="<memory>") -> Problem:
    """The :class:`Problem` of a parsed ``truckdrone-problem`` document; errors name ``path`` and the key."""
    ck = Checker(path)
    ck.header(doc, PROBLEM_FORMAT, VERSION)
    ck.object(doc, "", required=("format", "version", "nodes", "truck", "drone_types", "drones"),
              optional=("name", "description", "coordinates", "rules"))
    name = ck.string(doc.get("name", Path(str(path)).stem), "name")
    if "description" in doc:
        ck.string(doc["description"], "description")
    system = ck.string(doc.get("coordinates", "xy"), "coordinates", ("xy", "latlon"))
    coords, parcel, service, eligible = _nodes(ck, doc["nodes"], system)
    n = len(parcel)
    truck, road = _truck(ck, doc["truck"], coords, system, n)
    types = _drone_types(ck, doc["drone_types"], coords, system, n)
    uavs = _drones(ck, doc["drones"], types)
    rules = _rules(ck, doc.get("rules", {}))
    coords_full = None if coords is None else np.vstack([coords, coords[:1]])
    eligible_full = np.append(eligible, False)
    try:
        return Problem(name=name, truck_time_s=truck, parcel_kg=np.append(parcel, 0.0),
                       truck_service_s=np.append(service, 0.0), drone_eligible=eligible_full, uavs=uavs,
                       rules=rules, coordinates=coords_full, coordinate_system=system, truck_distance_m=road)
    except SpecError as exc:
        raise FormatError(path, str(exc)) from None


def _nodes(ck: Checker, value, system: str):
    nodes = ck.list(value, "nodes", min_len=2)
    cx, cy = ("x", "y") if system == "xy" else ("lat", "lon")
    coords, parcel, service, eligible = [], [], [], []
    with_coords = None
    for k, node in enumerate(nodes):
        key = f"nodes[{k}]"
        depot = k == 0
        ck.object(node, key, required=("id",),
                  optional=(cx, cy) if depot else (cx, cy, "parcel_kg", "service_s", "drone_eligible"))
        nid = ck.integer(node["id"], f"{key}.id")
        if nid != k:
            ck.fail(f"{key}.id", f"duplicate node id {nid}" if 0 <= nid < k else
                    f"node ids must be 0 (the depot), 1, 2, … in order; expected {k}, got {nid}")
        has = cx in node or cy in node
        if with_coords is None:
            with_coords = has
        elif has != with_coords:
            ck.fail(f"{key}.{cx}", "either every node has coordinates or none has")
        if has:
            for c in (cx, cy):
                if c not in node:
                    ck.fail(f"{key}.{c}", "missing required key (the other coordinate is given)")
            x = ck.number(node[cx], f"{key}.{cx}", minimum=None)
            y = ck.number(node[cy], f"{key}.{cy}", minimum=None)
            wrong = latlon_error(x, y) if system == "latlon" else None
            if wrong:
                ck.fail(f"{key}.{(cx, cy)[wrong[0]]}", wrong[1])
            coords.append((x, y))
        parcel.append(ck.number(node.get("parcel_kg", 0.0), f"{key}.parcel_kg"))
        service.append(ck.number(node.get("service_s", 0.0), f"{key}.service_s"))
        eligible.append(not depot and ck.boolean(node.get("drone_eligible", True), f"{key}.drone_eligible"))
    return (np.array(coords) if with_coords else None), np.array(parcel), np.array(service), np.array(eligible)


def _square(ck: Checker, value, key: str, n: int) -> np.ndarray:
    """A matrix over 0..c (the end depot copies the depot) or over 0..c+1."""
    m = ck.matrix(value, key, (n, n + 1))
    return with_end_depot(m) if m.shape[0] == n else m


def _truck(ck: Checker, value, coords, system: str, n: int) -> tuple[np.ndarray, np.ndarray | None]:
    """Truck times [s] and road distances [m] (None when not given)."""
    ck.object(value, "truck", optional=("time_s", "distance_m", "speed_m_s", "metric"))
    if "time_s" in value:
        if "speed_m_s" in value or "metric" in value:
            ck.fail("truck.time_s", "give either time_s or speed_m_s (with metric), not both")
        tau = _square(ck, value["time_s"], "truck.time_s", n)
        if "distance_m" not in value:
            return tau, None
        dist = _square(ck, value["distance_m"], "truck.distance_m", n)
        if dist.shape != tau.shape:
            ck.fail("truck.distance_m", f"must have the shape of time_s {tau.shape}")
        return tau, dist
    if "speed_m_s" not in value:
        ck.fail("truck", "give time_s (a matrix) or speed_m_s (with metric)")
    if "distance_m" in value:
        ck.fail("truck.distance_m", "with speed_m_s the distances follow from the coordinates; give time_s instead")
    speed = ck.number(value["speed_m_s"], "truck.speed_m_s", positive=True)
    metric = ck.string(value.get("metric", "euclidean"), "truck.metric", METRICS)
    if coords is None:
        ck.fail("truck.speed_m_s", "truck times from a speed need node coordinates")
    if system == "latlon" and metric != "euclidean":
        ck.fail("truck.metric", "latlon coordinates support only the euclidean (great-circle) metric")
    return (with_end_depot(truck_times_s(coords, speed, metric, system)),
            with_end_depot(distance_m(coords, system, metric)))


def _dataclass_fields(ck: Checker, cls, value, key: str) -> dict:
    """Keyword arguments of ``cls`` from a JSON object; ``null`` is ∞ where the field's default is ∞."""
    hints = typing.get_type_hints(cls)
    names = [f.name for f in fields(cls)]
    ck.object(value, key, optional=names)
    defaults = {f.name: f.default for f in fields(cls)}
    out = {}
    for name, v in value.items():
        k = f"{key}.{name}"
        hint = hints[name]
        if hint is str:
            out[name] = ck.string(v, k)
        elif hint is int:
            out[name] = ck.integer(v, k)
        elif v is None and typing.get_origin(hint) is not None and type(None) in typing.get_args(hint):
            out[name] = None
        else:
            inf_ok = isinstance(defaults[name], float) and math.isinf(defaults[name])
            out[name] = ck.number(v, k, minimum=None, null_is_inf=inf_ok)
    return out


def _build(ck: Checker, cls, kwargs: dict, key: str, base=None):
    try:
        return cls(**kwargs) if base is None else base.__class__(**{**asdict(base), **kwargs})
    except SpecError as exc:
        ck.fail(f"{key}.{exc.field}", str(exc).split(": ", 1)[-1])


def _drone_types(ck: Checker, value, coords, system: str, n: int) -> dict[str, DroneType]:
    types = {}
    for k, t in enumerate(ck.list(value, "drone_types", min_len=1)):
        key = f"drone_types[{k}]"
        ck.object(t, key, required=("name", "energy_model"),
                  optional=("preset", "drone", "battery", "environment", "capacity_kg", "launch_time_s",
                            "recovery_time_s", "service_time_s", "travel", "speeds"))
        name = ck.string(t["name"], f"{key}.name")
        if name in types:
            ck.fail(f"{key}.name", f"duplicate drone type name {name!r}")
        base = None
        if "preset" in t:
            try:
                base = preset(ck.string(t["preset"], f"{key}.preset"))
            except UnknownNameError as exc:
                ck.fail(f"{key}.preset", str(exc))
        drone_kw = _dataclass_fields(ck, Drone, t.get("drone", {}), f"{key}.drone")
        drone = _build(ck, Drone, drone_kw, f"{key}.drone", base.drone if base else None)
        env = base.environment if base else Environment()
        if "environment" in t:
            env = _build(ck, Environment, _dataclass_fields(ck, Environment, t["environment"], f"{key}.environment"),
                         f"{key}.environment")
        model = _energy_model(ck, t["energy_model"], f"{key}.energy_model", drone, env)
        if "battery" in t:
            b = t["battery"]
            battery = None if b is None else _build(
                ck, Battery, _dataclass_fields(ck, Battery, b, f"{key}.battery"), f"{key}.battery")
        elif base is not None:
            battery = base.battery
        else:
            battery = None
        if battery is None and model.kind != "limit":
            ck.fail(f"{key}.battery", f"energy model {model.name!r} needs a battery (null only for limit models)")
        capacity = ck.number(t.get("capacity_kg", drone.max_payload_kg), f"{key}.capacity_kg", null_is_inf=True)
        times = [ck.number(t.get(f, 0.0), f"{key}.{f}") for f in ("launch_time_s", "recovery_time_s",
                                                                  "service_time_s")]
        legs = _drone_travel(ck, t.get("travel", "coordinates"), f"{key}.travel", drone, coords, system, n)
        try:
            types[name] = DroneType(name, model, battery, capacity, *times, *legs,
                                    speeds=_speeds(ck, t["speeds"], f"{key}.speeds") if "speeds" in t else None)
        except SpecError as exc:
            ck.fail(f"{key}.{exc.field}", str(exc).split(": ", 1)[-1])
    return types


def _speeds(ck: Checker, value, key: str) -> Speeds:
    ck.object(value, key, required=("min_m_s", "max_m_s"), optional=("policy",))
    policy = ck.string(value.get("policy", "maximum"), f"{key}.policy")
    if policy not in SPEED_POLICIES:
        ck.fail(f"{key}.policy", f"unknown speed policy {policy!r}; known: {', '.join(SPEED_POLICIES)}")
    low = ck.number(value["min_m_s"], f"{key}.min_m_s", positive=True)
    high = ck.number(value["max_m_s"], f"{key}.max_m_s", positive=True)
    try:
        return Speeds(low, high, policy)
    except SpecError as exc:
        ck.fail(f"{key}.{exc.field.split('.')[-1]}", str(exc).split(": ", 1)[-1])


def _energy_model(ck: Checker, value, key: str, drone: Drone, env: Environment):
    ck.object(value, key, required=("name",), optional=("params",))
    name = ck.string(value["name"], f"{key}.name")
    params = ck.object(value.get("params", {}), f"{key}.params", optional=_model_parameters(ck, name, key))
    try:
        return make_model(name, drone, env, params)
    except SpecError as exc:
        ck.fail(f"{key}.params.{exc.field}", str(exc).split(": ", 1)[-1])
    except (InputError, TypeError, ValueError) as exc:
        ck.fail(f"{key}.params", str(exc))


def _model_parameters(ck: Checker, name: str, key: str) -> list[str]:
    try:
        return model_parameters(model_class(name))
    except UnknownNameError as exc:
        ck.fail(f"{key}.name", str(exc))


def _drone_travel(ck: Checker, value, key: str, drone: Drone, coords, system: str, n: int):
    if value == "coordinates":
        if coords is None:
            ck.fail(key, "drone travel from coordinates needs node coordinates")
        return tuple(with_end_depot(m) for m in drone_legs(coords, drone, system))
    if isinstance(value, str):
        ck.fail(key, f"must be \"coordinates\" or an object of matrices, got {value!r}")
    ck.object(value, key, required=("cruise_s", "distance_m"), optional=("takeoff_s", "landing_s"))
    cruise = _square(ck, value["cruise_s"], f"{key}.cruise_s", n)
    out = {}
    for name in TRAVEL_KEYS:
        if name in value:
            out[name] = _square(ck, value[name], f"{key}.{name}", n)
            if out[name].shape != cruise.shape:
                ck.fail(f"{key}.{name}", f"must have the shape of cruise_s {cruise.shape}")
        else:
            out[name] = np.zeros_like(cruise)
    return tuple(out[name] for name in TRAVEL_KEYS)


def _drones(ck: Checker, value, types: dict) -> tuple[Uav, ...]:
    uavs, ids = [], set()
    for k, d in enumerate(ck.list(value, "drones", min_len=1)):
        key = f"drones[{k}]"
        ck.object(d, key, required=("id", "type"))
        did = ck.integer(d["id"], f"{key}.id", minimum=0)
        if did in ids:
            ck.fail(f"{key}.id", f"duplicate drone id {did}")
        ids.add(did)
        tname = ck.string(d["type"], f"{key}.type")
        if tname not in types:
            ck.fail(f"{key}.type", f"no drone type {tname!r}; types are {', '.join(types)}")
        uavs.append(Uav(did, types[tname]))
    return tuple(uavs)


def _rules(ck: Checker, value) -> Rules:
    hints = typing.get_type_hints(Rules)
    names = [f.name for f in fields(Rules)]
    ck.object(value, "rules", optional=["base", *names])
    base = RULE_SETS[ck.string(value.get("base", "mfstsp"), "rules.base", tuple(RULE_SETS))]
    kw = asdict(base)
    for name, v in value.items():
        if name == "base":
            continue
        key, hint = f"rules.{name}", hints[name]
        if hint is bool:
            kw[name] = ck.boolean(v, key)
        elif hint is str:
            kw[name] = ck.string(v, key)
        elif typing.get_origin(hint) is typing.Literal:
            kw[name] = ck.string(v, key, typing.get_args(hint))
        else:
            kw[name] = None if v is None else ck.number(v, key)
    return Rules(**kw)
