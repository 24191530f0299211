"""Murray & Raj (2020) mFSTSP problem folders, vehicle files and solution files.

Formats and travel times: ``docs/formats.md`` §"Murray & Raj folders"; rules:
``docs/rules.md``; endurance models: ``docs/energy-models.md``.  A problem folder holds ``tbl_locations.csv`` and
``tbl_truck_travel_data_PG.csv``; the vehicle files ``tbl_vehicles_10x.csv``
live in the folder's parent (``Problems/``) or next to it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from truckdrone.energy import Battery, Drone, Environment, get_model
from truckdrone.energy.errors import InputError
from truckdrone.energy.specs import LB_TO_KG
from truckdrone.instances.csvrows import rows
from truckdrone.energy.errors import FormatError
from truckdrone.instances.fields import parse_number, require_file
from truckdrone.routing.legs import haversine_m, latlon_error, with_end_depot
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav

"""Earth radius of Murray & Raj's code [m] (``docs/formats.md`` §"Drone leg times")."""

MILE_M = 1609.34
"""One mile in their code [m] (``docs/energy-models.md`` §"Limit models")."""

ETYPES = {1: "mfstsp-nonlinear", 2: "mfstsp-linear", 3: "fixed-time", 4: "unlimited", 5: "fixed-range"}
"""Murray & Raj's ``Etype`` numbers and our model names."""

FIXED_TIME_S = {457503: 350.0, 904033: 700.0, 291094: 700.0, 562990: 1400.0}
"""Etype 3: endurance chosen by the integer part of the battery energy (``docs/energy-models.md`` §"Limit models")."""

LOCATION_FIELDS = ["nodeID", "nodeType", "latDeg", "lonDeg", "altMeters", "parcelWtLbs"]
TRUCK_FIELDS = ["from location i", "to location j", "time [sec]", "distance [meters]"]
VEHICLE_FIELDS = ["vehicleID", "vehicleType", "takeoffSpeed", "cruiseSpeed", "landingSpeed", "yawRateDeg",
                  "cruiseAlt", "capacity", "launchTime", "recoveryTime", "serviceTime", "batteryPower", "range"]


@dataclass(frozen=True)
class Locations:
    """Contents of ``tbl_locations.csv`` (node 0 is the depot)."""

    lat_deg: np.ndarray
    lon_deg: np.ndarray
    alt_m: np.ndarray
    parcel_lb: np.ndarray


@dataclass(frozen=True)
class UavRow:
    """One UAV row of a vehicle file (SI units)."""

    vehicle_id: int
    takeoff_speed_m_s: float
    cruise_speed_m_s: float
    landing_speed_m_s: float
    yaw_rate_deg_s: float
    cruise_alt_m: float
    capacity_lb: float
    launch_time_s: float
    recovery_time_s: float
    service_time_s: float
    battery_j: float
    range_class: str


@dataclass(frozen=True)
class VehicleFile:
    """A ``tbl_vehicles_<ID>.csv``: the truck's service time and the UAV rows."""

    path: Path
    truck_service_s: float
    uavs: tuple[UavRow, ...]


def read_locations(path: Path) -> Locations:
    """Read ``tbl_locations.csv`` (``docs/formats.md`` §"tbl_locations.csv")."""
    path = require_file(Path(path), "tbl_locations.csv")
    ids, lat, lon, alt, wt = [], [], [], [], []
    depot_seen = False
    for line, f in rows(path):
        if len(f) < 6:
            raise FormatError(path, f"expected at least 6 fields ({', '.join(LOCATION_FIELDS)}), got {len(f)}", line)
        if len(f) > 10:
            raise FormatError(path, f"expected at most 10 fields, got {len(f)}", line)
        node = parse_number(path, line, "nodeID", f[0], int)
        ntype = parse_number(path, line, "nodeType", f[1], int)
        if ntype not in (0, 1):
            raise FormatError(path, f"nodeType must be 0 (depot) or 1 (customer), got {ntype}", line, "nodeType")
        if node != len(ids):
            if node in ids:
                raise FormatError(path, f"duplicate node id {node}", line, "nodeID")
            raise FormatError(path, f"node ids must be 0, 1, 2, … in order; expected {len(ids)}, got {node}", line, "nodeID")
        if node == 0 and ntype != 0:
            raise FormatError(path, f"no depot: node 0 must have nodeType 0 (the depot), got {ntype}", line, "nodeType")
        if node != 0 and ntype == 0:
            raise FormatError(path, f"node {node} has nodeType 0, but only node 0 is the depot", line, "nodeType")
        depot_seen |= ntype == 0
        la = parse_number(path, line, "latDeg", f[2])
        lo = parse_number(path, line, "lonDeg", f[3])
        wrong = latlon_error(la, lo)
        if wrong:
            raise FormatError(path, wrong[1], line, ("latDeg", "lonDeg")[wrong[0]])
        al = parse_number(path, line, "altMeters", f[4])
        w = parse_number(path, line, "parcelWtLbs", f[5])
        if ntype == 1 and w < 0:
            raise FormatError(path, f"customer {node} has a negative parcel weight {w} lb", line, "parcelWtLbs")
        ids.append(node)
        lat.append(la)
        lon.append(lo)
        alt.append(al)
        wt.append(max(w, 0.0) if ntype == 1 else 0.0)
    if not depot_seen:
        raise FormatError(path, "no depot (a row with nodeID 0, nodeType 0)")
    if len(ids) < 2:
        raise FormatError(path, "no customer")
    return Locations(np.array(lat), np.array(lon), np.array(alt), np.array(wt))


