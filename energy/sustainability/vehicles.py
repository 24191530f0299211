"""Vehicles and emission factors of Figliozzi (2018), §6.2 Table 3 and §7.

Figliozzi, M. (2018) *Modeling the Sustainability of Small Unmanned Aerial
Vehicles Technologies*, Final Report, Freight Mobility Research Institute.

All dataclasses are frozen and validated; change a value with
:func:`dataclasses.replace`.  Energies per distance are in Wh/km and emissions
in kg CO₂e, as the report tabulates them; masses in kg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from truckdrone.energy.errors import SpecError, UnknownNameError
from truckdrone.energy.specs import LB_TO_KG

US_GALLON_L = 3.785411784
"""Litres per US gallon."""

MILE_KM = 1.609344
"""Kilometres per statute mile."""

J_PER_KWH = 3.6e6
"""Joules per kilowatt-hour (Figliozzi's ``f_kwh`` is its inverse)."""

DIESEL_ENERGY_J_PER_L = 34_200e3
"""Energy content of the fuel, Table 3 note: 34 200 kJ/litre."""


def check_numbers(obj, names, *, allow_zero=False):
    """Raise :class:`SpecError` naming the first field of ``obj`` in ``names`` that is not a finite
    positive (or, with ``allow_zero``, non-negative) number; ``None`` fields are skipped."""
    for name in names:
        value = getattr(obj, name)
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SpecError(name, f"must be a finite number, got {value!r}")
        if value < 0 or (value == 0 and not allow_zero):
            raise SpecError(name, f"must be {'non-negative' if allow_zero else 'positive'}, got {value!r}")


def fuel_wh_per_km_from_mpg(mpg: float, energy_j_per_l: float = DIESEL_ENERGY_J_PER_L) -> float:
    """Energy per km of a fuel vehicle from its US miles-per-gallon [Wh/km].

    Table 3 note: with 34 200 kJ/l, 22 mpg = 1 016 Wh/km.
    """
    if not mpg > 0:
        raise SpecError("mpg", f"must be positive, got {mpg!r}")
    litres_per_km = US_GALLON_L / (mpg * MILE_KM)
    return litres_per_km * energy_j_per_l / 3600.0


@dataclass(frozen=True)
class EmissionFactors:
    """Operational CO₂e factors of §7.1.

    Parameters
    ----------
    gtb_kg_co2e_per_kwh : float
        Generation-to-battery emissions of grid electricity (eGRID, incl.
        transmission losses) [kg CO₂e/kWh]; Table 3: 1.235 lb/kWh.
    btp_kg_co2e_per_kwh : float
        Battery-to-propeller (or -wheel) emissions [kg CO₂e/kWh]; zero for
        electric vehicles (§7.1).
    wtt_kg_co2e_per_l : float
        Well-to-tank emissions of diesel (GREET) [kg CO₂e/l]; Table 3: 5.108 lb/gal.
    ttw_kg_co2e_per_l : float
        Tank-to-wheel (tailpipe) emissions of diesel (USEPA 2017) [kg CO₂e/l];
        Table 3: 22.72 lb/gal.
    diesel_energy_j_per_l : float
        Energy content of the fuel [J/l]; Table 3 note: 34 200 kJ/l.
    diesel_per_gallon_as_per_kwh : bool
        Reproduce Table 5 as printed.  Its 12.6 g CO₂e/Wh for the van equals
        the WTT + TTW factor in kg per *gallon* (27.83 lb = 12.62 kg) read as kg
        per *kWh*; the consistent value is 12.62 kg / 35.96 kWh = 0.351 kg/kWh.
        Default ``False`` (consistent units); see docs/sustainability.md.
    """

    gtb_kg_co2e_per_kwh: float = 1.235 * LB_TO_KG
    btp_kg_co2e_per_kwh: float = 0.0
    wtt_kg_co2e_per_l: float = 5.108 * LB_TO_KG / US_GALLON_L
    ttw_kg_co2e_per_l: float = 22.72 * LB_TO_KG / US_GALLON_L
    diesel_energy_j_per_l: float = DIESEL_ENERGY_J_PER_L
    diesel_per_gallon_as_per_kwh: bool = False

    def __post_init__(self):
        check_numbers(self, ["gtb_kg_co2e_per_kwh", "btp_kg_co2e_per_kwh", "wtt_kg_co2e_per_l", "ttw_kg_co2e_per_l"],
                      allow_zero=True)
        check_numbers(self, ["diesel_energy_j_per_l"])

    @property
    def electricity_kg_co2e_per_kwh(self) -> float:
        """GTB + BTP per kWh drawn from the grid [kg CO₂e/kWh]."""
        return self.gtb_kg_co2e_per_kwh + self.btp_kg_co2e_per_kwh

    @property
    def diesel_kg_co2e_per_l(self) -> float:
        """WTT + TTW per litre of diesel [kg CO₂e/l]."""
        return self.wtt_kg_co2e_per_l + self.ttw_kg_co2e_per_l

    @property
    def diesel_kg_co2e_per_kwh(self) -> float:
        """WTT + TTW per kWh of fuel energy [kg CO₂e/kWh] (see ``diesel_per_gallon_as_per_kwh``)."""
        if self.diesel_per_gallon_as_per_kwh:
            return self.diesel_kg_co2e_per_l * US_GALLON_L
        return self.diesel_kg_co2e_per_l * J_PER_KWH / self.diesel_energy_j_per_l

    def kg_co2e_per_kwh(self, powertrain: str) -> float:
        """Operational emission intensity of ``"electric"`` or ``"diesel"`` energy [kg CO₂e/kWh]."""
        if powertrain == "electric":
            return self.electricity_kg_co2e_per_kwh
        if powertrain == "diesel":
            return self.diesel_kg_co2e_per_kwh
        raise SpecError("powertrain", f"must be 'electric' or 'diesel', got {powertrain!r}")


FIGLIOZZI_FACTORS = EmissionFactors()
"""Table 3 factors in consistent units."""

FIGLIOZZI_FACTORS_AS_PRINTED = EmissionFactors(diesel_per_gallon_as_per_kwh=True)
"""Table 3 factors read as Table 5 prints them (diesel kg/gal taken as kg/kWh)."""


@dataclass(frozen=True)
class UAV:
    """An electric delivery UAV (Table 3, left column).

    Parameters
    ----------
    name : str
    gross_mass_kg : float
        Take-off (gross) mass ``m`` [kg].
    tare_kg : float
        Empty mass with battery, ``m_t + m_b`` in §6.1 (Table 3 "Tare") [kg].
    payload_kg : float
        Payload ``m_l`` [kg].
    battery_wh : float
        Battery storage capacity [Wh].
    range_km : float
        Manufacturer's range [km].
    battery_mass_kg : float
        Battery mass ``m_b`` [kg] (Table 8 uses the frame mass ``tare − m_b``).
    energy_wh_per_km : float, optional
        Energy per km of the one-to-one service (e₁ᵘ) [Wh/km].  Default: the
        manufacturer-based estimate ``battery_wh / range_km`` (Table 3 note).
    source : str
    """

    name: str
    gross_mass_kg: float
    tare_kg: float
    payload_kg: float
    battery_wh: float
    range_km: float
    battery_mass_kg: float
    energy_wh_per_km: float | None = None
    source: str = ""

    def __post_init__(self):
        check_numbers(self, ["gross_mass_kg", "tare_kg", "battery_wh", "range_km", "energy_wh_per_km"])
        check_numbers(self, ["payload_kg", "battery_mass_kg"], allow_zero=True)
        if abs(self.tare_kg + self.payload_kg - self.gross_mass_kg) > 1e-6 * self.gross_mass_kg:
            raise SpecError("gross_mass_kg", f"{self.gross_mass_kg} kg must equal tare {self.tare_kg} kg "
                                             f"+ payload {self.payload_kg} kg")
        if self.battery_mass_kg >= self.tare_kg:
            raise SpecError("battery_mass_kg", f"{self.battery_mass_kg} kg must be below the tare {self.tare_kg} kg")

    @property
    def wh_per_km(self) -> float:
        """e₁ᵘ [Wh/km]: ``energy_wh_per_km`` or ``battery_wh / range_km``."""
        return self.energy_wh_per_km if self.energy_wh_per_km is not None else self.battery_wh / self.range_km

    @property
    def empty_weight_fraction(self) -> float:
        """c_m = (m_t + m_b) / m (§6.1)."""
        return self.tare_kg / self.gross_mass_kg

    @property
    def frame_mass_kg(self) -> float:
        """m_t of Table 8: tare without battery [kg]."""
        return self.tare_kg - self.battery_mass_kg

    @property
    def powertrain(self) -> str:
        return "electric"


@dataclass(frozen=True)
class GroundVehicle:
    """A ground delivery vehicle (Table 3 right column, §7.3).

    Parameters
    ----------
    name : str
    gross_mass_kg, curb_mass_kg, payload_kg : float
        Gross vehicle weight, curb weight and payload [kg] (``None`` if unknown).
    energy_wh_per_km : float
        Energy per km travelled [Wh/km] (fuel energy for diesel, grid energy
        for electric vehicles).
    powertrain : {"diesel", "electric"}
    range_km : float, optional
    source : str
    """

    name: str
    energy_wh_per_km: float
    powertrain: Literal["diesel", "electric"]
    gross_mass_kg: float | None = None
    curb_mass_kg: float | None = None
    payload_kg: float | None = None
    range_km: float | None = None
    source: str = ""

    def __post_init__(self):
        check_numbers(self, ["energy_wh_per_km", "gross_mass_kg", "curb_mass_kg", "range_km"])
        check_numbers(self, ["payload_kg"], allow_zero=True)
        if self.powertrain not in ("diesel", "electric"):
            raise SpecError("powertrain", f"must be 'diesel' or 'electric', got {self.powertrain!r}")

    @property
    def empty_weight_fraction(self) -> float:
        """c_m = curb / gross mass (Table 3: 0.53 for the van)."""
        if self.curb_mass_kg is None or self.gross_mass_kg is None:
            raise SpecError("curb_mass_kg", f"{self.name}: curb and gross mass are needed for c_m")
        return self.curb_mass_kg / self.gross_mass_kg

    def fuel_l_per_km(self, factors: EmissionFactors = FIGLIOZZI_FACTORS) -> float:
        """Diesel consumption [l/km] (``f_c / 100``)."""
        if self.powertrain != "diesel":
            raise SpecError("powertrain", f"{self.name} is electric and burns no fuel")
        return self.energy_wh_per_km * 3600.0 / factors.diesel_energy_j_per_l


MD4_3000 = UAV(
    name="md4-3000", gross_mass_kg=15.1, tare_kg=10.1, payload_kg=5.0, battery_wh=777.0, range_km=36.0,
    battery_mass_kg=0.4 * 10.1,
    source="Figliozzi (2018) Table 3 (Microdrones MD4-3000); battery 40 % of tare (§7.4.1)")

DIESEL_VAN = GroundVehicle(
    name="diesel-van", energy_wh_per_km=fuel_wh_per_km_from_mpg(22.0), powertrain="diesel",
    gross_mass_kg=4060.0, curb_mass_kg=2170.0, payload_kg=1890.0, range_km=695.0,
    source="Figliozzi (2018) Table 3: RAM ProMaster 2500, 22 mpg (Saenz et al. 2016)")

E_TRUCK = GroundVehicle(
    name="e-truck", energy_wh_per_km=760.0, powertrain="electric",
    source="Figliozzi (2018) §7.3: electric truck 760 Wh/km (Davis & Figliozzi 2013)")

E_VAN = GroundVehicle(
    name="e-van", energy_wh_per_km=205.0, powertrain="electric", payload_kg=600.0,
    source="Figliozzi (2018) §7.3: Renault Kangoo ZE 2017, 205 Wh/km, 600 kg payload")

E_TRICYCLE = GroundVehicle(
    name="e-tricycle", energy_wh_per_km=48.65 / MILE_KM, powertrain="electric",
    curb_mass_kg=75.0, payload_kg=54 * 5.0, range_km=48.0,
    source="Figliozzi (2018) §7.3, Tables 8-9: 48.65 Wh/mile (Saenz et al. 2016); 54 parcels of 5 kg; "
           "curb mass 75 kg implied by Table 8 (652 kg CO2e / 8.7 kg CO2e per kg)")

UAVS: dict[str, UAV] = {MD4_3000.name: MD4_3000}
GROUND_VEHICLES: dict[str, GroundVehicle] = {v.name: v for v in (DIESEL_VAN, E_TRUCK, E_VAN, E_TRICYCLE)}


def uav(name: str) -> UAV:
    """The UAV preset ``name``; :class:`UnknownNameError` if none."""
    try:
        return UAVS[name]
    except KeyError:
        raise UnknownNameError("UAV", name, UAVS) from None


def ground_vehicle(name: str) -> GroundVehicle:
    """The ground-vehicle preset ``name``; :class:`UnknownNameError` if none."""
    try:
        return GROUND_VEHICLES[name]
    except KeyError:
        raise UnknownNameError("ground vehicle", name, GROUND_VEHICLES) from None
