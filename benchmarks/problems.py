"""Problems the routing benchmarks run on, and one drone described for every energy model.

Sources
-------
``mfstsp``
    Murray & Raj's (2020) problem folders (``Problems/<name>/``) of an
    ``mfstsp/`` folder, found by :func:`benchmarks.data.require`.
``generated``
    Random problems in Murray & Raj's format: customers uniform in a square
    of ``side_m`` around the depot, Euclidean truck legs with a road circuity
    of 1.3 at 40 km/h (slightly directed), Murray & Raj's parcel weights (1–5
    lb uniform, 18 % at 100 lb: truck only) and the UAV of a vehicle file.

The drone of every model
------------------------
Murray & Raj's UAV has no rotor or drag data: their nonlinear model
hard-codes the constants Liu et al. (2017) fitted to a 3DR IRIS+.  To fly
the *same* drone under the physical models (``r2``, ``r3``, ``rh``, ``liu``,
``ld``) we write those constants as a :class:`energy.specs.Drone`
(:func:`physical_drone`):

* airframe 1.5 kg, no separate battery mass, speeds, altitude, yaw rate and
  capacity from the vehicle file (as :func:`instances.mfstsp.uav_drone`);
* drag area ΣC_DA = 2 × 0.0296 / ρ = 0.04833 m² (Liu's ½ρΣC_DA = 0.0296 kg/m,
  ρ = 1.225 kg/m³); no parcel drag (Liu's constant has none);
* four rotors of disc area ς = 0.3051² / (2 · 4 · ρ) = 0.009499 m² (Liu's
  sqrt(2nρς) = 0.3051 kg^½ m^-½), induced-power factor κ = 0.8554 (Liu's κ₁);
* two 2-cm blades per rotor with lift coefficient 0.5 (assumed) and the drag
  coefficient that makes the profile factor κ₂ of Zhang eq. (21) equal to
  Liu's 0.3177 (:func:`blade_drag_for_kappa2`);
* efficiency η = 1 (Liu's constants are fits of battery power), no avionics;
* lift-to-drag ratio r = 3 for ``ld`` (D'Andrea 2014, Zhang et al.'s common value).

The battery is the vehicle file's ``batteryPower`` [J], fully usable, as in
Murray & Raj's code.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from functools import lru_cache
from pathlib import Path

import numpy as np

from truckdrone.benchmarks.data import note
from truckdrone.energy.errors import InputError
from truckdrone.energy.presets import MFSTSP_VEHICLES
from truckdrone.energy.specs import LB_TO_KG, Battery, Drone
from truckdrone.instances.mfstsp import (UavRow, energy_model_for, find_vehicle_file, is_problem_folder, read_problem,
                              read_vehicles, uav_drone)
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav

LIU_HALF_RHO_CDA = 0.0296
"""Liu et al. (2017) parasite constant ½ρΣC_DA [kg/m] (``docs/energy-models.md`` §"mfstsp-nonlinear")."""
LIU_DISC = 0.3051
"""Liu et al. (2017) induced constant sqrt(2nρς) [kg^½ m^-½]."""
LIU_K1 = 0.8554
LIU_C2 = 0.3177
AIR_DENSITY = 1.225
BLADE_LIFT_COEF = 0.5
BLADE_CHORD_M = 0.02
N_BLADES = 2
N_ROTORS = 4
LIFT_TO_DRAG = 3.0

TRUCK_SPEED_M_S = 40 / 3.6
CIRCUITY = 1.3
TRUCK_SERVICE_S = 30.0


def mfstsp_problem_names(sizes, folder, per_size: int | None = None) -> list[str]:
    """Problem folder names with ``sizes`` customers, Buffalo and Seattle alternating, ``per_size`` of each size.

    ``folder`` is an ``mfstsp/`` set folder (holding ``Problems/``).  A size
    with no problem there is left out with a note on stderr; none at all is
    an :class:`InputError`.
    """
    root = Path(folder)
    names = []
    for problem in sorted((root / "Problems").iterdir()):
        if is_problem_folder(problem):
            n = sum(1 for line in (problem / "tbl_locations.csv").read_text().splitlines()
                    if line.strip() and not line.startswith("%")) - 1
            names.append((n, problem.name))
    absent = [size for size in sizes if not any(n == size for n, _ in names)]
    if len(absent) == len(sizes):
        raise InputError(f"{root / 'Problems'}: no problem with {' or '.join(map(str, sizes))} customers")
    if absent:
        note(f"{root / 'Problems'}: no problem with {' or '.join(map(str, absent))} customers; those sizes are left out")
    out = []
    for size in sizes:
        group = [name for n, name in names if n == size]
        # the folders of one size are two cities in two runs of time stamps: interleave them
        half = (len(group) + 1) // 2
        mixed = [x for pair in itertools.zip_longest(group[:half], group[half:]) for x in pair if x is not None]
        out.extend(mixed[:per_size] if per_size else mixed)
    return out


def blade_drag_for_kappa2(kappa2: float, n_rotors: int, n_blades: int, chord_m: float, rotor_area_m2: float,
                          lift_coef: float, rho: float) -> float:
    """Blade drag coefficient c_d giving profile factor κ₂ (Zhang eq. 21) for the other blade data.

    κ₂ = C K³ with C = σ c_d / 8, K = sqrt(6 / (σ c_l)), σ = n N c R ρ and R = sqrt(ς/π).
    """
    sigma = n_rotors * n_blades * chord_m * math.sqrt(rotor_area_m2 / math.pi) * rho
    k = math.sqrt(6.0 / (sigma * lift_coef))
    return 8.0 * kappa2 / (sigma * k ** 3)


def physical_drone(row: UavRow, name: str = "murray-raj-uav") -> Drone:
    """Murray & Raj's UAV with Liu et al.'s IRIS+ constants as rotor and drag data (module docstring)."""
    area = LIU_DISC ** 2 / (2 * N_ROTORS * AIR_DENSITY)
    cd = blade_drag_for_kappa2(LIU_C2, N_ROTORS, N_BLADES, BLADE_CHORD_M, area, BLADE_LIFT_COEF, AIR_DENSITY)
    return uav_drone(row, name).with_(
        n_rotors=N_ROTORS, rotor_area_m2=area, n_blades=N_BLADES, blade_chord_m=BLADE_CHORD_M,
        blade_lift_coef=BLADE_LIFT_COEF, blade_drag_coef=cd, body_drag_coef=1.0,
        body_area_m2=2 * LIU_HALF_RHO_CDA / AIR_DENSITY, battery_area_m2=0.0, payload_area_m2=0.0,
        induced_power_factor=LIU_K1, efficiency=1.0, avionics_power_w=0.0, lift_to_drag=LIFT_TO_DRAG)


def vehicle_row(vehicles: int) -> UavRow:
    """The UAV row of Murray & Raj's vehicle file 101–104 (``docs/formats.md`` §"Vehicle files")."""
    try:
        takeoff, cruise, landing, energy_j, range_class = MFSTSP_VEHICLES[int(vehicles)]
    except (KeyError, ValueError):
        raise InputError(f"vehicles: expected one of {sorted(MFSTSP_VEHICLES)}, got {vehicles!r}") from None
    return UavRow(vehicle_id=2, takeoff_speed_m_s=takeoff, cruise_speed_m_s=cruise, landing_speed_m_s=landing,
                  yaw_rate_deg_s=360.0, cruise_alt_m=50.0, capacity_lb=5.0, launch_time_s=60.0,
                  recovery_time_s=30.0, service_time_s=60.0, battery_j=energy_j, range_class=range_class)


