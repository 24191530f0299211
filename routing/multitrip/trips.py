"""Trip energy and timing, vectorised over many trips of one drone class.

A trip with customers c₁ … c_m of class ``k`` is flown as m + 1 legs
0 → c₁ → … → c_m → 0.  Each leg is a climb, a cruise and a descent
(:func:`truckdrone.routing.legs.drone_legs`) flown with the payload
then on board: all m parcels on the first leg, one fewer after each stop.  At
each customer the service time is spent on the ground (no energy) or
hovering with the parcel still on board (``DroneClass.service_mode``).  The
energy of the profile comes from the class's :class:`energy.models.base.EnergyModel`
and its feasibility from the class's battery
(:meth:`EnergyModel.is_feasible`), exactly as for any other flight.

Timing with time windows: a drone that arrives before a customer's ready
time lands and waits (no energy), so a trip that leaves the depot at time t
ends at ``max(t + D, M)``, where D is its duration without waiting and
``M = max_k (ready_k + time from the start of service at c_k to the end)``;
it may leave at any t in ``[0, latest_start]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from truckdrone.energy.profile import FlightProfile, SegmentKind as K
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem


@dataclass(frozen=True)
class TripData:
    """Energy and timing of a batch of trips (arrays of shape (N,)).

    Attributes
    ----------
    energy_j : ndarray
        Energy of the flight [J] (NaN for limit models, which have no power).
    energy_ok : ndarray of bool
        The battery (or the limit model) allows the flight.
    duration_s : ndarray
        Take-off at the depot to touchdown at the depot without waiting [s].
    release_end_s : ndarray
        M: the trip cannot end before this time, whenever it starts [s] (−inf without windows).
    latest_start_s : ndarray
        Latest departure that meets every due time and the horizon [s].
    time_ok : ndarray of bool
        The trip meets its time windows and the horizon when it leaves at 0.
    payload_kg : ndarray
        Parcels on board at take-off [kg].
    """

    energy_j: np.ndarray
    energy_ok: np.ndarray
    duration_s: np.ndarray
    release_end_s: np.ndarray
    latest_start_s: np.ndarray
    time_ok: np.ndarray
    payload_kg: np.ndarray

    @property
    def feasible(self) -> np.ndarray:
        """Energy and time feasible."""
        return self.energy_ok & self.time_ok


def leg_loads_kg(problem: MultiTripProblem, seqs: np.ndarray) -> np.ndarray:
    """Payload on board on each of the m + 1 legs of each trip [kg], shape (N, m + 1)."""
    parcels = problem.parcel_kg[seqs]
    loads = np.cumsum(parcels[:, ::-1], axis=1)[:, ::-1]
    return np.concatenate([loads, np.zeros((seqs.shape[0], 1))], axis=1)


def trip_profile(problem: MultiTripProblem, cls: DroneClass, seqs: np.ndarray) -> FlightProfile:
    """Flight profiles of trips ``seqs`` (int array (N, m) of customers, in visiting order).

    Segments, per leg: climb, cruise, descent; after each leg but the last,
    the service at the customer (ground or hover).  Shape (N, 4 m + 3).
    """
    seqs = np.atleast_2d(np.asarray(seqs, dtype=np.intp))
    n, m = seqs.shape
    depot = np.zeros((n, 1), dtype=np.intp)
    frm = np.concatenate([depot, seqs], axis=1)
    to = np.concatenate([seqs, depot], axis=1)
    tt, ft, lt = cls.takeoff_s[frm, to], cls.cruise_s[frm, to], cls.landing_s[frm, to]
    dist = cls.distance_m[frm, to]
    load = leg_loads_kg(problem, seqs)
    drone = cls.drone
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(ft > 0, dist / np.where(ft > 0, ft, 1.0), 0.0)
    service = np.zeros((n, m + 1))
    service[:, :m] = problem.service_s[seqs]
    hover = cls.service_mode == "hover"
    zeros = np.zeros((n, m + 1))
    duration = np.stack([tt, ft, lt, service], axis=-1)
    ground = np.stack([zeros, speed, zeros, zeros], axis=-1)
    vertical = np.stack([np.where(tt > 0, drone.takeoff_speed_m_s, 0.0), zeros,
                         np.where(lt > 0, -drone.landing_speed_m_s, 0.0), zeros], axis=-1)
    service_load = load if hover else zeros
    payload = np.stack([load, load, load, service_load], axis=-1)
    kinds = np.array([K.CLIMB, K.CRUISE, K.DESCENT, K.HOVER if hover else K.SERVICE], dtype=np.int8)
    width = 4 * (m + 1) - 1
    kind = np.broadcast_to(kinds, (n, m + 1, 4)).reshape(n, -1)[:, :width]
    return FlightProfile(kind=np.ascontiguousarray(kind), duration_s=duration.reshape(n, -1)[:, :width],
                         ground_speed_m_s=ground.reshape(n, -1)[:, :width],
                         vertical_speed_m_s=vertical.reshape(n, -1)[:, :width],
                         payload_kg=payload.reshape(n, -1)[:, :width])


def trip_timing(problem: MultiTripProblem, cls: DroneClass, seqs: np.ndarray):
    """(duration D, release end M, latest start, time feasible) of each trip, arrays (N,)."""
    seqs = np.atleast_2d(np.asarray(seqs, dtype=np.intp))
    n, m = seqs.shape
    depot = np.zeros((n, 1), dtype=np.intp)
    legs = cls.time_s[np.concatenate([depot, seqs], axis=1), np.concatenate([seqs, depot], axis=1)]
    serv = problem.service_s[seqs]
    ready, due = problem.ready_s[seqs], problem.due_s[seqs]
    arrive = np.cumsum(legs[:, :m], axis=1) + np.concatenate([np.zeros((n, 1)), np.cumsum(serv, axis=1)[:, :-1]], axis=1)
    duration = legs.sum(axis=1) + serv.sum(axis=1)
    tail = duration[:, None] - arrive                     # service start at c_k -> end of trip
    release_end = np.max(ready + tail, axis=1)
    # latest service start at each stop, backwards; the latest departure follows
    latest = due[:, m - 1].copy()
    for k in range(m - 2, -1, -1):
        latest = np.minimum(due[:, k], latest - serv[:, k] - legs[:, k + 1])
    latest_start = np.minimum(latest - legs[:, 0], problem.horizon_s - duration)
    end0 = np.maximum(duration, release_end)
    time_ok = (latest_start >= -1e-9) & (end0 <= problem.horizon_s + 1e-9)
    # leaving at 0 must meet every due time (waiting included)
    start = np.zeros(n)
    for k in range(m):
        start = np.maximum(start + legs[:, k] + (serv[:, k - 1] if k else 0.0), ready[:, k])
        time_ok &= start <= due[:, k] + 1e-9
    return duration, release_end, latest_start, time_ok


def evaluate_trips(problem: MultiTripProblem, class_index: int, seqs: np.ndarray) -> TripData:
    """Energy and timing of trips ``seqs`` (int array (N, m)) flown by class ``class_index``."""
    cls = problem.fleet[class_index]
    seqs = np.atleast_2d(np.asarray(seqs, dtype=np.intp))
    profile = trip_profile(problem, cls, seqs)
    model = cls.search_model
    energy = model.profile_energy_j(profile) if model.kind != "limit" else np.full(seqs.shape[0], np.nan)
    ok = np.asarray(model.is_feasible(profile, cls.battery), dtype=bool)
    duration, release_end, latest_start, time_ok = trip_timing(problem, cls, seqs)
    payload = problem.parcel_kg[seqs].sum(axis=1)
    return TripData(energy_j=np.asarray(energy, dtype=float), energy_ok=ok, duration_s=duration,
                    release_end_s=release_end, latest_start_s=latest_start, time_ok=time_ok, payload_kg=payload)
