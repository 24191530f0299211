"""Random multi-trip instances for tests and studies."""

from __future__ import annotations

import math

import numpy as np

from truckdrone.energy import get_model, preset
from truckdrone.routing.legs import drone_legs
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem


def generate(n_customers: int, n_drones: int = 2, seed: int = 0, energy: str = "rh", drone_preset: str = "zhang-small",
             side_m: float = 3000.0, parcel_kg: tuple[float, float] = (0.1, 1.0), service_s: float = 30.0,
             capacity_kg: float | None = None, max_parcels: int = 4, turnaround_s: float = 60.0,
             time_windows: bool = False, window_s: float = 1800.0, horizon_s: float = math.inf,
             objective: tuple[str, ...] = ("makespan",), model_params: dict | None = None) -> MultiTripProblem:
    """A depot at the centre of a square, customers uniform in it, identical drones of a preset.

    Parameters
    ----------
    n_customers, n_drones : int
    seed : int
        Seed of the random generator (same seed, same instance).
    energy : str
        Energy model name (:func:`energy.get_model`).
    drone_preset : str
        Drone and battery preset (:func:`energy.preset`).
    side_m : float
        Side of the square [m].
    parcel_kg : (float, float)
        Parcel masses are uniform in this range [kg].
    service_s : float
        Service time at each customer [s].
    capacity_kg : float, optional
        Payload capacity of a trip [kg]; default the preset's nominal payload × 2.
    max_parcels : int
    turnaround_s : float
    time_windows : bool
        Give each customer a window of ``window_s`` with a ready time uniform in [0, 3600] s.
    window_s, horizon_s : float
    objective : tuple of str
    model_params : dict, optional
        Extra parameters of the energy model.
    """
    rng = np.random.default_rng(seed)
    p = preset(drone_preset)
    points = np.vstack([[side_m / 2, side_m / 2], rng.uniform(0.0, side_m, size=(n_customers, 2))])
    parcels = np.r_[0.0, rng.uniform(*parcel_kg, size=n_customers).round(3)]
    cap = capacity_kg if capacity_kg is not None else max(2.0 * p.drone.payload_kg, parcel_kg[1])
    drone = p.drone.with_(max_payload_kg=max(cap, p.drone.payload_kg))
    model = get_model(energy, drone, p.environment, **(model_params or {}))
    tt, ft, lt, d = drone_legs(points, drone, yaw_s=0.0)
    ready = due = None
    if time_windows:
        ready = np.r_[0.0, rng.uniform(0.0, 3600.0, size=n_customers).round(0)]
        due = ready + window_s
    cls = DroneClass(name=drone_preset, model=model, battery=p.battery, count=n_drones, takeoff_s=tt, cruise_s=ft,
                     landing_s=lt, distance_m=d, capacity_kg=cap, max_parcels=max_parcels, turnaround_s=turnaround_s)
    return MultiTripProblem(name=f"gen-{n_customers}-{n_drones}-{seed}", parcel_kg=parcels,
                            service_s=np.r_[0.0, np.full(n_customers, service_s)], fleet=(cls,), ready_s=ready,
                            due_s=due, horizon_s=horizon_s, objective=objective, coordinates=points,
                            info={"energy": energy, "drone": drone_preset})
