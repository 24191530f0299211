"""Writing problems as ``truckdrone-problem`` JSON documents (schema: ``docs/formats.md``).

The compact forms (truck speed and metric, ``"coordinates"`` drone travel, a
preset name, matrices over 0..c) are used only where reading them back
reproduces the problem bit for bit.
"""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path

import numpy as np

from truckdrone.energy import Battery, Environment, preset, preset_names
from truckdrone.energy.errors import InputError
from truckdrone.instances.jsoncheck import to_json_value, write_json
from truckdrone.routing.legs import with_end_depot
from truckdrone.instances.model_spec import model_spec
from truckdrone.routing.legs import METRICS, distance_m, drone_legs, truck_times_s
from truckdrone.routing.problem import DroneType, Problem

PROBLEM_FORMAT = "truckdrone-problem"
VERSION = 1
TRAVEL_KEYS = ("takeoff_s", "cruise_s", "landing_s", "distance_m")


def asdict(obj) -> dict:
    """Fields of a dataclass, not recursing."""
    return {f.name: getattr(obj, f.name) for f in fields(obj)}


def write_problem(path, problem: Problem, description: str | None = None) -> Path:
    """Write ``problem`` as a ``truckdrone-problem`` file (atomically)."""
    return write_json(path, problem_to_dict(problem, description))


def problem_to_dict(problem: Problem, description: str | None = None) -> dict:
    """The ``truckdrone-problem`` document of ``problem``."""
    c1 = problem.end_depot
    system = problem.coordinate_system
    coords = None
    if problem.coordinates is not None:
        coords = np.asarray(problem.coordinates, dtype=float)
        if not np.array_equal(coords[c1], coords[0]):
            raise InputError(f"problem {problem.name}: the end depot must lie at the depot to be written")
        coords = coords[:c1]
    doc = {"format": PROBLEM_FORMAT, "version": VERSION, "name": problem.name}
    if description:
        doc["description"] = description
    doc["coordinates"] = system
    cx, cy = ("x", "y") if system == "xy" else ("lat", "lon")
    nodes = []
    for i in range(c1):
        node = {"id": i}
        if coords is not None:
            node[cx], node[cy] = float(coords[i, 0]), float(coords[i, 1])
        if i > 0:
            node["parcel_kg"] = float(problem.parcel_kg[i])
            node["service_s"] = float(problem.truck_service_s[i])
            node["drone_eligible"] = bool(problem.drone_eligible[i])
        nodes.append(node)
    doc["nodes"] = nodes
    doc["truck"] = _truck_doc(problem.truck_time_s, problem.truck_distance_m, coords, system)
    types: dict[int, dict] = {}
    names: set[str] = set()
    drones = []
    for u in problem.uavs:
        if id(u.type) not in types:
            name = u.type.name
            while name in names:
                name += "'"
            names.add(name)
            types[id(u.type)] = _type_doc(u.type, name, coords, system)
        drones.append({"id": u.id, "type": types[id(u.type)]["name"]})
    doc["drone_types"] = list(types.values())
    doc["drones"] = drones
    doc["rules"] = to_json_value(asdict(problem.rules))
    return doc


def _compact(m: np.ndarray) -> np.ndarray:
    """The matrix over 0..c when row and column c + 1 repeat the depot's."""
    inner = m[:-1, :-1]
    return inner if np.array_equal(with_end_depot(inner), m) else m


def _truck_doc(tau: np.ndarray, road, coords, system: str) -> dict:
    if coords is not None and road is not None:
        for metric in METRICS if system == "xy" else ("euclidean",):
            d = distance_m(coords, system, metric)
            if not np.array_equal(with_end_depot(d), road):
                continue
            t = tau[:-1, :-1]
            legs = np.argwhere((d > 0) & (t > 0))
            if not len(legs):
                continue
            i, j = legs[0]
            raw = float(d[i, j] / t[i, j])
            for speed in (raw, float(f"{raw:.9g}")):
                if np.array_equal(with_end_depot(truck_times_s(coords, speed, metric, system)), tau):
                    return {"speed_m_s": speed, "metric": metric}
    doc = {"time_s": to_json_value(_compact(tau))}
    if road is not None:
        doc["distance_m"] = to_json_value(_compact(road))
    return doc


def _type_doc(t: DroneType, name: str, coords, system: str) -> dict:
    model = t.model
    drone, env = model.drone, model.environment
    doc: dict = {"name": name}
    match = next((preset(p) for p in preset_names() if preset(p).drone == drone), None)
    if match is not None:
        doc["preset"] = match.name
    else:
        doc["drone"] = to_json_value(asdict(drone))
    if match is None or t.battery != match.battery:
        if t.battery is not None and not isinstance(t.battery, Battery):
            raise InputError(f"drone type {t.name}: a {type(t.battery).__name__} battery cannot be written "
                             "(only energy.Battery)")
        doc["battery"] = None if t.battery is None else to_json_value(
            {k: v for k, v in asdict(t.battery).items() if v is not None})
    if match is None and env != Environment() or match is not None and env != match.environment:
        doc["environment"] = to_json_value(asdict(env))
    mname, params = model_spec(model)
    doc["energy_model"] = {"name": mname, "params": to_json_value(params)}
    doc["capacity_kg"] = to_json_value(float(t.capacity_kg))
    doc["launch_time_s"] = float(t.launch_time_s)
    doc["recovery_time_s"] = float(t.recovery_time_s)
    doc["service_time_s"] = float(t.service_time_s)
    if t.speeds is not None:
        doc["speeds"] = {"min_m_s": t.speeds.min_m_s, "max_m_s": t.speeds.max_m_s, "policy": t.speeds.policy}
    legs = (t.takeoff_s, t.cruise_s, t.landing_s, t.distance_m)
    if coords is not None:
        computed = [with_end_depot(m) for m in drone_legs(coords, drone, system)]
        if all(np.array_equal(a, b) for a, b in zip(computed, legs)):
            doc["travel"] = "coordinates"
            return doc
    doc["travel"] = {k: to_json_value(_compact(m)) for k, m in zip(TRAVEL_KEYS, legs)}
    return doc
