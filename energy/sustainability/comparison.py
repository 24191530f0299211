"""UAV versus ground vehicle: one-to-one and one-to-many comparisons.

Figliozzi (2018) §6.2 (ρ₁, Table 5), §6.4 and §7.3 (breakeven n*, Tables 4, 6
and 7).  A UAV's energy per km comes from its preset (Table 3: battery / range)
or from any :class:`energy.models.base.EnergyModel` via
:func:`uav_wh_per_km_from_model`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.sustainability.formulas import (J_PER_M_TO_WH_PER_KM, breakeven_customers, kg_co2e_per_km,
                                            rho_one, rho_one_decomposition)
from truckdrone.energy.sustainability.vehicles import FIGLIOZZI_FACTORS, UAV, EmissionFactors, GroundVehicle

DEFAULT_K_L = 0.72
"""Local circuity factor k_l used to reproduce Tables 4, 6 and 7.

The report does not state it.  k_l = 0.72 fits the 25 n* of Tables 4 and 6
within 6.5 % and Table 7 within rounding (docs/sustainability.md)."""


def uav_wh_per_km_from_model(model, payload_kg=None, airspeed_m_s=None, recharge_efficiency: float = 1.0) -> float:
    """e₁ᵘ of a one-to-one trip under an energy model [Wh/km].

    The mean of the loaded and the empty energy per metre of steady level
    flight (out loaded, back empty: §6.1), divided by the recharging
    efficiency η_r.

    Parameters
    ----------
    model : energy.models.base.EnergyModel
        A physical model bound to its drone (limit models have no energy).
    payload_kg, airspeed_m_s : float, optional
        Default: the drone's nominal payload and cruise speed.
    recharge_efficiency : float
        η_r in (0, 1]: grid energy per unit of battery energy is 1 / η_r.
    """
    if not 0.0 < recharge_efficiency <= 1.0:
        raise SpecError("recharge_efficiency", f"must lie in (0, 1], got {recharge_efficiency!r}")
    epm = float(model.epm_round_trip_j_per_m(payload_kg, airspeed_m_s))
    if not np.isfinite(epm) or epm <= 0:
        raise SpecError("model", f"{getattr(model, 'name', model)!r} gives no finite energy per metre "
                                 "(a limit model, or the ground speed is not positive)")
    return epm * J_PER_M_TO_WH_PER_KM / recharge_efficiency


def uav_from_energy_preset(p, model, payload_kg: float | None = None, airspeed_m_s: float | None = None) -> UAV:
    """A :class:`UAV` built from an :class:`energy.presets.Preset` and an energy model.

    Masses from the preset's drone (tare = body + battery), battery capacity
    from its battery, e₁ᵘ from :func:`uav_wh_per_km_from_model` and the range
    from the model with the preset's battery (Zhang et al. 2020, eq. 17).

    Parameters
    ----------
    p : energy.presets.Preset
    model : energy.models.base.EnergyModel
        A physical model bound to ``p.drone``.
    payload_kg, airspeed_m_s : float, optional
        Default: the drone's nominal payload and cruise speed.
    """
    drone = p.drone
    payload = drone.payload_kg if payload_kg is None else payload_kg
    e = uav_wh_per_km_from_model(model, payload, airspeed_m_s)
    range_km = float(model.range_m(p.battery, payload, airspeed_m_s)) / 1000.0
    return UAV(name=p.name, gross_mass_kg=drone.empty_mass_kg + payload, tare_kg=drone.empty_mass_kg,
               payload_kg=payload, battery_wh=p.battery.capacity_j / 3600.0, range_km=range_km,
               battery_mass_kg=drone.battery_mass_kg, energy_wh_per_km=e,
               source=f"{p.source}; energy per km from model {model.name!r}")


@dataclass(frozen=True)
class OneToOne:
    """Table 5 and ρ₁ of one UAV against one ground vehicle (§6.2, §7.2).

    Attributes
    ----------
    uav_wh_per_km, vehicle_wh_per_km : float
        Energy per km [Wh/km].
    uav_g_co2e_per_wh, vehicle_g_co2e_per_wh : float
        Emissions per unit energy [g CO₂e/Wh] (= kg/kWh).
    uav_kg_co2e_per_km, vehicle_kg_co2e_per_km : float
    uav_payload_kg, vehicle_payload_kg : float
    rho_energy : float
        ρ₁ (= ρ₁ᵉⁿ).
    rho_emissions : float
        ρ₁ᵉᵐ, ground over UAV CO₂e per km.
    mass_term, energy_term : float
        The decomposition of ρ₁ (k_c = 1): 2 / (1 + c_m) and the rest.
    """

    uav: str
    vehicle: str
    uav_wh_per_km: float
    vehicle_wh_per_km: float
    uav_g_co2e_per_wh: float
    vehicle_g_co2e_per_wh: float
    uav_kg_co2e_per_km: float
    vehicle_kg_co2e_per_km: float
    uav_payload_kg: float
    vehicle_payload_kg: float | None
    circuity: float
    rho_energy: float
    rho_emissions: float
    mass_term: float
    energy_term: float

    @property
    def ratios(self) -> dict[str, float]:
        """The "Ratio (1)/(2)" column of Table 5 (vehicle over UAV)."""
        out = {
            "energy_per_km": self.vehicle_wh_per_km / self.uav_wh_per_km,
            "emissions_per_wh": self.vehicle_g_co2e_per_wh / self.uav_g_co2e_per_wh,
            "emissions_per_km": self.vehicle_kg_co2e_per_km / self.uav_kg_co2e_per_km,
        }
        if self.vehicle_payload_kg:
            payload = self.vehicle_payload_kg / self.uav_payload_kg
            out["payload"] = payload
            out["energy_per_km_kg"] = out["energy_per_km"] / payload
            out["emissions_per_km_kg"] = out["emissions_per_km"] / payload
        return out


def one_to_one(uav: UAV, vehicle: GroundVehicle, factors: EmissionFactors = FIGLIOZZI_FACTORS,
               uav_wh_per_km: float | None = None, circuity: float = 1.0) -> OneToOne:
    """ρ₁, ρ₁ᵉᵐ and the Table 5 measures for ``uav`` against ``vehicle``.

    Parameters
    ----------
    uav : UAV
    vehicle : GroundVehicle
    factors : EmissionFactors
        GTB / WTT / TTW factors (Table 3).
    uav_wh_per_km : float, optional
        Override of e₁ᵘ [Wh/km], e.g. from :func:`uav_wh_per_km_from_model`.
    circuity : float
        k_c; ρ₁ = k_c e_vehicle / e₁ᵘ.
    """
    e_u = uav.wh_per_km if uav_wh_per_km is None else float(uav_wh_per_km)
    e_v = vehicle.energy_wh_per_km
    i_u = factors.kg_co2e_per_kwh(uav.powertrain)
    i_v = factors.kg_co2e_per_kwh(vehicle.powertrain)
    co2_u = float(kg_co2e_per_km(e_u, i_u))
    co2_v = float(kg_co2e_per_km(e_v, i_v))
    mass_term, energy_term = rho_one_decomposition(e_v, e_u, uav.empty_weight_fraction)
    return OneToOne(
        uav=uav.name, vehicle=vehicle.name, uav_wh_per_km=e_u, vehicle_wh_per_km=e_v,
        uav_g_co2e_per_wh=i_u, vehicle_g_co2e_per_wh=i_v, uav_kg_co2e_per_km=co2_u,
        vehicle_kg_co2e_per_km=co2_v, uav_payload_kg=uav.payload_kg, vehicle_payload_kg=vehicle.payload_kg,
        circuity=circuity, rho_energy=float(rho_one(e_v, e_u, circuity)),
        rho_emissions=circuity * co2_v / co2_u, mass_term=float(mass_term), energy_term=float(energy_term))


def breakeven_table(rho1, avg_distance_km, area_km2, k_l=DEFAULT_K_L, k_c: float = 1.0, n_vehicles=None):
    """n* for each (d̄, A) pair and each ρ₁, as in Tables 4, 6 and 7.

    Returns
    -------
    ndarray, shape (len(pairs), len(rho1))
    """
    rho = np.atleast_1d(np.asarray(rho1, dtype=float))
    d = np.atleast_1d(np.asarray(avg_distance_km, dtype=float))[:, None]
    a = np.atleast_1d(np.asarray(area_km2, dtype=float))[:, None]
    return np.asarray(breakeven_customers(rho[None, :], d, a, k_l, k_c, n_vehicles))


TABLE4_SCENARIOS = ((8.0, 60.0), (9.0, 40.0), (10.0, 20.0), (11.0, 7.0), (12.0, 1.0))
"""(d̄ [km], A [km²]) rows of Tables 4, 6 and 7: pairs that about bind the 25 km UAV range."""
