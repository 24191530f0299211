"""Drone, battery and environment specifications (SI units, validated).

All masses are in kg, lengths in m, areas in m², speeds in m/s, powers in W and
energies in J.  Every dataclass is frozen and validates itself on construction:
an impossible value raises :class:`energy.errors.SpecError` naming the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from truckdrone.energy.errors import SpecError

LB_TO_KG = 0.453592
"""Pounds to kilograms, the factor of Murray & Raj (2020)."""

WH_TO_J = 3600.0
"""Watt-hours to joules."""


ENERGY_TOL = 1e-8
"""Relative tolerance of the battery check: a flight may use the usable energy × (1 + 1e-8).  Published
schedules print times to 12 significant digits, so a sortie flown to the battery limit re-computes to within
a few parts in 10⁹ of it (5 mJ of a 500 kJ battery, 30 µs of hover)."""


def segment_energy_j(powers_w, durations_s) -> np.ndarray:
    """P·t of each segment [J]; a zero-length segment costs nothing even at infinite power."""
    powers = np.asarray(powers_w, dtype=float)
    durations = np.asarray(durations_s, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.where(durations > 0, powers * durations, 0.0)


def _check_positive(obj, names, allow_zero=False, allow_inf=False):
    for name in names:
        value = getattr(obj, name)
        if value is None:
            continue
        if not isinstance(value, (int, float)) or isinstance(value, bool) or math.isnan(value):
            raise SpecError(name, f"must be a number, got {value!r}")
        if math.isinf(value) and not allow_inf:
            raise SpecError(name, f"must be finite, got {value!r}")
        if value < 0 or (value == 0 and not allow_zero):
            bound = "non-negative" if allow_zero else "positive"
            raise SpecError(name, f"must be {bound}, got {value!r}")


def _check_fraction(obj, names):
    for name in names:
        value = getattr(obj, name)
        if not isinstance(value, (int, float)) or not (0.0 < value <= 1.0):
            raise SpecError(name, f"must lie in (0, 1], got {value!r}")


@dataclass(frozen=True)
class Environment:
    """Flight environment.

    Parameters
    ----------
    air_density_kg_m3 : float
        Air density ρ [kg/m³]; 1.225 at sea level and 15 °C.
    gravity_m_s2 : float
        Acceleration of gravity g [m/s²].
    headwind_m_s : float
        Headwind speed [m/s] along every cruise leg (negative: tailwind).  The
        airspeed of a cruise segment is its ground speed plus the headwind.
    """

    air_density_kg_m3: float = 1.225
    gravity_m_s2: float = 9.81
    headwind_m_s: float = 0.0

    def __post_init__(self):
        _check_positive(self, ["air_density_kg_m3", "gravity_m_s2"])
        if not isinstance(self.headwind_m_s, (int, float)) or math.isnan(self.headwind_m_s):
            raise SpecError("headwind_m_s", f"must be a number, got {self.headwind_m_s!r}")


@dataclass(frozen=True)
class Battery:
    """An energy-budget battery (the *ideal* battery).

    Give either ``capacity_j`` or ``specific_energy_j_per_kg`` together with
    ``mass_kg``.

    Parameters
    ----------
    capacity_j : float, optional
        Stored energy when full [J].
    specific_energy_j_per_kg : float, optional
        Specific energy s_batt [J/kg] (Zhang et al. 2020, Table 2).
    mass_kg : float, optional
        Battery mass [kg]; with ``specific_energy_j_per_kg`` it sets the capacity.
    depth_of_discharge : float
        Maximum depth of discharge γ in (0, 1].
    safety_factor : float
        Reserve factor f ≥ 1: usable energy is divided by it (Zhang eq. 17).
    charging_efficiency : float
        Charging efficiency η_c in (0, 1] (energy drawn from the grid per J
        stored is 1/η_c; Figliozzi 2018).
    """

    capacity_j: float | None = None
    specific_energy_j_per_kg: float | None = None
    mass_kg: float | None = None
    depth_of_discharge: float = 1.0
    safety_factor: float = 1.0
    charging_efficiency: float = 1.0

    def __post_init__(self):
        _check_positive(self, ["capacity_j", "specific_energy_j_per_kg", "mass_kg"])
        _check_fraction(self, ["depth_of_discharge", "charging_efficiency"])
        if not isinstance(self.safety_factor, (int, float)) or not self.safety_factor >= 1.0 or math.isinf(self.safety_factor):
            raise SpecError("safety_factor", f"must be a finite number >= 1, got {self.safety_factor!r}")
        if self.capacity_j is None:
            if self.specific_energy_j_per_kg is None or self.mass_kg is None:
                raise SpecError("capacity_j", "give capacity_j, or specific_energy_j_per_kg with mass_kg")
            object.__setattr__(self, "capacity_j", float(self.specific_energy_j_per_kg * self.mass_kg))

    @property
    def usable_j(self) -> float:
        """Energy available for flight [J]: capacity × γ / f."""
        return self.capacity_j * self.depth_of_discharge / self.safety_factor

    def feasible(self, powers_w, durations_s) -> np.ndarray:
        """True where Σ P·t over the last axis fits the usable energy.

        Parameters
        ----------
        powers_w, durations_s : array_like, shape (..., n_segments)
            Constant power [W] and duration [s] of each segment.
        """
        used = segment_energy_j(powers_w, durations_s).sum(axis=-1)
        return used <= self.usable_j * (1 + ENERGY_TOL)

    def reserve_time_s(self, powers_w, durations_s, hover_power_w) -> np.ndarray:
        """Time [s] the remaining energy supplies ``hover_power_w`` [W] after the profile.

        ``(usable − Σ P·t) / P_hover``; ``-inf`` where Σ P·t exceeds the usable
        energy, ``inf`` where the hover power is zero.
        """
        used = segment_energy_j(powers_w, durations_s).sum(axis=-1)
        left = self.usable_j - used
        hover = np.asarray(hover_power_w, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            reserve = np.where(hover > 0, left / hover, np.inf)
        return np.where(left >= -ENERGY_TOL * self.usable_j, np.maximum(reserve, 0.0), -np.inf)


@dataclass(frozen=True)
class Drone:
    """Physical description of a drone.

    Only the fields a model uses need meaningful values; every model documents
    which it reads.  Component indices follow Zhang et al. (2020, Table 2):
    1 body, 2 battery, 3 payload.

    Parameters
    ----------
    name : str
        Identifier.
    body_mass_kg : float
        Mass of the body m₁ (airframe, motors, avionics; no battery, no parcel) [kg].
    battery_mass_kg : float
        Mass of the battery m₂ [kg].
    payload_kg : float
        Nominal payload m₃ [kg] (the operating point of a preset).
    max_payload_kg : float
        Payload capacity [kg]; ``inf`` for none.
    n_rotors : int
        Number of rotors n.
    rotor_area_m2 : float
        Area of the spinning disc of one rotor ς [m²].
    n_blades : int
        Blades per rotor N.
    blade_chord_m : float
        Blade chord c [m].
    blade_lift_coef, blade_drag_coef : float
        Blade lift c_l and drag c_d coefficients.
    body_drag_coef, body_area_m2 : float
        Drag coefficient C_D1 and projected area A₁ [m²] of the body.
    battery_drag_coef, battery_area_m2 : float
        Same for the battery (C_D2, A₂).
    payload_drag_coef, payload_area_m2 : float
        Same for the payload (C_D3, A₃); counted only when a parcel is on board.
    lift_to_drag : float
        Lift-to-drag ratio r (D'Andrea 2014).
    efficiency : float
        Power transfer efficiency η in (0, 1], battery to propeller.
    avionics_power_w : float
        Power of the avionics P_avio [W].
    induced_power_factor : float
        Induced power factor κ (Kirschstein 2020).
    takeoff_speed_m_s, cruise_speed_m_s, landing_speed_m_s : float
        Vertical climb speed, horizontal cruise speed and vertical descent
        speed [m/s] (all positive).
    cruise_altitude_m : float
        Cruise altitude above ground [m].
    yaw_rate_deg_s : float
        Yaw rate [deg/s]; ``inf`` means turning takes no time.
    """

    name: str = "drone"
    body_mass_kg: float = 1.0
    battery_mass_kg: float = 0.0
    payload_kg: float = 0.0
    max_payload_kg: float = math.inf
    n_rotors: int = 4
    rotor_area_m2: float = 0.05
    n_blades: int = 2
    blade_chord_m: float = 0.02
    blade_lift_coef: float = 0.3
    blade_drag_coef: float = 0.012
    body_drag_coef: float = 1.49
    body_area_m2: float = 0.06
    battery_drag_coef: float = 1.0
    battery_area_m2: float = 0.0
    payload_drag_coef: float = 2.2
    payload_area_m2: float = 0.0
    lift_to_drag: float = 3.0
    efficiency: float = 1.0
    avionics_power_w: float = 0.0
    induced_power_factor: float = 1.0
    takeoff_speed_m_s: float = 5.0
    cruise_speed_m_s: float = 10.0
    landing_speed_m_s: float = 3.0
    cruise_altitude_m: float = 50.0
    yaw_rate_deg_s: float = math.inf

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise SpecError("name", "must be a non-empty string")
        _check_positive(self, ["body_mass_kg", "rotor_area_m2", "blade_chord_m", "lift_to_drag",
                               "takeoff_speed_m_s", "cruise_speed_m_s", "landing_speed_m_s"])
        _check_positive(self, ["battery_mass_kg", "payload_kg", "blade_lift_coef", "blade_drag_coef",
                               "body_drag_coef", "body_area_m2", "battery_drag_coef", "battery_area_m2",
                               "payload_drag_coef", "payload_area_m2", "avionics_power_w",
                               "induced_power_factor", "cruise_altitude_m"], allow_zero=True)
        _check_positive(self, ["max_payload_kg", "yaw_rate_deg_s"], allow_inf=True)
        _check_fraction(self, ["efficiency"])
        for name in ("n_rotors", "n_blades"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise SpecError(name, f"must be a positive integer, got {value!r}")
        if self.payload_kg > self.max_payload_kg:
            raise SpecError("payload_kg", f"{self.payload_kg} kg exceeds max_payload_kg {self.max_payload_kg} kg")

    @property
    def empty_mass_kg(self) -> float:
        """Body plus battery mass m₁ + m₂ [kg]."""
        return self.body_mass_kg + self.battery_mass_kg

    @property
    def body_battery_drag_area_m2(self) -> float:
        """Σ C_Dk A_k over body and battery [m²]."""
        return self.body_drag_coef * self.body_area_m2 + self.battery_drag_coef * self.battery_area_m2

    @property
    def payload_drag_area_m2(self) -> float:
        """C_D3 A₃ of a parcel [m²]."""
        return self.payload_drag_coef * self.payload_area_m2

    def with_(self, **changes) -> "Drone":
        """Return a copy with some fields changed (validated again)."""
        return replace(self, **changes)

    @classmethod
    def field_names(cls) -> list[str]:
        """Names of all fields, in order."""
        return [f.name for f in fields(cls)]
