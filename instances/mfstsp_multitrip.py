"""Murray & Raj (2020) problem folders read as drone-only multi-trip problems.

The truck is left out: the UAVs of the vehicle file fly multi-parcel trips
from the depot.  Every leg uses the times of ``docs/formats.md`` §"Drone leg times"
(take-off with the worst-case 180° yaw, cruise, landing; haversine distance
with their Earth radius) and the segment powers of ``docs/energy-models.md`` (or the chosen
model) with the payload then on board; the service time of the vehicle file
(60 s) is spent on the ground at no energy; the battery is the full
``batteryPower``; the capacity (5 lb) holds for a whole trip.  Customers over
the capacity or beyond any energy-feasible round trip are reported unserved
by the solvers.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.views import problem_of
from truckdrone.energy import Battery
from truckdrone.energy.specs import LB_TO_KG
from truckdrone.energy.errors import FormatError
from truckdrone.instances.mfstsp import (energy_model_for, find_vehicle_file, read_locations, read_vehicles, uav_drone,
                              uav_legs)
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem


def read_mfstsp_multitrip(folder, vehicles=101, n_drones: int | None = None, energy: str = "mfstsp-nonlinear",
                          turnaround_s: float = 0.0, objective: tuple[str, ...] = ("makespan",),
                          battery=None) -> MultiTripProblem:
    """Read a Murray & Raj problem folder as a drone-only multi-trip problem.

    Parameters
    ----------
    folder : str or Path
        Folder with ``tbl_locations.csv``.
    vehicles : int or path
        Vehicle file (101–104 or a path).
    n_drones : int, optional
        Drones (default: every UAV row of the vehicle file).
    energy : str
        Energy model (default Murray & Raj's nonlinear model, Etype 1).
    turnaround_s : float
        Battery swap time between trips [s] (Murray & Raj define none).
    objective : tuple of str
    battery : BatteryModel, optional
        Replaces the ideal battery of ``batteryPower`` J.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise FormatError(folder, "not a problem folder")
    loc = read_locations(folder / "tbl_locations.csv")
    vf = read_vehicles(find_vehicle_file(folder, vehicles))
    uav = vf.uavs[0]
    count = len(vf.uavs) if n_drones is None else n_drones
    if not isinstance(count, int) or count < 1:
        raise FormatError(vf.path, f"number of drones must be a positive integer, got {count!r}")
    tt, ft, lt, d = uav_legs(loc, uav)
    drone = uav_drone(uav, f"uav-{vf.path.stem.rsplit('_', 1)[-1]}")
    model = energy_model_for(energy, drone, uav)
    n = loc.lat_deg.size
    cls = DroneClass(name=drone.name, model=model, battery=battery if battery is not None else Battery(capacity_j=uav.battery_j),
                     count=count, takeoff_s=tt, cruise_s=ft, landing_s=lt, distance_m=d,
                     capacity_kg=uav.capacity_lb * LB_TO_KG, turnaround_s=turnaround_s)
    service = np.full(n, uav.service_time_s)
    return MultiTripProblem(name=folder.name, parcel_kg=loc.parcel_lb * LB_TO_KG, service_s=service, fleet=(cls,),
                            objective=objective, coordinates=np.column_stack([loc.lat_deg, loc.lon_deg]),
                            info={"source": "Murray & Raj (2020), drone-only", "energy": energy,
                                  "vehicles": vf.path.name})


def read_problem(folder, vehicles=101, n_drones: int | None = None, energy: str = "mfstsp-nonlinear",
                 turnaround_s: float = 0.0) -> Problem:
    """A Murray & Raj problem folder as a drone-only :class:`Problem` (see :func:`read_mfstsp_multitrip`)."""
    return problem_of(read_mfstsp_multitrip(folder, vehicles, n_drones=n_drones, energy=energy,
                                            turnaround_s=turnaround_s))
