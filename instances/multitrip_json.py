"""Our JSON format of multi-trip problems (``docs/formats.md``, section *multi-trip*).

::

    {"format": "truckdrone-multitrip", "version": 1, "name": "example",
     "metric": "euclidean",                        # or "haversine" (points as [lat, lon] in degrees)
     "depot": [0, 0],
     "customers": [{"id": 1, "point": [900, 400], "parcel_kg": 0.8, "service_s": 30,
                    "ready_s": 0, "due_s": 3600}, ...],
     "fleet": [{"name": "small", "count": 3, "preset": "zhang-small", "energy": "rh",
                "model_params": {}, "capacity_kg": 1.5, "max_parcels": 3, "turnaround_s": 120,
                "service_mode": "ground", "battery": {"capacity_j": 450000, "depth_of_discharge": 0.8},
                "drone": {"cruise_speed_m_s": 12}}],
     "horizon_s": 14400, "objective": ["makespan", "energy"]}

``ready_s``/``due_s``/``service_s`` are optional per customer (default 0, none,
0).  In a fleet entry ``preset`` supplies drone, battery and environment;
``drone`` overrides drone fields, ``battery`` replaces the preset's battery
(fields of :class:`energy.specs.Battery`).  ``capacity_kg`` defaults to the
drone's ``max_payload_kg``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.views import problem_of
from truckdrone.energy import Battery, get_model, preset
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import write_text_atomic
from truckdrone.energy.errors import FormatError
from truckdrone.instances.jsoncheck import load_json
from truckdrone.routing.legs import drone_legs, latlon_error
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem

FORMAT = "truckdrone-multitrip"


def _get(obj: dict, key: str, where: str, path, kind=None, default=...):
    if key not in obj:
        if default is ...:
            raise FormatError(path, f"{where}: missing key", field=key)
        return default
    value = obj[key]
    if kind is not None and (not isinstance(value, kind) or isinstance(value, bool)):
        raise FormatError(path, f"{where}: expected {getattr(kind, '__name__', kind)}, got {value!r}", field=key)
    return value


TOP_KEYS = {"format", "version", "name", "metric", "depot", "customers", "fleet", "objective", "horizon_s"}
CUSTOMER_KEYS = {"id", "point", "parcel_kg", "service_s", "ready_s", "due_s"}
FLEET_KEYS = {"name", "count", "preset", "drone", "battery", "capacity_kg", "energy", "model_params", "max_parcels",
              "turnaround_s", "service_mode"}


def _known(obj: dict, allowed: set, where: str, path) -> None:
    """A :class:`FormatError` naming the first key of ``obj`` that the format does not have."""
    unknown = sorted(set(obj) - allowed)
    if unknown:
        raise FormatError(path, f"{where}: unknown key {unknown[0]!r} (allowed: {', '.join(sorted(allowed))})",
                          field=unknown[0])


def _point(value, key: str, path, metric: str) -> list[float]:
    """An ``[x, y]`` in m, or with the haversine metric a ``[lat, lon]`` in degrees on the globe."""
    if not (isinstance(value, list) and len(value) == 2 and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        raise FormatError(path, f"a point is [x, y] (or [lat, lon]), got {value!r}", field=key)
    point = [float(v) for v in value]
    wrong = latlon_error(*point) if metric == "haversine" else None
    if wrong:
        raise FormatError(path, f"{wrong[1]} (a haversine point is [lat, lon] in degrees)", field=key)
    return point


def read_multitrip_json(path) -> MultiTripProblem:
    """Read a multi-trip problem in our JSON format; every error names the file and key."""
    path = Path(path)
    doc = load_json(path)
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise FormatError(path, f"'format' must be {FORMAT!r}", field="format")
    if doc.get("version", 1) != 1:
        raise FormatError(path, f"unsupported version {doc.get('version')!r}", field="version")
    _known(doc, TOP_KEYS, "top level", path)
    metric = _get(doc, "metric", "top level", path, str, "euclidean")
    if metric not in ("euclidean", "haversine"):
        raise FormatError(path, f"must be 'euclidean' or 'haversine', got {metric!r}", field="metric")
    points = [_point(_get(doc, "depot", "top level", path), "depot", path, metric)]
    customers = _get(doc, "customers", "top level", path, list)
    if not customers:
        raise FormatError(path, "no customer", field="customers")
    parcel, service, ready, due, ids = [0.0], [0.0], [0.0], [math.inf], [0]
    for i, c in enumerate(customers):
        where = f"customers[{i}]"
        if not isinstance(c, dict):
            raise FormatError(path, f"{where}: expected an object", field="customers")
        _known(c, CUSTOMER_KEYS, where, path)
        ids.append(_get(c, "id", where, path, int, i + 1))
        points.append(_point(_get(c, "point", where, path), f"{where}.point", path, metric))
        parcel.append(float(_get(c, "parcel_kg", where, path, (int, float))))
        service.append(float(_get(c, "service_s", where, path, (int, float), 0.0)))
        ready.append(float(_get(c, "ready_s", where, path, (int, float), 0.0)))
        due.append(float(_get(c, "due_s", where, path, (int, float), math.inf)))
    if len(set(ids)) != len(ids):
        raise FormatError(path, "customer ids repeat (0 is the depot)", field="id")
    pts = np.asarray(points)
    fleet = []
    entries = _get(doc, "fleet", "top level", path, list)
    if not entries:
        raise FormatError(path, "no drone class", field="fleet")
    for k, e in enumerate(entries):
        where = f"fleet[{k}]"
        if not isinstance(e, dict):
            raise FormatError(path, f"{where}: expected an object", field="fleet")
        _known(e, FLEET_KEYS, where, path)
        try:
            p = preset(_get(e, "preset", where, path, str))
            overrides = _get(e, "drone", where, path, dict, {})
            drone = p.drone.with_(**overrides) if overrides else p.drone
            battery = Battery(**_get(e, "battery", where, path, dict)) if "battery" in e else p.battery
            cap = float(_get(e, "capacity_kg", where, path, (int, float), drone.max_payload_kg))
            if math.isfinite(cap) and cap > drone.max_payload_kg:
                drone = drone.with_(max_payload_kg=cap)
            model = get_model(_get(e, "energy", where, path, str), drone, p.environment,
                              **_get(e, "model_params", where, path, dict, {}))
            tt, ft, lt, d = drone_legs(pts, drone, "latlon" if metric == "haversine" else "xy", yaw_s=0.0)
            fleet.append(DroneClass(name=_get(e, "name", where, path, str, f"class{k}"), model=model, battery=battery,
                                    count=_get(e, "count", where, path, int), takeoff_s=tt, cruise_s=ft, landing_s=lt,
                                    distance_m=d, capacity_kg=cap,
                                    max_parcels=_get(e, "max_parcels", where, path, int, 1_000_000),
                                    turnaround_s=float(_get(e, "turnaround_s", where, path, (int, float), 0.0)),
                                    service_mode=_get(e, "service_mode", where, path, str, "ground")))
        except FormatError:
            raise
        except (InputError, TypeError) as exc:
            raise FormatError(path, f"{where}: {exc}") from None
    objective = _get(doc, "objective", "top level", path, (list, str), ["makespan"])
    try:
        return MultiTripProblem(name=_get(doc, "name", "top level", path, str, path.stem), parcel_kg=np.array(parcel),
                                service_s=np.array(service), fleet=tuple(fleet), ready_s=np.array(ready),
                                due_s=np.array(due), horizon_s=float(_get(doc, "horizon_s", "top level", path, (int, float), math.inf)),
                                objective=tuple(objective) if isinstance(objective, list) else (objective,),
                                coordinates=pts, node_ids=tuple(ids))
    except InputError as exc:
        raise FormatError(path, str(exc)) from None


def write_multitrip_json(problem_doc: dict, path) -> None:
    """Write a problem document (the dict layout above) after checking that it reads back."""
    path = Path(path)
    write_text_atomic(path, json.dumps({"format": FORMAT, "version": 1, **problem_doc}, indent=1, allow_nan=False))
    read_multitrip_json(path)


def read_problem(path) -> Problem:
    """A ``truckdrone-multitrip`` file as a drone-only :class:`Problem`."""
    return problem_of(read_multitrip_json(path))
