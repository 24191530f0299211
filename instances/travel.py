"""Travel data computed from node coordinates: truck times and drone legs.

Coordinates are planar (x, y) in m or geographic (lat, lon) in degrees.  All
matrices are returned over the listed nodes 0..c; :func:`with_end_depot`
(from :mod:`instances.mfstsp`) appends the end depot c + 1.
"""

from __future__ import annotations

import numpy as np

from truckdrone.energy.specs import Drone
from truckdrone.instances.mfstsp import haversine_m

METRICS = ("euclidean", "manhattan")


def distance_m(coords: np.ndarray, system: str = "xy", metric: str = "euclidean") -> np.ndarray:
    """Pairwise distances [m] of ``coords`` (n, 2).

    ``system="latlon"`` uses the great-circle distance (Murray & Raj's Earth
    radius) and only the Euclidean metric; ``"xy"`` takes x, y in m.
    """
    coords = np.asarray(coords, dtype=float)
    if system == "latlon":
        if metric != "euclidean":
            raise ValueError("latlon coordinates support only the euclidean (great-circle) metric")
        return haversine_m(coords[:, None, 0], coords[:, None, 1], coords[None, :, 0], coords[None, :, 1])
    dx = coords[:, None, 0] - coords[None, :, 0]
    dy = coords[:, None, 1] - coords[None, :, 1]
    if metric == "manhattan":
        return np.abs(dx) + np.abs(dy)
    return np.hypot(dx, dy)


def truck_times_s(coords: np.ndarray, speed_m_s: float, metric: str, system: str = "xy") -> np.ndarray:
    """Truck travel times [s]: distance under ``metric`` / ``speed_m_s``."""
    return distance_m(coords, system, metric) / float(speed_m_s)


def drone_legs(coords: np.ndarray, drone: Drone, system: str = "xy"):
    """Take-off, cruise, landing times [s] and horizontal distances [m] of every leg i → j.

    Take-off climbs to the cruise altitude at the take-off speed and turns up
    to 180° at the yaw rate (as Murray & Raj, ``specs/mfstsp.md`` §2.2);
    cruise covers the straight-line distance at the cruise speed; landing
    descends at the landing speed.  A leg between two nodes at the same place
    takes no time.
    """
    d = distance_m(coords, system, "euclidean")
    moving = d > 0
    yaw = 0.0 if not np.isfinite(drone.yaw_rate_deg_s) else 180.0 / drone.yaw_rate_deg_s
    takeoff = np.where(moving, drone.cruise_altitude_m / drone.takeoff_speed_m_s + yaw, 0.0)
    landing = np.where(moving, drone.cruise_altitude_m / drone.landing_speed_m_s, 0.0)
    cruise = np.where(moving, d / drone.cruise_speed_m_s, 0.0)
    return takeoff, cruise, landing, d
