"""Seeded random truck-and-drone problems.

Customers lie uniformly in a square area or in Gaussian clusters; the depot
is at the centre or in a corner.  Parcels weigh between ``min_parcel_kg`` and
the drone's capacity, except a share of truck-only parcels heavier than any
drone carries.  The truck drives at a constant speed under the Manhattan or
Euclidean metric; drone legs come from the coordinates (:func:`instances.travel.drone_legs`),
so a generated problem written with :func:`instances.json_format.write_problem`
stores only coordinates, speeds and the drone spec.  The same arguments and
seed give the same problem.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from truckdrone.energy import preset
from truckdrone.energy.errors import InputError
from truckdrone.instances.model_spec import make_model
from truckdrone.routing.legs import with_end_depot
from truckdrone.routing.legs import distance_m, drone_legs, truck_times_s
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav


def generate(n_customers: int, seed: int = 0, layout: Literal["uniform", "clustered"] = "uniform",
             depot: Literal["central", "corner"] = "central", area_m: float = 10_000.0, n_clusters: int = 3,
             cluster_sd_m: float | None = None, heavy_share: float = 0.1, min_parcel_kg: float = 0.1,
             n_drones: int = 1, drone: str = "matternet-m2", energy: str = "mfstsp-nonlinear",
             energy_params: dict | None = None, truck_speed_m_s: float = 10.0,
             metric: Literal["manhattan", "euclidean"] = "manhattan", truck_service_s: float = 30.0,
             launch_time_s: float = 60.0, recovery_time_s: float = 30.0, drone_service_time_s: float = 60.0,
             rules: Rules | None = None, name: str | None = None) -> Problem:
    """A random problem.

    Parameters
    ----------
    n_customers : int
        Number of customers c ≥ 1.
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    layout : {"uniform", "clustered"}
        Customers uniform in the square [0, area_m]², or normal around
        ``n_clusters`` uniform centres (standard deviation ``cluster_sd_m``,
        default area_m / 10), clipped to the square.
    depot : {"central", "corner"}
        Depot at (area_m/2, area_m/2) or at (0, 0).
    area_m : float
        Side of the square [m].
    heavy_share : float
        Share of customers (rounded to a whole number) whose parcel is heavier
        than the drone's capacity: between 1.05 and 3 times it.
    min_parcel_kg : float
        Lightest parcel [kg]; the others are uniform up to the capacity.
    n_drones : int
        Drones of the one type, ids 1..n_drones.
    drone : str
        Drone preset (``energy.preset_names()``); it must have a finite capacity.
    energy, energy_params
        Energy model name of the registry and its parameters.
    truck_speed_m_s : float
        Truck speed [m/s] under ``metric``.
    truck_service_s, launch_time_s, recovery_time_s, drone_service_time_s : float
        σ, s_L, s_R and σ' [s].
    rules : Rules, optional
        Default: Murray & Raj's mFSTSP rules.
    name : str, optional
        Default ``"<layout>-<depot>-c<n>-s<seed>"``.

    Coordinates are rounded to 0.1 m and masses to 1 g so that the problem
    reads well when written.
    """
    if not (isinstance(n_customers, int) and n_customers >= 1):
        raise InputError(f"n_customers: must be a positive integer, got {n_customers!r}")
    if not (isinstance(n_drones, int) and n_drones >= 1):
        raise InputError(f"n_drones: must be a positive integer, got {n_drones!r}")
    if layout not in ("uniform", "clustered"):
        raise InputError(f"layout: must be 'uniform' or 'clustered', got {layout!r}")
    if depot not in ("central", "corner"):
        raise InputError(f"depot: must be 'central' or 'corner', got {depot!r}")
    if not 0.0 <= heavy_share <= 1.0:
        raise InputError(f"heavy_share: must lie in [0, 1], got {heavy_share!r}")
    if not area_m > 0:
        raise InputError(f"area_m: must be positive, got {area_m!r}")
    p = preset(drone)
    capacity = p.drone.max_payload_kg
    if not math.isfinite(capacity):
        raise InputError(f"drone: preset {drone!r} has no finite capacity (max_payload_kg) to set parcel weights")
    if not 0 < min_parcel_kg <= capacity:
        raise InputError(f"min_parcel_kg: must lie in (0, {capacity:g}] kg, got {min_parcel_kg!r}")
    rng = np.random.default_rng(seed)
    if layout == "uniform":
        xy = rng.uniform(0.0, area_m, size=(n_customers, 2))
    else:
        if not (isinstance(n_clusters, int) and n_clusters >= 1):
            raise InputError(f"n_clusters: must be a positive integer, got {n_clusters!r}")
        sd = area_m / 10.0 if cluster_sd_m is None else float(cluster_sd_m)
        centres = rng.uniform(0.1 * area_m, 0.9 * area_m, size=(n_clusters, 2))
        which = rng.integers(0, n_clusters, size=n_customers)
        xy = np.clip(centres[which] + rng.normal(0.0, sd, size=(n_customers, 2)), 0.0, area_m)
    origin = np.array([[area_m / 2, area_m / 2]]) if depot == "central" else np.zeros((1, 2))
    coords = np.round(np.vstack([origin, xy]), 1)
    parcel = rng.uniform(min_parcel_kg, capacity, size=n_customers)
    n_heavy = int(round(heavy_share * n_customers))
    heavy = rng.choice(n_customers, size=n_heavy, replace=False)
    parcel[heavy] = rng.uniform(1.05 * capacity, 3.0 * capacity, size=n_heavy)
    parcel = np.round(parcel, 3)
    parcel[heavy] = np.maximum(parcel[heavy], np.nextafter(capacity, math.inf))
    n = n_customers + 2
    model = make_model(energy, p.drone, p.environment, energy_params)
    legs = [with_end_depot(m) for m in drone_legs(coords, p.drone)]
    dtype = DroneType(name=drone, model=model, battery=p.battery, capacity_kg=capacity,
                      launch_time_s=float(launch_time_s), recovery_time_s=float(recovery_time_s),
                      service_time_s=float(drone_service_time_s), takeoff_s=legs[0], cruise_s=legs[1],
                      landing_s=legs[2], distance_m=legs[3])
    service = np.full(n, float(truck_service_s))
    service[0] = service[-1] = 0.0
    eligible = np.ones(n, dtype=bool)
    eligible[0] = eligible[-1] = False
    return Problem(name=name or f"{layout}-{depot}-c{n_customers}-s{seed}",
                   truck_time_s=with_end_depot(truck_times_s(coords, truck_speed_m_s, metric)),
                   parcel_kg=np.append(np.append(0.0, parcel), 0.0), truck_service_s=service,
                   drone_eligible=eligible, uavs=tuple(Uav(k, dtype) for k in range(1, n_drones + 1)),
                   rules=rules or Rules(), coordinates=np.vstack([coords, coords[:1]]), coordinate_system="xy",
                   truck_distance_m=with_end_depot(distance_m(coords, "xy", metric)))
