"""Travel data computed from node coordinates: distances, truck times and drone legs.

Coordinates are planar (x, y) in m or geographic (lat, lon) in degrees.  All
matrices are returned over the listed nodes 0..c; :func:`with_end_depot`
appends the end depot c + 1.  Every reader, generator and the problem builder
compute their legs here.
"""

from __future__ import annotations

import numpy as np

from truckdrone.energy.specs import Drone

METRICS = ("euclidean", "manhattan")

EARTH_RADIUS_M = 6_378_100.0
"""Earth radius of the great-circle distance [m] (Murray & Raj's value)."""


def latlon_error(lat_deg: float, lon_deg: float) -> tuple[int, str] | None:
    """``(0, message)`` for a latitude outside [-90, 90], ``(1, message)`` for a longitude outside
    [-180, 180] (degrees), None for a position on the globe; every reader of lat/lon checks here."""
    if not -90.0 <= lat_deg <= 90.0:
        return 0, f"latitude {lat_deg} is outside [-90, 90]"
    if not -180.0 <= lon_deg <= 180.0:
        return 1, f"longitude {lon_deg} is outside [-180, 180]"
    return None


def haversine_m(lat1, lon1, lat2, lon2, earth_radius_m: float = EARTH_RADIUS_M) -> np.ndarray:
    """Great-circle distance [m] between points given in degrees."""
    p1, p2 = np.radians(lat1), np.radians(lat2)
    dp = p2 - p1
    dl = np.radians(lon2) - np.radians(lon1)
    a = np.sin(dp / 2) ** 2 + np.cos(p1) * np.cos(p2) * np.sin(dl / 2) ** 2
    return 2 * earth_radius_m * np.arcsin(np.sqrt(np.clip(a, 0.0, 1.0)))


def with_end_depot(matrix: np.ndarray) -> np.ndarray:
    """Append node c + 1 as a copy of the depot (row and column 0); a vector gets a copy of entry 0."""
    matrix = np.asarray(matrix)
    if matrix.ndim == 1:
        return np.append(matrix, matrix[0])
    n = matrix.shape[0]
    out = np.empty((n + 1, n + 1), dtype=matrix.dtype)
    out[:n, :n] = matrix
    out[n, :n] = matrix[0]
    out[:n, n] = matrix[:, 0]
    out[n, n] = matrix[0, 0]
    return out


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


def drone_legs(coords: np.ndarray, drone: Drone, system: str = "xy", yaw_s: float | None = None):
    """Take-off, cruise, landing times [s] and horizontal distances [m] of every leg i → j.

    Take-off climbs to the cruise altitude at the take-off speed and turns,
    for ``yaw_s`` [s] or, by default, up to 180° at the drone's yaw rate (as
    Murray & Raj, ``docs/formats.md`` §"Drone leg times"); cruise covers the
    straight-line distance at the cruise speed; landing descends at the
    landing speed.  A leg between two nodes at the same place takes no time.
    """
    d = distance_m(coords, system, "euclidean")
    moving = d > 1e-9
    if yaw_s is None:
        yaw_s = 0.0 if not np.isfinite(drone.yaw_rate_deg_s) else 180.0 / drone.yaw_rate_deg_s
    yaw = float(yaw_s)
    takeoff = np.where(moving, drone.cruise_altitude_m / drone.takeoff_speed_m_s + yaw, 0.0)
    landing = np.where(moving, drone.cruise_altitude_m / drone.landing_speed_m_s, 0.0)
    cruise = np.where(moving, d / drone.cruise_speed_m_s, 0.0)
    return takeoff, cruise, landing, np.where(moving, d, 0.0)