def read_truck_times(path: Path, n_nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Read ``tbl_truck_travel_data_PG.csv`` into (n, n) matrices of times [s] and distances [m].

    ``docs/formats.md`` §"tbl_truck_travel_data_PG.csv".
    """
    path = require_file(Path(path), "tbl_truck_travel_data_PG.csv")
    tau = np.full((n_nodes, n_nodes), np.nan)
    dist = np.zeros((n_nodes, n_nodes))
    first_line: dict[tuple[int, int], int] = {}
    for line, f in rows(path):
        if len(f) != 4:
            raise FormatError(path, f"expected 4 fields ({', '.join(TRUCK_FIELDS)}), got {len(f)}", line)
        i = parse_number(path, line, TRUCK_FIELDS[0], f[0], int)
        j = parse_number(path, line, TRUCK_FIELDS[1], f[1], int)
        for name, node in ((TRUCK_FIELDS[0], i), (TRUCK_FIELDS[1], j)):
            if not 0 <= node < n_nodes:
                raise FormatError(path, f"node {node} is not in tbl_locations.csv (0..{n_nodes - 1})", line, name)
        if (i, j) in first_line:
            raise FormatError(path, f"second row for the leg {i} → {j} (the first is line {first_line[i, j]})",
                              line, TRUCK_FIELDS[0])
        first_line[i, j] = line
        t = parse_number(path, line, TRUCK_FIELDS[2], f[2])
        if t < 0:
            raise FormatError(path, f"negative travel time {t}", line, TRUCK_FIELDS[2])
        tau[i, j] = t
        dist[i, j] = parse_number(path, line, TRUCK_FIELDS[3], f[3])
        if dist[i, j] < 0:
            raise FormatError(path, f"negative distance {dist[i, j]}", line, TRUCK_FIELDS[3])
    np.fill_diagonal(tau, np.where(np.isnan(np.diag(tau)), 0.0, np.diag(tau)))
    if np.isnan(tau).any():
        i, j = map(int, np.argwhere(np.isnan(tau))[0])
        raise FormatError(path, f"no travel time from {i} to {j}")
    return tau, dist


def read_vehicles(path: Path) -> VehicleFile:
    """Read a ``tbl_vehicles_<ID>.csv`` (``docs/formats.md`` §"Vehicle files"); speeds in m/s, capacity in lb."""
    path = require_file(Path(path), "vehicle file")
    truck_service = None
    uavs = []
    seen: dict[int, int] = {}
    first_uav: tuple[int, int, dict] | None = None
    for line, f in rows(path):
        if len(f) != 13:
            raise FormatError(path, f"expected 13 fields ({', '.join(VEHICLE_FIELDS)}), got {len(f)}", line)
        vid = parse_number(path, line, "vehicleID", f[0], int)
        if vid in seen:
            raise FormatError(path, f"duplicate vehicleID {vid} (first on line {seen[vid]})", line, "vehicleID")
        seen[vid] = line
        vtype = parse_number(path, line, "vehicleType", f[1], int)
        if vtype == 1:
            for k, name in enumerate(VEHICLE_FIELDS[2:12], start=2):   # unused but numbers (-1: none)
                parse_number(path, line, name, f[k])
            truck_service = parse_number(path, line, "serviceTime", f[10])
            if truck_service < 0:
                raise FormatError(path, "negative serviceTime", line, "serviceTime")
            continue
        if vtype != 2:
            raise FormatError(path, f"vehicleType must be 1 (truck) or 2 (UAV), got {vtype}", line, "vehicleType")
        values = {}
        for k, name in enumerate(VEHICLE_FIELDS[2:12], start=2):
            values[name] = parse_number(path, line, name, f[k])
            if values[name] < 0 or (name in ("takeoffSpeed", "cruiseSpeed", "landingSpeed", "yawRateDeg") and values[name] == 0):
                raise FormatError(path, f"{name} must be positive, got {values[name]}", line, name)
        values["range"] = f[12].lower()
        if first_uav is None:
            first_uav = line, vid, values
        else:
            _same_as_first_uav(path, line, vid, values, first_uav)
        uavs.append(UavRow(vid, values["takeoffSpeed"], values["cruiseSpeed"], values["landingSpeed"],
                           values["yawRateDeg"], values["cruiseAlt"], values["capacity"], values["launchTime"],
                           values["recoveryTime"], values["serviceTime"], values["batteryPower"], values["range"]))
    if truck_service is None:
        raise FormatError(path, "no truck row (vehicleType 1)")
    if not uavs:
        raise FormatError(path, "no UAV row (vehicleType 2)")
    return VehicleFile(Path(path), truck_service, tuple(uavs))


def _same_as_first_uav(path: Path, line: int, vid: int, values: dict, first: tuple[int, int, dict]) -> None:
    """A :class:`FormatError` at the first field where a UAV row differs from the file's first UAV row.

    A problem gives every UAV of a vehicle file the first row's drone, so rows
    that differ would be read as something they do not say.
    """
    first_line, first_id, first_values = first
    for name in VEHICLE_FIELDS[2:]:
        if values[name] != first_values[name]:
            show = repr if name == "range" else str
            raise FormatError(path, f"UAV {vid} has {name} {show(values[name])} but the first UAV row (line "
                                    f"{first_line}, UAV {first_id}) has {show(first_values[name])}; every UAV "
                                    f"row of a vehicle file must be alike", line, name)


def uav_legs(loc: Locations, uav: UavRow) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Take-off, cruise, landing times [s] and distances [m] of every leg (``docs/formats.md`` §"Drone leg times").

    Take-off includes a worst-case 180° yaw; legs shorter than 1 m take no time.
    """
    lat, lon, alt = loc.lat_deg, loc.lon_deg, loc.alt_m
    d = haversine_m(lat[:, None], lon[:, None], lat[None, :], lon[None, :])
    tt = np.abs(uav.cruise_alt_m - alt)[:, None] / uav.takeoff_speed_m_s + 180.0 / uav.yaw_rate_deg_s
    lt = np.abs(uav.cruise_alt_m - alt)[None, :] / uav.landing_speed_m_s
    ft = d / uav.cruise_speed_m_s
    moving = d > 1.0
    shape = d.shape
    return (np.where(moving, np.broadcast_to(tt, shape), 0.0), np.where(moving, ft, 0.0),
            np.where(moving, np.broadcast_to(lt, shape), 0.0), np.where(moving, d, 0.0))


def uav_drone(uav: UavRow, name: str) -> Drone:
    """The drone spec of a UAV row: 1.5-kg airframe (``docs/energy-models.md``), speeds and altitude from the file."""
    return Drone(name=name, body_mass_kg=1.5, battery_mass_kg=0.0, payload_kg=0.0,
                 max_payload_kg=uav.capacity_lb * LB_TO_KG, takeoff_speed_m_s=uav.takeoff_speed_m_s,
                 cruise_speed_m_s=uav.cruise_speed_m_s, landing_speed_m_s=uav.landing_speed_m_s,
                 cruise_altitude_m=uav.cruise_alt_m, yaw_rate_deg_s=uav.yaw_rate_deg_s)


def energy_model_for(name: str, drone: Drone, uav: UavRow):
    """Model ``name`` for a vehicle-file UAV, with Murray & Raj's limits for the limit models."""
    env = Environment(gravity_m_s2=9.8)
    if name == "fixed-time":
        key = int(uav.battery_j)
        if key not in FIXED_TIME_S:
            raise InputError(f"fixed-time: no endurance is defined for batteryPower {uav.battery_j} J "
                             f"(Murray & Raj define {sorted(FIXED_TIME_S)})")
        return get_model(name, drone, env, endurance_s=FIXED_TIME_S[key])
    if name == "fixed-range":
        miles = {"low": 6.0, "high": 12.0}.get(uav.range_class)
        if miles is None:
            raise InputError(f"fixed-range: range class {uav.range_class!r} of the vehicle file is neither low nor high")
        return get_model(name, drone, env, range_m=miles * MILE_M)
    return get_model(name, drone, env)


def find_vehicle_file(folder: Path, vehicles) -> Path:
    """Resolve ``vehicles`` (101–104 or a path) next to or above a problem folder."""
    if isinstance(vehicles, (str, Path)) and not str(vehicles).isdigit():
        return Path(vehicles)
    name = f"tbl_vehicles_{int(vehicles)}.csv"
    for cand in (folder / name, folder.parent / name):
        if cand.is_file():
            return cand
    raise FormatError(folder / name, f"vehicle file {name} not found in {folder} or {folder.parent}")


def read_problem(folder, vehicles=101, n_uavs: int = 1, energy: str = "mfstsp-nonlinear",
                 require_truck_at_depot: bool = True, require_driver: bool = True,
                 battery=None) -> Problem:
    """Read a Murray & Raj problem folder as a :class:`Problem`.

    Parameters
    ----------
    folder : str or Path
        Folder with ``tbl_locations.csv`` and ``tbl_truck_travel_data_PG.csv``.
    vehicles : int or path
        Vehicle file id (101–104, looked up in the folder and its parent) or a path.
    n_uavs : int
        Number of UAVs: the first ``n_uavs`` UAV rows (ids 2…), at most as many as the file has.
    energy : str
        Energy model name (Murray & Raj's Etype 1–5 are ``mfstsp-nonlinear``,
        ``mfstsp-linear``, ``fixed-time``, ``unlimited``, ``fixed-range``); any
        other model of the registry is built for the same drone.
    require_truck_at_depot, require_driver : bool
        Murray & Raj's rule flags (both True in their archive).
    battery : BatteryModel, optional
        Replaces the ideal battery of ``batteryPower`` J.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise FormatError(folder, "not a problem folder")
    loc = read_locations(folder / "tbl_locations.csv")
    n = len(loc.lat_deg)
    tau, road_m = (with_end_depot(m) for m in read_truck_times(folder / "tbl_truck_travel_data_PG.csv", n))
    vf = read_vehicles(find_vehicle_file(folder, vehicles))
    if not isinstance(n_uavs, int) or n_uavs < 1:
        raise InputError(f"number of UAVs must be a positive integer, got {n_uavs!r}")
    if n_uavs > len(vf.uavs):
        raise FormatError(vf.path, f"{n_uavs} UAVs requested but the file has {len(vf.uavs)} UAV rows (vehicleType 2)")
    rows_used = vf.uavs[: n_uavs]
    first = rows_used[0]
    tt, ft, lt, d = (with_end_depot(m) for m in uav_legs(loc, first))
    drone = uav_drone(first, f"uav-{vf.path.stem.rsplit('_', 1)[-1]}")
    model = energy_model_for(energy, drone, first)
    dtype = DroneType(name=vf.path.stem.rsplit("_", 1)[-1], model=model,
                      battery=battery if battery is not None else Battery(capacity_j=first.battery_j),
                      capacity_kg=first.capacity_lb * LB_TO_KG, launch_time_s=first.launch_time_s,
                      recovery_time_s=first.recovery_time_s, service_time_s=first.service_time_s,
                      takeoff_s=tt, cruise_s=ft, landing_s=lt, distance_m=d)
    parcel_lb = np.append(loc.parcel_lb, 0.0)
    service = np.full(n + 1, vf.truck_service_s)
    service[0] = service[n] = 0.0
    eligible = np.ones(n + 1, dtype=bool)
    eligible[0] = eligible[n] = False
    coords = np.column_stack([np.append(loc.lat_deg, loc.lat_deg[0]), np.append(loc.lon_deg, loc.lon_deg[0])])
    rules = Rules(name="mfstsp", require_truck_at_depot=require_truck_at_depot, require_driver=require_driver)
    return Problem(name=folder.name, truck_time_s=tau, parcel_kg=parcel_lb * LB_TO_KG, truck_service_s=service,
                   drone_eligible=eligible, uavs=tuple(Uav(r.vehicle_id, dtype) for r in rows_used),
                   rules=rules, coordinates=coords, coordinate_system="latlon", truck_distance_m=road_m)


def is_problem_folder(path: Path) -> bool:
    """Whether ``path`` looks like a Murray & Raj problem folder."""
    return Path(path).is_dir() and (Path(path) / "tbl_locations.csv").is_file()


def fmt_hms(seconds: float) -> str:
    """H:MM:SS as in the solution files."""
    s = int(round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


