"""The energy-model interface every model implements.

A model is bound to one :class:`~energy.specs.Drone` and one
:class:`~energy.specs.Environment`.  Its single physical method is
:meth:`EnergyModel.power_w`, the electric power drawn from the battery for a
total mass, an airspeed and a vertical speed; everything else (profile energy,
energy per metre, range, endurance, best speed, sortie windows) follows from it
here, vectorised over numpy arrays.

Limit models (fixed range, fixed time, unlimited) have no power; they override
:meth:`EnergyModel.max_duration_s` and :meth:`EnergyModel.is_feasible`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np

from truckdrone.energy.battery import BatteryModel
from truckdrone.energy.profile import FlightProfile, SegmentKind
from truckdrone.energy.specs import Drone, Environment, segment_energy_j


class EnergyModel(ABC):
    """Base class of all energy models.

    Parameters
    ----------
    drone : Drone
        The drone the model describes.
    environment : Environment, optional
        Air density, gravity and headwind (default: sea level, no wind).

    Attributes
    ----------
    name : str
        Registry name (``"r3"``, ``"mfstsp-nonlinear"`` …).
    source : str
        Short citation of the source of the model.
    kind : str
        ``"physical"``, ``"regression"`` or ``"limit"``.
    """

    name: ClassVar[str] = ""
    source: ClassVar[str] = ""
    kind: ClassVar[str] = "physical"

    def __init__(self, drone: Drone, environment: Environment | None = None):
        self.drone = drone
        self.environment = environment if environment is not None else Environment()

    def __repr__(self) -> str:
        return f"{type(self).__name__}(drone={self.drone.name!r})"

    # --- the physics -------------------------------------------------------------------------
    @abstractmethod
    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Electric power drawn from the battery [W].

        Parameters
        ----------
        mass_kg : array_like
            Total mass in flight (body + battery + payload on board) [kg].
        airspeed_m_s : array_like
            Horizontal airspeed [m/s] (ground speed plus headwind; 0 when the
            drone has no horizontal motion).  An inclined climb has both a
            horizontal airspeed and a vertical speed.
        vertical_speed_m_s : array_like
            Vertical speed [m/s], positive up.

        Returns
        -------
        ndarray
            Power [W], broadcast over the arguments.
        """

    # --- derived quantities --------------------------------------------------------------------
    def total_mass_kg(self, payload_kg) -> np.ndarray:
        """Body + battery + ``payload_kg`` [kg]."""
        return self.drone.empty_mass_kg + np.asarray(payload_kg, dtype=float)

    def segment_power_w(self, profile: FlightProfile) -> np.ndarray:
        """Power of every segment of ``profile`` [W] (0 on the ground)."""
        kind = profile.kind
        moving = profile.ground_speed_m_s > 0
        airspeed = np.where(moving, profile.ground_speed_m_s + self.environment.headwind_m_s, 0.0)
        power = self.power_w(self.total_mass_kg(profile.payload_kg), airspeed, profile.vertical_speed_m_s)
        return np.where(kind == SegmentKind.SERVICE, 0.0, power)

    def profile_energy_j(self, profile: FlightProfile) -> np.ndarray:
        """Energy of each flight of ``profile`` [J]."""
        return segment_energy_j(self.segment_power_w(profile), profile.duration_s).sum(axis=-1)

    def hover_power_w(self, payload_kg=0.0) -> np.ndarray:
        """Power to hover with ``payload_kg`` on board [W]."""
        return np.asarray(self.power_w(self.total_mass_kg(payload_kg), 0.0, 0.0), dtype=float)

    def epm_j_per_m(self, payload_kg=None, airspeed_m_s=None) -> np.ndarray:
        """Energy per metre of ground distance in steady level flight [J/m].

        Parameters
        ----------
        payload_kg : array_like, optional
            Payload [kg]; default the drone's nominal payload.
        airspeed_m_s : array_like, optional
            Airspeed [m/s]; default the drone's cruise speed.  The ground speed
            is the airspeed minus the headwind.
        """
        payload = self.drone.payload_kg if payload_kg is None else payload_kg
        airspeed = self.drone.cruise_speed_m_s if airspeed_m_s is None else airspeed_m_s
        airspeed = np.asarray(airspeed, dtype=float)
        ground = airspeed - self.environment.headwind_m_s
        power = self.power_w(self.total_mass_kg(payload), airspeed, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(ground > 0, power / ground, np.inf)

    def epm_round_trip_j_per_m(self, payload_kg=None, airspeed_m_s=None) -> np.ndarray:
        """Mean of loaded and empty energy per metre [J/m] (Zhang et al. 2020, §4.2)."""
        loaded = self.epm_j_per_m(payload_kg, airspeed_m_s)
        empty = self.epm_j_per_m(0.0, airspeed_m_s)
        return 0.5 * (loaded + empty)

    def range_m(self, battery, payload_kg=None, airspeed_m_s=None) -> np.ndarray:
        """Maximum one-way distance out loaded and back empty [m].

        Zhang et al. (2020) eq. (17): R = m₂ s_batt γ / ((E_pm,loaded + E_pm,unloaded) f),
        where m₂ s_batt γ / f is the battery's usable energy.
        """
        loaded = self.epm_j_per_m(payload_kg, airspeed_m_s)
        empty = self.epm_j_per_m(0.0, airspeed_m_s)
        return battery.usable_j / (loaded + empty)

    def endurance_s(self, energy_j, payload_kg=0.0, airspeed_m_s=0.0, vertical_speed_m_s=0.0) -> np.ndarray:
        """Time a given energy [J] lasts at a steady state [s] (default: hovering)."""
        power = self.power_w(self.total_mass_kg(payload_kg), airspeed_m_s, vertical_speed_m_s)
        return np.asarray(energy_j, dtype=float) / power

    def optimal_airspeed_m_s(self, payload_kg=None, low_m_s: float = 1.0, high_m_s: float = 40.0,
                             round_trip: bool = False) -> np.ndarray:
        """Airspeed that minimises energy per metre [m/s].

        A grid search (0.05 m/s) over ``[low_m_s, high_m_s]``, vectorised over
        ``payload_kg``; with ``round_trip`` the loaded/empty mean is minimised.
        """
        payload = np.atleast_1d(np.asarray(self.drone.payload_kg if payload_kg is None else payload_kg, float))
        speeds = np.arange(low_m_s, high_m_s + 1e-9, 0.05)
        grid_p, grid_v = np.meshgrid(payload, speeds, indexing="ij")
        fn = self.epm_round_trip_j_per_m if round_trip else self.epm_j_per_m
        epm = fn(grid_p, grid_v)
        best = speeds[np.nanargmin(np.where(np.isfinite(epm), epm, np.nan), axis=1)]
        return best if np.ndim(payload_kg) else best[0]

    # --- what routing asks ----------------------------------------------------------------------
    def is_feasible(self, profile: FlightProfile, battery: BatteryModel) -> np.ndarray:
        """True where ``battery`` can fly each flight of ``profile``."""
        return battery.feasible(self.segment_power_w(profile), profile.duration_s)

    def max_duration_s(self, profile: FlightProfile, battery: BatteryModel) -> np.ndarray:
        """Longest time from take-off to touchdown the battery allows [s].

        The profile's own duration plus the time the remaining energy lets the
        drone hover (at its final payload) before the last landing — the
        endurance ``End`` of Murray & Raj (2020, §4.1) generalised to any model.
        ``-inf`` where the profile itself is infeasible.
        """
        powers = self.segment_power_w(profile)
        hover = self.hover_power_w(profile.final_payload_kg)
        reserve = battery.reserve_time_s(powers, profile.duration_s, hover)
        return profile.total_duration_s + reserve


class LimitModel(EnergyModel):
    """A model that limits flight time or distance and has no power curve."""

    kind: ClassVar[str] = "limit"

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Not defined for a limit model: NaN [W]."""
        return np.full(np.broadcast(np.asarray(mass_kg), np.asarray(airspeed_m_s),
                                    np.asarray(vertical_speed_m_s)).shape, np.nan)

    def is_feasible(self, profile: FlightProfile, battery: BatteryModel | None = None) -> np.ndarray:
        return self.max_duration_s(profile, battery) >= profile.total_duration_s - 1e-9

    @abstractmethod
    def max_duration_s(self, profile: FlightProfile, battery: BatteryModel | None = None) -> np.ndarray:
        """Longest time from take-off to touchdown [s]; ``-inf`` if the flight is not allowed."""
