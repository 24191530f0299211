"""Energy, CO₂e and cost of drone and ground deliveries, after Figliozzi (2018).

Figliozzi, M. (2018) *Modeling the Sustainability of Small Unmanned Aerial
Vehicles Technologies*, Final Report, Freight Mobility Research Institute.

* :mod:`~energy.sustainability.formulas` — §6-7 formulas (e₁ᵘ, e₁ᶜ, ρ₁, ρₙ,
  continuous-approximation route length, breakeven n*, CO₂e per km);
* :mod:`~energy.sustainability.vehicles` — Table 3 vehicles, §7.3 electric
  vehicles and the GTB / WTT / TTW emission factors;
* :mod:`~energy.sustainability.comparison` — one-to-one (Table 5) and
  breakeven (Tables 4, 6, 7) comparisons, UAV energy from an energy model;
* :mod:`~energy.sustainability.lifecycle` — vehicle-phase CO₂e (Tables 8-9);
* :mod:`~energy.sustainability.cost` — cost per flying hour (Tables 1-2);
* :mod:`~energy.sustainability.plan` — per-delivery report of a solved plan.
"""

from truckdrone.energy.sustainability.comparison import (DEFAULT_K_L, TABLE4_SCENARIOS, OneToOne, breakeven_table,
                                              one_to_one, uav_from_energy_preset,
                                              uav_wh_per_km_from_model)
from truckdrone.energy.sustainability.cost import CPFH, CPFHAssumptions, cost_per_flying_hour
from truckdrone.energy.sustainability.formulas import (breakeven_customers, ground_energy_j_per_m, implied_lift_to_drag,
                                            kg_co2e_per_km, rho_n, rho_one, rho_one_decomposition,
                                            route_distance_km, uav_energy_j_per_m)
from truckdrone.energy.sustainability.lifecycle import (DIESEL_VAN_PHASE, TABLE9_RANGE_KM, TABLE9_UTILIZATION,
                                             TRICYCLE_PHASE, PerDelivery, Utilization, VehiclePhase,
                                             per_delivery, table9_utilization, uav_vehicle_phase)
from truckdrone.energy.sustainability.plan import plan_report
from truckdrone.energy.sustainability.vehicles import (DIESEL_VAN, E_TRICYCLE, E_TRUCK, E_VAN, FIGLIOZZI_FACTORS,
                                            FIGLIOZZI_FACTORS_AS_PRINTED, GROUND_VEHICLES, MD4_3000, UAV,
                                            UAVS, EmissionFactors, GroundVehicle, fuel_wh_per_km_from_mpg,
                                            ground_vehicle, uav)

__all__ = [
    "CPFH", "CPFHAssumptions", "DEFAULT_K_L", "DIESEL_VAN", "DIESEL_VAN_PHASE", "E_TRICYCLE", "E_TRUCK", "E_VAN",
    "EmissionFactors", "FIGLIOZZI_FACTORS", "FIGLIOZZI_FACTORS_AS_PRINTED", "GROUND_VEHICLES", "GroundVehicle",
    "MD4_3000", "OneToOne", "PerDelivery", "TABLE4_SCENARIOS", "TABLE9_RANGE_KM", "TABLE9_UTILIZATION",
    "TRICYCLE_PHASE", "UAV", "UAVS", "Utilization", "VehiclePhase", "breakeven_customers", "breakeven_table",
    "cost_per_flying_hour", "fuel_wh_per_km_from_mpg", "ground_energy_j_per_m", "ground_vehicle",
    "implied_lift_to_drag", "kg_co2e_per_km", "one_to_one", "per_delivery", "plan_report", "rho_n", "rho_one",
    "rho_one_decomposition", "route_distance_km", "table9_utilization", "uav", "uav_energy_j_per_m",
    "uav_vehicle_phase",
    "uav_from_energy_preset", "uav_wh_per_km_from_model",
]
