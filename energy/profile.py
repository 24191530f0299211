"""Flight profiles: ordered segments, each with the payload on board.

A :class:`FlightProfile` stores its segments as parallel numpy arrays of shape
``(..., n_segments)``; a leading batch dimension holds many profiles at once, so
that a model evaluates thousands of sorties in one vectorised call.

Segment kinds
-------------
``CLIMB``    vertical climb at a vertical speed > 0 (the time may include a yaw turn)
``CRUISE``   level flight at a horizontal ground speed
``HOVER``    hovering in place
``DESCENT``  vertical descent (vertical speed stored negative)
``SERVICE``  on the ground, motors off: time passes, no energy is drawn
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from typing import Sequence

import numpy as np

from truckdrone.energy.errors import SpecError


class SegmentKind(IntEnum):
    """Kind of a flight segment."""

    CLIMB = 0
    CRUISE = 1
    HOVER = 2
    DESCENT = 3
    SERVICE = 4


@dataclass(frozen=True)
class Segment:
    """One segment of a flight.

    Parameters
    ----------
    kind : SegmentKind
        What the drone does.
    duration_s : float
        Duration [s].
    ground_speed_m_s : float
        Horizontal speed over ground [m/s] (0 unless cruising).
    vertical_speed_m_s : float
        Vertical speed [m/s], positive up (climb), negative down (descent).
    payload_kg : float
        Payload on board during the segment [kg].
    """

    kind: SegmentKind
    duration_s: float
    ground_speed_m_s: float = 0.0
    vertical_speed_m_s: float = 0.0
    payload_kg: float = 0.0

    def __post_init__(self):
        if not self.duration_s >= 0:
            raise SpecError("duration_s", f"must be non-negative, got {self.duration_s!r}")
        if not self.payload_kg >= 0:
            raise SpecError("payload_kg", f"must be non-negative, got {self.payload_kg!r}")
        if not self.ground_speed_m_s >= 0:
            raise SpecError("ground_speed_m_s", f"must be non-negative, got {self.ground_speed_m_s!r}")


def climb(height_m: float, speed_m_s: float, payload_kg: float = 0.0, extra_time_s: float = 0.0) -> Segment:
    """Vertical climb of ``height_m`` [m] at ``speed_m_s`` [m/s] (> 0).

    ``extra_time_s`` [s] adds time at climb power, e.g. a yaw turn during take-off.
    """
    if not speed_m_s > 0:
        raise SpecError("speed_m_s", f"climb speed must be positive, got {speed_m_s!r}")
    if not height_m >= 0:
        raise SpecError("height_m", f"must be non-negative, got {height_m!r}")
    return Segment(SegmentKind.CLIMB, height_m / speed_m_s + extra_time_s, 0.0, float(speed_m_s), payload_kg)


def descent(height_m: float, speed_m_s: float, payload_kg: float = 0.0) -> Segment:
    """Vertical descent of ``height_m`` [m] at ``speed_m_s`` [m/s] (> 0, stored negative)."""
    if not speed_m_s > 0:
        raise SpecError("speed_m_s", f"descent speed must be positive, got {speed_m_s!r}")
    if not height_m >= 0:
        raise SpecError("height_m", f"must be non-negative, got {height_m!r}")
    return Segment(SegmentKind.DESCENT, height_m / speed_m_s, 0.0, -float(speed_m_s), payload_kg)


def cruise(distance_m: float, speed_m_s: float, payload_kg: float = 0.0) -> Segment:
    """Level flight over ``distance_m`` [m] at ground speed ``speed_m_s`` [m/s] (> 0)."""
    if not speed_m_s > 0:
        raise SpecError("speed_m_s", f"cruise speed must be positive, got {speed_m_s!r}")
    if not distance_m >= 0:
        raise SpecError("distance_m", f"must be non-negative, got {distance_m!r}")
    return Segment(SegmentKind.CRUISE, distance_m / speed_m_s, float(speed_m_s), 0.0, payload_kg)


def hover(time_s: float, payload_kg: float = 0.0) -> Segment:
    """Hover for ``time_s`` [s]."""
    return Segment(SegmentKind.HOVER, time_s, 0.0, 0.0, payload_kg)


def service(time_s: float) -> Segment:
    """Time on the ground with motors off [s]; no energy."""
    return Segment(SegmentKind.SERVICE, time_s, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class FlightProfile:
    """Segments of one flight, or a batch of flights, as parallel arrays.

    All arrays share the shape ``(..., n_segments)``.  Padding segments of a
    batch are ``SERVICE`` segments of zero duration.

    Attributes
    ----------
    kind : ndarray of int8
        :class:`SegmentKind` values.
    duration_s : ndarray
        Durations [s].
    ground_speed_m_s : ndarray
        Horizontal ground speeds [m/s].
    vertical_speed_m_s : ndarray
        Vertical speeds [m/s], positive up.
    payload_kg : ndarray
        Payload on board [kg].
    """

    kind: np.ndarray
    duration_s: np.ndarray
    ground_speed_m_s: np.ndarray
    vertical_speed_m_s: np.ndarray
    payload_kg: np.ndarray

    @classmethod
    def from_segments(cls, segments: Sequence[Segment]) -> "FlightProfile":
        """Build a single profile from segments in flight order."""
        if len(segments) == 0:
            segments = [service(0.0)]
        return cls(
            kind=np.array([int(s.kind) for s in segments], dtype=np.int8),
            duration_s=np.array([s.duration_s for s in segments], dtype=float),
            ground_speed_m_s=np.array([s.ground_speed_m_s for s in segments], dtype=float),
            vertical_speed_m_s=np.array([s.vertical_speed_m_s for s in segments], dtype=float),
            payload_kg=np.array([s.payload_kg for s in segments], dtype=float),
        )

    @classmethod
    def stack(cls, profiles: Sequence["FlightProfile"]) -> "FlightProfile":
        """Stack single profiles into a batch of shape ``(n, max_segments)``."""
        width = max(p.kind.shape[-1] for p in profiles)

        def pad(arrays, fill, dtype):
            out = np.full((len(arrays), width), fill, dtype=dtype)
            for row, a in enumerate(arrays):
                out[row, : a.shape[-1]] = a
            return out

        return cls(
            kind=pad([p.kind for p in profiles], int(SegmentKind.SERVICE), np.int8),
            duration_s=pad([p.duration_s for p in profiles], 0.0, float),
            ground_speed_m_s=pad([p.ground_speed_m_s for p in profiles], 0.0, float),
            vertical_speed_m_s=pad([p.vertical_speed_m_s for p in profiles], 0.0, float),
            payload_kg=pad([p.payload_kg for p in profiles], 0.0, float),
        )

    def __len__(self) -> int:
        return self.kind.shape[-1]

    @property
    def total_duration_s(self) -> np.ndarray:
        """Duration of each flight, take-off to touchdown, incl. ground service [s]."""
        return self.duration_s.sum(axis=-1)

    @property
    def ground_distance_m(self) -> np.ndarray:
        """Horizontal distance of each flight [m]."""
        return (self.ground_speed_m_s * self.duration_s).sum(axis=-1)

    @property
    def final_payload_kg(self) -> np.ndarray:
        """Payload on board in the last flying (non-service) segment [kg]."""
        flying = self.kind != SegmentKind.SERVICE
        idx = np.where(flying, np.arange(self.kind.shape[-1]), -1).max(axis=-1)
        idx = np.maximum(idx, 0)
        return np.take_along_axis(self.payload_kg, np.asarray(idx)[..., None], axis=-1)[..., 0]


def leg_segments(distance_m: float, payload_kg: float, cruise_speed_m_s: float, altitude_m: float,
                 takeoff_speed_m_s: float, landing_speed_m_s: float, yaw_time_s: float = 0.0) -> list[Segment]:
    """Take-off, cruise and landing of one leg at ``altitude_m`` [m] with ``payload_kg`` on board."""
    return [
        climb(altitude_m, takeoff_speed_m_s, payload_kg, extra_time_s=yaw_time_s),
        cruise(distance_m, cruise_speed_m_s, payload_kg),
        descent(altitude_m, landing_speed_m_s, payload_kg),
    ]


def route_profile(leg_distances_m: Sequence[float], parcels_kg: Sequence[float], drone,
                  service_times_s: Sequence[float] | float = 0.0, yaw_time_s: float = 0.0,
                  final_hover_s: float = 0.0) -> FlightProfile:
    """Profile of a route i → j₁ → … → j_m → k that drops one parcel at each stop.

    Parameters
    ----------
    leg_distances_m : sequence of float
        Horizontal length of each of the m + 1 legs [m].
    parcels_kg : sequence of float
        Mass of the parcel delivered at each of the m intermediate stops [kg];
        all are on board on the first leg and each is dropped at its stop.
    drone : energy.specs.Drone
        Supplies cruise altitude, take-off, cruise and landing speeds.
    service_times_s : float or sequence of float
        Time on the ground at each intermediate stop [s] (no energy).
    yaw_time_s : float
        Time spent turning during each take-off, charged at climb power [s].
    final_hover_s : float
        Hover time at cruise altitude before the final landing [s], carrying
        the final (empty) payload.
    """
    if len(leg_distances_m) != len(parcels_kg) + 1:
        raise SpecError("leg_distances_m", f"a route with {len(parcels_kg)} stops has "
                        f"{len(parcels_kg) + 1} legs, got {len(leg_distances_m)} distances")
    if np.isscalar(service_times_s):
        service_times_s = [float(service_times_s)] * len(parcels_kg)
    on_board = float(np.sum(parcels_kg))
    segments: list[Segment] = []
    for leg, distance in enumerate(leg_distances_m):
        segs = leg_segments(distance, on_board, drone.cruise_speed_m_s, drone.cruise_altitude_m,
                            drone.takeoff_speed_m_s, drone.landing_speed_m_s, yaw_time_s)
        if leg == len(parcels_kg) and final_hover_s > 0:
            segs.insert(2, hover(final_hover_s, on_board))
        segments.extend(segs)
        if leg < len(parcels_kg):
            segments.append(service(service_times_s[leg]))
            on_board = max(on_board - float(parcels_kg[leg]), 0.0)
    return FlightProfile.from_segments(segments)
