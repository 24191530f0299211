"""Energy, CO₂e and cost of a solved truck-and-drone plan, per delivery.

The report works on plain numbers so that any plan (FSTSP, mFSTSP, multi-trip
drone VRP) can feed it: the truck's road distance (or its energy), the energy
of every drone sortie or trip as computed by the chosen energy model, and the
number of customers each mode serves.  Emission intensities follow Figliozzi
(2018) §7.1; vehicle-phase emissions per delivery (§7.4, Table 9) and costs
are added when their inputs are given.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from truckdrone.energy.errors import SpecError
from truckdrone.energy.sustainability.cost import CPFH
from truckdrone.energy.sustainability.vehicles import DIESEL_VAN, FIGLIOZZI_FACTORS, EmissionFactors, GroundVehicle

COLUMNS = ["deliveries", "distance_km", "energy_wh", "co2e_kg", "vehicle_phase_co2e_kg", "lifecycle_co2e_kg",
           "cost_usd", "energy_wh_per_delivery", "co2e_kg_per_delivery", "lifecycle_co2e_kg_per_delivery",
           "cost_usd_per_delivery"]


def _count(name: str, value) -> int:
    if isinstance(value, bool) or int(value) != value or value < 0:
        raise SpecError(name, f"must be a non-negative integer, got {value!r}")
    return int(value)


def _nonneg(name: str, value) -> float:
    value = float(value)
    if not math.isfinite(value) or value < 0:
        raise SpecError(name, f"must be a non-negative number, got {value!r}")
    return value


def plan_report(*, n_truck_deliveries: int, n_drone_deliveries: int, drone_energies_j: Sequence[float] = (),
                truck_distance_m: float | None = None, truck_energy_j: float | None = None,
                truck: GroundVehicle = DIESEL_VAN, factors: EmissionFactors = FIGLIOZZI_FACTORS,
                recharge_efficiency: float = 1.0, drone_flight_times_s: Sequence[float] | None = None,
                drone_cpfh: CPFH | None = None, truck_usd_per_km: float | None = None,
                truck_usd_per_hour: float | None = None, truck_time_s: float | None = None,
                drone_phase_kg_co2e_per_delivery: float | None = None,
                truck_phase_kg_co2e_per_delivery: float | None = None) -> pd.DataFrame:
    """Energy [Wh], CO₂e [kg] and cost [USD], in total and per delivery, of truck and drones.

    Parameters
    ----------
    n_truck_deliveries, n_drone_deliveries : int
        Customers served by the truck and by the drones.
    drone_energies_j : sequence of float
        Battery energy of every sortie (FSTSP/mFSTSP) or trip (multi-trip) [J].
    truck_distance_m : float, optional
        Road distance driven by the truck [m]; its energy is
        ``truck.energy_wh_per_km`` times it.
    truck_energy_j : float, optional
        The truck's energy [J] instead of its distance (fuel energy for a
        diesel vehicle, grid energy for an electric one).  Exactly one of the two.
    truck : GroundVehicle
        Default the diesel van of Table 3.
    factors : EmissionFactors
        GTB / WTT / TTW (Table 3).
    recharge_efficiency : float
        η_r in (0, 1]: grid energy = battery energy / η_r (default 1, as the
        report's 21.6 Wh/km is battery energy).
    drone_flight_times_s : sequence of float, optional
        Airborne time of every sortie [s]; with ``drone_cpfh`` gives the drone cost.
    drone_cpfh : CPFH, optional
        Cost per flying hour (:func:`energy.sustainability.cost.cost_per_flying_hour`).
    truck_usd_per_km, truck_usd_per_hour, truck_time_s : float, optional
        Truck cost rates and the truck's working time [s]; the truck cost is
        reported when at least one rate is given (and ``truck_time_s`` for the hourly one).
    drone_phase_kg_co2e_per_delivery, truck_phase_kg_co2e_per_delivery : float, optional
        Vehicle-phase (production and disposal) CO₂e per delivery (Table 9,
        :func:`energy.sustainability.lifecycle.per_delivery`); 0 if omitted.

    Returns
    -------
    pandas.DataFrame
        Index ``truck``, ``drones``, ``total``; columns :data:`COLUMNS`.
        Per-delivery columns are NaN for a mode with no deliveries, costs NaN
        when their inputs are missing.
    """
    n_truck = _count("n_truck_deliveries", n_truck_deliveries)
    n_drone = _count("n_drone_deliveries", n_drone_deliveries)
    if (truck_distance_m is None) == (truck_energy_j is None):
        raise SpecError("truck_distance_m", "give exactly one of truck_distance_m and truck_energy_j")
    if not 0.0 < recharge_efficiency <= 1.0:
        raise SpecError("recharge_efficiency", f"must lie in (0, 1], got {recharge_efficiency!r}")
    energies = np.asarray(drone_energies_j, dtype=float)
    if energies.ndim != 1 or np.any(~np.isfinite(energies)) or np.any(energies < 0):
        raise SpecError("drone_energies_j", "must be a sequence of non-negative finite energies [J]")

    if truck_distance_m is not None:
        distance_km = _nonneg("truck_distance_m", truck_distance_m) / 1000.0
        truck_wh = truck.energy_wh_per_km * distance_km
    else:
        truck_wh = _nonneg("truck_energy_j", truck_energy_j) / 3600.0
        distance_km = truck_wh / truck.energy_wh_per_km
    drone_wh = float(energies.sum()) / 3600.0 / recharge_efficiency
    truck_co2 = truck_wh / 1000.0 * factors.kg_co2e_per_kwh(truck.powertrain)
    drone_co2 = drone_wh / 1000.0 * factors.electricity_kg_co2e_per_kwh

    truck_cost = math.nan
    if truck_usd_per_km is not None or truck_usd_per_hour is not None:
        truck_cost = _nonneg("truck_usd_per_km", truck_usd_per_km or 0.0) * distance_km
        if truck_usd_per_hour is not None:
            if truck_time_s is None:
                raise SpecError("truck_time_s", "needed with truck_usd_per_hour")
            hours = _nonneg("truck_time_s", truck_time_s) / 3600.0
            truck_cost += _nonneg("truck_usd_per_hour", truck_usd_per_hour) * hours
    drone_cost = math.nan
    if drone_cpfh is not None:
        if drone_flight_times_s is None:
            raise SpecError("drone_flight_times_s", "needed with drone_cpfh")
        times = np.asarray(drone_flight_times_s, dtype=float)
        if times.ndim != 1 or np.any(~np.isfinite(times)) or np.any(times < 0):
            raise SpecError("drone_flight_times_s", "must be a sequence of non-negative finite times [s]")
        drone_cost = drone_cpfh.total_usd_per_hour * float(times.sum()) / 3600.0

    truck_phase = n_truck * _nonneg("truck_phase_kg_co2e_per_delivery", truck_phase_kg_co2e_per_delivery or 0.0)
    drone_phase = n_drone * _nonneg("drone_phase_kg_co2e_per_delivery", drone_phase_kg_co2e_per_delivery or 0.0)
    rows = {
        "truck": [n_truck, distance_km, truck_wh, truck_co2, truck_phase, truck_co2 + truck_phase, truck_cost],
        "drones": [n_drone, math.nan, drone_wh, drone_co2, drone_phase, drone_co2 + drone_phase, drone_cost],
    }
    df = pd.DataFrame.from_dict(rows, orient="index", columns=COLUMNS[:7])
    total = df.sum(axis=0, skipna=False)
    total["distance_km"] = distance_km
    df.loc["total"] = total
    deliveries = df["deliveries"].where(df["deliveries"] > 0)
    for col in ("energy_wh", "co2e_kg", "lifecycle_co2e_kg", "cost_usd"):
        df[f"{col}_per_delivery"] = df[col] / deliveries
    df["deliveries"] = df["deliveries"].astype(int)
    return df[COLUMNS]
