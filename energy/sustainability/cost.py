"""UAV cost per flying hour (CPFH), Figliozzi (2018) §5, Tables 1-2.

CPFH = drone + battery + energy + staff, each per hour flown:

* drone: purchase price × (1 − residual) / (economic life × flying hours per year);
* battery: battery price / (cycles × flying hours per cycle);
* energy: Wh/km × speed × electricity price;
* staff: hourly staff cost × (flight + set-up time) / flight time / UAVs per staff
  (staff are paid through the set-up of every delivery as well as its flight).

The report states the life (1 year, no residual), the battery life (~500
cycles), the 6-minute set-up, the 55.6 deliveries per drone-week, the $40/h
operator and the UAVs per staff (10 or 0.9).  It does not state the drone and
battery prices, the flight time per delivery, the speed or the electricity
price; the defaults below are round values inside its survey ranges that
reproduce Tables 1-2 within 1 % (docs/sustainability.md).
"""

from __future__ import annotations

from dataclasses import dataclass

from truckdrone.energy.errors import SpecError
from truckdrone.energy.sustainability.vehicles import check_numbers


@dataclass(frozen=True)
class CPFHAssumptions:
    """Inputs of the CPFH (§5.1); US dollars, hours, minutes as named.

    Parameters
    ----------
    drone_purchase_usd : float
        UAV price without battery; not stated in the report (default $5 400).
    drone_life_years : float
        Economic life (§5.1.5: one year).
    drone_residual_fraction : float
        Residual value as a fraction of the price (§5.1.5: none).
    battery_usd : float
        Price of one battery; not stated (default $680).
    battery_cycles : float
        Charge cycles before replacement (§5.1.5: about 500).
    flights_per_cycle : float
        Deliveries flown per charge (1: one delivery per charge).
    deliveries_per_week : float
        Per drone (§5.1.7: 55.6).
    weeks_per_year : float
    flight_min_per_delivery : float
        Airborne minutes per delivery; not stated (default 20: a 20 km round
        trip at 60 km/h).
    setup_min_per_delivery : float
        Take-off, drop-off, battery swap and reload (§5.1.7: 6 minutes).
    energy_wh_per_km : float
        UAV energy per km (Table 3: 21.6).
    speed_km_h : float
        Cruise speed; not stated (default 60 km/h ≈ 16.7 m/s, §4.2: 16-20 m/s).
    electricity_usd_per_kwh : float
        Not stated (default $0.115, giving the report's ~$0.15/h).
    staff_usd_per_hour : float
        Total cost of one staff hour (§5.1.1: $40).
    uavs_per_staff : float
        UAVs per staff member (Table 1: 10; Table 2: 0.9).
    """

    drone_purchase_usd: float = 5400.0
    drone_life_years: float = 1.0
    drone_residual_fraction: float = 0.0
    battery_usd: float = 680.0
    battery_cycles: float = 500.0
    flights_per_cycle: float = 1.0
    deliveries_per_week: float = 55.6
    weeks_per_year: float = 52.0
    flight_min_per_delivery: float = 20.0
    setup_min_per_delivery: float = 6.0
    energy_wh_per_km: float = 21.6
    speed_km_h: float = 60.0
    electricity_usd_per_kwh: float = 0.115
    staff_usd_per_hour: float = 40.0
    uavs_per_staff: float = 10.0

    def __post_init__(self):
        check_numbers(self, ["drone_purchase_usd", "battery_usd", "electricity_usd_per_kwh", "staff_usd_per_hour",
                      "setup_min_per_delivery", "drone_residual_fraction"], allow_zero=True)
        check_numbers(self, ["drone_life_years", "battery_cycles", "flights_per_cycle", "deliveries_per_week",
                      "weeks_per_year", "flight_min_per_delivery", "energy_wh_per_km", "speed_km_h",
                      "uavs_per_staff"])
        if self.drone_residual_fraction > 1:
            raise SpecError("drone_residual_fraction", f"must lie in [0, 1], got {self.drone_residual_fraction!r}")

    @property
    def flying_hours_per_year(self) -> float:
        return self.deliveries_per_week * self.weeks_per_year * self.flight_min_per_delivery / 60.0


@dataclass(frozen=True)
class CPFH:
    """Cost per flying hour by item (rows of Tables 1-2) [USD per flying hour]."""

    drone_usd_per_hour: float
    battery_usd_per_hour: float
    energy_usd_per_hour: float
    staff_usd_per_hour: float
    flight_min_per_delivery: float

    @property
    def items(self) -> dict[str, float]:
        return {"drone": self.drone_usd_per_hour, "battery": self.battery_usd_per_hour,
                "energy": self.energy_usd_per_hour, "staff": self.staff_usd_per_hour}

    @property
    def total_usd_per_hour(self) -> float:
        return sum(self.items.values())

    @property
    def percentages(self) -> dict[str, float]:
        """Share of each item in the total [%] (the "Percentage" column)."""
        total = self.total_usd_per_hour
        return {k: 100.0 * v / total for k, v in self.items.items()}

    @property
    def usd_per_delivery(self) -> float:
        """CPFH × flight time of one delivery [USD]."""
        return self.total_usd_per_hour * self.flight_min_per_delivery / 60.0


def cost_per_flying_hour(a: CPFHAssumptions = CPFHAssumptions()) -> CPFH:
    """UAV CPFH from ``a`` (Figliozzi 2018, §5.2, Tables 1-2)."""
    flight_h = a.flight_min_per_delivery / 60.0
    drone = a.drone_purchase_usd * (1.0 - a.drone_residual_fraction) / (a.drone_life_years * a.flying_hours_per_year)
    battery = a.battery_usd / (a.battery_cycles * a.flights_per_cycle * flight_h)
    energy = a.energy_wh_per_km * a.speed_km_h / 1000.0 * a.electricity_usd_per_kwh
    paid_per_flown = (a.flight_min_per_delivery + a.setup_min_per_delivery) / a.flight_min_per_delivery
    staff = a.staff_usd_per_hour * paid_per_flown / a.uavs_per_staff
    return CPFH(drone, battery, energy, staff, a.flight_min_per_delivery)
