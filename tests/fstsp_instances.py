"""Small random truck-and-drone problems for the solver tests."""

from __future__ import annotations

import numpy as np

from truckdrone.energy import Battery
from truckdrone.instances.mfstsp import UavRow, energy_model_for, uav_drone
from truckdrone.energy.specs import LB_TO_KG
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav

UAV_101 = UavRow(vehicle_id=2, takeoff_speed_m_s=15.6464, cruise_speed_m_s=31.2928, landing_speed_m_s=7.8232,
                 yaw_rate_deg_s=360.0, cruise_alt_m=50.0, capacity_lb=5.0, launch_time_s=60.0,
                 recovery_time_s=30.0, service_time_s=60.0, battery_j=457503.0, range_class="low")
"""Murray & Raj's vehicle file 101 UAV row (docs/formats.md §"Vehicle files")."""


def random_problem(n_customers: int, n_drones: int, energy: str = "mfstsp-nonlinear", seed: int = 0,
                   side_m: float = 8000.0, truck_speed_m_s: float = 10.0, rules: Rules | None = None,
                   heavy_share: float = 0.15) -> Problem:
    """Customers uniform in a square of ``side_m``; Euclidean truck times (slightly directed) and drone legs."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0.0, side_m, size=(n_customers + 1, 2))
    xy[0] = side_m / 2
    xy = np.vstack([xy, xy[:1]])
    d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    asym = 1.0 + 0.1 * rng.uniform(size=d.shape)
    tau = d * 1.3 / truck_speed_m_s * asym
    np.fill_diagonal(tau, 0.0)
    tau[0, -1] = tau[-1, 0] = 0.0
    tau[-1] = tau[0]
    tau[:, -1] = tau[:, 0]
    u = UAV_101
    tt = np.full(d.shape, (u.cruise_alt_m / u.takeoff_speed_m_s) + 180.0 / u.yaw_rate_deg_s)
    lt = np.full(d.shape, u.cruise_alt_m / u.landing_speed_m_s)
    ft = d / u.cruise_speed_m_s
    same = d <= 1.0
    for m in (tt, lt, ft):
        m[same] = 0.0
    drone = uav_drone(u, "uav-test")
    model = energy_model_for(energy, drone, u)
    dtype = DroneType(name="test", model=model, battery=Battery(capacity_j=u.battery_j),
                      capacity_kg=u.capacity_lb * LB_TO_KG, launch_time_s=u.launch_time_s,
                      recovery_time_s=u.recovery_time_s, service_time_s=u.service_time_s,
                      takeoff_s=tt, cruise_s=ft, landing_s=lt, distance_m=d)
    parcel_lb = rng.choice([1.0, 2.0, 3.0, 4.0, 5.0], size=n_customers + 2)
    parcel_lb[rng.uniform(size=n_customers + 2) < heavy_share] = 100.0
    parcel_lb[0] = parcel_lb[-1] = 0.0
    service = np.full(n_customers + 2, 30.0)
    service[0] = service[-1] = 0.0
    eligible = np.ones(n_customers + 2, dtype=bool)
    eligible[0] = eligible[-1] = False
    return Problem(name=f"random-{n_customers}-{seed}", truck_time_s=tau, parcel_kg=parcel_lb * LB_TO_KG,
                   truck_service_s=service, drone_eligible=eligible,
                   uavs=tuple(Uav(2 + v, dtype) for v in range(n_drones)), rules=rules or Rules(),
                   coordinates=xy, coordinate_system="xy")
