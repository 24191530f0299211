"""Vehicle-phase (production and disposal) CO₂e, Figliozzi (2018) §7.4, Tables 8-9.

The UAV is modelled as batteries plus the rest of the airframe (GREET has no
UAV type): n_b w_b e_b + m_t e_t.  The tricycle and the van take their GREET
values from earlier studies (Saenz et al. 2016), given here as inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

from truckdrone.energy.errors import SpecError, UnknownNameError
from truckdrone.energy.sustainability.vehicles import check_numbers


@dataclass(frozen=True)
class VehiclePhase:
    """Production and disposal emissions of one vehicle (a column of Table 8).

    Parameters
    ----------
    name : str
    battery_kg_co2e : float
        Batteries over the vehicle's life [kg CO₂e] (0 when in the chassis).
    vehicle_kg_co2e : float
        Everything else [kg CO₂e].
    tare_kg, payload_kg : float
        Mass without payload (incl. batteries) and payload [kg], the
        denominators of rows 3-4 of Table 8.
    """

    name: str
    battery_kg_co2e: float
    vehicle_kg_co2e: float
    tare_kg: float
    payload_kg: float
    source: str = ""

    def __post_init__(self):
        check_numbers(self, ["battery_kg_co2e", "vehicle_kg_co2e"], allow_zero=True)
        check_numbers(self, ["tare_kg", "payload_kg"])

    @property
    def total_kg_co2e(self) -> float:
        return self.battery_kg_co2e + self.vehicle_kg_co2e

    @property
    def kg_co2e_per_kg_tare(self) -> float:
        """Row 3 of Table 8 [kg CO₂e per kg of tare]."""
        return self.total_kg_co2e / self.tare_kg

    @property
    def kg_co2e_per_kg_payload(self) -> float:
        """Row 4 of Table 8 [kg CO₂e per kg of payload]."""
        return self.total_kg_co2e / self.payload_kg


def uav_vehicle_phase(uav, n_batteries: int = 4, battery_kg_co2e_per_kwh: float = 140.0,
                      frame_kg_co2e_per_kg: float = 9.3) -> VehiclePhase:
    """Table 8 formula for a UAV: n_b w_b e_b + m_t e_t.

    Parameters
    ----------
    uav : energy.sustainability.vehicles.UAV
        Supplies w_b (``battery_wh``), m_t (``frame_mass_kg`` = tare without
        battery), the tare and the payload.
    n_batteries : int
        n_b, batteries over the UAV's life (§7.4.1: 4, conservative).
    battery_kg_co2e_per_kwh : float
        e_b, 140 kg CO₂e per kWh of battery (Kim et al. 2016).
    frame_kg_co2e_per_kg : float
        e_t, 9.3 kg CO₂e per kg of airframe (GREET).
    """
    if isinstance(n_batteries, bool) or not isinstance(n_batteries, int) or n_batteries < 1:
        raise SpecError("n_batteries", f"must be a positive integer, got {n_batteries!r}")
    for name, value in (("battery_kg_co2e_per_kwh", battery_kg_co2e_per_kwh),
                        ("frame_kg_co2e_per_kg", frame_kg_co2e_per_kg)):
        if not value >= 0:
            raise SpecError(name, f"must be non-negative, got {value!r}")
    return VehiclePhase(
        name=uav.name,
        battery_kg_co2e=n_batteries * uav.battery_wh / 1000.0 * battery_kg_co2e_per_kwh,
        vehicle_kg_co2e=uav.frame_mass_kg * frame_kg_co2e_per_kg,
        tare_kg=uav.tare_kg, payload_kg=uav.payload_kg,
        source=f"Figliozzi (2018) Table 8 formula, n_b={n_batteries}, e_b={battery_kg_co2e_per_kwh}, "
               f"e_t={frame_kg_co2e_per_kg}")


TRICYCLE_PHASE = VehiclePhase("e-tricycle", battery_kg_co2e=306.0, vehicle_kg_co2e=346.0, tare_kg=75.0,
                              payload_kg=270.0, source="Figliozzi (2018) Table 8 (GREET, Saenz et al. 2016)")
DIESEL_VAN_PHASE = VehiclePhase("diesel-van", battery_kg_co2e=0.0, vehicle_kg_co2e=10_076.0, tare_kg=2170.0,
                                payload_kg=1890.0, source="Figliozzi (2018) Table 8 (GREET; battery in chassis)")


@dataclass(frozen=True)
class Utilization:
    """How much a vehicle delivers over its life (rows 1-3 of Table 9)."""

    deliveries_per_day: float
    days_per_year: float
    life_years: float

    def __post_init__(self):
        check_numbers(self, ["deliveries_per_day", "days_per_year", "life_years"])

    @property
    def lifetime_deliveries(self) -> float:
        return self.deliveries_per_day * self.days_per_year * self.life_years


TABLE9_UTILIZATION = {
    "md4-3000": Utilization(4, 260, 3),
    "e-tricycle": Utilization(25, 260, 5),
    "diesel-van": Utilization(150, 260, 10),
}
"""Table 9 assumptions: deliveries per day, delivery days per year, life [years]."""

TABLE9_RANGE_KM = {"md4-3000": 25.0, "e-tricycle": 48.0, "diesel-van": 625.0}
"""Table 9 practical ranges [km] (the UAV's 25 km is ~70 % of its 36 km, §6.4)."""


@dataclass(frozen=True)
class PerDelivery:
    """A column of Table 9."""

    name: str
    lifetime_deliveries: float
    kg_co2e_per_delivery: float
    equivalent_km: float
    range_km: float | None

    @property
    def equivalent_percent_of_range(self) -> float | None:
        """Equivalent travel distance as a percentage of the range (last row)."""
        return None if self.range_km is None else 100.0 * self.equivalent_km / self.range_km


def per_delivery(phase: VehiclePhase, utilization: Utilization, operational_kg_co2e_per_km: float,
                 range_km: float | None = None) -> PerDelivery:
    """Vehicle-phase CO₂e per delivery and its equivalent travel distance (Table 9).

    Parameters
    ----------
    phase : VehiclePhase
    utilization : Utilization
    operational_kg_co2e_per_km : float
        The vehicle's operational emissions [kg CO₂e/km] (§7.1); the
        equivalent distance is the per-delivery vehicle-phase emission divided
        by it.
    range_km : float, optional
    """
    if not operational_kg_co2e_per_km > 0:
        raise SpecError("operational_kg_co2e_per_km", f"must be positive, got {operational_kg_co2e_per_km!r}")
    per = phase.total_kg_co2e / utilization.lifetime_deliveries
    return PerDelivery(phase.name, utilization.lifetime_deliveries, per, per / operational_kg_co2e_per_km, range_km)


def table9_utilization(name: str) -> Utilization:
    """Table 9 utilisation of ``"md4-3000"``, ``"e-tricycle"`` or ``"diesel-van"``."""
    try:
        return TABLE9_UTILIZATION[name]
    except KeyError:
        raise UnknownNameError("Table 9 vehicle", name, TABLE9_UTILIZATION) from None