def with_model(problem: Problem, model_name: str, row: UavRow) -> Problem:
    """``problem`` with every drone flying under ``model_name`` (the drone of :func:`physical_drone`)."""
    model = energy_model_for(model_name, physical_drone(row, f"uav-{problem.uavs[0].type.name}"), row)
    dtype = dataclasses.replace(problem.uavs[0].type, model=model)
    return problem.with_uavs([Uav(u.id, dtype) for u in problem.uavs])


def generated_problem(n_customers: int, seed: int, vehicles: int = 101, n_uavs: int = 1,
                      side_m: float = 8000.0) -> Problem:
    """A random problem in Murray & Raj's setting (module docstring), nonlinear model."""
    rng = np.random.default_rng([int(n_customers), int(seed)])
    row = vehicle_row(vehicles)
    xy = np.vstack([[0.0, 0.0], rng.uniform(-side_m / 2, side_m / 2, size=(n_customers, 2))])
    xy = np.vstack([xy, xy[:1]])
    d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    tau = d * CIRCUITY / TRUCK_SPEED_M_S * (1.0 + 0.05 * rng.uniform(size=d.shape))
    np.fill_diagonal(tau, 0.0)
    tau[-1], tau[:, -1] = tau[0], tau[:, 0]
    tau[0, -1] = tau[-1, 0] = tau[-1, -1] = 0.0
    moving = d > 1.0
    climb = row.cruise_alt_m / row.takeoff_speed_m_s + 180.0 / row.yaw_rate_deg_s
    takeoff = np.where(moving, climb, 0.0)
    landing = np.where(moving, row.cruise_alt_m / row.landing_speed_m_s, 0.0)
    cruise = np.where(moving, d / row.cruise_speed_m_s, 0.0)
    parcel_lb = np.where(rng.uniform(size=n_customers + 2) < 0.18, 100.0, rng.integers(1, 6, n_customers + 2))
    parcel_lb[0] = parcel_lb[-1] = 0.0
    service = np.full(n_customers + 2, TRUCK_SERVICE_S)
    service[0] = service[-1] = 0.0
    eligible = np.ones(n_customers + 2, dtype=bool)
    eligible[0] = eligible[-1] = False
    drone = uav_drone(row, f"uav-{vehicles}")
    dtype = DroneType(name=str(vehicles), model=energy_model_for("mfstsp-nonlinear", drone, row),
                      battery=Battery(capacity_j=row.battery_j), capacity_kg=row.capacity_lb * LB_TO_KG,
                      launch_time_s=row.launch_time_s, recovery_time_s=row.recovery_time_s,
                      service_time_s=row.service_time_s, takeoff_s=takeoff, cruise_s=cruise, landing_s=landing,
                      distance_m=np.where(moving, d, 0.0))
    return Problem(name=f"gen-{n_customers}-{seed}", truck_time_s=tau, parcel_kg=parcel_lb * LB_TO_KG,
                   truck_service_s=service, drone_eligible=eligible,
                   uavs=tuple(Uav(2 + k, dtype) for k in range(n_uavs)), rules=Rules(name="mfstsp"),
                   coordinates=xy, coordinate_system="xy")


