"""Energy of drone sorties: flight profiles from leg data and endurance windows.

A sortie ``(v, i, j, k)`` leaves the truck at ``i``, serves customer ``j``
and meets the truck at ``k``.  Its flight profile is take-off, cruise and
landing on leg i → j with the parcel on board, the ground service at ``j``,
then take-off, cruise and landing on leg j → k empty (``docs/formats.md``
§"Drone leg times", ``docs/energy-models.md``).  The *endurance window* ``End`` is the longest time from take-off to
touchdown the drone's energy model and battery allow, hovering (empty) at
``k`` while it waits for the truck (:meth:`EnergyModel.max_duration_s`).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from truckdrone.energy.profile import FlightProfile, SegmentKind as K
from truckdrone.routing.problem import DroneType, Problem

_LEG_KINDS = np.array([K.CLIMB, K.CRUISE, K.DESCENT], dtype=np.int8)


def _leg_arrays(dtype: DroneType, frm: np.ndarray, to: np.ndarray, payload: np.ndarray, speed=None):
    """Segment arrays (N, 3) of the legs frm → to; ``speed`` [m/s] (N,) replaces the tabulated cruise where finite."""
    drone = dtype.model.drone
    tt = dtype.takeoff_s[frm, to]
    ft = dtype.cruise_s[frm, to]
    lt = dtype.landing_s[frm, to]
    dist = dtype.distance_m[frm, to]
    with np.errstate(divide="ignore", invalid="ignore"):
        tabulated = np.where(ft > 0, dist / np.where(ft > 0, ft, 1.0), 0.0)
        if speed is None:
            speed = tabulated
        else:
            chosen = np.isfinite(speed) & (speed > 0)
            ft = np.where(chosen, np.where(dist > 0, dist / np.where(chosen, speed, 1.0), 0.0), ft)
            speed = np.where(chosen & (dist > 0), speed, tabulated)
    zeros = np.zeros_like(tt)
    duration = np.stack([tt, ft, lt], axis=-1)
    ground = np.stack([zeros, speed, zeros], axis=-1)
    vertical = np.stack([np.where(tt > 0, drone.takeoff_speed_m_s, 0.0), zeros,
                         np.where(lt > 0, -drone.landing_speed_m_s, 0.0)], axis=-1)
    load = np.repeat(np.asarray(payload, dtype=float)[..., None], 3, axis=-1)
    kind = np.broadcast_to(_LEG_KINDS, duration.shape)
    return kind, duration, ground, vertical, load


def leg_flights(dtype: DroneType, frm: np.ndarray, to: np.ndarray, payload: np.ndarray,
                speed=None) -> tuple[np.ndarray, np.ndarray]:
    """Energy [J] and duration [s] of each leg frm → to (take-off, cruise, landing) with ``payload`` [kg]
    on board; ``speed`` [m/s] replaces the tabulated cruise speed where given (as in :func:`_leg_arrays`)."""
    kind, duration, ground, vertical, load = _leg_arrays(dtype, frm, to, payload, speed)
    profile = FlightProfile(kind=np.ascontiguousarray(kind), duration_s=duration, ground_speed_m_s=ground,
                            vertical_speed_m_s=vertical, payload_kg=load)
    return dtype.model.profile_energy_j(profile), duration.sum(axis=-1)


def leg_payloads(problem: Problem, stops: Sequence[np.ndarray]) -> np.ndarray:
    """Payload on board on each leg of sorties through ``stops`` [kg], shape (N, legs)."""
    stops = [np.atleast_1d(np.asarray(s, dtype=int)) for s in stops]
    customers = stops[1:-1]
    on_board = sum((problem.parcel_kg[c] for c in customers), np.zeros(stops[0].shape))
    out = []
    for leg in range(len(stops) - 1):
        out.append(on_board)
        if leg < len(customers):
            on_board = np.maximum(on_board - problem.parcel_kg[customers[leg]], 0.0)
    return np.stack(out, axis=-1)


def route_flight_profile(problem: Problem, dtype: DroneType, stops: Sequence[np.ndarray],
                         speeds=None) -> FlightProfile:
    """Flight profiles of sorties visiting ``stops`` = (i, j₁, …, j_m, k), vectorised.

    Each element of ``stops`` is an integer array of length N (one entry per
    sortie).  The parcels of j₁ … j_m are all on board on the first leg and
    each is dropped at its customer, where the drone spends its service time.
    ``speeds`` (N, legs) gives each leg's cruise ground speed [m/s]; NaN or
    None keeps the leg's tabulated cruise time.
    """
    stops = [np.atleast_1d(np.asarray(s, dtype=int)) for s in stops]
    customers = stops[1:-1]
    payloads = leg_payloads(problem, stops)
    speeds = None if speeds is None else np.asarray(speeds, dtype=float).reshape(payloads.shape)
    parts = []
    for leg in range(len(stops) - 1):
        parts.append(_leg_arrays(dtype, stops[leg], stops[leg + 1], payloads[:, leg],
                                 None if speeds is None else speeds[:, leg]))
        if leg < len(customers):
            n = stops[0].shape[0]
            parts.append((np.full((n, 1), K.SERVICE, np.int8), np.full((n, 1), float(dtype.service_time_s)),
                          np.zeros((n, 1)), np.zeros((n, 1)), np.zeros((n, 1))))
    kind, duration, ground, vertical, load = (np.concatenate([p[i] for p in parts], axis=-1) for i in range(5))
    return FlightProfile(kind=np.ascontiguousarray(kind), duration_s=duration, ground_speed_m_s=ground,
                         vertical_speed_m_s=vertical, payload_kg=load)


def endurance_s(problem: Problem, dtype: DroneType, stops: Sequence, speeds=None) -> np.ndarray:
    """Endurance window End [s] of each sortie through ``stops``; ``-inf`` where the energy is insufficient."""
    profile = route_flight_profile(problem, dtype, stops, speeds)
    return dtype.model.max_duration_s(profile, dtype.battery)


def flight_time_s(problem: Problem, dtype: DroneType, stops: Sequence, speeds=None) -> np.ndarray:
    """Take-off to touchdown without waiting: Σ τ' over the legs + σ' per customer [s]."""
    if speeds is not None:
        return route_flight_profile(problem, dtype, stops, speeds).duration_s.sum(axis=-1)
    stops = [np.asarray(s, dtype=int) for s in stops]
    total = sum(dtype.time_s[stops[a], stops[a + 1]] for a in range(len(stops) - 1))
    return total + dtype.service_time_s * (len(stops) - 2)


def energy_j(problem: Problem, dtype: DroneType, stops: Sequence, hover_s=0.0, speeds=None) -> np.ndarray:
    """Energy of each sortie [J] with ``hover_s`` of hovering (empty) before the last landing.

    NaN for limit models, which have no power.
    """
    return profile_energy_j(dtype, route_flight_profile(problem, dtype, stops, speeds), hover_s)


def profile_energy_j(dtype: DroneType, profile: FlightProfile, hover_s=0.0) -> np.ndarray:
    """Energy of each flight of ``profile`` [J] with ``hover_s`` of hovering at its final payload."""
    model = dtype.model
    hover = model.hover_power_w(profile.final_payload_kg) * np.asarray(hover_s, dtype=float)
    return model.profile_energy_j(profile) + hover
