"""Limit models: a fixed flight time, a fixed distance, or no limit at all.

These are the endurance types 3, 5 and 4 of Murray & Raj (2020) (code of the
public mFSTSP repository, ``Etype``; see ``docs/energy-models.md`` §"Limit models") and the
"endurance e" of Murray & Chu (2015).
"""

from __future__ import annotations

import math

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import LimitModel
from truckdrone.energy.profile import FlightProfile

ONE_DAY_S = 86_400.0
"""The stand-in for 'unlimited' endurance in Murray & Raj's code [s]."""


class FixedTime(LimitModel):
    """A flight may last at most ``endurance_s`` from take-off to touchdown.

    Parameters
    ----------
    drone : Drone
    environment : Environment, optional
    endurance_s : float
        Maximum time from take-off to touchdown [s], hover and ground service
        at customers included (Murray & Raj 2020, Etype 3: 350 / 700 / 700 /
        1400 s for vehicle files 101–104; Murray & Chu 2015: 20 or 40 min).
    """

    name = "fixed-time"
    source = "Murray & Chu (2015); Murray & Raj (2020), Etype 3"

    def __init__(self, drone, environment=None, endurance_s: float = 1200.0):
        super().__init__(drone, environment)
        if not (isinstance(endurance_s, (int, float)) and endurance_s > 0):
            raise SpecError("endurance_s", f"must be positive, got {endurance_s!r}")
        self.endurance_s_limit = float(endurance_s)

    def max_duration_s(self, profile: FlightProfile, battery=None) -> np.ndarray:
        total = profile.total_duration_s
        return np.where(total <= self.endurance_s_limit + 1e-9, self.endurance_s_limit, -np.inf)


class FixedRange(LimitModel):
    """A flight may cover at most ``range_m`` of ground distance; time is unlimited.

    Parameters
    ----------
    drone : Drone
    environment : Environment, optional
    range_m : float
        Maximum horizontal distance per flight [m] (Murray & Raj 2020, Etype 5:
        6 mi for the low-range files 101/103, 12 mi for 102/104).
    """

    name = "fixed-range"
    source = "Murray & Raj (2020), Etype 5; Agatz et al. (2018), maximum radius"

    def __init__(self, drone, environment=None, range_m: float = 10_000.0):
        super().__init__(drone, environment)
        if not (isinstance(range_m, (int, float)) and range_m > 0):
            raise SpecError("range_m", f"must be positive, got {range_m!r}")
        self.range_m_limit = float(range_m)

    def max_duration_s(self, profile: FlightProfile, battery=None) -> np.ndarray:
        dist = profile.ground_distance_m
        return np.where(dist <= self.range_m_limit * (1 + 1e-12), ONE_DAY_S, -np.inf)

    def range_m(self, battery=None, payload_kg=None, airspeed_m_s=None) -> np.ndarray:
        """Half the distance limit: out and back [m]."""
        return np.broadcast_to(self.range_m_limit / 2.0, np.shape(payload_kg) if payload_kg is not None else ()).copy()


class Unlimited(LimitModel):
    """No energy or time limit (Murray & Raj 2020, Etype 4: one day)."""

    name = "unlimited"
    source = "Murray & Raj (2020), Etype 4"

    def max_duration_s(self, profile: FlightProfile, battery=None) -> np.ndarray:
        return np.full(np.shape(profile.total_duration_s), ONE_DAY_S)

    def range_m(self, battery=None, payload_kg=None, airspeed_m_s=None) -> np.ndarray:
        return np.broadcast_to(math.inf, np.shape(payload_kg) if payload_kg is not None else ()).copy()