@lru_cache(maxsize=64)
def base_problem(source: str, name: str, vehicles: int, n_uavs: int, data: str | None = None) -> tuple[Problem, UavRow]:
    """A benchmark problem (nonlinear model) and its UAV row; cached per worker process.

    ``name`` is a problem folder of the ``mfstsp/`` set folder ``data`` for
    ``mfstsp`` and ``gen-<customers>-<seed>`` for ``generated``.
    """
    if source == "mfstsp":
        if not data:
            raise InputError(f"mfstsp problem {name}: no mfstsp/ folder given")
        folder = Path(data) / "Problems" / name
        problem = read_problem(folder, vehicles, n_uavs, energy="mfstsp-nonlinear")
        row = read_vehicles(find_vehicle_file(folder, vehicles)).uavs[0]
        return problem, row
    if source == "generated":
        try:
            _, n, seed = name.split("-")
            n, seed = int(n), int(seed)
        except ValueError:
            raise InputError(f"generated problem name {name!r}: expected gen-<customers>-<seed>") from None
        return generated_problem(n, seed, vehicles, n_uavs), vehicle_row(vehicles)
    raise InputError(f"problem source: expected mfstsp or generated, got {source!r}")


@lru_cache(maxsize=256)
def problem_under(source: str, name: str, vehicles: int, n_uavs: int, model_name: str,
                  data: str | None = None) -> Problem:
    """The benchmark problem with its drones under ``model_name``; cached per worker process."""
    problem, row = base_problem(source, name, vehicles, n_uavs, data)
    return with_model(problem, model_name, row)
